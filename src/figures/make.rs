//! Making figure files: the formats, which files a run makes, building them in parallel,
//! the handout sheet, and how long it takes.
//!
//! Every format comes from one drawing ([`Figure::draw`]): PNG rasterises it at the
//! figure scale; SVG and PDF write it as vectors, with the rendered panels embedded at the
//! raster scale (2 by default: crisp in print), so a figure meant for both is drawn twice
//! only when the two scales differ.

use super::{Figure, Lang, Options, REGISTRY, common, find};
use crate::draw::markup::plain_text;
use crate::draw::{Canvas, PdfDocument};
use crate::error::{Error, Result};
use crate::output::{PngMeta, encode_png_with};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// A file format a figure can be written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Format {
    /// A raster image at the figure scale.
    Png,
    /// SVG 1.1: text as outlines, rendered panels as embedded PNGs.
    Svg,
    /// PDF: selectable text, lossless panels.
    Pdf,
}

impl Format {
    /// Every format, in the order files are listed.
    pub const ALL: [Format; 3] = [Format::Png, Format::Svg, Format::Pdf];

    /// The file extension, which is also the format's name on the command line.
    #[must_use]
    pub fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Svg => "svg",
            Format::Pdf => "pdf",
        }
    }

    /// The format of a name or extension (`png`, `SVG`, …).
    #[must_use]
    pub fn from_name(name: &str) -> Option<Format> {
        Format::ALL.into_iter().find(|f| f.extension().eq_ignore_ascii_case(name))
    }
}

/// One figure to make in one language: which, and the files it goes to without their
/// extension.
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    /// The figure.
    pub figure: &'static Figure,
    /// Its language.
    pub lang: Lang,
    /// `out/ID`, or `out/ru/ID` for Russian.
    pub stem: PathBuf,
}

impl Job {
    /// The file of this figure in `format`: `out/ID.png`, `out/ru/ID.pdf`, …
    #[must_use]
    pub fn path(&self, format: Format) -> PathBuf {
        self.stem.with_extension(format.extension())
    }
}

/// The figures `only` names (every figure when it is empty; each once, in the order
/// given; see [`find`] for the names accepted), in each of `langs`, under `out`.
///
/// # Errors
/// [`Error::UnknownFigure`] for a name that names no figure.
pub fn jobs(only: &[String], langs: &[Lang], out: &Path) -> Result<Vec<Job>> {
    let mut chosen: Vec<&'static Figure> =
        if only.is_empty() { REGISTRY.iter().collect() } else { Vec::new() };
    for name in only {
        let f = find(name)?;
        if !chosen.iter().any(|c| c.id == f.id) {
            chosen.push(f);
        }
    }
    let job = |lang: Lang, figure: &'static Figure| Job {
        figure,
        lang,
        stem: out.join(lang.folder()).join(figure.id),
    };
    Ok(langs.iter().flat_map(|&lang| chosen.iter().map(move |&f| job(lang, f))).collect())
}

/// The figure's caption as plain text ("Figure 4. …"), the title of its SVG and PDF.
#[must_use]
pub fn title(figure: &Figure, lang: Lang) -> String {
    plain_text(&common::caption_text(figure, lang))
}

/// Builds every job in every format, in parallel, and returns each file's path and bytes;
/// nothing is written. PNGs have their panels at `options.scale`, SVGs and PDFs at
/// `raster_scale`; `options.lang` is replaced by each job's language. Each figure is
/// encoded as soon as it is drawn, so only the files' bytes are kept.
///
/// # Errors
/// The first figure that fails to build (the pixel budget at huge scales).
pub fn build(
    jobs: &[Job],
    formats: &[Format],
    options: &Options,
    raster_scale: f32,
) -> Result<Vec<(PathBuf, Vec<u8>)>> {
    // One task per figure, its languages in turn, so that they share their panels'
    // renders (the scenes are the same in every language).
    let mut groups: Vec<Vec<&Job>> = Vec::new();
    for job in jobs {
        match groups.iter_mut().find(|g| g[0].figure.id == job.figure.id) {
            Some(g) => g.push(job),
            None => groups.push(vec![job]),
        }
    }
    let built: Vec<Vec<(PathBuf, Vec<u8>)>> = groups
        .par_iter()
        .map(|group| {
            common::with_shared_renders(|| {
                let files = group.iter().map(|job| build_job(job, formats, options, raster_scale));
                files.collect::<Result<Vec<_>>>().map(|f| f.into_iter().flatten().collect())
            })
        })
        .collect::<Result<_>>()?;
    // Back in the jobs' order.
    let mut all: Vec<(PathBuf, Vec<u8>)> = built.into_iter().flatten().collect();
    let position = |p: &PathBuf| jobs.iter().position(|j| p.with_extension("") == j.stem);
    all.sort_by_key(|(p, _)| position(p));
    Ok(all)
}

fn build_job(
    job: &Job,
    formats: &[Format],
    options: &Options,
    raster_scale: f32,
) -> Result<Vec<(PathBuf, Vec<u8>)>> {
    let options = Options { lang: job.lang, ..*options };
    let raster = formats.contains(&Format::Png).then(|| job.figure.draw(&options)).transpose()?;
    let wants_vector = formats.iter().any(|f| *f != Format::Png);
    let vector = match &raster {
        _ if !wants_vector => None,
        Some(canvas) if options.scale == raster_scale => Some(canvas.clone()),
        _ => Some(job.figure.draw(&Options { scale: raster_scale, ..options })?),
    };
    let title = title(job.figure, job.lang);
    formats
        .iter()
        .map(|&format| {
            let canvas = if format == Format::Png { &raster } else { &vector };
            let canvas = canvas.as_ref().expect("each format's drawing was made above");
            let bytes = encode_canvas(canvas, format, Some(&title))?;
            Ok((job.path(format), bytes))
        })
        .collect()
}

/// A drawing's file in `format`: a PNG at the canvas's scale (its `pHYs` chunk says
/// 96 × scale pixels an inch, so a `--scale 2` figure prints at the size of a scale-1 one),
/// or an SVG or PDF titled `title`.
///
/// # Errors
/// [`Error::TooLarge`] when the PNG's pixels cannot be allocated, and encoding errors.
pub fn encode_canvas(canvas: &Canvas, format: Format, title: Option<&str>) -> Result<Vec<u8>> {
    match format {
        Format::Png => {
            let (w, h) = canvas.device_size();
            let too_large = || Error::TooLarge {
                what: "figure".into(),
                reason: format!("{w}×{h} pixels cannot be allocated"),
            };
            let pixmap = canvas.to_pixmap().ok_or_else(too_large)?;
            let meta = PngMeta { dpi: Some(96.0 * canvas.scale()), ..PngMeta::default() };
            encode_png_with(&pixmap, &meta)
        }
        Format::Svg => Ok(canvas.to_svg(title)?.into_bytes()),
        Format::Pdf => canvas.to_pdf(title),
    }
}

/// One PDF of `figures` in `lang`, a page each with its number and the lecture's caption
/// under it, and a bookmark per figure: a handout. Panels are at `raster_scale`.
///
/// # Errors
/// As [`build`].
pub fn sheet(figures: &[&'static Figure], lang: Lang, raster_scale: f32) -> Result<Vec<u8>> {
    let options = Options { lang, scale: raster_scale, caption: true, transparent: false };
    let pages: Vec<Canvas> = figures.par_iter().map(|f| f.draw(&options)).collect::<Result<_>>()?;
    let heading = match lang {
        Lang::En => "The figures of the lecture on the Phong and Blinn-Phong lighting models",
        Lang::Ru => "Рисунки лекции о моделях освещения Фонга и Блинна — Фонга",
    };
    let mut doc = PdfDocument::new(Some(heading));
    for (figure, page) in figures.iter().zip(&pages) {
        doc.page(page, Some(&title(figure, lang)))?;
    }
    doc.finish()
}

/// How long [`build`] takes for every English figure and the memory it peaks at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timing {
    /// Median wall time, seconds.
    pub wall: f64,
    /// Largest peak resident memory of the process during a run, MiB (`None` where it
    /// cannot be read).
    pub peak_mib: Option<f64>,
}

/// Times [`build`] of every English figure as PNG `runs` times in this process (each
/// figure built and PNG-encoded, not written), resetting the process's peak memory before
/// each run.
///
/// # Errors
/// As [`build`].
pub fn time_builds(runs: usize) -> Result<Timing> {
    let jobs = jobs(&[], &[Lang::En], Path::new(""))?;
    let (mut walls, mut peak) = (Vec::with_capacity(runs), None::<u64>);
    for _ in 0..runs.max(1) {
        let reset = crate::metrics::reset_peak_memory();
        let start = std::time::Instant::now();
        std::hint::black_box(build(&jobs, &[Format::Png], &Options::default(), 1.0)?);
        walls.push(start.elapsed().as_secs_f64());
        let now = crate::metrics::peak_memory_kib().filter(|_| reset);
        peak = peak.max(now);
    }
    walls.sort_by(f64::total_cmp);
    Ok(Timing { wall: walls[walls.len() / 2], peak_mib: peak.map(|k| k as f64 / 1024.0) })
}
