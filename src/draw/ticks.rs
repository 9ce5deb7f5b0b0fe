//! Tick positions and tick labels: 1-2-5 steps, degree steps, decades.
//!
//! Tick values are computed as `i·m·10^k` from integers (dividing by `10^-k` for
//! fractional steps) rather than by accumulating a step, so `0.1·3` comes out as the
//! double nearest 0.3 and labels never show `0.30000000000000004`.

/// Major (labelled) and minor (grid only) tick values, ascending.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Ticks {
    /// Labelled ticks.
    pub major: Vec<f64>,
    /// Unlabelled ticks between the majors (log axes).
    pub minor: Vec<f64>,
    /// The spacing of the majors (linear axes; the decade factor on log axes), used to
    /// choose how many decimals labels get.
    pub step: f64,
}

/// The multiples of `step` in `[lo, hi]`, `step = m·10^k`.
fn multiples(lo: f64, hi: f64, m: f64, k: i32) -> Vec<f64> {
    let step = m * 10f64.powi(k);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    if last.checked_sub(first).is_none_or(|n| !(0..=10_000).contains(&n)) {
        return Vec::new();
    }
    (first..=last)
        .map(|i| {
            let n = i as f64 * m;
            if k >= 0 { n * 10f64.powi(k) } else { n / 10f64.powi(-k) }
        })
        .collect()
}

/// Normalises a range: `None` unless both ends are finite; swapped when reversed.
fn ordered(a: f64, b: f64) -> Option<(f64, f64)> {
    (a.is_finite() && b.is_finite()).then(|| (a.min(b), a.max(b)))
}

/// Picks, among candidate steps `m·10^k`, the one whose tick count is closest to
/// `target` (ties go to the smaller step, i.e. more ticks).
fn best(lo: f64, hi: f64, target: usize, cands: &[(f64, i32)]) -> (Vec<f64>, f64) {
    let target = target.clamp(1, 100) as f64;
    let mut pick: Option<(f64, Vec<f64>, f64)> = None;
    for &(m, k) in cands {
        let t = multiples(lo, hi, m, k);
        if t.is_empty() {
            continue;
        }
        let cost = (t.len() as f64 - target).abs();
        if pick.as_ref().is_none_or(|(c, _, _)| cost < *c) {
            pick = Some((cost, t, m * 10f64.powi(k)));
        }
    }
    pick.map(|(_, t, s)| (t, s)).unwrap_or_default()
}

/// About `target` evenly spaced "nice" values in `[min, max]`: multiples of 1, 2 or 5
/// times a power of ten (e.g. `0..90`, 6 → 0, 20, 40, 60, 80).
///
/// A reversed range is swapped; a non-finite range (or one whose width overflows)
/// gives no ticks; an empty range (`min == max`) gives that one value.
#[must_use]
pub fn nice_ticks(min: f64, max: f64, target: usize) -> Ticks {
    let Some((lo, hi)) = ordered(min, max) else { return Ticks::default() };
    if !(hi - lo).is_finite() {
        return Ticks::default();
    }
    if hi - lo <= f64::EPSILON * hi.abs().max(1.0) {
        return Ticks { major: vec![lo], minor: Vec::new(), step: 1.0 };
    }
    let raw = (hi - lo) / target.clamp(1, 100) as f64;
    let k0 = raw.log10().floor() as i32;
    let mut cands = Vec::new();
    for k in k0 - 1..=k0 + 1 {
        for m in [1.0, 2.0, 5.0] {
            cands.push((m, k));
        }
    }
    let (major, step) = best(lo, hi, target, &cands);
    Ticks { major, minor: Vec::new(), step }
}

/// Ticks for an angle axis whose data are in radians: about `target` values at
/// multiples of 1, 2, 5, 10, 15, 30, 45, 90 or 180 degrees (e.g. `0..π/2`, 6 → every
/// 15°), returned in radians; `step` is in degrees.
#[must_use]
pub fn degree_ticks(min_rad: f64, max_rad: f64, target: usize) -> Ticks {
    let Some((lo, hi)) = ordered(min_rad.to_degrees(), max_rad.to_degrees()) else {
        return Ticks::default();
    };
    // Ascending, so that ties go to the smaller step.
    let cands = [1.0, 2.0, 5.0, 10.0, 15.0, 30.0, 45.0, 90.0, 180.0].map(|m| (m, 0));
    let (deg, step) = best(lo, hi, target, &cands);
    Ticks { major: deg.into_iter().map(f64::to_radians).collect(), minor: Vec::new(), step }
}

/// Ticks for a log10 axis over `[min, max]` (both must be positive): majors at the
/// decades — also at 2× and 5× when the range spans fewer than three decades, and at
/// every second or third decade when it spans more than nine — minors at the other
/// integer multiples of each decade. A non-positive or non-finite range gives no ticks.
#[must_use]
pub fn log_ticks(min: f64, max: f64) -> Ticks {
    let Some((lo, hi)) = ordered(min, max) else { return Ticks::default() };
    if lo <= 0.0 {
        return Ticks::default();
    }
    let (k0, k1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let decades = (hi / lo).log10();
    let every = if decades > 18.0 {
        (decades / 6.0).ceil() as i32
    } else if decades > 9.0 {
        2 + (decades > 14.0) as i32
    } else {
        1
    };
    let few = decades < 3.0;
    let in_range = |v: f64| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9);
    let (mut major, mut minor) = (Vec::new(), Vec::new());
    for k in k0..=k1 {
        for m in 1..10 {
            let v = if k >= 0 { m as f64 * 10f64.powi(k) } else { m as f64 / 10f64.powi(-k) };
            if !in_range(v) {
                continue;
            }
            let labelled = if m == 1 { k.rem_euclid(every) == 0 } else { few && (m == 2 || m == 5) };
            if labelled { major.push(v) } else { minor.push(v) }
        }
    }
    Ticks { major, minor, step: 10f64.powi(every) }
}

/// Formats a tick value with as many decimals as `step` needs and no trailing zeros,
/// with a real minus sign (U+2212) and never `-0`.
#[must_use]
pub fn format_tick(v: f64, step: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    let decimals =
        if step.is_finite() && step > 0.0 { (-step.log10().floor()).clamp(0.0, 12.0) as usize } else { 6 };
    let mut s = format!("{v:.decimals$}");
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        return "0".to_string();
    }
    s.replace('-', "\u{2212}")
}

/// Formats a log-axis tick: plain (`0.01`, `2`, `1000`) between 10⁻³ and 10⁴,
/// otherwise as math markup `$10^{−5}$` / `$2·10^{6}$`.
#[must_use]
pub fn format_log_tick(v: f64) -> String {
    if !(v.is_finite() && v > 0.0) {
        return String::new();
    }
    let k = v.log10().floor() as i32;
    if (-3..=4).contains(&k) {
        return format_tick(v, 10f64.powi(k));
    }
    let m = (v / 10f64.powi(k)).round();
    let exp = format!("10^{{{}}}", k.to_string().replace('-', "\u{2212}"));
    if m == 1.0 { format!("${exp}$") } else { format!("${m}·{exp}$") }
}

/// Formats an angle given in radians as whole degrees (or the decimals `step_deg`
/// needs) with a `°` suffix.
#[must_use]
pub fn format_degrees(rad: f64, step_deg: f64) -> String {
    let s = format_tick(rad.to_degrees(), step_deg);
    if s.is_empty() { s } else { s + "°" }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn close(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12 * x.abs().max(1.0))
    }

    #[test]
    fn one_two_five_steps() {
        assert_eq!(nice_ticks(0.0, 90.0, 6).major, vec![0.0, 20.0, 40.0, 60.0, 80.0]);
        assert_eq!(nice_ticks(0.0, 1.0, 5).major, vec![0.0, 0.2, 0.4, 0.6, 0.8, 1.0]);
        assert_eq!(nice_ticks(-1.0, 1.0, 5).major, vec![-1.0, -0.5, 0.0, 0.5, 1.0]);
        assert_eq!(nice_ticks(0.0, 3.0, 7).major, vec![0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0]);
        let t = nice_ticks(0.0, 0.3, 3);
        assert!(close(&t.major, &[0.0, 0.1, 0.2, 0.3]), "{t:?}");
        assert_eq!(format_tick(t.major[3], t.step), "0.3");
        // Reversed, empty and broken ranges.
        assert_eq!(nice_ticks(90.0, 0.0, 6).major, vec![0.0, 20.0, 40.0, 60.0, 80.0]);
        assert_eq!(nice_ticks(2.0, 2.0, 6).major, vec![2.0]);
        assert!(nice_ticks(f64::NAN, 1.0, 6).major.is_empty());
        assert!(!nice_ticks(0.0, 1e300, usize::MAX).major.is_empty());
        assert!(!nice_ticks(0.0, 1.0, 0).major.is_empty());
        assert!(nice_ticks(-1e308, 1e308, 5).major.is_empty());
        assert!(degree_ticks(-1e300, 1e300, 5).major.is_empty());
        assert!(degree_ticks(-1e18, 1e18, 5).major.len() <= 10_001);
        assert!(log_ticks(5e-324, f64::MAX).major.len() < 100);
    }

    #[test]
    fn degree_axis_uses_angle_steps() {
        let t = degree_ticks(0.0, FRAC_PI_2, 6);
        assert_eq!(t.step, 15.0);
        let labels: Vec<String> = t.major.iter().map(|v| format_degrees(*v, t.step)).collect();
        assert_eq!(labels, ["0°", "15°", "30°", "45°", "60°", "75°", "90°"]);
        assert_eq!(degree_ticks(0.0, FRAC_PI_2, 4).step, 30.0);
        assert_eq!(degree_ticks(-PI, PI, 8).step, 45.0);
        assert_eq!(degree_ticks(0.0, 0.1, 5).step, 1.0);
    }

    #[test]
    fn log_ticks_at_decades() {
        let t = log_ticks(0.01, 1000.0);
        assert!(close(&t.major, &[0.01, 0.1, 1.0, 10.0, 100.0, 1000.0]), "{t:?}");
        assert_eq!(t.minor.len(), 5 * 8);
        let few = log_ticks(1.0, 100.0);
        assert!(close(&few.major, &[1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0]), "{few:?}");
        let many = log_ticks(1e-6, 1e6);
        assert!(close(&many.major, &[1e-6, 1e-4, 1e-2, 1.0, 1e2, 1e4, 1e6]), "{many:?}");
        assert!(log_ticks(0.0, 10.0).major.is_empty());
        assert!(log_ticks(-1.0, 10.0).major.is_empty());
    }

    #[test]
    fn labels_have_no_trailing_zeros_and_a_real_minus() {
        assert_eq!(format_tick(0.5, 0.5), "0.5");
        assert_eq!(format_tick(20.0, 20.0), "20");
        assert_eq!(format_tick(-0.25, 0.05), "\u{2212}0.25");
        assert_eq!(format_tick(-1e-17, 0.1), "0");
        assert_eq!(format_tick(1.5, 0.5), "1.5");
        assert_eq!(format_tick(2.0, 0.5), "2");
        assert_eq!(format_tick(f64::NAN, 1.0), "");
        assert_eq!(format_log_tick(0.001), "0.001");
        assert_eq!(format_log_tick(20.0), "20");
        assert_eq!(format_log_tick(1e-5), "$10^{\u{2212}5}$");
        assert_eq!(format_log_tick(2e6), "$2·10^{6}$");
        assert_eq!(format_degrees(FRAC_PI_2, 15.0), "90°");
    }
}
