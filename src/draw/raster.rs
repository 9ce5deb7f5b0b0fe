//! The raster backend: a canvas's display list through tiny-skia, at `scale` device pixels
//! per logical unit. Every item is painted exactly as the canvas painted it when it drew
//! at once (the same paths, transforms and masks in the same order), so the PNGs are the
//! bytes they were before the display list existed.

use tiny_skia::{FillRule, FilterQuality, Mask, Paint, Path, Pixmap, PixmapPaint, Transform};

use super::canvas::Canvas;
use super::display::{Item, TextRun};
use super::geom::Rect;
use super::style::Stroke;
use tiny_skia::Color;

/// Rasterises the canvas; `None` when the pixmap (or a clip mask) cannot be allocated.
pub(crate) fn rasterise(canvas: &Canvas) -> Option<Pixmap> {
    let (w, h) = canvas.device_size();
    let mut r = Raster { pixmap: Pixmap::new(w, h)?, scale: canvas.scale(), clips: Vec::new() };
    r.pixmap.fill(canvas.background());
    for item in canvas.items() {
        r.item(item)?;
    }
    Some(r.pixmap)
}

struct Raster {
    pixmap: Pixmap,
    scale: f32,
    /// The clip masks in force, innermost last; `None` where a mask could not be made
    /// (drawing is then unclipped, as it always was).
    clips: Vec<Option<Mask>>,
}

impl Raster {
    fn mask(&self) -> Option<&Mask> {
        self.clips.last().and_then(Option::as_ref)
    }

    fn item(&mut self, item: &Item) -> Option<()> {
        let s = self.scale;
        match item {
            Item::Fill { path, color } => self.fill(path, *color, Transform::identity()),
            Item::Stroke { path, stroke } => self.stroke(path, stroke),
            Item::Arrow { shaft, head, stroke, .. } => {
                if let Some(shaft) = shaft {
                    self.stroke(shaft, stroke);
                }
                if let Some(head) = head {
                    self.fill(head, stroke.color, Transform::identity());
                }
            }
            Item::Text(run) => self.text(run),
            Item::Image { image, rect } => self.image(&image.pixmap, *rect),
            Item::ClipBegin(path) => {
                let ts = Transform::from_scale(s, s);
                let mask = match self.clips.last() {
                    Some(Some(outer)) => {
                        let mut mask = outer.clone();
                        mask.intersect_path(path, FillRule::Winding, true, ts);
                        Some(mask)
                    }
                    _ => Mask::new(self.pixmap.width(), self.pixmap.height()).map(|mut mask| {
                        mask.fill_path(path, FillRule::Winding, true, ts);
                        mask
                    }),
                };
                self.clips.push(mask);
            }
            Item::ClipEnd => {
                self.clips.pop();
            }
            Item::GroupBegin(_) | Item::GroupEnd => {}
        }
        Some(())
    }

    fn fill(&mut self, path: &Path, color: Color, transform: Transform) {
        let ts = transform.post_scale(self.scale, self.scale);
        let paint = solid(color);
        let mask = self.clips.last().and_then(Option::as_ref);
        self.pixmap.fill_path(path, &paint, FillRule::Winding, ts, mask);
    }

    fn stroke(&mut self, path: &Path, stroke: &Stroke) {
        let Some(sk) = stroke.to_skia() else { return };
        let ts = Transform::from_scale(self.scale, self.scale);
        let mask = self.clips.last().and_then(Option::as_ref);
        self.pixmap.stroke_path(path, &solid(stroke.color), &sk, ts, mask);
    }

    fn text(&mut self, run: &TextRun) {
        if let Some(path) = &run.outlines {
            self.fill(path, run.color, run.transform);
        }
    }

    /// An exact copy when the image has the rectangle's device size and the rectangle
    /// starts on a device pixel; otherwise bicubic resampling into the rectangle.
    fn image(&mut self, image: &Pixmap, rect: Rect) {
        let s = self.scale;
        let (x, y) = (rect.left * s, rect.top * s);
        let (w, h) = (rect.width() * s, rect.height() * s);
        let whole = |v: f32| (v - v.round()).abs() < 1e-3;
        let exact = whole(x)
            && whole(y)
            && (w - image.width() as f32).abs() < 1e-3
            && (h - image.height() as f32).abs() < 1e-3;
        let mask = self.mask().cloned();
        if exact {
            let paint = PixmapPaint::default();
            let (xi, yi) = (x.round() as i32, y.round() as i32);
            self.pixmap.draw_pixmap(xi, yi, image.as_ref(), &paint, Transform::identity(), mask.as_ref());
        } else {
            let paint = PixmapPaint { quality: FilterQuality::Bicubic, ..PixmapPaint::default() };
            let ts = Transform::from_row(w / image.width() as f32, 0.0, 0.0, h / image.height() as f32, x, y);
            self.pixmap.draw_pixmap(0, 0, image.as_ref(), &paint, ts, mask.as_ref());
        }
    }
}

/// A solid, antialiased paint.
fn solid(color: Color) -> Paint<'static> {
    let mut paint = Paint::default();
    paint.set_color(color);
    paint.anti_alias = true;
    paint
}
