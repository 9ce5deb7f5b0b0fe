//! Figure 9: how R is computed. L and its mirror image R are the sides of a rhombus
//! whose diagonal along N is R + L = 2(N·L)N; the other diagonal joins the tips of L and R
//! and crosses N at the projection (N·L)N of L onto N. Hence R = 2(N·L)N − L, and the
//! angle γ between R and V follows from R·V = 2(N·L)(N·V) − (L·V).
//!
//! The scene (surface, L, V) is the one of figures 2 and 13.

use super::common::{COLOR_L, COLOR_N, COLOR_R, COLOR_V, canvas, label_style, note_style, rgb};
use super::diagram::{Diagram, HELPER, Surface, UNIT, label_beyond, notes, unit, vector_style, vectors};
use super::{Figure, Options, Tr, tr};
use crate::draw::{Anchor, ArrowStyle, Canvas, Color, Point, Stroke};
use crate::error::Result;
use glam::DVec3;

/// The figure.
pub const FIGURE: Figure = Figure {
    id: "fig09-reflection-vector",
    number: 9,
    caption: tr("Vectors in Blinn's lighting model", "Векторы в модели освещения Блинна"),
    not_computed: None,
    build,
};

/// Logical size: as figures 2 and 13, a little taller for the diagonal 2(N·L)N.
const SIZE: (f32, f32) = (640.0, 420.0);
/// Where P is on the canvas.
const ORIGIN: Point = Point { x: SIZE.0 / 2.0, y: 378.0 };

/// The diagonal 2(N·L)N: a wide light arrow under N, so N stays visible on top of it.
const COLOR_DIAGONAL: Color = rgb(160, 160, 160);

/// What the figure is about (the lecture's caption names the model only).
const REMARK: Tr =
    tr("The slide computes the reflection vector $R$", "На слайде вычисляется вектор отражения $R$");

const NOTES: [Tr; 3] = [
    tr("$R + L = 2(N·L)N$", "$R + L = 2(N·L)N$"),
    tr("$(N·L)N = Proj_N L$, as $|N| = 1$", "$(N·L)N = Proj_N L$, так как $|N| = 1$"),
    tr("$R·V = 2(N·L)(N·V) − (L·V) = cos γ$", "$R·V = 2(N·L)(N·V) − (L·V) = cos γ$"),
];

/// The construction's points, in units with P at the origin.
#[derive(Clone, Copy, Debug)]
struct Construction {
    /// (N·L)N, the projection of L onto N.
    projection: DVec3,
    /// 2(N·L)N = R + L.
    diagonal: DVec3,
}

fn construction(n: DVec3, l: DVec3) -> Construction {
    let projection = n.dot(l) * n;
    Construction { projection, diagonal: 2.0 * projection }
}

fn build(options: &Options) -> Result<Canvas> {
    let (w, h) = SIZE;
    let mut c = canvas(w, h, options)?;
    let d = Diagram { origin: ORIGIN, unit: UNIT };
    let s = vectors();
    let k = construction(s.n, s.l);
    d.surface(&mut c, &Surface::STANDARD);

    // The rhombus P, L, R + L, R (dashed sides) and its cross diagonal L → R.
    let (lt, rt, top, foot) = (d.at(s.l), d.at(s.r), d.at(k.diagonal), d.at(k.projection));
    c.line(lt, top, &Stroke::new(1.5, COLOR_R).dashed(6.0, 4.0));
    c.line(rt, top, &Stroke::new(1.5, COLOR_L).dashed(6.0, 4.0));
    c.line(lt, rt, &Stroke::new(1.2, HELPER).dashed(4.0, 3.0));
    right_angle(&mut c, foot, 9.0);
    c.circle(foot, 3.0, Some(COLOR_N), None);
    let at = Point::from_xy(foot.x + 8.0, foot.y + 5.0);
    c.text(at, "$(N·L)N$", &label_style(), Anchor::TOP_LEFT);

    d.angle_mark(&mut c, s.n, s.l, 0.22, "$θ$", HELPER);
    d.angle_mark(&mut c, s.r, s.n, 0.22, "$θ$", HELPER);
    d.angle_mark(&mut c, s.v, s.r, 0.5, "$γ$", HELPER);

    c.arrow(d.origin, top, &ArrowStyle::new(4.0, COLOR_DIAGONAL));
    let style = vector_style(COLOR_N).with_color(rgb(90, 90, 90));
    label_beyond(&mut c, top, s.n, "$2(N·L)N$", &style);
    // N runs inside the diagonal, so its name goes beside its tip.
    let n_tip = d.at(s.n);
    c.arrow(d.origin, n_tip, &ArrowStyle::new(2.0, COLOR_N));
    c.text(Point::from_xy(n_tip.x + 8.0, n_tip.y + 2.0), "$N$", &vector_style(COLOR_N), Anchor::MIDDLE_LEFT);
    d.vector(&mut c, s.l, 1.0, COLOR_L, "$L$");
    // R's name, a formula, runs right of the tip, clear of the rhombus side above it.
    let r_tip = d.at(s.r);
    c.arrow(d.origin, r_tip, &ArrowStyle::new(2.0, COLOR_R));
    label_beyond(&mut c, r_tip, unit(8.0), "$R = 2(N·L)N − L$", &vector_style(COLOR_R));
    d.vector(&mut c, s.v, 1.0, COLOR_V, "$V$");
    d.lamp(&mut c, s.l);
    d.eye(&mut c, s.v);
    notes(&mut c, Point::from_xy(16.0, 14.0), &NOTES, options);
    c.text(Point::from_xy(w - 16.0, 16.0), REMARK.get(options.lang), &note_style(), Anchor::TOP_RIGHT);
    Ok(c)
}

/// A right-angle mark of side `size` at `at` between the up direction and the left.
fn right_angle(canvas: &mut Canvas, at: Point, size: f32) {
    let pts = [
        Point::from_xy(at.x, at.y - size),
        Point::from_xy(at.x - size, at.y - size),
        Point::from_xy(at.x - size, at.y),
    ];
    canvas.polyline(&pts, &Stroke::new(1.0, HELPER));
}

#[cfg(test)]
mod tests {
    use super::super::diagram::checks::has_arrow_to;
    use super::*;

    const EPS: f64 = 1e-12;

    #[test]
    fn the_diagonal_is_r_plus_l_and_bisects_the_cross_diagonal() {
        let s = vectors();
        let k = construction(s.n, s.l);
        assert!(
            (s.r + s.l - k.diagonal).length() < EPS,
            "R + L = {:?}, 2(N·L)N = {:?}",
            s.r + s.l,
            k.diagonal
        );
        assert!((k.diagonal - s.l - s.r).length() < EPS);
        // The cross diagonal's midpoint is the projection, and it is perpendicular to N.
        assert!(((s.l + s.r) / 2.0 - k.projection).length() < EPS);
        assert!((s.l - s.r).dot(s.n).abs() < EPS);
        // The lecture's identity for R·V.
        let rv = 2.0 * s.n.dot(s.l) * s.n.dot(s.v) - s.l.dot(s.v);
        assert!((s.r.dot(s.v) - rv).abs() < EPS, "{} vs {rv}", s.r.dot(s.v));
    }

    #[test]
    fn arrows_end_at_the_construction_points() {
        let c = build(&Options::default()).unwrap();
        let d = Diagram { origin: ORIGIN, unit: UNIT };
        let s = vectors();
        let k = construction(s.n, s.l);
        for v in [s.n, s.l, s.r, s.v, k.diagonal] {
            assert!(has_arrow_to(&c, d.origin, d.at(v)), "no arrow to {v:?}");
        }
    }
}
