//! The data → canvas mapping of a plot: a logical rectangle, an x and a y range, a
//! linear or log10 scale per axis, y flipped so larger values are higher.
//!
//! A frame only maps numbers; it draws nothing. Values a log axis cannot show (zero,
//! negative) and non-finite values map to NaN, which every drawing call skips.

use tiny_skia::Point;

use super::geom::Rect;

/// How an axis maps values onto its length.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Scale {
    /// Equal distances for equal differences.
    #[default]
    Linear,
    /// Equal distances for equal ratios (log10); the range must be positive.
    Log,
}

/// One axis of the mapping, in transformed units (log10 for a log axis).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Map {
    a: f64,
    b: f64,
    log: bool,
}

impl Map {
    fn new((lo, hi): (f64, f64), scale: Scale) -> Map {
        let log = scale == Scale::Log;
        let t = |v: f64| if log { if v > 0.0 { v.log10() } else { f64::NAN } } else { v };
        Map { a: t(lo), b: t(hi), log }
    }

    /// 0 at the range start, 1 at its end.
    fn unit(&self, v: f64) -> f64 {
        let t = if self.log { if v > 0.0 { v.log10() } else { f64::NAN } } else { v };
        if self.b == self.a {
            if t == self.a { 0.5 } else { f64::NAN }
        } else {
            (t - self.a) / (self.b - self.a)
        }
    }

    fn value(&self, u: f64) -> f64 {
        let t = self.a + u * (self.b - self.a);
        if self.log { 10f64.powf(t) } else { t }
    }
}

/// A data → canvas mapping for one plot area.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    rect: Rect,
    x: Map,
    y: Map,
}

impl Frame {
    /// Maps `x_range` onto `rect`'s width (left to right) and `y_range` onto its
    /// height (bottom to top). A reversed range flips that axis; a log axis needs a
    /// positive range, otherwise everything maps to NaN.
    #[must_use]
    pub fn new(
        rect: Rect,
        x_range: (f64, f64),
        x_scale: Scale,
        y_range: (f64, f64),
        y_scale: Scale,
    ) -> Frame {
        Frame { rect, x: Map::new(x_range, x_scale), y: Map::new(y_range, y_scale) }
    }

    /// The logical rectangle the ranges map onto.
    #[must_use]
    pub fn rect(&self) -> Rect {
        self.rect
    }

    /// The canvas point of a data point (NaN coordinates when it cannot be shown).
    #[must_use]
    pub fn to_canvas(self, x: f64, y: f64) -> Point {
        let (px, py) = self.to_canvas_f64(x, y);
        Point::from_xy(px as f32, py as f32)
    }

    /// [`Frame::to_canvas`] in double precision (for clipping far-away points).
    pub(crate) fn to_canvas_f64(self, x: f64, y: f64) -> (f64, f64) {
        let r = self.rect;
        let px = f64::from(r.left) + self.x.unit(x) * f64::from(r.width());
        let py = f64::from(r.bottom) - self.y.unit(y) * f64::from(r.height());
        (px, py)
    }

    /// The data point at a canvas point (inverse of [`Frame::to_canvas`]).
    #[must_use]
    pub fn from_canvas(&self, p: Point) -> (f64, f64) {
        let r = self.rect;
        let ux = f64::from(p.x - r.left) / f64::from(r.width());
        let uy = f64::from(r.bottom - p.y) / f64::from(r.height());
        (self.x.value(ux), self.y.value(uy))
    }

    /// The x value at fraction `u` of the width (0 = left edge), following the scale.
    pub(crate) fn x_at_unit(&self, u: f64) -> f64 {
        self.x.value(u)
    }

    /// True when the data point maps inside the rectangle (borders included).
    #[must_use]
    pub fn contains(&self, x: f64, y: f64) -> bool {
        let (ux, uy) = (self.x.unit(x), self.y.unit(y));
        (0.0..=1.0).contains(&ux) && (0.0..=1.0).contains(&uy)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const R: Rect = Rect::from_ltrb(10.0, 20.0, 110.0, 70.0);

    #[test]
    fn linear_mapping_flips_y_and_round_trips() {
        let f = Frame::new(R, (0.0, 10.0), Scale::Linear, (-1.0, 1.0), Scale::Linear);
        assert_eq!(f.to_canvas(0.0, -1.0), Point::from_xy(10.0, 70.0));
        assert_eq!(f.to_canvas(10.0, 1.0), Point::from_xy(110.0, 20.0));
        assert_eq!(f.to_canvas(5.0, 0.0), Point::from_xy(60.0, 45.0));
        for (x, y) in [(0.3, 0.7), (9.9, -0.99), (4.0, 0.0)] {
            let (bx, by) = f.from_canvas(f.to_canvas(x, y));
            assert!((bx - x).abs() < 1e-5 && (by - y).abs() < 1e-5, "({x}, {y}) -> ({bx}, {by})");
        }
        assert!(f.contains(5.0, 0.0) && !f.contains(11.0, 0.0));
    }

    #[test]
    fn log_mapping_is_even_in_decades() {
        let f = Frame::new(R, (1.0, 1000.0), Scale::Log, (0.01, 1.0), Scale::Log);
        let xs: Vec<f32> = [1.0, 10.0, 100.0, 1000.0].iter().map(|&x| f.to_canvas(x, 1.0).x).collect();
        for w in xs.windows(2) {
            assert!((w[1] - w[0] - 100.0 / 3.0).abs() < 1e-3, "{xs:?}");
        }
        assert!((f.to_canvas(1.0, 0.1).y - 45.0).abs() < 1e-4);
        let (x, y) = f.from_canvas(f.to_canvas(31.6, 0.05));
        assert!((x / 31.6 - 1.0).abs() < 1e-5 && (y / 0.05 - 1.0).abs() < 1e-5);
        assert!(f.to_canvas(0.0, 1.0).x.is_nan() && f.to_canvas(-3.0, 1.0).x.is_nan());
        assert!(f.to_canvas(10.0, f64::NAN).y.is_nan());
    }

    #[test]
    fn degenerate_ranges_do_not_panic() {
        let f = Frame::new(R, (1.0, 1.0), Scale::Linear, (0.0, 1.0), Scale::Log);
        assert_eq!(f.to_canvas(1.0, 1.0).x, 60.0);
        assert!(f.to_canvas(2.0, 1.0).x.is_nan());
        assert!(f.to_canvas(1.0, 0.5).y.is_nan(), "log range starting at 0 is invalid");
    }
}
