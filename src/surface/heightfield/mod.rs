//! The heightfield z = h(x, y) over a rectangle of the xy-plane, normal N ∝ (−∂h/∂x, −∂h/∂y, 1).
//!
//! A plane is intersected exactly. Other kinds are marched: with f(t) = z(t) − h(x(t), y(t))
//! along the ray and K a Lipschitz bound of h (|∇h| ≤ K), |f′(t)| ≤ |d_z| + K·|d_xy|, so
//! no root lies within |f(t)|/(|d_z| + K·|d_xy|) of t. Stepping by that distance cannot
//! jump over the surface, however grazing the ray; a floor on the step (1/4096 of the
//! ray's path through the bounding box) bounds the work, and can only miss a crest that
//! the ray crosses over less than that floor. A sign change between two consecutive
//! evaluations is then refined (Newton's method kept inside the bracket, halving where a
//! step would leave it) until |f| is below 10⁻¹⁰ of the heights' scale, so the hit lies on
//! the surface (no acne, no holes); ∇h from that last evaluation gives the normal.
//!
//! Gaussian bumps also get a grid of cells over the domain with exact per-cell bounds of
//! h, |∇h| and the Hessian's norm (each bump's are exact on a rectangle: its Gaussian and
//! their derivatives depend on the distance to the centre alone; they are summed). The ray
//! walks the grid cell by cell; where it passes above or below a cell's height bounds f is
//! not evaluated at all, elsewhere it steps with the cell's bounds: the larger of the
//! Lipschitz step and the first zero of the Taylor lower bound |f| + f′·s − ½·M·s², which
//! closes in on the surface like Newton's method, and, once the Taylor upper bound reaches
//! zero where f surely still falls, straight to that point, which brackets exactly one root.
//! Every step is still one that cannot pass a root (`phongfig bench` reports what it costs).
//!
//! Waves and heightmaps get such a grid too: a wave's bounds are exact on a cell (its
//! argument spans an interval there), a heightmap's come from the samples a cell's
//! Catmull-Rom patch interpolates ([`heightmap`]). Where a heightmap's cells are its
//! patches, f along the ray through a patch is a polynomial of degree 6, written down once
//! per patch: a patch whose Bernstein coefficients all keep the sign f had is passed
//! without an evaluation, and the march and the refinement (Newton inside the bracket) in
//! the others evaluate the polynomial instead of the patch. The module is split by concept:
//! [`bounds`] (global and per-cell), [`march`] (the walk and the steps), [`root`] (1-D
//! root finding), [`heightmap`] (the interpolant).

mod bounds;
mod heightmap;
mod march;
mod root;
#[cfg(test)]
mod tests;
mod trig;

use heightmap::Bicubic;
pub use heightmap::HeightMap;

use super::{Hit, Ray};
use bounds::{CellGrid, bounds};
use glam::{DVec2, DVec3};
use std::f64::consts::TAU;

/// N = normalize(−∂h/∂x, −∂h/∂y, 1) from ∇h.
fn normal_of(g: DVec2) -> DVec3 {
    DVec3::new(-g.x, -g.y, 1.0).normalize()
}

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

/// Bounds of h over a part of the domain ([`Heightfield::bounds_over`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RegionBounds {
    /// h ≥ lo there (base included).
    pub lo: f64,
    /// h ≤ hi there (base included).
    pub hi: f64,
    /// |∇h| ≤ k there.
    pub k: f64,
    /// ‖∇²h‖ ≤ m there.
    pub m: f64,
}

/// A heightmap's bicubic patches ([`Heightfield::patches`]).
#[derive(Clone, Copy, Debug)]
pub struct Patches<'a> {
    /// (columns, rows).
    pub cells: (usize, usize),
    /// Per cell, row-major, c\[a\]\[b\] at index 4a + b.
    pub coefficients: &'a [[f64; 16]],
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

/// z = h(x, y) over [min.x, max.x] × [min.y, max.y]. The fields are private so that the
/// bounds and grid built from them cannot go stale: build a new one to change h.
#[derive(Clone, Debug, PartialEq)]
pub struct Heightfield {
    /// Which function h is.
    kind: HeightKind,
    /// How hits get their normal.
    normals: Normals,
    /// Constant added to h.
    base: f64,
    /// Lower corner of the domain.
    min: DVec2,
    /// Upper corner of the domain.
    max: DVec2,
    /// Bounds of h over the domain: h ∈ [z_range.0, z_range.1].
    z_range: (f64, f64),
    /// K ≥ |∇h| everywhere.
    lipschitz: f64,
    /// Per-cell bounds that let the march skip empty space (all kinds but the plane).
    grid: Option<CellGrid>,
    /// The bumps with their constants worked out (empty for other kinds).
    gaussians: Vec<Gaussian>,
    /// A heightmap's patches as polynomials (for maps up to a size).
    bicubic: Option<Bicubic>,
}

/// A bump as evaluated: h·exp(k·|p − c|²) with k = −1/(2w²).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Gaussian {
    center: DVec2,
    height: f64,
    k: f64,
}

impl Gaussian {
    /// The bump's constants.
    fn new(b: &Bump) -> Gaussian {
        Gaussian { center: b.center, height: b.height, k: -0.5 / (b.width * b.width) }
    }

    /// h·exp(k·|d|²) for d = p − c; 0 where that is below what a double can hold next to h.
    #[must_use]
    fn value(&self, d: DVec2) -> f64 {
        let exponent = self.k * d.length_squared();
        if exponent < NEGLIGIBLE_EXPONENT { 0.0 } else { self.height * exponent.exp() }
    }
}

/// The march stops where |f| = |z − h| is below this times the heights' scale (the first
/// root is bracketed by then): far below anything a pixel can show, and it saves about a
/// sixth of the evaluations that going on to the last bit would cost.
pub(super) const F_TOLERANCE: f64 = 1e-10;
/// The march's floor on a step is the ray's path through the bounding box over this.
pub const FLOOR_STEPS: f64 = 4096.0;
/// exp(−40) ≈ 4·10⁻¹⁸: a bump this far out adds nothing a double can hold next to its height.
pub(super) const NEGLIGIBLE_EXPONENT: f64 = -40.0;

impl Heightfield {
    /// A heightfield; `min` < `max` componentwise (the scene validator checks it).
    #[must_use]
    pub fn new(kind: HeightKind, base: f64, min: DVec2, max: DVec2) -> Heightfield {
        let (lo, hi, lipschitz) = bounds(&kind, max - min);
        let grid = CellGrid::for_kind(&kind, base, min, max);
        let gaussians = match &kind {
            HeightKind::Bumps(bumps) => bumps.iter().map(Gaussian::new).collect(),
            _ => Vec::new(),
        };
        let bicubic = match &kind {
            HeightKind::Image(map) => Bicubic::new(map, max - min),
            _ => None,
        };
        // The grid's bounds are tighter than the global ones: a shorter path to march.
        let z_range = grid.as_ref().map_or((base + lo, base + hi), CellGrid::z_range);
        Heightfield {
            kind,
            normals: Normals::Analytic,
            base,
            min,
            max,
            z_range,
            lipschitz,
            grid,
            gaussians,
            bicubic,
        }
    }

    /// Which function h is.
    #[must_use]
    pub fn kind(&self) -> &HeightKind {
        &self.kind
    }

    /// The constant added to h.
    #[must_use]
    pub fn base(&self) -> f64 {
        self.base
    }

    /// Lower corner of the domain.
    #[must_use]
    pub fn min(&self) -> DVec2 {
        self.min
    }

    /// Upper corner of the domain.
    #[must_use]
    pub fn max(&self) -> DVec2 {
        self.max
    }

    /// How hits get their normal.
    #[must_use]
    pub fn normals(&self) -> Normals {
        self.normals
    }

    /// The same heightfield with hits' normals computed as `normals` says.
    #[must_use]
    pub fn with_normals(self, normals: Normals) -> Heightfield {
        Heightfield { normals, ..self }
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
        normal_of(self.gradient(p))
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

    /// K ≥ |∇h| over the whole domain (0 for a plane).
    #[must_use]
    pub fn lipschitz(&self) -> f64 {
        self.lipschitz
    }

    /// M ≥ ‖∇²h‖ (the Hessian's spectral norm) over the whole domain: the largest of the
    /// cells' bounds; `None` for a plane or a heightmap without a grid of patches.
    #[must_use]
    pub fn curvature(&self) -> Option<f64> {
        let grid = self.grid.as_ref()?;
        Some(grid.bounds.iter().fold(0.0, |m, c| m.max(c.m)))
    }

    /// A heightmap's interpolant, where it is kept as one bicubic per grid cell: (columns,
    /// rows) and per cell, row-major from the image's top row, c\[a\]\[b\] at index 4a + b of
    /// h − base = Σ c\[a\]\[b\]·tx^a·ty^b, (tx, ty) ∈ [0, 1]² the place in the cell in grid
    /// units (column, row: rows grow towards −y).
    #[must_use]
    pub fn patches(&self) -> Option<Patches<'_>> {
        self.bicubic.as_ref().map(|b| Patches { cells: b.cells(), coefficients: b.coefficients() })
    }

    /// Bounds of h over the rectangle [lo, hi] from the grid's cells (or blocks of cells)
    /// that hold it, or `None` for a plane.
    #[must_use]
    pub fn bounds_over(&self, lo: DVec2, hi: DVec2) -> Option<RegionBounds> {
        let b = self.grid.as_ref()?.over(self.min, lo, hi);
        Some(RegionBounds { lo: b.lo, hi: b.hi, k: b.k, m: b.m })
    }

    /// h − base and ∇h at p.
    #[must_use]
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
                let (sin, cos) = trig::sin_cos(k * w.direction.dot(p) + w.phase);
                (h + w.amplitude * sin, g + w.amplitude * k * cos * w.direction)
            }),
            HeightKind::Image(map) => match &self.bicubic {
                Some(b) => b.value_and_gradient(self.to_grid(p)),
                None => map.sample(self.to_grid(p), self.max - self.min),
            },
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
        let (t, gradient) = if matches!(self.kind, HeightKind::Plane) {
            let t = (self.base - ray.origin.z) / ray.dir.z;
            let p = ray.at(t).truncate();
            let inside = p.cmpge(self.min).all() && p.cmple(self.max).all();
            ((t > 0.0 && t.is_finite() && inside).then_some(t)?, None)
        } else {
            let (t0, t1) = self.clip(ray)?;
            self.march(ray, t0, t1)?
        };
        let point = ray.at(t);
        let p = point.truncate();
        let normal = match (self.normals, &self.kind) {
            // normalize(0, 0, 1), exactly, without the work.
            (Normals::Analytic, HeightKind::Plane) => DVec3::Z,
            // ∇h at this very point, from the march's last evaluation.
            (Normals::Analytic, _) => gradient.map_or_else(|| self.normal(p), normal_of),
            (Normals::FiniteDifference { step }, _) => self.normal_finite_difference(p, step),
        };
        Some(Hit { t, point, normal, patch: None })
    }

    /// What one evaluation of h costs, in work units ([`crate::limits::work`]): its terms
    /// (bumps, waves, or the 16 samples of a bicubic patch); 1 for a plane.
    #[must_use]
    pub fn terms(&self) -> u64 {
        match &self.kind {
            HeightKind::Plane => 1,
            HeightKind::Bumps(b) => b.len() as u64,
            HeightKind::Waves(w) => w.len() as u64,
            HeightKind::Image(_) => 16,
        }
    }

    /// h − base at p, without the gradient (what the march evaluates).
    #[must_use]
    fn height_only(&self, p: DVec2) -> f64 {
        match &self.kind {
            HeightKind::Bumps(_) => self.gaussians.iter().map(|b| b.value(p - b.center)).sum(),
            HeightKind::Waves(waves) => waves
                .iter()
                .map(|w| w.amplitude * trig::sin(TAU / w.wavelength * w.direction.dot(p) + w.phase))
                .sum(),
            HeightKind::Image(_) if self.bicubic.is_some() => {
                self.bicubic.as_ref().map_or(0.0, |b| b.value(self.to_grid(p)))
            }
            _ => self.height_and_gradient(p).0,
        }
    }
}
