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
use phongfig::figures::{Format, Lang, Options, encode_canvas, registry};
use phongfig::metrics::{compare, diff_strip};
use std::path::PathBuf;

/// Channel difference above which a pixel counts as differing.
pub const CHANNEL_TOLERANCE: u8 = 2;
/// Share of differing pixels above which a figure fails.
pub const MAX_DIFFERING_SHARE: f64 = 0.0005;

fn check(lang: Lang, sub: &str) {
    let bless = std::env::var_os("PHONGFIG_BLESS").is_some();
    let out_dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("snapshots")
        .join(if sub.is_empty() { "en" } else { sub });
    let mut failures = Vec::new();
    for figure in registry() {
        let options = Options { lang, ..Options::default() };
        // The bytes `phongfig figures` writes.
        let canvas = figure.draw(&options).unwrap_or_else(|e| panic!("{}: {e}", figure.id));
        let png = encode_canvas(&canvas, Format::Png, None).unwrap();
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
        let verdict = compare(&expected, &actual, CHANNEL_TOLERANCE);
        if verdict.is_some_and(|c| c.passes(MAX_DIFFERING_SHARE)) {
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
