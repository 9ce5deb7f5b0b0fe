//! The PDF backend: a canvas's display list through krilla, one page per canvas.
//!
//! A logical unit is a CSS pixel, 0.75 pt, so a figure 900 units wide is a page 9.4 inches
//! wide. Paths, strokes and clips are PDF paths; text is real text in the embedded DejaVu
//! faces (subset, with a ToUnicode map), placed glyph by glyph where our own layout put it,
//! so it can be selected, searched and copied as Unicode (Latin, Greek, Cyrillic, math
//! italics); rendered panels are lossless (Flate) images marked for interpolation. No date
//! is written and krilla derives the document id from the content, so the bytes depend on
//! the drawing alone.

use krilla::color::rgb;
use krilla::destination::XyzDestination;
use krilla::geom::{
    Path as KPath, PathBuilder as KPathBuilder, Point as KPoint, Size, Transform as KTransform,
};
use krilla::image::Image;
use krilla::metadata::Metadata;
use krilla::num::NormalizedF32;
use krilla::outline::{Outline, OutlineNode};
use krilla::page::PageSettings;
use krilla::paint::{Fill, FillRule, LineCap, LineJoin, Stroke as KStroke, StrokeDash};
use krilla::surface::Surface;
use krilla::text::{Font, GlyphId, KrillaGlyph};
use krilla::{Document, SerializeSettings};
use tiny_skia::{Color, Path, PathSegment, Transform};

use super::canvas::Canvas;
use super::display::{Item, PlacedGlyph, TextRun};
use super::font::{Face, font};
use super::geom::Rect;
use super::style::Stroke;
use crate::error::{Error, Result};

/// Points per logical unit (a CSS pixel is 1/96 inch, a point 1/72).
pub const POINTS_PER_UNIT: f32 = 0.75;

/// The canvas as a one-page PDF; `title` (plain text) goes into its metadata.
///
/// # Errors
/// [`Error::Image`] if krilla cannot write the document or embed a panel.
pub fn to_pdf(canvas: &Canvas, title: Option<&str>) -> Result<Vec<u8>> {
    let mut doc = PdfDocument::new(title);
    doc.page(canvas, None)?;
    doc.finish()
}

/// A PDF of several pages, each a canvas, with an outline entry (bookmark) per page that
/// has a heading.
pub struct PdfDocument {
    doc: Document,
    outline: Outline,
    pages: usize,
    fonts: Vec<(Face, Font)>,
}

impl PdfDocument {
    /// An empty document; `title` (plain text) goes into its metadata.
    #[must_use]
    pub fn new(title: Option<&str>) -> PdfDocument {
        let mut doc = Document::new_with(SerializeSettings::default());
        let version = concat!("phongfig ", env!("CARGO_PKG_VERSION"));
        let mut meta = Metadata::new().creator(version.to_owned()).producer(version.to_owned());
        if let Some(t) = title {
            meta = meta.title(t.to_owned());
        }
        doc.set_metadata(meta);
        PdfDocument { doc, outline: Outline::new(), pages: 0, fonts: Vec::new() }
    }

    /// Adds the canvas as the next page, and `heading` (plain text) to the outline.
    ///
    /// # Errors
    /// [`Error::Image`] if a rendered panel cannot be embedded.
    pub fn page(&mut self, canvas: &Canvas, heading: Option<&str>) -> Result<()> {
        let size = Size::from_wh(canvas.width() * POINTS_PER_UNIT, canvas.height() * POINTS_PER_UNIT)
            .ok_or_else(|| pdf_error(format!("a page of {}×{} units", canvas.width(), canvas.height())))?;
        let mut fonts = std::mem::take(&mut self.fonts);
        let mut page = self.doc.start_page_with(PageSettings::new(size));
        let mut surface = page.surface();
        surface.push_transform(&KTransform::from_scale(POINTS_PER_UNIT, POINTS_PER_UNIT));
        let mut painter = Painter { surface: &mut surface, fonts: &mut fonts, clips: Vec::new() };
        if canvas.background().alpha() > 0.0 {
            painter.fill_path(&background(canvas), canvas.background());
        }
        let drawn = canvas.items().iter().try_for_each(|item| painter.item(item));
        painter.close_clips();
        surface.pop();
        surface.finish();
        page.finish();
        self.fonts = fonts;
        drawn?;
        if let Some(h) = heading {
            let to = XyzDestination::new(self.pages, KPoint::from_xy(0.0, 0.0));
            self.outline.push_child(OutlineNode::new(h.to_owned(), to));
        }
        self.pages += 1;
        Ok(())
    }

    /// The document's bytes.
    ///
    /// # Errors
    /// [`Error::Image`] if krilla refuses the document (it does not for what this module
    /// writes).
    pub fn finish(mut self) -> Result<Vec<u8>> {
        self.doc.set_outline(self.outline);
        self.doc.finish().map_err(|e| pdf_error(format!("{e:?}")))
    }
}

fn pdf_error(message: String) -> Error {
    Error::Image { path: "<pdf>".into(), message }
}

fn background(canvas: &Canvas) -> Path {
    let r = tiny_skia::Rect::from_xywh(0.0, 0.0, canvas.width(), canvas.height());
    tiny_skia::PathBuilder::from_rect(r.expect("a canvas has a positive, finite size"))
}

struct Painter<'s, 'p> {
    surface: &'s mut Surface<'p>,
    fonts: &'s mut Vec<(Face, Font)>,
    /// For each clip begun, whether it was pushed (a path krilla cannot take is skipped).
    clips: Vec<bool>,
}

impl Painter<'_, '_> {
    fn item(&mut self, item: &Item) -> Result<()> {
        match item {
            Item::Fill { path, color } => self.fill_path(path, *color),
            Item::Stroke { path, stroke } => self.stroke_path(path, stroke),
            Item::Arrow { shaft, head, stroke, .. } => {
                if let Some(shaft) = shaft {
                    self.stroke_path(shaft, stroke);
                }
                if let Some(head) = head {
                    self.fill_path(head, stroke.color);
                }
            }
            Item::Text(run) => self.text(run),
            Item::Image { image, rect } => self.image(image.png()?, *rect)?,
            Item::ClipBegin(path) => {
                let k = convert(path);
                if let Some(k) = &k {
                    self.surface.push_clip_path(k, &FillRule::NonZero);
                }
                self.clips.push(k.is_some());
            }
            Item::ClipEnd => {
                if self.clips.pop() == Some(true) {
                    self.surface.pop();
                }
            }
            Item::GroupBegin(_) | Item::GroupEnd => {}
        }
        Ok(())
    }

    fn close_clips(&mut self) {
        while let Some(pushed) = self.clips.pop() {
            if pushed {
                self.surface.pop();
            }
        }
    }

    fn fill_path(&mut self, path: &Path, color: Color) {
        let Some(k) = convert(path) else { return };
        self.surface.set_stroke(None);
        self.surface.set_fill(Some(fill(color)));
        self.surface.draw_path(&k);
    }

    fn stroke_path(&mut self, path: &Path, s: &Stroke) {
        let Some(k) = convert(path).filter(|_| s.is_drawable()) else { return };
        let (paint, opacity) = paint(s.color);
        self.surface.set_fill(None);
        self.surface.set_stroke(Some(KStroke {
            paint: paint.into(),
            width: s.width,
            miter_limit: 4.0,
            line_cap: LineCap::Butt,
            line_join: LineJoin::Round,
            opacity,
            dash: s.dash_lengths().map(|d| StrokeDash { array: d.to_vec(), offset: 0.0 }),
        }));
        self.surface.draw_path(&k);
        self.surface.set_stroke(None);
    }

    /// The run's glyphs, a call per stretch of one face and size, as text in the page.
    fn text(&mut self, run: &TextRun) {
        self.surface.push_transform(&transform(run.transform));
        self.surface.set_stroke(None);
        self.surface.set_fill(Some(fill(run.color)));
        for stretch in run.glyphs.chunk_by(|a, b| a.face == b.face && a.size == b.size) {
            let face = stretch[0].face;
            let Some(font) = self.font(face) else { continue };
            let (text, glyphs) = krilla_glyphs(stretch);
            let (x0, y0) = (stretch[0].x, stretch[0].y);
            self.surface.draw_glyphs(KPoint::from_xy(x0, y0), &glyphs, font, &text, stretch[0].size, false);
        }
        self.surface.pop();
    }

    fn font(&mut self, face: Face) -> Option<Font> {
        if let Some((_, f)) = self.fonts.iter().find(|(f, _)| *f == face) {
            return Some(f.clone());
        }
        let f = Font::new(face.data().into(), 0)?;
        self.fonts.push((face, f.clone()));
        Some(f)
    }

    fn image(&mut self, png: &[u8], rect: Rect) -> Result<()> {
        let img = Image::from_png(png.to_vec().into(), true).map_err(pdf_error)?;
        let Some(size) = Size::from_wh(rect.width(), rect.height()) else { return Ok(()) };
        self.surface.push_transform(&KTransform::from_translate(rect.left, rect.top));
        self.surface.draw_image(img, size);
        self.surface.pop();
        Ok(())
    }
}

/// The stretch's characters and its glyphs placed as our layout placed them: krilla
/// advances in em from the first glyph, so each glyph's advance is the distance to the
/// next one (the last keeps its own), and its rise a y offset.
fn krilla_glyphs(stretch: &[PlacedGlyph]) -> (String, Vec<KrillaGlyph>) {
    let (size, y0) = (stretch[0].size, stretch[0].y);
    let mut text = String::new();
    let glyphs = stretch
        .iter()
        .enumerate()
        .map(|(i, g)| {
            let start = text.len();
            text.push(g.ch);
            let x_advance = match stretch.get(i + 1) {
                Some(next) => (next.x - g.x) / size,
                None => font(g.face).advance(ttf_parser::GlyphId(g.id)),
            };
            KrillaGlyph {
                glyph_id: GlyphId::new(u32::from(g.id)),
                text_range: start..text.len(),
                x_advance,
                x_offset: 0.0,
                y_offset: (y0 - g.y) / size,
                y_advance: 0.0,
                location: None,
            }
        })
        .collect();
    (text, glyphs)
}

fn paint(c: Color) -> (rgb::Color, NormalizedF32) {
    let u = c.to_color_u8();
    (
        rgb::Color::new(u.red(), u.green(), u.blue()),
        NormalizedF32::new(c.alpha()).unwrap_or(NormalizedF32::ONE),
    )
}

fn fill(c: Color) -> Fill {
    let (paint, opacity) = paint(c);
    Fill { paint: paint.into(), opacity, rule: FillRule::NonZero }
}

fn transform(t: Transform) -> KTransform {
    KTransform::from_row(t.sx, t.ky, t.kx, t.sy, t.tx, t.ty)
}

/// tiny-skia's path as krilla's (the same type inside, but krilla does not expose it).
fn convert(path: &Path) -> Option<KPath> {
    let mut pb = KPathBuilder::new();
    for seg in path.segments() {
        match seg {
            PathSegment::MoveTo(a) => pb.move_to(a.x, a.y),
            PathSegment::LineTo(a) => pb.line_to(a.x, a.y),
            PathSegment::QuadTo(a, b) => pb.quad_to(a.x, a.y, b.x, b.y),
            PathSegment::CubicTo(a, b, c) => pb.cubic_to(a.x, a.y, b.x, b.y, c.x, c.y),
            PathSegment::Close => pb.close(),
        }
    }
    pb.finish()
}
