//! The canvas: a drawing in logical units, recorded as a display list.
//!
//! Every drawing call takes logical coordinates (y down, like CSS px) and appends one
//! [`Item`] — a filled or stroked path, an arrow, a run of text, an image, the start or end
//! of a clip or of a named group — to the canvas's list. Nothing is rasterised while a
//! figure is drawn: the list is emitted afterwards by a backend, the same list for every
//! output — [`Canvas::to_pixmap`] (tiny-skia, device pixels = logical × `scale`),
//! [`Canvas::to_svg`] and [`Canvas::to_pdf`].
//!
//! The geometry checks read the same list: [`Canvas::drawn`] describes each item by its
//! logical bounds (text boxes with their strings, arrow tail/tip pairs, shape bounds, cut
//! to the clip in force), so that figure tests can check "no label is clipped or overlaps
//! another" without comparing images.

use std::sync::Arc;

use tiny_skia::{Path, PathBuilder, Pixmap, Point};

use super::display::{Image, Item};
use super::geom::Rect;
use super::style::Stroke;
use tiny_skia::Color;

/// One recorded drawing operation as the geometry checks see it, in logical units.
#[derive(Clone, Debug, PartialEq)]
pub enum Drawn {
    /// A text label: its layout box (advance width × ascent + descent, widened to the ink)
    /// and the markup string it was drawn from.
    Text {
        /// Logical bounding box (axis-aligned, also for rotated text).
        bounds: Rect,
        /// The markup as passed to [`Canvas::text`].
        text: String,
    },
    /// An arrow whose head point lies exactly at `tip`.
    Arrow {
        /// Start of the shaft.
        tail: Point,
        /// The point of the head.
        tip: Point,
        /// Bounds of shaft and head.
        bounds: Rect,
    },
    /// Any other filled or stroked path (bounds include half the stroke width).
    Shape {
        /// Logical bounds.
        bounds: Rect,
    },
    /// An image placed with [`Canvas::draw_image`].
    Image {
        /// The logical rectangle it fills.
        bounds: Rect,
    },
}

impl Drawn {
    /// The logical bounding box of the record.
    #[must_use]
    pub fn bounds(&self) -> Rect {
        match self {
            Drawn::Text { bounds, .. }
            | Drawn::Arrow { bounds, .. }
            | Drawn::Shape { bounds }
            | Drawn::Image { bounds } => *bounds,
        }
    }
}

/// A text record borrowed from the canvas's list.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextBox<'a> {
    /// Logical bounding box.
    pub bounds: Rect,
    /// The markup string.
    pub text: &'a str,
}

/// A drawing of `width × height` logical units, to be emitted at `scale` device pixels
/// per unit: its background and display list.
#[derive(Clone, Debug)]
pub struct Canvas {
    width: f32,
    height: f32,
    scale: f32,
    background: Color,
    items: Vec<Item>,
}

/// Largest device side a canvas may have (tiny-skia's pixmaps and masks take more, but
/// nothing here needs it).
const MAX_DEVICE_SIDE: f32 = 65_535.0;

impl Canvas {
    /// A canvas of `width × height` logical units at `scale` device pixels per unit,
    /// filled with `background`.
    ///
    /// Returns `None` when a size or the scale is not finite and positive, or when the
    /// device size is over 65 535 pixels a side.
    #[must_use]
    pub fn new(width: f32, height: f32, scale: f32, background: Color) -> Option<Canvas> {
        let ok = |v: f32| v.is_finite() && v > 0.0;
        if !(ok(width) && ok(height) && ok(scale)) {
            return None;
        }
        if (width * scale).ceil() > MAX_DEVICE_SIDE || (height * scale).ceil() > MAX_DEVICE_SIDE {
            return None;
        }
        Some(Canvas { width, height, scale, background, items: Vec::new() })
    }

    /// Logical width.
    #[must_use]
    pub fn width(&self) -> f32 {
        self.width
    }

    /// Logical height.
    #[must_use]
    pub fn height(&self) -> f32 {
        self.height
    }

    /// Device pixels per logical unit (of [`Canvas::to_pixmap`], and of the rendered
    /// panels a figure places on the canvas).
    #[must_use]
    pub fn scale(&self) -> f32 {
        self.scale
    }

    /// The colour the canvas is filled with before its items.
    #[must_use]
    pub fn background(&self) -> Color {
        self.background
    }

    /// The size of [`Canvas::to_pixmap`]: `ceil(width·scale) × ceil(height·scale)`.
    #[must_use]
    pub fn device_size(&self) -> (u32, u32) {
        ((self.width * self.scale).ceil() as u32, (self.height * self.scale).ceil() as u32)
    }

    /// The logical rectangle `(0, 0, width, height)`.
    #[must_use]
    pub fn bounds(&self) -> Rect {
        Rect::from_xywh(0.0, 0.0, self.width, self.height)
    }

    /// The display list, in drawing order.
    #[must_use]
    pub fn items(&self) -> &[Item] {
        &self.items
    }

    /// The drawing rasterised by tiny-skia (premultiplied; `save_png` demultiplies).
    /// `None` only when the pixmap cannot be allocated.
    #[must_use]
    pub fn to_pixmap(&self) -> Option<Pixmap> {
        super::raster::rasterise(self)
    }

    /// The drawing as an SVG document ([`super::to_svg`]); `title` becomes its `<title>`.
    ///
    /// # Errors
    /// As [`super::to_svg`].
    pub fn to_svg(&self, title: Option<&str>) -> crate::Result<String> {
        super::svg::to_svg(self, title)
    }

    /// The drawing as a one-page PDF ([`super::to_pdf`]); `title` goes into its metadata.
    ///
    /// # Errors
    /// As [`super::to_pdf`].
    pub fn to_pdf(&self, title: Option<&str>) -> crate::Result<Vec<u8>> {
        super::pdf::to_pdf(self, title)
    }

    /// Appends another canvas's items, drawn at the same place (its top-left corner at
    /// this one's), with its background under them where it differs from this one's.
    pub fn append(&mut self, other: Canvas) {
        if other.background != self.background {
            self.fill_rect(other.bounds(), other.background);
        }
        self.items.extend(other.items);
    }

    /// Every item the geometry checks see, described by its logical bounds cut to the clip
    /// in force, in drawing order. Items wholly clipped away or not finite are left out.
    #[must_use]
    pub fn drawn(&self) -> Vec<Drawn> {
        self.visible()
            .map(|(bounds, item)| match item {
                Item::Text(run) => Drawn::Text { bounds, text: run.markup.clone() },
                Item::Arrow { tail, tip, .. } => Drawn::Arrow { tail: *tail, tip: *tip, bounds },
                Item::Image { .. } => Drawn::Image { bounds },
                _ => Drawn::Shape { bounds },
            })
            .collect()
    }

    /// All text records, in drawing order.
    #[must_use]
    pub fn text_boxes(&self) -> Vec<TextBox<'_>> {
        self.visible()
            .filter_map(|(bounds, item)| match item {
                Item::Text(run) => Some(TextBox { bounds, text: &run.markup }),
                _ => None,
            })
            .collect()
    }

    /// Drawable items with their bounds cut to the clip in force (the clips' bounding
    /// boxes, intersected as they nest).
    fn visible(&self) -> impl Iterator<Item = (Rect, &Item)> {
        let mut clips: Vec<Option<Rect>> = Vec::new();
        self.items.iter().filter_map(move |item| {
            match item {
                Item::ClipBegin(path) => {
                    let b = Rect::from(path.bounds());
                    let cut = match clips.last() {
                        Some(outer) => outer.and_then(|o| o.intersection(&b)),
                        None => Some(b),
                    };
                    clips.push(cut);
                    return None;
                }
                Item::ClipEnd => {
                    clips.pop();
                    return None;
                }
                _ => {}
            }
            let b = item.bounds()?;
            if !b.is_finite() {
                return None;
            }
            match clips.last() {
                None => Some((b, item)),
                Some(clip) => clip.and_then(|c| b.intersection(&c)).map(|cut| (cut, item)),
            }
        })
    }

    /// Every pair of text boxes that share an area (touching boxes do not count).
    #[must_use]
    pub fn overlapping_text(&self) -> Vec<(TextBox<'_>, TextBox<'_>)> {
        let boxes = self.text_boxes();
        let mut pairs = Vec::new();
        for (i, a) in boxes.iter().enumerate() {
            for b in &boxes[i + 1..] {
                if a.bounds.intersects(&b.bounds) {
                    pairs.push((*a, *b));
                }
            }
        }
        pairs
    }

    /// Every label whose box, grown by 2 units, an arrow's shaft passes through (sampled
    /// every 0.25 units along the arrow), with that arrow's tail and tip.
    #[must_use]
    pub fn labels_on_arrows(&self) -> Vec<(TextBox<'_>, Point, Point)> {
        let arrows: Vec<(Point, Point)> = self
            .visible()
            .filter_map(|(_, item)| match item {
                Item::Arrow { tail, tip, .. } => Some((*tail, *tip)),
                _ => None,
            })
            .collect();
        let crosses = |a: Point, b: Point, r: &Rect| {
            let len = ((b.x - a.x).powi(2) + (b.y - a.y).powi(2)).sqrt();
            let n = (len / 0.25).ceil().max(1.0) as usize;
            (0..=n).any(|i| {
                let t = i as f32 / n as f32;
                r.contains(Point::from_xy(a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t))
            })
        };
        let mut hits = Vec::new();
        for t in self.text_boxes() {
            let grown = t.bounds.outset(2.0);
            for &(a, b) in &arrows {
                if crosses(a, b, &grown) {
                    hits.push((t, a, b));
                }
            }
        }
        hits
    }

    /// Every record that sticks out of the canvas by more than 0.01 logical units.
    #[must_use]
    pub fn out_of_bounds(&self) -> Vec<Drawn> {
        let canvas = self.bounds();
        self.drawn().into_iter().filter(|d| !canvas.contains_rect(&d.bounds(), 0.01)).collect()
    }

    /// The coordinate nearest `v` at which a horizontal or vertical line `width` wide
    /// covers whole device pixels (crisp grid lines); data should not be snapped.
    #[must_use]
    pub fn snap(&self, v: f32, width: f32) -> f32 {
        let s = self.scale;
        let device_width = (width * s).round().max(1.0);
        let dv = v * s;
        let snapped = if device_width % 2.0 == 1.0 { (dv - 0.5).round() + 0.5 } else { dv.round() };
        snapped / s
    }

    /// Fills a logical rectangle with a solid colour; empty or non-finite rectangles are skipped.
    pub fn fill_rect(&mut self, rect: Rect, color: Color) {
        if let Some(r) = rect.to_skia() {
            self.fill_path(&PathBuilder::from_rect(r), color);
        }
    }

    /// Strokes the outline of a logical rectangle.
    pub fn stroke_rect(&mut self, rect: Rect, stroke: &Stroke) {
        if let Some(r) = rect.to_skia() {
            self.stroke_path(&PathBuilder::from_rect(r), stroke);
        }
    }

    /// Fills a path given in logical units (non-zero winding, antialiased).
    pub fn fill_path(&mut self, path: &Path, color: Color) {
        self.items.push(Item::Fill { path: path.clone(), color });
    }

    /// Strokes a path given in logical units; the stroke width is logical too.
    ///
    /// Strokes of non-positive or non-finite width are skipped.
    pub fn stroke_path(&mut self, path: &Path, stroke: &Stroke) {
        if stroke.is_drawable() {
            self.items.push(Item::Stroke { path: path.clone(), stroke: *stroke });
        }
    }

    /// Appends an item (the drawing modules build arrows and text runs).
    pub(crate) fn push(&mut self, item: Item) {
        self.items.push(item);
    }

    /// Places an image into the logical rectangle `rect`.
    ///
    /// The raster backend copies the pixels exactly when the image has the rectangle's
    /// device size and the rectangle starts on a device pixel, and resamples it with a
    /// bicubic filter otherwise; the vector backends embed it losslessly. Empty or
    /// non-finite rectangles are skipped.
    pub fn draw_image(&mut self, image: &Pixmap, rect: Rect) {
        if rect.is_empty() {
            return;
        }
        self.draw_shared_image(Arc::new(Image::new(image.clone())), rect);
    }

    /// [`Canvas::draw_image`] of an image other drawings may place too (its PNG is encoded
    /// once for all of them).
    pub fn draw_shared_image(&mut self, image: Arc<Image>, rect: Rect) {
        if rect.is_empty() {
            return;
        }
        self.items.push(Item::Image { image, rect });
    }

    /// Runs `f` with drawing clipped to the logical rectangle `rect` (intersected with
    /// any clip already active).
    pub fn with_clip_rect<R>(&mut self, rect: Rect, f: impl FnOnce(&mut Canvas) -> R) -> R {
        match rect.to_skia() {
            Some(r) => self.with_clip_path(&PathBuilder::from_rect(r), f),
            None => self.with_clip_path(&empty_path(), f),
        }
    }

    /// Runs `f` with drawing clipped to the inside of a logical path (antialiased).
    pub fn with_clip_path<R>(&mut self, path: &Path, f: impl FnOnce(&mut Canvas) -> R) -> R {
        self.items.push(Item::ClipBegin(path.clone()));
        let out = f(self);
        self.items.push(Item::ClipEnd);
        out
    }

    /// Runs `f` with what it draws marked as one part of the figure called `id` (`plot`,
    /// `legend`, `panel`, …): an SVG `<g id>` that a user can restyle. The raster and PDF
    /// backends draw the same with or without it.
    pub fn group<R>(&mut self, id: &'static str, f: impl FnOnce(&mut Canvas) -> R) -> R {
        self.items.push(Item::GroupBegin(id));
        let out = f(self);
        self.items.push(Item::GroupEnd);
        out
    }
}

/// A path that covers nothing (a degenerate 1e-3 square far outside any canvas).
fn empty_path() -> Path {
    let r = tiny_skia::Rect::from_xywh(-1e6, -1e6, 1e-3, 1e-3).expect("constant rect is valid");
    PathBuilder::from_rect(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn device_size_is_ceiled_and_scaled() {
        let c = Canvas::new(100.5, 40.0, 2.0, Color::WHITE).unwrap();
        assert_eq!((c.to_pixmap().unwrap().width(), c.to_pixmap().unwrap().height()), (201, 80));
        assert_eq!((c.width(), c.height(), c.scale()), (100.5, 40.0, 2.0));
        assert!(Canvas::new(0.0, 10.0, 1.0, Color::WHITE).is_none());
        assert!(Canvas::new(10.0, 10.0, f32::NAN, Color::WHITE).is_none());
    }

    #[test]
    fn image_of_device_size_is_copied_exactly() {
        let mut img = Pixmap::new(20, 10).unwrap();
        img.fill(Color::from_rgba8(10, 200, 30, 255));
        let mut c = Canvas::new(30.0, 20.0, 2.0, Color::WHITE).unwrap();
        c.draw_image(&img, Rect::from_xywh(2.0, 3.0, 10.0, 5.0));
        let px = |x, y| c.to_pixmap().unwrap().pixel(x, y).unwrap();
        assert_eq!(px(4, 6).green(), 200);
        assert_eq!(px(23, 15).green(), 200);
        assert_eq!(px(24, 15).green(), 255, "right of the image is background");
        assert_eq!(px(3, 6).red(), 255, "left of the image is background");
        assert_eq!(c.drawn().len(), 1);
    }

    #[test]
    fn image_of_another_size_is_resampled_into_the_rect() {
        let mut img = Pixmap::new(10, 5).unwrap();
        img.fill(Color::from_rgba8(10, 200, 30, 255));
        let mut c = Canvas::new(40.0, 20.0, 1.0, Color::WHITE).unwrap();
        c.draw_image(&img, Rect::from_xywh(5.5, 2.0, 20.0, 10.0));
        let px = |x, y| c.to_pixmap().unwrap().pixel(x, y).unwrap();
        assert_eq!(px(15, 7).green(), 200);
        assert_eq!(px(27, 7).red(), 255, "nothing right of the rect");
        assert_eq!(px(15, 14).red(), 255, "nothing below the rect");
    }

    #[test]
    fn clip_cuts_pixels_and_recorded_bounds() {
        let mut c = Canvas::new(20.0, 20.0, 1.0, Color::WHITE).unwrap();
        c.with_clip_rect(Rect::from_xywh(0.0, 0.0, 10.0, 20.0), |c| {
            c.fill_rect(Rect::from_xywh(5.0, 5.0, 10.0, 10.0), Color::BLACK);
        });
        assert_eq!(c.to_pixmap().unwrap().pixel(7, 7).unwrap().red(), 0);
        assert_eq!(c.to_pixmap().unwrap().pixel(12, 7).unwrap().red(), 255);
        assert_eq!(c.drawn()[0].bounds(), Rect::from_ltrb(5.0, 5.0, 10.0, 15.0));
        // The clip is gone afterwards.
        c.fill_rect(Rect::from_xywh(12.0, 12.0, 2.0, 2.0), Color::BLACK);
        assert_eq!(c.to_pixmap().unwrap().pixel(13, 13).unwrap().red(), 0);
    }

    #[test]
    fn out_of_bounds_reports_what_sticks_out() {
        let mut c = Canvas::new(20.0, 20.0, 1.0, Color::WHITE).unwrap();
        c.fill_rect(Rect::from_xywh(1.0, 1.0, 5.0, 5.0), Color::BLACK);
        assert!(c.out_of_bounds().is_empty());
        c.fill_rect(Rect::from_xywh(15.0, 1.0, 10.0, 5.0), Color::BLACK);
        assert_eq!(c.out_of_bounds().len(), 1);
        c.fill_rect(Rect::from_xywh(f32::NAN, 1.0, 10.0, 5.0), Color::BLACK);
        assert_eq!(c.drawn().len(), 2);
    }
}
