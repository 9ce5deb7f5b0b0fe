//! Linear RGB until the one encode step: clamp to [0, 1], then sRGB (or linear), 8-bit.

use crate::lighting::Rgb;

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

/// One linear channel to its 8-bit level: clamp, encode, round to nearest.
#[must_use]
pub fn encode_channel(x: f64, encoding: Encoding) -> u8 {
    let x = clamp_unit(x);
    let v = match encoding {
        Encoding::Srgb => srgb_oetf(x),
        Encoding::Linear => x,
    };
    (v * 255.0 + 0.5) as u8
}

/// One linear channel to its 16-bit level: clamp, encode, round to nearest.
#[must_use]
pub fn encode_channel16(x: f64, encoding: Encoding) -> u16 {
    let x = clamp_unit(x);
    let v = match encoding {
        Encoding::Srgb => srgb_oetf(x),
        Encoding::Linear => x,
    };
    (v * 65535.0 + 0.5) as u16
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
}
