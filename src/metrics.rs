//! Measurements shared by the benchmark, the figures and the tests: how far one 8-bit
//! image is from another, and how much memory this process has used at most.

/// Error of an image against another, in 8-bit levels.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Error8 {
    /// Largest channel difference.
    pub max: u8,
    /// RMS over all channels.
    pub rms: f64,
    /// Share of pixels with any channel different.
    pub differing: f64,
}

/// Compares two RGBA8 buffers, optionally only where `mask` is true.
#[must_use]
pub fn error8(a: &[u8], b: &[u8], mask: Option<&[bool]>) -> Error8 {
    let (mut max, mut sum, mut n, mut differing, mut pixels) = (0u8, 0.0f64, 0usize, 0usize, 0usize);
    for (k, (pa, pb)) in a.chunks_exact(4).zip(b.chunks_exact(4)).enumerate() {
        if mask.is_some_and(|m| !m[k]) {
            continue;
        }
        pixels += 1;
        let mut any = false;
        for c in 0..3 {
            let d = pa[c].abs_diff(pb[c]);
            max = max.max(d);
            sum += f64::from(d) * f64::from(d);
            n += 1;
            any |= d != 0;
        }
        differing += usize::from(any);
    }
    Error8 {
        max,
        rms: if n == 0 { 0.0 } else { (sum / n as f64).sqrt() },
        differing: if pixels == 0 { 0.0 } else { differing as f64 / pixels as f64 },
    }
}

/// How two RGBA8 images of one size differ, pixel by pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Comparison {
    /// Pixels compared (width × height).
    pub pixels: usize,
    /// Pixels with a channel (alpha included) off by more than the tolerance.
    pub differing: usize,
    /// The largest channel difference, levels.
    pub max: u8,
    /// RMS over every channel, levels.
    pub rms: f64,
}

impl Comparison {
    /// The share of pixels that differ, 0 … 1.
    #[must_use]
    pub fn share(&self) -> f64 {
        if self.pixels == 0 { 0.0 } else { self.differing as f64 / self.pixels as f64 }
    }

    /// True when at most `max_share` of the pixels differ.
    #[must_use]
    pub fn passes(&self, max_share: f64) -> bool {
        self.share() <= max_share
    }
}

/// Compares `actual` with `expected`, a pixel differing where a channel is off by more
/// than `tolerance` levels; `None` when their sizes differ.
#[must_use]
pub fn compare(expected: &image::RgbaImage, actual: &image::RgbaImage, tolerance: u8) -> Option<Comparison> {
    if expected.dimensions() != actual.dimensions() {
        return None;
    }
    let mut c = Comparison { pixels: 0, differing: 0, max: 0, rms: 0.0 };
    let mut sum = 0.0;
    for (e, a) in expected.pixels().zip(actual.pixels()) {
        let mut worst = 0;
        for (x, y) in e.0.iter().zip(a.0) {
            let d = x.abs_diff(y);
            worst = worst.max(d);
            sum += f64::from(d) * f64::from(d);
        }
        c.pixels += 1;
        c.max = c.max.max(worst);
        c.differing += usize::from(worst > tolerance);
    }
    c.rms = if c.pixels == 0 { 0.0 } else { (sum / (4 * c.pixels) as f64).sqrt() };
    Some(c)
}

/// expected | difference ×8 (white where equal) | actual, side by side, at the size of
/// `actual` (parts of `expected` outside it are cut, missing parts left white).
#[must_use]
pub fn diff_strip(expected: &image::RgbaImage, actual: &image::RgbaImage) -> image::RgbaImage {
    let (w, h) = actual.dimensions();
    let mut out = image::RgbaImage::from_pixel(3 * w, h, image::Rgba([255, 255, 255, 255]));
    for (x, y, a) in actual.enumerate_pixels() {
        out.put_pixel(2 * w + x, y, *a);
        if let Some(e) = expected.get_pixel_checked(x, y) {
            out.put_pixel(x, y, *e);
            let d = |k: usize| 255 - (e.0[k].abs_diff(a.0[k]).saturating_mul(8));
            out.put_pixel(w + x, y, image::Rgba([d(0), d(1), d(2), 255]));
        }
    }
    out
}

/// This process's peak resident memory (VmHWM) in KiB, where `/proc` has it (Linux).
#[must_use]
pub fn peak_memory_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// Resets the peak that [`peak_memory_kib`] reports to the memory in use now, so that the
/// next reading is the peak of what follows (Linux ≥ 4.0; false where that is unavailable).
pub fn reset_peak_memory() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error8_counts_levels_and_pixels() {
        let a = [10u8, 20, 30, 255, 0, 0, 0, 255];
        let b = [12u8, 20, 30, 255, 0, 0, 0, 255];
        let e = error8(&a, &b, None);
        assert_eq!(e.max, 2);
        assert!((e.rms - (4.0f64 / 6.0).sqrt()).abs() < 1e-12);
        assert!((e.differing - 0.5).abs() < 1e-12);
        assert_eq!(error8(&a, &b, Some(&[false, true])).max, 0);
    }

    #[test]
    fn compare_counts_pixels_over_the_tolerance() {
        let base =
            image::RgbaImage::from_fn(100, 100, |x, y| image::Rgba([(x * 2) as u8, (y * 2) as u8, 90, 255]));
        let same = compare(&base, &base, 2).unwrap();
        assert_eq!((same.differing, same.max, same.rms), (0, 0, 0.0));
        let mut small = base.clone();
        small.get_pixel_mut(3, 3).0[0] += 2; // within tolerance
        assert_eq!(compare(&base, &small, 2).unwrap().differing, 0);
        let mut changed = base.clone();
        for x in 0..10 {
            changed.get_pixel_mut(x, 50).0[1] ^= 0x40; // 10 pixels = 0.1 %
        }
        let c = compare(&base, &changed, 2).unwrap();
        assert_eq!((c.differing, c.max), (10, 64));
        // RMS over 4 × 10⁴ channels of which 10 are off by 64.
        assert!((c.rms - (10.0 * 64.0f64 * 64.0 / 40_000.0).sqrt()).abs() < 1e-12);
        assert!(c.passes(0.001) && !c.passes(0.0005));
        assert!(compare(&base, &image::RgbaImage::new(100, 99), 2).is_none());
        let strip = diff_strip(&base, &changed);
        assert_eq!(strip.dimensions(), (300, 100));
        assert_eq!(strip.get_pixel(100, 50).0, [255, 0, 255, 255], "green off by 64, ×8 saturates");
    }

    #[test]
    fn peak_memory_grows_with_an_allocation_after_a_reset() {
        if !reset_peak_memory() {
            return; // Not Linux: nothing to measure.
        }
        let before = peak_memory_kib().unwrap();
        let big = vec![1u8; 64 << 20];
        std::hint::black_box(&big);
        let after = peak_memory_kib().unwrap();
        assert!(after >= before + 60 * 1024, "{before} KiB → {after} KiB");
    }
}
