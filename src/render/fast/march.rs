//! Bumps, waves and heightmaps marched in f32 lanes, a block of eight camera rays at a
//! time, in a frame at the middle of the bounding box with the world's axes, by the f64
//! march's own rules with rounding margins: f(s) = z(s) − h(x(s), y(s)) from where each ray
//! enters the box; steps that cannot pass a root (the larger of the Lipschitz step
//! (|f| − E)/(|d_z| + K·|d_xy|) and the first zero of the Taylor lower bound); a step to
//! where the Taylor upper bound reaches 0 while f surely still falls (exactly one root lies
//! before it); then Newton's method inside that bracket. E bounds the rounding of f in f32
//! and E′ that of f′, so a sign or a bound that f32 states holds for the exact f too.
//!
//! The bounds are as tight as is cheap: for waves, per ray (Σ A·|κ·d| and Σ A·(κ·d)²);
//! for bumps and heightmaps, from the grid cells under the block's paths, whose height
//! bounds also shorten the paths ([`MarchF::narrow`]). A bump negligible wherever a block's
//! lanes are is left out of that evaluation; a heightmap's patch is gathered per lane.
//!
//! A lane that f32 cannot decide — a ray entering within E of the surface, a safe step
//! below the f64 march's floor (where that march would step over what it cannot
//! resolve), a hit where the ray is nearly tangent to the surface or near the domain's
//! edge, or more than [`MAX_EVALUATIONS`] evaluations — is intersected by the f64 path's
//! own code instead.
#![allow(non_snake_case)] // N as in the lecture.

use super::lanes::{Axes, V3};
use super::plane::{bits, lanes_of, near_enough};
use super::pow::{PowMethod, fast_exp2};
use super::shader::{Shader, f3};
use super::sphere::Hit8;
use super::traced::frame_origin;
use crate::camera::Camera;
use crate::scene::{Object, Scene};
use crate::surface::{FLOOR_STEPS, HeightKind, Heightfield, Normals, Ray};
use glam::{DVec2, DVec3};
use std::f64::consts::TAU;
use wide::f32x8;

/// f32's unit roundoff.
const EPS: f32 = f32::EPSILON * 0.5;
/// The rounding margins E and E′, in units of EPS × the sizes that enter f and f′: a
/// generous bound of the rounding of p = o + s·d, of the terms of h and of their sums.
const MARGIN: f32 = 64.0;
/// Evaluations a block may take before its undecided lanes go to f64.
const MAX_EVALUATIONS: usize = 48;
/// A hit is taken in f32 where |f′| is at least this share of its bound |d_z| + K·|d_xy|
/// (the ray not nearly tangent to the surface, so rounding cannot move the hit far).
const MIN_CROSSING_SLOPE: f32 = 0.02;
/// Safe steps are shortened, and crossing steps lengthened, by this share: more than the
/// rounding of the step itself.
const STEP_SLACK: f32 = 1e-5;

/// One Gaussian bump h·exp(k·|p − c|²) = h·2^(k₂·|p − c|²) in the frame, k = −1/(2w²),
/// k₂ = k·log₂e; where the exponent is below `cut` in all lanes, it is left out.
#[derive(Clone, Copy, Debug)]
struct BumpF {
    cx: f32,
    cy: f32,
    height: f32,
    k: f32,
    k2: f32,
    cut: f32,
}

/// One wave A·sin(κ·p + φ) in the frame, κ = 2π/λ · direction.
#[derive(Clone, Copy, Debug)]
struct WaveF {
    kx: f32,
    ky: f32,
    phase: f32,
    amplitude: f32,
}

/// A heightmap's bicubic patches in the frame: grid coordinates
/// (gx, gy) = ((x + half_x)·sx, (half_y − y)·sy), and per patch c[a][b] at 4a + b of
/// Σ c[a][b]·tx^a·ty^b (the heightfield's own, rounded to f32 as they are gathered: no
/// copy of them per render).
struct PatchesF<'a> {
    cols: usize,
    rows: usize,
    coefficients: &'a [[f64; 16]],
    half: [f32; 2],
    sx: f32,
    sy: f32,
}

/// What h is in the frame.
enum Terms<'a> {
    Bumps(Vec<BumpF>),
    Waves(Vec<WaveF>),
    Patches(PatchesF<'a>),
}

/// The patches a block's lanes were last evaluated on, gathered: a march's evaluations
/// often stay on a lane's patch (Newton's steps always nearly do).
struct Gathered {
    index: [usize; 8],
    c: [[f32; 8]; 16],
}

impl Default for Gathered {
    fn default() -> Self {
        Gathered { index: [usize::MAX; 8], c: [[0.0; 8]; 16] }
    }
}

impl PatchesF<'_> {
    /// h − base and ∇h at p: each lane's patch gathered (where it is not the one gathered
    /// last), then Horner's rule in lanes (as [`crate::surface::Heightfield`] evaluates its
    /// bicubic).
    fn height(&self, p: &V3, gathered: &mut Gathered) -> Height {
        let gx = (p.x + f32x8::splat(self.half[0])) * f32x8::splat(self.sx);
        let gy = (f32x8::splat(self.half[1]) - p.y) * f32x8::splat(self.sy);
        let (gxa, gya) = (gx.to_array(), gy.to_array());
        let (mut tx, mut ty) = ([0f32; 8], [0f32; 8]);
        for k in 0..8 {
            // Truncation is the floor here (negatives and NaN become 0).
            let col = (gxa[k].max(0.0) as usize).min(self.cols - 1);
            let row = (gya[k].max(0.0) as usize).min(self.rows - 1);
            let index = row * self.cols + col;
            if gathered.index[k] != index {
                gathered.index[k] = index;
                for (lanes, value) in gathered.c.iter_mut().zip(&self.coefficients[index]) {
                    lanes[k] = *value as f32;
                }
            }
            (tx[k], ty[k]) = (gxa[k] - col as f32, gya[k] - row as f32);
        }
        let c = &gathered.c;
        let (tx, ty) = (f32x8::new(tx), f32x8::new(ty));
        let c = c.map(f32x8::new);
        let (two, three) = (f32x8::splat(2.0), f32x8::splat(3.0));
        let r: [f32x8; 4] =
            std::array::from_fn(|b| ((c[12 + b] * tx + c[8 + b]) * tx + c[4 + b]) * tx + c[b]);
        let dr: [f32x8; 4] =
            std::array::from_fn(|b| (three * c[12 + b] * tx + two * c[8 + b]) * tx + c[4 + b]);
        let h = ((r[3] * ty + r[2]) * ty + r[1]) * ty + r[0];
        let hx = ((dr[3] * ty + dr[2]) * ty + dr[1]) * ty + dr[0];
        let hy = (three * r[3] * ty + two * r[2]) * ty + r[1];
        Height { h, gx: hx * f32x8::splat(self.sx), gy: -hy * f32x8::splat(self.sy) }
    }
}

/// A bumps, waves or heightmap heightfield ready to be marched in lanes, in a frame at the
/// middle of its box with the world's axes, with the lights moved into it.
pub(super) struct MarchF<'a> {
    pub shader: Shader,
    /// The surface, for lanes left to f64.
    hf: &'a Heightfield,
    origin: DVec3,
    terms: Terms<'a>,
    /// The base height in the frame.
    base: f32,
    /// K ≥ |∇h| and M ≥ ‖∇²h‖ over the domain.
    K: f32,
    M: f32,
    /// E and E′: bounds of the rounding of f and of f′ in f32.
    e_f: f32,
    e_df: f32,
    /// Newton steps shorter than this (in t) end the refinement.
    tolerance: f32,
    /// The bounding box in the frame: its upper corner (the lower one is −`top` in x and
    /// y, `bottom` in z).
    top: [f32; 3],
    bottom: f32,
    /// The eye relative to the origin and the camera's axes (the frame's axes are the
    /// world's).
    eye: [f32; 3],
    axes: Axes,
    /// A bound of the rounding of the box's entry and exit and of a hit's position: hits
    /// this close to the domain's edges are left to f64.
    slack: f32,
}

/// h − base and ∇h at eight points.
struct Height {
    h: f32x8,
    gx: f32x8,
    gy: f32x8,
}

impl<'a> MarchF<'a> {
    /// The heightfield `hf` of `object` in `scene`, whose image plane is `plane_size`
    /// across (world units, or tan units in perspective) at most, if it is marched in
    /// lanes: bumps, waves or a heightmap kept as patches, with analytic normals, the eye
    /// near enough ([`near_enough`]).
    #[must_use]
    pub fn new(
        scene: &Scene,
        object: &'a Object,
        hf: &'a Heightfield,
        pow: PowMethod,
        plane_size: f64,
    ) -> Option<MarchF<'a>> {
        let camera = scene.camera;
        if hf.normals() != Normals::Analytic || !near_enough(&camera, object, hf) {
            return None;
        }
        let origin = frame_origin(&object.surface);
        let at = origin.truncate();
        let (mut terms, size) = match hf.kind() {
            HeightKind::Bumps(bumps) => {
                let f = bumps
                    .iter()
                    .map(|b| {
                        let c = b.center - at;
                        BumpF {
                            cx: c.x as f32,
                            cy: c.y as f32,
                            height: b.height as f32,
                            k: (-0.5 / (b.width * b.width)) as f32,
                            k2: (-0.5 / (b.width * b.width) * std::f64::consts::LOG2_E) as f32,
                            cut: f32::NEG_INFINITY,
                        }
                    })
                    .collect();
                (Terms::Bumps(f), bumps.iter().map(|b| b.height.abs()).sum::<f64>())
            }
            HeightKind::Waves(waves) => {
                let f: Vec<WaveF> = waves
                    .iter()
                    .map(|w| {
                        let k = TAU / w.wavelength * w.direction;
                        // κ·(p + at) + φ = κ·p + (κ·at + φ), the constant reduced to [−π, π].
                        let phase = (k.dot(at) + w.phase).rem_euclid(TAU);
                        let phase = if phase > std::f64::consts::PI { phase - TAU } else { phase };
                        WaveF {
                            kx: k.x as f32,
                            ky: k.y as f32,
                            phase: phase as f32,
                            amplitude: w.amplitude as f32,
                        }
                    })
                    .collect();
                // Each term's rounding grows with its argument |κ·p| + |φ| ≤ |κ|·R + π.
                let r = half_diagonal(hf);
                let size = waves
                    .iter()
                    .map(|w| w.amplitude.abs() * (2.0 + TAU / w.wavelength * r + TAU))
                    .sum::<f64>();
                (Terms::Waves(f), size)
            }
            HeightKind::Image(map) => {
                let patches = hf.patches()?;
                let ((cols, rows), c) = (patches.cells, patches.coefficients);
                let (half, size) = (0.5 * (hf.max() - hf.min()), hf.max() - hf.min());
                let patches = PatchesF {
                    cols,
                    rows,
                    coefficients: c,
                    half: [half.x as f32, half.y as f32],
                    sx: ((map.width - 1) as f64 / size.x) as f32,
                    sy: ((map.height - 1) as f64 / size.y) as f32,
                };
                // Horner's rule rounds at most about Σ|c| times the unit roundoff per step.
                let most = c.iter().map(|p| p.iter().map(|c| c.abs()).sum::<f64>()).fold(0.0, f64::max);
                (Terms::Patches(patches), 4.0 * most)
            }
            HeightKind::Plane => return None,
        };
        let K = hf.lipschitz();
        let M = hf.curvature()?;
        let R = half_diagonal(hf);
        let base = hf.base() - origin.z;
        let mut e_f = f64::from(MARGIN * EPS) * (R * (1.0 + 2.0 * K) + base.abs() + 2.0 * size);
        let mut e_df = f64::from(MARGIN * EPS) * (1.0 + 2.0 * K + 2.0 * M * R);
        if let (Terms::Bumps(f), HeightKind::Bumps(bumps)) = (&mut terms, hf.kind()) {
            // Bumps whose value and slope are below a quarter of the margins over all of it
            // (shared by all of them) are left out where a block is: the margins grow by that.
            let n = bumps.len() as f64;
            for (f, b) in f.iter_mut().zip(bumps) {
                f.cut = negligible_exponent(b, e_f / (4.0 * n), e_df / (4.0 * n)) as f32;
            }
            (e_f, e_df) = (1.25 * e_f, 1.25 * e_df);
        }
        let (lo, hi) = hf.z_range();
        let half = 0.5 * (hf.max() - hf.min());
        let eye = camera.eye - origin;
        // Entry and exit are rounded at up to |o| + |t·d| ≤ 2·(|eye| + R + plane size).
        let slack = f64::from(MARGIN * EPS) * 4.0 * (eye.length() + R + plane_size);
        Some(MarchF {
            shader: Shader::new(scene, &|v| v, origin, &object.material, pow),
            hf,
            origin,
            terms,
            base: base as f32,
            K: (K * (1.0 + 1e-6)) as f32,
            M: (M * (1.0 + 1e-6)) as f32,
            e_f: e_f as f32,
            e_df: e_df as f32,
            tolerance: (1e-6 * R) as f32,
            top: [half.x as f32, half.y as f32, (hi - origin.z) as f32],
            bottom: (lo - origin.z) as f32,
            eye: f3(eye),
            axes: Axes::of(&camera),
            slack: slack as f32,
        })
    }

    /// h − base and ∇h at p (frame coordinates).
    fn height(&self, p: &V3, gathered: &mut Gathered) -> Height {
        let (mut h, mut gx, mut gy) = (f32x8::ZERO, f32x8::ZERO, f32x8::ZERO);
        match &self.terms {
            Terms::Bumps(bumps) => {
                for b in bumps {
                    let dx = p.x - f32x8::splat(b.cx);
                    let dy = p.y - f32x8::splat(b.cy);
                    let y = f32x8::splat(b.k2) * (dx * dx + dy * dy);
                    if y.simd_gt(f32x8::splat(b.cut)).none() {
                        continue;
                    }
                    let e = f32x8::splat(b.height) * fast_exp2(y);
                    h += e;
                    let w = f32x8::splat(2.0 * b.k) * e;
                    gx += w * dx;
                    gy += w * dy;
                }
            }
            Terms::Waves(waves) => {
                for w in waves {
                    let arg = f32x8::splat(w.kx) * p.x + f32x8::splat(w.ky) * p.y + f32x8::splat(w.phase);
                    let (sin, cos) = arg.sin_cos();
                    let a = f32x8::splat(w.amplitude);
                    h += a * sin;
                    let c = a * cos;
                    gx += c * f32x8::splat(w.kx);
                    gy += c * f32x8::splat(w.ky);
                }
            }
            Terms::Patches(m) => return m.height(p, gathered),
        }
        Height { h, gx, gy }
    }

    /// What one evaluation of h costs in work units, per lane.
    fn terms(&self) -> u64 {
        match &self.terms {
            Terms::Bumps(b) => b.len() as u64,
            Terms::Waves(w) => w.len() as u64,
            Terms::Patches(_) => 16,
        }
    }

    /// The heightfield's hits of a block of samples at image-plane x (lanes) and y; lanes
    /// left to f64 are intersected with `ray(lane)` ([`Heightfield::intersect`]). `None`
    /// if no lane hits.
    pub fn hits(
        &self,
        camera: &Camera,
        x: f32x8,
        y: f32,
        lanes: usize,
        ray: &impl Fn(usize) -> Ray,
    ) -> Option<Hit8> {
        let (o, d) = self.axes.rays(camera.projection, self.eye, x, y);
        self.hits_of(&o, &d, lanes, camera, ray)
    }

    /// The hits of the first `lanes` rays o + t·d (frame coordinates): see [`MarchF::hits`].
    fn hits_of(
        &self,
        o: &V3,
        d: &V3,
        lanes: usize,
        camera: &Camera,
        ray: &impl Fn(usize) -> Ray,
    ) -> Option<Hit8> {
        let used = (1u32 << lanes) - 1;
        let inv = V3 { x: reciprocal(d.x), y: reciprocal(d.y), z: reciprocal(d.z) };
        let (t0, t1) = self.clip(o, &inv);
        // The interval widened by the slack, so that it holds the f64 path's.
        let slack = f32x8::splat(self.slack);
        let t0 = (t0 - slack).max(f32x8::ZERO);
        let t1 = t1 + slack;
        let live = t0.simd_le(t1) & bits(used);
        if live.to_bitmask() & used == 0 {
            return None;
        }
        // The f64 march's floor on a step, from its path through the whole box.
        let floor = (t1 - t0).max(f32x8::ZERO) * f32x8::splat((1.0 / FLOOR_STEPS) as f32);
        let (t0, t1, bounds) = self.narrow(o, d, &inv, t0, t1, live);
        let entry = o.add(&d.scale(t0));
        let out = self.march(&entry, d, (t1 - t0).max(f32x8::ZERO), live, floor, bounds);
        let t = t0 + out.s;
        let P = o.add(&d.scale(t));
        // A hit this close to the domain's edges may be in or out on the f64 path.
        let inside = (f32x8::splat(self.top[0] - self.slack) - P.x.abs()).simd_gt(f32x8::ZERO)
            & (f32x8::splat(self.top[1] - self.slack) - P.y.abs()).simd_gt(f32x8::ZERO);
        let hit = out.hit & inside;
        let mut mask = hit.to_bitmask() & used;
        let mut undecided = live.to_bitmask() & !(hit | out.miss).to_bitmask() & used;
        let N = V3 { x: -out.gx, y: -out.gy, z: f32x8::ONE }.normalized();
        let V = d.scale(f32x8::splat(-1.0));
        if undecided == 0 {
            return (mask != 0).then(|| Hit8 { mask: bits(mask), depth: t, d2: f32x8::ZERO, N, P, V });
        }
        // The undecided lanes, as the f64 path decides them.
        let (mut depth, mut Nv, mut Pv, mut Vv) = (t.to_array(), lanes_of(&N), lanes_of(&P), lanes_of(&V));
        while undecided != 0 {
            let k = undecided.trailing_zeros() as usize;
            undecided &= undecided - 1;
            let Some(h) = self.hf.intersect(&ray(k)) else { continue };
            mask |= 1 << k;
            depth[k] = h.t as f32;
            let (n, p, v) = (f3(h.normal), f3(h.point - self.origin), f3(camera.view_vector(h.point)));
            for axis in 0..3 {
                (Nv[axis][k], Pv[axis][k], Vv[axis][k]) = (n[axis], p[axis], v[axis]);
            }
        }
        (mask != 0).then(|| Hit8 {
            mask: bits(mask),
            depth: f32x8::new(depth),
            d2: f32x8::ZERO,
            N: V3::from_lanes(&Nv),
            P: V3::from_lanes(&Pv),
            V: V3::from_lanes(&Vv),
        })
    }

    /// The lanes' paths [t0, t1] through the box narrowed to where they can meet the
    /// surface, and the bounds [K, M] to march them with: from the grid's cells (or blocks
    /// of cells) under the rectangle that holds every live lane's path (for waves, the
    /// paths and the domain's bounds as they are).
    fn narrow(
        &self,
        o: &V3,
        d: &V3,
        inv: &V3,
        t0: f32x8,
        t1: f32x8,
        live: f32x8,
    ) -> (f32x8, f32x8, [f32; 2]) {
        let global = (t0, t1, [self.K, self.M]);
        // A wave's cells bound it about as the whole domain does: nothing to gain there.
        if matches!(self.terms, Terms::Waves(_)) {
            return global;
        }
        let (p0, p1) = (o.add(&d.scale(t0)), o.add(&d.scale(t1)));
        // The rectangle of the live lanes' paths (the others at ±∞ drop out).
        let (inf, ninf) = (f32x8::splat(f32::INFINITY), f32x8::splat(f32::NEG_INFINITY));
        let lowest = |a: f32x8, b: f32x8| {
            let m = live.select(a.fast_min(b), inf).to_array();
            m.into_iter().fold(f32::INFINITY, |low, x| if x < low { x } else { low })
        };
        let highest = |a: f32x8, b: f32x8| {
            let m = live.select(a.fast_max(b), ninf).to_array();
            m.into_iter().fold(f32::NEG_INFINITY, |high, x| if x > high { x } else { high })
        };
        let slack = f64::from(self.slack);
        let at = self.origin.truncate();
        let lo = DVec2::new(f64::from(lowest(p0.x, p1.x)), f64::from(lowest(p0.y, p1.y))) + at - slack;
        let hi = DVec2::new(f64::from(highest(p0.x, p1.x)), f64::from(highest(p0.y, p1.y))) + at + slack;
        let Some(b) = self.hf.bounds_over(lo, hi) else { return global };
        // The z slab of those bounds, widened by twice the margin of f (so that a ray
        // entering through its top is surely above the surface) and by the slack as the box is.
        let widen = 2.0 * f64::from(self.e_f);
        let (z_lo, z_hi) = ((b.lo - widen - self.origin.z) as f32, (b.hi + widen - self.origin.z) as f32);
        let (enter, leave) = slab(o.z, inv.z, z_lo, z_hi);
        let slack = f32x8::splat(self.slack);
        let t0 = t0.fast_max(enter - slack);
        let t1 = t1.fast_min(leave + slack);
        (t0, t1, [(b.k * (1.0 + 1e-6)) as f32, (b.m * (1.0 + 1e-6)) as f32])
    }

    /// Where the rays o + t·d (1/d = `inv`) enter and leave the bounding box (t0 > t1
    /// where they miss it), t ≥ 0.
    fn clip(&self, o: &V3, inv: &V3) -> (f32x8, f32x8) {
        let (mut t0, mut t1) = (f32x8::ZERO, f32x8::splat(f32::INFINITY));
        let bounds = [(-self.top[0], self.top[0]), (-self.top[1], self.top[1]), (self.bottom, self.top[2])];
        for ((lo, hi), (o, inv)) in bounds.into_iter().zip([(o.x, inv.x), (o.y, inv.y), (o.z, inv.z)]) {
            let (enter, leave) = slab(o, inv, lo, hi);
            t0 = t0.fast_max(enter);
            t1 = t1.fast_min(leave);
        }
        (t0, t1)
    }

    /// The march of eight rays p = o + s·d, s ∈ [0, len], in the lanes `live` (a mask).
    fn march(&self, o: &V3, d: &V3, len: f32x8, live: f32x8, floor: f32x8, bounds: [f32; 2]) -> Lanes {
        let zero = f32x8::ZERO;
        let (e_f, e_df) = (f32x8::splat(self.e_f), f32x8::splat(self.e_df));
        let d_xy = (d.x * d.x + d.y * d.y).sqrt();
        // |f′| ≤ |d_z| + K·|d_xy| and |f″| ≤ M·|d_xy|².
        let [K, M] = bounds;
        let (slope, curvature) = match &self.terms {
            // Along a ray, a wave A·sin(κ·p + φ) has slope A·(κ·d)·cos and curvature
            // A·(κ·d)²·sin: bounds per ray, the tighter the more the ray runs along the crests.
            Terms::Waves(waves) => waves.iter().fold((d.z.abs(), zero), |(k, m), w| {
                let along = (f32x8::splat(w.kx) * d.x + f32x8::splat(w.ky) * d.y).abs();
                let a = f32x8::splat(w.amplitude.abs() * (1.0 + 1e-5));
                (k + a * along, m + a * along * along)
            }),
            _ => (d.z.abs() + f32x8::splat(K) * d_xy, f32x8::splat(M) * d_xy * d_xy),
        };
        let curvature = curvature.max(f32x8::splat(1e-30));
        let (inv_slope, inv_curvature) = (f32x8::ONE / slope, f32x8::ONE / curvature);
        let min_crossing = slope * f32x8::splat(MIN_CROSSING_SLOPE);
        let tolerance = f32x8::splat(self.tolerance);
        let two = f32x8::splat(2.0);

        let mut out = Lanes { hit: zero, miss: zero, s: zero, gx: zero, gy: zero };
        // Masks of the lanes still marching, of those refining a bracket [a, b] of exactly
        // one root, and of those whose last step was a crossing one.
        let (mut marching, mut refining, mut crossed) = (zero, zero, zero);
        // The sign of f where the ray entered.
        let mut sign = f32x8::ONE;
        let (mut s, mut a, mut b) = (zero, zero, zero);
        let mut evaluations = 0;
        let mut gathered = Gathered::default();
        for evaluation in 0..MAX_EVALUATIONS {
            evaluations += 1;
            let p = o.add(&d.scale(s));
            let height = self.height(&p, &mut gathered);
            let f = p.z - f32x8::splat(self.base) - height.h;
            let df = d.z - (height.gx * d.x + height.gy * d.y);
            if evaluation == 0 {
                sign = f.simd_lt(zero).select(-f32x8::ONE, f32x8::ONE);
                // Entering within rounding of the surface: undecided.
                marching = live & f.abs().simd_gt(e_f);
            }
            let (g, dg) = (sign * f, sign * df);

            let q = g / dg;
            let newton = s - q;

            // After a crossing step the upper bound says f changed sign, whatever f32 finds:
            // exactly one root since the last point, f monotone in between: the lane refines
            // that bracket. In a bracket, Newton's step goes inside it (else to its middle)
            // and the bracket narrows where f32 knows the sign.
            let landed = marching & crossed;
            marching &= !landed;
            refining |= landed;
            b = landed.select(s, b);
            a = (refining & g.simd_gt(e_f)).select(s, a);
            b = (refining & g.simd_lt(-e_f)).select(s, b);
            // The root is Newton's point once the step is within the tolerance (∇h, taken
            // at s, is then that at the root to M·tolerance).
            let converged = q.abs().simd_le(tolerance);
            // A hit where f′ is steep enough for rounding not to move the root far; the
            // others are undecided.
            let done = refining & converged;
            let hit = done & dg.abs().simd_ge(min_crossing);
            out.hit |= hit;
            out.s = hit.select(newton, out.s);
            out.gx = hit.select(height.gx, out.gx);
            out.gy = hit.select(height.gy, out.gy);
            refining &= !done;

            // Marching lanes: within rounding of the surface (or across it) without a
            // crossing step, f32 cannot tell whether the ray touches it: undecided. At the
            // end of the box: a miss.
            marching &= g.simd_gt(e_f);
            let end = marching & s.simd_ge(len);
            out.miss |= end;
            marching &= !end;
            a = marching.select(s, a);

            // The steps: the safe one (Lipschitz or Taylor lower bound), or the crossing one
            // to where the Taylor upper bound reaches 0 while f′ < 0 surely.
            // (No lane's values are NaN here: plain min and max.)
            let g_lo = (g - e_f).fast_max(zero);
            let (dg_lo, g_hi, dg_hi) = (dg - e_df, g + e_f, dg + e_df);
            let lipschitz = g_lo * inv_slope;
            let root = (dg_lo * dg_lo + two * curvature * g_lo).sqrt();
            let taylor =
                dg_lo.simd_ge(zero).select((dg_lo + root) * inv_curvature, two * g_lo / (root - dg_lo));
            let safe = lipschitz.fast_max(taylor) * f32x8::splat(1.0 - STEP_SLACK);
            let discriminant = dg_hi * dg_hi - two * curvature * g_hi;
            let crossing =
                f32x8::splat(2.0 * (1.0 + STEP_SLACK)) * g_hi / (discriminant.fast_max(zero).sqrt() - dg_hi);
            crossed =
                marching & dg_hi.simd_lt(zero) & discriminant.simd_ge(zero) & (s + crossing).simd_le(len);
            // A safe step below the f64 march's floor: that march would take the floor step
            // here, which f32 does not follow: undecided.
            let stepping = marching & !crossed & safe.simd_ge(floor);
            marching = crossed | stepping;

            let next = crossed.select(s + crossing, (s + safe).fast_min(len));
            let bracketed = newton.simd_gt(a) & newton.simd_lt(b);
            let next = refining.select(bracketed.select(newton, (a + b) * f32x8::splat(0.5)), next);
            if !(marching | refining).any() {
                break;
            }
            s = next;
        }
        let lanes = live.to_bitmask().count_ones();
        crate::limits::work::charge(evaluations * self.terms() * u64::from(lanes));
        out
    }
}

/// How the lanes' marches ended: masks of hits and of misses (the other live lanes are
/// left to f64), and per hit lane the root s from the entry and ∇h there.
struct Lanes {
    hit: f32x8,
    miss: f32x8,
    s: f32x8,
    gx: f32x8,
    gy: f32x8,
}

/// The exponent y of a bump h·2^y (y = k₂·r²) below which its value |h|·2^y is within
/// `value` and its slope |h|·2|k|·r·2^y within `slope`: where r ≥ w, both fall as r grows.
fn negligible_exponent(b: &crate::surface::Bump, value: f64, slope: f64) -> f64 {
    let h = b.height.abs();
    let k = 0.5 / (b.width * b.width);
    let k2 = k * std::f64::consts::LOG2_E;
    // r ≥ w: y ≤ −k₂·w² = −½·log₂e.
    let mut y = (value / h).log2().min(-0.5 * std::f64::consts::LOG2_E);
    while h * 2.0 * k * (y / -k2).sqrt() * y.exp2() > slope {
        y -= 0.5;
    }
    // f32 rounding of y itself: a step further out.
    y - 1.0
}

/// 1/d, with |d| kept at 10⁻³⁰ or more (its sign kept): a direction along a slab then
/// gives ±∞ for both of its planes (also on a face), never NaN.
fn reciprocal(d: f32x8) -> f32x8 {
    let tiny = f32x8::splat(1e-30);
    f32x8::ONE / d.abs().simd_lt(tiny).select(d.simd_lt(f32x8::ZERO).select(-tiny, tiny), d)
}

/// Where the rays x = o + t·d (1/d = `inv`) enter and leave the slab lo ≤ x ≤ hi.
fn slab(o: f32x8, inv: f32x8, lo: f32, hi: f32) -> (f32x8, f32x8) {
    let (a, b) = ((f32x8::splat(lo) - o) * inv, (f32x8::splat(hi) - o) * inv);
    (a.fast_min(b), a.fast_max(b))
}

/// Half the diagonal of the heightfield's bounding box: points of it are at most this far
/// from the frame's origin.
fn half_diagonal(hf: &Heightfield) -> f64 {
    let (lo, hi) = hf.z_range();
    0.5 * (hf.max() - hf.min()).extend(hi - lo).length() * 1.01
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Projection;
    use crate::scene::ImageSettings;
    use crate::surface::{Bump, Surface, Wave};
    use crate::testutil::{bare_scene, object};
    use glam::DVec2;
    use std::cell::Cell;

    /// The grazing waves of `benches/scenes/grazing-waves.toml`.
    fn waves() -> Heightfield {
        let waves = vec![
            Wave {
                amplitude: 0.12,
                wavelength: 1.6,
                direction: DVec2::new(1.0, 0.2).normalize(),
                phase: 0.0,
            },
            Wave {
                amplitude: 0.06,
                wavelength: 0.7,
                direction: DVec2::new(0.3, 1.0).normalize(),
                phase: 40f64.to_radians(),
            },
        ];
        Heightfield::new(HeightKind::Waves(waves), 0.0, DVec2::splat(-4.0), DVec2::splat(4.0))
    }

    /// The bumps of `scenes/bumps.toml`.
    fn bumps() -> Heightfield {
        let b = |x, y, height, width| Bump { center: DVec2::new(x, y), height, width };
        let bumps = vec![
            b(0.0, 0.0, 0.8, 0.6),
            b(-1.6, 1.0, 0.5, 0.45),
            b(1.5, 0.8, 0.6, 0.5),
            b(0.8, -1.5, -0.3, 0.5),
        ];
        Heightfield::new(HeightKind::Bumps(bumps), 0.0, DVec2::splat(-3.0), DVec2::splat(3.0))
    }

    /// A 9 × 7 heightmap of `tests/integration/fast_paths.rs`, on [−2, 2]².
    fn heightmap() -> Heightfield {
        let samples = (0..63)
            .map(|i| ((i % 9) as f32 * 0.7).sin().abs() * ((i / 9) as f32 * 0.9).cos().abs())
            .collect();
        let map = crate::surface::HeightMap { width: 9, height: 7, samples, scale: 0.4 };
        Heightfield::new(HeightKind::Image(map), 0.1, DVec2::splat(-2.0), DVec2::splat(2.0))
    }

    /// `hf` alone, seen from `eye` towards `target`.
    fn scene(hf: Heightfield, eye: DVec3, target: DVec3, projection: Projection) -> Scene {
        let camera = Camera::look_at(eye, target, DVec3::Z, projection).unwrap();
        bare_scene(camera, ImageSettings::default(), vec![object(Surface::Heightfield(hf))])
    }

    /// Over n × n rays of the view, 8 to a block, every lane hits or misses as the f64
    /// march does: the largest differences in t and N, the hits, and the lanes left to f64.
    fn compare(scene: &Scene, n: usize) -> (f64, f64, usize, usize) {
        let Surface::Heightfield(hf) = &scene.objects[0].surface else { unreachable!() };
        let camera = scene.camera;
        let h = camera.projection.plane_height();
        let march = MarchF::new(scene, &scene.objects[0], hf, PowMethod::Fast, h).unwrap();
        let (mut dt, mut dn, mut hits) = (0f64, 0f64, 0);
        let in_f64 = Cell::new(0);
        let step = h / n as f64;
        for j in 0..n {
            let y = h * (0.5 - (j as f64 + 0.5) / n as f64);
            for b in 0..n / 8 {
                let x_first = h * ((b as f64 * 8.0 + 0.5) / n as f64 - 0.5);
                let ray = |k: usize| camera.ray((x_first + k as f64 * step) / h, y / h, 1.0);
                let counted = |k: usize| {
                    in_f64.set(in_f64.get() + 1);
                    ray(k)
                };
                let x = f32x8::new(std::array::from_fn(|k| (x_first + k as f64 * step) as f32));
                let got = march.hits(&camera, x, y as f32, 8, &counted);
                let mask = got.as_ref().map_or(0, |g| g.mask.to_bitmask());
                for k in 0..8 {
                    let want = hf.intersect(&ray(k));
                    assert_eq!(mask & (1 << k) != 0, want.is_some(), "x {x_first} + {k}·{step}, y {y}");
                    let (Some(w), Some(g)) = (want, got.as_ref()) else { continue };
                    hits += 1;
                    dt = dt.max((f64::from(g.depth.to_array()[k]) - w.t).abs());
                    let n = DVec3::new(
                        f64::from(g.N.x.to_array()[k]),
                        f64::from(g.N.y.to_array()[k]),
                        f64::from(g.N.z.to_array()[k]),
                    );
                    dn = dn.max((n - w.normal).length());
                }
            }
        }
        (dt, dn, hits, in_f64.get())
    }

    /// At 256², t within 10⁻⁵ and N within 10⁻⁴ of the f64 march's, over `hits` hits at
    /// least, of which at most 1 in `share` left to f64.
    fn agrees(scene: &Scene, hits: usize, share: usize) {
        let (dt, dn, got, in_f64) = compare(scene, 256);
        eprintln!("{got} hits, {in_f64} left to f64, t within {dt:e}, N within {dn:e}");
        assert!(dt < 1e-5 && dn < 1e-4, "t within {dt:e}, N within {dn:e}");
        assert!(got > hits && in_f64 < got / share, "{in_f64} of {got} in f64");
    }

    /// Grazing waves in perspective and orthographically: the same hits as the f64 march
    /// (t to f32 rounding of the eye's distance, N within 10⁻⁴), few lanes left to f64.
    #[test]
    fn grazing_waves_hit_where_the_f64_march_does() {
        let target = DVec3::new(0.0, 0.0, 0.05);
        for projection in
            [Projection::Perspective { fov_y: 0.87 }, Projection::Orthographic { view_height: 3.0 }]
        {
            let scene = scene(waves(), DVec3::new(0.0, -4.5, 0.35), target, projection);
            agrees(&scene, 10_000, 50);
        }
    }

    /// Bumps from above and from low down: as for the waves.
    #[test]
    fn bumps_hit_where_the_f64_march_does() {
        let target = DVec3::new(0.0, 0.0, 0.2);
        for eye in [DVec3::new(0.0, -6.5, 4.0), DVec3::new(0.0, -6.0, 0.6)] {
            let scene = scene(bumps(), eye, target, Projection::Perspective { fov_y: 0.8 });
            agrees(&scene, 10_000, 50);
        }
    }

    /// A heightmap from above, from low down and orthographically: as for the waves.
    #[test]
    fn heightmaps_hit_where_the_f64_march_does() {
        let target = DVec3::new(0.0, 0.0, 0.2);
        for (eye, projection) in [
            (DVec3::new(0.5, -5.0, 3.5), Projection::Perspective { fov_y: 0.8 }),
            (DVec3::new(0.0, -5.0, 0.5), Projection::Perspective { fov_y: 0.8 }),
            (DVec3::new(-3.0, -4.0, 2.0), Projection::Orthographic { view_height: 5.0 }),
        ] {
            let scene = scene(heightmap(), eye, target, projection);
            // Passes close over a crest where M allows only steps below the floor go to
            // f64: a few in a hundred.
            agrees(&scene, 5000, 20);
        }
    }

    /// A bump is left out only where its value and slope are within their bounds: at the
    /// cut and beyond it, sampled out to 10 cut radii; and the cut is not far beyond where
    /// they reach their bounds.
    #[test]
    fn bumps_are_left_out_only_where_negligible() {
        for (height, width, value, slope) in
            [(0.8, 0.6, 1e-6, 1e-6), (-0.3, 0.05, 1e-5, 1e-7), (40.0, 3.0, 1e-4, 1e-3)]
        {
            let b = Bump { center: DVec2::ZERO, height, width };
            let y = negligible_exponent(&b, value, slope);
            let k = 0.5 / (width * width);
            let r_cut = (y / -(k * std::f64::consts::LOG2_E)).sqrt();
            for i in 0..=1000 {
                let r = r_cut * (1.0 + 9.0 * f64::from(i) / 1000.0);
                let e = (-k * r * r).exp();
                assert!(height.abs() * e <= value, "value at r = {r}");
                assert!(height.abs() * 2.0 * k * r * e <= slope, "slope at r = {r}");
            }
            // Two units of the exponent closer in, one of the bounds no longer holds.
            let r = ((y + 2.0) / -(k * std::f64::consts::LOG2_E)).sqrt();
            let e = (-k * r * r).exp();
            assert!(height.abs() * e > value || height.abs() * 2.0 * k * r * e > slope, "{y}");
        }
    }
}
