//! The march along a ray: where f(t) = z(t) − h(x(t), y(t)) first changes sign, by steps
//! that cannot pass a root (see the module above), cell by cell through the grid.

use super::bounds::CellGrid;
use super::heightmap::Bicubic;
use super::root::{crossing_step, refine_with_slope, taylor_step};
use super::{F_TOLERANCE, FLOOR_STEPS, HeightKind, Heightfield};
use crate::surface::Ray;
use glam::{DVec2, DVec3};
use std::cell::Cell;

impl Heightfield {
    /// The ray's parameter interval inside the bounding box (the domain × the bounds of h),
    /// clipped to t ≥ 0: where the march looks for the first root.
    #[must_use]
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
        let p = ray.at(t);
        p.z - self.base - self.height_only(p.truncate())
    }

    /// The first root of f in [t0, t1] by Lipschitz-safe stepping and refinement, and ∇h
    /// there when the march's last evaluation worked it out (at that very point, so the
    /// normal need not evaluate h again). The evaluations are charged to the render's work
    /// meter once, at the end.
    pub(super) fn march(&self, ray: &Ray, t0: f64, t1: f64) -> Option<(f64, Option<DVec2>)> {
        let (lo, hi) = self.z_range;
        let tolerance = F_TOLERANCE * lo.abs().max(hi.abs()).max(1.0);
        let min_step = (t1 - t0) / FLOOR_STEPS;
        let last = Sample { t: t0, f: f64::NAN, df: None };
        let patches = self.bicubic.as_ref().zip(self.grid.as_ref()).and_then(|(b, g)| {
            let HeightKind::Image(map) = &self.kind else { return None };
            (b.cells() == (g.nx, g.ny)).then(|| Patches::new(self, b, map.width, map.height, ray))
        });
        let mut m =
            March { hf: self, ray, min_step, tolerance, last, patches, poly: None, units: 0, gradient: None };
        let hit = m.walk(t0, t1);
        crate::limits::work::charge(m.units);
        hit.map(|t| (t, m.gradient.filter(|&(at, _)| at == t).map(|(_, g)| g)))
    }

    /// The bound of f along `ray` from the global Lipschitz constant alone.
    fn global_bound(&self, ray: &Ray) -> Bound {
        Bound { slope: self.slope(ray, self.lipschitz), curvature: None }
    }

    /// f(t), f′(t) = d_z − ∇h·d_xy, and ∇h at the ray's point.
    fn f_slope_gradient(&self, ray: &Ray, t: f64) -> (f64, f64, DVec2) {
        let p = ray.at(t);
        let (h, g) = self.height_and_gradient(p.truncate());
        (p.z - self.base - h, ray.dir.z - g.dot(ray.dir.truncate()), g)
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
    /// A heightmap whose grid cells are its bicubic patches.
    patches: Option<Patches<'a>>,
    /// f in the cell being marched, where `patches` gives it as a polynomial.
    poly: Option<CellPoly>,
    /// Work units spent (evaluations of h times its terms).
    units: u64,
    /// The last t where ∇h was worked out, and ∇h there.
    gradient: Option<(f64, DVec2)>,
}

/// What a heightmap's cells need to write f along one ray as a polynomial per patch.
struct Patches<'a> {
    bicubic: &'a Bicubic,
    /// d(tx)/dt and d(ty)/dt: the ray's direction in grid units (rows grow towards −y).
    u: (f64, f64),
}

impl<'a> Patches<'a> {
    fn new(hf: &Heightfield, bicubic: &'a Bicubic, width: usize, height: usize, ray: &Ray) -> Patches<'a> {
        let size = hf.max - hf.min;
        let u = (ray.dir.x / size.x * (width - 1) as f64, -ray.dir.y / size.y * (height - 1) as f64);
        Patches { bicubic, u }
    }
}

/// f(t) = q(t − t0) on one patch: z(t) − base − H(t − t0), a polynomial of degree 6.
#[derive(Clone, Copy, Debug)]
struct CellPoly {
    t0: f64,
    /// Coefficients of q, lowest first.
    q: [f64; 7],
}

impl CellPoly {
    /// f along `ray` from t0 in march cell (i, j), which is patch (i, rows − 1 − j).
    fn new(hf: &Heightfield, patches: &Patches, ray: &Ray, t0: f64, (i, j): (usize, usize)) -> CellPoly {
        let p = ray.at(t0);
        let g = hf.to_grid(p.truncate());
        let (col, row) = (i, patches.bicubic.cells().1 - 1 - j);
        let h = patches.bicubic.along((col, row), (g.x - col as f64, g.y - row as f64), patches.u);
        let mut q = h.map(|c| -c);
        q[0] += p.z - hf.base;
        q[1] += ray.dir.z;
        CellPoly { t0, q }
    }

    /// q(t − t0), by Horner's rule.
    fn value(&self, t: f64) -> f64 {
        let s = t - self.t0;
        self.q.iter().rev().fold(0.0, |acc, c| acc * s + c)
    }

    /// q(t − t0) and q′(t − t0).
    fn value_and_slope(&self, t: f64) -> (f64, f64) {
        let s = t - self.t0;
        self.q.iter().rev().fold((0.0, 0.0), |(v, d), c| (v * s + c, d * s + v))
    }

    /// q on [t0, t0 + len] from its Bernstein coefficients there, when they all lie beyond
    /// `margin` on the side of `sign` (q then keeps that sign on the whole interval, as a
    /// polynomial lies within the hull of its Bernstein coefficients): q at the end.
    fn end_if_keeps_sign(&self, len: f64, sign: f64, margin: f64) -> Option<f64> {
        let mut scaled = self.q;
        let mut power = 1.0;
        for c in &mut scaled {
            *c *= power;
            power *= len;
        }
        let mut end = 0.0;
        for (i, weights) in TO_BERNSTEIN_6.iter().enumerate() {
            let b: f64 = weights.iter().zip(&scaled).take(i + 1).map(|(w, c)| w * c).sum();
            let beyond = b * sign;
            if beyond.is_nan() || beyond <= margin {
                return None;
            }
            end = b;
        }
        Some(end)
    }
}

/// C(i, k)/C(6, k) at [i][k]: monomial to Bernstein coefficients of degree 6.
const TO_BERNSTEIN_6: [[f64; 7]; 7] = {
    const fn choose(n: usize, k: usize) -> f64 {
        let (mut r, mut i) = (1.0, 0);
        while i < k {
            r = r * (n - i) as f64 / (i + 1) as f64;
            i += 1;
        }
        r
    }
    let mut t = [[0.0; 7]; 7];
    let mut i = 0;
    while i < 7 {
        let mut k = 0;
        while k <= i {
            t[i][k] = choose(i, k) / choose(6, k);
            k += 1;
        }
        i += 1;
    }
    t
};

/// What bounds f along a segment: |f′| ≤ `slope` and, where known, |f″| ≤ `curvature`.
#[derive(Clone, Copy, Debug)]
struct Bound {
    slope: f64,
    curvature: Option<f64>,
}

impl March<'_> {
    /// The march from t0 to t1: through the grid, or with the global bound.
    fn walk(&mut self, t0: f64, t1: f64) -> Option<f64> {
        let (hf, ray) = (self.hf, self.ray);
        // An eye on the surface must not see it at t = 0: start one floor step out.
        if t0 <= 0.0 {
            self.units += hf.terms();
            if hf.f(ray, 0.0).abs() <= self.tolerance {
                self.last.t = self.min_step;
            }
        }
        if let Some(grid) = &hf.grid {
            return self.through_grid(grid, t1);
        }
        let t0 = self.last.t;
        self.last.f = self.value(t0);
        if self.last.f.abs() <= self.tolerance {
            return Some(t0);
        }
        self.segment(t0, t1, hf.global_bound(ray))
    }

    /// f(t): from the cell's polynomial where there is one.
    fn value(&mut self, t: f64) -> f64 {
        match &self.poly {
            Some(p) => {
                self.units += 1;
                p.value(t)
            }
            None => {
                self.units += self.hf.terms();
                self.hf.f(self.ray, t)
            }
        }
    }

    /// f(t), and f′(t) where the segment's bound has a curvature (Taylor steps use it).
    fn eval(&mut self, t: f64, bound: Bound) -> (f64, Option<f64>) {
        if bound.curvature.is_none() {
            return (self.value(t), None);
        }
        let (f, df) = match &self.poly {
            Some(p) => {
                self.units += 1;
                p.value_and_slope(t)
            }
            None => {
                self.units += self.hf.terms();
                let (f, df, g) = self.hf.f_slope_gradient(self.ray, t);
                self.gradient = Some((t, g));
                (f, df)
            }
        };
        (f, Some(df))
    }

    /// Marches [a, b] with safe steps (at least the floor); the root, if f changes sign
    /// since the last evaluation (also one made before this segment) or comes within the
    /// tolerance of 0. A step is the larger of two that cannot pass a root: |f|/slope, and
    /// where |f″| is bounded, the first zero of the Taylor lower bound
    /// |f| + g′·s − ½·curvature·s² (g′ the derivative of |f|), which approaches a
    /// surface as fast as Newton's method does. Once the Taylor upper bound reaches 0
    /// where f is surely still monotone, the step goes there: exactly one root lies
    /// before it, bracketed.
    fn segment(&mut self, a: f64, b: f64, bound: Bound) -> Option<f64> {
        let mut t = a;
        let (mut f, mut df) = if a > self.last.t || (bound.curvature.is_some() && self.last.df.is_none()) {
            self.eval(a, bound)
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
                let mut calls = 0;
                let root = match &self.poly {
                    Some(p) => {
                        refine_with_slope(|s| p.value_and_slope(s), ta, t, fa, f, tolerance, &mut calls)
                    }
                    None => {
                        // Newton with the slope, keeping ∇h at the last point for the normal.
                        let last = Cell::new(None);
                        let g = |s: f64| {
                            let (f, df, g) = self.hf.f_slope_gradient(self.ray, s);
                            last.set(Some((s, g)));
                            (f, df)
                        };
                        let root = refine_with_slope(g, ta, t, fa, f, tolerance, &mut calls);
                        self.gradient = last.get().or(self.gradient);
                        root
                    }
                };
                self.units += calls * if self.poly.is_some() { 1 } else { self.hf.terms() };
                return Some(root);
            }
            self.last = Sample { t, f, df };
            if t >= b {
                return None;
            }
            let next = self.next(t, f, df, b, bound);
            // Far from the origin a step can be below half an ulp of t: move on by one ulp at
            // least, so the march always ends (t < b here, so the next double is ≤ b).
            t = if next > t { next } else { t.next_up() };
            (f, df) = self.eval(t, bound);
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
            self.units += hf.terms();
            let (f, df, g) = hf.f_slope_gradient(ray, ta);
            self.gradient = Some((ta, g));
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
                let at = (x.index as usize, y.index as usize);
                self.poly = self.patches.as_ref().map(|p| CellPoly::new(hf, p, ray, sa, at));
                self.units += if self.poly.is_some() { hf.terms() } else { 0 };
                // A patch whose polynomial surely keeps the sign f had is passed at once.
                let sign = self.last.f.signum();
                match self.poly.and_then(|p| p.end_if_keeps_sign(sb - sa, sign, self.tolerance)) {
                    Some(end) => self.last = Sample { t: sb, f: end, df: None },
                    None => {
                        if let Some(t) = self.segment(sa, sb, bound) {
                            return Some(t);
                        }
                    }
                }
            }
            if tb >= t1 {
                return None;
            }
            ta = tb;
            let left = if x.next <= y.next { x.advance() } else { y.advance() };
            if left {
                // Rounding put the ray out of the grid before t1: finish with the global bound.
                self.poly = None;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::surface::heightfield::tests::{downwards, image};

    /// Rays over `hf` from many directions (steep, grazing, along an axis), with a point
    /// of each inside the domain.
    fn rays() -> Vec<Ray> {
        (0..40)
            .map(|i| {
                let k = f64::from(i);
                let elevation = (5.0 + 2.0 * k).to_radians();
                let azimuth = if i % 10 == 0 { 0.0 } else { k * 0.9 };
                let dir = downwards(elevation, azimuth);
                let target = DVec3::new((k * 0.37).sin() * 1.5, (k * 0.53).cos() * 1.2, 0.1);
                Ray { origin: target - 5.0 * dir, dir }
            })
            .collect()
    }

    /// The march cell of a point of the domain.
    fn cell_of(hf: &Heightfield, p: DVec3) -> (usize, usize) {
        let grid = hf.grid.as_ref().unwrap();
        let c = (p.truncate() - hf.min) / grid.cell;
        ((c.x as usize).min(grid.nx - 1), (c.y as usize).min(grid.ny - 1))
    }

    #[test]
    fn bernstein_signs_by_hand() {
        // 1 + s on [0, 1]: Bernstein coefficients 1 … 2, so positive, and 2 at the end.
        let rising = CellPoly { t0: 0.0, q: [1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0] };
        assert_eq!(rising.end_if_keeps_sign(1.0, 1.0, 0.0), Some(2.0));
        assert_eq!(rising.end_if_keeps_sign(1.0, -1.0, 0.0), None);
        // Beyond the margin only: 1 + s is not surely above 1.5 on [0, 1].
        assert_eq!(rising.end_if_keeps_sign(1.0, 1.0, 1.5), None);
        // 1 − 3s has its root at ⅓.
        let falling = CellPoly { t0: 0.0, q: [1.0, -3.0, 0.0, 0.0, 0.0, 0.0, 0.0] };
        assert_eq!(falling.end_if_keeps_sign(1.0, 1.0, 0.0), None);
        assert!(falling.end_if_keeps_sign(0.25, 1.0, 0.0).is_some_and(|e| (e - 0.25).abs() < 1e-15));
        // s⁶ − ½ around t0 = 2, by Horner: (2.5 − 2)⁶ − ½.
        let sixth = CellPoly { t0: 2.0, q: [-0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0] };
        assert_eq!(sixth.value(2.5), 0.5f64.powi(6) - 0.5);
        assert_eq!(sixth.value_and_slope(2.5), (0.5f64.powi(6) - 0.5, 6.0 * 0.5f64.powi(5)));
    }

    /// The polynomial of a heightmap's patch along a ray is f there, value and slope, to
    /// rounding, on both sides of where it was written (a march cell is its patch).
    #[test]
    fn a_patch_polynomial_is_the_bicubic_along_the_ray() {
        let hf = image();
        let (bicubic, HeightKind::Image(map)) = (hf.bicubic.as_ref().unwrap(), &hf.kind) else {
            unreachable!()
        };
        let grid = hf.grid.as_ref().unwrap();
        assert_eq!(bicubic.cells(), (grid.nx, grid.ny), "the march cells are the patches");
        let mut checked = 0;
        for ray in rays() {
            let patches = Patches::new(&hf, bicubic, map.width, map.height, &ray);
            let Some((t0, t1)) = hf.clip(&ray) else { continue };
            for k in 0..50 {
                let ta = t0 + (t1 - t0) * (f64::from(k) + 0.5) / 50.0;
                let p = ray.at(ta);
                if p.truncate().cmplt(hf.min).any() || p.truncate().cmpgt(hf.max).any() {
                    continue;
                }
                let poly = CellPoly::new(&hf, &patches, &ray, ta, cell_of(&hf, p));
                for ds in [-1e-3, 0.0, 1e-3, 0.01] {
                    let t = ta + ds;
                    if cell_of(&hf, ray.at(t)) != cell_of(&hf, p) {
                        continue;
                    }
                    let (f, df, _) = hf.f_slope_gradient(&ray, t);
                    let (q, dq) = poly.value_and_slope(t);
                    assert!((q - f).abs() <= 1e-13, "value {q} vs {f}");
                    assert!((dq - df).abs() <= 1e-11 * (1.0 + df.abs()), "slope {dq} vs {df}");
                    assert_eq!(poly.value(t), q);
                    checked += 1;
                }
            }
        }
        assert!(checked > 2000, "{checked}");
    }

    /// A patch passed over because its Bernstein coefficients all have one sign has no sign
    /// change of f on the ray's way through it (dense samples); and the test passes over
    /// some patches and keeps others.
    #[test]
    fn a_patch_passed_by_its_bernstein_coefficients_has_no_root() {
        let hf = image();
        let (bicubic, HeightKind::Image(map)) = (hf.bicubic.as_ref().unwrap(), &hf.kind) else {
            unreachable!()
        };
        let (mut passed, mut kept) = (0, 0);
        for ray in rays() {
            let patches = Patches::new(&hf, bicubic, map.width, map.height, &ray);
            let Some((t0, t1)) = hf.clip(&ray) else { continue };
            let n = 400;
            let mut ta = t0;
            while ta < t1 {
                // The part of the ray in this cell, found by stepping.
                let at = cell_of(&hf, ray.at(ta));
                let step = (t1 - t0) / f64::from(n);
                let mut tb = ta;
                while tb < t1 && cell_of(&hf, ray.at(tb)) == at {
                    tb += step;
                }
                // Back to where the cell ends, by bisection.
                let (mut inside, mut outside) = ((tb - step).max(ta), tb.min(t1));
                for _ in 0..60 {
                    let mid = 0.5 * (inside + outside);
                    if cell_of(&hf, ray.at(mid)) == at { inside = mid } else { outside = mid }
                }
                let tb = if tb >= t1 { t1 } else { outside };
                let poly = CellPoly::new(&hf, &patches, &ray, ta, at);
                let sign = hf.f(&ray, ta).signum();
                match poly.end_if_keeps_sign(tb - ta, sign, 1e-12) {
                    Some(end) => {
                        passed += 1;
                        for k in 0..=200 {
                            let t = ta + (tb - ta) * f64::from(k) / 200.0;
                            assert_eq!(
                                hf.f(&ray, t).signum(),
                                sign,
                                "a root at t = {t} in a patch passed over"
                            );
                        }
                        assert!((end - hf.f(&ray, tb)).abs() <= 1e-12, "end {end} vs {}", hf.f(&ray, tb));
                    }
                    None => kept += 1,
                }
                ta = tb;
            }
        }
        assert!(passed > 50 && kept > 10, "passed {passed}, kept {kept}");
    }
}
