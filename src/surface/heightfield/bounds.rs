//! Bounds of h over the domain and over the cells of a grid: per cell, h's lowest and
//! highest values, a bound of |∇h| (Lipschitz) and of the Hessian's norm (curvature),
//! exact or conservative for each kind, so that the march can skip the space above and
//! below the surface and take safe steps near it.

use super::heightmap::PatchBounds;
use super::{Bump, HeightKind, HeightMap, Wave};
use glam::DVec2;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Bounds of h and |∇h| over one cell of a [`CellGrid`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct CellBounds {
    /// h ≥ lo in the cell (base included).
    pub lo: f64,
    /// h ≤ hi in the cell (base included).
    pub hi: f64,
    /// |∇h| ≤ k in the cell.
    pub k: f64,
    /// ‖∇²h‖ ≤ m in the cell (the Hessian's spectral norm).
    pub m: f64,
}

/// A uniform grid of nx × ny cells over the domain with bounds per cell, row-major from
/// the min-y row.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct CellGrid {
    pub nx: usize,
    pub ny: usize,
    /// Size of one cell.
    pub cell: DVec2,
    pub bounds: Vec<CellBounds>,
    /// Coarser levels, halving each axis on its own: level (lx, ly) at index
    /// ly·`x_levels` + lx holds the bounds of blocks of 2^lx × 2^ly cells, as (columns,
    /// bounds); level (0, 0) is `bounds` and is not repeated here (its entry is empty).
    levels: Vec<(usize, Vec<CellBounds>)>,
    /// Levels along x: 1 + ⌈log₂ nx⌉.
    x_levels: usize,
}

/// The bounds of both a and b.
fn union(a: CellBounds, b: CellBounds) -> CellBounds {
    CellBounds { lo: a.lo.min(b.lo), hi: a.hi.max(b.hi), k: a.k.max(b.k), m: a.m.max(b.m) }
}

/// Levels of blocks of 2^lx × 2^ly cells over an nx × ny grid of `bounds` (see
/// [`CellGrid`]), and how many levels there are along x.
fn levels(nx: usize, ny: usize, bounds: &[CellBounds]) -> (Vec<(usize, Vec<CellBounds>)>, usize) {
    let count = |n: usize| (usize::BITS - (n - 1).leading_zeros()) as usize + 1;
    let (x_levels, y_levels) = (count(nx), count(ny));
    let mut levels: Vec<(usize, Vec<CellBounds>)> = Vec::with_capacity(x_levels * y_levels);
    for ly in 0..y_levels {
        for lx in 0..x_levels {
            let (w, h) = (nx.div_ceil(1 << lx), ny.div_ceil(1 << ly));
            let level = if (lx, ly) == (0, 0) {
                Vec::new()
            } else {
                // From the level one step finer along one axis.
                let (finer, along_x) =
                    if lx > 0 { (ly * x_levels + lx - 1, true) } else { ((ly - 1) * x_levels, false) };
                let (fw, fh) = (
                    nx.div_ceil(1 << (lx - usize::from(along_x))),
                    ny.div_ceil(1 << (ly - usize::from(!along_x))),
                );
                let below = if finer == 0 { bounds } else { &levels[finer].1[..] };
                let at = |x: usize, y: usize| below[y.min(fh - 1) * fw + x.min(fw - 1)];
                (0..h)
                    .flat_map(|j| (0..w).map(move |i| (i, j)))
                    .map(|(i, j)| {
                        if along_x {
                            union(at(2 * i, j), at(2 * i + 1, j))
                        } else {
                            union(at(i, 2 * j), at(i, 2 * j + 1))
                        }
                    })
                    .collect()
            };
            levels.push((w, level));
        }
    }
    (levels, x_levels)
}
/// Cells per axis are about the domain's extent over this many of the narrowest bump's
/// widths (finer cells bound tighter but cost more cell steps)…
const CELLS_PER_WIDTH: f64 = 0.5;
/// …but at most this many.
const MAX_CELLS: usize = 96;
/// Wave grids: cells of this many of the shortest wavelength.
const CELLS_PER_WAVELENGTH: f64 = 0.25;
/// Heightmap grids: at most this many cells per axis (blocks of grid cells beyond it).
const MAX_IMAGE_CELLS: usize = 256;

impl CellGrid {
    /// An nx × ny grid over [min, max] whose cell bounds `bound(lo, hi)` gives for the
    /// rectangle [lo, hi]. Each cell's bounds hold on a slightly larger rectangle, so a ray
    /// that rounding puts in a neighbouring cell near an edge is still bounded.
    fn build(
        min: DVec2,
        max: DVec2,
        n: (usize, usize),
        bound: impl Fn(DVec2, DVec2, (usize, usize)) -> CellBounds,
    ) -> CellGrid {
        let (nx, ny) = n;
        let cell = (max - min) / DVec2::new(nx as f64, ny as f64);
        let pad = 1e-3 * cell;
        let mut bounds = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let lo = min + cell * DVec2::new(i as f64, j as f64) - pad;
                bounds.push(bound(lo, lo + cell + 2.0 * pad, (i, j)));
            }
        }
        let (levels, x_levels) = levels(nx, ny, &bounds);
        CellGrid { nx, ny, cell, bounds, levels, x_levels }
    }

    /// Bounds over the rectangle [lo, hi] (the cells at the domain's edge hold for where it
    /// reaches beyond): those of the ≤ 2 × 2 blocks of the finest level, along each axis,
    /// whose blocks hold it. `min` is the domain's lower corner.
    pub fn over(&self, min: DVec2, lo: DVec2, hi: DVec2) -> CellBounds {
        // Truncation is the floor here (negatives and NaN become 0).
        let index = |x: f64, cell: f64, n: usize| (((x / cell).max(0.0)) as usize).min(n - 1);
        let (mut i0, mut i1) =
            (index(lo.x - min.x, self.cell.x, self.nx), index(hi.x - min.x, self.cell.x, self.nx));
        let (mut j0, mut j1) =
            (index(lo.y - min.y, self.cell.y, self.ny), index(hi.y - min.y, self.cell.y, self.ny));
        let (mut lx, mut ly) = (0, 0);
        while i1 - i0 > 1 {
            (i0, i1, lx) = (i0 / 2, i1 / 2, lx + 1);
        }
        while j1 - j0 > 1 {
            (j0, j1, ly) = (j0 / 2, j1 / 2, ly + 1);
        }
        let (w, level) = &self.levels[ly * self.x_levels + lx];
        let (bounds, w) = if (lx, ly) == (0, 0) { (&self.bounds[..], self.nx) } else { (&level[..], *w) };
        let at = |i: usize, j: usize| bounds[j * w + i];
        union(union(at(i0, j0), at(i1, j0)), union(at(i0, j1), at(i1, j1)))
    }

    /// The grid for any kind but the plane, or `None`.
    pub fn for_kind(kind: &HeightKind, base: f64, min: DVec2, max: DVec2) -> Option<CellGrid> {
        match kind {
            HeightKind::Plane => None,
            HeightKind::Bumps(bumps) => Self::for_bumps(bumps, base, min, max),
            HeightKind::Waves(waves) => Self::for_waves(waves, base, min, max),
            HeightKind::Image(map) => Some(Self::for_image(map, base, min, max)),
        }
    }

    /// The grid for a sum of bumps over [min, max]: cells of half the narrowest width,
    /// each bump's bounds exact on a cell; `None` without bumps.
    fn for_bumps(bumps: &[Bump], base: f64, min: DVec2, max: DVec2) -> Option<CellGrid> {
        let narrowest = bumps.iter().map(|b| b.width).fold(f64::INFINITY, f64::min);
        if !(narrowest.is_finite() && narrowest > 0.0) {
            return None;
        }
        let n = cells(max - min, CELLS_PER_WIDTH * narrowest);
        // The sums are padded by a few ulps of the heights involved.
        let ulps = 1e-12 * (base.abs() + bumps.iter().map(|b| b.height.abs()).sum::<f64>());
        Some(Self::build(min, max, n, |lo, hi, _| {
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
            c
        }))
    }

    /// The grid for a sum of waves: cells of a quarter of the shortest wavelength, each
    /// wave's bounds exact on a cell ([`wave_bounds`]); `None` without waves.
    fn for_waves(waves: &[Wave], base: f64, min: DVec2, max: DVec2) -> Option<CellGrid> {
        let shortest = waves.iter().map(|w| w.wavelength).fold(f64::INFINITY, f64::min);
        if !(shortest.is_finite() && shortest > 0.0) {
            return None;
        }
        let n = cells(max - min, CELLS_PER_WAVELENGTH * shortest);
        let ulps = 1e-12 * (base.abs() + waves.iter().map(|w| w.amplitude.abs()).sum::<f64>());
        Some(Self::build(min, max, n, |lo, hi, _| {
            let mut c = CellBounds { lo: base - ulps, hi: base + ulps, k: 0.0, m: 0.0 };
            for w in waves {
                let b = wave_bounds(w, lo, hi);
                c.lo += b.lo;
                c.hi += b.hi;
                c.k += b.k;
                c.m += b.m;
            }
            // sin and cos are within an ulp or so; a relative margin covers them.
            c.k = c.k * (1.0 + 1e-9) + ulps;
            c.m = c.m * (1.0 + 1e-9) + ulps;
            c
        }))
    }

    /// The grid for a heightmap: one cell per grid cell, bounded by its bicubic patch
    /// ([`HeightMap::patch_bounds_exact`]); past [`MAX_IMAGE_CELLS`] per axis, blocks of
    /// grid cells bounded by the samples they interpolate ([`HeightMap::patch_bounds`]).
    fn for_image(map: &HeightMap, base: f64, min: DVec2, max: DVec2) -> CellGrid {
        let (gw, gh) = (map.width.saturating_sub(1).max(1), map.height.saturating_sub(1).max(1));
        let n = (gw.min(MAX_IMAGE_CELLS), gh.min(MAX_IMAGE_CELLS));
        let size = max - min;
        let grid_cell = DVec2::new(size.x / gw as f64, size.y / gh as f64);
        let ulps = 1e-12 * (base.abs() + map.scale.abs());
        let (_, _, per_cell) = map.bounds();
        let lipschitz = per_cell / grid_cell.min_element();
        Self::build(min, max, n, |lo, hi, (i, j)| {
            let b = if n == (gw, gh) {
                // Grid rows grow towards −y. The padding, 10⁻³ of a cell, widens the values
                // by the global slope times its length.
                let b = map.patch_bounds_exact(i, gh - 1 - j, grid_cell);
                let widen = lipschitz * 1e-3 * grid_cell.length();
                PatchBounds { lo: b.lo - widen, hi: b.hi + widen, ..b }
            } else {
                let to_grid =
                    |x: f64, extent: f64, cells: usize| (x / extent * cells as f64).clamp(0.0, cells as f64);
                let cols =
                    (to_grid(lo.x - min.x, size.x, gw).floor(), to_grid(hi.x - min.x, size.x, gw).ceil());
                let rows =
                    (to_grid(max.y - hi.y, size.y, gh).floor(), to_grid(max.y - lo.y, size.y, gh).ceil());
                let (cols, rows) = ((cols.0 as usize, cols.1 as usize), (rows.0 as usize, rows.1 as usize));
                map.patch_bounds(cols, rows, grid_cell)
            };
            CellBounds { lo: base + b.lo - ulps, hi: base + b.hi + ulps, k: b.k, m: b.m }
        })
    }

    /// The lowest and highest bounds over all cells.
    #[must_use]
    pub fn z_range(&self) -> (f64, f64) {
        self.bounds
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| (lo.min(c.lo), hi.max(c.hi)))
    }
}

/// Cells per axis for cells of about `cell` over `size`, within 1 … [`MAX_CELLS`].
fn cells(size: DVec2, cell: f64) -> (usize, usize) {
    let count = |extent: f64| ((extent / cell).ceil() as usize).clamp(1, MAX_CELLS);
    (count(size.x), count(size.y))
}

/// One wave A·sin(arg) over the rectangle [lo, hi], arg = 2π·(k·p)/λ + φ: arg spans an
/// interval there, on which sin's extremes, max |cos| and max |sin| are exact; then
/// h ∈ A·[min sin, max sin], |∇h| ≤ |A|·(2π/λ)·max|cos|, ‖∇²h‖ ≤ |A|·(2π/λ)²·max|sin|
/// (the Hessian is −A·(2π/λ)²·sin(arg)·k·kᵀ).
fn wave_bounds(w: &Wave, lo: DVec2, hi: DVec2) -> CellBounds {
    let k = TAU / w.wavelength;
    let d = w.direction;
    let dot_min = (d.x * lo.x).min(d.x * hi.x) + (d.y * lo.y).min(d.y * hi.y);
    let dot_max = (d.x * lo.x).max(d.x * hi.x) + (d.y * lo.y).max(d.y * hi.y);
    let (a, b) = (k * dot_min + w.phase, k * dot_max + w.phase);
    // Whether [a, b] holds a point offset + n·period.
    let holds = |offset: f64, period: f64| ((a - offset) / period).ceil() * period + offset <= b;
    let (sa, sb) = (a.sin(), b.sin());
    let s_max = if holds(FRAC_PI_2, TAU) { 1.0 } else { sa.max(sb) };
    let s_min = if holds(-FRAC_PI_2, TAU) { -1.0 } else { sa.min(sb) };
    let cos_max = if holds(0.0, PI) { 1.0 } else { a.cos().abs().max(b.cos().abs()) };
    let sin_max = if holds(FRAC_PI_2, PI) { 1.0 } else { sa.abs().max(sb.abs()) };
    let amp = w.amplitude;
    let (v0, v1) = (amp * s_min, amp * s_max);
    CellBounds { lo: v0.min(v1), hi: v0.max(v1), k: amp.abs() * k * cos_max, m: amp.abs() * k * k * sin_max }
}

/// For one bump over the rectangle [lo, hi]: the least and greatest value of its Gaussian
/// exp(−r²/2w²) (at the farthest and nearest point to the centre), the greatest
/// |∇(h·exp(−r²/2w²))| = |h|/w · s·exp(−s²/2) with s = r/w, which rises up to s = 1 and
/// falls after it, and the greatest spectral norm of its Hessian
/// |h|/w² · max(|s² − 1|, 1)·exp(−s²/2) (eigenvalues (s² − 1) along the radius and −1
/// across it, times h/w²·exp(−s²/2)), which falls up to s = √2, rises to s = √3 and
/// falls after it.
#[must_use]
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

/// (min of h − base, max of h − base, Lipschitz bound K) for each kind over a domain of
/// extent `size`.
#[must_use]
pub(super) fn bounds(kind: &HeightKind, size: DVec2) -> (f64, f64, f64) {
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
