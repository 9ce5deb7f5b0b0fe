//! Vector output, checked by independent rasterisers rather than our own code: every
//! figure's SVG through resvg and its PDF through hayro, at the PNG's resolution, against
//! the PNG of the same figure; the PDF's text read back with hayro's interpreter; the SVGs
//! parsed by usvg without a warning; and the same bytes from run to run.
//!
//! Every format comes from one drawing, compared at the vector files' raster scale (2), so
//! the PNG and the vector files hold the same panel pixels and the same snapped lines.
//! A pixel differs when a channel is off by more than 16 levels. resvg is built on
//! tiny-skia, like our raster backend: at most 0.001 % of a figure's pixels differ, so a
//! figure fails above 0.05 % (one missing label is about 0.1 %). hayro (vello's
//! rasteriser) covers the edge pixels of every line and glyph its own way — the diff strips
//! show one-pixel fringes along edges and nothing missing or moved, up to 0.50 % of the
//! pixels (fig03, the figure with the most edges), by up to 81 levels; a figure fails above
//! 0.75 %, and missing text in a PDF is caught by the text test below. hayro draws glyphs
//! unhinted here, as our PNGs do (hinted, 0.6–1.6 % differ). On failure the expected | ×8
//! difference | actual strip is written under the target folder's tmp/vector/ and named in
//! the message.

use crate::support::Scratch;
use phongfig::draw::{Canvas, Item};
use phongfig::figures::{self, Figure, Format, Lang, Options};
use phongfig::metrics::{compare, diff_strip};
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

const LEVELS: u8 = 16;
/// Largest share of differing pixels, by format.
fn max_share(format: Format) -> f64 {
    if format == Format::Svg { 0.0005 } else { 0.0075 }
}
const RASTER_SCALE: f32 = 2.0;

/// Each figure's PNG, SVG and PDF bytes, as `phongfig figures --format all --scale 2`
/// makes them: one drawing, its panels at the raster scale of the vector files.
fn files(lang: Lang) -> Vec<(&'static Figure, BTreeMap<Format, Vec<u8>>)> {
    let jobs = figures::jobs(&[], &[lang], Path::new("out")).unwrap();
    let options = Options { scale: RASTER_SCALE, ..Options::default() };
    let built = figures::build(&jobs, &Format::ALL, &options, RASTER_SCALE).unwrap();
    jobs.iter()
        .map(|job| {
            let of = |f: Format| built.iter().find(|(p, _)| *p == job.path(f)).unwrap().1.clone();
            (job.figure, Format::ALL.into_iter().map(|f| (f, of(f))).collect())
        })
        .collect()
}

fn rgba(width: u32, height: u32, data: Vec<u8>) -> image::RgbaImage {
    image::RgbaImage::from_raw(width, height, data).expect("w × h × 4 bytes")
}

/// The SVG through usvg + resvg at the raster scale, and usvg's warnings.
fn resvg_raster(svg: &[u8], width: u32, height: u32) -> (image::RgbaImage, Vec<String>) {
    let (tree, warnings) =
        with_warnings(|| usvg::Tree::from_data(svg, &usvg::Options::default()).expect("usvg parses"));
    let mut pixmap = tiny_skia::Pixmap::new(width, height).unwrap();
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(&tree, tiny_skia::Transform::from_scale(RASTER_SCALE, RASTER_SCALE), &mut pixmap.as_mut());
    (rgba(width, height, pixmap.take()), warnings)
}

/// The PDF's first page through hayro at the raster scale (pixels per 0.75 pt).
fn hayro_raster(pdf: &[u8], width: u32, height: u32) -> image::RgbaImage {
    use hayro::hayro_interpret::InterpreterSettings;
    use hayro::hayro_interpret::util::TransformExt;
    use hayro::kurbo::Affine;
    use hayro::vello_cpu::color::palette::css::WHITE;
    use hayro::vello_cpu::peniko::ImageAlphaType;
    use hayro::vello_cpu::{Pixmap, RasterizerSettings, RenderContext, Resources, TargetInit};
    let doc = hayro::hayro_syntax::Pdf::new(pdf.to_vec()).expect("hayro parses");
    let pages = doc.pages();
    let (w, h) = (u16::try_from(width).unwrap(), u16::try_from(height).unwrap());
    let mut ctx = RenderContext::new(w, h);
    let scale = f64::from(RASTER_SCALE / phongfig::draw::POINTS_PER_UNIT);
    let ts = Affine::scale(scale) * pages[0].initial_transform(true).to_kurbo();
    let cache = hayro::RenderCache::new();
    // Unhinted glyph outlines, each drawn where it is (no cache of glyph bitmaps at rounded
    // positions): what our PNGs are, and what a PDF viewer at high zoom shows.
    let render = hayro::RenderSettings { hinting: false, glyph_caching: false, ..Default::default() };
    hayro::render_into(&pages[0], &cache, &InterpreterSettings::default(), &render, &mut ctx, ts);
    ctx.flush();
    let mut pixmap = Pixmap::new(w, h);
    let settings = RasterizerSettings {
        target_init: TargetInit::Clear(WHITE),
        render_mode: hayro::vello_cpu::RenderMode::OptimizeQuality,
        ..Default::default()
    };
    ctx.render_with(&mut pixmap, &mut Resources::default(), settings);
    rgba(width, height, pixmap.take_rgba8(ImageAlphaType::Alpha))
}

/// Compares each figure's rasterised vector file with its PNG; returns the failures.
fn check_rasters(lang: Lang, format: Format) -> Vec<String> {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("vector");
    let mut failures = Vec::new();
    for (figure, files) in files(lang) {
        let png = image::load_from_memory(&files[&Format::Png]).unwrap().into_rgba8();
        let (w, h) = png.dimensions();
        let actual = match format {
            Format::Svg => {
                let (img, warnings) = resvg_raster(&files[&Format::Svg], w, h);
                if !warnings.is_empty() {
                    failures.push(format!("{} ({lang:?}): usvg warns {warnings:?}", figure.id));
                }
                img
            }
            _ => hayro_raster(&files[&Format::Pdf], w, h),
        };
        let c = compare(&png, &actual, LEVELS).unwrap();
        let passes = c.passes(max_share(format));
        // PHONGFIG_VECTOR_STRIPS=1 writes the strips of passing figures too, to look at.
        if !passes || std::env::var_os("PHONGFIG_VECTOR_STRIPS").is_some() {
            std::fs::create_dir_all(&out).unwrap();
            let strip = out.join(format!("{}-{lang:?}.{}.diff.png", figure.id, format.extension()));
            diff_strip(&png, &actual).save(&strip).unwrap();
            if !passes {
                failures.push(format!(
                    "{} ({lang:?}) {}: {c:?}; {}",
                    figure.id,
                    format.extension(),
                    strip.display()
                ));
            }
        }
    }
    failures
}

#[test]
fn every_svg_rasterised_by_resvg_matches_its_png() {
    let failures: Vec<String> =
        [Lang::En, Lang::Ru].into_iter().flat_map(|l| check_rasters(l, Format::Svg)).collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_pdf_rasterised_by_hayro_matches_its_png() {
    let failures: Vec<String> =
        [Lang::En, Lang::Ru].into_iter().flat_map(|l| check_rasters(l, Format::Pdf)).collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

// ---------------------------------------------------------------------------------------
// The PDF's text, as a reader copies it.

/// The characters of every glyph run hayro finds, run by run, through the ToUnicode maps.
fn pdf_text(pdf: &[u8]) -> String {
    use hayro::hayro_interpret::font::GlyphRun;
    use hayro::hayro_interpret::hayro_cmap::BfString;
    use hayro::hayro_interpret::kurbo::{Affine, BezPath, Rect};
    use hayro::hayro_interpret::{
        BlendMode, ClipPath, Context, Device, DrawMode, DrawProps, Image, ImageDrawProps, InterpreterCache,
        InterpreterSettings, SoftMask, interpret_page,
    };
    #[derive(Default)]
    struct Collector(String);
    impl<'a> Device<'a> for Collector {
        fn draw_path(&mut self, _: &BezPath, _: DrawProps<'a>, _: &DrawMode) {}
        fn push_clip_path(&mut self, _: &ClipPath) {}
        fn push_transparency_group(&mut self, _: f32, _: Option<SoftMask<'a>>, _: BlendMode) {}
        fn draw_glyph_run(&mut self, run: &GlyphRun<'_, 'a>, _: DrawProps<'a>, _: &DrawMode) {
            for g in run.glyphs() {
                match g.as_unicode() {
                    Some(BfString::Char(c)) => self.0.push(c),
                    Some(BfString::String(s)) => self.0.push_str(&s),
                    None => self.0.push('\u{FFFD}'),
                }
            }
            self.0.push('\n');
        }
        fn draw_image(&mut self, _: Image<'a, '_>, _: ImageDrawProps<'a>) {}
        fn pop_clip(&mut self) {}
        fn pop_transparency_group(&mut self) {}
    }
    let doc = hayro::hayro_syntax::Pdf::new(pdf.to_vec()).expect("hayro parses");
    let cache = InterpreterCache::new();
    let mut text = String::new();
    for page in doc.pages().iter() {
        let (w, h) = page.render_dimensions();
        let area = Rect::new(0.0, 0.0, f64::from(w), f64::from(h));
        let mut ctx =
            Context::new(Affine::IDENTITY, area, &cache, page.xref(), InterpreterSettings::default());
        let mut device = Collector::default();
        interpret_page(page, &mut ctx, &mut device);
        text.push_str(&device.0);
    }
    text
}

fn no_space(s: &str) -> String {
    s.chars().filter(|c| !c.is_whitespace()).collect()
}

/// The characters of each label on the canvas, as drawn (scripts after their base).
fn labels(canvas: &Canvas) -> Vec<(String, String)> {
    canvas
        .items()
        .iter()
        .filter_map(|item| match item {
            Item::Text(run) => {
                Some((run.markup.clone(), no_space(&run.glyphs.iter().map(|g| g.ch).collect::<String>())))
            }
            _ => None,
        })
        .collect()
}

#[test]
fn every_label_is_text_in_the_pdf_greek_and_cyrillic_included() {
    for lang in [Lang::En, Lang::Ru] {
        let mut all = String::new();
        for (figure, files) in files(lang) {
            let text = no_space(&pdf_text(&files[&Format::Pdf]));
            let canvas = figure.draw(&Options { lang, scale: RASTER_SCALE, ..Options::default() }).unwrap();
            for (markup, chars) in labels(&canvas) {
                assert!(
                    text.contains(&chars),
                    "{} ({lang:?}): label {markup:?} ({chars:?}) is not in the PDF's text",
                    figure.id
                );
            }
            all.push_str(&text);
        }
        for word in ["α=0.1", "θ", "cos", "N·L"] {
            assert!(all.contains(word), "{lang:?}: no {word:?} in the PDFs' text");
        }
        if lang == Lang::Ru {
            for word in ["Прожектор", "Фонг", "отражения"] {
                assert!(all.contains(word), "no {word:?} in the Russian PDFs' text");
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Determinism and the sheet.

#[test]
fn svg_and_pdf_bytes_are_the_same_from_run_to_run() {
    let only: Vec<String> = ["fig04", "fig10", "fig07"].map(String::from).to_vec();
    let jobs = figures::jobs(&only, &[Lang::Ru], Path::new("out")).unwrap();
    let formats = [Format::Svg, Format::Pdf];
    let once = figures::build(&jobs, &formats, &Options::default(), RASTER_SCALE).unwrap();
    let again = figures::build(&jobs, &formats, &Options::default(), RASTER_SCALE).unwrap();
    assert_eq!(once.len(), 6);
    for ((path, a), (_, b)) in once.iter().zip(&again) {
        assert!(a == b, "{} differs between two runs", path.display());
    }
    let sheet = |l| figures::sheet(&[&figures::registry()[0], &figures::registry()[3]], l, 1.0).unwrap();
    assert!(sheet(Lang::En) == sheet(Lang::En), "the sheet differs between two runs");
}

#[test]
fn the_sheet_has_a_page_and_a_bookmark_per_figure_with_its_caption() {
    let all: Vec<&Figure> = figures::registry().iter().collect();
    let pdf = figures::sheet(&all, Lang::Ru, 1.0).unwrap();
    let doc = hayro::hayro_syntax::Pdf::new(pdf.clone()).unwrap();
    assert_eq!(doc.pages().len(), all.len());
    let text = no_space(&pdf_text(&pdf));
    for f in &all {
        assert!(
            text.contains(&format!("Рис.{}.", f.number)),
            "no caption of figure {} in the sheet",
            f.number
        );
    }
    let raw = String::from_utf8_lossy(&pdf);
    assert!(raw.contains("/Outlines"), "no outline");
    assert_eq!(raw.matches("/Dest").count(), all.len(), "a bookmark per page");
}

// ---------------------------------------------------------------------------------------
// usvg's warnings, per thread (each test runs on its own).

thread_local! {
    static WARNINGS: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, m: &log::Metadata) -> bool {
        m.level() <= log::Level::Warn
    }
    fn log(&self, r: &log::Record) {
        if self.enabled(r.metadata()) {
            WARNINGS.with(|w| w.borrow_mut().push(format!("{}: {}", r.target(), r.args())));
        }
    }
    fn flush(&self) {}
}

static CAPTURE: Capture = Capture;

/// Runs `f` and returns what it logged at warning level or above on this thread.
fn with_warnings<T>(f: impl FnOnce() -> T) -> (T, Vec<String>) {
    let _ = log::set_logger(&CAPTURE);
    log::set_max_level(log::LevelFilter::Warn);
    WARNINGS.with(|w| w.borrow_mut().clear());
    let out = f();
    (out, WARNINGS.with(|w| std::mem::take(&mut *w.borrow_mut())))
}

#[test]
fn the_warning_capture_sees_usvg_warnings() {
    let bad = r#"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20"><image width="5" height="5" href="data:image/png;base64,AAAA"/></svg>"#;
    let (_, warnings) = resvg_raster(bad.as_bytes(), 40, 40);
    assert_eq!(warnings.len(), 1, "{warnings:?}");
}

// ---------------------------------------------------------------------------------------
// Bad input through the command line.

fn run(args: &[&str]) -> std::process::Output {
    crate::support::phongfig(args)
}

#[test]
fn an_unknown_format_is_refused_and_nothing_is_written() {
    let dir = Scratch::new("vector-format");
    let o = run(&["figures", "--only", "fig04", "--format", "png,bmp", "--out", dir.0.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = crate::support::stderr(&o);
    assert!(err.contains("bmp") && err.contains("svg") && err.contains("pdf"), "{err}");
    assert!(dir.files().is_empty(), "{:?}", dir.files());
}

#[test]
fn a_sheet_into_a_missing_folder_is_refused_before_any_work() {
    let dir = Scratch::new("vector-sheet");
    let target = dir.path("missing/handout.pdf");
    let o = run(&["figures", "--sheet", target.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = crate::support::stderr(&o);
    assert!(err.contains("missing") && err.contains("folder does not exist"), "{err}");
    assert!(dir.files().is_empty());
    let o = run(&["figures", "--sheet", dir.path("h.pdf").to_str().unwrap(), "--lang", "all"]);
    assert!(!o.status.success() && crate::support::stderr(&o).contains("one language"));
    assert!(dir.files().is_empty());
}

#[test]
fn an_unwritable_target_leaves_every_previous_file_as_it_was() {
    let dir = Scratch::new("vector-unwritable");
    let out = dir.0.to_str().unwrap();
    let o = run(&["figures", "--only", "fig04,fig02", "--format", "png,svg", "--out", out]);
    assert!(o.status.success(), "{}", crate::support::stderr(&o));
    let before: Vec<(PathBuf, Vec<u8>)> =
        dir.files().iter().map(|f| (dir.path(f), std::fs::read(dir.path(f)).unwrap())).collect();
    assert_eq!(before.len(), 4);
    std::fs::create_dir(dir.path("fig02-vectors.pdf")).unwrap();
    let o = run(&["figures", "--only", "fig04,fig02", "--format", "all", "--out", out]);
    assert!(!o.status.success());
    assert!(crate::support::stderr(&o).contains("not a regular file"), "{}", crate::support::stderr(&o));
    for (path, bytes) in &before {
        assert!(std::fs::read(path).unwrap() == *bytes, "{} changed", path.display());
    }
    assert!(!dir.path("fig04-angular-falloff.pdf").exists(), "nothing new was written");
}
