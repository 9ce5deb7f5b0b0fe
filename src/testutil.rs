//! Test helpers: approximate equality that prints expected, actual, epsilon and difference.

use crate::camera::Camera;
use crate::scene::{ImageSettings, Object, Scene, Shading};
use crate::surface::Surface;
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

/// A scene of `objects` seen by `camera` in `image`: no lights, no ambient, black
/// background, Blinn-Phong (for tests of geometry and of the paths' plumbing).
#[must_use]
pub fn bare_scene(camera: Camera, image: ImageSettings, objects: Vec<Object>) -> Scene {
    Scene {
        model: crate::lighting::SpecularModel::BlinnPhong,
        ambient: DVec3::ZERO,
        background: DVec3::ZERO,
        image,
        camera,
        objects,
        lights: Vec::new(),
    }
}

/// `surface` with the default material, Phong-shaded.
#[must_use]
pub fn object(surface: Surface) -> Object {
    Object { surface, material: crate::lighting::Material::default(), shading: Shading::Phong }
}
