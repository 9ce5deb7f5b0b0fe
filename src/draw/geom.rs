//! Logical rectangles: the one geometry type every layout function returns.
//!
//! Unlike [`tiny_skia::Rect`], a [`Rect`] is plain data that can be empty or even
//! inverted, so layout arithmetic never has to unwrap an `Option`; conversion to a
//! tiny-skia rectangle happens only where something is painted.

use tiny_skia::Point;

/// An axis-aligned rectangle in logical units, y down (`top < bottom` when non-empty).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rect {
    /// Smallest x.
    pub left: f32,
    /// Smallest y (the top edge on screen).
    pub top: f32,
    /// Largest x.
    pub right: f32,
    /// Largest y (the bottom edge on screen).
    pub bottom: f32,
}

impl Rect {
    /// A rectangle from its left, top, right and bottom edges.
    #[must_use]
    pub const fn from_ltrb(left: f32, top: f32, right: f32, bottom: f32) -> Self {
        Rect { left, top, right, bottom }
    }

    /// A rectangle from its top-left corner, width and height.
    #[must_use]
    pub fn from_xywh(x: f32, y: f32, width: f32, height: f32) -> Self {
        Rect::from_ltrb(x, y, x + width, y + height)
    }

    /// A rectangle of the given size centred on `center`.
    #[must_use]
    pub fn from_center(center: Point, width: f32, height: f32) -> Self {
        Rect::from_xywh(center.x - width / 2.0, center.y - height / 2.0, width, height)
    }

    /// The bounding box of the finite points, or `None` when there is none.
    #[must_use]
    pub fn from_points(points: impl IntoIterator<Item = Point>) -> Option<Self> {
        let mut it = points.into_iter().filter(|p| p.is_finite());
        let first = it.next()?;
        let mut r = Rect::from_ltrb(first.x, first.y, first.x, first.y);
        for p in it {
            r.left = r.left.min(p.x);
            r.top = r.top.min(p.y);
            r.right = r.right.max(p.x);
            r.bottom = r.bottom.max(p.y);
        }
        Some(r)
    }

    /// Width (negative for an inverted rectangle).
    #[must_use]
    pub fn width(&self) -> f32 {
        self.right - self.left
    }

    /// Height (negative for an inverted rectangle).
    #[must_use]
    pub fn height(&self) -> f32 {
        self.bottom - self.top
    }

    /// The centre point.
    #[must_use]
    pub fn center(&self) -> Point {
        Point::from_xy((self.left + self.right) / 2.0, (self.top + self.bottom) / 2.0)
    }

    /// True when all four edges are finite numbers.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.left.is_finite() && self.top.is_finite() && self.right.is_finite() && self.bottom.is_finite()
    }

    /// True when the rectangle has no positive area (or is not finite).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        !(self.is_finite() && self.width() > 0.0 && self.height() > 0.0)
    }

    /// The rectangle shrunk by `d` on every side (grown when `d` is negative).
    #[must_use]
    pub fn inset(&self, d: f32) -> Self {
        Rect::from_ltrb(self.left + d, self.top + d, self.right - d, self.bottom - d)
    }

    /// The rectangle grown by `d` on every side.
    #[must_use]
    pub fn outset(&self, d: f32) -> Self {
        self.inset(-d)
    }

    /// The rectangle moved by `(dx, dy)`.
    #[must_use]
    pub fn translate(&self, dx: f32, dy: f32) -> Self {
        Rect::from_ltrb(self.left + dx, self.top + dy, self.right + dx, self.bottom + dy)
    }

    /// True when the two rectangles share an area larger than `1e-3` in both directions;
    /// rectangles that merely touch do not intersect.
    #[must_use]
    pub fn intersects(&self, other: &Rect) -> bool {
        const EPS: f32 = 1e-3;
        self.left.max(other.left) + EPS < self.right.min(other.right)
            && self.top.max(other.top) + EPS < self.bottom.min(other.bottom)
    }

    /// The common part, or `None` when it is empty.
    #[must_use]
    pub fn intersection(&self, other: &Rect) -> Option<Rect> {
        let r = Rect::from_ltrb(
            self.left.max(other.left),
            self.top.max(other.top),
            self.right.min(other.right),
            self.bottom.min(other.bottom),
        );
        (r.is_finite() && r.width() >= 0.0 && r.height() >= 0.0).then_some(r)
    }

    /// The smallest rectangle holding both.
    #[must_use]
    pub fn union(&self, other: &Rect) -> Rect {
        Rect::from_ltrb(
            self.left.min(other.left),
            self.top.min(other.top),
            self.right.max(other.right),
            self.bottom.max(other.bottom),
        )
    }

    /// True when `other` lies inside `self`, allowing it to stick out by `eps`.
    #[must_use]
    pub fn contains_rect(&self, other: &Rect, eps: f32) -> bool {
        other.left >= self.left - eps
            && other.top >= self.top - eps
            && other.right <= self.right + eps
            && other.bottom <= self.bottom + eps
    }

    /// True when the point lies inside or on the border.
    #[must_use]
    pub fn contains(&self, p: Point) -> bool {
        p.x >= self.left && p.x <= self.right && p.y >= self.top && p.y <= self.bottom
    }

    /// The tiny-skia rectangle, `None` when empty or not finite.
    pub(crate) fn to_skia(self) -> Option<tiny_skia::Rect> {
        if self.is_empty() {
            return None;
        }
        tiny_skia::Rect::from_ltrb(self.left, self.top, self.right, self.bottom)
    }
}

impl From<tiny_skia::Rect> for Rect {
    fn from(r: tiny_skia::Rect) -> Self {
        Rect::from_ltrb(r.left(), r.top(), r.right(), r.bottom())
    }
}

/// The unit vector at math-sense angle `a` (counter-clockwise, y up) in canvas
/// coordinates (y down).
pub(crate) fn dir(a: f32) -> Point {
    Point::from_xy(a.cos(), -a.sin())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn touching_rects_do_not_intersect() {
        let a = Rect::from_xywh(0.0, 0.0, 10.0, 10.0);
        assert!(!a.intersects(&Rect::from_xywh(10.0, 0.0, 5.0, 5.0)));
        assert!(a.intersects(&Rect::from_xywh(9.0, 9.0, 5.0, 5.0)));
        assert!(a.contains_rect(&a.inset(1.0), 0.0));
        assert!(!a.contains_rect(&a.outset(1.0), 0.5));
    }

    #[test]
    fn bounding_box_skips_nan() {
        let r = Rect::from_points([
            Point::from_xy(1.0, 2.0),
            Point::from_xy(f32::NAN, 0.0),
            Point::from_xy(-1.0, 5.0),
        ])
        .unwrap();
        assert_eq!(r, Rect::from_ltrb(-1.0, 2.0, 1.0, 5.0));
        assert!(Rect::from_points([Point::from_xy(f32::NAN, 0.0)]).is_none());
    }
}
