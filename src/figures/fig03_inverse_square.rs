//! Figure 3: the inverse-square law. Left, the light of a point source through a square of
//! area A at distance r spreads over 4A at 2r and 9A at 3r (a cabinet-projection sketch of
//! the pyramid of rays through the squares' corners). Right, 1/d² beside the practical
//! attenuation 1/(a0 + a1·d + a2·d²) on log–log axes: 1/d² grows without bound as d → 0,
//! the practical form never exceeds 1/a0.

use super::common::{COLOR_L, GREY, INK, SERIES, canvas, label_style, note_style, panel_title, rgb};
use super::{Figure, Options, Tr, tr};
use crate::draw::{Anchor, Axis, Canvas, Color, Corner, Grid, Plot, Point, Rect, Stroke};
use crate::error::Result;
use crate::lighting::Attenuation;
use glam::DVec3;

/// The figure.
pub const FIGURE: Figure = Figure {
    id: "fig03-inverse-square",
    number: 3,
    caption: tr("The inverse-square law", "Закон обратных квадратов"),
    not_computed: None,
    build,
};

const SKETCH: Tr = tr("The same light through $A$, $4A$, $9A$", "Один и тот же свет через $A$, $4A$, $9A$");
const PLOT: Tr = tr("Radial attenuation $f(d)$", "Радиальное затухание $f(d)$");
const SOURCE: Tr = tr("point source", "точечный ИС");
const NOTE: Tr = tr(
    "$I = P/A$: the same power, an area $∝ d^2$, so $I ∝ 1/d^2$",
    "$I = P/A$: мощность та же, площадь $∝ d^2$, значит $I ∝ 1/d^2$",
);
const DISTANCE: Tr = tr("distance $d$", "расстояние $d$");
const FACTOR: Tr = tr("attenuation $f(d)$", "затухание $f(d)$");
const INFINITE: Tr = tr("$1/d^2 → ∞$ as $d → 0$", "$1/d^2 → ∞$ при $d → 0$");
const BOUND: Tr = tr("dashed: the bound $1/a_0$", "штрихи: предел $1/a_0$");

/// Half the side of the square at distance r, in units of r.
const HALF_SIDE: f64 = 0.26;
/// Logical units per r in the sketch.
const UNIT: f32 = 96.0;
/// The oblique projection's depth axis: 0.75 long, 30° above the horizontal. A parallel
/// projection keeps the ratio of areas in parallel planes, so the drawn squares are 1 : 4 : 9.
const DEPTH: (f32, f32) = (0.75 * 0.866_025_4, 0.75 * 0.5);

/// The practical attenuations shown, with their legend formulas.
pub const SETS: [(Attenuation, &str); 3] = [
    (Attenuation { a0: 2.0, a1: 1.0, a2: 0.0 }, "$1/(2 + d)$"),
    (Attenuation { a0: 1.0, a1: 0.2, a2: 0.1 }, "$1/(1 + 0.2d + 0.1d^2)$"),
    (Attenuation { a0: 0.25, a1: 0.0, a2: 1.0 }, "$1/(0.25 + d^2)$"),
];

/// The plot's d range.
const D_RANGE: (f64, f64) = (0.1, 100.0);
/// The plot's f range.
const F_RANGE: (f64, f64) = (1e-4, 20.0);

fn build(options: &Options) -> Result<Canvas> {
    let grid = Grid { title_height: 30.0, gap_x: 28.0, ..Grid::new(1, 2) };
    let (w, h) = grid.canvas_size(450.0, 360.0);
    let mut c = canvas(w, h, options)?;
    let layout = grid.split(w, h);
    let (left, right) = (layout.panels[0], layout.panels[1]);
    panel_title(&mut c, left.title, SKETCH, options);
    panel_title(&mut c, right.title, PLOT, options);
    sketch(&mut c, left.content, options);
    plot(&mut c, right.content, options);
    Ok(c)
}

/// The sketch's projection: world (x along the rays in units of r, y up, z into the page)
/// onto the canvas, the source at `origin`.
#[derive(Clone, Copy, Debug)]
struct Cabinet {
    origin: Point,
}

impl Cabinet {
    fn at(&self, p: DVec3) -> Point {
        let (x, y, z) = (p.x as f32, p.y as f32, p.z as f32);
        Point::from_xy(self.origin.x + UNIT * (x + DEPTH.0 * z), self.origin.y - UNIT * (y + DEPTH.1 * z))
    }
}

/// The corners of the square at distance k·r, counter-clockwise seen from the source.
fn square(k: f64) -> [DVec3; 4] {
    let s = HALF_SIDE * k;
    [DVec3::new(k, -s, -s), DVec3::new(k, -s, s), DVec3::new(k, s, s), DVec3::new(k, s, -s)]
}

/// A point of the square at distance k·r from its parameters (u, v) ∈ [0, 1]².
fn on_square(k: f64, u: f64, v: f64) -> DVec3 {
    let s = HALF_SIDE * k;
    DVec3::new(k, -s + 2.0 * s * v, -s + 2.0 * s * u)
}

fn sketch(c: &mut Canvas, area: Rect, options: &Options) {
    let lang = options.lang;
    let note_h = 30.0;
    let body = Rect::from_ltrb(area.left, area.top, area.right, area.bottom - note_h);
    let proj = Cabinet { origin: Point::from_xy(body.left + 40.0, body.center().y - 12.0) };
    let ray = Stroke::new(1.2, COLOR_L);
    let axis = Stroke::new(1.0, GREY).dashed(5.0, 4.0);
    let fill = Color::from_rgba8(255, 196, 110, 90);
    let cell_fill = Color::from_rgba8(235, 140, 20, 150);
    let edge = Stroke::new(1.5, rgb(170, 95, 0));
    let inner = Stroke::new(0.8, rgb(190, 120, 30));

    c.line(proj.at(DVec3::ZERO), proj.at(DVec3::X * 3.0), &axis);
    let mut previous = [DVec3::ZERO; 4];
    for k in 1..=3 {
        let kf = f64::from(k);
        let corners = square(kf);
        // Rays from the last square (or the source) to this one's corners, then the square
        // over them, so the part of the pyramid behind a square shows through its tint.
        for (a, b) in previous.iter().zip(&corners) {
            c.line(proj.at(*a), proj.at(*b), &ray);
        }
        let outline: Vec<Point> = corners.iter().map(|&p| proj.at(p)).collect();
        c.polygon(&outline, Some(fill), None);
        // One cell of area A, then the k × k grid of such cells.
        let cell = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
            .map(|(u, v)| proj.at(on_square(kf, (u + f64::from(k - 1)) / kf, v / kf)));
        c.polygon(&cell, Some(cell_fill), None);
        for i in 1..k {
            let t = f64::from(i) / kf;
            c.line(proj.at(on_square(kf, t, 0.0)), proj.at(on_square(kf, t, 1.0)), &inner);
            c.line(proj.at(on_square(kf, 0.0, t)), proj.at(on_square(kf, 1.0, t)), &inner);
        }
        c.polygon(&outline, None, Some(&edge));
        let top = outline.iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
        let name = if k == 1 { "$A$".to_owned() } else { format!("${}A$", k * k) };
        c.text(
            Point::from_xy(proj.at(DVec3::X * kf).x, top - 6.0),
            &name,
            &label_style(),
            Anchor::BOTTOM_CENTER,
        );
        previous = corners;
    }
    source(c, proj.at(DVec3::ZERO));
    let below = proj.at(square(3.0)[0]).y;
    ruler(c, &proj, below + 26.0);
    c.text(
        Point::from_xy(proj.origin.x, proj.origin.y + 16.0),
        SOURCE.get(lang),
        &note_style(),
        Anchor::TOP_CENTER,
    );
    c.text(
        Point::from_xy(area.center().x, area.bottom - note_h / 2.0),
        NOTE.get(lang),
        &note_style(),
        Anchor::CENTER,
    );
}

/// The point source: a disc with short rays all round.
fn source(c: &mut Canvas, at: Point) {
    c.circle(at, 6.0, Some(rgb(255, 214, 80)), Some(&Stroke::new(1.5, COLOR_L)));
    for i in 0..8 {
        let a = i as f32 * std::f32::consts::FRAC_PI_4 + 0.4;
        let (dx, dy) = (a.cos(), -a.sin());
        let p = |r: f32| Point::from_xy(at.x + r * dx, at.y + r * dy);
        c.line(p(9.0), p(14.0), &Stroke::new(1.5, COLOR_L));
    }
}

/// Distances r, 2r, 3r from the source along a ruler at height `y`, with thin guides up to
/// the squares' lower edges.
fn ruler(c: &mut Canvas, proj: &Cabinet, y: f32) {
    let line = Stroke::new(1.0, INK);
    let guide = Stroke::new(0.8, GREY).dashed(2.0, 3.0);
    let x0 = proj.origin.x;
    c.line(Point::from_xy(x0, y), Point::from_xy(proj.at(DVec3::X * 3.0).x, y), &line);
    c.line(Point::from_xy(x0, y - 4.0), Point::from_xy(x0, y + 4.0), &line);
    c.line(Point::from_xy(x0, proj.origin.y + 34.0), Point::from_xy(x0, y - 4.0), &guide);
    for k in 1..=3 {
        let kf = f64::from(k);
        let bottom = proj.at(DVec3::new(kf, -HALF_SIDE * kf, 0.0));
        c.line(Point::from_xy(bottom.x, bottom.y + 3.0), Point::from_xy(bottom.x, y - 4.0), &guide);
        c.line(Point::from_xy(bottom.x, y - 4.0), Point::from_xy(bottom.x, y + 4.0), &line);
        let name = if k == 1 { "$r$".to_owned() } else { format!("${k}r$") };
        c.text(Point::from_xy(bottom.x, y + 7.0), &name, &label_style(), Anchor::TOP_CENTER);
    }
}

fn plot(c: &mut Canvas, area: Rect, options: &Options) {
    let lang = options.lang;
    let plot = Plot::new(
        area,
        Axis::log(D_RANGE.0, D_RANGE.1, DISTANCE.get(lang)),
        Axis::log(F_RANGE.0, F_RANGE.1, FACTOR.get(lang)),
    );
    plot.draw_frame(c);
    let frame = *plot.frame();
    let inverse = Stroke::new(2.5, INK);
    let strokes: Vec<Stroke> = (0..SETS.len()).map(|i| Stroke::new(2.0, SERIES[i])).collect();
    // The bounds 1/a0, dashed, under the curves.
    for ((att, _), stroke) in SETS.iter().zip(&strokes) {
        let bound = 1.0 / att.a0;
        plot.polyline(
            c,
            &[(D_RANGE.0, bound), (D_RANGE.1, bound)],
            &Stroke { width: 1.2, ..*stroke }.dashed(5.0, 4.0),
        );
    }
    plot.curve(c, &|d| 1.0 / (d * d), &inverse);
    for ((att, _), stroke) in SETS.iter().zip(&strokes) {
        plot.curve(c, &|d| att.factor(d), stroke);
    }
    // Where 1/d² leaves the top of the plot: the note starts right of the curve at the
    // note's lower edge, so the curve does not cross it.
    let top = frame.rect().top;
    let below = frame.from_canvas(Point::from_xy(0.0, top + 24.0)).1;
    let clear = frame.to_canvas(1.0 / below.sqrt(), below);
    c.text(Point::from_xy(clear.x + 6.0, top + 6.0), INFINITE.get(lang), &label_style(), Anchor::TOP_LEFT);
    let mut entries: Vec<(&str, Stroke)> = vec![("$1/d^2$", inverse)];
    entries.extend(SETS.iter().zip(&strokes).map(|((_, name), s)| (*name, *s)));
    let legend = plot.legend(c, &entries, Corner::BottomLeft);
    c.text(
        Point::from_xy(legend.left, legend.top - 4.0),
        BOUND.get(lang),
        &note_style().with_color(INK),
        Anchor::BOTTOM_LEFT,
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn squares_have_areas_one_four_nine_and_sit_on_the_rays() {
        let area = |k: f64| {
            let s = square(k);
            (s[1] - s[0]).cross(s[3] - s[0]).length()
        };
        for k in [1.0, 2.0, 3.0] {
            assert!((area(k) / area(1.0) - k * k).abs() < 1e-12, "square {k}: {}", area(k) / area(1.0));
            // Every corner lies on the ray from the source through the first square's corner.
            for (near, far) in square(1.0).iter().zip(square(k)) {
                assert!((far - k * *near).length() < 1e-12);
            }
        }
        // The projection is linear, so the drawn rays pass through the drawn corners.
        let proj = Cabinet { origin: Point::from_xy(10.0, 200.0) };
        let (a, b, m) = (proj.at(square(1.0)[2]), proj.at(square(3.0)[2]), proj.at(square(2.0)[2]));
        let cross = (b.x - a.x) * (m.y - a.y) - (b.y - a.y) * (m.x - a.x);
        assert!(cross.abs() < 1e-2, "{cross}");
    }

    #[test]
    fn practical_attenuation_is_bounded_by_one_over_a0() {
        for (att, _) in SETS {
            assert!(att.is_positive_for_all_distances());
            assert!((att.factor(0.0) - 1.0 / att.a0).abs() < 1e-15);
            for i in 0..1000 {
                let d = f64::from(i) * 0.1;
                assert!(att.factor(d) <= 1.0 / att.a0 + 1e-15);
            }
        }
        // 1/d² passes every bound close to 0.
        assert!(1.0 / (D_RANGE.0 * D_RANGE.0) > F_RANGE.1);
    }
}
