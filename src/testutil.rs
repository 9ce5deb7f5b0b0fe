//! Test helpers: approximate equality that prints expected, actual, epsilon and difference.

use glam::DVec3;

/// Asserts |actual − expected| ≤ eps, printing all four numbers on failure.
#[track_caller]
pub fn assert_close(actual: f64, expected: f64, eps: f64) {
    let diff = (actual - expected).abs();
    assert!(diff <= eps, "expected {expected:e}, actual {actual:e}, epsilon {eps:e}, difference {diff:e}");
}

/// Asserts every component of `actual` is within `eps` of `expected`.
#[track_caller]
pub fn assert_vec_close(actual: DVec3, expected: DVec3, eps: f64) {
    let diff = (actual - expected).abs().max_element();
    assert!(diff <= eps, "expected {expected:?}, actual {actual:?}, epsilon {eps:e}, difference {diff:e}");
}
