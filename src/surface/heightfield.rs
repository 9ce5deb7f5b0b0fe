//! The heightfield z = h(x, y) over a rectangle of the xy-plane, normal N ∝ (−∂h/∂x, −∂h/∂y, 1).
//!
//! A plane is intersected exactly. Other kinds are marched: with f(t) = z(t) − h(x(t), y(t))
//! along the ray and K a Lipschitz bound of h (|∇h| ≤ K), |f′(t)| ≤ |d_z| + K·|d_xy|, so
//! no root lies within |f(t)|/(|d_z| + K·|d_xy|) of t. Stepping by that distance cannot
//! jump over the surface, however grazing the ray; a floor on the step (1/4096 of the
//! ray's path through the bounding box) bounds the work, and can only miss a crest that
//! the ray crosses over less than that floor. A sign change is then refined by bisection to
//! the last bit, so the hit lies on the surface (no acne, no holes).

use super::{Hit, Ray};
use glam::{DVec2, DVec3};
use std::f64::consts::TAU;

/// A Gaussian bump h·exp(−|p − c|²/(2w²)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bump {
    /// Centre c in the xy-plane.
    pub center: DVec2,
    /// Height h (may be negative: a dimple).
    pub height: f64,
    /// Width w > 0 (the Gaussian's standard deviation).
    pub width: f64,
}

/// A sinusoidal wave A·sin(2π·(k·p)/λ + φ) travelling along the unit vector k.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wave {
    /// Amplitude A.
    pub amplitude: f64,
    /// Wavelength λ > 0.
    pub wavelength: f64,
    /// Unit direction k in the xy-plane.
    pub direction: DVec2,
    /// Phase φ in radians.
    pub phase: f64,
}

/// A grayscale heightmap: samples in [0, 1] on a grid, interpolated by bicubic
/// Catmull-Rom (C¹: continuous normals), times `scale`.
#[derive(Clone, Debug, PartialEq)]
pub struct HeightMap {
    /// Columns.
    pub width: usize,
    /// Rows; row 0 is the domain's max-y edge (the image seen from above, +y up).
    pub height: usize,
    /// Row-major samples in [0, 1].
    pub samples: Vec<f32>,
    /// Height of a white sample.
    pub scale: f64,
}

/// What h is, besides the base height.
#[derive(Clone, Debug, PartialEq)]
pub enum HeightKind {
    /// h = base.
    Plane,
    /// h = base + Σ bumps.
    Bumps(Vec<Bump>),
    /// h = base + Σ waves.
    Waves(Vec<Wave>),
    /// h = base + scale · interpolated sample.
    Image(HeightMap),
}

/// z = h(x, y) over [min.x, max.x] × [min.y, max.y].
#[derive(Clone, Debug, PartialEq)]
pub struct Heightfield {
    /// Which function h is.
    pub kind: HeightKind,
    /// Constant added to h.
    pub base: f64,
    /// Lower corner of the domain.
    pub min: DVec2,
    /// Upper corner of the domain.
    pub max: DVec2,
    /// Bounds of h over the domain: h ∈ [z_range.0, z_range.1].
    z_range: (f64, f64),
    /// K ≥ |∇h| everywhere.
    lipschitz: f64,
}

impl Heightfield {
    /// A heightfield; `min` < `max` componentwise (the scene validator checks it).
    #[must_use]
    pub fn new(kind: HeightKind, base: f64, min: DVec2, max: DVec2) -> Heightfield {
        let (lo, hi, lipschitz) = bounds(&kind, max - min);
        Heightfield { kind, base, min, max, z_range: (base + lo, base + hi), lipschitz }
    }

    /// h(x, y).
    #[must_use]
    pub fn height(&self, p: DVec2) -> f64 {
        self.base + self.height_and_gradient(p).0
    }

    /// ∇h = (∂h/∂x, ∂h/∂y), analytic.
    #[must_use]
    pub fn gradient(&self, p: DVec2) -> DVec2 {
        self.height_and_gradient(p).1
    }

    /// N = normalize(−∂h/∂x, −∂h/∂y, 1) from the analytic gradient.
    #[must_use]
    pub fn normal(&self, p: DVec2) -> DVec3 {
        let g = self.gradient(p);
        DVec3::new(-g.x, -g.y, 1.0).normalize()
    }

    /// N from central finite differences of h with step `step` (for the benchmark).
    #[must_use]
    pub fn normal_finite_difference(&self, p: DVec2, step: f64) -> DVec3 {
        let dx = DVec2::new(step, 0.0);
        let dy = DVec2::new(0.0, step);
        let hx = (self.height(p + dx) - self.height(p - dx)) / (2.0 * step);
        let hy = (self.height(p + dy) - self.height(p - dy)) / (2.0 * step);
        DVec3::new(-hx, -hy, 1.0).normalize()
    }

    /// Lower and upper bounds of h over the domain.
    #[must_use]
    pub fn z_range(&self) -> (f64, f64) {
        self.z_range
    }

    /// h − base and ∇h at p.
    fn height_and_gradient(&self, p: DVec2) -> (f64, DVec2) {
        match &self.kind {
            HeightKind::Plane => (0.0, DVec2::ZERO),
            HeightKind::Bumps(bumps) => bumps.iter().fold((0.0, DVec2::ZERO), |(h, g), b| {
                let d = p - b.center;
                let inv_w2 = 1.0 / (b.width * b.width);
                let e = b.height * (-0.5 * d.length_squared() * inv_w2).exp();
                (h + e, g - e * inv_w2 * d)
            }),
            HeightKind::Waves(waves) => waves.iter().fold((0.0, DVec2::ZERO), |(h, g), w| {
                let k = TAU / w.wavelength;
                let arg = k * w.direction.dot(p) + w.phase;
                (h + w.amplitude * arg.sin(), g + w.amplitude * k * arg.cos() * w.direction)
            }),
            HeightKind::Image(map) => map.sample(self.to_grid(p), self.max - self.min),
        }
    }

    /// Grid coordinates (column, row) of p; pixel centres at the domain's edges.
    fn to_grid(&self, p: DVec2) -> DVec2 {
        let HeightKind::Image(map) = &self.kind else {
            return DVec2::ZERO;
        };
        let u = (p - self.min) / (self.max - self.min);
        DVec2::new(u.x * (map.width - 1) as f64, (1.0 - u.y) * (map.height - 1) as f64)
    }

    /// The first hit with t > 0 inside the domain.
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let t = if matches!(self.kind, HeightKind::Plane) {
            let t = (self.base - ray.origin.z) / ray.dir.z;
            let p = ray.at(t).truncate();
            let inside = p.cmpge(self.min).all() && p.cmple(self.max).all();
            (t > 0.0 && t.is_finite() && inside).then_some(t)?
        } else {
            let (t0, t1) = self.clip(ray)?;
            self.march(ray, t0, t1)?
        };
        let point = ray.at(t);
        Some(Hit { t, point, normal: self.normal(point.truncate()), patch: None })
    }

    /// The ray's parameter interval inside the bounding box, clipped to t ≥ 0.
    fn clip(&self, ray: &Ray) -> Option<(f64, f64)> {
        let lo = DVec3::new(self.min.x, self.min.y, self.z_range.0);
        let hi = DVec3::new(self.max.x, self.max.y, self.z_range.1);
        let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
        for axis in 0..3 {
            let (o, d) = (ray.origin[axis], ray.dir[axis]);
            if d == 0.0 {
                if o < lo[axis] || o > hi[axis] {
                    return None;
                }
                continue;
            }
            let (a, b) = ((lo[axis] - o) / d, (hi[axis] - o) / d);
            t0 = t0.max(a.min(b));
            t1 = t1.min(a.max(b));
        }
        (t0 <= t1).then_some((t0, t1))
    }

    /// f(t) = z(t) − h(x(t), y(t)).
    fn f(&self, ray: &Ray, t: f64) -> f64 {
        let p = ray.at(t);
        p.z - self.height(p.truncate())
    }

    /// The first root of f in [t0, t1] by Lipschitz-safe stepping and bisection.
    fn march(&self, ray: &Ray, t0: f64, t1: f64) -> Option<f64> {
        let slope = ray.dir.z.abs() + self.lipschitz * ray.dir.truncate().length();
        let min_step = (t1 - t0) / 4096.0;
        let (mut t, mut f) = (t0, self.f(ray, t0));
        if f == 0.0 {
            return Some(t);
        }
        while t < t1 {
            let next = (t + (f.abs() / slope).max(min_step)).min(t1);
            let f_next = self.f(ray, next);
            if f_next == 0.0 || f_next.signum() != f.signum() {
                return Some(bisect(|s| self.f(ray, s), t, next, f));
            }
            if next >= t1 {
                break;
            }
            (t, f) = (next, f_next);
        }
        None
    }
}

/// The root of g in [a, b], where g(a) has the sign of `ga` and g(b) the other, to the last
/// representable bit (at most 200 halvings).
fn bisect(g: impl Fn(f64) -> f64, mut a: f64, mut b: f64, ga: f64) -> f64 {
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        let gm = g(m);
        if gm == 0.0 {
            return m;
        }
        if gm.signum() == ga.signum() { a = m } else { b = m }
    }
    b
}

/// (min of h − base, max of h − base, Lipschitz bound K) for each kind over a domain of
/// extent `size`.
fn bounds(kind: &HeightKind, size: DVec2) -> (f64, f64, f64) {
    match kind {
        HeightKind::Plane => (0.0, 0.0, 0.0),
        HeightKind::Bumps(bumps) => {
            let lo = bumps.iter().map(|b| b.height.min(0.0)).sum();
            let hi = bumps.iter().map(|b| b.height.max(0.0)).sum();
            // max |∇(h·e^(−r²/2w²))| = |h|/w · e^(−1/2), at r = w.
            let k = bumps.iter().map(|b| b.height.abs() / b.width * (-0.5f64).exp()).sum();
            (lo, hi, k)
        }
        HeightKind::Waves(waves) => {
            let a: f64 = waves.iter().map(|w| w.amplitude.abs()).sum();
            let k = waves.iter().map(|w| w.amplitude.abs() * TAU / w.wavelength).sum();
            (-a, a, k)
        }
        HeightKind::Image(map) => {
            let (lo, hi, per_cell) = map.bounds();
            let cell = (size.x / (map.width - 1) as f64).min(size.y / (map.height - 1) as f64);
            (lo, hi, per_cell / cell)
        }
    }
}

impl HeightMap {
    fn at(&self, col: isize, row: isize) -> f64 {
        let c = col.clamp(0, self.width as isize - 1) as usize;
        let r = row.clamp(0, self.height as isize - 1) as usize;
        f64::from(self.samples[r * self.width + c])
    }

    /// scale·value and its gradient in domain units at grid point g; `size` is the domain's
    /// extent (so grid cells are size/(n − 1) long).
    fn sample(&self, g: DVec2, size: DVec2) -> (f64, DVec2) {
        let (c0, r0) = (g.x.floor(), g.y.floor());
        let (tx, ty) = (g.x - c0, g.y - r0);
        let (wx, dwx) = catmull_rom(tx);
        let (wy, dwy) = catmull_rom(ty);
        let (mut h, mut hx, mut hy) = (0.0, 0.0, 0.0);
        for (j, (wyj, dwyj)) in wy.iter().zip(dwy).enumerate() {
            for (i, (wxi, dwxi)) in wx.iter().zip(dwx).enumerate() {
                let s = self.at(c0 as isize + i as isize - 1, r0 as isize + j as isize - 1);
                h += wxi * wyj * s;
                hx += dwxi * wyj * s;
                hy += wxi * dwyj * s;
            }
        }
        let cell = DVec2::new(size.x / (self.width - 1) as f64, size.y / (self.height - 1) as f64);
        // Rows grow towards −y.
        (self.scale * h, self.scale * DVec2::new(hx / cell.x, -hy / cell.y))
    }

    /// (min, max, K per grid cell) of scale × the interpolant. Catmull-Rom stays within
    /// [min − ½·Δ, max + ½·Δ] (Δ the largest step between neighbours); along one axis its
    /// slope is at most 2·Δ per cell, times 1.25 (the sum of the other axis' |weights|),
    /// so |∇| ≤ √2·2.5·Δ < 4·Δ per cell.
    fn bounds(&self) -> (f64, f64, f64) {
        let (mut lo, mut hi, mut step) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
        for r in 0..self.height as isize {
            for c in 0..self.width as isize {
                let s = self.at(c, r);
                lo = lo.min(s);
                hi = hi.max(s);
                step = step.max((self.at(c + 1, r) - s).abs()).max((self.at(c, r + 1) - s).abs());
            }
        }
        let pad = 0.5 * step;
        let (a, b) = (self.scale * (lo - pad), self.scale * (hi + pad));
        (a.min(b), a.max(b), 4.0 * self.scale.abs() * step)
    }
}

/// Catmull-Rom weights for the 4 samples around t ∈ [0, 1) and their derivatives.
fn catmull_rom(t: f64) -> ([f64; 4], [f64; 4]) {
    let (t2, t3) = (t * t, t * t * t);
    let w = [
        0.5 * (-t3 + 2.0 * t2 - t),
        0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
        0.5 * (-3.0 * t3 + 4.0 * t2 + t),
        0.5 * (t3 - t2),
    ];
    let d = [
        0.5 * (-3.0 * t2 + 4.0 * t - 1.0),
        0.5 * (9.0 * t2 - 10.0 * t),
        0.5 * (-9.0 * t2 + 8.0 * t + 1.0),
        0.5 * (3.0 * t2 - 2.0 * t),
    ];
    (w, d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{assert_close, assert_vec_close};

    fn bumps() -> Heightfield {
        let b = |x, y, height, width| Bump { center: DVec2::new(x, y), height, width };
        let kind =
            HeightKind::Bumps(vec![b(0.0, 0.0, 0.6, 0.5), b(1.0, -0.5, 0.3, 0.25), b(-1.2, 0.8, -0.2, 0.4)]);
        Heightfield::new(kind, 0.1, DVec2::splat(-2.0), DVec2::splat(2.0))
    }

    fn waves() -> Heightfield {
        let kind = HeightKind::Waves(vec![
            Wave { amplitude: 0.1, wavelength: 0.7, direction: DVec2::X, phase: 0.3 },
            Wave { amplitude: 0.05, wavelength: 0.31, direction: DVec2::new(0.6, 0.8), phase: 0.0 },
        ]);
        Heightfield::new(kind, 0.0, DVec2::splat(-2.0), DVec2::splat(2.0))
    }

    fn image() -> Heightfield {
        let (w, h) = (9, 7);
        let samples =
            (0..w * h).map(|i| (((i % w) as f32 * 0.7).sin() * ((i / w) as f32 * 0.9).cos()).abs()).collect();
        let kind = HeightKind::Image(HeightMap { width: w, height: h, samples, scale: 0.4 });
        Heightfield::new(kind, 0.0, DVec2::new(-2.0, -1.5), DVec2::new(2.0, 1.5))
    }

    #[test]
    fn bump_height_and_gradient_by_hand() {
        let h = Heightfield::new(
            HeightKind::Bumps(vec![Bump { center: DVec2::ZERO, height: 2.0, width: 1.0 }]),
            0.5,
            DVec2::splat(-3.0),
            DVec2::splat(3.0),
        );
        assert_close(h.height(DVec2::ZERO), 2.5, 1e-15);
        // At r = w: h = 2·e^(−1/2) = 1.2130613, ∂h/∂x = −x/w²·h = −1.2130613.
        assert_close(h.height(DVec2::X), 0.5 + 2.0 * (-0.5f64).exp(), 1e-15);
        assert_vec_close(
            h.gradient(DVec2::X).extend(0.0),
            DVec3::new(-2.0 * (-0.5f64).exp(), 0.0, 0.0),
            1e-15,
        );
    }

    #[test]
    fn wave_height_by_hand() {
        let h = Heightfield::new(
            HeightKind::Waves(vec![Wave {
                amplitude: 0.2,
                wavelength: 4.0,
                direction: DVec2::X,
                phase: 0.0,
            }]),
            0.0,
            DVec2::splat(-3.0),
            DVec2::splat(3.0),
        );
        // x = 1 is a quarter wavelength: the crest, slope 0.
        assert_close(h.height(DVec2::new(1.0, 0.7)), 0.2, 1e-15);
        assert_close(h.gradient(DVec2::new(1.0, 0.0)).length(), 0.0, 1e-15);
        // At x = 0 the slope is A·2π/λ = 0.1π.
        assert_close(h.gradient(DVec2::ZERO).x, 0.1 * std::f64::consts::PI, 1e-15);
    }

    #[test]
    fn analytic_gradient_matches_finite_differences() {
        for hf in [bumps(), waves(), image()] {
            for i in 0..200 {
                let k = f64::from(i);
                let p = DVec2::new((k * 0.37).sin() * 1.4, (k * 0.73).cos() * 1.1);
                let fd = hf.normal_finite_difference(p, 1e-6);
                assert_vec_close(hf.normal(p), fd, 1e-6);
            }
        }
    }

    #[test]
    fn catmull_rom_passes_through_the_samples() {
        let hf = image();
        let HeightKind::Image(map) = &hf.kind else { unreachable!() };
        for (r, c) in [(0usize, 0usize), (3, 4), (6, 8), (2, 7)] {
            let p = DVec2::new(-2.0 + 4.0 * c as f64 / 8.0, 1.5 - 3.0 * r as f64 / 6.0);
            assert_close(hf.height(p), 0.4 * f64::from(map.samples[r * 9 + c]), 1e-7);
        }
    }

    #[test]
    fn bounds_contain_the_surface_and_lipschitz_bounds_the_slope() {
        for hf in [bumps(), waves(), image()] {
            let (lo, hi) = hf.z_range();
            for i in 0..2000 {
                let k = f64::from(i);
                let p = DVec2::new((k * 0.123).sin() * 2.0, (k * 0.311).cos() * 1.5);
                let z = hf.height(p);
                assert!(z >= lo - 1e-12 && z <= hi + 1e-12, "{z} not in [{lo}, {hi}]");
                assert!(hf.gradient(p).length() <= hf.lipschitz + 1e-12);
            }
        }
    }

    /// The first sign change of f found by tiny uniform steps.
    fn brute_first_root(hf: &Heightfield, ray: &Ray) -> Option<f64> {
        let (t0, t1) = hf.clip(ray)?;
        let n = 200_000;
        let mut prev = hf.f(ray, t0);
        for i in 1..=n {
            let t = t0 + (t1 - t0) * f64::from(i) / f64::from(n);
            let f = hf.f(ray, t);
            if f.signum() != prev.signum() {
                return Some(t);
            }
            prev = f;
        }
        None
    }

    #[test]
    fn marching_finds_the_first_hit_even_at_grazing_angles() {
        for hf in [bumps(), waves(), image()] {
            let mut hits = 0;
            for i in 0..60 {
                let k = f64::from(i);
                // Elevation from 60° down to 1.5°: the low ones skim the crests.
                let elevation = (60.0 - k).max(1.5).to_radians();
                let azimuth = k * 0.7;
                let dir = -DVec3::new(
                    azimuth.cos() * elevation.cos(),
                    azimuth.sin() * elevation.cos(),
                    elevation.sin(),
                );
                let target = DVec3::new((k * 0.3).sin() * 0.8, (k * 0.5).cos() * 0.8, 0.0);
                let ray = Ray { origin: target - 6.0 * dir, dir };
                let got = hf.intersect(&ray).map(|h| h.t);
                let want = brute_first_root(&hf, &ray);
                match (got, want) {
                    (Some(t), Some(w)) => {
                        assert!((t - w).abs() < 1e-3, "ray {i}: {t} vs {w}");
                        assert!(hf.f(&ray, t).abs() < 1e-9, "ray {i} not on the surface");
                        hits += 1;
                    }
                    (None, None) => {}
                    other => panic!("ray {i}: {other:?}"),
                }
            }
            assert!(hits > 30, "{hits}");
        }
    }

    #[test]
    fn plane_is_hit_exactly_and_only_inside_the_domain() {
        let hf = Heightfield::new(HeightKind::Plane, 0.25, DVec2::splat(-1.0), DVec2::splat(1.0));
        let ray = Ray { origin: DVec3::new(0.5, 0.5, 2.0), dir: DVec3::new(0.0, -0.6, -0.8) };
        let hit = hf.intersect(&ray).unwrap();
        assert_close(hit.point.z, 0.25, 1e-15);
        assert_vec_close(hit.normal, DVec3::Z, 0.0);
        let outside = Ray { origin: DVec3::new(0.5, 1.5, 2.0), dir: -DVec3::Z };
        assert!(hf.intersect(&outside).is_none());
    }
}
