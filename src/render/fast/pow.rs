//! cos^α in f32 lanes for the specular factor and the spot falloff, by three methods whose
//! speed and error `phongfig bench` reports.

use wide::bytemuck::cast;
use wide::{f32x8, i32x8};

/// How x^α is computed for the specular factor and the spot falloff.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PowMethod {
    /// `f32::powf` lane by lane (libm): exact to ½ ulp, not vectorised.
    Libm,
    /// `wide`'s vectorised powf (Cephes-style, about 1 ulp).
    Simd,
    /// exp2(α·log2 x) with short polynomials: |error of log2| < 4e-8, of exp2 < 2e-7 relative.
    Fast,
}

/// x^α for a cosine x, with x ≤ 0 giving 0 (but 1 wherever α = 0: 0^0 = 1), where
/// d = 1 − x is also given, computed on its own as ½|u − w|² of the two unit vectors. The
/// specular and spot factors raise cosines just below 1 to large exponents, and an f32
/// cosine of 1 − 10⁻⁹ rounds to 1 (or a hair above it), while d keeps its digits: below
/// d = 1/64, log2 x is taken from d's series; above it, from x (which near 0 keeps digits
/// that 1 − d would lose).
#[must_use]
pub(super) fn pow_cos(x: f32x8, d: f32x8, alpha: f32, method: PowMethod) -> f32x8 {
    if alpha == 0.0 {
        return f32x8::ONE;
    }
    let (x, d) = (x.max(f32x8::ZERO).min(f32x8::ONE), d.max(f32x8::ZERO));
    if alpha == 1.0 {
        return x;
    }
    let small = d.simd_lt(f32x8::splat(1.0 / 64.0));
    let y = match method {
        PowMethod::Libm => {
            let (xs, ds) = (x.to_array(), d.to_array());
            f32x8::new(std::array::from_fn(|i| {
                if ds[i] < 1.0 / 64.0 { (alpha * (-ds[i]).ln_1p()).exp() } else { xs[i].powf(alpha) }
            }))
        }
        PowMethod::Simd => x.powf_simd(f32x8::splat(alpha)),
        PowMethod::Fast => {
            // −log2(1 − d) = (d + d²/2 + d³/3 + d⁴/4 + …)/ln 2; the rest is < d⁵/4 < 10⁻⁹·d here.
            let series =
                d * (f32x8::ONE + d * (f32x8::splat(0.5) + d * (f32x8::splat(1.0 / 3.0) + d * 0.25)));
            let log2 = small.select(-series * std::f32::consts::LOG2_E, fast_log2(x));
            fast_exp2(log2 * f32x8::splat(alpha))
        }
    };
    (x.simd_gt(f32x8::ZERO) | small).select(y, f32x8::ZERO)
}

/// log2 x for x > 0 (normal): exponent + 2/ln 2·atanh((m − 1)/(m + 1)) with m ∈ [√½, √2),
/// the series to t⁷ (|t| ≤ 0.1716): |error| < 4e-8.
#[must_use]
fn fast_log2(x: f32x8) -> f32x8 {
    // Split x = 2^e · m with m ∈ [√½, √2): shift the mantissa's range by half an octave.
    let bits = cast::<f32x8, i32x8>(x) + i32x8::splat(0x004a_fb0d);
    let e = f32x8::from_i32x8((bits >> 23) - i32x8::splat(127));
    let m: f32x8 = cast((bits & i32x8::splat(0x007f_ffff)) + i32x8::splat(0x3f35_04f3));
    let t = (m - f32x8::ONE) / (m + f32x8::ONE);
    let t2 = t * t;
    let p = f32x8::splat(0.412_198_57) * t2 + f32x8::splat(0.577_078_04);
    let p = p * t2 + f32x8::splat(0.961_796_7);
    let p = p * t2 + f32x8::splat(2.885_39);
    e + t * p
}

/// 2^y: round y to n (to even, as the CPU converts), 2^(y − n) by Cephes' degree-6
/// polynomial on [−½, ½] (2e-7 relative), times 2^n through the exponent bits; y below
/// −126 gives 0. y must not be NaN.
#[must_use]
#[inline]
pub(super) fn fast_exp2(y: f32x8) -> f32x8 {
    let y = y.fast_max(f32x8::splat(-126.0)).fast_min(f32x8::splat(126.0));
    let n = y.round_int();
    let f = y - f32x8::from_i32x8(n);
    let mut p = f32x8::splat(1.535_336_2e-4);
    // Cephes' minimax coefficients; the last is close to, but is not, ln 2.
    #[allow(clippy::approx_constant)]
    for c in [1.339_887_4e-3, 9.618_437e-3, 5.550_332_5e-2, 0.240_226_48, 0.693_147_2] {
        p = p * f + f32x8::splat(c);
    }
    let p = p * f + f32x8::ONE;
    let scale: f32x8 = cast((n + i32x8::splat(127)) << 23);
    let out = p * scale;
    y.simd_le(f32x8::splat(-126.0)).select(f32x8::ZERO, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_log2_and_exp2_errors() {
        let mut worst_log: f64 = 0.0;
        let mut worst_exp: f64 = 0.0;
        for i in 0..100_000 {
            let x = 1e-30f32 * 1.0007f32.powi(i);
            let got = fast_log2(f32x8::splat(x)).to_array()[0];
            let want = f64::from(x).log2();
            // Absolute near x = 1 (where highlights live), relative to |log2 x| elsewhere.
            worst_log = worst_log.max((f64::from(got) - want).abs() / (1.0 + want.abs()));
            let y = -30.0 + 60.0 * i as f32 / 100_000.0;
            let got = fast_exp2(f32x8::splat(y)).to_array()[0];
            worst_exp = worst_exp.max((f64::from(got) / 2f64.powf(f64::from(y)) - 1.0).abs());
        }
        // f32 arithmetic itself limits both to a few ulps.
        assert!(worst_log < 2e-7, "log2 error {worst_log:e}");
        assert!(worst_exp < 5e-7, "exp2 relative error {worst_exp:e}");
    }

    #[test]
    fn a_cosine_just_below_1_keeps_its_digits_through_d() {
        // (1 − d)^α against the f64 value exp(α·ln(1 − d)), where f32's 1 − d is 1.
        for (d, alpha) in [(1e-9f32, 1e8f32), (3e-8, 1e7), (1e-6, 1e6), (0.01, 300.0), (0.3, 5.0), (0.9, 2.0)]
        {
            let want = (f64::from(alpha) * (-f64::from(d)).ln_1p()).exp();
            for method in [PowMethod::Fast, PowMethod::Libm] {
                let x = (1.0 - f64::from(d)) as f32;
                let got = f64::from(pow_cos(f32x8::splat(x), f32x8::splat(d), alpha, method).to_array()[0]);
                assert!(
                    (got - want).abs() <= 1e-5 * want.max(1e-3),
                    "{method:?} d {d} α {alpha}: {got} vs {want}"
                );
            }
        }
        let at = |x: f32, a: f32| {
            pow_cos(f32x8::splat(x), f32x8::splat(1.0 - x), a, PowMethod::Fast).to_array()[0]
        };
        assert_eq!(at(1.0, 1e8), 1.0);
        assert!(at(1.0 + 1e-7, 1e8) <= 1.0, "a cosine rounded above 1 is 1");
        assert_eq!((at(0.0, 5.0), at(-0.5, 5.0), at(-0.5, 1.0)), (0.0, 0.0, 0.0));
        assert_eq!(at(-0.5, 0.0), 1.0, "0^0 = 1");
    }

    #[test]
    fn pow_methods_agree_and_keep_zero_to_the_zero() {
        for method in [PowMethod::Libm, PowMethod::Simd, PowMethod::Fast] {
            let x = f32x8::new([0.0, 1e-20, 0.1, 0.5, 0.9, 0.999, 1.0, 0.3]);
            for alpha in [0.0f32, 1e-6, 0.5, 1.0, 7.0, 60.0, 1e4] {
                let got = pow_cos(x, f32x8::ONE - x, alpha, method).to_array();
                for (k, g) in got.iter().enumerate() {
                    let want = f64::from(x.to_array()[k]).powf(f64::from(alpha));
                    let tol = 1e-5 * want.max(1e-30) + 1e-30;
                    assert!(
                        (f64::from(*g) - want).abs()
                            <= tol.max(want * 2e-4 * f64::from(alpha.max(1.0)).log10().max(1.0)),
                        "{method:?} {x:?}^{alpha}: {g} vs {want}"
                    );
                }
            }
        }
    }
}
