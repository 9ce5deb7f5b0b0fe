//! sin and cos for the waves' march: the argument reduced by π/2 in two parts (exact for
//! |x| < 2²⁰·π/2, where j·π/2's high part has at most 53 bits), then Taylor series to
//! x¹⁵ and x¹⁶ on [−π/4, π/4], whose remainders (< 5·10⁻¹⁷) are below an ulp of the
//! result. About a quarter of libm's instructions; beyond that range, or for NaN, libm.

/// π/2 to 33 bits, so that j·PIO2_HI is exact for |j| < 2²⁰.
const PIO2_HI: f64 = 1.570_796_326_734_125_6;
/// π/2 − PIO2_HI.
const PIO2_LO: f64 = 6.077_100_506_506_192e-11;
/// Beyond this |x| the reduction loses bits: libm takes over.
const LIMIT: f64 = 1.0e6;

/// Taylor coefficients of sin y / y in y², from y² on: −1/3!, 1/5!, …, −1/15!.
const SIN: [f64; 7] = [
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5_040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    -1.0 / 1_307_674_368_000.0,
];
/// Taylor coefficients of cos y in y², from y² on: −1/2!, 1/4!, …, 1/16!.
const COS: [f64; 8] = [
    -1.0 / 2.0,
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
];

/// The quadrant j and the reduced argument y = x − j·π/2, |y| ≤ π/4 (a little more by
/// rounding); `None` where libm must do it.
fn reduce(x: f64) -> Option<(i64, f64)> {
    // NaN fails this test too.
    if x.abs().partial_cmp(&LIMIT) != Some(std::cmp::Ordering::Less) {
        return None;
    }
    // Nearest integer by truncation (no libm call on baseline x86-64).
    let j = (x * std::f64::consts::FRAC_2_PI + 0.5f64.copysign(x)) as i64;
    Some((j, (x - j as f64 * PIO2_HI) - j as f64 * PIO2_LO))
}

/// (sin x, cos x).
#[must_use]
pub(super) fn sin_cos(x: f64) -> (f64, f64) {
    let Some((j, y)) = reduce(x) else { return x.sin_cos() };
    let (s, c) = (sin_taylor(y), cos_taylor(y));
    match j & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// sin x alone (the same value as [`sin_cos`]'s).
#[must_use]
pub(super) fn sin(x: f64) -> f64 {
    let Some((j, y)) = reduce(x) else { return x.sin() };
    match j & 3 {
        0 => sin_taylor(y),
        1 => cos_taylor(y),
        2 => -sin_taylor(y),
        _ => -cos_taylor(y),
    }
}

/// sin y for |y| ≤ π/4 + a little: y − y³/3! + … − y¹⁵/15!, by Horner's rule in y².
#[must_use]
fn sin_taylor(y: f64) -> f64 {
    let z = y * y;
    let p = SIN.iter().rev().fold(0.0, |p, &c| p * z + c);
    y + y * z * p
}

/// cos y for |y| ≤ π/4 + a little: 1 − y²/2! + … + y¹⁶/16!.
#[must_use]
fn cos_taylor(y: f64) -> f64 {
    let z = y * y;
    let p = COS.iter().rev().fold(0.0, |p, &c| p * z + c);
    1.0 + z * p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn within_two_ulps_of_libm() {
        let mut worst: f64 = 0.0;
        for i in 0..200_000 {
            let x = (f64::from(i) - 100_000.0) * 0.013_7 + 1e-3 * f64::from(i % 7);
            let (s, c) = sin_cos(x);
            let (ws, wc) = x.sin_cos();
            worst = worst.max((s - ws).abs()).max((c - wc).abs());
            assert_eq!(sin(x).to_bits(), s.to_bits());
        }
        assert!(worst <= 4.5e-16, "{worst:e}");
        for x in [0.0, -0.0, 1e-300, 1e5, -9.9e5, 1e7, f64::NAN, f64::INFINITY] {
            let (s, c) = sin_cos(x);
            let (ws, wc) = x.sin_cos();
            assert!((s - ws).abs() <= 1e-9 || (s.is_nan() && ws.is_nan()), "{x}: {s} vs {ws}");
            assert!((c - wc).abs() <= 1e-9 || (c.is_nan() && wc.is_nan()), "{x}: {c} vs {wc}");
        }
    }
}
