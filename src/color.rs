//! Linear RGB until the one encode step: clamp to [0, 1], then sRGB (or linear), 8-bit.

use crate::lighting::Rgb;
use std::sync::OnceLock;

/// How linear values become 8-bit output levels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Encoding {
    /// The sRGB transfer function (IEC 61966-2-1), the default.
    #[default]
    Srgb,
    /// Linear values written as they are.
    Linear,
}

/// The sRGB opto-electronic transfer function for x ∈ [0, 1]:
/// 12.92·x for x ≤ 0.0031308, else 1.055·x^(1/2.4) − 0.055.
#[must_use]
pub fn srgb_oetf(x: f64) -> f64 {
    if x <= 0.003_130_8 { 12.92 * x } else { 1.055 * x.powf(1.0 / 2.4) - 0.055 }
}

/// The inverse of [`srgb_oetf`]: an sRGB value in [0, 1] back to linear.
#[must_use]
pub fn srgb_eotf(v: f64) -> f64 {
    if v <= 0.040_45 { v / 12.92 } else { ((v + 0.055) / 1.055).powf(2.4) }
}

/// Clamps a linear value to [0, 1]; NaN (which validated scenes cannot produce) becomes 0.
#[must_use]
pub fn clamp_unit(x: f64) -> f64 {
    if x > 0.0 { x.min(1.0) } else { 0.0 }
}

/// One linear channel clamped and encoded, in [0, 1].
fn encoded(x: f64, encoding: Encoding) -> f64 {
    let x = clamp_unit(x);
    match encoding {
        Encoding::Srgb => srgb_oetf(x),
        Encoding::Linear => x,
    }
}

/// One linear channel to its 8-bit level: clamp, encode, round to nearest.
#[must_use]
pub fn encode_channel(x: f64, encoding: Encoding) -> u8 {
    (encoded(x, encoding) * 255.0 + 0.5) as u8
}

/// One linear channel to its 16-bit level: clamp, encode, round to nearest.
#[must_use]
pub fn encode_channel16(x: f64, encoding: Encoding) -> u16 {
    (encoded(x, encoding) * 65535.0 + 0.5) as u16
}

/// A linear RGB colour to its three 8-bit levels.
#[must_use]
pub fn encode_rgb(c: Rgb, encoding: Encoding) -> [u8; 3] {
    [encode_channel(c.x, encoding), encode_channel(c.y, encoding), encode_channel(c.z, encoding)]
}

/// An 8-bit level back to linear (the exact inverse of the encoding, before rounding).
#[must_use]
pub fn decode_channel(level: u8, encoding: Encoding) -> f64 {
    let v = f64::from(level) / 255.0;
    match encoding {
        Encoding::Srgb => srgb_eotf(v),
        Encoding::Linear => v,
    }
}

/// The exactly-rounded sRGB table for f32 values: 2560 buckets indexed by the exponent and
/// top 7 mantissa bits, each a level and the one threshold inside the bucket, so that
/// [`SrgbLut::encode`] rounds exactly as [`encode_channel`] does.
pub struct SrgbLut {
    /// The level at each bucket's start.
    level: Vec<u8>,
    /// The smallest value of each bucket that encodes one level higher.
    threshold: Vec<f32>,
}

/// Buckets start at 2^−20 (below it every value encodes to 0) and end at 1.
const LUT_FIRST: u32 = (127 - 20) << 7;
const LUT_END: u32 = 127 << 7;

impl SrgbLut {
    fn build() -> SrgbLut {
        let n = (LUT_END - LUT_FIRST) as usize;
        let (mut level, mut threshold) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for b in LUT_FIRST..LUT_END {
            let lo = f32::from_bits(b << 16);
            let hi = f32::from_bits((b + 1) << 16);
            let l0 = encode_channel(f64::from(lo), Encoding::Srgb);
            level.push(l0);
            // The smallest f32 in [lo, hi) that encodes above l0, found by bisection on bits.
            let (mut a, mut z) = (b << 16, (b + 1) << 16);
            if encode_channel(f64::from(f32::from_bits(z - 1)), Encoding::Srgb) == l0 {
                threshold.push(hi);
                continue;
            }
            while z - a > 1 {
                let mid = a + (z - a) / 2;
                if encode_channel(f64::from(f32::from_bits(mid)), Encoding::Srgb) == l0 {
                    a = mid;
                } else {
                    z = mid;
                }
            }
            threshold.push(f32::from_bits(z));
        }
        SrgbLut { level, threshold }
    }

    /// The 8-bit sRGB level of a linear f32 value (clamped; NaN gives 0).
    #[must_use]
    pub fn encode(&self, x: f32) -> u8 {
        if x.is_nan() {
            return 0;
        }
        if x >= 1.0 {
            return 255;
        }
        let b = x.to_bits() >> 16;
        if x <= 0.0 || b < LUT_FIRST {
            return 0;
        }
        let k = (b - LUT_FIRST) as usize;
        self.level[k] + u8::from(x >= self.threshold[k])
    }
}

/// The table, built once.
#[must_use]
pub fn srgb_lut() -> &'static SrgbLut {
    static LUT: OnceLock<SrgbLut> = OnceLock::new();
    LUT.get_or_init(SrgbLut::build)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::assert_close;

    #[test]
    fn srgb_of_known_points() {
        assert_eq!(encode_channel(0.0, Encoding::Srgb), 0);
        assert_eq!(encode_channel(1.0, Encoding::Srgb), 255);
        // 0.5 linear is sRGB 0.735357 → 187.52 → 188.
        assert_close(srgb_oetf(0.5), 0.735_356_983, 1e-8);
        assert_eq!(encode_channel(0.5, Encoding::Srgb), 188);
        // The linear segment: 0.002 · 12.92 · 255 = 6.589 → 7.
        assert_eq!(encode_channel(0.002, Encoding::Srgb), 7);
        assert_eq!(encode_channel(0.5, Encoding::Linear), 128);
    }

    #[test]
    fn sums_far_above_one_clamp_without_wrapping() {
        assert_eq!(encode_channel(1e30, Encoding::Srgb), 255);
        assert_eq!(encode_channel(f64::INFINITY, Encoding::Linear), 255);
        assert_eq!(encode_channel(-3.0, Encoding::Srgb), 0);
        assert_eq!(encode_channel(f64::NAN, Encoding::Srgb), 0);
    }

    #[test]
    fn decode_inverts_encode_at_every_level() {
        for encoding in [Encoding::Srgb, Encoding::Linear] {
            for level in 0..=255u8 {
                assert_eq!(encode_channel(decode_channel(level, encoding), encoding), level);
            }
        }
    }

    #[test]
    fn the_two_srgb_segments_meet() {
        let x = 0.003_130_8;
        assert_close(12.92 * x, 1.055 * x.powf(1.0 / 2.4) - 0.055, 1e-6);
    }

    #[test]
    fn lut_equals_the_formula_for_every_f32_that_matters() {
        let lut = srgb_lut();
        // Every 7th f32 bit pattern in [2^-22, 1.01] and the boundaries.
        let (lo, hi) = ((127u32 - 22) << 23, 1.01f32.to_bits());
        let mut b = lo;
        while b < hi {
            let x = f32::from_bits(b);
            assert_eq!(lut.encode(x), encode_channel(f64::from(x), Encoding::Srgb), "x = {x:e}");
            b += 7;
        }
        for x in [0.0, -0.0, -1.0, 1.0, 2.0, f32::INFINITY, f32::NAN, f32::MIN_POSITIVE] {
            assert_eq!(lut.encode(x), encode_channel(f64::from(x), Encoding::Srgb), "x = {x:e}");
        }
    }

    #[test]
    fn each_bucket_spans_less_than_one_level() {
        let lut = srgb_lut();
        for k in 0..lut.level.len() - 1 {
            assert!(lut.level[k + 1] <= lut.level[k] + 1, "bucket {k}");
        }
    }
}
