//! All integration tests in one binary, a module per feature.

// Test helpers outside `#[test]` functions unwrap too: a failure should panic there.
#![allow(clippy::unwrap_used)]

mod cli;
mod custom;
mod fast_paths;
mod figures;
mod hostile;
mod properties;
mod regressions;
mod support;
mod vector;
