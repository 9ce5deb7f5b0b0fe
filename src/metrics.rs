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
