//! Bumps and waves marched in f32 lanes, eight rays at a time, by the f64 march's own
//! rules with rounding margins: f(s) = z(s) − h(x(s), y(s)) from where each ray enters
//! the bounding box, steps that cannot pass a root (the larger of the Lipschitz step
//! (|f| − E)/(|d_z| + K·|d_xy|) and the first zero of the Taylor lower bound, with
//! K ≥ |∇h| and M ≥ ‖∇²h‖ over the whole domain), a step to where the Taylor upper bound
//! reaches 0 while f surely still falls (exactly one root lies before it), then Newton's
//! method inside that bracket. E bounds the rounding of f in f32 and E′ that of f′, so a
//! sign or a bound that f32 states holds for the exact f too.
//!
//! A lane that f32 cannot decide — a ray entering the box within E of the surface, a
//! safe step below the f64 march's floor (where that march would step over what it
//! cannot resolve), a hit where the ray is nearly tangent to the surface, or more than
//! [`MAX_EVALUATIONS`] evaluations — is marched in f64 by the f64 path's own code instead.
#![allow(non_snake_case)] // N as in the lecture.

use super::lanes::V3;
use super::pow::fast_exp2;
use crate::surface::{FLOOR_STEPS, HeightKind, Heightfield, Hit, Normals, Ray};
use glam::DVec3;
use std::f64::consts::TAU;
use wide::f32x8;

/// f32's unit roundoff.
const EPS: f32 = f32::EPSILON * 0.5;
/// The rounding margins E and E′, in units of EPS × the sizes that enter f and f′: a
/// generous bound of the rounding of p = o + s·d, of the terms of h and of their sums.
const MARGIN: f32 = 64.0;
/// Evaluations a block may take before its undecided lanes go to f64.
pub(super) const MAX_EVALUATIONS: usize = 48;
/// A hit is taken in f32 where |f′| is at least this share of its bound |d_z| + K·|d_xy|
/// (the ray not nearly tangent to the surface, so rounding cannot move the hit far).
const MIN_CROSSING_SLOPE: f32 = 0.02;
/// Safe steps are shortened, and crossing steps lengthened, by this share: more than the
/// rounding of the step itself.
const STEP_SLACK: f32 = 1e-5;

/// One Gaussian bump h·exp(k·|p − c|²) = h·2^(k₂·|p − c|²) in the frame, k = −1/(2w²),
/// k₂ = k·log₂e.
#[derive(Clone, Copy, Debug)]
struct BumpF {
    cx: f32,
    cy: f32,
    height: f32,
    k: f32,
    k2: f32,
}

/// One wave A·sin(κ·p + φ) in the frame, κ = 2π/λ · direction.
#[derive(Clone, Copy, Debug)]
struct WaveF {
    kx: f32,
    ky: f32,
    phase: f32,
    amplitude: f32,
}

/// What h is in the frame.
enum Terms {
    Bumps(Vec<BumpF>),
    Waves(Vec<WaveF>),
}

/// A bumps or waves heightfield ready to be marched in lanes, in a frame at `origin`
/// with the world's axes.
pub(super) struct MarchLanes<'a> {
    hf: &'a Heightfield,
    origin: DVec3,
    terms: Terms,
    /// The base height in the frame.
    base: f32,
    /// K ≥ |∇h| and M ≥ ‖∇²h‖ over the domain.
    K: f32,
    M: f32,
    /// E and E′: bounds of the rounding of f and of f′ in f32.
    e_f: f32,
    e_df: f32,
    /// Brackets narrower than this (in t) are a hit.
    tolerance: f32,
}

/// h − base and ∇h at eight points.
struct Height {
    h: f32x8,
    gx: f32x8,
    gy: f32x8,
}

impl<'a> MarchLanes<'a> {
    /// `hf` marched in lanes in a frame at `origin`, if it is bumps or waves with
    /// analytic normals (everything else is marched in f64).
    #[must_use]
    pub fn new(hf: &'a Heightfield, origin: DVec3) -> Option<MarchLanes<'a>> {
        if hf.normals() != Normals::Analytic {
            return None;
        }
        let at = origin.truncate();
        let (terms, size) = match hf.kind() {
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
            _ => return None,
        };
        let K = hf.lipschitz();
        let M = hf.curvature()?;
        let R = half_diagonal(hf);
        let base = hf.base() - origin.z;
        let e_f = f64::from(MARGIN * EPS) * (R * (1.0 + 2.0 * K) + base.abs() + 2.0 * size);
        let e_df = f64::from(MARGIN * EPS) * (1.0 + 2.0 * K + 2.0 * M * R);
        Some(MarchLanes {
            hf,
            origin,
            terms,
            base: base as f32,
            K: (K * (1.0 + 1e-6)) as f32,
            M: (M * (1.0 + 1e-6)) as f32,
            e_f: e_f as f32,
            e_df: e_df as f32,
            tolerance: (1e-6 * R) as f32,
        })
    }

    /// h − base and ∇h at p (frame coordinates).
    fn height(&self, p: &V3) -> Height {
        let (mut h, mut gx, mut gy) = (f32x8::ZERO, f32x8::ZERO, f32x8::ZERO);
        match &self.terms {
            Terms::Bumps(bumps) => {
                for b in bumps {
                    let dx = p.x - f32x8::splat(b.cx);
                    let dy = p.y - f32x8::splat(b.cy);
                    let e = f32x8::splat(b.height) * fast_exp2(f32x8::splat(b.k2) * (dx * dx + dy * dy));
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
        }
        Height { h, gx, gy }
    }

    /// What one evaluation of h costs in work units, per lane.
    fn terms(&self) -> u64 {
        match &self.terms {
            Terms::Bumps(b) => b.len() as u64,
            Terms::Waves(w) => w.len() as u64,
        }
    }

    /// The first hits with t > 0 of the first `lanes` rays, as the f64 march finds them:
    /// `visit(lane, hit)`.
    pub fn hits(&self, rays: &[Ray; 8], lanes: usize, visit: &mut impl FnMut(usize, Hit)) {
        let mut o = [[0f32; 8]; 3];
        let mut d = [[0f32; 8]; 3];
        let mut len = [0f32; 8];
        let mut entry = [f64::NAN; 8];
        for (k, ray) in rays.iter().enumerate().take(lanes) {
            let Some((t0, t1)) = self.hf.clip(ray) else { continue };
            let p = ray.at(t0) - self.origin;
            for c in 0..3 {
                (o[c][k], d[c][k]) = (p[c] as f32, ray.dir[c] as f32);
            }
            (len[k], entry[k]) = ((t1 - t0) as f32, t0);
        }
        if entry.iter().all(|t| t.is_nan()) {
            return;
        }
        let (o, d) = (V3::from_lanes(&o), V3::from_lanes(&d));
        let live = f32x8::new(entry.map(|t| if t.is_nan() { 0.0 } else { 1.0 })).simd_gt(f32x8::ZERO);
        let out = self.march(&o, &d, f32x8::new(len), live);
        let (hit, miss) = (out.hit.to_bitmask(), out.miss.to_bitmask());
        let (s, gx, gy) = (out.s.to_array(), out.gx.to_array(), out.gy.to_array());
        for (k, ray) in rays.iter().enumerate().take(lanes) {
            if entry[k].is_nan() || miss & (1 << k) != 0 {
                continue;
            }
            if hit & (1 << k) != 0 {
                let t = entry[k] + f64::from(s[k]);
                let normal = DVec3::new(-f64::from(gx[k]), -f64::from(gy[k]), 1.0).normalize();
                visit(k, Hit { t, point: ray.at(t), normal, patch: None });
            } else if let Some(hit) = self.hf.intersect(ray) {
                visit(k, hit);
            }
        }
    }

    /// The march of eight rays p = o + s·d, s ∈ [0, len], in the lanes `live` (a mask).
    fn march(&self, o: &V3, d: &V3, len: f32x8, live: f32x8) -> Lanes {
        let zero = f32x8::ZERO;
        let (e_f, e_df) = (f32x8::splat(self.e_f), f32x8::splat(self.e_df));
        let d_xy = (d.x * d.x + d.y * d.y).sqrt();
        // |f′| ≤ |d_z| + K·|d_xy| and |f″| ≤ M·|d_xy|².
        let slope = d.z.abs() + f32x8::splat(self.K) * d_xy;
        let curvature = (f32x8::splat(self.M) * d_xy * d_xy).max(f32x8::splat(1e-30));
        let floor = len / f32x8::splat(FLOOR_STEPS as f32);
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
        for evaluation in 0..MAX_EVALUATIONS {
            evaluations += 1;
            let p = o.add(&d.scale(s));
            let height = self.height(&p);
            let f = p.z - f32x8::splat(self.base) - height.h;
            let df = d.z - (height.gx * d.x + height.gy * d.y);
            if evaluation == 0 {
                sign = f.simd_lt(zero).select(-f32x8::ONE, f32x8::ONE);
                // Entering within rounding of the surface: undecided.
                marching = live & f.abs().simd_gt(e_f);
            }
            let (g, dg) = (sign * f, sign * df);

            // Newton's step, and where it is a hit: once the step is within the tolerance,
            // where f′ is steep enough for rounding not to move the root far.
            let q = g / dg;
            let newton = s - q;
            let converged = q.abs().simd_le(tolerance);
            let steep = dg.abs().simd_ge(min_crossing);
            let take = |done: f32x8, out: &mut Lanes| {
                let hit = done & steep;
                out.hit |= hit;
                out.s = hit.select(newton, out.s);
                out.gx = hit.select(height.gx, out.gx);
                out.gy = hit.select(height.gy, out.gy);
            };

            // Refining lanes: done once converged; else the bracket narrows where f32 knows
            // the sign.
            take(refining & converged, &mut out);
            refining &= !converged;
            a = (refining & g.simd_gt(e_f)).select(s, a);
            b = (refining & g.simd_lt(-e_f)).select(s, b);

            // After a crossing step the upper bound says f changed sign, whatever f32 finds:
            // exactly one root since the last point, f monotone in between.
            let landed = marching & crossed;
            take(landed & converged, &mut out);
            b = landed.select(s, b);
            refining |= landed & !converged;
            marching &= !landed;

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
            let g_lo = (g - e_f).max(zero);
            let (dg_lo, g_hi, dg_hi) = (dg - e_df, g + e_f, dg + e_df);
            let lipschitz = g_lo / slope;
            let root = (dg_lo * dg_lo + two * curvature * g_lo).sqrt();
            let taylor = dg_lo.simd_ge(zero).select((dg_lo + root) / curvature, two * g_lo / (root - dg_lo));
            let safe = lipschitz.max(taylor) * f32x8::splat(1.0 - STEP_SLACK);
            let discriminant = dg_hi * dg_hi - two * curvature * g_hi;
            let crossing =
                f32x8::splat(2.0 * (1.0 + STEP_SLACK)) * g_hi / (discriminant.max(zero).sqrt() - dg_hi);
            crossed =
                marching & dg_hi.simd_lt(zero) & discriminant.simd_ge(zero) & (s + crossing).simd_le(len);
            // A safe step below the f64 march's floor: that march would take the floor step
            // here, which f32 does not follow: undecided.
            let stepping = marching & !crossed & safe.simd_ge(floor);
            marching = crossed | stepping;

            let bracketed = newton.simd_gt(a) & newton.simd_lt(b);
            let next = crossed.select(s + crossing, (s + safe).min(len));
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

/// Half the diagonal of the heightfield's bounding box: points of it are at most this far
/// from the frame's origin.
fn half_diagonal(hf: &Heightfield) -> f64 {
    let (lo, hi) = hf.z_range();
    0.5 * (hf.max() - hf.min()).extend(hi - lo).length() * 1.01
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::surface::{Bump, Wave};
    use glam::DVec2;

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

    /// n × n rays from `eye` fanning over `spread` radians around the direction to
    /// `target`, 8 to a block.
    fn blocks(eye: DVec3, target: DVec3, spread: f64, n: usize) -> Vec<[Ray; 8]> {
        let forward = (target - eye).normalize();
        let right = forward.cross(DVec3::Z).normalize();
        let up = right.cross(forward);
        let mut out = Vec::new();
        for j in 0..n {
            for i in 0..n / 8 {
                out.push(std::array::from_fn(|k| {
                    let u = ((i * 8 + k) as f64 / n as f64 - 0.5) * spread;
                    let v = (j as f64 / n as f64 - 0.5) * spread;
                    Ray { origin: eye, dir: (forward + u * right + v * up).normalize() }
                }));
            }
        }
        out
    }

    /// Ray by ray, the lanes hit where the f64 march does, with the same normal, and miss
    /// where it misses: the largest differences in t and N, the hits, and the hits left
    /// to f64.
    fn compare(hf: &Heightfield, eye: DVec3, target: DVec3, spread: f64) -> (f64, f64, usize, usize) {
        let (lo, hi) = hf.z_range();
        let march = MarchLanes::new(hf, (0.5 * (hf.min() + hf.max())).extend(0.5 * (lo + hi))).unwrap();
        let (mut dt, mut dn, mut hits, mut undecided) = (0f64, 0f64, 0, 0);
        for rays in blocks(eye, target, spread, 256) {
            let mut got = [None; 8];
            march.hits(&rays, 8, &mut |k, h| got[k] = Some(h));
            for (k, ray) in rays.iter().enumerate() {
                match (got[k], hf.intersect(ray)) {
                    (None, None) => {}
                    (Some(g), Some(w)) => {
                        hits += 1;
                        undecided += usize::from(g == w);
                        dt = dt.max((g.t - w.t).abs());
                        dn = dn.max((g.normal - w.normal).length());
                    }
                    (g, w) => panic!("{ray:?}: lanes {g:?}, f64 {w:?}"),
                }
            }
        }
        (dt, dn, hits, undecided)
    }

    #[test]
    fn grazing_waves_hit_where_the_f64_march_does() {
        let (dt, dn, hits, undecided) =
            compare(&waves(), DVec3::new(0.0, -4.5, 0.35), DVec3::new(0.0, 0.0, 0.05), 0.9);
        eprintln!("{hits} hits, {undecided} left to f64, t within {dt:e}, N within {dn:e}");
        assert!(dt < 1e-5 && dn < 1e-4);
        assert!(hits > 30000 && undecided < hits / 50);
    }

    #[test]
    fn bumps_hit_where_the_f64_march_does() {
        for (eye, spread) in [(DVec3::new(0.0, -6.5, 4.0), 0.8), (DVec3::new(0.0, -6.0, 0.6), 0.9)] {
            let (dt, dn, hits, undecided) = compare(&bumps(), eye, DVec3::new(0.0, 0.0, 0.2), spread);
            eprintln!("{hits} hits, {undecided} left to f64, t within {dt:e}, N within {dn:e}");
            assert!(dt < 1e-5 && dn < 1e-4);
            assert!(hits > 10000 && undecided < hits / 50);
        }
    }
}
