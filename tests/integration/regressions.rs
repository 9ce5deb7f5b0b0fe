//! Regression tests for what the fuzzers and property tests found.
