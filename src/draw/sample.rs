//! Smooth curves: adaptive sampling of a function in screen space, and clipping of the
//! resulting polyline to a rectangle.
//!
//! A curve is sampled at 64 even steps of its parameter and each step is halved, up
//! to 12 times, while the midpoint lies more than `tol` (0.1 device pixel) off the
//! chord, the chord is longer than 16 units, or one end is undefined and the other not
//! (to find where a function stops). Steps entirely beyond one side of the visible
//! rectangle are not refined. Lines are then cut to the rectangle in double precision,
//! because samples of `1/d²` near `d = 0` lie millions of units away and would lose all
//! precision (or overflow) as `f32` path coordinates.

use tiny_skia::Point;

use super::geom::Rect;

type P = (f64, f64);

const STEPS: usize = 64;
const MAX_DEPTH: u32 = 12;
const MAX_CHORD: f64 = 16.0;

fn finite(p: P) -> bool {
    p.0.is_finite() && p.1.is_finite()
}

/// Samples `map(u)` for `u` in `[0, 1]` into polylines (split where `map` is not
/// finite), refining until straight segments are within `tol` of the curve.
pub(crate) fn sample(map: &dyn Fn(f64) -> P, visible: Rect, tol: f64) -> Vec<Vec<P>> {
    let tol = if tol.is_finite() && tol > 0.0 { tol } else { 0.1 };
    let v = [visible.left, visible.top, visible.right, visible.bottom].map(f64::from);
    let mut pts = vec![map(0.0)];
    let mut prev = (0.0, pts[0]);
    for i in 1..=STEPS {
        let u = i as f64 / STEPS as f64;
        let p = map(u);
        refine(map, prev, (u, p), 0, tol, &v, &mut pts);
        prev = (u, p);
    }
    let mut out = Vec::new();
    for piece in pts.split(|p| !finite(*p)) {
        if piece.len() >= 2 {
            out.push(piece.to_vec());
        }
    }
    out
}

fn refine(
    map: &dyn Fn(f64) -> P,
    a: (f64, P),
    b: (f64, P),
    depth: u32,
    tol: f64,
    v: &[f64; 4],
    out: &mut Vec<P>,
) {
    if depth < MAX_DEPTH {
        let um = (a.0 + b.0) / 2.0;
        let m = map(um);
        if needs_split(a.1, m, b.1, tol, v) {
            refine(map, a, (um, m), depth + 1, tol, v, out);
            refine(map, (um, m), b, depth + 1, tol, v, out);
            return;
        }
    }
    out.push(b.1);
}

fn needs_split(a: P, m: P, b: P, tol: f64, v: &[f64; 4]) -> bool {
    match (finite(a), finite(m), finite(b)) {
        (true, true, true) => {}
        (false, false, false) => return false,
        _ => return true,
    }
    // All three beyond the same edge: invisible, leave it coarse.
    let beyond = |f: &dyn Fn(P) -> bool| f(a) && f(m) && f(b);
    if beyond(&|p| p.0 < v[0])
        || beyond(&|p| p.1 < v[1])
        || beyond(&|p| p.0 > v[2])
        || beyond(&|p| p.1 > v[3])
    {
        return false;
    }
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len = dx.hypot(dy);
    if len > MAX_CHORD {
        return true;
    }
    let dev = if len < 1e-12 {
        (m.0 - a.0).hypot(m.1 - a.1)
    } else {
        ((m.0 - a.0) * dy - (m.1 - a.1) * dx).abs() / len
    };
    dev > tol
}

/// Cuts a polyline to the rectangle: the visible runs, as `f32` points.
pub(crate) fn clip(points: &[P], r: Rect) -> Vec<Vec<Point>> {
    let (x0, y0, x1, y1) = (f64::from(r.left), f64::from(r.top), f64::from(r.right), f64::from(r.bottom));
    let to = |p: P| Point::from_xy(p.0 as f32, p.1 as f32);
    let mut runs: Vec<Vec<Point>> = Vec::new();
    let mut current: Vec<Point> = Vec::new();
    for w in points.windows(2) {
        match clip_segment(w[0], w[1], x0, y0, x1, y1) {
            Some((a, b, cut_end)) => {
                if current.is_empty() {
                    current.push(to(a));
                }
                current.push(to(b));
                if cut_end {
                    runs.push(std::mem::take(&mut current));
                }
            }
            None => {
                if current.len() >= 2 {
                    runs.push(std::mem::take(&mut current));
                }
                current.clear();
            }
        }
    }
    if current.len() >= 2 {
        runs.push(current);
    }
    runs.retain(|r| r.len() >= 2);
    runs
}

/// Liang–Barsky: the visible part of segment `a`–`b` and whether its end was cut.
fn clip_segment(a: P, b: P, x0: f64, y0: f64, x1: f64, y1: f64) -> Option<(P, P, bool)> {
    if !(finite(a) && finite(b)) {
        return None;
    }
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, a.0 - x0), (dx, x1 - a.0), (-dy, a.1 - y0), (dy, y1 - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| (a.0 + t * dx, a.1 + t * dy);
    Some((at(t0), at(t1), t1 < 1.0))
}

/// The runs of finite points of a polyline (a point that is not finite splits it), those
/// of two points or more.
pub(crate) fn finite_pieces(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    points
        .split(|p| !(p.0.is_finite() && p.1.is_finite()))
        .filter(|p| p.len() >= 2)
        .map(<[_]>::to_vec)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const VIS: Rect = Rect::from_ltrb(0.0, 0.0, 100.0, 100.0);

    #[test]
    fn straight_line_stays_coarse_curve_gets_refined() {
        let line = sample(&|u| (u * 100.0, 50.0), VIS, 0.1);
        assert_eq!(line.len(), 1);
        assert_eq!(line[0].len(), STEPS + 1);
        // A narrow peak needs more points than a line.
        let f = |u: f64| (u * 100.0, 100.0 - 100.0 * (-((u - 0.5) * 50.0).powi(2)).exp());
        let peak = sample(&f, VIS, 0.1);
        assert!(peak[0].len() > STEPS + 20, "{}", peak[0].len());
        // Every chord is within tolerance of the true curve at its midpoint.
        for w in peak[0].windows(2) {
            let (a, b) = (w[0], w[1]);
            let m = f((a.0 + b.0) / 200.0);
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let dev = ((m.0 - a.0) * dy - (m.1 - a.1) * dx).abs() / dx.hypot(dy);
            assert!(dev < 0.2, "chord off by {dev}");
        }
    }

    #[test]
    fn undefined_parts_split_the_curve() {
        let f = |u: f64| (u * 100.0, if (0.4..0.6).contains(&u) { f64::NAN } else { 50.0 });
        let parts = sample(&f, VIS, 0.1);
        assert_eq!(parts.len(), 2);
        assert!((parts[0].last().unwrap().0 - 40.0).abs() < 0.1);
        assert!((parts[1][0].0 - 60.0).abs() < 0.1);
        assert!(sample(&|_| (f64::NAN, 0.0), VIS, 0.1).is_empty());
    }

    #[test]
    fn far_away_points_are_cut_not_lost() {
        // 1/x² from x = 0: the first samples are at y = -inf and -1e9.
        let f = |u: f64| (u * 100.0, 100.0 - 1.0 / (u * u));
        let parts = sample(&f, VIS, 0.1);
        let runs: Vec<_> = parts.iter().flat_map(|p| clip(p, VIS)).collect();
        assert_eq!(runs.len(), 1);
        let first = runs[0][0];
        assert!(first.y.abs() < 1e-3 && (first.x - 10.0).abs() < 0.1, "{first:?}");
        assert!(runs[0].iter().all(|p| VIS.outset(1e-3).contains(*p)));
    }

    #[test]
    fn clip_splits_runs_that_leave_and_return() {
        let pts = [(-10.0, 50.0), (50.0, 50.0), (50.0, 150.0), (60.0, 150.0), (60.0, 50.0), (200.0, 50.0)];
        let runs = clip(&pts, VIS);
        assert_eq!(runs.len(), 2, "{runs:?}");
        assert_eq!(
            runs[0],
            vec![Point::from_xy(0.0, 50.0), Point::from_xy(50.0, 50.0), Point::from_xy(50.0, 100.0)]
        );
        assert_eq!(
            runs[1],
            vec![Point::from_xy(60.0, 100.0), Point::from_xy(60.0, 50.0), Point::from_xy(100.0, 50.0)]
        );
    }
}
