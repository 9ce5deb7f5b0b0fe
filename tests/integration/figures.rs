//! Snapshot tests: every figure is regenerated and compared with its committed reference
//! in figures/ (English) and figures/ru/ (Russian).
//!
//! Tolerance: a pixel differs when any channel is off by more than 2 levels; a figure
//! fails when more than 0.05 % of its pixels differ (or its size changed). On one machine
//! the output is byte-identical, so the tolerance only absorbs libm differences between
//! machines. On failure the new image and an expected | ×8 difference | actual strip are
//! written under the target folder's tmp/snapshots/ and named in the message.
//!
//! To bless new references: `PHONGFIG_BLESS=1 cargo test --release --test integration
//! figures`, or regenerate them with `cargo run --release -- figures --lang all` (the same
//! images). A missing reference fails unless blessing.

use crate::support::root;
use phongfig::figures::{Lang, Options, registry};
use phongfig::output::encode_png;
use std::path::PathBuf;

/// Channel difference above which a pixel counts as differing.
pub const CHANNEL_TOLERANCE: u8 = 2;
/// Share of differing pixels above which a figure fails.
pub const MAX_DIFFERING_SHARE: f64 = 0.0005;

/// The outcome of comparing two RGBA images.
#[derive(Debug, PartialEq)]
pub struct Comparison {
    pub differing: usize,
    pub pixels: usize,
    pub max_channel_diff: u8,
}

impl Comparison {
    pub fn passes(&self) -> bool {
        (self.differing as f64) <= MAX_DIFFERING_SHARE * self.pixels as f64
    }
}

/// Compares `actual` with `expected`; `None` when their sizes differ.
pub fn compare(expected: &image::RgbaImage, actual: &image::RgbaImage) -> Option<Comparison> {
    if expected.dimensions() != actual.dimensions() {
        return None;
    }
    let mut c = Comparison { differing: 0, pixels: 0, max_channel_diff: 0 };
    for (e, a) in expected.pixels().zip(actual.pixels()) {
        let d = e.0.iter().zip(a.0).map(|(x, y)| x.abs_diff(y)).max().unwrap();
        c.pixels += 1;
        c.max_channel_diff = c.max_channel_diff.max(d);
        c.differing += usize::from(d > CHANNEL_TOLERANCE);
    }
    Some(c)
}

/// expected | difference ×8 | actual, side by side.
fn diff_strip(expected: &image::RgbaImage, actual: &image::RgbaImage) -> image::RgbaImage {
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

fn check(lang: Lang, sub: &str) {
    let bless = std::env::var_os("PHONGFIG_BLESS").is_some();
    let out_dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("snapshots")
        .join(if sub.is_empty() { "en" } else { sub });
    let mut failures = Vec::new();
    for figure in registry() {
        let options = Options { lang, ..Options::default() };
        let image = figure.render(&options).unwrap_or_else(|e| panic!("{}: {e}", figure.id));
        let png = encode_png(&image).unwrap();
        let reference: PathBuf = root().join("figures").join(sub).join(format!("{}.png", figure.id));
        if bless {
            std::fs::create_dir_all(reference.parent().unwrap()).unwrap();
            std::fs::write(&reference, &png).unwrap();
            continue;
        }
        let actual = image::load_from_memory(&png).unwrap().into_rgba8();
        let Ok(expected) = image::open(&reference).map(|i| i.into_rgba8()) else {
            failures.push(format!("{}: no reference (bless with PHONGFIG_BLESS=1)", reference.display()));
            continue;
        };
        let verdict = compare(&expected, &actual);
        if verdict.as_ref().is_some_and(Comparison::passes) {
            continue;
        }
        std::fs::create_dir_all(&out_dir).unwrap();
        let new = out_dir.join(format!("{}.png", figure.id));
        let strip = out_dir.join(format!("{}.diff.png", figure.id));
        std::fs::write(&new, &png).unwrap();
        diff_strip(&expected, &actual).save(&strip).unwrap();
        failures.push(format!(
            "{}: {:?} (size {:?} vs {:?}); new image {}, expected|diff×8|actual {}",
            figure.id,
            verdict,
            expected.dimensions(),
            actual.dimensions(),
            new.display(),
            strip.display()
        ));
    }
    assert!(failures.is_empty(), "figures differ from their references:\n{}", failures.join("\n"));
}

#[test]
fn english_figures_match_their_references() {
    check(Lang::En, "");
}

#[test]
fn russian_figures_match_their_references() {
    check(Lang::Ru, "ru");
}

#[test]
fn the_comparison_fails_when_a_figure_changes() {
    let base =
        image::RgbaImage::from_fn(100, 100, |x, y| image::Rgba([(x * 2) as u8, (y * 2) as u8, 90, 255]));
    assert!(compare(&base, &base).unwrap().passes());
    let mut small = base.clone();
    small.get_pixel_mut(3, 3).0[0] += 2; // within tolerance
    assert!(compare(&base, &small).unwrap().passes());
    let mut changed = base.clone();
    for x in 0..10 {
        changed.get_pixel_mut(x, 50).0[1] ^= 0x40; // 10 pixels = 0.1 %
    }
    let c = compare(&base, &changed).unwrap();
    assert_eq!(c.differing, 10);
    assert!(!c.passes());
    assert!(compare(&base, &image::RgbaImage::new(100, 99)).is_none());
}

#[test]
fn no_figure_has_overlapping_or_clipped_labels_or_labels_on_arrows() {
    for lang in [Lang::En, Lang::Ru] {
        for figure in registry() {
            let canvas = (figure.build)(&Options { lang, ..Options::default() }).unwrap();
            let overlaps: Vec<String> = canvas
                .overlapping_text()
                .iter()
                .map(|(a, b)| format!("{:?} × {:?}", a.text, b.text))
                .collect();
            assert!(overlaps.is_empty(), "{} ({lang:?}): overlapping labels {overlaps:?}", figure.id);
            let outside = canvas.out_of_bounds();
            assert!(outside.is_empty(), "{} ({lang:?}): drawn outside the canvas: {outside:?}", figure.id);
            let on_arrows: Vec<String> = canvas
                .labels_on_arrows()
                .iter()
                .map(|(t, a, b)| format!("{:?} on {a:?} → {b:?}", t.text))
                .collect();
            assert!(on_arrows.is_empty(), "{} ({lang:?}): labels on arrows: {on_arrows:?}", figure.id);
        }
    }
}

#[test]
fn every_figure_is_byte_identical_from_run_to_run() {
    for figure in registry() {
        let once = figure.render(&Options::default()).unwrap();
        let again = figure.render(&Options::default()).unwrap();
        assert!(once.data() == again.data(), "{} differs between two runs", figure.id);
    }
}

#[test]
fn figures_scale_for_print() {
    let figure = &registry()[0];
    let one = figure.render(&Options::default()).unwrap();
    let two = figure.render(&Options { scale: 2.0, ..Options::default() }).unwrap();
    assert_eq!((two.width(), two.height()), (2 * one.width(), 2 * one.height()));
}
