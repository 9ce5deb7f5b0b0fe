//! PNG encoding and safe, atomic file writes: nothing half-written is ever left on disk,
//! and no existing file is ever missing while it is replaced.
//!
//! PNGs are written as 8-bit RGB (RGBA where some pixel is not opaque), or 16-bit, with
//! zlib level 3 and the Sub filter (as small as level 6 with adaptive filtering, in less
//! than half the time, when it was measured; the criterion benchmark `PNG encoding of
//! fig10` tracks it), and with the chunks that say what the levels mean (`sRGB`, or `gAMA`
//! 1.0 for linear output) and, when asked, how large a pixel is (`pHYs`).

use crate::color::Encoding;
use crate::error::{Error, Result};
use std::io::Write;
use std::path::{Path, PathBuf};
use tiny_skia::Pixmap;

/// What a PNG says about its pixels besides the pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PngMeta {
    /// What the levels mean: an `sRGB` chunk (with the gAMA and cHRM it implies) for sRGB,
    /// a `gAMA` of 1.0 and sRGB's primaries (`cHRM`) for linear levels, so that viewers do
    /// not show linear output as sRGB (too dark).
    pub encoding: Encoding,
    /// Pixels per inch, written as a `pHYs` chunk so print layouts size the image; none
    /// when `None`.
    pub dpi: Option<f32>,
}

impl Default for PngMeta {
    /// sRGB, no DPI.
    fn default() -> Self {
        PngMeta { encoding: Encoding::Srgb, dpi: None }
    }
}

/// PNG bytes of an image: RGB when every pixel is opaque, else RGBA (demultiplied), in
/// sRGB (an `sRGB` chunk says so) and without DPI.
///
/// # Errors
/// [`Error::Image`] if the encoder fails (it does not for valid pixmaps).
pub fn encode_png(pixmap: &Pixmap) -> Result<Vec<u8>> {
    encode_png_with(pixmap, &PngMeta::default())
}

/// [`encode_png`] with the chunks `meta` asks for.
///
/// # Errors
/// As [`encode_png`].
pub fn encode_png_with(pixmap: &Pixmap, meta: &PngMeta) -> Result<Vec<u8>> {
    let opaque = pixmap.pixels().iter().all(|p| p.alpha() == 255);
    let (data, colour) = if opaque {
        (rgb_levels(pixmap), png::ColorType::Rgb)
    } else {
        (pixmap.clone().take_demultiplied(), png::ColorType::Rgba)
    };
    write_png(pixmap.width(), pixmap.height(), colour, png::BitDepth::Eight, &data, meta)
}

/// A 16-bit RGB PNG of `rgb`, three levels per pixel, row-major.
///
/// # Errors
/// [`Error::Image`] if the encoder fails (it does not when `rgb` has 3 × width × height
/// levels).
pub fn encode_png16(width: u32, height: u32, rgb: &[u16], meta: &PngMeta) -> Result<Vec<u8>> {
    let data: Vec<u8> = rgb.iter().flat_map(|v| v.to_be_bytes()).collect();
    write_png(width, height, png::ColorType::Rgb, png::BitDepth::Sixteen, &data, meta)
}

/// The R, G, B levels of an opaque pixmap (its alpha dropped), row-major.
pub(crate) fn rgb_levels(pixmap: &Pixmap) -> Vec<u8> {
    pixmap.data().chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect()
}

fn write_png(
    width: u32,
    height: u32,
    colour: png::ColorType,
    depth: png::BitDepth,
    data: &[u8],
    meta: &PngMeta,
) -> Result<Vec<u8>> {
    let fail = |e: png::EncodingError| Error::Image { path: PathBuf::from("<png>"), message: e.to_string() };
    let mut out = Vec::new();
    let encoder = png_encoder(&mut out, (width, height), colour, depth, meta);
    let mut writer = encoder.write_header().map_err(fail)?;
    writer.write_image_data(data).map_err(fail)?;
    writer.finish().map_err(fail)?;
    Ok(out)
}

/// The encoder of every PNG written here: zlib level 3 with the Sub filter (see the module
/// docs for the measurement) and the chunks `meta` asks for.
pub(crate) fn png_encoder<'a>(
    out: &'a mut Vec<u8>,
    (width, height): (u32, u32),
    colour: png::ColorType,
    depth: png::BitDepth,
    meta: &PngMeta,
) -> png::Encoder<'a, &'a mut Vec<u8>> {
    let mut encoder = png::Encoder::new(out, width, height);
    encoder.set_color(colour);
    encoder.set_depth(depth);
    encoder.set_compression(png::Compression::Fast);
    encoder.set_deflate_compression(png::DeflateCompression::Level(3));
    encoder.set_filter(png::Filter::Sub);
    match meta.encoding {
        Encoding::Srgb => encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual),
        Encoding::Linear => {
            encoder.set_source_gamma(png::ScaledFloat::new(1.0));
            encoder.set_source_chromaticities(png::SourceChromaticities::new(
                (0.3127, 0.3290),
                (0.64, 0.33),
                (0.30, 0.60),
                (0.15, 0.06),
            ));
        }
    }
    if let Some(dpi) = meta.dpi.filter(|d| d.is_finite() && *d > 0.0) {
        let per_metre = (f64::from(dpi) / 0.0254).round() as u32;
        encoder.set_pixel_dims(Some(png::PixelDimensions {
            xppu: per_metre,
            yppu: per_metre,
            unit: png::Unit::Meter,
        }));
    }
    encoder
}

/// A PFM (portable float map) of linear RGB: `PF`, the size, a negative scale for
/// little-endian floats, then the rows bottom to top. Written by hand: the format is a
/// three-line header and the floats, and no crate the build already has writes it.
#[must_use]
pub fn encode_pfm(width: u32, height: u32, rgb: &[f32]) -> Vec<u8> {
    let mut out = format!("PF\n{width} {height}\n-1.0\n").into_bytes();
    let row = 3 * width as usize;
    for line in rgb.chunks_exact(row.max(1)).rev() {
        out.extend(line.iter().flat_map(|v| v.to_le_bytes()));
    }
    out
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
        let dir = folder(path);
        if !std::fs::metadata(dir).is_ok_and(|m| m.is_dir()) {
            return Err(fail(dir, "the output folder does not exist"));
        }
        if std::fs::symlink_metadata(path).is_ok_and(|m| !m.is_file()) {
            return Err(fail(path, "exists and is not a regular file"));
        }
    }
    Ok(())
}

/// Creates `dir` and the folders above it where missing.
///
/// # Errors
/// [`Error::Io`] naming the first part of the path that exists and is not a folder (`--out
/// afile`), or the operating system's reason.
pub fn create_folder(dir: &Path) -> Result<()> {
    let dir: PathBuf = dir.components().collect(); // without a trailing separator
    let not_a_folder = dir.ancestors().find(|a| std::fs::metadata(a).is_ok_and(|m| !m.is_dir()));
    if let Some(file) = not_a_folder {
        let message = "exists and is not a folder, so the output folder cannot be made there";
        return Err(Error::Io { path: file.to_owned(), source: std::io::Error::other(message) });
    }
    std::fs::create_dir_all(&dir).map_err(|source| Error::Io { path: dir.clone(), source })
}

/// Refuses targets that are inputs of the same run (the scene file, a heightmap): the same
/// file by its identity (device and inode), not by its name, so `./s.toml`, a link to it
/// or `dir/../s.toml` are all caught.
///
/// # Errors
/// [`Error::Io`] naming the target and the input it is.
pub fn check_not_inputs(targets: &[PathBuf], inputs: &[PathBuf]) -> Result<()> {
    for target in targets {
        let Ok(t) = std::fs::metadata(target) else { continue };
        for input in inputs {
            if std::fs::metadata(input).is_ok_and(|i| same_file(&t, &i)) {
                let message = format!("is {}, an input of this run; choose another output", input.display());
                return Err(Error::Io { path: target.clone(), source: std::io::Error::other(message) });
            }
        }
    }
    Ok(())
}

#[cfg(unix)]
fn same_file(a: &std::fs::Metadata, b: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    a.dev() == b.dev() && a.ino() == b.ino()
}

#[cfg(not(unix))]
fn same_file(a: &std::fs::Metadata, b: &std::fs::Metadata) -> bool {
    a.len() == b.len() && a.modified().ok() == b.modified().ok() && a.created().ok() == b.created().ok()
}

/// Writes `bytes` to a new file in `dir` named `prefix` + random + `suffix` (never an
/// existing file or link) and returns its path.
///
/// # Errors
/// [`Error::Io`] naming the folder.
pub fn save_new_in(dir: &Path, prefix: &str, suffix: &str, bytes: &[u8]) -> Result<PathBuf> {
    let io = |source| Error::Io { path: dir.to_owned(), source };
    let mut file = new_file_builder(prefix, suffix).tempfile_in(dir).map_err(io)?;
    file.write_all(bytes).map_err(io)?;
    let (_, path) = file.keep().map_err(|e| io(e.error))?;
    Ok(path)
}

/// Fresh files named `prefix` + random + `suffix`, with the permissions a new file gets
/// (0666 less the umask, not tempfile's 0600).
fn new_file_builder<'a>(prefix: &'a str, suffix: &'a str) -> tempfile::Builder<'a, 'a> {
    let mut b = tempfile::Builder::new();
    b.prefix(prefix).suffix(suffix);
    #[cfg(unix)]
    b.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    b
}

/// Writes several files all or nothing, each replaced in one step.
///
/// Every file is first written to a fresh temporary beside its target — an unpredictable
/// name, created exclusively, never through a symbolic link (`tempfile`) — and synced. One
/// file then replaces its target with a single rename, so readers see the old file or the
/// new one and never no file. Several files keep a backup of each existing target first
/// (a hard link, so the target never goes missing either), rename their temporaries in,
/// and, if any step fails, rename the backups back: the folder is as it was. A run that
/// finds temporaries or backups of its own targets left by a killed run removes the
/// temporaries and restores the backups before it starts, and the CLI's SIGINT / SIGTERM
/// handler does the same for its own ([`clean_up_after_signal`]). Targets must be
/// distinct, regular files or absent, in folders that exist ([`check_targets`]).
///
/// # Errors
/// [`Error::Io`] naming the file that failed.
pub fn write_atomically(files: &[(PathBuf, Vec<u8>)]) -> Result<()> {
    check_targets(&files.iter().map(|(p, _)| p.clone()).collect::<Vec<_>>())?;
    for (path, _) in files {
        recover_leftovers(path);
    }
    fn io(path: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
        move |source| Error::Io { path: path.to_owned(), source }
    }
    let mut temps = Vec::with_capacity(files.len());
    for (path, bytes) in files {
        temps.push(Pending::temporary(path, bytes).map_err(io(path))?);
    }
    if let ([(path, _)], [temp]) = (files, temps.as_mut_slice()) {
        return temp.persist(path).map_err(io(path));
    }
    let mut backups = Vec::with_capacity(files.len());
    for (path, _) in files {
        backups.push(Pending::backup(path).map_err(io(path))?);
    }
    // A target that is new has no backup: until the whole set is in place, the signal
    // handler removes it, as the error path below does.
    let mut created = Vec::new();
    for (k, ((path, _), temp)) in files.iter().zip(&mut temps).enumerate() {
        if let Err(source) = temp.persist(path) {
            for ((target, _), backup) in files[..k].iter().zip(&mut backups) {
                if let Some(b) = backup {
                    let _ = b.persist(target);
                } else {
                    let _ = std::fs::remove_file(target);
                }
            }
            live().retain(|(p, _)| !created.contains(p));
            return Err(Error::Io { path: path.clone(), source });
        }
        if backups[k].is_none() {
            live().push((path.clone(), None));
            created.push(path.clone());
        }
    }
    drop(backups);
    live().retain(|(p, _)| !created.contains(p));
    Ok(())
}

/// Marks the names of temporaries and backups: `.NAME.PID.XXXXXX.phongfig-tmp` beside
/// `NAME` (the process id tells a live run's files from a killed run's).
const TEMP_SUFFIX: &str = ".phongfig-tmp";
const BACKUP_SUFFIX: &str = ".phongfig-bak";

/// A temporary or backup file of this process that is not in place yet: removed when
/// dropped (a temporary) or restored over its target by the signal handler (a backup).
struct Pending {
    path: Option<tempfile::TempPath>,
}

/// What the signal handler undoes: live temporaries (removed) and backups (restored over
/// their targets).
static LIVE: std::sync::Mutex<Vec<(PathBuf, Option<PathBuf>)>> = std::sync::Mutex::new(Vec::new());

fn live() -> std::sync::MutexGuard<'static, Vec<(PathBuf, Option<PathBuf>)>> {
    LIVE.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

impl Pending {
    /// `.NAME.PID.`: how this process's temporaries and backups of `target` begin.
    fn prefix(target: &Path) -> String {
        let name = target.file_name().unwrap_or_default().to_string_lossy();
        format!(".{name}.{}.", std::process::id())
    }

    /// `bytes` in a fresh temporary beside `target`, synced, with the permissions a new
    /// file gets (0666 less the umask).
    fn temporary(target: &Path, bytes: &[u8]) -> std::io::Result<Pending> {
        let prefix = Pending::prefix(target);
        let mut file = new_file_builder(&prefix, TEMP_SUFFIX).tempfile_in(folder(target))?;
        live().push((file.path().to_owned(), None));
        file.write_all(bytes)?;
        file.as_file().sync_all()?;
        Ok(Pending { path: Some(file.into_temp_path()) })
    }

    /// A hard link to `target` beside it (a copy where links are not supported), `None`
    /// when there is no target yet.
    fn backup(target: &Path) -> std::io::Result<Option<Pending>> {
        if !target.exists() {
            return Ok(None);
        }
        let prefix = Pending::prefix(target);
        let link = |p: &Path| match std::fs::hard_link(target, p) {
            Err(e) if e.kind() != std::io::ErrorKind::AlreadyExists => copy_new(target, p),
            other => other,
        };
        let file =
            tempfile::Builder::new().prefix(&prefix).suffix(BACKUP_SUFFIX).make_in(folder(target), link)?;
        live().push((file.path().to_owned(), Some(target.to_owned())));
        Ok(Some(Pending { path: Some(file.into_temp_path()) }))
    }

    /// Renames the file over `target`, in one step.
    fn persist(&mut self, target: &Path) -> std::io::Result<()> {
        let Some(path) = self.path.take() else { return Ok(()) };
        let name = path.to_path_buf();
        let result = path.persist(target).map_err(|e| e.error);
        live().retain(|(p, _)| *p != name);
        result
    }
}

impl Drop for Pending {
    fn drop(&mut self) {
        if let Some(path) = self.path.take() {
            let name = path.to_path_buf();
            drop(path); // removes the file
            live().retain(|(p, _)| *p != name);
        }
    }
}

/// A copy of `from` at `to`, which must not exist yet.
fn copy_new(from: &Path, to: &Path) -> std::io::Result<()> {
    let mut src = std::fs::File::open(from)?;
    let mut dst = std::fs::OpenOptions::new().write(true).create_new(true).open(to)?;
    std::io::copy(&mut src, &mut dst)?;
    dst.sync_all()
}

fn folder(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// Removes the temporaries and restores the backups of `target` that a killed run left
/// (those of a process that is still running are left alone).
fn recover_leftovers(target: &Path) {
    let Some(name) = target.file_name().map(|n| n.to_string_lossy().into_owned()) else { return };
    let Ok(entries) = std::fs::read_dir(folder(target)) else { return };
    let prefix = format!(".{name}.");
    for entry in entries.flatten() {
        let file = entry.file_name().to_string_lossy().into_owned();
        let Some(rest) = file.strip_prefix(&prefix) else { continue };
        let (rest, is_backup) = match (rest.strip_suffix(TEMP_SUFFIX), rest.strip_suffix(BACKUP_SUFFIX)) {
            (Some(r), _) => (r, false),
            (_, Some(r)) => (r, true),
            _ => continue,
        };
        // Exactly `PID.RANDOM`: `.a.png.1.x.phongfig-tmp` is a leftover of `a.png`, not of `a`.
        let Some((pid, random)) = rest.split_once('.') else { continue };
        let Ok(pid) = pid.parse::<u32>() else { continue };
        if random.is_empty() || !random.bytes().all(|b| b.is_ascii_alphanumeric()) || process_is_alive(pid) {
            continue;
        }
        let path = entry.path();
        if is_backup {
            restore(&path, target);
        } else {
            let _ = std::fs::remove_file(&path);
        }
    }
}

/// True when a process `pid` is running (read from `/proc` where there is one; elsewhere
/// only this process counts as running).
fn process_is_alive(pid: u32) -> bool {
    pid == std::process::id() || Path::new(&format!("/proc/{pid}")).exists()
}

/// Undoes what this process has not finished writing: removes its temporaries and
/// restores its backups over their targets. For the CLI's SIGINT / SIGTERM handler; a
/// kill that cannot be handled (SIGKILL) leaves them for the next run to clean up.
///
/// The list stays locked afterwards, so no other thread starts a file before the process
/// exits.
pub fn clean_up_after_signal() {
    std::mem::forget(undo_pending(|_| true));
}

/// Undoes this process's pending files whose paths `which` picks; returns the list, still
/// locked.
fn undo_pending(
    which: impl Fn(&Path) -> bool,
) -> std::sync::MutexGuard<'static, Vec<(PathBuf, Option<PathBuf>)>> {
    let mut pending = live();
    for (path, target) in pending.iter().filter(|(p, _)| which(p)) {
        if let Some(t) = target {
            restore(path, t);
        } else {
            let _ = std::fs::remove_file(path);
        }
    }
    pending.retain(|(p, _)| !which(p));
    pending
}

/// Renames a backup over its target; a backup that is still a link to the target itself
/// (the target was never replaced: rename does nothing then) is removed.
fn restore(backup: &Path, target: &Path) {
    let _ = std::fs::rename(backup, target);
    let _ = std::fs::remove_file(backup);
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

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("phongfig-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_planted_at_a_predictable_temporary_name_is_not_followed() {
        let dir = scratch("planted");
        let victim = dir.join("victim.txt");
        std::fs::write(&victim, b"precious").unwrap();
        // The names the old scheme used (.OUT.png.PID.tmp, .OUT.png.PID.bak) for this process.
        for kind in ["tmp", "bak"] {
            let planted = dir.join(format!(".out.png.{}.{kind}", std::process::id()));
            std::os::unix::fs::symlink(&victim, planted).unwrap();
        }
        write_atomically(&[(dir.join("out.png"), b"new".to_vec())]).unwrap();
        write_atomically(&[(dir.join("out.png"), b"newer".to_vec()), (dir.join("b.png"), b"b".to_vec())])
            .unwrap();
        assert_eq!(std::fs::read(&victim).unwrap(), b"precious");
        let out = std::fs::symlink_metadata(dir.join("out.png")).unwrap();
        assert!(out.file_type().is_file(), "out.png must be a regular file, not a link");
        assert_eq!(std::fs::read(dir.join("out.png")).unwrap(), b"newer");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn leftovers_of_a_killed_run_are_removed_or_restored() {
        let dir = scratch("leftovers");
        let dead = 4_000_000_000u32; // no such process
        std::fs::write(dir.join(format!(".a.png.{dead}.x1.phongfig-tmp")), b"half").unwrap();
        std::fs::write(dir.join(format!(".b.png.{dead}.x2.phongfig-bak")), b"old b").unwrap();
        std::fs::write(dir.join(format!(".c.png.{dead}.x3.phongfig-tmp")), b"not ours").unwrap();
        // A run writing a.png and b.png: a's temporary is removed, b's backup restored, then
        // both written; c.png is not among the targets, so its leftover stays.
        write_atomically(&[(dir.join("a.png"), b"a".to_vec()), (dir.join("b.png"), b"new b".to_vec())])
            .unwrap();
        assert_eq!(names(&dir), [format!(".c.png.{dead}.x3.phongfig-tmp"), "a.png".into(), "b.png".into()]);
        assert_eq!(std::fs::read(dir.join("b.png")).unwrap(), b"new b");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn leftovers_of_a_longer_name_are_not_taken_for_a_targets() {
        let dir = scratch("longer-name");
        // `.a.png.1.x…` belongs to a.png (pid 1 is alive); writing `a` must leave it alone.
        std::fs::write(dir.join(".a.png.1.abc.phongfig-tmp"), b"live").unwrap();
        std::fs::write(dir.join(".a.png.1.def.phongfig-bak"), b"live backup").unwrap();
        write_atomically(&[(dir.join("a"), b"a".to_vec()), (dir.join("b"), b"b".to_vec())]).unwrap();
        assert_eq!(names(&dir), [".a.png.1.abc.phongfig-tmp", ".a.png.1.def.phongfig-bak", "a", "b"]);
        assert_eq!(std::fs::read(dir.join("a")).unwrap(), b"a");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_signal_clean_up_removes_temporaries_and_restores_backups() {
        let dir = scratch("signal");
        let target = dir.join("t.png");
        std::fs::write(&target, b"old").unwrap();
        let mine = |p: &Path| p.starts_with(&dir); // not the files of tests running beside
        let temp = Pending::temporary(&target, b"new").unwrap();
        let backup = Pending::backup(&target).unwrap().unwrap();
        drop(undo_pending(mine)); // a signal before the target was replaced
        assert_eq!(names(&dir), ["t.png"]);
        assert_eq!(std::fs::read(&target).unwrap(), b"old");
        drop((temp, backup));
        let mut temp = Pending::temporary(&target, b"new").unwrap();
        let backup = Pending::backup(&target).unwrap().unwrap();
        temp.persist(&target).unwrap();
        drop(undo_pending(mine)); // a signal after it was
        assert_eq!(names(&dir), ["t.png"]);
        assert_eq!(std::fs::read(&target).unwrap(), b"old");
        drop(backup);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn written_files_get_the_permissions_of_a_new_file() {
        use std::os::unix::fs::PermissionsExt;
        let dir = scratch("mode");
        std::fs::write(dir.join("plain"), b"x").unwrap();
        write_atomically(&[(dir.join("ours"), b"x".to_vec())]).unwrap();
        let mode = |n: &str| std::fs::metadata(dir.join(n)).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode("ours"), mode("plain"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// The chunk types of a PNG, in order.
    fn chunks(png: &[u8]) -> Vec<String> {
        let (mut at, mut out) = (8, Vec::new());
        while at + 8 <= png.len() {
            let len = u32::from_be_bytes(png[at..at + 4].try_into().unwrap()) as usize;
            out.push(String::from_utf8_lossy(&png[at + 4..at + 8]).into_owned());
            at += 12 + len;
        }
        out
    }

    #[test]
    fn pngs_say_what_their_levels_mean_and_how_large_a_pixel_is() {
        let p = Pixmap::new(3, 2).unwrap();
        let srgb = encode_png(&p).unwrap();
        assert!(chunks(&srgb).contains(&"sRGB".to_owned()), "{:?}", chunks(&srgb));
        assert!(!chunks(&srgb).contains(&"pHYs".to_owned()));
        let linear = encode_png_with(&p, &PngMeta { encoding: Encoding::Linear, dpi: Some(192.0) }).unwrap();
        let c = chunks(&linear);
        assert!(
            c.contains(&"gAMA".to_owned())
                && c.contains(&"cHRM".to_owned())
                && !c.contains(&"sRGB".to_owned()),
            "{c:?}"
        );
        let decoder = png::Decoder::new(std::io::Cursor::new(&linear)).read_info().unwrap();
        let info = decoder.info();
        assert_eq!(info.gama_chunk, Some(png::ScaledFloat::new(1.0)));
        // 192 dpi = 7559 pixels per metre.
        assert_eq!(info.pixel_dims.map(|d| (d.xppu, d.unit)), Some((7559, png::Unit::Meter)));
    }

    #[test]
    fn png16_and_pfm_keep_more_than_8_bits() {
        let png = encode_png16(2, 1, &[0, 1, 65535, 257, 1000, 2], &PngMeta::default()).unwrap();
        let img = image::load_from_memory(&png).unwrap().into_rgb16();
        assert_eq!(img.get_pixel(0, 0).0, [0, 1, 65535]);
        assert_eq!(img.get_pixel(1, 0).0, [257, 1000, 2]);
        let pfm = encode_pfm(1, 2, &[0.5, 0.25, 2.0, 1.0, 0.0, -0.0]);
        let header = b"PF\n1 2\n-1.0\n";
        assert_eq!(&pfm[..header.len()], header);
        // Bottom row first.
        assert_eq!(&pfm[header.len()..header.len() + 4], &1.0f32.to_le_bytes());
        assert_eq!(pfm.len(), header.len() + 6 * 4);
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
