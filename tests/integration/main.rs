//! All integration tests in one binary, a module per feature.

mod cli;
mod fast_paths;
mod figures;
mod properties;
mod regressions;
mod support;
