//! Strokes and the basic shapes: lines, polylines, polygons, circles, arcs, angle marks
//! and arrows.
//!
//! **Angles are in the math sense**: radians, measured counter-clockwise from +x with y
//! pointing *up* on screen — even though canvas coordinates are y down. So `arc(c, r,
//! 0.0, FRAC_PI_2, …)` runs from the right of `c` to the point straight *above* it. This
//! keeps figure code in the lecture's geometry (a normal N at 90°) instead of in pixels.
//!
//! Degenerate input — NaN coordinates, zero-length arrows, empty polylines, zero or
//! negative widths — draws nothing and never panics (tiny-skia's `PathBuilder::finish`
//! returns `None` for such paths, and every caller checks it).

use std::f32::consts::{FRAC_PI_2, PI};

use tiny_skia::{Color, Path, PathBuilder, Point};

use super::canvas::Canvas;
use super::display::Item;
use super::geom::{Rect, dir};
use super::style::Stroke;
use super::text::{Anchor, TextStyle, measure, place_outside};

/// How an arrow is drawn: the shaft stroke and the filled triangular head.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArrowStyle {
    /// The shaft (dashes allowed; the head is always solid, in the same colour).
    pub stroke: Stroke,
    /// Distance from the head's base to its point.
    pub head_length: f32,
    /// Width of the head's base.
    pub head_width: f32,
}

impl ArrowStyle {
    /// A solid arrow whose head grows with the shaft width: `max(8, 3.5·width + 4)` long
    /// and 0.7 of that wide.
    #[must_use]
    pub fn new(width: f32, color: Color) -> ArrowStyle {
        ArrowStyle::from_stroke(Stroke::new(width, color))
    }

    /// An arrow with the head sized for `stroke`'s width (see [`ArrowStyle::new`]).
    #[must_use]
    pub fn from_stroke(stroke: Stroke) -> ArrowStyle {
        let len = (3.5 * stroke.width + 4.0).max(8.0);
        ArrowStyle { stroke, head_length: len, head_width: 0.7 * len }
    }
}

/// How an angle mark is drawn: the arc's stroke, the label's style, and the gap
/// between arc and label.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AngleStyle {
    /// The arc.
    pub stroke: Stroke,
    /// The label.
    pub text: TextStyle,
    /// Clearance between the arc and the nearest point of the label box.
    pub gap: f32,
}

impl Default for AngleStyle {
    fn default() -> Self {
        AngleStyle { stroke: Stroke::new(1.0, Color::BLACK), text: TextStyle::new(14.0), gap: 2.0 }
    }
}

/// A polyline path through the points; `None` for fewer than two finite points.
fn polyline_path(points: &[Point], close: bool) -> Option<Path> {
    if points.len() < 2 || points.iter().any(|p| !p.is_finite()) {
        return None;
    }
    let mut pb = PathBuilder::new();
    pb.move_to(points[0].x, points[0].y);
    for p in &points[1..] {
        pb.line_to(p.x, p.y);
    }
    if close {
        pb.close();
    }
    pb.finish()
}

/// Appends a circular arc (cubic Béziers of at most 90° each) from math-sense angle
/// `a0` to `a1`, starting with a `move_to` when `start` is true, else a `line_to`.
pub(crate) fn push_arc(pb: &mut PathBuilder, c: Point, r: f32, a0: f32, a1: f32, start: bool) {
    let sweep = (a1 - a0).clamp(-2.0 * PI, 2.0 * PI);
    let n = (sweep.abs() / FRAC_PI_2).ceil().max(1.0) as usize;
    let d = sweep / n as f32;
    let k = 4.0 / 3.0 * (d / 4.0).tan() * r;
    let at = |a: f32| Point::from_xy(c.x + r * a.cos(), c.y - r * a.sin());
    // d/da of at(a), per unit radius: (-sin a, -cos a).
    let tangent = |a: f32| Point::from_xy(-a.sin(), -a.cos());
    let p0 = at(a0);
    if start {
        pb.move_to(p0.x, p0.y);
    } else {
        pb.line_to(p0.x, p0.y);
    }
    for i in 0..n {
        let (t0, t1) = (a0 + d * i as f32, a0 + d * (i + 1) as f32);
        let (p0, p3) = (at(t0), at(t1));
        let (v0, v1) = (tangent(t0), tangent(t1));
        pb.cubic_to(p0.x + k * v0.x, p0.y + k * v0.y, p3.x - k * v1.x, p3.y - k * v1.y, p3.x, p3.y);
    }
}

impl Canvas {
    /// Draws a straight line from `a` to `b`.
    pub fn line(&mut self, a: Point, b: Point, stroke: &Stroke) {
        self.polyline(&[a, b], stroke);
    }

    /// Draws connected line segments. Non-finite points split the line into pieces; a
    /// piece of fewer than two points draws nothing.
    pub fn polyline(&mut self, points: &[Point], stroke: &Stroke) {
        for piece in points.split(|p| !p.is_finite()) {
            if let Some(path) = polyline_path(piece, false) {
                self.stroke_path(&path, stroke);
            }
        }
    }

    /// Draws a closed polygon, filled and/or outlined; skipped when any point is not finite.
    pub fn polygon(&mut self, points: &[Point], fill: Option<Color>, stroke: Option<&Stroke>) {
        if let Some(path) = polyline_path(points, true) {
            self.fill_and_stroke(&path, fill, stroke);
        }
    }

    /// Draws a circle, filled and/or outlined; skipped unless `radius > 0` and finite.
    pub fn circle(&mut self, center: Point, radius: f32, fill: Option<Color>, stroke: Option<&Stroke>) {
        if let Some(path) = PathBuilder::from_circle(center.x, center.y, radius) {
            self.fill_and_stroke(&path, fill, stroke);
        }
    }

    /// Fills then strokes a path.
    pub fn fill_and_stroke(&mut self, path: &Path, fill: Option<Color>, stroke: Option<&Stroke>) {
        if let Some(color) = fill {
            self.fill_path(path, color);
        }
        if let Some(s) = stroke {
            self.stroke_path(path, s);
        }
    }

    /// Draws a circular arc of `radius` about `center` from angle `a0` to `a1` (radians,
    /// math sense: counter-clockwise from +x, y up; see the module docs). `a1 < a0` runs
    /// clockwise; sweeps beyond a full turn are cut to one turn.
    pub fn arc(&mut self, center: Point, radius: f32, a0: f32, a1: f32, stroke: &Stroke) {
        if !(center.is_finite() && radius.is_finite() && radius > 0.0 && a0.is_finite() && a1.is_finite()) {
            return;
        }
        let mut pb = PathBuilder::new();
        push_arc(&mut pb, center, radius, a0, a1, true);
        if let Some(path) = pb.finish() {
            self.stroke_path(&path, stroke);
        }
    }

    /// Marks the angle from `a0` to `a1` at `center` with an arc of `radius` and puts
    /// `label` (markup) just outside the arc at its mid-angle, `style.gap` away from it.
    /// Returns the label's box (empty at `center` when there is no label).
    pub fn angle_mark(
        &mut self,
        center: Point,
        radius: f32,
        a0: f32,
        a1: f32,
        label: &str,
        style: &AngleStyle,
    ) -> Rect {
        self.arc(center, radius, a0, a1, &style.stroke);
        let mid = (a0 + a1) / 2.0;
        let m = measure(label, &style.text);
        let d = radius + style.stroke.width / 2.0 + style.gap;
        let at = place_outside(center, dir(mid), d, &m);
        self.text(at, label, &style.text, Anchor::CENTER)
    }

    /// Draws an arrow from `tail` to `tip` with a filled triangular head whose point is
    /// exactly at `tip`. The shaft stops inside the head, before it narrows to the
    /// shaft's width, so a thick shaft never pokes through the point. An arrow shorter
    /// than its head gets a proportionally smaller head; zero-length or non-finite
    /// arrows draw nothing. Recorded as [`Item::Arrow`] (a [`super::Drawn::Arrow`] to the geometry checks).
    pub fn arrow(&mut self, tail: Point, tip: Point, style: &ArrowStyle) {
        let Some(geom) = arrow_geometry(tail, tip, style) else { return };
        let mut bounds = Rect::from_points(geom.head).unwrap_or_default();
        let shaft = polyline_path(&[tail, geom.shaft_end], false).filter(|_| style.stroke.is_drawable());
        if let Some(shaft) = &shaft {
            bounds = bounds.union(&Rect::from(shaft.bounds()).outset(style.stroke.width / 2.0));
        }
        let head = polyline_path(&geom.head, true);
        self.push(Item::Arrow { shaft, head, stroke: style.stroke, tail, tip, bounds });
    }
}

/// Where an arrow's shaft ends and its head's three corners (point first).
#[derive(Debug)]
pub(crate) struct ArrowGeometry {
    pub shaft_end: Point,
    pub head: [Point; 3],
}

pub(crate) fn arrow_geometry(tail: Point, tip: Point, style: &ArrowStyle) -> Option<ArrowGeometry> {
    let (dx, dy) = (tip.x - tail.x, tip.y - tail.y);
    let len = (dx * dx + dy * dy).sqrt();
    let ok = |v: f32| v.is_finite() && v > 0.0;
    if !(ok(len) && ok(style.head_length) && ok(style.head_width)) {
        return None;
    }
    let (ux, uy) = (dx / len, dy / len);
    let shrink = (len / style.head_length).min(1.0);
    let (hl, hw) = (style.head_length * shrink, style.head_width * shrink);
    let base = Point::from_xy(tip.x - ux * hl, tip.y - uy * hl);
    let (px, py) = (-uy * hw / 2.0, ux * hw / 2.0);
    let head = [tip, Point::from_xy(base.x + px, base.y + py), Point::from_xy(base.x - px, base.y - py)];
    // Overlap the shaft into the head by up to 1 unit, but only as far as the head is
    // still wider than the shaft, so the seam is hidden and the point stays sharp.
    let w = style.stroke.width.max(0.0);
    let room = hl * (1.0 - w / hw).max(0.0);
    let overlap = room.min(1.0);
    let back = hl - overlap;
    let shaft_end = Point::from_xy(tip.x - ux * back, tip.y - uy * back);
    Some(ArrowGeometry { shaft_end, head })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::Drawn;

    fn dark(c: &Canvas, x: u32, y: u32) -> bool {
        c.to_pixmap().unwrap().pixel(x, y).is_some_and(|p| p.red() < 250)
    }

    #[test]
    fn arrow_head_point_is_the_tip() {
        let style = ArrowStyle::new(4.0, Color::BLACK);
        let (tail, tip) = (Point::from_xy(10.0, 30.0), Point::from_xy(90.0, 30.0));
        let g = arrow_geometry(tail, tip, &style).unwrap();
        assert_eq!(g.head[0], tip);
        // The shaft ends before the tip, where the head is wider than the shaft.
        let from_tip = tip.x - g.shaft_end.x;
        assert!(from_tip > 0.0 && from_tip <= style.head_length);
        assert!(style.head_width * from_tip / style.head_length >= style.stroke.width);

        let mut c = Canvas::new(100.0, 60.0, 2.0, Color::WHITE).unwrap();
        c.arrow(tail, tip, &style);
        assert_eq!(c.drawn(), &[Drawn::Arrow { tail, tip, bounds: c.drawn()[0].bounds() }]);
        // Pixels: ink reaches the tip (device x 180) and nothing lies beyond it.
        assert!(dark(&c, 178, 60));
        for x in 181..200 {
            for y in 40..80 {
                assert!(!dark(&c, x, y), "ink beyond the tip at {x},{y}");
            }
        }
        let b = c.drawn()[0].bounds();
        assert!((b.right - 90.0).abs() < 1e-4, "{b:?}");
    }

    #[test]
    fn head_grows_with_width_and_has_a_minimum() {
        let thin = ArrowStyle::new(0.5, Color::BLACK);
        let thick = ArrowStyle::new(4.0, Color::BLACK);
        assert_eq!(thin.head_length, 8.0);
        assert!(thick.head_length > thin.head_length);
    }

    #[test]
    fn degenerate_geometry_draws_nothing() {
        let mut c = Canvas::new(50.0, 50.0, 1.0, Color::WHITE).unwrap();
        let p = Point::from_xy(10.0, 10.0);
        let s = Stroke::new(1.0, Color::BLACK);
        c.arrow(p, p, &ArrowStyle::new(1.0, Color::BLACK));
        c.arrow(p, Point::from_xy(f32::NAN, 1.0), &ArrowStyle::new(1.0, Color::BLACK));
        c.polyline(&[], &s);
        c.polyline(&[p], &s);
        c.line(p, Point::from_xy(f32::INFINITY, 0.0), &s);
        c.polygon(&[p, p, p], Some(Color::BLACK), Some(&s));
        c.circle(p, 0.0, Some(Color::BLACK), None);
        c.arc(p, 5.0, 0.0, f32::NAN, &s);
        c.line(p, Point::from_xy(20.0, 20.0), &Stroke::new(0.0, Color::BLACK));
        c.line(p, Point::from_xy(20.0, 20.0), &s.dashed(-1.0, 2.0));
        assert!(c.drawn().iter().all(|d| !matches!(d, Drawn::Arrow { .. })));
        assert!(
            c.to_pixmap().unwrap().pixels().iter().filter(|p| p.red() < 200).count() > 5,
            "dashed fallback drew"
        );
    }

    #[test]
    fn short_arrow_gets_a_smaller_head() {
        let style = ArrowStyle::new(2.0, Color::BLACK);
        let g = arrow_geometry(Point::from_xy(0.0, 0.0), Point::from_xy(3.0, 0.0), &style).unwrap();
        assert!(g.head[1].x >= -1e-5, "head base behind the tail: {g:?}");
    }

    #[test]
    fn polyline_splits_at_nan() {
        let mut c = Canvas::new(50.0, 50.0, 1.0, Color::WHITE).unwrap();
        let pts = [(1.0, 1.0), (5.0, 5.0), (f32::NAN, 0.0), (10.0, 10.0), (20.0, 10.0)]
            .map(|(x, y)| Point::from_xy(x, y));
        c.polyline(&pts, &Stroke::new(1.0, Color::BLACK));
        assert_eq!(c.drawn().len(), 2);
    }

    #[test]
    fn arc_runs_counter_clockwise_with_y_up() {
        let mut c = Canvas::new(100.0, 100.0, 1.0, Color::WHITE).unwrap();
        c.arc(Point::from_xy(50.0, 50.0), 30.0, 0.0, FRAC_PI_2, &Stroke::new(2.0, Color::BLACK));
        let b = c.drawn()[0].bounds();
        // From (80, 50) up to (50, 20): the upper-right quarter.
        assert!((b.left - 49.0).abs() < 0.1 && (b.top - 19.0).abs() < 0.1, "{b:?}");
        assert!((b.right - 81.0).abs() < 0.1 && (b.bottom - 51.0).abs() < 0.1, "{b:?}");
        assert!(dark(&c, 71, 28), "the arc passes 45° at (71.2, 28.8)");
    }

    #[test]
    fn angle_label_sits_outside_the_arc() {
        let mut c = Canvas::new(200.0, 200.0, 1.0, Color::WHITE).unwrap();
        let center = Point::from_xy(100.0, 100.0);
        for (a0, a1) in [(0.0, 0.6), (1.2, 2.0), (3.0, 4.0), (4.5, 5.5)] {
            let r = c.angle_mark(center, 30.0, a0, a1, "$θ$", &AngleStyle::default());
            // The box's nearest point to the centre is just beyond the radius.
            let nx = center.x.clamp(r.left, r.right) - center.x;
            let ny = center.y.clamp(r.top, r.bottom) - center.y;
            let d = (nx * nx + ny * ny).sqrt();
            assert!(d > 30.5 && d < 40.0, "({a0}, {a1}): label at {d} from centre, {r:?}");
        }
        assert!(c.overlapping_text().is_empty());
    }
}
