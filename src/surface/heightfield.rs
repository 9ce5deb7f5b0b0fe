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
        Heightfield {
            kind,
            base,
            min,
            max,
            z_range: (base + lo, base + hi),
            lipschitz,
        }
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
                (
                    h + w.amplitude * arg.sin(),
                    g + w.amplitude * k * arg.cos() * w.direction,
                )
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
        DVec2::new(
            u.x * (map.width - 1) as f64,
            (1.0 - u.y) * (map.height - 1) as f64,
        )
    }

    /// The first hit with t > 0 inside the domain.
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let (t0, t1) = self.clip(ray)?;
        let t = if matches!(self.kind, HeightKind::Plane) {
            let t = (self.base - ray.origin.z) / ray.dir.z;
            (t >= t0 && t <= t1 && t > 0.0).then_some(t)?
        } else {
            self.march(ray, t0, t1)?
        };
        let point = ray.at(t);
        Some(Hit {
            t,
            point,
            normal: self.normal(point.truncate()),
            patch: None,
        })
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
        if gm.signum() == ga.signum() {
            a = m
        } else {
            b = m
        }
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
            let k = bumps
                .iter()
                .map(|b| b.height.abs() / b.width * (-0.5f64).exp())
                .sum();
            (lo, hi, k)
        }
        HeightKind::Waves(waves) => {
            let a: f64 = waves.iter().map(|w| w.amplitude.abs()).sum();
            let k = waves
                .iter()
                .map(|w| w.amplitude.abs() * TAU / w.wavelength)
                .sum();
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
        let cell = DVec2::new(
            size.x / (self.width - 1) as f64,
            size.y / (self.height - 1) as f64,
        );
        // Rows grow towards −y.
        (
            self.scale * h,
            self.scale * DVec2::new(hx / cell.x, -hy / cell.y),
        )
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
                step = step
                    .max((self.at(c + 1, r) - s).abs())
                    .max((self.at(c, r + 1) - s).abs());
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
