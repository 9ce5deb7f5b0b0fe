//! Heightmap PNGs: read the header first (so the pixel budget is checked before any
//! decoding), then decode each file once, through the `png` decoder with its memory limit
//! and with the compressed side chunks skipped (an iCCP or zTXt chunk can inflate a 1 MB
//! file to gigabytes: no height needs them), into heights in [0, 1].

use crate::limits;
use std::io::BufReader;
use std::path::Path;

/// A decoded heightmap: row-major samples in [0, 1].
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Decoded {
    pub width: usize,
    pub height: usize,
    pub samples: Vec<f32>,
}

fn decoder(path: &Path) -> Result<png::Decoder<BufReader<std::fs::File>>, String> {
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    // The decoder's own allocations (image rows, chunk buffers) stay within the budget's
    // pixels at 8 bytes each.
    let bytes = usize::try_from(limits::MAX_HEIGHTMAP_PIXELS * 8).unwrap_or(usize::MAX);
    let mut d = png::Decoder::new_with_limits(BufReader::new(file), png::Limits { bytes });
    d.set_ignore_iccp_chunk(true);
    d.set_ignore_text_chunk(true);
    d.set_transformations(png::Transformations::EXPAND);
    Ok(d)
}

/// The PNG's width and height, from its header alone.
pub(crate) fn size(path: &Path) -> Result<(u32, u32), String> {
    let reader = decoder(path)?.read_info().map_err(|e| format!("not a PNG the decoder reads: {e}"))?;
    let info = reader.info();
    Ok((info.width, info.height))
}

/// The heights of a PNG of `width × height` pixels (grey, or Rec. 709 luma of colour;
/// alpha ignored; 8 or 16 bits).
pub(crate) fn decode(path: &Path, width: u32, height: u32) -> Result<Decoded, String> {
    let mut reader = decoder(path)?.read_info().map_err(|e| format!("not a PNG the decoder reads: {e}"))?;
    if (reader.info().width, reader.info().height) != (width, height) {
        return Err("changed while it was read".into());
    }
    let mut buf = vec![0; reader.output_buffer_size().ok_or("is too large to decode")?];
    let frame = reader.next_frame(&mut buf).map_err(|e| e.to_string())?;
    let channels = frame.color_type.samples();
    let wide = frame.bit_depth == png::BitDepth::Sixteen;
    let value = |px: &[u8], c: usize| -> u32 {
        if wide { u32::from(u16::from_be_bytes([px[2 * c], px[2 * c + 1]])) } else { u32::from(px[c]) * 257 }
    };
    let step = channels * if wide { 2 } else { 1 };
    let samples = buf[..frame.buffer_size()]
        .chunks_exact(step)
        .map(|px| {
            let level = if channels >= 3 {
                (2126 * value(px, 0) + 7152 * value(px, 1) + 722 * value(px, 2) + 5000) / 10_000
            } else {
                value(px, 0)
            };
            level as f32 / 65535.0
        })
        .collect();
    Ok(Decoded { width: width as usize, height: height as usize, samples })
}
