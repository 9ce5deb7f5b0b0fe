//! All integration tests in one binary, a module per feature.

mod cli;
mod figures;
mod properties;
mod regressions;
mod support;
