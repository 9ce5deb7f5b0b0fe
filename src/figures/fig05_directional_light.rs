//! Figure 5: a directional light. Gentle Gaussian bumps lit by one light at infinity,
//! rendered in perspective; parallel arrows along the light's direction land on lit points
//! of the surface (their world end points projected with the render's camera), and at two
//! points the normal N shows why one faces the light (N·L near 1) and one does not
//! (N·L < 0: ambient only). No specular term: I = k_a·I_a + k_d·I_0·max(0, N·L).

use super::common::{
    COLOR_L, COLOR_N, Projector, canvas, draw_render, floor_camera, note_style, panel_title, tag,
};
use super::{Figure, Options, Tr, tr};
use crate::camera::Camera;
use crate::draw::{Anchor, ArrowStyle, Canvas, Color, Point, Rect, Stroke};
use crate::error::Result;
use crate::lighting::{Emitter, Light, Material, Rgb, SpecularModel};
use crate::scene::{Object, Scene, Shading};
use crate::surface::{Bump, HeightKind, Heightfield, Surface};
use glam::{DVec2, DVec3};

/// The figure.
pub const FIGURE: Figure = Figure {
    id: "fig05-directional-light",
    number: 5,
    caption: tr("A directional light source", "Источник направленного света"),
    not_computed: None,
    build,
};

const TITLE: Tr = tr(
    "Parallel rays: the same direction $L$ at every point",
    "Параллельные лучи: одно направление $L$ во всех точках",
);
const FORMULA: Tr = tr(
    "$I = k_a I_a + k_d I_0 max(0, N·L)$: the shading follows the slopes, not the distance",
    "$I = k_a I_a + k_d I_0 max(0, N·L)$: яркость зависит от наклона, а не от расстояния",
);
const RAYS: Tr = tr("rays from infinity", "лучи из бесконечности");
const AWAY: Tr = tr("$N·L < 0$: $k_a I_a$ only", "$N·L < 0$: только $k_a I_a$");

/// Size of the rendered panel, logical units.
const PANEL: (f32, f32) = (560.0, 340.0);
/// Supersamples per axis.
const SAMPLES: u32 = 2;

/// The way the light travels (towards +x, a little towards the viewer, downwards): it
/// comes from the upper left and behind, 35° above the horizon, low enough for the slopes
/// to tell.
pub fn light_direction() -> DVec3 {
    let (elevation, azimuth) = (35f64.to_radians(), -22f64.to_radians());
    DVec3::new(elevation.cos() * azimuth.cos(), elevation.cos() * azimuth.sin(), -elevation.sin())
}

/// The bumps: gentle (slopes up to about 45°), one of them a dimple.
fn heightfield() -> Heightfield {
    let b = |x, y, height, width| Bump { center: DVec2::new(x, y), height, width };
    let bumps = vec![
        b(-2.2, 0.9, 0.95, 0.7),
        b(0.5, -0.3, 1.15, 0.8),
        b(2.6, 1.9, 0.8, 0.6),
        b(-0.6, 3.2, 0.9, 0.75),
        b(1.9, -2.0, -0.35, 0.6),
    ];
    Heightfield::new(HeightKind::Bumps(bumps), 0.0, DVec2::new(-7.0, -4.5), DVec2::new(7.0, 9.0))
}

fn camera() -> Camera {
    floor_camera(DVec3::new(0.3, -8.2, 4.6), DVec3::new(0.2, 0.9, 0.2), 36.0)
}

/// The figure's scene: matte blue-grey clay under one directional light and a moderate
/// ambient term, so faces turned away stay readable.
#[must_use]
pub fn scene() -> Scene {
    let k = Rgb::new(0.46, 0.56, 0.64);
    let material = Material { k_a: k, k_d: k, k_s: Rgb::ZERO, alpha: 1.0, ..Material::default() };
    Scene {
        model: SpecularModel::Phong,
        ambient: Rgb::splat(0.22),
        background: Rgb::new(0.86, 0.9, 0.96),
        camera: camera(),
        objects: vec![Object {
            surface: Surface::Heightfield(heightfield()),
            material,
            shading: Shading::Phong,
        }],
        lights: vec![Light {
            intensity: Rgb::splat(1.05),
            emitter: Emitter::Directional { direction: light_direction() },
        }],
        ..Scene::default()
    }
}

/// Where the arrows land (xy; z is the surface's height there).
const TARGETS: [(f64, f64); 6] =
    [(-2.9, 0.5), (-1.6, -2.3), (0.3, -2.9), (0.9, 2.6), (3.8, 4.2), (3.6, -2.4)];
/// World length of an arrow.
const ARROW_LENGTH: f64 = 2.2;
/// Where the normals are drawn: a face turned to the light and one turned away.
const LIT: (f64, f64) = (-0.24, 0.0);
const AWAY_POINT: (f64, f64) = (1.24, -0.6);
/// World length of a normal.
const NORMAL_LENGTH: f64 = 1.0;

/// A point of the surface above (x, y).
fn on_surface(hf: &Heightfield, (x, y): (f64, f64)) -> DVec3 {
    let p = DVec2::new(x, y);
    p.extend(hf.height(p))
}

/// The arrows' world start and end points: parallel, along the light's direction.
fn rays(hf: &Heightfield) -> Vec<(DVec3, DVec3)> {
    TARGETS.iter().map(|&t| on_surface(hf, t)).map(|p| (p - ARROW_LENGTH * light_direction(), p)).collect()
}

fn build(options: &Options) -> Result<Canvas> {
    let (margin, title_h, note_h) = (12.0, 30.0, 30.0);
    let (w, h) = (PANEL.0 + 2.0 * margin, PANEL.1 + title_h + note_h + 2.0 * margin);
    let mut c = canvas(w, h, options)?;
    let lang = options.lang;
    let title = Rect::from_xywh(margin, margin, PANEL.0, title_h);
    let panel = Rect::from_xywh(margin, margin + title_h, PANEL.0, PANEL.1);
    panel_title(&mut c, title, TITLE, options);
    let scene = scene();
    draw_render(&mut c, &scene, panel, SAMPLES, options)?;

    let Surface::Heightfield(hf) = &scene.objects[0].surface else {
        unreachable!("the scene is one heightfield")
    };
    let proj = Projector::new(&scene, panel, options);
    let ray_style = ArrowStyle::new(2.0, COLOR_L);
    let segments = rays(hf);
    for (a, b) in &segments {
        c.arrow(proj.at(*a), proj.at(*b), &ray_style);
    }
    // Name the rays beside the first arrow's tail.
    let tail = proj.at(segments[0].0);
    tag(&mut c, Point::from_xy(tail.x + 4.0, tail.y - 12.0), RAYS.get(lang), COLOR_L, Anchor::MIDDLE_LEFT);

    let lit = normal_at(&mut c, hf, &proj, LIT);
    let top = proj.at(on_surface(hf, LIT) + NORMAL_LENGTH * hf.normal(DVec2::from(LIT)));
    tag(
        &mut c,
        Point::from_xy(top.x - 6.0, top.y),
        &format!("$N·L = {lit:.2}$"),
        COLOR_N,
        Anchor::MIDDLE_RIGHT,
    );
    normal_at(&mut c, hf, &proj, AWAY_POINT);
    let top = proj.at(on_surface(hf, AWAY_POINT) + NORMAL_LENGTH * hf.normal(DVec2::from(AWAY_POINT)));
    tag(&mut c, Point::from_xy(top.x + 6.0, top.y), AWAY.get(lang), COLOR_N, Anchor::MIDDLE_LEFT);

    let note_at = Point::from_xy(w / 2.0, panel.bottom + note_h / 2.0 + 2.0);
    c.text(note_at, FORMULA.get(lang), &note_style().with_color(super::common::INK), Anchor::CENTER);
    Ok(c)
}

/// Draws the normal at (x, y) with a dot at its foot; returns N·L there.
fn normal_at(c: &mut Canvas, hf: &Heightfield, proj: &Projector, xy: (f64, f64)) -> f64 {
    let foot = on_surface(hf, xy);
    let n = hf.normal(DVec2::from(xy));
    let (a, b) = (proj.at(foot), proj.at(foot + NORMAL_LENGTH * n));
    c.arrow(a, b, &ArrowStyle::new(2.0, COLOR_N));
    c.circle(a, 3.0, Some(COLOR_N), Some(&Stroke::new(1.0, Color::WHITE)));
    n.dot(-light_direction())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::surface::Ray;

    #[test]
    fn arrows_are_parallel_and_land_on_lit_visible_points() {
        let scene = scene();
        let Surface::Heightfield(hf) = &scene.objects[0].surface else { unreachable!() };
        let l = -light_direction();
        for (start, end) in rays(hf) {
            // Parallel to the light, ending on the surface.
            assert!(((start - end).normalize() - l).length() < 1e-12);
            assert!((end.z - hf.height(end.truncate())).abs() < 1e-12);
            // Lit: the surface faces the light and nothing stands between (no cast shadow).
            assert!(hf.normal(end.truncate()).dot(l) > 0.2, "{end}");
            let towards_light = Ray { origin: end + 1e-6 * l, dir: l };
            assert!(hf.intersect(&towards_light).is_none(), "shadowed at {end}");
            // Visible: the camera's ray to the tip hits the surface there.
            let cam = scene.camera;
            let dir = (end - cam.eye).normalize();
            let hit = hf.intersect(&Ray { origin: cam.eye, dir }).expect("visible");
            assert!((hit.point - end).length() < 1e-6, "the tip at {end} is hidden");
        }
    }

    #[test]
    fn the_normals_face_towards_and_away_from_the_light() {
        let hf = heightfield();
        let l = -light_direction();
        assert!(hf.normal(DVec2::from(LIT)).dot(l) > 0.9);
        assert!(hf.normal(DVec2::from(AWAY_POINT)).dot(l) < 0.0);
    }

    #[test]
    fn arrows_end_at_the_projected_points() {
        let options = Options::default();
        let c = build(&options).unwrap();
        let scene = scene();
        let Surface::Heightfield(hf) = &scene.objects[0].surface else { unreachable!() };
        let panel = Rect::from_xywh(12.0, 42.0, PANEL.0, PANEL.1);
        let proj = Projector::new(&scene, panel, &options);
        for (_, end) in rays(hf) {
            let tip = proj.at(end);
            let found = c.drawn().iter().any(|d| {
                matches!(d, crate::draw::Drawn::Arrow { tip: t, .. } if (t.x - tip.x).abs() < 1e-3 && (t.y - tip.y).abs() < 1e-3)
            });
            assert!(found, "no arrow ends at {tip:?}");
            assert!(panel.contains(tip));
        }
        for (start, _) in rays(hf) {
            assert!(panel.inset(4.0).contains(proj.at(start)), "{:?} starts outside", proj.at(start));
        }
    }
}
