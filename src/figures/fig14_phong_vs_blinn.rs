//! Figure 14: Phong's specular factor max(0, R·V)^α against Blinn-Phong's max(0, N·H)^α on
//! the same scenes, row by row: Phong with α, Blinn-Phong with the same α, Blinn-Phong with
//! 4α. On a sphere (columns α = 8, 32, 128) Blinn-Phong's highlight is wider for the same
//! α, and 4α brings it back to Phong's: near the mirror direction the angle between N and H
//! is half the angle between R and V, and cos^{4α}(θ/2) ≈ cos^α θ. On a plane seen at a
//! grazing angle under a low point light the two differ most: Phong's highlight is cut off
//! where R·V < 0 (outside a circle on the plane, drawn dashed), Blinn-Phong's runs on,
//! stretched towards the viewer, and no exponent makes them alike. Under every Blinn-Phong
//! panel the RMS difference from the Phong panel of its column is printed.
#![allow(non_snake_case)] // L, V, R, N, H are the lecture's names.

use super::common::{self, COLOR_L, Projector, canvas, floor_camera, label_style, note_style, title_style};
use super::{Figure, Options, Tr, tr};
use crate::camera::{Camera, Projection};
use crate::color::encode_rgb;
use crate::draw::{Anchor, Canvas, Color, HAlign, Pixmap, Point, Rect, Stroke, measure};
use crate::error::Result;
use crate::lighting::{Attenuation, Emitter, Light, Material, Rgb, SpecularModel};
use crate::metrics::error8;
use crate::render::Layer;
use crate::scene::{Antialias, ImageSettings, Object, Scene, Shading};
use crate::surface::{HeightKind, Heightfield, Surface};
use glam::{DVec2, DVec3};

/// The figure.
pub const FIGURE: Figure = Figure {
    id: "fig14-phong-vs-blinn",
    number: 14,
    caption: tr("Comparison of the Phong and Blinn-Phong models", "Сравнение моделей Фонга и Блинна-Фонга"),
    not_computed: None,
    build,
};

/// Phong exponents of the sphere columns.
pub const SPHERE_ALPHAS: [f64; 3] = [8.0, 32.0, 128.0];
/// Phong exponent of the plane column: with α = 1 the lobe falls linearly to 0 where R·V
/// reaches 0 and stops there with a kink, so the cut-off shows as an edge.
pub const PLANE_ALPHA: f64 = 1.0;

/// One row: the specular model and the factor applied to the column's α.
struct Row {
    model: SpecularModel,
    factor: f64,
    name: Tr,
    formula: &'static str,
}

const ROWS: [Row; 3] = [
    Row {
        model: SpecularModel::Phong, factor: 1.0, name: tr("Phong", "Фонг"), formula: "$max(0, R·V)^α$"
    },
    Row {
        model: SpecularModel::BlinnPhong,
        factor: 1.0,
        name: tr("Blinn-Phong", "Блинн-Фонг"),
        formula: "$max(0, N·H)^α$",
    },
    Row {
        model: SpecularModel::BlinnPhong,
        factor: 4.0,
        name: tr("Blinn-Phong", "Блинн-Фонг"),
        formula: "$max(0, N·H)^{4α}$",
    },
];

const SPHERE: Tr = tr("Sphere", "Сфера");
const PLANE: Tr = tr("Plane at a grazing angle", "Плоскость под скользящим углом");
const CUTOFF: &str = "$R·V = 0$";
const FOOTNOTE: Tr = tr(
    "$Δ_{\\text{RMS}}$: root-mean-square difference from the Phong image of the same column, in 8-bit levels (0–255).\nThe exponent $4α$ matches Phong near the mirror direction (the sphere), not at a grazing angle (the plane).\nDashed: the circle on the plane outside which $R·V < 0$; the dot is the point light, above its foot.",
    "$Δ_{\\text{RMS}}$: среднеквадратичная разность с изображением по Фонгу в том же столбце, в 8-битных уровнях (0–255).\nПоказатель $4α$ совпадает с Фонгом вблизи зеркального направления (сфера), но не под скользящим углом (плоскость).\nПунктир: окружность на плоскости, вне которой $R·V < 0$; точка — точечный источник над своей проекцией.",
);

/// Light blue of the dashed R·V = 0 circle: [`common::COLOR_R`] lightened to show on the
/// dark plane.
const COLOR_CUTOFF: Color = common::rgb(120, 185, 240);

/// Position of the plane's point light: low above the plane, ahead of the viewer.
pub const LAMP: DVec3 = DVec3::new(0.0, 0.5, 0.4);

/// The blue plastic sphere, lit from the upper left, with shininess `alpha`; its outline
/// antialiased by exact coverage, one sample a pixel (the shading inside is smooth).
#[must_use]
pub fn sphere_scene(model: SpecularModel, alpha: f64) -> Scene {
    let blue = Rgb::new(0.10, 0.22, 0.55);
    let material = Material { k_a: blue, k_d: blue, k_s: Rgb::splat(0.6), alpha, ..Material::default() };
    Scene {
        model,
        ambient: Rgb::splat(0.15),
        background: Rgb::ONE,
        camera: Camera::look_at(
            DVec3::new(0.0, 0.0, 10.0),
            DVec3::ZERO,
            DVec3::Y,
            Projection::Orthographic { view_height: 2.3 },
        )
        .expect("fixed camera"),
        objects: vec![common::sphere(DVec3::ZERO, 1.0, material)],
        lights: vec![common::directional(DVec3::new(1.0, -1.0, -0.9), 1.0)],
        image: ImageSettings { antialias: Antialias::Coverage, ..ImageSettings::default() },
    }
}

/// The camera of the plane: low above it, looking along +y and down by 14°; the horizon
/// (and the far edge of the plane) is just above the top of the image.
#[must_use]
pub fn plane_camera() -> Camera {
    floor_camera(DVec3::new(0.0, -4.0, 1.0), DVec3::ZERO, 26.0)
}

/// A dark grey glossy plane z = 0 under the point light [`LAMP`], seen by
/// [`plane_camera`], with shininess `alpha`.
#[must_use]
pub fn plane_scene(model: SpecularModel, alpha: f64) -> Scene {
    let plane = Heightfield::new(HeightKind::Plane, 0.0, DVec2::splat(-200.0), DVec2::splat(200.0));
    let material = Material { k_d: Rgb::splat(0.05), k_s: Rgb::splat(0.7), alpha, ..Material::default() };
    let light = Light {
        intensity: Rgb::splat(0.65),
        emitter: Emitter::Point { position: LAMP, attenuation: Attenuation { a0: 0.3, a1: 0.0, a2: 0.5 } },
    };
    Scene {
        model,
        ambient: Rgb::ZERO,
        // Never seen: the plane fills the panel (the horizon is above the image).
        background: Rgb::ZERO,
        camera: plane_camera(),
        objects: vec![Object { surface: Surface::Heightfield(plane), material, shading: Shading::Phong }],
        lights: vec![light],
        ..Scene::default()
    }
}

/// The circle of the plane z = 0 on which R·V = 0 for a point light at `lamp` and an eye
/// at `eye` (both above the plane): with the feet of the light and the eye a and e and
/// their heights h_L and h_E, R·V has the sign of h_L·h_E − (a − P)·(e − P), zero on the
/// circle of centre (a + e)/2 and radius √(h_L·h_E + |a − e|²/4). Returns (centre, radius).
#[must_use]
pub fn cutoff_circle(lamp: DVec3, eye: DVec3) -> (DVec2, f64) {
    let (a, e) = (lamp.truncate(), eye.truncate());
    let r2 = lamp.z * eye.z + (a - e).length_squared() / 4.0;
    ((a + e) / 2.0, r2.sqrt())
}

/// RMS difference of two equally sized opaque images in 8-bit levels, over the pixels that
/// are not `background` in either (the object's pixels), or over all of them when there is
/// no background to leave out: [`error8`] with that mask.
#[must_use]
pub fn rms_levels(a: &Pixmap, b: &Pixmap, background: Option<[u8; 3]>) -> f64 {
    let Some(background) = background else { return error8(a.data(), b.data(), None).rms };
    let mask: Vec<bool> = a
        .data()
        .chunks_exact(4)
        .zip(b.data().chunks_exact(4))
        .map(|(pa, pb)| pa[..3] != background || pb[..3] != background)
        .collect();
    error8(a.data(), b.data(), Some(&mask)).rms
}

/// The cut-off circle's projection over the render in `rect` of the plane (`scene`), as
/// polylines in canvas coordinates (split where a point cannot be projected; they run
/// beyond `rect`, to be drawn clipped to it).
fn cutoff_polylines(scene: &Scene, rect: Rect, options: &Options) -> Vec<Vec<Point>> {
    let proj = Projector::new(scene, rect, options);
    let (c, r) = cutoff_circle(LAMP, scene.camera.eye);
    let n = 360;
    let pts: Vec<Point> = (0..=n)
        .map(|i| {
            let t = std::f64::consts::TAU * f64::from(i) / f64::from(n);
            proj.at((c + r * DVec2::new(t.cos(), t.sin())).extend(0.0))
        })
        .collect();
    pts.split(|p| !p.is_finite()).filter(|run| run.len() >= 2).map(<[Point]>::to_vec).collect()
}

/// Draws the R·V = 0 circle (clipped to the panel) and the lamp over the render of the
/// plane (`scene`) in `rect`; labels the circle when asked, at its far side.
fn plane_overlay(c: &mut Canvas, scene: &Scene, rect: Rect, label: bool, options: &Options) {
    let proj = Projector::new(scene, rect, options);
    let dashed = Stroke::new(1.3, COLOR_CUTOFF).dashed(5.0, 3.5);
    c.with_clip_rect(rect, |c| {
        for run in cutoff_polylines(scene, rect, options) {
            c.polyline(&run, &dashed);
        }
    });
    let (lamp, foot) = (proj.at(LAMP), proj.at(LAMP.truncate().extend(0.0)));
    c.line(lamp, foot, &Stroke::new(1.0, COLOR_L).dashed(2.5, 2.0));
    c.circle(lamp, 3.5, Some(COLOR_L), Some(&Stroke::new(1.0, Color::WHITE)));
    if label {
        let (centre, r) = cutoff_circle(LAMP, scene.camera.eye);
        let p = proj.at((centre + DVec2::new(0.0, r)).extend(0.0));
        let style = note_style().with_color(COLOR_CUTOFF);
        c.text(Point::from_xy(p.x + 40.0, p.y - 3.0), CUTOFF, &style, Anchor::BOTTOM_CENTER);
    }
}

/// Sizes of the figure's parts, in logical units.
struct Layout {
    margin: f32,
    label_w: f32,
    side: f32,
    plane_w: f32,
    gap: f32,
    group_gap: f32,
    header_h: f32,
    note_h: f32,
    row_gap: f32,
    footnote_h: f32,
}

impl Layout {
    fn column_left(&self, col: usize) -> f32 {
        let first = self.margin + self.label_w;
        let sphere = |i: usize| first + i as f32 * (self.side + self.gap);
        if col < SPHERE_ALPHAS.len() { sphere(col) } else { sphere(col) - self.gap + self.group_gap }
    }

    fn column_width(&self, col: usize) -> f32 {
        if col < SPHERE_ALPHAS.len() { self.side } else { self.plane_w }
    }

    fn row_top(&self, row: usize) -> f32 {
        self.margin + self.header_h + row as f32 * (self.side + self.note_h + self.row_gap)
    }

    fn image(&self, row: usize, col: usize) -> Rect {
        Rect::from_xywh(self.column_left(col), self.row_top(row), self.column_width(col), self.side)
    }

    fn width(&self) -> f32 {
        self.column_left(SPHERE_ALPHAS.len()) + self.plane_w + self.margin
    }

    fn height(&self) -> f32 {
        self.row_top(ROWS.len()) - self.row_gap + self.footnote_h + self.margin
    }
}

fn layout(options: &Options) -> Layout {
    let lang = options.lang;
    let label_w = ROWS
        .iter()
        .flat_map(|r| {
            [measure(r.name.get(lang), &label_style()).width, measure(r.formula, &label_style()).width]
        })
        .fold(0.0f32, f32::max)
        .ceil()
        + 14.0;
    Layout {
        margin: 14.0,
        label_w,
        side: 160.0,
        plane_w: 300.0,
        gap: 10.0,
        group_gap: 26.0,
        header_h: 50.0,
        note_h: 20.0,
        row_gap: 6.0,
        footnote_h: 52.0,
    }
}

/// The scene of column `col` with row `row`'s model and exponent.
fn cell_scene(row: &Row, col: usize) -> Scene {
    match SPHERE_ALPHAS.get(col) {
        Some(&alpha) => sphere_scene(row.model, row.factor * alpha),
        None => plane_scene(row.model, row.factor * PLANE_ALPHA),
    }
}

fn draw_headers(c: &mut Canvas, l: &Layout, options: &Options) {
    let lang = options.lang;
    let n = SPHERE_ALPHAS.len();
    let group_y = l.margin + 10.0;
    let spheres_mid = (l.column_left(0) + l.column_left(n - 1) + l.side) / 2.0;
    c.text(Point::from_xy(spheres_mid, group_y), SPHERE.get(lang), &title_style(), Anchor::CENTER);
    let plane_mid = l.column_left(n) + l.plane_w / 2.0;
    c.text(Point::from_xy(plane_mid, group_y), PLANE.get(lang), &title_style(), Anchor::CENTER);
    let alpha_y = l.margin + l.header_h - 12.0;
    for col in 0..=n {
        let alpha = SPHERE_ALPHAS.get(col).copied().unwrap_or(PLANE_ALPHA);
        let at = Point::from_xy(l.column_left(col) + l.column_width(col) / 2.0, alpha_y);
        c.text(at, &format!("$α = {alpha}$"), &label_style(), Anchor::CENTER);
    }
}

fn draw_row_label(c: &mut Canvas, l: &Layout, row: usize, options: &Options) {
    let r = &ROWS[row];
    let mid = l.row_top(row) + l.side / 2.0;
    let x = l.margin;
    c.text(Point::from_xy(x, mid - 11.0), r.name.get(options.lang), &label_style(), Anchor::MIDDLE_LEFT);
    c.text(Point::from_xy(x, mid + 11.0), r.formula, &label_style(), Anchor::MIDDLE_LEFT);
}

fn build(options: &Options) -> Result<Canvas> {
    let l = layout(options);
    let mut c = canvas(l.width(), l.height(), options)?;
    draw_headers(&mut c, &l, options);
    for col in 0..=SPHERE_ALPHAS.len() {
        let mut phong: Option<Pixmap> = None;
        for (row, r) in ROWS.iter().enumerate() {
            let rect = l.image(row, col);
            // One sample a pixel everywhere: the spheres' outlines get their exact coverage
            // (orthographic analytic spheres), and the plane fills its panel with smooth
            // shading (a kink at R·V = 0, no jump).
            let scene = cell_scene(r, col);
            // The spheres' background is left out of the difference; the plane fills its
            // panel (its dark far pixels may match the unseen background's black).
            let background =
                (col < SPHERE_ALPHAS.len()).then(|| encode_rgb(scene.background, scene.image.encoding));
            let shared = common::render_panel(&common::sized(&scene, rect, 1, options), Layer::Total)?;
            let image = shared.pixmap.clone();
            c.group("panel", |c| c.draw_shared_image(shared, rect));
            if col == SPHERE_ALPHAS.len() {
                plane_overlay(&mut c, &scene, rect, row == 0, options);
            }
            match &phong {
                None => phong = Some(image),
                Some(reference) => {
                    let rms = rms_levels(reference, &image, background);
                    let text = format!("$Δ_{{\\text{{RMS}}}} = {rms:.1}$");
                    let at = Point::from_xy(rect.center().x, rect.bottom + l.note_h / 2.0 + 1.0);
                    c.text(at, &text, &note_style(), Anchor::CENTER);
                }
            }
        }
    }
    for row in 0..ROWS.len() {
        draw_row_label(&mut c, &l, row, options);
    }
    let foot = Rect::from_xywh(
        l.margin,
        l.height() - l.margin - l.footnote_h + 6.0,
        l.width() - 2.0 * l.margin,
        l.footnote_h,
    );
    c.caption(foot, FOOTNOTE.get(options.lang), &note_style(), HAlign::Left);
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lighting::reflect;

    fn r_dot_v(p: DVec3, lamp: DVec3, eye: DVec3) -> f64 {
        let L = (lamp - p).normalize();
        let V = (eye - p).normalize();
        reflect(DVec3::Z, L).dot(V)
    }

    /// R·V = 0 on the circle, > 0 inside it and < 0 outside, for the figure's light and eye.
    #[test]
    fn cutoff_circle_is_where_r_dot_v_vanishes() {
        let eye = plane_camera().eye;
        let (c, r) = cutoff_circle(LAMP, eye);
        for i in 0..16 {
            let t = std::f64::consts::TAU * f64::from(i) / 16.0;
            let u = DVec2::new(t.cos(), t.sin());
            let on = r_dot_v((c + r * u).extend(0.0), LAMP, eye);
            assert!(on.abs() < 1e-12, "R·V = {on} on the circle at {t}");
            assert!(r_dot_v((c + 0.9 * r * u).extend(0.0), LAMP, eye) > 0.0);
            assert!(r_dot_v((c + 1.1 * r * u).extend(0.0), LAMP, eye) < 0.0);
        }
    }

    /// The drawn circle's points project onto the plane render where the circle is: each
    /// drawn vertex inside the panel, cast back through the camera, meets the plane on the
    /// circle.
    #[test]
    fn drawn_cutoff_lies_on_the_circle() {
        let scene = plane_scene(SpecularModel::Phong, PLANE_ALPHA);
        let camera = scene.camera;
        let rect = Rect::from_xywh(10.0, 20.0, 250.0, 160.0);
        let options = Options::default();
        let (c, r) = cutoff_circle(LAMP, camera.eye);
        let inside: Vec<Point> = cutoff_polylines(&scene, rect, &options)
            .into_iter()
            .flatten()
            .filter(|p| rect.contains(*p))
            .collect();
        assert!(inside.len() > 20, "the circle is visible");
        let aspect = f64::from(rect.width() / rect.height());
        for a in inside {
            let u = f64::from((a.x - rect.left) / rect.width()) - 0.5;
            let v = 0.5 - f64::from((a.y - rect.top) / rect.height());
            let ray = camera.ray(u, v, aspect);
            let p = ray.at(-ray.origin.z / ray.dir.z);
            assert!(((p.truncate() - c).length() - r).abs() < 1e-3 * r, "{p} is off the circle");
        }
    }

    #[test]
    fn the_dashed_circle_stays_inside_its_panel() {
        let options = Options::default();
        let c = build(&options).unwrap();
        let l = layout(&options);
        let panels: Vec<Rect> = (0..ROWS.len()).map(|row| l.image(row, SPHERE_ALPHAS.len())).collect();
        // Every recorded shape over a plane panel's area lies within that panel.
        for d in c.drawn() {
            let b = d.bounds();
            for p in &panels {
                if matches!(d, crate::draw::Drawn::Shape { .. }) && b.intersects(p) {
                    assert!(p.contains_rect(&b, 1.0), "{b:?} leaves the panel {p:?}");
                }
            }
        }
    }

    #[test]
    fn every_panel_renders_at_one_sample_a_pixel() {
        for row in &ROWS {
            for col in 0..=SPHERE_ALPHAS.len() {
                let scene = cell_scene(row, col);
                let sized =
                    common::sized(&scene, Rect::from_xywh(0.0, 0.0, 40.0, 30.0), 1, &Options::default());
                assert_eq!(sized.image.samples, 1);
                let want =
                    if col < SPHERE_ALPHAS.len() { Antialias::Coverage } else { Antialias::Supersample };
                assert_eq!(sized.image.antialias, want);
                crate::render::render(&sized).unwrap();
            }
        }
    }

    #[test]
    fn rms_ignores_shared_background_and_measures_levels() {
        let mut a = Pixmap::new(2, 1).unwrap();
        let mut b = Pixmap::new(2, 1).unwrap();
        a.data_mut().copy_from_slice(&[255, 255, 255, 255, 10, 20, 30, 255]);
        b.data_mut().copy_from_slice(&[255, 255, 255, 255, 13, 24, 30, 255]);
        let want = ((9.0 + 16.0) / 3.0f64).sqrt();
        assert!((rms_levels(&a, &b, Some([255; 3])) - want).abs() < 1e-12);
        let all = ((9.0 + 16.0) / 6.0f64).sqrt();
        assert!((rms_levels(&a, &b, None) - all).abs() < 1e-12);
    }

    /// The lamp is drawn where the render's camera sees it: the ray back through the
    /// drawn dot passes through the light.
    #[test]
    fn lamp_dot_is_over_the_light() {
        let scene = plane_scene(SpecularModel::Phong, PLANE_ALPHA);
        let camera = scene.camera;
        let rect = Rect::from_xywh(10.0, 20.0, 300.0, 160.0);
        let p = Projector::new(&scene, rect, &Options::default()).at(LAMP);
        assert!(p.x > rect.left && p.x < rect.right && p.y > rect.top && p.y < rect.bottom);
        let u = f64::from((p.x - rect.left) / rect.width()) - 0.5;
        let v = 0.5 - f64::from((p.y - rect.top) / rect.height());
        let ray = camera.ray(u, v, f64::from(rect.width() / rect.height()));
        let to_lamp = LAMP - ray.origin;
        let miss = (to_lamp - to_lamp.dot(ray.dir) * ray.dir).length();
        assert!(miss < 1e-5, "the ray misses the light by {miss}");
    }
}
