//! Analytic spheres in f32 lanes: each sphere in a frame centred on it with the camera's
//! axes (right, up, back), so positions stay small whatever the distances in the scene (a
//! unit sphere 10⁶ units away keeps full f32 precision).
#![allow(non_snake_case)] // N, P, V as in the lecture.

use super::lanes::{V3, lane_x};
use super::shader::Shader;
use crate::lighting::Material;
use glam::DVec3;
use wide::f32x8;

/// A sphere in its own frame, with the lights moved into it.
pub(super) struct SphereF<'a> {
    /// Centre relative to the eye, in camera axes (right, up, back), f64.
    pub c: DVec3,
    pub r: f32,
    pub shader: Shader,
    /// Coverage mode: the squared distances from the axis between which a pixel centre is
    /// near enough the outline for the pixel to be crossed by it, (r ∓ half a diagonal)².
    pub band: [f32; 2],
    /// The f64 originals, for coverage-mode edge pixels.
    pub center: DVec3,
    pub radius: f64,
    pub material: &'a Material,
}

/// Eight ray–sphere hits in the sphere's frame (or ray–plane hits, `fast/plane.rs`).
pub(super) struct Hit8 {
    pub mask: f32x8,
    pub depth: f32x8,
    /// Squared distance of the sample from the sphere's axis on the image plane
    /// (orthographic; coverage mode uses it; 0 for planes).
    pub d2: f32x8,
    pub N: V3,
    pub P: V3,
    pub V: V3,
}

/// Orthographic: the sample at image-plane (x, y) hits where (x − c_x)² + (y − c_y)² ≤ r²,
/// at the near crossing if it is in front of the image plane, else at the far one (the eye
/// inside the sphere), as [`crate::surface::Sphere::intersect`] does.
#[must_use]
pub(super) fn orthographic_hit(s: &SphereF, x_first: f64, y: f64, step: f64) -> Option<Hit8> {
    let dy = (y - s.c.y) as f32;
    let r = s.r;
    if dy.abs() > r * 1.0001 + step as f32 * 2.0 {
        return None;
    }
    // dx relative to the centre, from f64 so that far-off centres lose nothing.
    let dx = lane_x(x_first - s.c.x, step);
    let dy = f32x8::splat(dy);
    let d2 = dx * dx + dy * dy;
    let r2 = f32x8::splat(r * r);
    let z = (r2 - d2).max(f32x8::ZERO).sqrt();
    // Distances along the view from the image plane to the near and far crossings.
    let centre = f32x8::splat(-s.c.z as f32);
    let near = centre - z;
    // No early return when no lane hits: coverage mode needs d² of lanes just outside.
    let (mask, depth, z) = if -s.c.z > s.radius {
        // The whole sphere is in front of the image plane: the near crossing, always.
        (d2.simd_le(r2), near, z)
    } else {
        let far = centre + z;
        let front = near.simd_gt(f32x8::ZERO);
        (d2.simd_le(r2) & (front | far.simd_gt(f32x8::ZERO)), front.select(near, far), front.select(z, -z))
    };
    let inv_r = f32x8::splat(1.0 / r);
    let N = V3 { x: dx * inv_r, y: dy * inv_r, z: z * inv_r };
    let P = V3 { x: dx, y: dy, z };
    Some(Hit8 { mask, depth, d2, N, P, V: V3::splat([0.0, 0.0, 1.0]) })
}

/// Perspective: rays from the eye through image-plane (x, y) at unit distance, the stable
/// quadratic (disc = r² − |perp|²) in the sphere's frame; the near crossing if it is in
/// front of the eye, else the far one.
#[must_use]
pub(super) fn perspective_hit(s: &SphereF, x: f32x8, y: f32) -> Option<Hit8> {
    let y = f32x8::splat(y);
    let len = (x * x + y * y + f32x8::ONE).sqrt();
    let inv = f32x8::ONE / len;
    let d = V3 { x: x * inv, y: y * inv, z: -inv };
    let oc = V3::splat([-s.c.x as f32, -s.c.y as f32, -s.c.z as f32]);
    let b = d.dot(&oc);
    let perp = oc.sub(&d.scale(b));
    let r2 = f32x8::splat(s.r * s.r);
    let p2 = perp.dot(&perp);
    let disc = r2 - p2;
    let sq = disc.max(f32x8::ZERO).sqrt();
    let (near, far) = (-b - sq, -b + sq);
    let front = near.simd_gt(f32x8::ZERO);
    let mask = disc.simd_ge(f32x8::ZERO) & (front | far.simd_gt(f32x8::ZERO));
    if mask.none() {
        return None;
    }
    let sq = front.select(sq, -sq);
    let P = perp.sub(&d.scale(sq));
    let N = P.scale(f32x8::splat(1.0 / s.r));
    let V = d.scale(f32x8::splat(-1.0));
    Some(Hit8 { mask, depth: front.select(near, far), d2: p2, N, P, V })
}
