//! Heightmaps: grayscale samples on a grid, interpolated by bicubic Catmull-Rom, and the
//! bounds of that interpolant over blocks of cells.

use glam::DVec2;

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

impl HeightMap {
    /// The sample at (col, row), clamped to the grid.
    #[must_use]
    pub(super) fn at(&self, col: isize, row: isize) -> f64 {
        let c = col.clamp(0, self.width as isize - 1) as usize;
        let r = row.clamp(0, self.height as isize - 1) as usize;
        f64::from(self.samples[r * self.width + c])
    }

    /// scale·value and its gradient in domain units at grid point g; `size` is the domain's
    /// extent (so grid cells are size/(n − 1) long).
    #[must_use]
    pub(super) fn sample(&self, g: DVec2, size: DVec2) -> (f64, DVec2) {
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
    #[must_use]
    pub(super) fn bounds(&self) -> (f64, f64, f64) {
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
#[must_use]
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

/// How far Catmull-Rom strays from its 4 × 4 samples, per unit of their range r = max − min
/// (t ∈ [0, 1] along each axis; w, w′, w″ the weights and their derivatives):
/// Σ|w| ≤ 1.25, so the product weights w_i·w_j (sum 1, absolute sum ≤ 1.5625) have
/// negative ones adding up to at most 0.28125 and h ∈ [min − 0.28125·r, max + 0.28125·r]; Σw′ = Σw″ = 0 with Σ|w′| ≤ 3
/// and Σ|w″| ≤ 12, so |∂h/∂x| ≤ 1.25·1.5·r, |∂²h/∂x²| ≤ 1.25·6·r and |∂²h/∂x∂y| ≤ 1.5·3·r
/// per cell length (squared).
const OVERSHOOT: f64 = 0.28125;
const SLOPE: f64 = 1.875;
const BEND: f64 = 7.5;
const TWIST: f64 = 4.5;

/// Bounds of scale × the interpolant over a block of grid cells.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct PatchBounds {
    /// Lowest and highest value.
    pub lo: f64,
    pub hi: f64,
    /// |∇| ≤ k in domain units.
    pub k: f64,
    /// ‖Hessian‖ ≤ m in domain units.
    pub m: f64,
}

impl HeightMap {
    /// Bounds over grid columns [c0, c1] and rows [r0, r1] (grid coordinates, cells of
    /// `cell` domain units): from the samples that any point there interpolates.
    #[must_use]
    pub(super) fn patch_bounds(
        &self,
        cols: (usize, usize),
        rows: (usize, usize),
        cell: DVec2,
    ) -> PatchBounds {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for r in rows.0 as isize - 1..=rows.1 as isize + 2 {
            for c in cols.0 as isize - 1..=cols.1 as isize + 2 {
                let s = self.at(c, r);
                lo = lo.min(s);
                hi = hi.max(s);
            }
        }
        let (range, scale) = (hi - lo, self.scale.abs());
        let (a, b) = (self.scale * (lo - OVERSHOOT * range), self.scale * (hi + OVERSHOOT * range));
        let r = scale * range * 1.01;
        let (hx, hy) = (SLOPE * r / cell.x, SLOPE * r / cell.y);
        let (hxx, hyy, hxy) =
            (BEND * r / (cell.x * cell.x), BEND * r / (cell.y * cell.y), TWIST * r / (cell.x * cell.y));
        let m = (hxx * hxx + hyy * hyy + 2.0 * hxy * hxy).sqrt();
        PatchBounds { lo: a.min(b), hi: a.max(b), k: hx.hypot(hy), m }
    }
}

/// Catmull-Rom's weights as polynomials: `BASIS[i][a]` is the coefficient of t^a in w_i(t).
const BASIS: [[f64; 4]; 4] =
    [[0.0, -0.5, 1.0, -0.5], [1.0, 0.0, -2.5, 1.5], [0.0, 0.5, 2.0, -1.5], [0.0, 0.0, -0.5, 0.5]];

/// Heightmaps with more grid cells than this are sampled directly (the patches would take
/// 128 bytes per cell).
const MAX_PATCHES: usize = 1 << 18;

/// A heightmap's interpolant as one bicubic polynomial per grid cell, scale included:
/// h = Σ c[a][b]·tx^a·ty^b at (tx, ty) ∈ [0, 1]² in the cell; evaluated by Horner's rule
/// instead of weighting 16 samples each time.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Bicubic {
    cols: usize,
    rows: usize,
    /// c[a][b] at index 4a + b, per cell, row-major.
    coefficients: Vec<[f64; 16]>,
    /// 1 / a grid cell's size in domain units.
    inv_cell: DVec2,
}

impl Bicubic {
    /// The patches of `map` over a domain of extent `size`, or `None` for a map too large.
    #[must_use]
    pub fn new(map: &HeightMap, size: DVec2) -> Option<Bicubic> {
        let (cols, rows) = (map.width.checked_sub(1)?.max(1), map.height.checked_sub(1)?.max(1));
        if cols * rows > MAX_PATCHES {
            return None;
        }
        let coefficients =
            (0..rows).flat_map(|r| (0..cols).map(move |c| (c, r))).map(|(c, r)| patch(map, c, r)).collect();
        let inv_cell = DVec2::new(cols as f64 / size.x, rows as f64 / size.y);
        Some(Bicubic { cols, rows, coefficients, inv_cell })
    }

    /// The cell holding grid point g and g's place (tx, ty) in it.
    fn cell(&self, g: DVec2) -> (&[f64; 16], f64, f64) {
        // Truncation is the floor here (negatives and NaN become 0), without a libm call.
        let c = (g.x.max(0.0) as usize).min(self.cols - 1);
        let r = (g.y.max(0.0) as usize).min(self.rows - 1);
        (&self.coefficients[r * self.cols + c], g.x - c as f64, g.y - r as f64)
    }

    /// h at grid point g.
    #[must_use]
    pub fn value(&self, g: DVec2) -> f64 {
        let (c, tx, ty) = self.cell(g);
        let r = |b: usize| ((c[12 + b] * tx + c[8 + b]) * tx + c[4 + b]) * tx + c[b];
        ((r(3) * ty + r(2)) * ty + r(1)) * ty + r(0)
    }

    /// h and ∇h (domain units; rows grow towards −y) at grid point g.
    #[must_use]
    pub fn value_and_gradient(&self, g: DVec2) -> (f64, DVec2) {
        let (c, tx, ty) = self.cell(g);
        let r: [f64; 4] = std::array::from_fn(|b| ((c[12 + b] * tx + c[8 + b]) * tx + c[4 + b]) * tx + c[b]);
        let dr: [f64; 4] = std::array::from_fn(|b| (3.0 * c[12 + b] * tx + 2.0 * c[8 + b]) * tx + c[4 + b]);
        let h = ((r[3] * ty + r[2]) * ty + r[1]) * ty + r[0];
        let hx = ((dr[3] * ty + dr[2]) * ty + dr[1]) * ty + dr[0];
        let hy = (3.0 * r[3] * ty + 2.0 * r[2]) * ty + r[1];
        (h, DVec2::new(hx * self.inv_cell.x, -hy * self.inv_cell.y))
    }
}

impl Bicubic {
    /// Per patch, row-major, c[a][b] at index 4a + b.
    #[must_use]
    pub fn coefficients(&self) -> &[[f64; 16]] {
        &self.coefficients
    }

    /// Patches along each axis: (columns, rows).
    #[must_use]
    pub fn cells(&self) -> (usize, usize) {
        (self.cols, self.rows)
    }

    /// The patch (col, row) along a line through it: the coefficients of
    /// H(s) = h(tx₀ + u_x·s, ty₀ + u_y·s), a polynomial of degree 6 in s, lowest first. The
    /// patch is first written around (tx₀, ty₀) (a Taylor shift along each axis), then
    /// Σ e_ab·X^a·Y^b with X = u_x·s, Y = u_y·s.
    #[must_use]
    pub fn along(
        &self,
        (col, row): (usize, usize),
        (tx0, ty0): (f64, f64),
        (ux, uy): (f64, f64),
    ) -> [f64; 7] {
        let c = &self.coefficients[row * self.cols + col];
        // p(x₀ + X) for the cubic p = [p0, p1, p2, p3], as a cubic in X.
        let shift = |[p0, p1, p2, p3]: [f64; 4], x0: f64| {
            [
                ((p3 * x0 + p2) * x0 + p1) * x0 + p0,
                (3.0 * p3 * x0 + 2.0 * p2) * x0 + p1,
                3.0 * p3 * x0 + p2,
                p3,
            ]
        };
        let mut e = [[0.0; 4]; 4];
        for b in 0..4 {
            let along_x = shift([c[b], c[4 + b], c[8 + b], c[12 + b]], tx0);
            for (a, v) in along_x.into_iter().enumerate() {
                e[a][b] = v;
            }
        }
        let powers = |u: f64| [1.0, u, u * u, u * u * u];
        let (px, py) = (powers(ux), powers(uy));
        let mut h = [0.0; 7];
        for (a, row) in e.into_iter().enumerate() {
            for (b, v) in shift(row, ty0).into_iter().enumerate() {
                h[a + b] += v * px[a] * py[b];
            }
        }
        h
    }
}

impl HeightMap {
    /// Bounds over grid cell (col, row) of `cell` domain units from its bicubic patch: the
    /// ranges of the Bernstein coefficients of h and of its first and second derivatives
    /// (a polynomial on [0, 1]² lies between its least and greatest Bernstein coefficient).
    #[must_use]
    pub(super) fn patch_bounds_exact(&self, col: usize, row: usize, cell: DVec2) -> PatchBounds {
        let c = patch(self, col, row);
        let coefficient = |a: usize, b: usize| c[4 * a + b];
        let derivative = |da: usize, db: usize| {
            let fall = |n: usize, d: usize| (0..d).map(|k| (n + d - k) as f64).product::<f64>();
            let d: [[f64; 4]; 4] = std::array::from_fn(|a| {
                std::array::from_fn(|b| {
                    let inside = a + da < 4 && b + db < 4;
                    if inside { fall(a, da) * fall(b, db) * coefficient(a + da, b + db) } else { 0.0 }
                })
            });
            bernstein_range(&d, 3 - da, 3 - db)
        };
        let (lo, hi) = derivative(0, 0);
        let abs = |(lo, hi): (f64, f64)| lo.abs().max(hi.abs()) * (1.0 + 1e-12);
        let (hx, hy) = (abs(derivative(1, 0)) / cell.x, abs(derivative(0, 1)) / cell.y);
        let hxx = abs(derivative(2, 0)) / (cell.x * cell.x);
        let hyy = abs(derivative(0, 2)) / (cell.y * cell.y);
        let hxy = abs(derivative(1, 1)) / (cell.x * cell.y);
        let m = (hxx * hxx + hyy * hyy + 2.0 * hxy * hxy).sqrt();
        let pad = 1e-12 * (lo.abs().max(hi.abs()));
        PatchBounds { lo: lo - pad, hi: hi + pad, k: hx.hypot(hy), m }
    }
}

/// The least and greatest Bernstein coefficient of Σ c[a][b]·x^a·y^b (degrees nx, ny ≤ 3)
/// on [0, 1]²: bounds of its values there.
#[must_use]
fn bernstein_range(c: &[[f64; 4]; 4], nx: usize, ny: usize) -> (f64, f64) {
    // b_i = Σ_{a ≤ i} C(i, a)/C(n, a) · c_a, along one axis.
    let convert = |v: [f64; 4], n: usize| -> [f64; 4] {
        std::array::from_fn(|i| (0..=i.min(n)).map(|a| TO_BERNSTEIN[n][i][a] * v[a]).sum())
    };
    let mut along_x = [[0.0; 4]; 4];
    for b in 0..=ny {
        let bx = convert([c[0][b], c[1][b], c[2][b], c[3][b]], nx);
        for i in 0..=nx {
            along_x[i][b] = bx[i];
        }
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for row in along_x.iter().take(nx + 1) {
        let by = convert(*row, ny);
        for v in by.iter().take(ny + 1) {
            (lo, hi) = (lo.min(*v), hi.max(*v));
        }
    }
    (lo, hi)
}

/// C(i, a)/C(n, a) at [n][i][a], for degrees n ≤ 3: monomial to Bernstein coefficients.
const TO_BERNSTEIN: [[[f64; 4]; 4]; 4] = [
    [[1.0, 0.0, 0.0, 0.0], [0.0; 4], [0.0; 4], [0.0; 4]],
    [[1.0, 0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0], [0.0; 4], [0.0; 4]],
    [[1.0, 0.0, 0.0, 0.0], [1.0, 0.5, 0.0, 0.0], [1.0, 1.0, 1.0, 0.0], [0.0; 4]],
    [
        [1.0, 0.0, 0.0, 0.0],
        [1.0, 1.0 / 3.0, 0.0, 0.0],
        [1.0, 2.0 / 3.0, 1.0 / 3.0, 0.0],
        [1.0, 1.0, 1.0, 1.0],
    ],
];

/// c[a][b] = scale · Σ_j BASIS[j][b] · Σ_i BASIS[i][a]·s(c + i − 1, r + j − 1) for one cell.
fn patch(map: &HeightMap, col: usize, row: usize) -> [f64; 16] {
    let s: [[f64; 4]; 4] = std::array::from_fn(|j| {
        std::array::from_fn(|i| map.at(col as isize + i as isize - 1, row as isize + j as isize - 1))
    });
    // Along x first: t[a][j] = Σ_i BASIS[i][a]·s[j][i].
    let t: [[f64; 4]; 4] =
        std::array::from_fn(|a| std::array::from_fn(|j| (0..4).map(|i| BASIS[i][a] * s[j][i]).sum()));
    std::array::from_fn(|k| {
        let (a, b) = (k / 4, k % 4);
        map.scale * (0..4).map(|j| BASIS[j][b] * t[a][j]).sum::<f64>()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bernstein_ranges_by_hand() {
        // x³: Bernstein (0, 0, 0, 1).
        let mut c = [[0.0; 4]; 4];
        c[3][0] = 1.0;
        assert_eq!(bernstein_range(&c, 3, 0), (0.0, 1.0));
        // (x − ½)² = x² − x + ¼: Bernstein (¼, −¼, ¼), so [−¼, ¼] (the true range is [0, ¼]).
        let mut c = [[0.0; 4]; 4];
        (c[0][0], c[1][0], c[2][0]) = (0.25, -1.0, 1.0);
        assert_eq!(bernstein_range(&c, 2, 0), (-0.25, 0.25));
        // x·y on [0, 1]²: Bernstein (0, 0; 0, 1).
        let mut c = [[0.0; 4]; 4];
        c[1][1] = 1.0;
        assert_eq!(bernstein_range(&c, 1, 1), (0.0, 1.0));
    }
}
