//! Plane heightfields (z = base over a rectangle) in f32 lanes, as analytic spheres are:
//! in a frame at the rectangle's centre with the camera's axes (right, up, back), the hit
//! t = −(n·o)/(n·d) and P = o + t·d for eight rays at once. Where f32 could decide
//! differently from the f64 path — a hit within a rounding margin of the rectangle's edge
//! or of t = 0, or a plane seen nearly edge-on — the lane is intersected in f64 by the
//! f64 path's own code instead, so every lane hits or misses as it does there.
#![allow(non_snake_case)] // N, P, V as in the lecture.

use super::camera_axes;
use super::lanes::V3;
use super::shader::{Shader, f3};
use super::sphere::Hit8;
use super::traced::frame_origin;
use crate::camera::{Camera, Projection};
use crate::scene::{Object, Scene};
use crate::surface::{Heightfield, Ray};
use glam::DVec3;
use wide::f32x8;

use super::PowMethod;

/// f32's unit roundoff.
const EPS: f32 = f32::EPSILON * 0.5;
/// Margins in units of EPS × the block's scale: a generous bound of the rounding in t,
/// P = o + t·d and the edge tests.
const MARGIN: f32 = 64.0;
/// Planes seen more grazingly than this (|n·d|) are left to f64.
const MIN_FACING: f32 = 1e-3;
/// Planes whose centre is farther from the eye than this many half-diagonals are traced in
/// f64: a hit's position in f32 is only good to about ε·|eye − centre|/|n·d| there, which
/// at 3·10⁴ half-diagonals shows as a second level under a close light (the test
/// `a_plane_seen_from_far_away_within_one_level_of_the_f64_path`).
const NEAR: f64 = 100.0;

/// Whether the plane heightfield `hf` of `object` is near enough the eye to be intersected
/// in lanes.
#[must_use]
pub(super) fn near_enough(camera: &Camera, object: &Object, hf: &Heightfield) -> bool {
    let half = 0.5 * (hf.max() - hf.min());
    (camera.eye - frame_origin(&object.surface)).length() <= NEAR * half.length()
}

/// A plane heightfield in its frame, with the lights moved into it.
pub(super) struct PlaneF<'a> {
    pub shader: Shader,
    /// The surface, for lanes left to f64.
    surface: &'a Heightfield,
    /// The frame's origin (the rectangle's centre on the plane), world.
    origin: DVec3,
    /// World +z (the plane's normal) in camera axes.
    n: [f32; 3],
    /// World x and y axes in camera axes (to place a hit on the rectangle).
    x_axis: [f32; 3],
    y_axis: [f32; 3],
    /// Half the rectangle's sides.
    half: [f32; 2],
    /// The eye relative to the origin, in camera axes.
    eye: [f32; 3],
    /// Positions in a block are at most about this large (for the margins).
    scale: f32,
}

impl<'a> PlaneF<'a> {
    /// The plane of `object` (a heightfield of kind plane) in `scene`, whose image plane
    /// is `plane_size` across (world units, or tan units in perspective) at most.
    pub fn new(
        scene: &Scene,
        object: &'a Object,
        surface: &'a Heightfield,
        pow: PowMethod,
        plane_size: f64,
    ) -> Self {
        let camera = scene.camera;
        let axes = |v: DVec3| camera_axes(&camera, v);
        let origin = frame_origin(&object.surface);
        let half = 0.5 * (surface.max() - surface.min());
        let eye = axes(camera.eye - origin);
        let scale = eye.length() + half.length() + plane_size;
        PlaneF {
            shader: Shader::new(scene, &axes, origin, &object.material, pow),
            surface,
            origin,
            n: f3(axes(DVec3::Z)),
            x_axis: f3(axes(DVec3::X)),
            y_axis: f3(axes(DVec3::Y)),
            half: [half.x as f32, half.y as f32],
            eye: f3(eye),
            scale: scale as f32,
        }
    }

    /// Eight rays at image-plane x (lanes) and y, in camera axes: orthographic from the
    /// image plane along −back, perspective from the eye through (x, y, −1).
    fn rays(&self, camera: &Camera, x: f32x8, y: f32) -> (V3, V3) {
        let e = V3::splat(self.eye);
        match camera.projection {
            Projection::Orthographic { .. } => {
                let o = V3 { x: e.x + x, y: e.y + f32x8::splat(y), z: e.z };
                (o, V3::splat([0.0, 0.0, -1.0]))
            }
            Projection::Perspective { .. } => {
                let y = f32x8::splat(y);
                let inv = f32x8::ONE / (x * x + y * y + f32x8::ONE).sqrt();
                (e, V3 { x: x * inv, y: y * inv, z: -inv })
            }
        }
    }

    /// The plane's hits of a block of samples at image-plane x (lanes) and y; lanes left
    /// to f64 are intersected with `ray(lane)` ([`Heightfield::intersect`]). `None` if no
    /// lane hits.
    pub fn hits(
        &self,
        camera: &Camera,
        x: f32x8,
        y: f32,
        lanes: usize,
        ray: &impl Fn(usize) -> Ray,
    ) -> Option<Hit8> {
        let (o, d) = self.rays(camera, x, y);
        let n = V3::splat(self.n);
        let denom = n.dot(&d);
        let t = -n.dot(&o) / denom;
        let P = o.add(&d.scale(t));
        let (px, py) = (V3::splat(self.x_axis).dot(&P), V3::splat(self.y_axis).dot(&P));
        let (hx, hy) = (f32x8::splat(self.half[0]), f32x8::splat(self.half[1]));
        // Rounding of t grows as the plane turns edge-on: the margin grows with 1/|n·d|.
        let slack = f32x8::splat(MARGIN * EPS * self.scale) * (f32x8::ONE + f32x8::ONE / denom.abs());
        let inside_x = hx - px.abs();
        let inside_y = hy - py.abs();
        let hit = t.simd_gt(f32x8::ZERO) & inside_x.simd_ge(f32x8::ZERO) & inside_y.simd_ge(f32x8::ZERO);
        let sure = denom.abs().simd_ge(f32x8::splat(MIN_FACING))
            & (t.abs().simd_gt(slack))
            & (inside_x.abs().simd_gt(slack))
            & (inside_y.abs().simd_gt(slack));
        let used = (1u32 << lanes) - 1;
        let mut doubtful = !sure.to_bitmask() & used;
        let mut mask = (hit & sure).to_bitmask() & used;
        let V = d.scale(f32x8::splat(-1.0));
        if doubtful == 0 {
            return (mask != 0).then(|| Hit8 { mask: bits(mask), depth: t, d2: f32x8::ZERO, N: n, P, V });
        }
        // The doubtful lanes, as the f64 path decides them.
        let (mut depth, mut Pv, mut Vv) = (t.to_array(), lanes_of(&P), lanes_of(&V));
        while doubtful != 0 {
            let k = doubtful.trailing_zeros() as usize;
            doubtful &= doubtful - 1;
            let r = ray(k);
            let Some(h) = self.surface.intersect(&r) else { continue };
            mask |= 1 << k;
            depth[k] = h.t as f32;
            let axes = |v: DVec3| f3(camera_axes(camera, v));
            let (p, v) = (axes(h.point - self.origin), axes(camera.view_vector(h.point)));
            for axis in 0..3 {
                (Pv[axis][k], Vv[axis][k]) = (p[axis], v[axis]);
            }
        }
        (mask != 0).then(|| Hit8 {
            mask: bits(mask),
            depth: f32x8::new(depth),
            d2: f32x8::ZERO,
            N: n,
            P: V3::from_lanes(&Pv),
            V: V3::from_lanes(&Vv),
        })
    }
}

/// The lanes of a bit mask as an f32x8 mask (all bits set where set).
pub(super) fn bits(mask: u32) -> f32x8 {
    let on = f32::from_bits(u32::MAX);
    f32x8::new(std::array::from_fn(|k| if mask & (1 << k) != 0 { on } else { 0.0 }))
}

/// A V3's lanes as arrays, per axis.
pub(super) fn lanes_of(v: &V3) -> [[f32; 8]; 3] {
    [v.x.to_array(), v.y.to_array(), v.z.to_array()]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::ImageSettings;
    use crate::surface::{HeightKind, Surface};
    use crate::testutil::{bare_scene, object};
    use glam::DVec2;
    use std::cell::Cell;

    /// A scene of one plane heightfield over [−2, 1.5] × [−1.5, 2] at z = 0.25, seen from
    /// `elevation` degrees.
    fn scene(elevation: f64, projection: Projection) -> Scene {
        let e = elevation.to_radians();
        let eye = DVec3::new(0.7, -6.0 * e.cos(), 0.25 + 6.0 * e.sin());
        let camera = Camera::look_at(eye, DVec3::new(0.3, 0.0, 0.25), DVec3::Z, projection).unwrap();
        let hf = Heightfield::new(HeightKind::Plane, 0.25, DVec2::new(-2.0, -1.5), DVec2::new(1.5, 2.0));
        bare_scene(camera, ImageSettings::default(), vec![object(Surface::Heightfield(hf))])
    }

    /// Checks one block of 8 rays at image-plane x_first + k·step, y: every lane hits or
    /// misses as the f64 path's intersection does, at its t to f32 rounding. Returns how
    /// many lanes went to f64.
    fn check_block(
        plane: &PlaneF,
        camera: &Camera,
        hf: &Heightfield,
        x_first: f64,
        step: f64,
        y: f64,
    ) -> usize {
        let h = camera.projection.plane_height();
        let ray = |k: usize| camera.ray((x_first + k as f64 * step) / h, y / h, 1.0);
        let in_f64 = Cell::new(0);
        let counted = |k: usize| {
            in_f64.set(in_f64.get() + 1);
            ray(k)
        };
        let x = f32x8::new(std::array::from_fn(|k| (x_first + k as f64 * step) as f32));
        let got = plane.hits(camera, x, y as f32, 8, &counted);
        let (mask, depth) = got.map_or((0, [0.0; 8]), |g| (g.mask.to_bitmask(), g.depth.to_array()));
        for (k, &depth) in depth.iter().enumerate() {
            let want = hf.intersect(&ray(k));
            assert_eq!(mask & (1 << k) != 0, want.is_some(), "x {x_first} + {k}·{step}, y {y}");
            if let Some(w) = want {
                let t = f64::from(depth);
                assert!((t - w.t).abs() <= 1e-4 * w.t, "t {t} vs {}", w.t);
            }
        }
        in_f64.get()
    }

    /// Planes go to lanes when the eye is within 100 half-diagonals of their centre.
    #[test]
    fn near_planes_go_to_lanes_and_far_ones_to_f64() {
        let at = |distance: f64| {
            let s = scene(30.0, Projection::Perspective { fov_y: 0.5 });
            let Surface::Heightfield(hf) = &s.objects[0].surface else { unreachable!() };
            // The centre is (−0.25, 0.25, 0.25), the half-diagonal √(1.75² · 2) ≈ 2.47.
            let eye = DVec3::new(-0.25, 0.25, 0.25) + distance * DVec3::new(0.0, -0.6, 0.8);
            let camera =
                Camera::look_at(eye, DVec3::new(-0.25, 0.25, 0.25), DVec3::Z, s.camera.projection).unwrap();
            near_enough(&camera, &s.objects[0], hf)
        };
        assert!(at(10.0) && at(247.0));
        assert!(!at(248.0) && !at(1e5));
    }

    /// Blocks over the whole view, and blocks of rays a few f32 ulps apart straddling the
    /// rectangle's edges, under both projections and down to grazing views: every lane hits
    /// or misses as on the f64 path, and lanes go to f64 only near an edge or the horizon.
    #[test]
    fn lanes_hit_and_miss_as_the_f64_path_does() {
        let (mut lanes, mut in_f64, mut at_edges) = (0, 0, 0);
        for (elevation, projection) in [
            (50.0, Projection::Perspective { fov_y: 0.9 }),
            (3.0, Projection::Perspective { fov_y: 0.6 }),
            (0.3, Projection::Perspective { fov_y: 0.6 }),
            (35.0, Projection::Orthographic { view_height: 5.0 }),
            (2.0, Projection::Orthographic { view_height: 3.0 }),
        ] {
            let scene = scene(elevation, projection);
            let Surface::Heightfield(hf) = &scene.objects[0].surface else { unreachable!() };
            let camera = scene.camera;
            let h = projection.plane_height();
            let plane = PlaneF::new(&scene, &scene.objects[0], hf, PowMethod::Fast, h);
            let step = h / 640.0;
            for j in 0..240 {
                let y = h * (0.5 - (f64::from(j) + 0.5) / 240.0);
                for b in 0..80 {
                    let x_first = h * ((f64::from(b) * 8.0 + 0.5) / 640.0 - 0.5);
                    in_f64 += check_block(&plane, &camera, hf, x_first, step, y);
                    lanes += 8;
                }
            }
            // Points on the four edges, seen through lanes 10⁻⁷ of the view apart.
            for i in 0..200 {
                let s = f64::from(i) / 199.0;
                let edges = [
                    (-2.0, -1.5 + 3.5 * s),
                    (1.5, -1.5 + 3.5 * s),
                    (-2.0 + 3.5 * s, -1.5),
                    (-2.0 + 3.5 * s, 2.0),
                ];
                for (ex, ey) in edges {
                    let p = DVec3::new(ex, ey, 0.25);
                    let Some(px) = camera.project(p, 1000.0, 1000.0) else { continue };
                    let (x, y) = (h * (px.x / 1000.0 - 0.5), h * (0.5 - px.y / 1000.0));
                    let fine = 1e-7 * h;
                    check_block(&plane, &camera, hf, x - 3.5 * fine, fine, y);
                    at_edges += 1;
                }
            }
        }
        assert!(lanes > 300_000 && at_edges > 1000, "{lanes} lanes, {at_edges} edge blocks");
        assert!(in_f64 * 20 < lanes, "{in_f64} of {lanes} lanes in f64");
    }
}
