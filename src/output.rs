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

/// Refuses targets that cannot be written before any work is done: a folder that does not
/// exist, a target that is a folder, a symbolic link or anything but a regular file, and a
/// file named twice.
///
/// # Errors
/// [`Error::Io`] naming the target, or its folder when that is what is missing.
pub fn check_targets(paths: &[PathBuf]) -> Result<()> {
    for (k, path) in paths.iter().enumerate() {
        let fail = |path: &Path, message: &str| Error::Io {
            path: path.to_owned(),
            source: std::io::Error::other(message.to_owned()),
        };
        if paths[..k].contains(path) {
            return Err(fail(path, "the same file is to be written twice"));
        }
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        if !std::fs::metadata(dir).is_ok_and(|m| m.is_dir()) {
            return Err(fail(dir, "the output folder does not exist"));
        }
        if std::fs::symlink_metadata(path).is_ok_and(|m| !m.is_file()) {
            return Err(fail(path, "exists and is not a regular file"));
        }
    }
    Ok(())
}

/// Writes several files all or nothing: every file is first written to a temporary
/// sibling; then each existing target is moved aside to a backup and its temporary renamed
/// into place. If any step fails, the targets already replaced get their backups back and
/// every temporary is removed, so the folder is as it was. Targets must be distinct,
/// regular files or absent, in folders that exist.
///
/// # Errors
/// [`Error::Io`] naming the file that failed.
pub fn write_atomically(files: &[(PathBuf, Vec<u8>)]) -> Result<()> {
    check_targets(&files.iter().map(|(p, _)| p.clone()).collect::<Vec<_>>())?;
    let mut temps: Vec<PathBuf> = Vec::with_capacity(files.len());
    let written = files.iter().try_for_each(|(path, bytes)| {
        let temp = temp_path(path, "tmp");
        temps.push(temp.clone());
        write_new(&temp, bytes).map_err(|source| Error::Io { path: path.clone(), source })
    });
    if let Err(e) = written {
        remove_all(&temps);
        return Err(e);
    }
    // (target, backup if it existed) for each target replaced so far.
    let mut replaced: Vec<(&PathBuf, Option<PathBuf>)> = Vec::with_capacity(files.len());
    for ((path, _), temp) in files.iter().zip(&temps) {
        let step = (|| {
            let backup = if path.exists() {
                let b = temp_path(path, "bak");
                std::fs::rename(path, &b)?;
                Some(b)
            } else {
                None
            };
            replaced.push((path, backup));
            std::fs::rename(temp, path)
        })();
        if let Err(source) = step {
            for (target, backup) in replaced.iter().rev() {
                let _ = match backup {
                    Some(b) => std::fs::rename(b, target),
                    None => std::fs::remove_file(target),
                };
            }
            remove_all(&temps);
            return Err(Error::Io { path: path.clone(), source });
        }
    }
    for (_, backup) in &replaced {
        if let Some(b) = backup {
            let _ = std::fs::remove_file(b);
        }
    }
    Ok(())
}

fn remove_all(paths: &[PathBuf]) {
    for p in paths {
        let _ = std::fs::remove_file(p);
    }
}

/// `OUT.png` → `OUT.<name>.png`: where a layer or variant of `out` is written. Built from
/// the file name's own bytes, so names that are not UTF-8 keep them; a name without an
/// extension gets `.png`.
#[must_use]
pub fn sibling(out: &Path, name: &str) -> PathBuf {
    let mut file = out.file_stem().map(std::ffi::OsStr::to_owned).unwrap_or_default();
    file.push(".");
    file.push(name);
    file.push(".");
    file.push(out.extension().unwrap_or("png".as_ref()));
    out.with_file_name(file)
}

/// Encodes `pixmap` and writes it atomically to `path`.
///
/// # Errors
/// As [`encode_png`] and [`write_atomically`].
pub fn save_png(pixmap: &Pixmap, path: &Path) -> Result<()> {
    write_atomically(&[(path.to_owned(), encode_png(pixmap)?)])
}

fn temp_path(path: &Path, kind: &str) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.{kind}", std::process::id()))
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
    fn a_target_that_cannot_be_replaced_leaves_every_file_as_it_was() {
        let dir = std::env::temp_dir().join(format!("phongfig-roll-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("b.png")).unwrap(); // a folder where a file should go
        std::fs::write(dir.join("a.png"), b"old a").unwrap();
        let files = [(dir.join("a.png"), b"new a".to_vec()), (dir.join("b.png"), b"new b".to_vec())];
        assert!(write_atomically(&files).is_err());
        assert_eq!(std::fs::read(dir.join("a.png")).unwrap(), b"old a");
        let twice = [(dir.join("a.png"), vec![1]), (dir.join("a.png"), vec![2])];
        assert!(write_atomically(&twice).unwrap_err().to_string().contains("twice"));
        assert_eq!(std::fs::read(dir.join("a.png")).unwrap(), b"old a");
        let names: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names.len(), 2, "leftovers: {names:?}");
        let ok = [(dir.join("a.png"), b"new a".to_vec()), (dir.join("c.png"), b"c".to_vec())];
        write_atomically(&ok).unwrap();
        assert_eq!(std::fs::read(dir.join("a.png")).unwrap(), b"new a");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 3);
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
