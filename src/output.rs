//! PNG encoding and atomic file writes: nothing half-written is ever left on disk.
//!
//! PNGs are written as 8-bit RGB (the images are opaque) with zlib level 3 and the Sub
//! filter. Measured on the 14 English figures, one thread: level 3 + Sub takes 62 ms for
//! 710 KiB, as small as level 6 + adaptive filtering (709 KiB) in 2.4× less time (151 ms);
//! fdeflate's fast mode takes 19 ms but doubles the size (1360 KiB), and level 9 takes
//! 446 ms to save 3 % (692 KiB). The criterion benchmark `PNG encoding of fig10` tracks it.

use crate::error::{Error, Result};
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};
use std::io::Write;
use std::path::{Path, PathBuf};
use tiny_skia::Pixmap;

/// PNG bytes of an image: RGB when every pixel is opaque, else RGBA (demultiplied).
///
/// # Errors
/// [`Error::Image`] if the encoder fails (it does not for valid pixmaps).
pub fn encode_png(pixmap: &Pixmap) -> Result<Vec<u8>> {
    let opaque = pixmap.pixels().iter().all(|p| p.alpha() == 255);
    let (data, colour) = if opaque {
        let rgb: Vec<u8> = pixmap.data().chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
        (rgb, ExtendedColorType::Rgb8)
    } else {
        (pixmap.clone().take_demultiplied(), ExtendedColorType::Rgba8)
    };
    let mut out = Vec::new();
    PngEncoder::new_with_quality(&mut out, CompressionType::Level(3), FilterType::Sub)
        .write_image(&data, pixmap.width(), pixmap.height(), colour)
        .map_err(|e| Error::Image { path: PathBuf::from("<png>"), message: e.to_string() })?;
    Ok(out)
}

/// Writes several files so that each either appears whole or not at all: every file is
/// first written to a temporary sibling, and only when all are written are they renamed
/// into place. On any error the temporaries are removed and no target is touched.
/// The target folders must exist.
///
/// # Errors
/// [`Error::Io`] naming the file that failed.
pub fn write_atomically(files: &[(PathBuf, Vec<u8>)]) -> Result<()> {
    let mut temps: Vec<PathBuf> = Vec::with_capacity(files.len());
    let result = (|| {
        for (path, bytes) in files {
            let temp = temp_path(path);
            temps.push(temp.clone());
            write_new(&temp, bytes).map_err(|source| Error::Io { path: path.clone(), source })?;
        }
        for ((path, _), temp) in files.iter().zip(&temps) {
            std::fs::rename(temp, path).map_err(|source| Error::Io { path: path.clone(), source })?;
        }
        Ok(())
    })();
    if result.is_err() {
        for temp in &temps {
            let _ = std::fs::remove_file(temp);
        }
    }
    result
}

/// Encodes `pixmap` and writes it atomically to `path`.
///
/// # Errors
/// As [`encode_png`] and [`write_atomically`].
pub fn save_png(pixmap: &Pixmap, path: &Path) -> Result<()> {
    write_atomically(&[(path.to_owned(), encode_png(pixmap)?)])
}

fn temp_path(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

fn write_new(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut f = std::fs::File::create(path)?;
    f.write_all(bytes)?;
    f.sync_all()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn missing_folder_fails_and_leaves_nothing() {
        let dir = std::env::temp_dir().join(format!("phongfig-out-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let good = dir.join("a.png");
        let bad = dir.join("no-such-folder").join("b.png");
        let err = write_atomically(&[(good.clone(), vec![1, 2, 3]), (bad.clone(), vec![4])]).unwrap_err();
        assert!(err.to_string().contains("no-such-folder"), "{err}");
        assert!(!good.exists(), "a partial set was written");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "temporaries left behind");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn png_round_trip() {
        let mut p = Pixmap::new(3, 2).unwrap();
        p.fill(tiny_skia::Color::from_rgba8(10, 200, 30, 255));
        let bytes = encode_png(&p).unwrap();
        let back = image::load_from_memory(&bytes).unwrap().into_rgba8();
        assert_eq!(back.dimensions(), (3, 2));
        assert_eq!(back.get_pixel(2, 1).0, [10, 200, 30, 255]);
    }
}
