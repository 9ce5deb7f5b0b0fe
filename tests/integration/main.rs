//! All integration tests in one binary, a module per feature.

mod cli;
mod properties;
mod regressions;
mod support;
