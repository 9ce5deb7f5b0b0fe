//! Figure 1: Phong's 1975 demonstration. One coarse polygonal sphere shaded twice: with the
//! vertex normals interpolated and the lighting evaluated per pixel (Phong shading), and
//! with the lighting evaluated at the vertices and the intensities interpolated (Gouraud
//! shading). The light is placed so that the highlight's peak falls in the middle of a
//! polygon, far from every vertex: there Gouraud shading loses it. A third panel plots both
//! renders' levels along the image row through the highlight, with the polygon edges that
//! row crosses: Phong's peak against Gouraud's ramps between vertex values, which miss it.
//! The lecture's second image, a photograph of a real sphere, cannot be computed; the
//! figure says so.
#![allow(non_snake_case)] // L, V, N are the lecture's names.

use super::common::{self, GREY, SERIES, canvas, note_style, panel_title};
use super::{Figure, Options, Tr, tr};
use crate::camera::{Camera, Projection};
use crate::draw::{Axis, Canvas, Corner, Grid, HAlign, Pixmap, Plot, Point, Rect, Stroke};
use crate::error::Result;
use crate::lighting::{Material, Rgb, SpecularModel, reflect};
use crate::render::Layer;
use crate::scene::{Object, Scene, Shading};
use crate::surface::{PolySphere, Sphere, Surface};
use glam::DVec3;

/// The figure.
pub const FIGURE: Figure = Figure {
    id: "fig01-phong-sphere",
    number: 1,
    caption: tr(
        "Images from the paper: a sphere rendered with improved shading (left); a photograph of a real sphere (right)",
        "Изображения из статьи: сфера, отображенная с улучшенным затенением (слева); фотография реальной сферы (справа)",
    ),
    not_computed: Some(NOT_COMPUTED),
    build,
};

const NOT_COMPUTED: Tr = tr(
    "not reproduced, as a photograph cannot be computed",
    "не воспроизводится, так как фотографию нельзя вычислить",
);

const NOTE: Tr = tr(
    "The lecture’s second image, a photograph of a real sphere,\ncannot be computed and is not reproduced.",
    "Второе изображение лекции, фотография реальной сферы,\nне вычисляется и здесь не воспроизводится.",
);

/// Meridians and latitude bands of the polygonal sphere (figures 1 and 12).
pub const SEGMENTS: usize = 16;
/// Latitude bands of the polygonal sphere.
pub const RINGS: usize = 8;
/// The face (band from the north pole, segment from +x towards +z) whose middle holds the
/// highlight's peak: upper left of the view.
pub const HIGHLIGHT_FACE: (usize, usize) = (2, 5);
/// Shininess α: tight enough that the highlight's core fits inside one polygon, so that
/// the vertices around it see only its faint rim.
pub const ALPHA: f64 = 15.0;

/// One way of shading the sphere: which, its title and a one-line description.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadingPanel {
    /// Where lighting is evaluated.
    pub shading: Shading,
    /// Panel title.
    pub title: Tr,
    /// What the method does, in a line or two.
    pub note: Tr,
}

/// Flat shading (figure 12).
pub const FLAT: ShadingPanel = ShadingPanel {
    shading: Shading::Flat,
    title: tr("Flat shading", "Плоское затенение"),
    note: tr("one normal per polygon", "одна нормаль на полигон"),
};

/// Gouraud shading.
pub const GOURAUD: ShadingPanel = ShadingPanel {
    shading: Shading::Gouraud,
    title: tr("Gouraud shading", "Затенение по Гуро"),
    note: tr(
        "lighting at the vertices,\nintensities interpolated",
        "освещённость в вершинах,\nинтерполяция интенсивностей",
    ),
};

/// Phong shading.
pub const PHONG: ShadingPanel = ShadingPanel {
    shading: Shading::Phong,
    title: tr("Phong shading", "Затенение по Фонгу"),
    note: tr(
        "normals interpolated,\nlighting at every pixel",
        "интерполяция нормалей,\nосвещённость в каждом пикселе",
    ),
};

/// The camera of figures 1 and 12: orthographic, looking at the sphere from 20° above its
/// equator so that the bands around the north pole show.
#[must_use]
pub fn camera() -> Camera {
    let elevation = 20f64.to_radians();
    let eye = 10.0 * DVec3::new(0.0, elevation.sin(), elevation.cos());
    Camera::look_at(eye, DVec3::ZERO, DVec3::Y, Projection::Orthographic { view_height: 2.3 })
        .expect("fixed camera")
}

/// The polygonal unit sphere of figures 1 and 12.
#[must_use]
pub fn poly_sphere() -> PolySphere {
    PolySphere::new(Sphere { center: DVec3::ZERO, radius: 1.0 }, SEGMENTS, RINGS)
}

/// The direction L towards the light that puts the Phong highlight's peak at the middle of
/// face `face` of `poly`, seen along the unit view vector `V`: L is the mirror image of V
/// about the face's centre direction.
#[must_use]
pub fn light_towards_face(poly: &PolySphere, face: usize, V: DVec3) -> DVec3 {
    let n = (poly.faces[face].centroid - poly.sphere.center).normalize();
    reflect(n, V)
}

/// Index of face (band, segment) in [`PolySphere::faces`].
#[must_use]
pub fn face_index(poly: &PolySphere, (band, segment): (usize, usize)) -> usize {
    band * poly.segments + segment
}

/// The grey sphere of figures 1 and 12, shaded with `shading`, lit by one directional
/// light whose highlight peaks in the middle of [`HIGHLIGHT_FACE`]; white paper behind.
#[must_use]
pub fn scene(shading: Shading) -> Scene {
    let poly = poly_sphere();
    let camera = camera();
    let L = light_towards_face(&poly, face_index(&poly, HIGHLIGHT_FACE), -camera.forward);
    let material = Material {
        k_a: Rgb::splat(0.45),
        k_d: Rgb::splat(0.45),
        k_s: Rgb::splat(0.55),
        alpha: ALPHA,
        ..Material::default()
    };
    Scene {
        model: SpecularModel::Phong,
        ambient: Rgb::splat(0.1),
        background: Rgb::ONE,
        camera,
        objects: vec![Object { surface: Surface::Polygonal(poly), material, shading }],
        lights: vec![common::directional(-L, 1.0)],
        ..Scene::default()
    }
}

/// Renders the sphere with `panel`'s shading into `image`, with the title in `title` above
/// and the note below; returns the render.
///
/// # Errors
/// As [`crate::render::render`].
pub fn shade_panel(
    c: &mut Canvas,
    title: Rect,
    image: Rect,
    panel: &ShadingPanel,
    options: &Options,
) -> Result<Pixmap> {
    panel_title(c, title, panel.title, options);
    let pixels =
        common::render_panel(&common::sized(&scene(panel.shading), image, SAMPLES, options), Layer::Total)?;
    c.group("panel", |c| c.draw_shared_image(std::sync::Arc::clone(&pixels), image));
    let note = Rect::from_xywh(image.left, image.bottom + 2.0, image.width(), NOTE_H - 2.0);
    c.caption(note, panel.note.get(options.lang), &note_style(), HAlign::Center);
    Ok(pixels.pixmap.clone())
}

/// n × n samples per pixel of the sphere renders.
const SAMPLES: u32 = 2;
/// Height of the note strip under a render.
const NOTE_H: f32 = 34.0;

/// The grid of a row of `cols` square panels of side `side` with a footer strip.
fn row_grid(cols: usize, footer: f32) -> Grid {
    Grid { title_height: 28.0, gap_x: 24.0, caption_height: footer, ..Grid::new(1, cols) }
}

/// Draws the sphere once per panel, left to right, each with its title above and its note
/// below (figure 12).
///
/// # Errors
/// As [`crate::render::render`].
pub fn build_row(options: &Options, panels: &[ShadingPanel], side: f32) -> Result<Canvas> {
    let grid = row_grid(panels.len(), 0.0);
    let (w, h) = grid.canvas_size(side, side + NOTE_H);
    let mut c = canvas(w, h, options)?;
    for (panel, cell) in panels.iter().zip(&grid.split(w, h).panels) {
        let image = Rect::from_xywh(cell.content.left, cell.content.top, side, side);
        shade_panel(&mut c, cell.title, image, panel, options)?;
    }
    Ok(c)
}

const PROFILE: Tr = tr("Brightness along the marked row", "Яркость в отмеченной строке");
const PROFILE_X: Tr = tr("$x$ across the image", "$x$ поперёк изображения");
const PROFILE_Y: Tr = tr("8-bit level", "уровень, 8 бит");
const EDGES: Tr = tr("edges", "рёбра");
const PHONG_SHORT: Tr = tr("Phong", "Фонг");
const GOURAUD_SHORT: Tr = tr("Gouraud", "Гуро");

/// The world point at the middle of the highlight face, on its plane.
#[must_use]
pub fn highlight_point(poly: &PolySphere) -> DVec3 {
    let face = &poly.faces[face_index(poly, HIGHLIGHT_FACE)];
    let n = (face.centroid - poly.sphere.center).normalize();
    let t = (face.offset - face.normal.dot(poly.sphere.center)) / n.dot(face.normal);
    poly.sphere.center + t * n
}

/// One image row through the highlight: its device row, the world x of each pixel centre
/// on the polyhedron (silhouette pixels excluded) and the x where the row crosses from one
/// polygon to the next.
struct Row {
    j: u32,
    xs: Vec<(u32, f64)>,
    edges: Vec<f64>,
}

fn highlight_row(width: u32, height: u32) -> Row {
    let poly = poly_sphere();
    let cam = camera();
    let (w, h) = (f64::from(width), f64::from(height));
    let peak = cam.project(highlight_point(&poly), w, h).expect("orthographic");
    let j = (peak.y.floor().max(0.0) as u32).min(height - 1);
    let view_w = match cam.projection {
        Projection::Orthographic { view_height } => view_height * w / h,
        Projection::Perspective { .. } => unreachable!("the camera is orthographic"),
    };
    let v = 0.5 - (f64::from(j) + 0.5) / h;
    let faces: Vec<(u32, f64, Option<usize>)> = (0..width)
        .map(|i| {
            let u = (f64::from(i) + 0.5) / w - 0.5;
            let hit = poly.intersect(&cam.ray(u, v, w / h)).and_then(|hit| hit.patch).map(|p| p.face);
            (i, u * view_w, hit)
        })
        .collect();
    // Pixels within 2 of the silhouette mix in the paper: leave them out.
    let inside =
        |k: usize| (k.saturating_sub(2)..=(k + 2).min(faces.len() - 1)).all(|m| faces[m].2.is_some());
    let xs = (0..faces.len()).filter(|&k| inside(k)).map(|k| (faces[k].0, faces[k].1)).collect();
    let edges = faces
        .windows(2)
        .filter(|p| p[0].2.is_some() && p[1].2.is_some() && p[0].2 != p[1].2)
        .map(|p| (p[0].1 + p[1].1) / 2.0)
        .collect();
    Row { j, xs, edges }
}

/// The grey (red-channel) levels of `image` along `row`.
fn levels(image: &Pixmap, row: &Row) -> Vec<(f64, f64)> {
    let w = image.width() as usize;
    row.xs.iter().map(|&(i, x)| (x, f64::from(image.data()[(row.j as usize * w + i as usize) * 4]))).collect()
}

/// Short marks at both sides of `image` at device row `j`, in `color`.
fn mark_row(c: &mut Canvas, image: Rect, j: u32, color: crate::draw::Color, options: &Options) {
    let y = image.top + (j as f32 + 0.5) / options.scale;
    let stroke = Stroke::new(2.0, color);
    c.line(Point::from_xy(image.left, y), Point::from_xy(image.left + 14.0, y), &stroke);
    c.line(Point::from_xy(image.right - 14.0, y), Point::from_xy(image.right, y), &stroke);
}

fn build(options: &Options) -> Result<Canvas> {
    let side = 250.0;
    let grid = row_grid(3, 36.0);
    let (w, h) = grid.canvas_size(side, side + NOTE_H);
    let mut c = canvas(w, h, options)?;
    let layout = grid.split(w, h);
    let image =
        |k: usize| Rect::from_xywh(layout.panels[k].content.left, layout.panels[k].content.top, side, side);
    let phong = shade_panel(&mut c, layout.panels[0].title, image(0), &PHONG, options)?;
    let gouraud = shade_panel(&mut c, layout.panels[1].title, image(1), &GOURAUD, options)?;
    let row = highlight_row(phong.width(), phong.height());
    let colors = [SERIES[0], SERIES[1]];
    mark_row(&mut c, image(0), row.j, colors[0], options);
    mark_row(&mut c, image(1), row.j, colors[1], options);

    let lang = options.lang;
    let profile = &layout.panels[2];
    panel_title(&mut c, profile.title, PROFILE, options);
    let area = Rect::from_xywh(profile.content.left, profile.content.top, side, side + NOTE_H - 4.0);
    let half_w = row.xs.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    let plot = Plot::new(
        area,
        Axis::linear(-half_w, half_w, PROFILE_X.get(lang)),
        Axis::linear(0.0, 255.0, PROFILE_Y.get(lang)),
    );
    plot.draw_frame(&mut c);
    let edge = Stroke::new(1.0, GREY).dashed(2.0, 3.0);
    for &x in &row.edges {
        plot.polyline(&mut c, &[(x, 0.0), (x, 255.0)], &edge);
    }
    let strokes = colors.map(|col| Stroke::new(2.0, col));
    plot.polyline(&mut c, &levels(&phong, &row), &strokes[0]);
    plot.polyline(&mut c, &levels(&gouraud, &row), &strokes[1]);
    let entries =
        [(PHONG_SHORT.get(lang), strokes[0]), (GOURAUD_SHORT.get(lang), strokes[1]), (EDGES.get(lang), edge)];
    plot.legend(&mut c, &entries, Corner::TopRight);

    let footer = layout.caption.expect("the grid has a footer");
    c.caption(footer, NOTE.get(lang), &note_style(), HAlign::Center);
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lighting::specular_factor;

    /// The highlight's peak (where R = V) is the chosen face's centre direction, and every
    /// vertex of that face is far enough from it to see less than 30 % of the peak: the
    /// situation in which Gouraud shading loses the highlight.
    #[test]
    fn highlight_peaks_mid_face_away_from_vertices() {
        let poly = poly_sphere();
        let V = -camera().forward;
        let f = face_index(&poly, HIGHLIGHT_FACE);
        let L = light_towards_face(&poly, f, V);
        let n = (poly.faces[f].centroid - poly.sphere.center).normalize();
        let peak = specular_factor(SpecularModel::Phong, n, L, V, ALPHA);
        assert!((peak - 1.0).abs() < 1e-12, "peak {peak}");
        assert!((L.length() - 1.0).abs() < 1e-12);
        for &v in &poly.faces[f].vertices {
            let s = specular_factor(SpecularModel::Phong, poly.vertex_normal(v), L, V, ALPHA);
            assert!(s < 0.3, "vertex {v}: specular {s} ≥ 0.3");
        }
    }

    /// The highlight is on the visible, lit upper-left part of the sphere.
    #[test]
    fn highlight_is_upper_left_and_lit() {
        let poly = poly_sphere();
        let cam = camera();
        let f = face_index(&poly, HIGHLIGHT_FACE);
        let n = (poly.faces[f].centroid - poly.sphere.center).normalize();
        assert!(n.dot(-cam.forward) > 0.8);
        assert!(n.dot(cam.right) < 0.0 && n.dot(cam.up) > 0.0);
        let L = light_towards_face(&poly, f, -cam.forward);
        assert!(L.dot(-cam.forward) > 0.3, "light not from the viewer's side: {L}");
    }

    /// The marked row runs through the highlight: the pixel of that row under the
    /// projected peak sees the highlight face, and the row crosses several polygon edges.
    #[test]
    fn highlight_row_crosses_the_highlight_face() {
        let (w, h) = (250u32, 250u32);
        let row = highlight_row(w, h);
        let poly = poly_sphere();
        let cam = camera();
        let peak = cam.project(highlight_point(&poly), f64::from(w), f64::from(h)).unwrap();
        assert!((f64::from(row.j) + 0.5 - peak.y).abs() <= 0.5);
        let u = (peak.x.floor() + 0.5) / f64::from(w) - 0.5;
        let v = 0.5 - (f64::from(row.j) + 0.5) / f64::from(h);
        let hit = poly.intersect(&cam.ray(u, v, 1.0)).and_then(|hit| hit.patch).unwrap();
        assert_eq!(hit.face, face_index(&poly, HIGHLIGHT_FACE));
        assert!(row.edges.len() >= 6, "edges: {:?}", row.edges);
        assert!(row.xs.len() > 150);
    }
}
