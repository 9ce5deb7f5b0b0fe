//! One-dimensional root finding along a ray: how far a function surely keeps its sign
//! given bounds on its slope and curvature, and the refinement of a bracketed root.

/// The first s > 0 where g + dg·s − ½·m·s² = 0 (∞ if none): how far a function at g > 0
/// with slope dg and |second derivative| ≤ m surely stays positive. Written in the form
/// that stays accurate as m → 0.
#[must_use]
pub(super) fn taylor_step(g: f64, dg: f64, m: f64) -> f64 {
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
#[must_use]
pub(super) fn crossing_step(g: f64, dg: f64, m: f64) -> Option<f64> {
    let discriminant = dg * dg - 2.0 * m * g;
    if !(dg < 0.0 && discriminant >= 0.0) {
        return None;
    }
    let s = 2.0 * g / (discriminant.sqrt() - dg);
    (dg + m * s < 0.0 && s.is_finite()).then_some(s)
}

/// The root of g in [a, b], where g(a) = `ga` and g(b) = `gb` have opposite signs and `g`
/// returns g and its slope: Newton's method kept inside the bracket (halving where a step
/// would leave it), which shrinks with every evaluation. It stops where |g| ≤
/// `g_tolerance`, where two successive estimates agree to 10⁻¹³ of the ray parameter, or
/// where the bracket is two adjacent doubles; at most 200 evaluations, counted in `calls`.
/// The root returned is the last point evaluated but where the bracket ran out.
#[must_use]
pub(super) fn refine_with_slope(
    g: impl Fn(f64) -> (f64, f64),
    mut a: f64,
    mut b: f64,
    ga: f64,
    gb: f64,
    g_tolerance: f64,
    calls: &mut u64,
) -> f64 {
    let tolerance = 1e-13 * a.abs().max(b.abs()).max(1.0);
    let sign_a = ga.signum();
    // Start where the secant crosses, or in the middle.
    let mut t = a - ga * (b - a) / (gb - ga);
    if !(t > a && t < b) {
        t = 0.5 * (a + b);
    }
    for _ in 0..200 {
        let (gt, dg) = g(t);
        *calls += 1;
        if gt.abs() <= g_tolerance {
            return t;
        }
        if gt.signum() == sign_a {
            a = t;
        } else {
            b = t;
        }
        let mut next = t - gt / dg;
        if !(next > a && next < b) {
            next = 0.5 * (a + b);
            if next <= a || next >= b {
                return b;
            }
        }
        if (next - t).abs() <= tolerance {
            // t is as good, and was evaluated (its caller may keep what it worked out there).
            return t;
        }
        t = next;
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::assert_close;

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
    fn refine_with_slope_converges_in_a_few_steps_and_stays_in_the_bracket() {
        let mut calls = 0;
        let g = |x: f64| (x * x * x - 2.0, 3.0 * x * x);
        let root = refine_with_slope(g, 0.0, 3.0, -2.0, 25.0, 0.0, &mut calls);
        let exact = 2f64.cbrt();
        assert!((root - exact).abs() <= 1e-13 * exact, "{root} vs {exact}");
        assert!(calls < 15, "{calls} evaluations");
        // Next to a triple root: (x − 1)³ − 10⁻⁹ on [0, 3] has its one root at 1 + 10⁻³, where
        // the slope nearly vanishes and Newton from far away would overshoot; the bracket
        // keeps every step inside.
        let mut calls = 0;
        let h = |x: f64| ((x - 1.0).powi(3) - 1e-9, 3.0 * (x - 1.0).powi(2));
        let r = refine_with_slope(h, 0.0, 3.0, h(0.0).0, h(3.0).0, 1e-18, &mut calls);
        assert!((r - 1.001).abs() < 1e-9, "{r} after {calls}");
        assert!(calls < 100, "{calls} evaluations");
        // Flat then steep, with a slope of 0 at the start: still converges.
        let k = |x: f64| if x < 0.9 { (-1e-12, 0.0) } else { (x - 0.9, 1.0) };
        let r = refine_with_slope(k, 0.0, 1.0, -1e-12, 0.1, 0.0, &mut 0);
        assert!((r - 0.9).abs() < 1e-12, "{r}");
        // With a tolerance on g it stops early, still inside the bracket and close to the root.
        let r = refine_with_slope(|x: f64| (x * x - 2.0, 2.0 * x), 1.0, 2.0, -1.0, 2.0, 1e-13, &mut 0);
        assert!((r * r - 2.0).abs() <= 1e-13 && r > 1.0 && r < 2.0, "{r}");
    }
}
