//! The march along a ray: where f(t) = z(t) − h(x(t), y(t)) first changes sign, by steps
//! that cannot pass a root (see the module above), cell by cell through the grid.

use super::bounds::CellGrid;
use super::root::{crossing_step, refine, taylor_step};
use super::{F_TOLERANCE, Heightfield};
use crate::surface::Ray;
use glam::DVec3;

impl Heightfield {
    /// The ray's parameter interval inside the bounding box, clipped to t ≥ 0.
    pub(super) fn clip(&self, ray: &Ray) -> Option<(f64, f64)> {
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
    pub(super) fn f(&self, ray: &Ray, t: f64) -> f64 {
        crate::limits::work::charge(self.terms());
        let p = ray.at(t);
        p.z - self.base - self.height_only(p.truncate())
    }

    /// The first root of f in [t0, t1] by Lipschitz-safe stepping and refinement.
    pub(super) fn march(&self, ray: &Ray, t0: f64, t1: f64) -> Option<f64> {
        let (lo, hi) = self.z_range;
        let tolerance = F_TOLERANCE * lo.abs().max(hi.abs()).max(1.0);
        let min_step = (t1 - t0) / 4096.0;
        // An eye on the surface must not see it at t = 0: start one floor step out.
        let t0 = if t0 <= 0.0 && self.f(ray, 0.0).abs() <= tolerance { min_step } else { t0 };
        let last = Sample { t: t0, f: f64::NAN, df: None };
        let mut m = March { hf: self, ray, min_step, tolerance, last };
        if let Some(grid) = &self.grid {
            return m.through_grid(grid, t1);
        }
        m.last.f = self.f(ray, t0);
        if m.last.f.abs() <= tolerance {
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
        crate::limits::work::charge(self.terms());
        let p = ray.at(t);
        let (h, g) = self.height_and_gradient(p.truncate());
        (p.z - self.base - h, ray.dir.z - g.dot(ray.dir.truncate()))
    }

    /// |d_z| + K·|d_xy|: the bound of |f′| along `ray` where |∇h| ≤ K.
    fn slope(&self, ray: &Ray, k: f64) -> f64 {
        ray.dir.z.abs() + k * ray.dir.truncate().length()
    }
}

/// Where f was last evaluated along the ray.
#[derive(Clone, Copy, Debug)]
struct Sample {
    t: f64,
    /// f(t); at the start of a walk through the grid, possibly a bound of the right sign
    /// instead (z − hi or z − lo of the first cell).
    f: f64,
    /// f′(t), where it was needed.
    df: Option<f64>,
}

/// The state of one march.
struct March<'a> {
    hf: &'a Heightfield,
    ray: &'a Ray,
    min_step: f64,
    /// |f| below this is a hit.
    tolerance: f64,
    last: Sample,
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
            Some(_) => {
                let (f, df) = self.hf.f_and_derivative(self.ray, t);
                (f, Some(df))
            }
            None => (self.hf.f(self.ray, t), None),
        };
        let mut t = a;
        let (mut f, mut df) = if a > self.last.t || (bound.curvature.is_some() && self.last.df.is_none()) {
            eval(a)
        } else {
            (self.last.f, self.last.df)
        };
        loop {
            if f.abs() <= self.tolerance {
                return Some(t);
            }
            let Sample { t: ta, f: fa, .. } = self.last;
            if f.signum() != fa.signum() {
                let tolerance = self.tolerance;
                return Some(refine(|s| self.hf.f(self.ray, s), ta, t, fa, f, tolerance));
            }
            self.last = Sample { t, f, df };
            if t >= b {
                return None;
            }
            let next = self.next(t, f, df, b, bound);
            // Far from the origin a step can be below half an ulp of t: move on by one ulp at
            // least, so the march always ends (t < b here, so the next double is ≤ b).
            t = if next > t { next } else { t.next_up() };
            (f, df) = eval(t);
        }
    }

    /// Where the march goes from t (f and f′ there) towards b: see [`March::segment`].
    fn next(&self, t: f64, f: f64, df: Option<f64>, b: f64, bound: Bound) -> f64 {
        let (g, dg) = (f.abs(), df.map(|d| d * f.signum()));
        let curved = bound.curvature.zip(dg);
        if let Some(s) = curved.and_then(|(m, dg)| crossing_step(g, dg, m))
            && t + s <= b
        {
            return t + s;
        }
        let mut step = g / bound.slope;
        if let Some((m, dg)) = curved {
            step = step.max(taylor_step(g, dg, m));
        }
        (t + step.max(self.min_step)).min(b)
    }

    /// Walks the grid's cells from `self.last` to t1, marching only the parts of the ray
    /// that lie within a cell's height bounds.
    fn through_grid(&mut self, grid: &CellGrid, t1: f64) -> Option<f64> {
        let (ray, hf) = (self.ray, self.hf);
        let mut ta = self.last.t;
        let p = ray.at(ta);
        let mut x = GridAxis::new(ray.origin.x, ray.dir.x, hf.min.x, grid.cell.x, grid.nx, p.x);
        let mut y = GridAxis::new(ray.origin.y, ray.dir.y, hf.min.y, grid.cell.y, grid.ny, p.y);
        let dxy = ray.dir.truncate().length();
        let inv_dz = 1.0 / ray.dir.z;
        // The sign of f where the ray enters, from the first cell's bounds where they tell.
        let first = grid.bounds[y.index as usize * grid.nx + x.index as usize];
        self.last.f = if p.z > first.hi {
            p.z - first.hi
        } else if p.z < first.lo {
            p.z - first.lo
        } else {
            let (f, df) = hf.f_and_derivative(ray, ta);
            if f.abs() <= self.tolerance {
                return Some(ta);
            }
            self.last.df = Some(df);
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
    /// The walk along one axis from coordinate `at`, in cells of `cell` from `min`.
    fn new(origin: f64, dir: f64, min: f64, cell: f64, n: usize, at: f64) -> GridAxis {
        let n = n as isize;
        // Truncation is the floor here (negatives and NaN become 0), without a libm call.
        let index = (((at - min) / cell).max(0.0) as isize).min(n - 1);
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

/// The part of [ta, tb] where the ray's z lies in [lo, hi], if any.
/// `inv_dz` is 1/d_z, precomputed for the walk.
#[must_use]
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
