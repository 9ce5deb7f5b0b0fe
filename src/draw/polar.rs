//! Polar plots for lobes: `r(θ)` over an angular sector (a full disc, or e.g. the
//! half-plane above a surface), with light rings, spokes every 15° and degree labels
//! every 30°.
//!
//! Angles are in the math sense like everywhere in this module (radians,
//! counter-clockwise from +x, y up), so the half-plane above a horizontal surface is
//! `(0, π)` and the surface normal points at `π/2`. Labels can count from any
//! direction ([`PolarPlot::labels_from`]): lobes about a normal read 90° … 0° … 90°.

use std::f64::consts::PI;

use tiny_skia::{Color, PathBuilder, Point};

use super::canvas::Canvas;
use super::geom::{Rect, dir};
use super::sample::{clip, finite_pieces, sample};
use super::shapes::push_arc;
use super::style::Stroke;
use super::text::{Anchor, TextStyle, measure, place_outside};
use super::ticks::{format_tick, nice_ticks};

/// Strokes and text of a polar plot's furniture.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolarStyle {
    /// Rings and spokes.
    pub grid: Stroke,
    /// The outer ring and the sector's edges.
    pub axis: Stroke,
    /// Degree and radius labels.
    pub tick_text: TextStyle,
    /// Gap between the outer ring and the degree labels.
    pub pad: f32,
}

impl Default for PolarStyle {
    fn default() -> Self {
        PolarStyle {
            grid: Stroke::new(1.0, Color::from_rgba8(225, 225, 225, 255)),
            axis: Stroke::new(1.0, Color::from_rgba8(60, 60, 60, 255)),
            tick_text: TextStyle::new(12.0).with_color(Color::from_rgba8(40, 40, 40, 255)),
            pad: 4.0,
        }
    }
}

/// A polar plot: a sector of radius `radius` (logical) about `center` showing
/// `r ∈ [0, r_max]` for `θ ∈ [θ0, θ1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolarPlot {
    center: Point,
    radius: f32,
    r_max: f64,
    theta: (f64, f64),
    zero: f64,
    symmetric: bool,
    style: PolarStyle,
}

impl PolarPlot {
    /// A plot centred at `center` with the given radius. `theta = (θ0, θ1)` with
    /// `θ0 < θ1` is the sector shown (spans beyond a full turn are cut to one turn).
    /// Labels count counter-clockwise from +x until [`PolarPlot::labels_from`] changes it.
    #[must_use]
    pub fn new(center: Point, radius: f32, r_max: f64, theta: (f64, f64)) -> PolarPlot {
        let (a, b) = (theta.0.min(theta.1), theta.0.max(theta.1));
        let b = b.min(a + 2.0 * PI);
        PolarPlot {
            center,
            radius,
            r_max,
            theta: (a, b),
            zero: 0.0,
            symmetric: false,
            style: PolarStyle::default(),
        }
    }

    /// The largest plot of the sector that fits, labels included, inside `rect`.
    #[must_use]
    pub fn fit(rect: Rect, r_max: f64, theta: (f64, f64)) -> PolarPlot {
        let mut p = PolarPlot::new(Point::zero(), 1.0, r_max, theta);
        let (t0, t1) = p.theta;
        // Bounding box of the unit sector: centre, ends and the axis extremes inside it.
        let mut pts = vec![Point::zero(), dir(t0 as f32), dir(t1 as f32)];
        let first = (t0 / (PI / 2.0)).ceil() as i64;
        let last = (t1 / (PI / 2.0)).floor() as i64;
        pts.extend((first..=last.min(first.saturating_add(4))).map(|k| dir((k as f64 * PI / 2.0) as f32)));
        let unit = Rect::from_points(pts).unwrap_or_default();
        let m = measure("180°", &p.style.tick_text);
        let (mx, my) = (p.style.pad + m.width + 1.0, p.style.pad + m.height() + 1.0);
        let avail = Rect::from_ltrb(rect.left + mx, rect.top + my, rect.right - mx, rect.bottom - my);
        let radius =
            (avail.width() / unit.width().max(1e-3)).min(avail.height() / unit.height().max(1e-3)).max(0.0);
        let c = avail.center();
        let uc = unit.center();
        p.center = Point::from_xy(c.x - uc.x * radius, c.y - uc.y * radius);
        p.radius = radius;
        p
    }

    /// Makes labels show the angle from direction `zero` (radians, math sense); with
    /// `symmetric` they show its absolute value (0°…180° either way).
    #[must_use]
    pub fn labels_from(self, zero: f64, symmetric: bool) -> PolarPlot {
        PolarPlot { zero, symmetric, ..self }
    }

    /// Replaces the style.
    #[must_use]
    pub fn with_style(self, style: PolarStyle) -> PolarPlot {
        PolarPlot { style, ..self }
    }

    /// The centre (r = 0) on the canvas.
    #[must_use]
    pub fn center(&self) -> Point {
        self.center
    }

    /// The radius of the outer ring (r = r_max), logical units.
    #[must_use]
    pub fn radius(&self) -> f32 {
        self.radius
    }

    /// The canvas point at angle `theta` (radians, math sense) and radius `r`.
    #[must_use]
    pub fn to_canvas(self, theta: f64, r: f64) -> Point {
        let (x, y) = self.to_canvas_f64(theta, r);
        Point::from_xy(x as f32, y as f32)
    }

    fn to_canvas_f64(self, theta: f64, r: f64) -> (f64, f64) {
        let d = r / self.r_max * f64::from(self.radius);
        (f64::from(self.center.x) + d * theta.cos(), f64::from(self.center.y) - d * theta.sin())
    }

    fn valid(&self) -> bool {
        self.center.is_finite()
            && self.radius.is_finite()
            && self.radius > 0.0
            && self.r_max.is_finite()
            && self.r_max > 0.0
            && self.theta.0.is_finite()
            && self.theta.1.is_finite()
    }

    fn full_turn(&self) -> bool {
        self.theta.1 - self.theta.0 >= 2.0 * PI - 1e-9
    }

    /// The degree label of a spoke.
    fn label(&self, theta: f64) -> String {
        let mut d = (theta - self.zero).to_degrees();
        d = d.rem_euclid(360.0);
        if self.symmetric && d > 180.0 + 1e-9 {
            d = 360.0 - d;
        }
        if (d - 360.0).abs() < 1e-6 {
            d = 0.0;
        }
        format_tick(d, 1.0) + "°"
    }

    /// Draws rings at nice radii, spokes every 15°, the outer ring and sector edges,
    /// degree labels every 30° outside the ring and radius labels along the first edge.
    pub fn draw_frame(&self, canvas: &mut Canvas) {
        canvas.group("plot", |canvas| {
            if !self.valid() {
                return;
            }
            let s = &self.style;
            let (t0, t1) = self.theta;
            let (a0, a1) = (t0 as f32, t1 as f32);
            let c = self.center;
            let rings = nice_ticks(0.0, self.r_max, 4);
            for &r in rings.major.iter().filter(|&&r| r > 0.0 && r < self.r_max * (1.0 - 1e-9)) {
                canvas.arc(c, (r / self.r_max) as f32 * self.radius, a0, a1, &s.grid);
            }
            let k0 = (t0.to_degrees() / 15.0 - 1e-9).ceil() as i64;
            let k1 = (t1.to_degrees() / 15.0 + 1e-9).floor() as i64;
            // At most one turn of spokes (also when huge angles have lost their precision).
            let k1 = k1.min(k0.saturating_add(if self.full_turn() { 23 } else { 24 }));
            for k in k0..=k1 {
                let theta = (k as f64 * 15.0).to_radians();
                let edge = !self.full_turn()
                    && (k == k0 && (theta - t0).abs() < 1e-6 || k == k1 && (theta - t1).abs() < 1e-6);
                let tip = self.to_canvas(theta, self.r_max);
                if !edge {
                    canvas.line(c, tip, &s.grid);
                }
                if k % 2 == 0 {
                    let label = self.label(theta);
                    let m = measure(&label, &s.tick_text);
                    let at = place_outside(c, dir(theta as f32), self.radius + s.pad, &m);
                    canvas.text(at, &label, &s.tick_text, Anchor::CENTER);
                }
            }
            let mut pb = PathBuilder::new();
            if self.full_turn() {
                push_arc(&mut pb, c, self.radius, a0, a1, true);
            } else {
                pb.move_to(c.x, c.y);
                push_arc(&mut pb, c, self.radius, a0, a1, false);
                pb.close();
            }
            if let Some(path) = pb.finish() {
                canvas.stroke_path(&path, &s.axis);
            }
            // Radius labels beside the first edge, on the side away from the sector; the
            // outermost is pulled in along the edge so that it ends inside the ring, clear of
            // the degree label beyond the ring's end.
            let out = dir(a0 - std::f32::consts::FRAC_PI_2);
            let along = dir(a0);
            for &r in rings.major.iter().filter(|&&r| r > 0.0) {
                let text = format_tick(r, rings.step);
                let m = measure(&text, &s.tick_text);
                let mut d = (r / self.r_max) as f32 * self.radius;
                if r >= self.r_max * (1.0 - 1e-9) {
                    let half_extent =
                        0.5 * (along.x.abs() * m.width + along.y.abs() * (m.ascent + m.descent));
                    d -= half_extent + 3.0;
                }
                let on_edge = Point::from_xy(c.x + along.x * d, c.y + along.y * d);
                canvas.text(place_outside(on_edge, out, s.pad, &m), &text, &s.tick_text, Anchor::CENTER);
            }
        });
    }

    /// Draws `r = f(θ)` across the sector, sampled adaptively to within 0.1 device
    /// pixel and clipped to the sector (values beyond `r_max` are cut, not drawn over
    /// the labels); undefined values leave gaps.
    pub fn curve(&self, canvas: &mut Canvas, f: &dyn Fn(f64) -> f64, stroke: &Stroke) {
        canvas.group("curve", |canvas| {
            if !self.valid() {
                return;
            }
            let (t0, t1) = self.theta;
            let map = |u: f64| {
                let theta = t0 + u * (t1 - t0);
                self.to_canvas_f64(theta, f(theta))
            };
            let bound =
                Rect::from_center(self.center, 2.0 * self.radius, 2.0 * self.radius).outset(stroke.width);
            let pieces = sample(&map, bound, 0.1 / f64::from(canvas.scale()));
            self.draw_pieces(canvas, &pieces, stroke);
        });
    }

    /// Draws a polyline through `(θ, r)` points, clipped to the sector.
    pub fn polyline(&self, canvas: &mut Canvas, points: &[(f64, f64)], stroke: &Stroke) {
        canvas.group("curve", |canvas| {
            if !self.valid() {
                return;
            }
            let screen: Vec<(f64, f64)> = points.iter().map(|&(t, r)| self.to_canvas_f64(t, r)).collect();
            self.draw_pieces(canvas, &finite_pieces(&screen), stroke);
        });
    }

    fn draw_pieces(&self, canvas: &mut Canvas, pieces: &[Vec<(f64, f64)>], stroke: &Stroke) {
        let grow = stroke.width.max(0.0) / 2.0;
        let bound = Rect::from_center(self.center, 2.0 * self.radius, 2.0 * self.radius).outset(grow + 1.0);
        let (a0, a1) = (self.theta.0 as f32, self.theta.1 as f32);
        let mut pb = PathBuilder::new();
        let c = self.center;
        if self.full_turn() {
            push_arc(&mut pb, c, self.radius + grow, a0, a1, true);
        } else {
            // Widen the sector by half a stroke on every side, so a lobe lying along
            // an edge (the surface) is not cut in half.
            let back = dir((a0 + a1) / 2.0);
            pb.move_to(c.x - back.x * grow * 1.5, c.y - back.y * grow * 1.5);
            let spread = grow / self.radius.max(1e-3);
            push_arc(&mut pb, c, self.radius + grow, a0 - spread, a1 + spread, false);
        }
        pb.close();
        let Some(sector) = pb.finish() else { return };
        canvas.with_clip_path(&sector, |cv| {
            for piece in pieces {
                for run in clip(piece, bound) {
                    cv.polyline(&run, stroke);
                }
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn fitted_half_plane_stays_inside_without_overlaps() {
        let rect = Rect::from_xywh(10.0, 10.0, 300.0, 200.0);
        let p = PolarPlot::fit(rect, 1.0, (0.0, PI)).labels_from(FRAC_PI_2, true);
        let mut c = Canvas::new(320.0, 220.0, 1.0, Color::WHITE).unwrap();
        p.draw_frame(&mut c);
        p.curve(&mut c, &|t: f64| (t - FRAC_PI_2).cos().max(0.0).powf(20.0), &Stroke::new(2.0, Color::BLACK));
        assert!(c.overlapping_text().is_empty(), "{:?}", c.overlapping_text());
        for d in c.drawn() {
            assert!(rect.contains_rect(&d.bounds(), 0.5), "{d:?}");
        }
        assert!(p.radius() > 100.0, "radius {}", p.radius());
        let labels: Vec<&str> = c.text_boxes().iter().map(|t| t.text).collect();
        assert!(labels.contains(&"0°") && labels.contains(&"90°") && !labels.contains(&"270°"), "{labels:?}");
    }

    #[test]
    fn mapping_uses_math_angles() {
        let p = PolarPlot::new(Point::from_xy(100.0, 100.0), 50.0, 2.0, (0.0, 2.0 * PI));
        let top = p.to_canvas(FRAC_PI_2, 2.0);
        assert!((top.x - 100.0).abs() < 1e-4 && (top.y - 50.0).abs() < 1e-4, "{top:?}");
        let right = p.to_canvas(0.0, 1.0);
        assert!((right.x - 125.0).abs() < 1e-4 && (right.y - 100.0).abs() < 1e-4);
        assert_eq!(p.label(2.0 * PI), "0°");
        assert_eq!(p.labels_from(FRAC_PI_2, true).label(0.0), "90°");
        assert_eq!(p.labels_from(FRAC_PI_2, true).label(PI), "90°");
    }

    #[test]
    fn hostile_input_never_panics() {
        let mut c = Canvas::new(100.0, 100.0, 1.0, Color::WHITE).unwrap();
        let s = Stroke::new(1.0, Color::BLACK);
        for theta in [(0.0, 0.0), (1e30, 1e30 + 1.0), (f64::NAN, 1.0), (-1e300, 1e300), (3.0, -3.0)] {
            for rect in [
                Rect::from_xywh(0.0, 0.0, 100.0, 100.0),
                Rect::from_xywh(0.0, 0.0, 0.0, 0.0),
                Rect::from_xywh(f32::NAN, 0.0, 1.0, 1.0),
            ] {
                let p = PolarPlot::fit(rect, 1.0, theta).labels_from(f64::NAN, true);
                p.draw_frame(&mut c);
                p.curve(&mut c, &|t| 1.0 / t, &s);
                p.polyline(&mut c, &[(0.0, f64::INFINITY), (1.0, 1.0)], &s);
            }
        }
    }

    #[test]
    fn bad_input_draws_nothing() {
        let mut c = Canvas::new(100.0, 100.0, 1.0, Color::WHITE).unwrap();
        PolarPlot::new(Point::from_xy(50.0, 50.0), 40.0, 0.0, (0.0, PI)).draw_frame(&mut c);
        PolarPlot::new(Point::from_xy(50.0, 50.0), f32::NAN, 1.0, (0.0, PI)).curve(
            &mut c,
            &|_| 1.0,
            &Stroke::new(1.0, Color::BLACK),
        );
        assert!(c.drawn().is_empty());
    }
}
