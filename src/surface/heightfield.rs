//! The heightfield z = h(x, y) over a rectangle of the xy-plane, normal N ∝ (−∂h/∂x, −∂h/∂y, 1).
//!
//! A plane is intersected exactly. Other kinds are marched: with f(t) = z(t) − h(x(t), y(t))
//! along the ray and K a Lipschitz bound of h (|∇h| ≤ K), |f′(t)| ≤ |d_z| + K·|d_xy|, so
//! no root lies within |f(t)|/(|d_z| + K·|d_xy|) of t. Stepping by that distance cannot
//! jump over the surface, however grazing the ray; a floor on the step (1/4096 of the
//! ray's path through the bounding box) bounds the work, and can only miss a crest that
//! the ray crosses over less than that floor. A sign change between two consecutive
//! evaluations is then refined (regula falsi with the Illinois fix, halving as a fallback)
//! until |f| is below 10⁻¹⁰ of the heights' scale, so the hit lies on the surface (no
//! acne, no holes).
//!
//! Gaussian bumps also get a grid of cells over the domain with exact per-cell bounds of
//! h, |∇h| and the Hessian's norm (each bump's are exact on a rectangle: its Gaussian and
//! their derivatives depend on the distance to the centre alone; they are summed). The ray
//! walks the grid cell by cell; where it passes above or below a cell's height bounds f is
//! not evaluated at all, elsewhere it steps with the cell's bounds: the larger of the
//! Lipschitz step and the first zero of the Taylor lower bound |f| + f′·s − ½·M·s², which
//! closes in on the surface like Newton's method, and, once the Taylor upper bound reaches
//! zero where f surely still falls, straight to that point, which brackets exactly one root.
//! Every step is still one that cannot pass a root. For scenes/bumps.toml (640 × 400,
//! 2 × 2 samples) this cut the CPU time of `phongfig render` from 1.78 s to 0.27 s.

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

/// How a heightfield's shading normal is computed.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Normals {
    /// From the analytic gradient of h (the default).
    #[default]
    Analytic,
    /// From central differences of h with this step (for `phongfig bench`).
    FiniteDifference {
        /// The step, in domain units.
        step: f64,
    },
}

/// z = h(x, y) over [min.x, max.x] × [min.y, max.y].
#[derive(Clone, Debug, PartialEq)]
pub struct Heightfield {
    /// Which function h is.
    pub kind: HeightKind,
    /// How hits get their normal.
    pub normals: Normals,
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
    /// Per-cell bounds that let the march skip empty space (bumps only).
    grid: Option<CellGrid>,
    /// The bumps with their constants worked out (empty for other kinds).
    gaussians: Vec<Gaussian>,
}

/// A bump as evaluated: h·exp(k·|p − c|²) with k = −1/(2w²).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Gaussian {
    center: DVec2,
    height: f64,
    k: f64,
}

impl Gaussian {
    fn new(b: &Bump) -> Gaussian {
        Gaussian { center: b.center, height: b.height, k: -0.5 / (b.width * b.width) }
    }

    /// h·exp(k·|d|²) for d = p − c; 0 where that is below what a double can hold next to h.
    fn value(&self, d: DVec2) -> f64 {
        let exponent = self.k * d.length_squared();
        if exponent < NEGLIGIBLE_EXPONENT { 0.0 } else { self.height * exponent.exp() }
    }
}

/// Bounds of h and |∇h| over one cell of a [`CellGrid`].
#[derive(Clone, Copy, Debug, PartialEq)]
struct CellBounds {
    /// h ≥ lo in the cell (base included).
    lo: f64,
    /// h ≤ hi in the cell (base included).
    hi: f64,
    /// |∇h| ≤ k in the cell.
    k: f64,
    /// ‖∇²h‖ ≤ m in the cell (the Hessian's spectral norm).
    m: f64,
}

/// A uniform grid of nx × ny cells over the domain with bounds per cell, row-major from
/// the min-y row.
#[derive(Clone, Debug, PartialEq)]
struct CellGrid {
    nx: usize,
    ny: usize,
    /// Size of one cell.
    cell: DVec2,
    bounds: Vec<CellBounds>,
}

/// Cells per axis are about the domain's extent over this many of the narrowest bump's
/// widths (finer cells bound tighter but cost more cell steps)…
const CELLS_PER_WIDTH: f64 = 0.5;
/// …but at most this many.
const MAX_CELLS: usize = 96;
/// The march stops where |f| = |z − h| is below this times the heights' scale (the first
/// root is bracketed by then): far below anything a pixel can show, and it saves about a
/// sixth of the evaluations that going on to the last bit would cost.
const F_TOLERANCE: f64 = 1e-10;
/// exp(−40) ≈ 4·10⁻¹⁸: a bump this far out adds nothing a double can hold next to its height.
const NEGLIGIBLE_EXPONENT: f64 = -40.0;

impl Heightfield {
    /// A heightfield; `min` < `max` componentwise (the scene validator checks it).
    #[must_use]
    pub fn new(kind: HeightKind, base: f64, min: DVec2, max: DVec2) -> Heightfield {
        let (lo, hi, lipschitz) = bounds(&kind, max - min);
        let (grid, gaussians) = match &kind {
            HeightKind::Bumps(bumps) => {
                (CellGrid::for_bumps(bumps, base, min, max), bumps.iter().map(Gaussian::new).collect())
            }
            _ => (None, Vec::new()),
        };
        // The grid's bounds are tighter than the global ones: a shorter path to march.
        let z_range = grid.as_ref().map_or((base + lo, base + hi), CellGrid::z_range);
        Heightfield { kind, normals: Normals::Analytic, base, min, max, z_range, lipschitz, grid, gaussians }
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
            HeightKind::Bumps(_) => self.gaussians.iter().fold((0.0, DVec2::ZERO), |(h, g), b| {
                let d = p - b.center;
                let e = b.value(d);
                (h + e, g + 2.0 * b.k * e * d)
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
        let p = point.truncate();
        let normal = match self.normals {
            Normals::Analytic => self.normal(p),
            Normals::FiniteDifference { step } => self.normal_finite_difference(p, step),
        };
        Some(Hit { t, point, normal, patch: None })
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
        p.z - self.base - self.height_only(p.truncate())
    }

    /// h − base at p, without the gradient (what the march evaluates).
    fn height_only(&self, p: DVec2) -> f64 {
        match &self.kind {
            HeightKind::Bumps(_) => self.gaussians.iter().map(|b| b.value(p - b.center)).sum(),
            _ => self.height_and_gradient(p).0,
        }
    }

    /// The first root of f in [t0, t1] by Lipschitz-safe stepping and refinement.
    fn march(&self, ray: &Ray, t0: f64, t1: f64) -> Option<f64> {
        let (lo, hi) = self.z_range;
        let tolerance = F_TOLERANCE * lo.abs().max(hi.abs()).max(1.0);
        let last = (t0, f64::NAN, f64::NAN);
        let mut m = March { hf: self, ray, min_step: (t1 - t0) / 4096.0, tolerance, last };
        if let Some(grid) = &self.grid {
            return m.through_grid(grid, t1);
        }
        m.last.1 = self.f(ray, t0);
        if m.last.1.abs() <= tolerance {
            return Some(t0);
        }
        m.segment(t0, t1, self.global_bound(ray))
    }

    /// The bound of f along `ray` from the global Lipschitz constant alone.
    fn global_bound(&self, ray: &Ray) -> Bound {
        Bound { slope: self.slope(ray, self.lipschitz), curvature: None }
    }

    /// f(t) and f′(t) = d_z − ∇h·d_xy.
    fn f_and_derivative(&self, ray: &Ray, t: f64) -> (f64, f64) {
        let p = ray.at(t);
        let (h, g) = self.height_and_gradient(p.truncate());
        (p.z - self.base - h, ray.dir.z - g.dot(ray.dir.truncate()))
    }

    /// |d_z| + K·|d_xy|: the bound of |f′| along `ray` where |∇h| ≤ K.
    fn slope(&self, ray: &Ray, k: f64) -> f64 {
        ray.dir.z.abs() + k * ray.dir.truncate().length()
    }
}

/// The state of one march: the last point where f was evaluated, f and f′ there (f′ is NaN
/// where it was not needed). At the start of a walk through the grid, f may instead be a
/// bound of the right sign, z − hi or z − lo of the first cell (with f′ NaN).
struct March<'a> {
    hf: &'a Heightfield,
    ray: &'a Ray,
    min_step: f64,
    /// |f| below this is a hit.
    tolerance: f64,
    last: (f64, f64, f64),
}

/// What bounds f along a segment: |f′| ≤ `slope` and, where known, |f″| ≤ `curvature`.
#[derive(Clone, Copy, Debug)]
struct Bound {
    slope: f64,
    curvature: Option<f64>,
}

impl March<'_> {
    /// Marches [a, b] with safe steps (at least the floor); the root, if f changes sign
    /// since the last evaluation (also one made before this segment) or comes within the
    /// tolerance of 0. A step is the larger of two that cannot pass a root: |f|/slope, and
    /// where |f″| is bounded, the first zero of the Taylor lower bound
    /// |f| + g′·s − ½·curvature·s² (g′ the derivative of |f|), which approaches a
    /// surface as fast as Newton's method does. Once the Taylor upper bound reaches 0
    /// where f is surely still monotone, the step goes there: exactly one root lies
    /// before it, bracketed.
    fn segment(&mut self, a: f64, b: f64, bound: Bound) -> Option<f64> {
        let eval = |t: f64| match bound.curvature {
            Some(_) => self.hf.f_and_derivative(self.ray, t),
            None => (self.hf.f(self.ray, t), f64::NAN),
        };
        let mut t = a;
        let (mut f, mut df) = if a > self.last.0 || (bound.curvature.is_some() && self.last.2.is_nan()) {
            eval(a)
        } else {
            (self.last.1, self.last.2)
        };
        loop {
            if f.abs() <= self.tolerance {
                return Some(t);
            }
            let (ta, fa, _) = self.last;
            if f.signum() != fa.signum() {
                let tolerance = self.tolerance;
                return Some(refine(|s| self.hf.f(self.ray, s), ta, t, fa, f, tolerance));
            }
            self.last = (t, f, df);
            if t >= b {
                return None;
            }
            let (g, dg) = (f.abs(), df * f.signum());
            let next = match bound.curvature.and_then(|m| crossing_step(g, dg, m)) {
                Some(s) if t + s <= b => t + s,
                _ => {
                    let mut step = g / bound.slope;
                    if let Some(m) = bound.curvature {
                        step = step.max(taylor_step(g, dg, m));
                    }
                    (t + step.max(self.min_step)).min(b)
                }
            };
            // Far from the origin a step can be below half an ulp of t: move on by one ulp at
            // least, so the march always ends (t < b here, so the next double is ≤ b).
            t = if next > t { next } else { t.next_up() };
            (f, df) = eval(t);
        }
    }

    /// Walks the grid's cells from `self.last` to t1, marching only the parts of the ray
    /// that lie within a cell's height bounds.
    fn through_grid(&mut self, grid: &CellGrid, t1: f64) -> Option<f64> {
        let (ray, hf) = (self.ray, self.hf);
        let mut ta = self.last.0;
        let p = ray.at(ta);
        let mut x = GridAxis::new(ray.origin.x, ray.dir.x, hf.min.x, grid.cell.x, grid.nx, p.x);
        let mut y = GridAxis::new(ray.origin.y, ray.dir.y, hf.min.y, grid.cell.y, grid.ny, p.y);
        let dxy = ray.dir.truncate().length();
        let inv_dz = 1.0 / ray.dir.z;
        // The sign of f where the ray enters, from the first cell's bounds where they tell.
        let first = grid.bounds[y.index as usize * grid.nx + x.index as usize];
        self.last.1 = if p.z > first.hi {
            p.z - first.hi
        } else if p.z < first.lo {
            p.z - first.lo
        } else {
            let (f, df) = hf.f_and_derivative(ray, ta);
            if f.abs() <= self.tolerance {
                return Some(ta);
            }
            self.last.2 = df;
            f
        };
        loop {
            let tb = x.next.min(y.next).min(t1);
            let cell = grid.bounds[y.index as usize * grid.nx + x.index as usize];
            if let Some((sa, sb)) = band(ray, inv_dz, cell.lo, cell.hi, ta, tb) {
                let bound =
                    Bound { slope: ray.dir.z.abs() + cell.k * dxy, curvature: Some(cell.m * dxy * dxy) };
                if let Some(t) = self.segment(sa, sb, bound) {
                    return Some(t);
                }
            }
            if tb >= t1 {
                return None;
            }
            ta = tb;
            let left = if x.next <= y.next { x.advance() } else { y.advance() };
            if left {
                // Rounding put the ray out of the grid before t1: finish with the global bound.
                return self.segment(ta, t1, hf.global_bound(ray));
            }
        }
    }
}

/// One axis of a ray's walk through grid cells.
struct GridAxis {
    /// The current cell.
    index: isize,
    /// Cells along the axis.
    n: isize,
    /// +1, −1 or 0: which way the index moves.
    step: isize,
    /// t where the ray crosses into the next cell.
    next: f64,
    /// t per cell.
    delta: f64,
}

impl GridAxis {
    fn new(origin: f64, dir: f64, min: f64, cell: f64, n: usize, at: f64) -> GridAxis {
        let n = n as isize;
        let index = (((at - min) / cell).floor().max(0.0) as isize).min(n - 1);
        let boundary = |i: isize| min + i as f64 * cell;
        let (step, next, delta) = if dir > 0.0 {
            (1, (boundary(index + 1) - origin) / dir, cell / dir)
        } else if dir < 0.0 {
            (-1, (boundary(index) - origin) / dir, -cell / dir)
        } else {
            (0, f64::INFINITY, f64::INFINITY)
        };
        GridAxis { index, n, step, next, delta }
    }

    /// Moves to the next cell; true when that leaves the grid.
    fn advance(&mut self) -> bool {
        self.index += self.step;
        self.next += self.delta;
        self.index < 0 || self.index >= self.n
    }
}

/// The first s > 0 where g + dg·s − ½·m·s² = 0 (∞ if none): how far a function at g > 0
/// with slope dg and |second derivative| ≤ m surely stays positive. Written in the form
/// that stays accurate as m → 0.
fn taylor_step(g: f64, dg: f64, m: f64) -> f64 {
    let denominator = (dg * dg + 2.0 * m * g).sqrt() - dg;
    if denominator.is_nan() {
        0.0
    } else if denominator > 0.0 {
        2.0 * g / denominator
    } else {
        f64::INFINITY
    }
}

/// Where a function at g > 0 with slope dg < 0 and |second derivative| ≤ m surely has
/// reached 0 while still surely falling: the first zero s of the upper bound
/// g + dg·s + ½·m·s², if there is one and dg + m·s < 0 (so exactly one root lies in [0, s]).
fn crossing_step(g: f64, dg: f64, m: f64) -> Option<f64> {
    let discriminant = dg * dg - 2.0 * m * g;
    if !(dg < 0.0 && discriminant >= 0.0) {
        return None;
    }
    let s = 2.0 * g / (discriminant.sqrt() - dg);
    (dg + m * s < 0.0 && s.is_finite()).then_some(s)
}

/// The part of [ta, tb] where the ray's z lies in [lo, hi], if any.
/// `inv_dz` is 1/d_z, precomputed for the walk.
fn band(ray: &Ray, inv_dz: f64, lo: f64, hi: f64, ta: f64, tb: f64) -> Option<(f64, f64)> {
    let oz = ray.origin.z;
    if ray.dir.z == 0.0 {
        return (oz >= lo && oz <= hi).then_some((ta, tb));
    }
    // A falling ray enters the band at hi, a rising one at lo. (Plain comparisons: no NaN
    // can arise here, and f64::min/max would pay for handling one in every cell.)
    let (enter, exit) = if inv_dz < 0.0 { (hi, lo) } else { (lo, hi) };
    let (a, b) = ((enter - oz) * inv_dz, (exit - oz) * inv_dz);
    let sa = if a > ta { a } else { ta };
    let sb = if b < tb { b } else { tb };
    (sa <= sb).then_some((sa, sb))
}

impl CellGrid {
    /// The grid for a sum of bumps over [min, max]; `None` without bumps.
    fn for_bumps(bumps: &[Bump], base: f64, min: DVec2, max: DVec2) -> Option<CellGrid> {
        let narrowest = bumps.iter().map(|b| b.width).fold(f64::INFINITY, f64::min);
        if !(narrowest.is_finite() && narrowest > 0.0) {
            return None;
        }
        let size = max - min;
        let count =
            |extent: f64| ((extent / (CELLS_PER_WIDTH * narrowest)).ceil() as usize).clamp(1, MAX_CELLS);
        let (nx, ny) = (count(size.x), count(size.y));
        let cell = size / DVec2::new(nx as f64, ny as f64);
        // Each cell's bounds hold on a slightly larger rectangle, so a ray that rounding
        // puts in a neighbouring cell near an edge is still bounded; and the sums are
        // padded by a few ulps of the heights involved.
        let pad = 1e-3 * cell;
        let ulps = 1e-12 * (base.abs() + bumps.iter().map(|b| b.height.abs()).sum::<f64>());
        let mut bounds = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let lo = min + cell * DVec2::new(i as f64, j as f64) - pad;
                let hi = lo + cell + 2.0 * pad;
                let mut c = CellBounds { lo: base - ulps, hi: base + ulps, k: 0.0, m: 0.0 };
                for b in bumps {
                    let (g_min, g_max, slope, curvature) = gaussian_bounds(b, lo, hi);
                    let (a, z) = (b.height * g_min, b.height * g_max);
                    c.lo += a.min(z);
                    c.hi += a.max(z);
                    c.k += slope;
                    c.m += curvature;
                }
                c.k *= 1.0 + 1e-12;
                c.m *= 1.0 + 1e-12;
                bounds.push(c);
            }
        }
        Some(CellGrid { nx, ny, cell, bounds })
    }

    /// The lowest and highest bounds over all cells.
    fn z_range(&self) -> (f64, f64) {
        self.bounds
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| (lo.min(c.lo), hi.max(c.hi)))
    }
}

/// For one bump over the rectangle [lo, hi]: the least and greatest value of its Gaussian
/// exp(−r²/2w²) (at the farthest and nearest point to the centre), the greatest
/// |∇(h·exp(−r²/2w²))| = |h|/w · s·exp(−s²/2) with s = r/w, which rises up to s = 1 and
/// falls after it, and the greatest spectral norm of its Hessian
/// |h|/w² · max(|s² − 1|, 1)·exp(−s²/2) (eigenvalues (s² − 1) along the radius and −1
/// across it, times h/w²·exp(−s²/2)), which falls up to s = √2, rises to s = √3 and
/// falls after it.
fn gaussian_bounds(b: &Bump, lo: DVec2, hi: DVec2) -> (f64, f64, f64, f64) {
    let c = b.center;
    let near = (c.clamp(lo, hi) - c).length() / b.width;
    let far = (c - lo).abs().max((hi - c).abs()).length() / b.width;
    let gauss = |s: f64| (-0.5 * s * s).exp();
    let peak = |s: f64| s * gauss(s);
    let slope = if near <= 1.0 && far >= 1.0 {
        peak(1.0)
    } else if far < 1.0 {
        peak(far)
    } else {
        peak(near)
    };
    let bend = |s: f64| (s * s - 1.0).abs().max(1.0) * gauss(s);
    let root3 = 3f64.sqrt();
    let mut curvature = bend(near).max(bend(far));
    if near <= root3 && root3 <= far {
        curvature = curvature.max(bend(root3));
    }
    let (h, w) = (b.height.abs(), b.width);
    (gauss(far), gauss(near), h / w * slope, h / (w * w) * curvature)
}

/// The root of g in [a, b], where g(a) = `ga` and g(b) = `gb` have opposite signs:
/// regula falsi with the Illinois fix (an end kept twice in a row has its value halved),
/// halving whenever the interpolated point is not strictly inside or the bracket failed to
/// halve in three steps. It stops where |g| ≤ `g_tolerance`, where two successive
/// estimates agree to 10⁻¹³ of the ray parameter, or where the bracket is two adjacent
/// doubles; at most 200 evaluations.
fn refine(g: impl Fn(f64) -> f64, mut a: f64, mut b: f64, mut ga: f64, mut gb: f64, g_tolerance: f64) -> f64 {
    let tolerance = 1e-13 * a.abs().max(b.abs()).max(1.0);
    let mut kept = 0i8;
    let mut width = b - a;
    let mut previous = f64::NAN;
    for i in 0..200 {
        let mid = 0.5 * (a + b);
        if mid <= a || mid >= b {
            break;
        }
        let mut m = a - ga * (b - a) / (gb - ga);
        if i % 3 == 2 {
            if b - a > 0.5 * width {
                m = mid;
            }
            width = b - a;
        }
        if !(m > a && m < b) {
            m = mid;
        }
        let gm = g(m);
        if gm.abs() <= g_tolerance || (m - previous).abs() <= tolerance {
            return m;
        }
        previous = m;
        if gm.signum() == ga.signum() {
            (a, ga) = (m, gm);
            if kept == 1 {
                gb *= 0.5;
            }
            kept = 1;
        } else {
            (b, gb) = (m, gm);
            if kept == -1 {
                ga *= 0.5;
            }
            kept = -1;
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
    fn cell_bounds_contain_the_surface_and_its_slope() {
        let hf = bumps();
        let grid = hf.grid.as_ref().expect("bumps get a grid");
        assert!(grid.nx > 4 && grid.ny > 4, "{}×{}", grid.nx, grid.ny);
        for i in 0..20_000 {
            let k = f64::from(i);
            let p = DVec2::new((k * 0.1234).sin() * 2.0, (k * 0.3111).cos() * 2.0);
            let cell = (p - hf.min) / grid.cell;
            let (ci, cj) = ((cell.x as usize).min(grid.nx - 1), (cell.y as usize).min(grid.ny - 1));
            let b = grid.bounds[cj * grid.nx + ci];
            let z = hf.height(p);
            assert!(b.lo <= z && z <= b.hi, "{z} not in [{}, {}] at {p}", b.lo, b.hi);
            assert!(hf.gradient(p).length() <= b.k, "slope above {} at {p}", b.k);
            // The Hessian from differences of the analytic gradient, and its spectral norm.
            let step = 1e-5;
            let hx = (hf.gradient(p + DVec2::X * step) - hf.gradient(p - DVec2::X * step)) / (2.0 * step);
            let hy = (hf.gradient(p + DVec2::Y * step) - hf.gradient(p - DVec2::Y * step)) / (2.0 * step);
            let (mean, half, off) = ((hx.x + hy.y) / 2.0, (hx.x - hy.y) / 2.0, (hx.y + hy.x) / 2.0);
            let norm = mean.abs() + (half * half + off * off).sqrt();
            assert!(norm <= b.m + 1e-6, "curvature {norm} above {} at {p}", b.m);
        }
        // Far from the bumps the bounds are nearly flat, near them well under the global K.
        let corner = grid.bounds[0];
        assert!(corner.hi - corner.lo < 1e-3 && corner.k < 1e-2 && corner.m < 0.1, "{corner:?}");
        assert!(grid.bounds.iter().all(|c| c.k <= hf.lipschitz * (1.0 + 1e-9)));
        let (lo, hi) = hf.z_range();
        assert!(hi < 0.1 + 0.6 + 0.3 && lo > 0.1 - 0.2, "tighter than the sums: [{lo}, {hi}]");
    }

    #[test]
    fn grid_march_agrees_with_the_global_march() {
        let with_grid = bumps();
        let without = Heightfield { grid: None, ..with_grid.clone() };
        let mut hits = 0;
        for i in 0..400 {
            let k = f64::from(i);
            let elevation = (0.5 + 89.0 * ((k * 0.618).fract())).to_radians();
            let azimuth = k * 2.3;
            let dir = -DVec3::new(
                azimuth.cos() * elevation.cos(),
                azimuth.sin() * elevation.cos(),
                elevation.sin(),
            );
            let target =
                DVec3::new((k * 0.37).sin() * 1.9, (k * 0.53).cos() * 1.9, 0.1 + 0.3 * (k * 0.7).sin());
            let ray = Ray { origin: target - 8.0 * dir, dir };
            match (with_grid.intersect(&ray), without.intersect(&ray)) {
                (Some(a), Some(b)) => {
                    // Both stop within the tolerance of f, so at grazing angles t may differ more.
                    assert!((a.t - b.t).abs() < 1e-6, "ray {i}: {} vs {}", a.t, b.t);
                    hits += 1;
                }
                (None, None) => {}
                other => panic!("ray {i}: {other:?}"),
            }
        }
        assert!(hits > 200, "{hits}");
    }

    #[test]
    fn a_far_away_ray_still_ends() {
        // At t ≈ 1e15 an ulp of t is 0.125: steps below half of that must still move on
        // (whether the ray then hits is up to rounding); a million units away it must hit.
        for hf in [bumps(), waves()] {
            for dir in [-DVec3::Z, DVec3::new(0.3, 0.2, -1.0).normalize()] {
                for distance in [1e6, 1e15] {
                    let ray = Ray { origin: DVec3::new(0.1, 0.2, 0.0) - distance * dir, dir };
                    let hit = hf.intersect(&ray);
                    if distance < 1e9 {
                        let p = hit.expect("the ray comes down inside the domain").point;
                        assert!((p.z - hf.height(p.truncate())).abs() < 1e-6, "{p}");
                    }
                }
            }
        }
    }

    #[test]
    fn taylor_step_is_the_first_zero_of_the_lower_bound() {
        // g = 1, dg = −1, m = 2: 1 − s − s² = 0 at s = (√5 − 1)/2.
        assert_close(taylor_step(1.0, -1.0, 2.0), (5f64.sqrt() - 1.0) / 2.0, 1e-15);
        // No curvature: the secant, or never when rising.
        assert_close(taylor_step(0.5, -2.0, 0.0), 0.25, 1e-15);
        assert_eq!(taylor_step(0.5, 1.0, 0.0), f64::INFINITY);
        // Rising but curving down: 0.5 + s − s²/2 = 0 at s = 1 + √2.
        assert_close(taylor_step(0.5, 1.0, 1.0), 1.0 + 2f64.sqrt(), 1e-14);
        assert_eq!(taylor_step(0.5, f64::NAN, 1.0), 0.0);
    }

    #[test]
    fn crossing_step_brackets_exactly_one_root() {
        // A line: the exact root.
        assert_close(crossing_step(0.5, -2.0, 0.0).unwrap(), 0.25, 1e-15);
        // g = 0.1, dg = −1, m = 2: 0.1 − s + s² = 0 at s = (1 − √0.6)/2.
        let s = crossing_step(0.1, -1.0, 2.0).unwrap();
        assert_close(s, (1.0 - 0.6f64.sqrt()) / 2.0, 1e-15);
        // Every function in the envelope is negative there: the lowest-curving one too.
        assert!(0.1 - s + s * s <= 1e-15);
        // Rising, or too far for the bound to reach 0: nothing.
        assert!(crossing_step(0.1, 1.0, 2.0).is_none());
        assert!(crossing_step(1.0, -1.0, 2.0).is_none());
    }

    #[test]
    fn refine_converges_quickly() {
        let calls = std::cell::Cell::new(0);
        let g = |x: f64| {
            calls.set(calls.get() + 1);
            x * x * x - 2.0
        };
        let root = refine(g, 0.0, 3.0, -2.0, 25.0, 0.0);
        let exact = 2f64.cbrt();
        // Successive estimates agreeing to 10⁻¹³ leave an error of that order at most.
        assert!((root - exact).abs() <= 1e-13 * exact, "{root} vs {exact}");
        assert!(calls.get() < 40, "{} evaluations", calls.get());
        // A root at an end of a flat-then-steep function still converges.
        let h = |x: f64| if x < 0.9 { -1e-12 } else { x - 0.9 };
        let r = refine(h, 0.0, 1.0, -1e-12, 0.1, 0.0);
        assert!((r - 0.9).abs() < 1e-12, "{r}");
        // With a tolerance on g it stops early, still inside the bracket and close to the root.
        let r = refine(|x: f64| x * x - 2.0, 1.0, 2.0, -1.0, 2.0, 1e-13);
        assert!((r * r - 2.0).abs() <= 1e-13, "{r}");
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
