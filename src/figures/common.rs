//! What the figures share: one palette (so N, L, R, V and H have the same colour in every
//! diagram), text styles, and helpers that place rendered panels on a canvas and draw over
//! them at world positions.

use super::{Figure, Lang, Options, Tr};
use crate::camera::Camera;
use crate::draw::Image;
use crate::draw::{Anchor, Canvas, Color, HAlign, Point, Rect, Stroke, TextStyle, caption_height, measure};
use crate::error::{Error, Result};
use crate::lighting::{Emitter, Light, Material, Rgb};
use crate::render::{Layer, render_layers};
use crate::scene::{Object, Scene, Shading};
use crate::surface::{Sphere, Surface};
use glam::DVec3;
use std::sync::Arc;

pub use crate::draw::{SERIES, rgb};

/// Body text and lines.
pub const INK: Color = rgb(34, 34, 34);
/// Secondary text, grid lines.
pub const GREY: Color = rgb(110, 110, 110);
/// Figure background.
pub const PAPER: Color = rgb(255, 255, 255);
/// The normal N.
pub const COLOR_N: Color = rgb(34, 34, 34);
/// The light vector L and light rays.
pub const COLOR_L: Color = rgb(214, 120, 0);
/// The reflection vector R.
pub const COLOR_R: Color = rgb(31, 119, 180);
/// The view vector V.
pub const COLOR_V: Color = rgb(44, 160, 44);
/// The halfway vector H.
pub const COLOR_H: Color = rgb(148, 103, 189);
/// Panel titles.
#[must_use]
pub fn title_style() -> TextStyle {
    TextStyle::new(15.0).with_color(INK)
}

/// Labels of vectors, axes, legends.
#[must_use]
pub fn label_style() -> TextStyle {
    TextStyle::new(14.0).with_color(INK)
}

/// Small notes.
#[must_use]
pub fn note_style() -> TextStyle {
    TextStyle::new(12.0).with_color(GREY)
}

/// "+" and "=" between panels.
#[must_use]
pub fn operator_style() -> TextStyle {
    TextStyle::new(30.0).with_color(INK)
}

/// A white canvas of `width × height` logical units at the options' scale.
///
/// # Errors
/// [`Error::TooLarge`] when the scale makes it too large to allocate.
pub fn canvas(width: f32, height: f32, options: &Options) -> Result<Canvas> {
    let paper = if options.transparent { Color::TRANSPARENT } else { PAPER };
    Canvas::new(width, height, options.scale, paper).ok_or_else(|| too_large(width, height, options.scale))
}

fn too_large(width: f32, height: f32, scale: f32) -> Error {
    Error::TooLarge {
        what: "figure".into(),
        reason: format!(
            "{}×{} device pixels at scale {scale} cannot be allocated (at most 65535 a side)",
            (width * scale).ceil(),
            (height * scale).ceil()
        ),
    }
}

/// The device-pixel size of a logical rectangle.
#[must_use]
pub fn device_size(rect: Rect, options: &Options) -> (u32, u32) {
    let px = |v: f32| ((v * options.scale).round() as u32).max(1);
    (px(rect.width()), px(rect.height()))
}

/// The panels kept by [`with_shared_renders`]: the scene, the layer, the image.
type SharedRenders = Vec<(Scene, Layer, Arc<Image>)>;

thread_local! {
    /// The panels rendered by the figure being built on this thread, while a build of
    /// several languages of one figure is under way ([`with_shared_renders`]): its English
    /// and Russian versions render the very same scenes.
    static RENDERS: std::cell::RefCell<Option<SharedRenders>> = const { std::cell::RefCell::new(None) };
}

/// Runs `f` with the panels it renders kept, so that a scene rendered twice (the same
/// figure in another language) is rendered once. A figure has a few panels, so they are
/// looked up by comparing whole scenes.
pub fn with_shared_renders<R>(f: impl FnOnce() -> R) -> R {
    RENDERS.with(|r| *r.borrow_mut() = Some(Vec::new()));
    let out = f();
    RENDERS.with(|r| *r.borrow_mut() = None);
    out
}

/// `layer` of `scene` through [`render_layers`], or the one [`with_shared_renders`] kept
/// (shared, so its PNG in SVG and PDF files is encoded once too).
///
/// # Errors
/// As [`render_layers`].
pub fn render_panel(scene: &Scene, layer: Layer) -> Result<Arc<Image>> {
    let hit = RENDERS.with(|r| {
        r.borrow()
            .as_ref()
            .and_then(|v| v.iter().find(|(s, l, _)| s == scene && *l == layer).map(|e| Arc::clone(&e.2)))
    });
    if let Some(p) = hit {
        return Ok(p);
    }
    let image = Arc::new(Image::new(render_layers(scene, &[layer])?.remove(0)));
    RENDERS.with(|r| {
        if let Some(v) = r.borrow_mut().as_mut() {
            v.push((scene.clone(), layer, Arc::clone(&image)));
        }
    });
    Ok(image)
}

/// Renders `scene` at the device size of `rect` with n × n samples and draws it there.
///
/// # Errors
/// As [`crate::render::render`].
pub fn draw_render(
    canvas: &mut Canvas,
    scene: &Scene,
    rect: Rect,
    samples: u32,
    options: &Options,
) -> Result<()> {
    let image = render_panel(&sized(scene, rect, samples, options), Layer::Total)?;
    canvas.group("panel", |c| c.draw_shared_image(image, rect));
    Ok(())
}

/// Renders one layer of `scene` for each rectangle (the total or one term alone) and draws
/// them; all through [`render_layers`], the same shader as `phongfig render --terms`.
///
/// # Errors
/// As [`crate::render::render`].
pub fn draw_layers(
    canvas: &mut Canvas,
    scene: &Scene,
    panels: &[(Layer, Rect)],
    samples: u32,
    options: &Options,
) -> Result<()> {
    for &(layer, rect) in panels {
        let image = render_panel(&sized(scene, rect, samples, options), layer)?;
        canvas.group("panel", |c| c.draw_shared_image(image, rect));
    }
    Ok(())
}

/// `scene` with its image size set to `rect` in device pixels, sampled `samples` ×
/// `samples` per logical unit: at `scale` 2 a device pixel is a quarter of a logical one,
/// so it takes `samples`/2 × `samples`/2 (at least 1), and a figure drawn for print or an
/// SVG or PDF costs what its resolution needs, not four times that again.
#[must_use]
pub fn sized(scene: &Scene, rect: Rect, samples: u32, options: &Options) -> Scene {
    let (width, height) = device_size(rect, options);
    let mut s = scene.clone();
    s.image.width = width;
    s.image.height = height;
    s.image.samples = ((f64::from(samples) / f64::from(options.scale.max(1.0))).round() as u32).max(1);
    s
}

/// A perspective camera over a floor (+z up) at `eye` looking at `target`, with a vertical
/// field of view of `fov_deg` degrees.
///
/// # Panics
/// If `eye` = `target` or the view is vertical (fixed figure cameras are neither).
#[must_use]
pub fn floor_camera(eye: DVec3, target: DVec3, fov_deg: f64) -> Camera {
    Camera::look_at(
        eye,
        target,
        DVec3::Z,
        crate::camera::Projection::Perspective { fov_y: fov_deg.to_radians() },
    )
    .expect("a fixed figure camera is not degenerate")
}

/// An analytic sphere object.
#[must_use]
pub fn sphere(center: DVec3, radius: f64, material: Material) -> Object {
    Object { surface: Surface::Sphere(Sphere { center, radius }), material, shading: Shading::Phong }
}

/// A directional light travelling along `direction`.
#[must_use]
pub fn directional(direction: DVec3, intensity: f64) -> Light {
    Light {
        intensity: Rgb::splat(intensity),
        emitter: Emitter::Directional { direction: direction.normalize() },
    }
}

/// "Figure N. caption" in the figure's language.
#[must_use]
pub fn caption_text(figure: &Figure, lang: Lang) -> String {
    let word = match lang {
        Lang::En => "Figure",
        Lang::Ru => "Рис.",
    };
    let mut text = format!("{word} {}. {}", figure.number, figure.caption.get(lang));
    if let Some(note) = figure.not_computed {
        text.push_str(" — ");
        text.push_str(note.get(lang));
    }
    text
}

/// A drawing with `text` (markup) in a caption strip below.
///
/// # Errors
/// [`Error::TooLarge`] when the grown canvas is too large.
pub fn with_caption_text(content: Canvas, text: &str, options: &Options) -> Result<Canvas> {
    let style = TextStyle::new(13.0).with_color(INK);
    let margin = 12.0;
    let width = content.width();
    let strip = caption_height(text, &style, width - 2.0 * margin) + margin;
    let mut out = canvas(width, content.height() + strip, options)?;
    let top = content.height();
    out.append(content);
    let rect = Rect::from_xywh(margin, top, width - 2.0 * margin, strip - margin);
    out.group("caption", |c| c.caption(rect, text, &style, HAlign::Left));
    Ok(out)
}

/// The built figure with its caption in a strip below.
///
/// # Errors
/// [`Error::TooLarge`] when the grown canvas is too large.
pub fn with_caption(content: Canvas, figure: &Figure, options: &Options) -> Result<Canvas> {
    with_caption_text(content, &caption_text(figure, options.lang), options)
}

/// A canvas with two titled panels side by side, `left` and `right` logical units in size
/// (tops aligned), and a strip of `note_height` under them. Returns the canvas and the two
/// panels' rectangles.
///
/// # Errors
/// [`Error::TooLarge`] when the scale makes it too large to allocate.
pub fn two_panels(
    left: (f32, f32),
    right: (f32, f32),
    titles: [Tr; 2],
    note_height: f32,
    options: &Options,
) -> Result<(Canvas, Rect, Rect)> {
    let (margin, gap, title_h) = (12.0, 28.0, 30.0);
    let w = 2.0 * margin + left.0 + gap + right.0;
    let h = 2.0 * margin + title_h + left.1.max(right.1) + note_height;
    let mut c = canvas(w, h, options)?;
    let l = Rect::from_xywh(margin, margin + title_h, left.0, left.1);
    let r = Rect::from_xywh(l.right + gap, l.top, right.0, right.1);
    panel_title(&mut c, Rect::from_xywh(l.left, margin, l.width(), title_h), titles[0], options);
    panel_title(&mut c, Rect::from_xywh(r.left, margin, r.width(), title_h), titles[1], options);
    Ok((c, l, r))
}

/// A panel title in the options' language, centred in `rect`.
pub fn panel_title(canvas: &mut Canvas, rect: Rect, title: Tr, options: &Options) {
    canvas.text(rect.center(), title.get(options.lang), &title_style(), crate::draw::Anchor::CENTER);
}

/// A legend centred in `rect` in the figures' label style ([`crate::draw::legend_strip`]).
pub fn legend_strip<S: Into<Option<Stroke>> + Copy>(
    canvas: &mut Canvas,
    rect: Rect,
    entries: &[(String, S)],
) -> Rect {
    crate::draw::legend_strip(canvas, rect, entries, &label_style())
}

/// The height of the rows [`legend_strip`] draws for `entries` in `width`.
#[must_use]
pub fn legend_height<S: Into<Option<Stroke>> + Copy>(entries: &[(String, S)], width: f32) -> f32 {
    crate::draw::legend_height(entries, width, &label_style())
}

/// Maps world points onto the panel `rect` exactly as the render of `scene` there does
///.
pub struct Projector {
    camera: Camera,
    rect: Rect,
    device: (f64, f64),
}

impl Projector {
    /// The mapping for `scene` rendered into `rect` at the options' scale.
    pub fn new(scene: &Scene, rect: Rect, options: &Options) -> Projector {
        let (w, h) = device_size(rect, options);
        Projector { camera: scene.camera, rect, device: (f64::from(w), f64::from(h)) }
    }

    /// The canvas point of world point `p` (NaN behind a perspective eye).
    pub fn at(&self, p: DVec3) -> Point {
        let (w, h) = self.device;
        match self.camera.project(p, w, h) {
            Some(px) => Point::from_xy(
                self.rect.left + (px.x / w) as f32 * self.rect.width(),
                self.rect.top + (px.y / h) as f32 * self.rect.height(),
            ),
            None => Point::from_xy(f32::NAN, f32::NAN),
        }
    }
}

/// A label over the render, on a light box so it reads on any shade; `anchor` is one of
/// the vertically centred ones.
pub fn tag(c: &mut Canvas, at: Point, text: &str, color: Color, anchor: Anchor) {
    let style = label_style().with_color(color);
    let m = measure(text, &style);
    let (w, h) = (m.width, m.height());
    let left = match anchor.h {
        HAlign::Left => at.x,
        HAlign::Center => at.x - w / 2.0,
        HAlign::Right => at.x - w,
    };
    let top = at.y - (m.ascent - m.middle);
    c.fill_rect(
        Rect::from_xywh(left - 4.0, top - 2.0, w + 8.0, h + 4.0),
        Color::from_rgba8(255, 255, 255, 210),
    );
    c.text(at, text, &style, anchor);
}
