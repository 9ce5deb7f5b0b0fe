//! Figure 7: spot lights. Three coloured spots with different focus α and outer angle
//! θ_outer shine straight down on a matte floor; where they overlap their colours add. Over
//! the render each spot's cone is outlined: the circle where the floor meets the cone
//! θ = θ_outer (dashed) and the cone's two silhouette lines from the lamp, all projected with
//! the render's camera. Beside it, one spot in side view: the axis D, the outer angle
//! θ_outer, a ray at angle θ, and the lobe cos^α θ cut off at θ_outer.

use super::common::{GREY, INK, draw_render, floor_camera, label_style, note_style, rgb, two_panels};
use super::common::{Projector, tag};
use super::{Figure, Options, Tr, tr};
use crate::camera::Camera;
use crate::draw::{Anchor, AngleStyle, ArrowStyle, Canvas, Color, Point, Rect, Stroke};
use crate::error::Result;
use crate::lighting::{Attenuation, Emitter, Light, Material, Rgb, SpecularModel, SpotCone};
use crate::scene::{Object, Scene, Shading};
use crate::surface::{HeightKind, Heightfield, Surface};
use glam::{DVec2, DVec3};
use std::f64::consts::TAU;

/// The figure.
pub const FIGURE: Figure = Figure {
    id: "fig07-spotlights",
    number: 7,
    caption: tr("Spotlights", "Прожекторы"),
    not_computed: None,
    build,
};

const RENDER_TITLE: Tr =
    tr("Three spots: colours add where they overlap", "Три прожектора: цвета складываются");
const SIDE_TITLE: Tr = tr("One spot from the side", "Прожектор сбоку");
const RENDER_NOTE: Tr = tr(
    "dashed: where $θ = θ_{\\text{outer}}$ meets the floor",
    "штрихи: где конус $θ = θ_{\\text{outer}}$ встречает пол",
);
const SIDE_NOTE: Tr = tr(
    "$f_{\\text{spot}} = cos^α θ$ if $θ < θ_{\\text{outer}}$, else $0$",
    "$f_{\\text{spot}} = cos^α θ$ при $θ < θ_{\\text{outer}}$, иначе $0$",
);
const LOBE: Tr = tr("$cos^α θ$", "$cos^α θ$");
const FLOOR: Tr = tr("floor", "пол");

/// One spot: where it is, its focus and outer angle, and its colour.
pub struct Spot {
    /// The lamp's position; the axis D points straight down.
    pub position: DVec3,
    /// α, the focus exponent.
    pub alpha: f64,
    /// θ_outer in degrees.
    pub outer_deg: f64,
    /// I_j, linear RGB.
    pub intensity: [f64; 3],
    /// The outline and label colour.
    pub color: Color,
}

/// The three spots: soft and wide, medium, narrow and focused.
pub const SPOTS: [Spot; 3] = [
    Spot {
        position: DVec3::new(-1.35, 0.0, 3.2),
        alpha: 1.0,
        outer_deg: 32.0,
        intensity: [1.05, 0.1, 0.06],
        color: rgb(230, 60, 50),
    },
    Spot {
        position: DVec3::new(1.35, 0.0, 3.2),
        alpha: 8.0,
        outer_deg: 28.0,
        intensity: [0.08, 0.95, 0.12],
        color: rgb(60, 190, 60),
    },
    Spot {
        position: DVec3::new(0.0, 2.3, 3.2),
        alpha: 20.0,
        outer_deg: 20.0,
        intensity: [0.08, 0.25, 1.25],
        color: rgb(70, 130, 255),
    },
];
/// The spot shown from the side (index into [`SPOTS`]).
const SIDE_SPOT: usize = 1;
/// The angle θ of the ray drawn in the side view, degrees.
const SIDE_RAY_DEG: f64 = 16.0;

const RENDER: (f32, f32) = (520.0, 340.0);
const SIDE: (f32, f32) = (300.0, 340.0);
const SAMPLES: u32 = 2;

fn camera() -> Camera {
    floor_camera(DVec3::new(0.0, -7.6, 6.4), DVec3::new(0.0, 0.9, 1.0), 40.0)
}

impl Spot {
    /// D, straight down.
    fn axis() -> DVec3 {
        -DVec3::Z
    }

    fn cone(&self) -> SpotCone {
        SpotCone::new(Spot::axis(), self.alpha, self.outer_deg.to_radians()).expect("unit axis")
    }

    fn light(&self) -> Light {
        let [r, g, b] = self.intensity;
        Light {
            intensity: Rgb::new(r, g, b),
            emitter: Emitter::Spot {
                position: self.position,
                attenuation: Attenuation::default(),
                cone: self.cone(),
            },
        }
    }

    /// The circle where the cone θ = θ_outer meets the floor z = 0, as `n` points.
    fn outline(&self, n: usize) -> Vec<DVec3> {
        let radius = self.position.z * self.outer_deg.to_radians().tan();
        let foot = DVec3::new(self.position.x, self.position.y, 0.0);
        (0..n)
            .map(|i| {
                let a = TAU * i as f64 / n as f64;
                foot + radius * DVec3::new(a.cos(), a.sin(), 0.0)
            })
            .collect()
    }

    /// "α = …, θ_outer = …°".
    fn label(&self) -> String {
        format!("$α = {}$, $θ_{{\\text{{outer}}}} = {}°$", self.alpha, self.outer_deg)
    }
}

/// The figure's scene: a matte grey floor under the three spots and a dim ambient term.
#[must_use]
pub fn scene() -> Scene {
    let k_d = Rgb::splat(0.75);
    let material = Material { k_a: k_d, k_d, k_s: Rgb::ZERO, alpha: 1.0, ..Material::default() };
    let floor = Heightfield::new(HeightKind::Plane, 0.0, DVec2::new(-100.0, -20.0), DVec2::new(100.0, 200.0));
    Scene {
        model: SpecularModel::Phong,
        ambient: Rgb::splat(0.06),
        background: Rgb::splat(0.02),
        camera: camera(),
        objects: vec![Object { surface: Surface::Heightfield(floor), material, shading: Shading::Phong }],
        lights: SPOTS.iter().map(Spot::light).collect(),
        ..Scene::default()
    }
}

fn build(options: &Options) -> Result<Canvas> {
    let note_h = 34.0;
    let (mut c, left, right) = two_panels(RENDER, SIDE, [RENDER_TITLE, SIDE_TITLE], note_h, options)?;
    let scene = scene();
    draw_render(&mut c, &scene, left, SAMPLES, options)?;
    let proj = Projector::new(&scene, left, options);
    for (i, spot) in SPOTS.iter().enumerate() {
        outline(&mut c, &proj, spot, i);
    }
    let lang = options.lang;
    let note = |r: Rect| Point::from_xy(r.center().x, r.bottom + note_h / 2.0);
    c.text(note(left), RENDER_NOTE.get(lang), &note_style().with_color(INK), Anchor::CENTER);
    side_view(&mut c, right, &SPOTS[SIDE_SPOT], options);
    c.text(note(right), SIDE_NOTE.get(lang), &note_style().with_color(INK), Anchor::CENTER);
    Ok(c)
}

/// The cone's outline on the render: the dashed circle θ = θ_outer on the floor, the two
/// silhouette lines from the lamp, the lamp and its label.
fn outline(c: &mut Canvas, proj: &Projector, spot: &Spot, index: usize) {
    let ring: Vec<Point> = spot.outline(180).iter().map(|&p| proj.at(p)).collect();
    let lamp = proj.at(spot.position);
    let edge = Stroke::new(1.3, Color::from_rgba8(255, 255, 255, 200));
    let mut closed = ring.clone();
    closed.push(ring[0]);
    c.polyline(&closed, &edge.dashed(5.0, 4.0));
    if let Some((a, b)) = tangents(lamp, &ring) {
        let line = Stroke::new(1.0, Color::from_rgba8(255, 255, 255, 150));
        c.line(lamp, ring[a], &line);
        c.line(lamp, ring[b], &line);
    }
    c.circle(lamp, 6.0, Some(spot.color), Some(&Stroke::new(1.5, Color::WHITE)));
    let (at, anchor) = match index {
        0 => (Point::from_xy(lamp.x - 10.0, lamp.y), Anchor::MIDDLE_RIGHT),
        1 => (Point::from_xy(lamp.x + 10.0, lamp.y), Anchor::MIDDLE_LEFT),
        _ => (Point::from_xy(lamp.x, lamp.y - 16.0), Anchor::CENTER),
    };
    tag(c, at, &spot.label(), INK, anchor);
}

/// The indices of the two points of a closed convex outline `ring` (seen from outside)
/// where the lines from `apex` touch it: the extreme directions as seen from the apex.
/// `None` when the apex lies inside.
fn tangents(apex: Point, ring: &[Point]) -> Option<(usize, usize)> {
    let n = ring.len() as f32;
    let centre = ring.iter().fold((0.0, 0.0), |(x, y), p| (x + p.x / n, y + p.y / n));
    let base = (centre.1 - apex.y).atan2(centre.0 - apex.x);
    let angle = |p: &Point| {
        let a = (p.y - apex.y).atan2(p.x - apex.x) - base;
        (a + std::f32::consts::PI).rem_euclid(std::f32::consts::TAU) - std::f32::consts::PI
    };
    let (mut lo, mut hi) = (0, 0);
    for (i, p) in ring.iter().enumerate() {
        if angle(p) < angle(&ring[lo]) {
            lo = i;
        }
        if angle(p) > angle(&ring[hi]) {
            hi = i;
        }
    }
    let spread = angle(&ring[hi]) - angle(&ring[lo]);
    (spread < std::f32::consts::PI * 0.98).then_some((lo, hi))
}

/// The side view's points, in canvas units.
#[derive(Clone, Copy, Debug)]
struct SideView {
    apex: Point,
    /// Height of the lamp above the floor line.
    height: f32,
}

impl SideView {
    fn in_rect(area: Rect) -> SideView {
        SideView { apex: Point::from_xy(area.center().x, area.top + 40.0), height: area.height() - 90.0 }
    }

    /// The point at angle θ from the axis (positive to the right) and distance r.
    fn at(&self, theta: f64, r: f32) -> Point {
        let (s, c) = (theta.sin() as f32, theta.cos() as f32);
        Point::from_xy(self.apex.x + r * s, self.apex.y + r * c)
    }

    /// Where the ray at angle θ meets the floor.
    fn on_floor(&self, theta: f64) -> Point {
        self.at(theta, self.height / theta.cos() as f32)
    }

    /// The math-sense screen angle of the direction at θ from the (downward) axis.
    fn screen_angle(theta: f64) -> f32 {
        (-std::f64::consts::FRAC_PI_2 + theta) as f32
    }
}

/// The side view's lobe fill: the spot's colour, light.
fn tint(color: Color) -> Color {
    let mut t = color;
    t.set_alpha(0.24);
    t
}

/// The lobe's label colour: the spot's colour darkened, to read on white.
fn shade(color: Color) -> Color {
    let k = 0.72;
    Color::from_rgba(color.red() * k, color.green() * k, color.blue() * k, 1.0).unwrap_or(INK)
}

fn side_view(c: &mut Canvas, area: Rect, spot: &Spot, options: &Options) {
    let v = SideView::in_rect(area);
    let outer = spot.outer_deg.to_radians();
    let floor_y = v.apex.y + v.height;
    // The lit part of the floor, and the floor.
    c.line(
        Point::from_xy(area.left + 10.0, floor_y),
        Point::from_xy(area.right - 10.0, floor_y),
        &Stroke::new(2.0, INK),
    );
    c.text(
        Point::from_xy(area.right - 10.0, floor_y + 6.0),
        FLOOR.get(options.lang),
        &note_style(),
        Anchor::TOP_RIGHT,
    );
    // The lobe r = R·cos^α θ inside the cone.
    let radius = 0.78 * v.height;
    let steps = 120;
    let mut lobe = vec![v.apex];
    for i in 0..=steps {
        let theta = -outer + 2.0 * outer * f64::from(i) / f64::from(steps);
        lobe.push(v.at(theta, radius * theta.cos().powf(spot.alpha) as f32));
    }
    c.polygon(&lobe, Some(tint(spot.color)), Some(&Stroke::new(1.8, spot.color)));
    let lobe_tip = v.at(0.0, radius);
    c.text(
        Point::from_xy(lobe_tip.x + 8.0, lobe_tip.y - 30.0),
        LOBE.get(options.lang),
        &label_style().with_color(shade(spot.color)),
        Anchor::MIDDLE_LEFT,
    );
    // The cone's edges.
    let edge = Stroke::new(1.5, INK).dashed(6.0, 4.0);
    for side in [-1.0, 1.0] {
        c.line(v.apex, v.on_floor(side * outer), &edge);
    }
    // The axis D, a ray at θ, and their angles.
    let axis_tip = v.at(0.0, 0.42 * v.height);
    c.line(axis_tip, Point::from_xy(v.apex.x, floor_y), &Stroke::new(1.0, GREY).dashed(3.0, 3.0));
    c.arrow(v.apex, axis_tip, &ArrowStyle::new(2.0, INK));
    c.text(Point::from_xy(axis_tip.x + 6.0, axis_tip.y - 4.0), "$D$", &label_style(), Anchor::MIDDLE_LEFT);
    let theta = -SIDE_RAY_DEG.to_radians();
    c.arrow(v.apex, v.on_floor(theta), &ArrowStyle::new(1.8, super::common::COLOR_L));
    let style = AngleStyle { stroke: Stroke::new(1.2, INK), text: label_style(), gap: 3.0 };
    c.angle_mark(
        v.apex,
        0.62 * v.height,
        SideView::screen_angle(theta),
        SideView::screen_angle(0.0),
        "$θ$",
        &style,
    );
    c.angle_mark(
        v.apex,
        0.86 * v.height,
        SideView::screen_angle(0.0),
        SideView::screen_angle(outer),
        "$θ_{\\text{outer}}$",
        &style,
    );
    // The lamp.
    c.circle(v.apex, 7.0, Some(spot.color), Some(&Stroke::new(1.5, INK)));
    c.text(
        Point::from_xy(v.apex.x + 12.0, v.apex.y - 4.0),
        &spot.label(),
        &label_style(),
        Anchor::MIDDLE_LEFT,
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::{Layer, render_linear};

    #[test]
    fn the_dashed_outline_is_the_outer_cone_on_the_floor() {
        for spot in &SPOTS {
            for p in spot.outline(36) {
                let theta = (p - spot.position).angle_between(Spot::axis());
                assert!((theta - spot.outer_deg.to_radians()).abs() < 1e-12, "{theta}");
                assert!(p.z.abs() < 1e-15);
            }
        }
    }

    #[test]
    fn the_render_is_lit_just_inside_the_outline_and_dark_just_outside() {
        // The soft spot (α = 1) has a hard edge at θ_outer: cos θ_outer · N·L ≈ 0.72 of its peak.
        let scene = scene();
        let spot = &SPOTS[0];
        let (w, h) = (208u32, 136u32);
        let mut s = scene.clone();
        (s.image.width, s.image.height) = (w, h);
        let image = &render_linear(&s, &[Layer::Total]).unwrap()[0];
        let foot = DVec3::new(spot.position.x, spot.position.y, 0.0);
        let radius = spot.position.z * spot.outer_deg.to_radians().tan();
        // Points left of the red spot, where no other spot reaches.
        let pixel = |p: DVec3| {
            let px = scene.camera.project(p, f64::from(w), f64::from(h)).unwrap();
            image.pixels[(px.y as u32 * w + px.x as u32) as usize]
        };
        let inside = pixel(foot - DVec3::X * (radius - 0.08));
        let outside = pixel(foot - DVec3::X * (radius + 0.08));
        let ambient = 0.75 * 0.06;
        assert!(inside.x > 0.4, "{inside}");
        assert!((outside.x - ambient).abs() < 1e-9, "{outside}");
    }

    #[test]
    fn tangents_touch_the_projected_outline() {
        let options = Options::default();
        let left = Rect::from_xywh(12.0, 42.0, RENDER.0, RENDER.1);
        let proj = Projector::new(&scene(), left, &options);
        for spot in &SPOTS {
            let ring: Vec<Point> = spot.outline(720).iter().map(|&p| proj.at(p)).collect();
            let apex = proj.at(spot.position);
            let (a, b) = tangents(apex, &ring).expect("the lamp is outside its outline");
            // At a tangent point the ring's direction is along the line from the apex.
            for i in [a, b] {
                let (p, q) = (ring[(i + 719) % 720], ring[(i + 1) % 720]);
                let (tx, ty) = (q.x - p.x, q.y - p.y);
                let (lx, ly) = (ring[i].x - apex.x, ring[i].y - apex.y);
                let sine = (tx * ly - ty * lx) / ((tx * tx + ty * ty).sqrt() * (lx * lx + ly * ly).sqrt());
                assert!(sine.abs() < 0.02, "{sine}");
            }
            assert!(left.contains(apex));
        }
    }

    #[test]
    fn the_side_view_marks_the_outer_angle() {
        let v = SideView::in_rect(Rect::from_xywh(0.0, 0.0, SIDE.0, SIDE.1));
        let spot = &SPOTS[SIDE_SPOT];
        let p = v.on_floor(spot.outer_deg.to_radians());
        let drawn = ((p.x - v.apex.x) / (p.y - v.apex.y)).atan();
        assert!((f64::from(drawn) - spot.outer_deg.to_radians()).abs() < 1e-5);
        assert!((p.y - v.apex.y - v.height).abs() < 1e-3, "the edge ends on the floor");
    }

    #[test]
    fn the_side_view_colours_come_from_the_spot() {
        for spot in &SPOTS {
            let (t, d) = (tint(spot.color), shade(spot.color));
            let c = spot.color;
            assert!((t.red() - c.red()).abs() < 1e-6 && (t.green() - c.green()).abs() < 1e-6);
            assert!(t.alpha() < 0.5 && d.alpha() == 1.0);
            // Darker, the same hue: the channels keep their ratios.
            assert!(d.red() <= c.red() && d.green() <= c.green() && d.blue() <= c.blue());
            assert!((d.green() * c.red() - d.red() * c.green()).abs() < 1e-6);
        }
    }

    #[test]
    fn no_channel_is_blown_out() {
        // Where all three overlap, each channel stays below 1.
        let scene = scene();
        let k = 0.75;
        let mut sum = Rgb::splat(k * 0.06);
        let p = DVec3::new(0.0, 1.0, 0.0);
        for light in &scene.lights {
            if let Some(inc) = light.incidence(p) {
                sum += k * light.intensity * inc.factor * inc.L.z;
            }
        }
        assert!(sum.max_element() < 0.98, "{sum}");
    }
}
