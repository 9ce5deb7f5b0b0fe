//! The lecture's figures, one module each, and the registry that lists them.
//!
//! A figure's module says what the figure shows: which scene is rendered (through the same
//! [`mod@crate::render`] path as `phongfig render`), which vectors and curves are drawn, and its
//! labels in English and Russian. [`common`] holds the shared palette, text styles and
//! helpers that put rendered panels onto a [`Canvas`].

pub mod common;
mod diagram;
mod fig01_phong_sphere;
mod fig02_vectors;
mod fig03_inverse_square;
mod fig04_angular_falloff;
mod fig05_directional_light;
mod fig06_point_light;
mod fig07_spotlights;
mod fig08_material_scattering;
mod fig09_reflection_vector;
mod fig10_reflection_terms;
mod fig11_terms_no_ambient;
mod fig12_flat_vs_phong;
mod fig13_halfway_vector;
mod fig14_phong_vs_blinn;

use crate::draw::{Canvas, Pixmap};
use crate::error::{Error, Result};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// Language of a figure's text.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Lang {
    /// English (the default).
    #[default]
    En,
    /// Russian, the lecture's language.
    Ru,
}

impl Lang {
    /// The subfolder of the output folder a language's figures go to: none for English,
    /// `ru/` for Russian.
    #[must_use]
    pub fn folder(self) -> &'static str {
        match self {
            Lang::En => "",
            Lang::Ru => "ru",
        }
    }
}

/// A string in both languages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tr {
    /// English.
    pub en: &'static str,
    /// Russian.
    pub ru: &'static str,
}

impl Tr {
    /// The text in `lang`.
    #[must_use]
    pub fn get(&self, lang: Lang) -> &'static str {
        match lang {
            Lang::En => self.en,
            Lang::Ru => self.ru,
        }
    }
}

/// Shorthand for a [`Tr`].
#[must_use]
pub const fn tr(en: &'static str, ru: &'static str) -> Tr {
    Tr { en, ru }
}

/// How to build a figure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Text language.
    pub lang: Lang,
    /// Device pixels per logical unit (2 for HiDPI or print).
    pub scale: f32,
    /// Add the lecture's caption ("Figure N. …") in a strip below the figure.
    pub caption: bool,
}

impl Default for Options {
    /// English, scale 1, no caption.
    fn default() -> Self {
        Options { lang: Lang::En, scale: 1.0, caption: false }
    }
}

/// One lecture figure.
pub struct Figure {
    /// File stem, e.g. `fig04-angular-falloff`.
    pub id: &'static str,
    /// The lecture's figure number.
    pub number: u32,
    /// The lecture's caption (its Russian text, and an English translation).
    pub caption: Tr,
    /// What of the lecture's figure cannot be computed, if anything.
    pub not_computed: Option<Tr>,
    /// Draws the figure (without the caption strip).
    pub build: fn(&Options) -> Result<Canvas>,
}

impl Figure {
    /// The figure's drawing, with the caption strip when asked; its rendered panels are at
    /// `options.scale` device pixels per logical unit.
    ///
    /// # Errors
    /// Whatever rendering its panels returns (the pixel budget at huge scales).
    pub fn draw(&self, options: &Options) -> Result<Canvas> {
        let canvas = (self.build)(options)?;
        if options.caption { common::with_caption(canvas, self, options) } else { Ok(canvas) }
    }

    /// The figure as an image, with the caption strip when asked.
    ///
    /// # Errors
    /// As [`Figure::draw`], and [`Error::TooLarge`] when the image cannot be allocated.
    pub fn render(&self, options: &Options) -> Result<Pixmap> {
        let canvas = self.draw(options)?;
        let (w, h) = canvas.device_size();
        canvas.to_pixmap().ok_or_else(|| Error::TooLarge {
            what: self.id.into(),
            reason: format!("{w}×{h} pixels cannot be allocated"),
        })
    }
}

static REGISTRY: &[Figure] = &[
    fig01_phong_sphere::FIGURE,
    fig02_vectors::FIGURE,
    fig03_inverse_square::FIGURE,
    fig04_angular_falloff::FIGURE,
    fig05_directional_light::FIGURE,
    fig06_point_light::FIGURE,
    fig07_spotlights::FIGURE,
    fig08_material_scattering::FIGURE,
    fig09_reflection_vector::FIGURE,
    fig10_reflection_terms::FIGURE,
    fig11_terms_no_ambient::FIGURE,
    fig12_flat_vs_phong::FIGURE,
    fig13_halfway_vector::FIGURE,
    fig14_phong_vs_blinn::FIGURE,
];

/// Every figure, in the lecture's order.
#[must_use]
pub fn registry() -> &'static [Figure] {
    REGISTRY
}

/// The figure with this id.
///
/// # Errors
/// [`Error::UnknownFigure`] for an id the registry does not have.
pub fn find(id: &str) -> Result<&'static Figure> {
    REGISTRY.iter().find(|f| f.id == id).ok_or_else(|| Error::UnknownFigure(id.to_owned()))
}

/// One figure to make: which, in which language, and the file it goes to.
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    /// The figure.
    pub figure: &'static Figure,
    /// Its language.
    pub lang: Lang,
    /// `out/ID.png`, or `out/ru/ID.png` for Russian.
    pub path: PathBuf,
}

impl std::fmt::Debug for Figure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.id)
    }
}

impl PartialEq for Figure {
    fn eq(&self, other: &Figure) -> bool {
        self.id == other.id
    }
}

/// The figures `only` names (every figure when it is empty; each once, in the order
/// given), in each of `langs`, with their files under `out`.
///
/// # Errors
/// [`Error::UnknownFigure`] for an id the registry does not have.
pub fn jobs(only: &[String], langs: &[Lang], out: &Path) -> Result<Vec<Job>> {
    let mut chosen: Vec<&'static Figure> =
        if only.is_empty() { REGISTRY.iter().collect() } else { Vec::new() };
    for id in only {
        let f = find(id)?;
        if !chosen.iter().any(|c| c.id == f.id) {
            chosen.push(f);
        }
    }
    let job = |lang: Lang, figure: &'static Figure| Job {
        figure,
        lang,
        path: out.join(lang.folder()).join(format!("{}.png", figure.id)),
    };
    Ok(langs.iter().flat_map(|&lang| chosen.iter().map(move |&f| job(lang, f))).collect())
}

/// Builds every job's figure and PNG-encodes it as soon as it is drawn, in parallel, so
/// only PNG bytes are kept whatever the scale; nothing is written. `options.lang` is
/// replaced by each job's language.
///
/// # Errors
/// The first figure that fails to build (the pixel budget at huge scales).
pub fn build(jobs: &[Job], options: &Options) -> Result<Vec<(PathBuf, Vec<u8>)>> {
    jobs.par_iter()
        .map(|job| {
            let image = job.figure.render(&Options { lang: job.lang, ..*options })?;
            Ok((job.path.clone(), crate::output::encode_png(&image)?))
        })
        .collect()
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

/// Times [`build`] of every English figure `runs` times in this process (each figure
/// built and PNG-encoded, not written), resetting the process's peak memory before each
/// run.
///
/// # Errors
/// As [`build`].
pub fn time_builds(runs: usize) -> Result<Timing> {
    let jobs = jobs(&[], &[Lang::En], Path::new(""))?;
    let (mut walls, mut peak) = (Vec::with_capacity(runs), None::<u64>);
    for _ in 0..runs.max(1) {
        let reset = crate::metrics::reset_peak_memory();
        let start = std::time::Instant::now();
        std::hint::black_box(build(&jobs, &Options::default())?);
        walls.push(start.elapsed().as_secs_f64());
        let now = crate::metrics::peak_memory_kib().filter(|_| reset);
        peak = peak.max(now);
    }
    walls.sort_by(f64::total_cmp);
    Ok(Timing { wall: walls[walls.len() / 2], peak_mib: peak.map(|k| k as f64 / 1024.0) })
}
