//! The canvas: a pixmap addressed in logical units, plus a log of what was drawn.
//!
//! Every drawing call takes logical coordinates (y down, like CSS px) and the canvas
//! applies one `Transform::from_scale(scale, scale)` when it rasterises, so a figure laid
//! out once renders at any resolution. Besides pixels, each call appends a [`Drawn`]
//! record (text boxes with their strings, arrow tail/tip pairs, shape bounds) so that
//! figure tests can check geometry — "no label is clipped or overlaps another" — without
//! comparing images.
//!
//! A clip ([`Canvas::with_clip_rect`], [`Canvas::with_clip_path`]) is a device-space
//! antialiased mask; while it is active, recorded bounds are intersected with it.

use tiny_skia::{
    Color, FillRule, FilterQuality, Mask, Paint, Path, PathBuilder, Pixmap, PixmapPaint, Point, Transform,
};

use super::geom::Rect;
use super::style::Stroke;

/// One recorded drawing operation, in logical units.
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

/// A text record borrowed from the canvas log.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextBox<'a> {
    /// Logical bounding box.
    pub bounds: Rect,
    /// The markup string.
    pub text: &'a str,
}

struct Clip {
    mask: Mask,
    bounds: Rect,
}

/// A pixmap of `ceil(width·scale) × ceil(height·scale)` device pixels addressed in
/// logical units, with a log of everything drawn on it.
pub struct Canvas {
    pixmap: Pixmap,
    width: f32,
    height: f32,
    scale: f32,
    log: Vec<Drawn>,
    clip: Option<Clip>,
}

impl Canvas {
    /// A canvas of `width × height` logical units at `scale` device pixels per unit,
    /// filled with `background`.
    ///
    /// Returns `None` when a size or the scale is not finite and positive, or when the
    /// device size is too large for a pixmap (tiny-skia's limit).
    #[must_use]
    pub fn new(width: f32, height: f32, scale: f32, background: Color) -> Option<Canvas> {
        let ok = |v: f32| v.is_finite() && v > 0.0;
        if !(ok(width) && ok(height) && ok(scale)) {
            return None;
        }
        let (pw, ph) = ((width * scale).ceil(), (height * scale).ceil());
        if pw > 65_535.0 || ph > 65_535.0 {
            return None;
        }
        let mut pixmap = Pixmap::new(pw as u32, ph as u32)?;
        pixmap.fill(background);
        Some(Canvas { pixmap, width, height, scale, log: Vec::new(), clip: None })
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

    /// Device pixels per logical unit.
    #[must_use]
    pub fn scale(&self) -> f32 {
        self.scale
    }

    /// The logical rectangle `(0, 0, width, height)`.
    #[must_use]
    pub fn bounds(&self) -> Rect {
        Rect::from_xywh(0.0, 0.0, self.width, self.height)
    }

    /// The pixels drawn so far (premultiplied).
    #[must_use]
    pub fn pixmap(&self) -> &Pixmap {
        &self.pixmap
    }

    /// Consumes the canvas and returns its pixels (premultiplied; `save_png` demultiplies).
    #[must_use]
    pub fn into_pixmap(self) -> Pixmap {
        self.pixmap
    }

    /// Everything drawn so far, in drawing order.
    #[must_use]
    pub fn drawn(&self) -> &[Drawn] {
        &self.log
    }

    /// All text records, in drawing order.
    #[must_use]
    pub fn text_boxes(&self) -> Vec<TextBox<'_>> {
        self.log
            .iter()
            .filter_map(|d| match d {
                Drawn::Text { bounds, text } => Some(TextBox { bounds: *bounds, text }),
                _ => None,
            })
            .collect()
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
            .drawn()
            .iter()
            .filter_map(|d| match d {
                Drawn::Arrow { tail, tip, .. } => Some((*tail, *tip)),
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
    pub fn out_of_bounds(&self) -> Vec<&Drawn> {
        let canvas = self.bounds();
        self.log.iter().filter(|d| !canvas.contains_rect(&d.bounds(), 0.01)).collect()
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
        self.paint_fill(path, color, Transform::identity());
        self.record(Drawn::Shape { bounds: path.bounds().into() });
    }

    /// Strokes a path given in logical units; the stroke width is logical too.
    ///
    /// Strokes of non-positive or non-finite width are skipped.
    pub fn stroke_path(&mut self, path: &Path, stroke: &Stroke) {
        if self.paint_stroke(path, stroke) {
            let bounds = Rect::from(path.bounds()).outset(stroke.width / 2.0);
            self.record(Drawn::Shape { bounds });
        }
    }

    /// Fills a path after a logical-space `transform`, without recording it.
    pub(crate) fn paint_fill(&mut self, path: &Path, color: Color, transform: Transform) {
        let ts = transform.post_scale(self.scale, self.scale);
        let mask = self.clip.as_ref().map(|c| &c.mask);
        self.pixmap.fill_path(path, &solid(color), FillRule::Winding, ts, mask);
    }

    /// Strokes a path without recording it; false when the stroke is invalid.
    pub(crate) fn paint_stroke(&mut self, path: &Path, stroke: &Stroke) -> bool {
        let Some(sk) = stroke.to_skia() else { return false };
        let ts = Transform::from_scale(self.scale, self.scale);
        let mask = self.clip.as_ref().map(|c| &c.mask);
        self.pixmap.stroke_path(path, &solid(stroke.color), &sk, ts, mask);
        true
    }

    /// Places an image into the logical rectangle `rect`.
    ///
    /// When the image already has the rectangle's device size and the rectangle starts
    /// on a device pixel, the pixels are copied exactly; otherwise the image is resampled
    /// with a bicubic filter. Empty or non-finite rectangles are skipped.
    pub fn draw_image(&mut self, image: &Pixmap, rect: Rect) {
        if rect.is_empty() {
            return;
        }
        let s = self.scale;
        let (x, y) = (rect.left * s, rect.top * s);
        let (w, h) = (rect.width() * s, rect.height() * s);
        let whole = |v: f32| (v - v.round()).abs() < 1e-3;
        let exact = whole(x)
            && whole(y)
            && (w - image.width() as f32).abs() < 1e-3
            && (h - image.height() as f32).abs() < 1e-3;
        let mask = self.clip.as_ref().map(|c| &c.mask);
        if exact {
            let paint = PixmapPaint::default();
            let (xi, yi) = (x.round() as i32, y.round() as i32);
            self.pixmap.draw_pixmap(xi, yi, image.as_ref(), &paint, Transform::identity(), mask);
        } else {
            let paint = PixmapPaint { quality: FilterQuality::Bicubic, ..PixmapPaint::default() };
            let ts = Transform::from_row(w / image.width() as f32, 0.0, 0.0, h / image.height() as f32, x, y);
            self.pixmap.draw_pixmap(0, 0, image.as_ref(), &paint, ts, mask);
        }
        self.record(Drawn::Image { bounds: rect });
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
        let ts = Transform::from_scale(self.scale, self.scale);
        let (pw, ph) = (self.pixmap.width(), self.pixmap.height());
        let bounds: Rect = path.bounds().into();
        let new = match &self.clip {
            Some(old) => {
                let mut mask = old.mask.clone();
                mask.intersect_path(path, FillRule::Winding, true, ts);
                let b = old.bounds.intersection(&bounds).unwrap_or_default();
                Clip { mask, bounds: b }
            }
            None => {
                // A mask of the pixmap's own (valid, non-zero) size cannot fail to allocate.
                let Some(mut mask) = Mask::new(pw, ph) else { return f(self) };
                mask.fill_path(path, FillRule::Winding, true, ts);
                Clip { mask, bounds }
            }
        };
        let saved = self.clip.replace(new);
        let out = f(self);
        self.clip = saved;
        out
    }

    /// Appends a record, cutting its bounds to the active clip; records that are
    /// entirely clipped away or not finite are dropped.
    pub(crate) fn record(&mut self, d: Drawn) {
        let b = d.bounds();
        if !b.is_finite() {
            return;
        }
        let d = match &self.clip {
            None => d,
            Some(c) => {
                let Some(cut) = b.intersection(&c.bounds) else { return };
                match d {
                    Drawn::Text { text, .. } => Drawn::Text { bounds: cut, text },
                    Drawn::Arrow { tail, tip, .. } => Drawn::Arrow { tail, tip, bounds: cut },
                    Drawn::Shape { .. } => Drawn::Shape { bounds: cut },
                    Drawn::Image { .. } => Drawn::Image { bounds: cut },
                }
            }
        };
        self.log.push(d);
    }
}

/// A solid, antialiased paint.
pub(crate) fn solid(color: Color) -> Paint<'static> {
    let mut paint = Paint::default();
    paint.set_color(color);
    paint.anti_alias = true;
    paint
}

/// A path that covers nothing (a degenerate 1e-6 square far outside any canvas).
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
        assert_eq!((c.pixmap().width(), c.pixmap().height()), (201, 80));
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
        let px = |x, y| c.pixmap().pixel(x, y).unwrap();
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
        let px = |x, y| c.pixmap().pixel(x, y).unwrap();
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
        assert_eq!(c.pixmap().pixel(7, 7).unwrap().red(), 0);
        assert_eq!(c.pixmap().pixel(12, 7).unwrap().red(), 255);
        assert_eq!(c.drawn()[0].bounds(), Rect::from_ltrb(5.0, 5.0, 10.0, 15.0));
        // The clip is gone afterwards.
        c.fill_rect(Rect::from_xywh(12.0, 12.0, 2.0, 2.0), Color::BLACK);
        assert_eq!(c.pixmap().pixel(13, 13).unwrap().red(), 0);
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
