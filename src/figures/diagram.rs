//! The vector diagrams' shared construction (figures 2, 8, 9 and 13): one surface, one
//! light and one viewer so that the diagrams read as a family, a y-up frame in units of
//! vector length, and the helpers that draw vectors, angles, icons, notes and keys.

use super::common::{GREY, INK, label_style};
use super::{Options, Tr};
use crate::draw::{Anchor, ArrowStyle, Canvas, Color, Point, Rect, Stroke, TextStyle, measure};
use crate::lighting::reflect;
use glam::DVec3;
use std::f32::consts::PI;

/// Logical size of each vector diagram (figures 2, 9 and 13).
pub(super) const SIZE: (f32, f32) = (640.0, 400.0);
/// Where P is on the canvas in figures 2 and 13 (figure 9 needs more room above it).
pub(super) const ORIGIN: Point = Point { x: SIZE.0 / 2.0, y: 356.0 };
/// Length of a unit vector on the canvas.
pub(super) const UNIT: f32 = 195.0;
/// Direction of L, degrees from the surface's tangent (math sense: the normal is at 90°).
pub(super) const L_DEG: f64 = 130.0;
/// Direction of V, degrees.
pub(super) const V_DEG: f64 = 15.0;
/// How far from P the lamp and the eye sit, in units.
const ICON_DISTANCE: f64 = 1.4;

/// The unit vector at `deg` degrees in the diagram's plane (z = 0, y up).
#[must_use]
pub(super) fn unit(deg: f64) -> DVec3 {
    let a = deg.to_radians();
    DVec3::new(a.cos(), a.sin(), 0.0)
}

/// The vectors of one diagram, unit length, in the diagram's plane.
#[derive(Clone, Copy, Debug)]
pub(super) struct Vectors {
    pub n: DVec3,
    pub l: DVec3,
    pub r: DVec3,
    pub v: DVec3,
}

/// The shared scene: N the surface normal at P, L and V as above, R computed with the
/// lecture's formula (the shader's [`reflect`]).
#[must_use]
pub(super) fn vectors() -> Vectors {
    let n = Surface::STANDARD.normal(0.0);
    let (l, v) = (unit(L_DEG), unit(V_DEG));
    Vectors { n, l, r: reflect(n, l), v }
}

/// The math-sense angle of a vector in the diagram's plane, radians (for arcs).
#[must_use]
pub(super) fn angle(v: DVec3) -> f32 {
    v.y.atan2(v.x) as f32
}

/// The angle between two vectors, degrees.
#[cfg(test)]
#[must_use]
pub(super) fn degrees_between(a: DVec3, b: DVec3) -> f64 {
    a.angle_between(b).to_degrees()
}

/// A gently curved surface y = −k·x² through P = origin, in units.
#[derive(Clone, Copy, Debug)]
pub(super) struct Surface {
    /// Curvature k.
    pub k: f64,
    /// The surface spans x ∈ [−half_width, half_width].
    pub half_width: f64,
}

impl Surface {
    /// The surface of the three diagrams.
    pub const STANDARD: Surface = Surface { k: 0.035, half_width: 1.58 };

    /// Height at x.
    #[must_use]
    pub fn y(&self, x: f64) -> f64 {
        -self.k * x * x
    }

    /// The unit normal at x (pointing up, away from the material).
    #[must_use]
    pub fn normal(&self, x: f64) -> DVec3 {
        DVec3::new(2.0 * self.k * x, 1.0, 0.0).normalize()
    }
}

/// Diagram coordinates (units, y up, P at the origin) on the canvas.
#[derive(Clone, Copy, Debug)]
pub(super) struct Diagram {
    /// Where P is on the canvas.
    pub origin: Point,
    /// Canvas length of a unit vector.
    pub unit: f32,
}

impl Diagram {
    /// The canvas point of diagram point `v` (z ignored).
    #[must_use]
    pub fn at(&self, v: DVec3) -> Point {
        Point::from_xy(self.origin.x + (v.x as f32) * self.unit, self.origin.y - (v.y as f32) * self.unit)
    }

    /// The surface as a grey band under a dark line, and the point P.
    pub fn surface(&self, canvas: &mut Canvas, surface: &Surface) {
        const STEPS: usize = 64;
        let depth = 20.0 / f64::from(self.unit);
        let xs: Vec<f64> = (0..=STEPS)
            .map(|i| -surface.half_width + 2.0 * surface.half_width * i as f64 / STEPS as f64)
            .collect();
        let top: Vec<Point> = xs.iter().map(|&x| self.at(DVec3::new(x, surface.y(x), 0.0))).collect();
        let mut band = top.clone();
        band.extend(xs.iter().rev().map(|&x| self.at(DVec3::new(x, surface.y(x) - depth, 0.0))));
        canvas.polygon(&band, Some(SURFACE_FILL), None);
        canvas.polyline(&top, &Stroke::new(2.0, INK));
        canvas.circle(self.origin, 3.5, Some(INK), None);
        let at = Point::from_xy(self.origin.x + 7.0, self.origin.y + 3.0);
        canvas.text(at, "$P$", &label_style(), Anchor::TOP_LEFT);
    }

    /// An arrow from P along `v` scaled by `length` with `label` just beyond its tip; returns
    /// the label's box.
    pub fn vector(&self, canvas: &mut Canvas, v: DVec3, length: f64, color: Color, label: &str) -> Rect {
        let tip = self.at(v * length);
        canvas.arrow(self.origin, tip, &ArrowStyle::new(2.0, color));
        label_beyond(canvas, tip, v, label, &vector_style(color))
    }

    /// The lamp on the ray from P along `l`.
    pub fn lamp(&self, canvas: &mut Canvas, l: DVec3) {
        canvas.lamp(self.at(l * ICON_DISTANCE), 44.0);
    }

    /// The eye on the ray from P along `v`, looking at P.
    pub fn eye(&self, canvas: &mut Canvas, v: DVec3) {
        canvas.eye(self.at(v * ICON_DISTANCE), 44.0, angle(-v));
    }

    /// Marks the angle between directions `a` and `b` at P with an arc of `radius` units
    /// and puts `label` just outside it, at the arc's middle.
    pub fn angle_mark(
        &self,
        canvas: &mut Canvas,
        a: DVec3,
        b: DVec3,
        radius: f32,
        label: &str,
        color: Color,
    ) {
        let mid = (a.normalize() + b.normalize()).normalize();
        self.angle_mark_at(canvas, a, b, radius, label, color, mid);
    }

    /// As [`Diagram::angle_mark`] with the label outside the arc in direction `label_dir`
    /// (to keep it off a vector that crosses the arc's middle).
    #[allow(clippy::too_many_arguments)]
    pub fn angle_mark_at(
        &self,
        canvas: &mut Canvas,
        a: DVec3,
        b: DVec3,
        radius: f32,
        label: &str,
        color: Color,
        label_dir: DVec3,
    ) {
        let (a0, mut a1) = (angle(a), angle(b));
        // The short way round.
        if a1 - a0 > PI {
            a1 -= 2.0 * PI;
        } else if a0 - a1 > PI {
            a1 += 2.0 * PI;
        }
        let r = radius * self.unit;
        let stroke = Stroke::new(1.2, color);
        canvas.arc(self.origin, r, a0, a1, &stroke);
        let on_arc = self.at(label_dir.normalize() * f64::from(radius + stroke.width / 2.0 / self.unit));
        label_beyond(canvas, on_arc, label_dir, label, &label_style());
    }
}

/// The surface's fill.
const SURFACE_FILL: Color = super::common::rgb(226, 226, 226);

/// Vector names: italic capitals a little larger than other labels, in the vector's colour.
#[must_use]
pub(super) fn vector_style(color: Color) -> TextStyle {
    label_style().with_size(16.0).with_color(color)
}

/// Angle marks and helper lines.
pub(super) const HELPER: Color = GREY;

/// Draws `markup` with its box just beyond `tip` in the diagram direction `dir` (y up):
/// the box's nearest side is 4 units from the tip along `dir`.
pub(super) fn label_beyond(
    canvas: &mut Canvas,
    tip: Point,
    dir: DVec3,
    markup: &str,
    style: &TextStyle,
) -> Rect {
    let m = measure(markup, style);
    let (ux, uy) = (dir.x as f32, -dir.y as f32);
    let len = (ux * ux + uy * uy).sqrt().max(1e-6);
    let (ux, uy) = (ux / len, uy / len);
    let h = m.ascent + m.descent;
    // Distance from the box centre to its edge along u.
    let reach = ux.abs() * m.width / 2.0 + uy.abs() * h / 2.0;
    let d = 4.0 + reach;
    let center = Point::from_xy(tip.x + ux * d, tip.y + uy * d);
    canvas.text(Point::from_xy(center.x - m.width / 2.0, center.y - h / 2.0), markup, style, Anchor::TOP_LEFT)
}

/// Left-aligned lines of notes from `top_left`, one below the other; returns their box.
pub(super) fn notes(canvas: &mut Canvas, top_left: Point, lines: &[Tr], options: &Options) -> Rect {
    let style = label_style();
    let mut y = top_left.y;
    let mut all = Rect::from_xywh(top_left.x, top_left.y, 0.0, 0.0);
    for line in lines {
        let r = canvas.text(Point::from_xy(top_left.x, y), line.get(options.lang), &style, Anchor::TOP_LEFT);
        all = all.union(&r);
        y = r.bottom + 6.0;
    }
    all
}

/// Left-aligned lines whose widest one ends at `top_right`.
pub(super) fn key(canvas: &mut Canvas, top_right: Point, lines: &[Tr], options: &Options) -> Rect {
    let style = label_style();
    let width = lines.iter().map(|l| measure(l.get(options.lang), &style).width).fold(0.0, f32::max);
    notes(canvas, Point::from_xy(top_right.x - width, top_right.y), lines, options)
}

/// Test helpers the vector diagrams share.
#[cfg(test)]
pub(super) mod checks {
    use crate::draw::{Canvas, Drawn, Point};

    /// The canvas point where an arrow ends, if one ends within 0.01 of `tip`.
    pub fn has_arrow_to(canvas: &Canvas, tail: Point, tip: Point) -> bool {
        let near = |p: Point, q: Point| (p.x - q.x).abs() < 0.01 && (p.y - q.y).abs() < 0.01;
        canvas
            .drawn()
            .iter()
            .any(|d| matches!(d, Drawn::Arrow { tail: a, tip: b, .. } if near(*a, tail) && near(*b, tip)))
    }
}
