//! Cartesian plots: a frame with grid, ticks, tick labels and axis titles laid out
//! inside a given rectangle, curves of functions, scatter points with labels, legends.
//!
//! [`Plot::new`] measures the tick labels and titles first and shrinks the data area
//! until everything fits inside the rectangle it was given, so a figure only decides
//! where the whole plot goes. The data → canvas mapping is a [`Frame`]; ticks come from
//! the [`Axis`]. Curves are clipped to the data area (widened by half the stroke, so a
//! curve running along a border is not cut in half), never drawn over the axes.
//!
//! Grid and frame lines are snapped to the device pixel grid so they stay crisp;
//! data are not snapped.

use tiny_skia::{Color, Point};

use super::axis::{Axis, Tick};
use super::canvas::Canvas;
use super::frame::{Frame, Scale};
use super::geom::Rect;
use super::sample::{clip, finite_pieces, sample};
use super::style::Stroke;
use super::text::{Anchor, TextMetrics, TextStyle, anchored_box, measure};

/// Colours, sizes and strokes of a plot's furniture.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlotStyle {
    /// Tick labels.
    pub tick_text: TextStyle,
    /// Axis titles.
    pub title_text: TextStyle,
    /// Legend entries and point labels.
    pub label_text: TextStyle,
    /// The frame around the data area and the ticks.
    pub axis: Stroke,
    /// Grid lines at major ticks.
    pub grid: Stroke,
    /// Grid lines at minor ticks (log axes).
    pub minor_grid: Stroke,
    /// Length of the outward ticks.
    pub tick_length: f32,
    /// Gap between ticks, labels and titles.
    pub pad: f32,
}

impl Default for PlotStyle {
    fn default() -> Self {
        PlotStyle {
            tick_text: TextStyle::new(12.0).with_color(Color::from_rgba8(40, 40, 40, 255)),
            title_text: TextStyle::new(14.0),
            label_text: TextStyle::new(13.0),
            axis: Stroke::new(1.0, Color::from_rgba8(60, 60, 60, 255)),
            grid: Stroke::new(1.0, Color::from_rgba8(225, 225, 225, 255)),
            minor_grid: Stroke::new(1.0, Color::from_rgba8(240, 240, 240, 255)),
            tick_length: 4.0,
            pad: 4.0,
        }
    }
}

/// A corner of the data area (for legends).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Corner {
    /// Upper left.
    TopLeft,
    /// Upper right.
    TopRight,
    /// Lower left.
    BottomLeft,
    /// Lower right.
    BottomRight,
}

/// The shape of a scatter marker.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MarkerShape {
    /// A disc.
    Circle,
    /// An axis-aligned square.
    Square,
    /// A square on its corner.
    Diamond,
    /// An upward triangle.
    Triangle,
}

/// A scatter marker: shape, size (diameter in logical units), fill and outline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Marker {
    /// Shape.
    pub shape: MarkerShape,
    /// Diameter (or side) in logical units.
    pub size: f32,
    /// Fill colour.
    pub fill: Color,
    /// Optional outline.
    pub stroke: Option<Stroke>,
}

impl Marker {
    /// A filled disc of diameter `size`.
    #[must_use]
    pub fn circle(size: f32, fill: Color) -> Marker {
        Marker { shape: MarkerShape::Circle, size, fill, stroke: None }
    }
}

/// A laid-out Cartesian plot: axes, style and the data area inside its rectangle.
#[derive(Clone, Debug)]
pub struct Plot {
    x: Axis,
    y: Axis,
    style: PlotStyle,
    outer: Rect,
    frame: Frame,
    x_ticks: Vec<Tick>,
    y_ticks: Vec<Tick>,
}

impl Plot {
    /// Lays out a plot with the default style filling `rect` (labels included).
    #[must_use]
    pub fn new(rect: Rect, x: Axis, y: Axis) -> Plot {
        Plot::with_style(rect, x, y, PlotStyle::default())
    }

    /// Lays out a plot with the given style filling `rect` (labels included).
    ///
    /// The number of ticks follows the data area: about one x label per 70 units and one
    /// y label per 45 units. If `rect` is too small for the labels, the data area
    /// collapses to nothing and the plot draws only what fits.
    #[must_use]
    pub fn with_style(rect: Rect, x: Axis, y: Axis, style: PlotStyle) -> Plot {
        let mut area = rect.inset(30.0);
        let mut plot = Plot {
            x,
            y,
            style,
            outer: rect,
            frame: Frame::new(area, (0.0, 1.0), Scale::Linear, (0.0, 1.0), Scale::Linear),
            x_ticks: Vec::new(),
            y_ticks: Vec::new(),
        };
        // Twice: tick counts depend on the area, margins on the tick labels.
        for _ in 0..2 {
            plot.x_ticks = plot.x.ticks(target(area.width(), 70.0));
            plot.y_ticks = plot.y.ticks(target(area.height(), 45.0));
            area = plot.data_area();
            plot.frame = Frame::new(area, plot.x.range, plot.x.scale, plot.y.range, plot.y.scale);
        }
        plot
    }

    /// The data area: `rect` minus the margins for tick labels and titles.
    fn data_area(&self) -> Rect {
        let s = &self.style;
        let labels = |ticks: &[Tick]| -> Vec<(f64, TextMetrics)> {
            ticks
                .iter()
                .filter_map(|t| t.label.as_ref().map(|l| (t.value, measure(l, &s.tick_text))))
                .collect()
        };
        let (xl, yl) = (labels(&self.x_ticks), labels(&self.y_ticks));
        let title_h =
            |label: &str| if label.is_empty() { 0.0 } else { measure(label, &s.title_text).height() + s.pad };
        let label_h = xl.iter().map(|l| l.1.height()).fold(0.0, f32::max);
        let label_w = yl.iter().map(|l| l.1.width).fold(0.0, f32::max);
        let reach = s.tick_length + s.pad;
        let mut left = reach + label_w + s.pad + title_h(&self.y.label);
        let bottom = self.x_label_gap() + label_h + s.pad + title_h(&self.x.label);
        // The top y label is centred (at `middle`) on the top edge.
        let top = yl.iter().map(|l| l.1.ascent - l.1.middle).fold(s.axis.width, f32::max);
        let mut right = s.axis.width;
        // Labels centred on ticks near the ends stick out sideways.
        let r = self.outer;
        let unit = Frame::new(
            Rect::from_ltrb(0.0, 0.0, 1.0, 1.0),
            self.x.range,
            self.x.scale,
            (0.0, 1.0),
            Scale::Linear,
        );
        let width = (r.width() - left - right).max(0.0);
        for &(v, m) in &xl {
            let (u, w) = (unit.to_canvas(v, 0.0).x, m.width);
            if u.is_finite() {
                left = left.max(w / 2.0 - u * width + 1.0);
                right = right.max(w / 2.0 - (1.0 - u) * width + 1.0);
            }
        }
        let a = Rect::from_ltrb(r.left + left, r.top + top, r.right - right, r.bottom - bottom);
        if a.width() <= 0.0 || a.height() <= 0.0 { Rect::from_xywh(a.left, a.top, 0.0, 0.0) } else { a }
    }

    /// Distance from the data area's bottom to the top of the x tick labels: below the
    /// ticks, and below the lowest y tick label (centred on the bottom edge) so the two
    /// never meet in the corner.
    fn x_label_gap(&self) -> f32 {
        let s = &self.style;
        let m = measure("0", &s.tick_text);
        (s.tick_length + s.pad).max(m.middle + m.descent + 1.0)
    }

    /// The data → canvas mapping of the data area.
    #[must_use]
    pub fn frame(&self) -> &Frame {
        &self.frame
    }

    /// The data area (inside the axes).
    #[must_use]
    pub fn area(&self) -> Rect {
        self.frame.rect()
    }

    /// The ticks of the x axis, as laid out.
    #[must_use]
    pub fn x_ticks(&self) -> &[Tick] {
        &self.x_ticks
    }

    /// The ticks of the y axis, as laid out.
    #[must_use]
    pub fn y_ticks(&self) -> &[Tick] {
        &self.y_ticks
    }

    /// Draws the grid, the frame, the ticks, the tick labels and the axis titles
    /// (the y title turned to read bottom to top).
    pub fn draw_frame(&self, canvas: &mut Canvas) {
        canvas.group("plot", |canvas| {
            let (a, s, f) = (self.area(), &self.style, &self.frame);
            if a.is_empty() {
                return;
            }
            let inside = |v: f32, lo: f32, hi: f32| v >= lo - 0.01 && v <= hi + 0.01;
            // Grid, minor first so majors cover them.
            for major in [false, true] {
                let st = if major { s.grid } else { s.minor_grid };
                for t in self.x_ticks.iter().filter(|t| t.label.is_some() == major) {
                    let x = f.to_canvas(t.value, 0.0).x;
                    if inside(x, a.left, a.right) {
                        let x = canvas.snap(x, st.width);
                        canvas.line(Point::from_xy(x, a.top), Point::from_xy(x, a.bottom), &st);
                    }
                }
                for t in self.y_ticks.iter().filter(|t| t.label.is_some() == major) {
                    let y = f.to_canvas(1.0, t.value).y;
                    if inside(y, a.top, a.bottom) {
                        let y = canvas.snap(y, st.width);
                        canvas.line(Point::from_xy(a.left, y), Point::from_xy(a.right, y), &st);
                    }
                }
            }
            let w = s.axis.width;
            let snapped = Rect::from_ltrb(
                canvas.snap(a.left, w),
                canvas.snap(a.top, w),
                canvas.snap(a.right, w),
                canvas.snap(a.bottom, w),
            );
            canvas.stroke_rect(snapped, &s.axis);
            let tick_len = |t: &Tick| if t.label.is_some() { s.tick_length } else { s.tick_length * 0.6 };
            let label_gap = s.tick_length + s.pad;
            let x_label_gap = self.x_label_gap();
            for t in &self.x_ticks {
                let x = f.to_canvas(t.value, 0.0).x;
                if !inside(x, a.left, a.right) {
                    continue;
                }
                let xs = canvas.snap(x, w);
                canvas.line(
                    Point::from_xy(xs, snapped.bottom),
                    Point::from_xy(xs, snapped.bottom + tick_len(t)),
                    &s.axis,
                );
                if let Some(l) = &t.label {
                    canvas.text(
                        Point::from_xy(x, a.bottom + x_label_gap),
                        l,
                        &s.tick_text,
                        Anchor::TOP_CENTER,
                    );
                }
            }
            for t in &self.y_ticks {
                let y = f.to_canvas(1.0, t.value).y;
                if !inside(y, a.top, a.bottom) {
                    continue;
                }
                let ys = canvas.snap(y, w);
                canvas.line(
                    Point::from_xy(snapped.left - tick_len(t), ys),
                    Point::from_xy(snapped.left, ys),
                    &s.axis,
                );
                if let Some(l) = &t.label {
                    canvas.text(Point::from_xy(a.left - label_gap, y), l, &s.tick_text, Anchor::MIDDLE_RIGHT);
                }
            }
            let r = self.outer;
            if !self.x.label.is_empty() {
                canvas.text(
                    Point::from_xy(a.center().x, r.bottom),
                    &self.x.label,
                    &s.title_text,
                    Anchor::BOTTOM_CENTER,
                );
            }
            if !self.y.label.is_empty() {
                let m = measure(&self.y.label, &s.title_text);
                let at = Point::from_xy(r.left + m.height() / 2.0, a.center().y);
                canvas.text_rotated(
                    at,
                    &self.y.label,
                    &s.title_text,
                    Anchor::CENTER,
                    std::f32::consts::FRAC_PI_2,
                );
            }
        });
    }

    /// The rectangle curves are clipped to: the data area widened by half a stroke.
    fn clip_rect(&self, stroke: &Stroke) -> Rect {
        self.area().outset(stroke.width.max(0.0) / 2.0)
    }

    /// Draws `y = f(x)` across the x range, sampled adaptively to within 0.1 device
    /// pixel (on a log x axis, in log space); clipped to the data area; undefined
    /// values (NaN, ∞, ≤ 0 on a log y axis) leave gaps.
    pub fn curve(&self, canvas: &mut Canvas, f: &dyn Fn(f64) -> f64, stroke: &Stroke) {
        canvas.group("curve", |canvas| {
            let fr = self.frame;
            let map = |u: f64| {
                let x = fr.x_at_unit(u);
                fr.to_canvas_f64(x, f(x))
            };
            let clip_rect = self.clip_rect(stroke);
            let pieces = sample(&map, clip_rect, 0.1 / f64::from(canvas.scale()));
            self.draw_pieces(canvas, &pieces, stroke);
        });
    }

    /// Draws a polyline through data points, clipped to the data area; points that
    /// cannot be shown split the line.
    pub fn polyline(&self, canvas: &mut Canvas, points: &[(f64, f64)], stroke: &Stroke) {
        canvas.group("curve", |canvas| {
            let screen: Vec<(f64, f64)> =
                points.iter().map(|&(x, y)| self.frame.to_canvas_f64(x, y)).collect();
            self.draw_pieces(canvas, &finite_pieces(&screen), stroke);
        });
    }

    fn draw_pieces(&self, canvas: &mut Canvas, pieces: &[Vec<(f64, f64)>], stroke: &Stroke) {
        let clip_rect = self.clip_rect(stroke);
        canvas.with_clip_rect(clip_rect, |c| {
            for piece in pieces {
                for run in clip(piece, clip_rect) {
                    c.polyline(&run, stroke);
                }
            }
        });
    }

    /// Draws scatter markers at data points and, for each non-empty `labels[i]`, a
    /// label next to point `i`: the first of eight positions around the marker
    /// (upper right first) that stays inside the data area and clear of every marker and
    /// earlier label. Points outside the area are skipped. Returns the label boxes.
    ///
    /// # Panics
    /// Never: every label has candidate positions to choose from.
    pub fn points(
        &self,
        canvas: &mut Canvas,
        points: &[(f64, f64)],
        marker: &Marker,
        labels: &[&str],
    ) -> Vec<Rect> {
        let a = self.area();
        let shown: Vec<(usize, Point)> = points
            .iter()
            .enumerate()
            .map(|(i, &(x, y))| (i, self.frame.to_canvas(x, y)))
            .filter(|(_, p)| p.is_finite() && a.outset(0.01).contains(*p))
            .collect();
        let half = marker.size.max(0.0) / 2.0;
        for &(_, p) in &shown {
            draw_marker(canvas, p, marker);
        }
        let mut taken: Vec<Rect> =
            shown.iter().map(|(_, p)| Rect::from_center(*p, 2.0 * half + 2.0, 2.0 * half + 2.0)).collect();
        let mut boxes = Vec::new();
        let style = &self.style.label_text;
        for &(i, p) in &shown {
            let Some(label) = labels.get(i).filter(|l| !l.is_empty()) else { continue };
            let m = measure(label, style);
            let fits = |r: &Rect| a.contains_rect(r, 0.01) && !taken.iter().any(|t| t.intersects(r));
            let overlap = |r: &Rect| -> f32 {
                let outside = if a.contains_rect(r, 0.01) { 0.0 } else { 1e6 };
                outside
                    + taken
                        .iter()
                        .filter_map(|t| t.intersection(r))
                        .map(|x| x.width() * x.height())
                        .sum::<f32>()
            };
            // Eight spots around the point, then the same further out (with a leader line);
            // if none is free, the one that overlaps least.
            let mut candidates = Vec::with_capacity(32);
            for ring in 0..4 {
                let d = half + 3.0 + ring as f32 * (m.ascent + m.descent + 4.0);
                let k = d * std::f32::consts::FRAC_1_SQRT_2;
                for (off, anchor) in [
                    ((k, -k), Anchor::BOTTOM_LEFT),
                    ((-k, -k), Anchor::BOTTOM_RIGHT),
                    ((k, k), Anchor::TOP_LEFT),
                    ((-k, k), Anchor::TOP_RIGHT),
                    ((d, 0.0), Anchor::MIDDLE_LEFT),
                    ((-d, 0.0), Anchor::MIDDLE_RIGHT),
                    ((0.0, -d), Anchor::BOTTOM_CENTER),
                    ((0.0, d), Anchor::TOP_CENTER),
                ] {
                    let at = Point::from_xy(p.x + off.0, p.y + off.1);
                    candidates.push((ring, at, anchor, anchored_box(at, &m, anchor)));
                }
            }
            let chosen = candidates.iter().find(|c| fits(&c.3)).unwrap_or_else(|| {
                candidates
                    .iter()
                    .min_by(|x, y| overlap(&x.3).total_cmp(&overlap(&y.3)))
                    .expect("32 candidates")
            });
            let (ring, at, anchor, _) = *chosen;
            if ring > 0 {
                canvas.line(p, at, &Stroke::new(0.8, Color::from_rgba8(140, 140, 140, 255)));
            }
            let r = canvas.text(at, label, style, anchor);
            taken.push(r);
            boxes.push(r);
        }
        boxes
    }

    /// Draws a boxed legend in a corner of the data area: one row per entry, a line
    /// sample in the entry's stroke followed by its label markup. Returns the box.
    pub fn legend(&self, canvas: &mut Canvas, entries: &[(&str, Stroke)], corner: Corner) -> Rect {
        canvas.group("legend", |canvas| {
            let style = &self.style.label_text;
            let (pad, sample_len, gap, inset) = (6.0, 26.0, 8.0, 8.0);
            if entries.is_empty() {
                return Rect::default();
            }
            let ms: Vec<_> = entries.iter().map(|(l, _)| measure(l, style)).collect();
            let asc = ms.iter().map(|m| m.ascent).fold(0.0, f32::max);
            let desc = ms.iter().map(|m| m.descent).fold(0.0, f32::max);
            let text_w = ms.iter().map(|m| m.width).fold(0.0, f32::max);
            let row = (asc + desc + 3.0).max(style.size * 1.3);
            let (w, h) = (pad * 2.0 + sample_len + gap + text_w, pad * 2.0 + row * entries.len() as f32);
            let a = self.area();
            let (x, y) = match corner {
                Corner::TopLeft => (a.left + inset, a.top + inset),
                Corner::TopRight => (a.right - inset - w, a.top + inset),
                Corner::BottomLeft => (a.left + inset, a.bottom - inset - h),
                Corner::BottomRight => (a.right - inset - w, a.bottom - inset - h),
            };
            let bx = Rect::from_xywh(x, y, w, h);
            canvas.fill_rect(bx, Color::from_rgba8(255, 255, 255, 235));
            let bw = 1.0;
            let frame = Rect::from_ltrb(
                canvas.snap(bx.left, bw),
                canvas.snap(bx.top, bw),
                canvas.snap(bx.right, bw),
                canvas.snap(bx.bottom, bw),
            );
            canvas.stroke_rect(frame, &Stroke::new(bw, Color::from_rgba8(190, 190, 190, 255)));
            for (i, (label, stroke)) in entries.iter().enumerate() {
                let top = y + pad + row * i as f32;
                let baseline = top + (row - asc - desc) / 2.0 + asc;
                // The line sample sits at the height of a minus sign (the math axis).
                let ly = baseline - 0.3 * style.size;
                canvas.line(Point::from_xy(x + pad, ly), Point::from_xy(x + pad + sample_len, ly), stroke);
                canvas.text(
                    Point::from_xy(x + pad + sample_len + gap, baseline),
                    label,
                    style,
                    Anchor::BASELINE_LEFT,
                );
            }
            bx
        })
    }
}

/// About one tick per `per` units, between 2 and 10.
fn target(len: f32, per: f32) -> usize {
    if len.is_finite() { (len / per).round().clamp(2.0, 10.0) as usize } else { 5 }
}

fn draw_marker(canvas: &mut Canvas, p: Point, marker: &Marker) {
    let r = marker.size / 2.0;
    let stroke = marker.stroke.as_ref();
    let pts = |v: &[(f32, f32)]| {
        v.iter().map(|&(x, y)| Point::from_xy(p.x + x * r, p.y + y * r)).collect::<Vec<_>>()
    };
    match marker.shape {
        MarkerShape::Circle => canvas.circle(p, r, Some(marker.fill), stroke),
        MarkerShape::Square => canvas.polygon(
            &pts(&[(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]),
            Some(marker.fill),
            stroke,
        ),
        MarkerShape::Diamond => canvas.polygon(
            &pts(&[(0.0, -1.3), (1.3, 0.0), (0.0, 1.3), (-1.3, 0.0)]),
            Some(marker.fill),
            stroke,
        ),
        MarkerShape::Triangle => {
            canvas.polygon(&pts(&[(0.0, -1.2), (1.1, 0.8), (-1.1, 0.8)]), Some(marker.fill), stroke);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::canvas::Drawn;
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn canvas() -> Canvas {
        Canvas::new(400.0, 300.0, 1.0, Color::WHITE).unwrap()
    }

    #[test]
    fn frame_labels_fit_and_do_not_overlap() {
        for (x, y) in [
            (Axis::degrees(0.0, FRAC_PI_2, "angle $θ$"), Axis::linear(0.0, 1.0, "$cos^α θ$")),
            (Axis::log(0.1, 1000.0, "distance $d$"), Axis::log(1e-6, 10.0, "intensity")),
            (Axis::linear(-12345.0, 67890.0, "x"), Axis::linear(-1.0, 1e-3, "")),
        ] {
            let mut c = canvas();
            let rect = Rect::from_xywh(10.0, 10.0, 380.0, 280.0);
            let p = Plot::new(rect, x, y);
            p.draw_frame(&mut c);
            assert!(c.overlapping_text().is_empty(), "{:?}", c.overlapping_text());
            for d in c.drawn() {
                assert!(rect.contains_rect(&d.bounds(), 0.6), "{d:?} outside {rect:?}");
            }
            assert!(p.area().width() > 250.0 && p.area().height() > 180.0, "{:?}", p.area());
        }
    }

    #[test]
    fn curve_is_clipped_to_the_area() {
        let mut c = canvas();
        let p = Plot::new(
            Rect::from_xywh(0.0, 0.0, 400.0, 300.0),
            Axis::linear(0.0, 5.0, ""),
            Axis::linear(0.0, 1.0, ""),
        );
        let s = Stroke::new(2.0, Color::BLACK);
        p.curve(&mut c, &|d| 1.0 / (d * d), &s);
        let area = p.area().outset(1.0 + 1e-3);
        assert!(!c.drawn().is_empty());
        for d in c.drawn() {
            assert!(area.contains_rect(&d.bounds(), 0.0), "{d:?}");
        }
        // No ink above the area's top edge.
        let top = (p.area().top - 3.0) as u32;
        for x in 0..400 {
            assert_eq!(c.to_pixmap().unwrap().pixel(x, top).unwrap().red(), 255, "ink at x = {x}");
        }
    }

    #[test]
    fn point_labels_avoid_markers_and_each_other() {
        let mut c = canvas();
        let p = Plot::new(
            Rect::from_xywh(0.0, 0.0, 400.0, 300.0),
            Axis::log(1.0, 100.0, ""),
            Axis::log(1.0, 100.0, ""),
        );
        let pts = [(2.0, 2.0), (2.2, 2.1), (2.4, 2.0), (90.0, 90.0), (50.0, 95.0)];
        let boxes = p.points(&mut c, &pts, &Marker::circle(6.0, Color::BLACK), &["A", "B", "C", "D", "E"]);
        assert_eq!(boxes.len(), 5);
        assert!(c.overlapping_text().is_empty());
        for (b, &(x, y)) in boxes.iter().zip(&pts) {
            let m = p.frame().to_canvas(x, y);
            assert!(!b.intersects(&Rect::from_center(m, 6.0, 6.0)), "label {b:?} covers its marker");
        }
    }

    #[test]
    fn layout_is_the_same_at_every_scale() {
        let draw = |scale: f32| {
            let mut c = Canvas::new(400.0, 300.0, scale, Color::WHITE).unwrap();
            let p = Plot::new(
                Rect::from_xywh(5.0, 5.0, 390.0, 290.0),
                Axis::degrees(0.0, FRAC_PI_2, "$θ$"),
                Axis::log(0.01, 1.0, "$I$"),
            );
            p.draw_frame(&mut c);
            p.legend(&mut c, &[("$α = 2$", Stroke::new(1.0, Color::BLACK))], Corner::TopRight);
            p.points(&mut c, &[(0.3, 0.1)], &Marker::circle(5.0, Color::BLACK), &["$P$"]);
            let keep = |d: &&Drawn| matches!(d, Drawn::Text { .. } | Drawn::Arrow { .. });
            (c.drawn().iter().filter(keep).cloned().collect::<Vec<_>>(), c.to_pixmap().unwrap().width())
        };
        let ((one, w1), (two, w2)) = (draw(1.0), draw(2.0));
        assert_eq!((w1, w2), (400, 800));
        assert!(one.len() > 10);
        assert_eq!(one, two);
    }

    #[test]
    fn hostile_input_never_panics() {
        let mut c = Canvas::new(200.0, 150.0, 1.5, Color::WHITE).unwrap();
        let (nan, inf) = (f64::NAN, f64::INFINITY);
        let black = Stroke::new(1.0, Color::BLACK);
        let axes = [
            (Axis::linear(nan, 1.0, "$"), Axis::log(-1.0, 0.0, "}{")),
            (Axis::log(1e-300, 1e300, ""), Axis::linear(-1e308, 1e308, "")),
            (Axis::degrees(0.0, 1e20, "x"), Axis::linear(1.0, 1.0, "$x_$")),
            (Axis::linear(0.0, inf, ""), Axis::degrees(-inf, 0.0, "")),
        ];
        let rects = [
            Rect::from_xywh(0.0, 0.0, 200.0, 150.0),
            Rect::from_xywh(0.0, 0.0, 5.0, 5.0),
            Rect::from_xywh(f32::NAN, 0.0, 10.0, 10.0),
        ];
        for (x, y) in &axes {
            for rect in rects {
                let p = Plot::new(rect, x.clone(), y.clone());
                p.draw_frame(&mut c);
                p.curve(&mut c, &|x| 1.0 / x, &black);
                p.curve(&mut c, &|_| nan, &black);
                p.curve(&mut c, &|x| (x * 1e6).sin() * 1e300, &Stroke::new(f32::NAN, Color::BLACK));
                p.points(
                    &mut c,
                    &[(nan, 1.0), (1.0, inf), (0.5, 0.5)],
                    &Marker::circle(4.0, Color::BLACK),
                    &["a", "", "c", "d"],
                );
                p.legend(&mut c, &[("$", Stroke::new(f32::NAN, Color::BLACK))], Corner::BottomLeft);
                p.legend(&mut c, &[], Corner::TopLeft);
                p.polyline(&mut c, &[(nan, nan), (1.0, 1.0)], &black);
            }
        }
    }

    #[test]
    fn legend_sits_in_its_corner() {
        let mut c = canvas();
        let p = Plot::new(
            Rect::from_xywh(0.0, 0.0, 400.0, 300.0),
            Axis::linear(0.0, 1.0, "x"),
            Axis::linear(0.0, 1.0, "y"),
        );
        let s = Stroke::new(1.5, Color::BLACK);
        let r = p.legend(&mut c, &[("$α = 1$", s), ("$α = 100$", s.dashed(4.0, 2.0))], Corner::TopRight);
        assert!(p.area().contains_rect(&r, 0.0));
        assert!((p.area().right - r.right - 8.0).abs() < 1e-3);
        assert!(c.overlapping_text().is_empty());
    }
}
