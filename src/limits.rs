//! Time-independent resource limits. Anything above them is refused with
//! [`crate::Error::TooLarge`] or [`crate::Error::Invalid`] before any work or allocation.

/// Most pixels in one output image (64 Mi: 8192 × 8192, 256 MiB as RGBA).
pub const MAX_PIXELS: u64 = 1 << 26;
/// Longest side of an output image.
pub const MAX_SIDE: u32 = 16_384;
/// Most supersamples per pixel side (n × n per pixel).
pub const MAX_SAMPLES: u32 = 16;
/// Most samples in one render, pixels × n² (4 Gi).
pub const MAX_SAMPLE_WORK: u64 = 1 << 32;
/// Most lights in a scene.
pub const MAX_LIGHTS: usize = 64;
/// Most objects (spheres and heightfields together) in a scene.
pub const MAX_OBJECTS: usize = 256;
/// Most segments and rings of a tessellated sphere.
pub const MAX_SEGMENTS: u32 = 1024;
/// Most rings of a tessellated sphere.
pub const MAX_RINGS: u32 = 512;
/// Most polygons of all tessellated spheres of a scene together (2²⁰, about 140 MiB).
pub const MAX_POLYGONS: u64 = 1 << 20;
/// Most bumps or waves in one heightfield.
pub const MAX_TERMS: usize = 256;
/// Most pixels in a heightmap image, and in all of a scene's heightmaps together (16 Mi).
pub const MAX_HEIGHTMAP_PIXELS: u64 = 1 << 24;
/// Largest magnitude of any number in a scene file (coordinates, lengths, colours,
/// intensities, exponents): with it, and with lengths and a0 at least [`MIN_POSITIVE`],
/// every intermediate of the f32 shader stays finite (f_att·I·k ≤ 10²⁷ per light).
pub const MAX_MAGNITUDE: f64 = 1e9;
/// Smallest length (radius, view height, bump width, wavelength) and attenuation a0.
pub const MIN_POSITIVE: f64 = 1e-9;
/// Largest scene file read, in bytes.
pub const MAX_SCENE_BYTES: u64 = 1 << 20;

/// Refuses an image whose pixels or samples are over the budget: sides in
/// 1..=[`MAX_SIDE`], at most [`MAX_PIXELS`] pixels, n in 1..=[`MAX_SAMPLES`] and at most
/// [`MAX_SAMPLE_WORK`] samples in all.
///
/// # Errors
/// Which limit is exceeded, with the numbers.
pub fn check_budget(width: u64, height: u64, samples: u64) -> Result<(), String> {
    let pixels = width.saturating_mul(height);
    let work = pixels.saturating_mul(samples.saturating_mul(samples));
    let side = u64::from(MAX_SIDE);
    if width == 0 || height == 0 {
        Err(format!("{width}×{height} pixels: a side is 0"))
    } else if width > side || height > side {
        Err(format!("{width}×{height} pixels: a side is over the limit of {side}"))
    } else if pixels > MAX_PIXELS {
        Err(format!("{width}×{height} = {pixels} pixels is over the budget of {MAX_PIXELS} pixels"))
    } else if samples == 0 || samples > u64::from(MAX_SAMPLES) {
        Err(format!("{samples}×{samples} samples per pixel: n must be in 1..={MAX_SAMPLES}"))
    } else if work > MAX_SAMPLE_WORK {
        Err(format!(
            "{width}×{height} pixels × {samples}×{samples} samples = {work} samples is over the budget of {MAX_SAMPLE_WORK} samples"
        ))
    } else {
        Ok(())
    }
}
