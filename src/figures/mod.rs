//! The lecture's figures, one module each, and the registry that lists them.
//!
//! A figure's module says what the figure shows: which scene is rendered (through the same
//! [`mod@crate::render`] path as `phongfig render`), which vectors and curves are drawn, and its
//! labels in English and Russian. [`common`] holds the shared palette, text styles and
//! helpers that put rendered panels onto a [`Canvas`].

pub mod common;
pub mod custom;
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
mod make;

use crate::draw::{Canvas, Pixmap};
use crate::error::{Error, Result};

pub use make::{Format, Job, Timing, build, encode_canvas, jobs, sheet, time_builds};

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
    /// A transparent page instead of white paper (for slides; the rendered panels keep
    /// their own backgrounds).
    pub transparent: bool,
}

impl Default for Options {
    /// English, scale 1, no caption, white paper.
    fn default() -> Self {
        Options { lang: Lang::En, scale: 1.0, caption: false, transparent: false }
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

/// The figure `name` names: its id (`fig04-angular-falloff`), a prefix of one id only
/// (`fig04`, `fig04-ang`), or its number (`4`, `04`).
///
/// # Errors
/// [`Error::UnknownFigure`] for a name that names no figure, or more than one.
pub fn find(name: &str) -> Result<&'static Figure> {
    if let Some(f) = REGISTRY.iter().find(|f| f.id == name) {
        return Ok(f);
    }
    if let Ok(n) = name.parse::<u32>() {
        return REGISTRY.iter().find(|f| f.number == n).ok_or_else(|| Error::UnknownFigure(name.to_owned()));
    }
    let mut matching = REGISTRY.iter().filter(|f| !name.is_empty() && f.id.starts_with(name));
    match (matching.next(), matching.next()) {
        (Some(f), None) => Ok(f),
        _ => Err(Error::UnknownFigure(name.to_owned())),
    }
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
