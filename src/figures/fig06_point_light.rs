//! Figure 6: a point light. A floor lit by one lamp at height h, rendered in perspective,
//! with rays drawn from the lamp (placed at the light's projected position) to points of
//! the floor. Beside it, along the dashed line through the lamp's foot, the two factors
//! the lecture's formula I = I_0·f_att(d)·max(0, N·L) multiplies: the radial attenuation
//! f_att(d) = 1/(a0 + a1·d + a2·d²) and N·L = cos φ = h/d, and their product, the shape of
//! the light pool. Pure diffuse floor, so the rendered brightness is exactly that product
//! (plus the dim ambient term).

use super::common::{
    COLOR_L, COLOR_N, GREY, INK, SERIES, draw_render, floor_camera, label_style, legend_height, legend_strip,
    note_style, two_panels,
};
use super::common::{Projector, tag};
use super::diagram::label_beyond;
use super::{Figure, Options, Tr, tr};
use crate::camera::Camera;
use crate::draw::{Anchor, ArrowStyle, Axis, Canvas, Plot, Point, Rect, Stroke};
use crate::error::Result;
use crate::lighting::{Attenuation, Emitter, Light, Material, Rgb, SpecularModel};
use crate::scene::{Object, Scene, Shading};
use crate::surface::{HeightKind, Heightfield, Surface};
use glam::{DVec2, DVec3};

/// The figure.
pub const FIGURE: Figure = Figure {
    id: "fig06-point-light",
    number: 6,
    caption: tr("A point light source", "Точечный ИС"),
    not_computed: None,
    build,
};

const RENDER_TITLE: Tr = tr("One point light over a floor", "Один точечный ИС над полом");
const PLOT_TITLE: Tr = tr("Along the dashed line", "Вдоль штриховой линии");
const POSITION: Tr = tr("position $x$ on the floor", "положение $x$ на полу");
const FACTOR: Tr = tr("factor", "множитель");
const NOTE: Tr = tr(
    "$I = k_a I_a + k_d I_0 f_{\\text{att}}(d) max(0, N·L)$, $N·L = cos φ = h/d$",
    "$I = k_a I_a + k_d I_0 f_{\\text{att}}(d) max(0, N·L)$, $N·L = cos φ = h/d$",
);
const PRODUCT: Tr = tr("$f_{\\text{att}}(d) · N·L$: the shading", "$f_{\\text{att}}(d) · N·L$: яркость");

/// The lamp's position: h = 1.6 above the floor.
pub const LIGHT: DVec3 = DVec3::new(0.0, 1.0, 1.6);
/// The lamp's attenuation, 1/(1 + 0.1d + 0.06d²).
pub const ATTENUATION: Attenuation = Attenuation { a0: 1.0, a1: 0.1, a2: 0.06 };
/// Half the length of the profile line, either side of the lamp's foot.
const HALF_LINE: f64 = 5.0;

const RENDER: (f32, f32) = (520.0, 340.0);
const PLOT: (f32, f32) = (360.0, 340.0);
const SAMPLES: u32 = 2;
/// Where the drawn rays land: on a circle of this radius about the lamp's foot, at these
/// angles from +x (the first on the profile line; the others on its near side, towards the
/// camera, where the rays read as reaching down to the floor).
const RAY_RADIUS: f64 = 3.0;
const RAY_DEGREES: [f64; 6] = [0.0, 180.0, -30.0, -150.0, -60.0, -120.0];
/// World radius of the arc marking φ.
const ARC_RADIUS: f64 = 0.6;
/// World length of the drawn normal.
const NORMAL_LENGTH: f64 = 1.1;
/// Drawn size of the lamp icon.
const LAMP_SIZE: f32 = 34.0;

fn camera() -> Camera {
    floor_camera(DVec3::new(0.0, -7.5, 6.5), DVec3::new(0.0, 1.2, 0.3), 42.0)
}

/// The figure's scene: a matte warm-grey floor (z = 0, large enough to fill the view), a dim
/// ambient term and the lamp.
#[must_use]
pub fn scene() -> Scene {
    let k_d = Rgb::new(0.8, 0.78, 0.74);
    let material = Material { k_a: k_d, k_d, k_s: Rgb::ZERO, alpha: 1.0, ..Material::default() };
    let floor = Heightfield::new(HeightKind::Plane, 0.0, DVec2::new(-100.0, -20.0), DVec2::new(100.0, 200.0));
    Scene {
        model: SpecularModel::Phong,
        ambient: Rgb::splat(0.07),
        background: Rgb::splat(0.02),
        camera: camera(),
        objects: vec![Object { surface: Surface::Heightfield(floor), material, shading: Shading::Phong }],
        lights: vec![Light {
            intensity: Rgb::new(1.3, 1.18, 1.0),
            emitter: Emitter::Point { position: LIGHT, attenuation: ATTENUATION },
        }],
        ..Scene::default()
    }
}

/// The floor point below the lamp.
fn foot() -> DVec3 {
    DVec3::new(LIGHT.x, LIGHT.y, 0.0)
}

/// N·L at the floor point `p` (N = +z).
fn n_dot_l(p: DVec3) -> f64 {
    (LIGHT - p).normalize().z
}

/// The factors at signed distance x from the foot along the profile line.
fn profile(x: f64) -> (f64, f64) {
    let p = foot() + DVec3::X * x;
    (ATTENUATION.factor((LIGHT - p).length()), n_dot_l(p))
}

/// The floor points the drawn rays go to, the first on the profile line (+x).
fn ray_targets() -> Vec<DVec3> {
    RAY_DEGREES
        .iter()
        .map(|deg| {
            let a = deg.to_radians();
            foot() + RAY_RADIUS * DVec3::new(a.cos(), a.sin(), 0.0)
        })
        .collect()
}

/// The arc marking φ at the floor point `p`, in the world: `n + 1` points at
/// [`ARC_RADIUS`] from `p` in the plane of N and L, from N round to L.
fn phi_arc(p: DVec3, n: usize) -> Vec<DVec3> {
    let l = (LIGHT - p).normalize();
    // The unit vector in that plane perpendicular to N = +z, on L's side.
    let across = (l - l.z * DVec3::Z).normalize();
    let phi = l.z.acos();
    (0..=n)
        .map(|i| {
            let a = phi * i as f64 / n as f64;
            p + ARC_RADIUS * (a.cos() * DVec3::Z + a.sin() * across)
        })
        .collect()
}

fn build(options: &Options) -> Result<Canvas> {
    let note_h = 46.0;
    let (mut c, left, right) = two_panels(RENDER, PLOT, [RENDER_TITLE, PLOT_TITLE], note_h, options)?;
    let scene = scene();
    draw_render(&mut c, &scene, left, SAMPLES, options)?;
    overlay(&mut c, &Projector::new(&scene, left, options));
    let note = Rect::from_xywh(left.left, left.bottom, left.width(), 34.0);
    c.text(note.center(), NOTE.get(options.lang), &note_style().with_color(INK), Anchor::CENTER);
    plot(&mut c, right, Rect::from_xywh(right.left, right.bottom, right.width(), note_h), options);
    Ok(c)
}

/// The dashed profile line, the rays, h and d, and the lamp on top.
fn overlay(c: &mut Canvas, proj: &Projector) {
    let (lamp, base) = (proj.at(LIGHT), proj.at(foot()));
    let line = Stroke::new(1.5, SERIES[0]).dashed(7.0, 5.0);
    c.line(proj.at(foot() - DVec3::X * HALF_LINE), proj.at(foot() + DVec3::X * HALF_LINE), &line);
    let helper = Stroke::new(1.2, GREY).dashed(4.0, 3.0);
    c.line(lamp, base, &helper);
    c.circle(base, 2.5, Some(INK), None);
    let h_at = proj.at(LIGHT * DVec3::new(1.0, 1.0, 0.41));
    tag(c, Point::from_xy(h_at.x - 6.0, h_at.y + 8.0), "$h$", INK, Anchor::MIDDLE_RIGHT);
    let style = ArrowStyle::new(1.8, COLOR_L);
    for target in ray_targets() {
        c.arrow(ray_start(lamp, proj.at(target)), proj.at(target), &style);
    }
    // The first ray runs along the profile line: its length d.
    let p = ray_targets()[0];
    let mid = proj.at((LIGHT + p) / 2.0);
    tag(c, Point::from_xy(mid.x + 8.0, mid.y - 8.0), "$d$", INK, Anchor::MIDDLE_LEFT);
    // N at that point and the angle φ to the lamp.
    let (at, n_tip) = (proj.at(p), proj.at(p + DVec3::Z * NORMAL_LENGTH));
    c.arrow(at, n_tip, &ArrowStyle::new(2.0, COLOR_N));
    tag(c, Point::from_xy(n_tip.x + 6.0, n_tip.y + 2.0), "$N$", COLOR_N, Anchor::MIDDLE_LEFT);
    // The arc is drawn in the world, so it spans the true angle φ, seen in perspective.
    let arc = phi_arc(p, 32);
    let drawn: Vec<Point> = arc.iter().map(|&q| proj.at(q)).collect();
    c.polyline(&drawn, &Stroke::new(1.2, INK));
    let mid = drawn[drawn.len() / 2];
    let out = DVec3::new(f64::from(mid.x - at.x), f64::from(at.y - mid.y), 0.0);
    label_beyond(c, mid, out, "$φ$", &label_style());
    c.lamp(lamp, LAMP_SIZE);
}

/// Where a ray towards `to` leaves the lamp's glass.
fn ray_start(lamp: Point, to: Point) -> Point {
    let (dx, dy) = (to.x - lamp.x, to.y - lamp.y);
    let len = (dx * dx + dy * dy).sqrt().max(1e-6);
    let r = 0.4 * LAMP_SIZE;
    Point::from_xy(lamp.x + dx / len * r, lamp.y + dy / len * r)
}

fn plot(c: &mut Canvas, area: Rect, legend: Rect, options: &Options) {
    let lang = options.lang;
    let plot = Plot::new(
        area,
        Axis::linear(-HALF_LINE, HALF_LINE, POSITION.get(lang)),
        Axis::linear(0.0, 1.0, FACTOR.get(lang)),
    );
    plot.draw_frame(c);
    let strokes = [Stroke::new(2.0, SERIES[1]), Stroke::new(2.0, SERIES[2]), Stroke::new(2.8, INK)];
    plot.curve(c, &|x| profile(x).0, &strokes[0]);
    plot.curve(c, &|x| profile(x).1, &strokes[1]);
    plot.curve(c, &|x| profile(x).0 * profile(x).1, &strokes[2]);
    let entries = [
        ("$f_{\\text{att}}(d)$".to_owned(), strokes[0]),
        ("$N·L = h/d$".to_owned(), strokes[1]),
        (PRODUCT.get(lang).to_owned(), strokes[2]),
    ];
    // Two rows in the plot's width: the factors, then their product.
    let h = legend_height(&entries, legend.width());
    legend_strip(c, Rect::from_xywh(legend.left, legend.top + 1.0, legend.width(), h), &entries);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::{Layer, render_linear};

    #[test]
    fn the_rendered_floor_is_ambient_plus_the_plotted_product() {
        let mut scene = scene();
        scene.image.width = 64;
        scene.image.height = 40;
        let image = &render_linear(&scene, &[Layer::Total]).unwrap()[0];
        let aspect = 64.0 / 40.0;
        for (i, j) in [(32, 30), (10, 25), (50, 35), (20, 12)] {
            let (u, v) = crate::camera::sample_uv(i, j, 0, 0, 1, 64, 40);
            let hit = scene.objects[0].surface.intersect(&scene.camera.ray(u, v, aspect)).unwrap();
            let d = (LIGHT - hit.point).length();
            let k = scene.objects[0].material.k_d;
            let want = k * scene.ambient
                + k * scene.lights[0].intensity * ATTENUATION.factor(d) * n_dot_l(hit.point);
            let got = image.pixels[(j * 64 + i) as usize];
            assert!((got - want).length() < 1e-9, "pixel ({i}, {j}): {got} vs {want}");
        }
    }

    #[test]
    fn nothing_is_blown_out() {
        // The brightest point is below the lamp: N·L = 1, d = h.
        let scene = scene();
        let k = scene.objects[0].material.k_d;
        let peak = k * scene.ambient + k * scene.lights[0].intensity * ATTENUATION.factor(LIGHT.z);
        assert!(peak.max_element() < 0.95, "{peak}");
        let (f, n) = profile(0.0);
        assert!((n - 1.0).abs() < 1e-12 && (f - ATTENUATION.factor(1.6)).abs() < 1e-12);
        // N·L = h/d along the line.
        let (_, n) = profile(3.0);
        assert!((n - 1.6 / (1.6f64 * 1.6 + 9.0).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn rays_end_on_the_floor_points_and_the_lamp_sits_at_the_light() {
        let options = Options::default();
        let c = build(&options).unwrap();
        let scene = scene();
        let left = Rect::from_xywh(12.0, 42.0, RENDER.0, RENDER.1);
        let proj = Projector::new(&scene, left, &options);
        for target in ray_targets() {
            let tip = proj.at(target);
            let found = c.drawn().iter().any(|d| {
                matches!(d, crate::draw::Drawn::Arrow { tip: t, .. } if (t.x - tip.x).abs() < 1e-3 && (t.y - tip.y).abs() < 1e-3)
            });
            assert!(found && left.contains(tip), "no ray ends at {tip:?}");
        }
        // Every ray points away from the lamp's projected position.
        let lamp = proj.at(LIGHT);
        let tips: Vec<Point> = ray_targets().iter().map(|&p| proj.at(p)).collect();
        assert!(left.inset(LAMP_SIZE).contains(lamp));
        for end in [-HALF_LINE, HALF_LINE] {
            assert!(left.contains(proj.at(foot() + DVec3::X * end)), "the profile line leaves the render");
        }
        for d in c.drawn() {
            if let crate::draw::Drawn::Arrow { tail, tip, .. } = d
                && tips.iter().any(|t| (t.x - tip.x).abs() < 1e-3 && (t.y - tip.y).abs() < 1e-3)
            {
                let (ax, ay) = (tail.x - lamp.x, tail.y - lamp.y);
                let (bx, by) = (tip.x - lamp.x, tip.y - lamp.y);
                assert!((ax * by - ay * bx).abs() < 1e-2 * (bx * bx + by * by).sqrt(), "not radial");
            }
        }
    }

    /// Casts the canvas point `q` of the render in `left` back onto the vertical plane
    /// y = `plane_y`.
    fn unproject(q: Point, left: Rect, options: &Options, plane_y: f64) -> DVec3 {
        let (w, h) = super::super::common::device_size(left, options);
        let u = f64::from((q.x - left.left) / left.width()) - 0.5;
        let v = 0.5 - f64::from((q.y - left.top) / left.height());
        let ray = scene().camera.ray(u, v, f64::from(w) / f64::from(h));
        ray.at((plane_y - ray.origin.y) / ray.dir.y)
    }

    #[test]
    fn the_drawn_phi_is_the_true_angle_between_n_and_l() {
        let options = Options::default();
        let left = Rect::from_xywh(12.0, 42.0, RENDER.0, RENDER.1);
        let proj = Projector::new(&scene(), left, &options);
        let p = ray_targets()[0];
        let (h, d) = (LIGHT.z, (LIGHT - p).length());
        let arc = phi_arc(p, 32);
        // The arc lies in the vertical plane through p and the lamp: recover the drawn
        // points from the canvas there and measure the angle they span at p.
        let ends = [arc[0], arc[arc.len() - 1]].map(|q| unproject(proj.at(q), left, &options, p.y) - p);
        let drawn = ends[0].angle_between(ends[1]).to_degrees();
        let want = (h / d).acos().to_degrees();
        assert!((drawn - want).abs() < 1.0, "drawn φ = {drawn}°, acos(h/d) = {want}°");
        assert!(ends[0].normalize().z > 0.9999, "the arc starts along N");
        assert!(ends[1].normalize().dot((LIGHT - p).normalize()) > 0.9999, "the arc ends along L");
        // The figure draws exactly that arc.
        let c = build(&options).unwrap();
        let pts: Vec<Point> = arc.iter().map(|&q| proj.at(q)).collect();
        let bbox = Rect::from_points(pts).unwrap();
        let found = c.drawn().iter().any(|x| {
            let b = x.bounds();
            matches!(x, crate::draw::Drawn::Shape { .. })
                && (b.left - bbox.left).abs() < 1.0
                && (b.right - bbox.right).abs() < 1.0
                && (b.top - bbox.top).abs() < 1.0
                && (b.bottom - bbox.bottom).abs() < 1.0
        });
        assert!(found, "no polyline over the arc's points {bbox:?}");
    }

    #[test]
    fn every_ray_goes_down_the_screen_to_the_floor() {
        // The targets are on the near side of the lamp: each ray's tip is below the lamp on
        // screen by a good part of its length, not drawn near the horizon's height.
        let options = Options::default();
        let left = Rect::from_xywh(12.0, 42.0, RENDER.0, RENDER.1);
        let proj = Projector::new(&scene(), left, &options);
        let lamp = proj.at(LIGHT);
        for t in ray_targets() {
            assert!(t.y <= foot().y + 1e-12, "{t} is behind the lamp");
            let tip = proj.at(t);
            assert!(tip.y - lamp.y > 30.0, "the ray to {t} ends at {tip:?}, barely below the lamp");
        }
    }
}
