//! The display list: what a [`Canvas`](super::Canvas) records, in logical units, for the
//! backends to emit (tiny-skia raster, SVG, PDF) and the geometry checks to read.

use std::sync::Arc;

use tiny_skia::{Color, Path, Pixmap, Point, Transform};

use super::font::Face;
use super::geom::Rect;
use super::style::Stroke;

/// One drawing operation.
#[derive(Clone, Debug)]
pub enum Item {
    /// A path filled with a solid colour (non-zero winding, antialiased).
    Fill {
        /// The path, logical units.
        path: Path,
        /// Straight-alpha colour.
        color: Color,
    },
    /// A stroked path.
    Stroke {
        /// The path, logical units.
        path: Path,
        /// Width, colour, dashes.
        stroke: Stroke,
    },
    /// An arrow: its shaft stroked (if it has one that can be drawn) and its head filled
    /// in the stroke's colour; the head's point is exactly at `tip`.
    Arrow {
        /// The shaft, from `tail` to inside the head.
        shaft: Option<Path>,
        /// The triangular head.
        head: Option<Path>,
        /// The shaft's stroke; its colour fills the head.
        stroke: Stroke,
        /// Start of the shaft.
        tail: Point,
        /// The point of the head.
        tip: Point,
        /// Bounds of what is drawn.
        bounds: Rect,
    },
    /// A label.
    Text(TextRun),
    /// A raster image (a rendered panel) stretched over `rect`.
    Image {
        /// The pixels, and their PNG once a vector backend has needed it.
        image: Arc<Image>,
        /// The logical rectangle it fills.
        rect: Rect,
    },
    /// Drawing is clipped to the inside of this path until the matching [`Item::ClipEnd`]
    /// (nested clips intersect).
    ClipBegin(Path),
    /// The end of the innermost clip.
    ClipEnd,
    /// The items until the matching [`Item::GroupEnd`] are one part of the figure.
    GroupBegin(&'static str),
    /// The end of the innermost group.
    GroupEnd,
}

impl Item {
    /// The logical bounds of what the item draws; `None` for clips and groups.
    #[must_use]
    pub fn bounds(&self) -> Option<Rect> {
        match self {
            Item::Fill { path, .. } => Some(path.bounds().into()),
            Item::Stroke { path, stroke } => Some(Rect::from(path.bounds()).outset(stroke.width / 2.0)),
            Item::Arrow { bounds, .. } => Some(*bounds),
            Item::Text(run) => Some(run.bounds),
            Item::Image { rect, .. } => Some(*rect),
            Item::ClipBegin(_) | Item::ClipEnd | Item::GroupBegin(_) | Item::GroupEnd => None,
        }
    }
}

/// A raster image of a drawing: its pixels, and their PNG encoding made once for every
/// SVG and PDF that embeds it (a figure's languages share their panels).
#[derive(Debug)]
pub struct Image {
    /// The pixels (premultiplied).
    pub pixmap: Pixmap,
    png: std::sync::OnceLock<Vec<u8>>,
}

impl Image {
    /// An image of these pixels.
    #[must_use]
    pub fn new(pixmap: Pixmap) -> Image {
        Image { pixmap, png: std::sync::OnceLock::new() }
    }

    /// The pixels as PNG, encoded on first use.
    ///
    /// # Errors
    /// As [`crate::output::encode_png`].
    pub fn png(&self) -> crate::Result<&[u8]> {
        if let Some(p) = self.png.get() {
            return Ok(p);
        }
        let bytes = crate::output::encode_png(&self.pixmap)?;
        Ok(self.png.get_or_init(|| bytes))
    }
}

/// A laid-out label: its glyphs, their outlines, and where it sits.
#[derive(Clone, Debug)]
pub struct TextRun {
    /// The markup the label was drawn from.
    pub markup: String,
    /// Its layout box on the canvas (axis-aligned, also for turned text).
    pub bounds: Rect,
    /// The glyphs' outlines in label space (`None` when every glyph is blank).
    pub outlines: Option<Path>,
    /// Label space → canvas: a translation to the anchor point and a turn about it.
    pub transform: Transform,
    /// Fill colour (straight alpha).
    pub color: Color,
    /// The glyphs, in label space, each with the character it stands for.
    pub glyphs: Vec<PlacedGlyph>,
}

/// One glyph of a [`TextRun`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlacedGlyph {
    /// The embedded face it comes from.
    pub(crate) face: Face,
    /// Its id in that face.
    pub id: u16,
    /// Its origin on the baseline, label space.
    pub x: f32,
    /// Its baseline, label space (y down).
    pub y: f32,
    /// Its em size, logical units.
    pub size: f32,
    /// The character it stands for (what copying it from a PDF gives).
    pub ch: char,
}
