//! All integration tests in one binary, a module per feature.

mod cli;
mod support;
