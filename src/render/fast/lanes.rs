//! Eight 3-vectors in f32 lanes, one per pixel of a block.

use crate::camera::{Camera, Projection};
use wide::f32x8;

/// 0, 1, …, 7: the lane index.
const LANES: f32x8 = f32x8::new([0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);

/// first + k·step in lane k: the image-plane x of a block's eight samples.
#[must_use]
pub(super) fn lane_x(first: f64, step: f64) -> f32x8 {
    f32x8::splat(first as f32) + LANES * f32x8::splat(step as f32)
}

/// The camera's axes in f32, world coordinates: forward, right, up.
#[derive(Clone, Copy, Debug)]
pub(super) struct Axes {
    pub forward: [f32; 3],
    pub right: [f32; 3],
    pub up: [f32; 3],
}

impl Axes {
    /// `camera`'s axes.
    #[must_use]
    pub fn of(camera: &Camera) -> Axes {
        let f = |v: glam::DVec3| [v.x as f32, v.y as f32, v.z as f32];
        Axes { forward: f(camera.forward), right: f(camera.right), up: f(camera.up) }
    }

    /// Eight camera rays at image-plane x (lanes) and y in world axes, from `eye` (the eye
    /// relative to some origin): orthographic from the image plane along forward,
    /// perspective from the eye through forward + x·right + y·up, at unit length.
    #[must_use]
    pub fn rays(&self, projection: Projection, eye: [f32; 3], x: f32x8, y: f32) -> (V3, V3) {
        let (e, f) = (V3::splat(eye), V3::splat(self.forward));
        let across = V3::splat(self.right).scale(x).add(&V3::splat(self.up).scale(f32x8::splat(y)));
        match projection {
            Projection::Orthographic { .. } => (e.add(&across), f),
            Projection::Perspective { .. } => (e, f.add(&across).normalized()),
        }
    }
}

/// Eight 3-vectors, one per lane.
#[derive(Clone, Copy)]
pub(super) struct V3 {
    pub x: f32x8,
    pub y: f32x8,
    pub z: f32x8,
}

impl V3 {
    /// The same vector in every lane.
    #[must_use]
    pub fn splat(v: [f32; 3]) -> V3 {
        V3 { x: f32x8::splat(v[0]), y: f32x8::splat(v[1]), z: f32x8::splat(v[2]) }
    }

    /// One vector per lane, from their components.
    #[must_use]
    pub fn from_lanes(v: &[[f32; 8]; 3]) -> V3 {
        V3 { x: f32x8::new(v[0]), y: f32x8::new(v[1]), z: f32x8::new(v[2]) }
    }

    /// Lane-wise dot product.
    #[must_use]
    pub fn dot(&self, o: &V3) -> f32x8 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// Lane-wise sum.
    #[must_use]
    pub fn add(&self, o: &V3) -> V3 {
        V3 { x: self.x + o.x, y: self.y + o.y, z: self.z + o.z }
    }

    /// Lane-wise difference.
    #[must_use]
    pub fn sub(&self, o: &V3) -> V3 {
        V3 { x: self.x - o.x, y: self.y - o.y, z: self.z - o.z }
    }

    /// Each lane's vector at unit length (a zero vector stays zero).
    #[must_use]
    pub fn normalized(&self) -> V3 {
        let length2 = self.dot(self);
        self.scale(length2.simd_gt(f32x8::ZERO).select(f32x8::ONE / length2.sqrt(), f32x8::ZERO))
    }

    /// Each lane's vector times that lane's k.
    #[must_use]
    pub fn scale(&self, k: f32x8) -> V3 {
        V3 { x: self.x * k, y: self.y * k, z: self.z * k }
    }
}
