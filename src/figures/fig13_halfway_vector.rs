//! Figure 13: the vectors of the Blinn-Phong model — N, L, V and the halfway vector
//! H = (L + V)/|L + V|, which bisects the angle between L and V; the specular term
//! (N·H)^α depends on the angle ψ between N and H. Phong's R is drawn faintly (dashed)
//! for comparison: with all vectors in one plane, ψ is half of the angle γ between R and V.
//!
//! The scene (surface, L, V) is the one of figures 2 and 9.

use super::common::{COLOR_H, COLOR_L, COLOR_N, COLOR_R, COLOR_V, canvas};
use super::diagram::{
    Diagram, HELPER, ORIGIN, SIZE, Surface, UNIT, label_beyond, notes, unit, vector_style, vectors,
};
use super::{Figure, Options, Tr, tr};
use crate::draw::{ArrowStyle, Canvas, Color, Point, Stroke};
use crate::error::Result;
use crate::lighting::halfway;
use glam::DVec3;

/// The figure.
pub const FIGURE: Figure = Figure {
    id: "fig13-halfway-vector",
    number: 13,
    caption: tr("Vectors in the Blinn-Phong lighting model", "Векторы в модели освещения Блинна-Фонга"),
    not_computed: None,
    build,
};

const NOTES: [Tr; 3] = [
    tr("$H = (L + V)/|L + V|$ — the halfway vector", "$H = (L + V)/|L + V|$ — вектор полупути"),
    tr("Blinn-Phong: $(N·H)^α = cos^α ψ$", "Блинн-Фонг: $(N·H)^α = cos^α ψ$"),
    tr("Phong: $(R·V)^α = cos^α γ$; here $ψ = γ/2$", "Фонг: $(R·V)^α = cos^α γ$; здесь $ψ = γ/2$"),
];

/// H for the shared scene, through the shader's [`halfway`].
fn h_vector(l: DVec3, v: DVec3) -> DVec3 {
    halfway(l, v).expect("L and V of the diagram are not opposite")
}

/// `color` at `alpha` opacity.
fn faint(color: Color, alpha: f32) -> Color {
    let mut c = color;
    c.set_alpha(alpha);
    c
}

fn build(options: &Options) -> Result<Canvas> {
    let (w, h) = SIZE;
    let mut c = canvas(w, h, options)?;
    let d = Diagram { origin: ORIGIN, unit: UNIT };
    let s = vectors();
    let hv = h_vector(s.l, s.v);
    d.surface(&mut c, &Surface::STANDARD);

    d.angle_mark_at(&mut c, hv, s.l, 0.2, "$β$", HELPER, unit(112.0));
    d.angle_mark_at(&mut c, s.v, hv, 0.2, "$β$", HELPER, unit(30.0));
    d.angle_mark(&mut c, hv, s.n, 0.46, "$ψ$", COLOR_H);
    d.angle_mark(&mut c, s.v, s.r, 0.72, "$γ$", faint(HELPER, 0.8));

    // Phong's R, faint and dashed: what Blinn-Phong replaces.
    let r_color = faint(COLOR_R, 0.55);
    let r_tip = d.at(s.r);
    c.arrow(d.origin, r_tip, &ArrowStyle::from_stroke(Stroke::new(1.5, r_color).dashed(6.0, 4.0)));
    label_beyond(&mut c, r_tip, s.r, "$R$", &vector_style(r_color));

    d.vector(&mut c, s.n, 1.0, COLOR_N, "$N$");
    d.vector(&mut c, s.l, 1.0, COLOR_L, "$L$");
    d.vector(&mut c, s.v, 1.0, COLOR_V, "$V$");
    d.vector(&mut c, hv, 1.0, COLOR_H, "$H$");
    d.lamp(&mut c, s.l);
    d.eye(&mut c, s.v);
    notes(&mut c, Point::from_xy(16.0, 14.0), &NOTES, options);
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::super::diagram::checks::has_arrow_to;
    use super::super::diagram::degrees_between;
    use super::*;

    const EPS: f64 = 1e-9;

    #[test]
    fn h_is_the_unit_bisector_of_l_and_v() {
        let s = vectors();
        let hv = h_vector(s.l, s.v);
        assert!((hv.length() - 1.0).abs() < EPS, "|H| = {}", hv.length());
        let (lh, hvv) = (degrees_between(s.l, hv), degrees_between(hv, s.v));
        assert!((lh - hvv).abs() < EPS, "∠(L, H) = {lh}°, ∠(H, V) = {hvv}°");
        assert!((lh + hvv - degrees_between(s.l, s.v)).abs() < EPS, "H lies between L and V");
        // ψ = ∠(N, H) is half of γ = ∠(R, V) when everything lies in one plane.
        let (psi, gamma) = (degrees_between(s.n, hv), degrees_between(s.r, s.v));
        assert!((psi - gamma / 2.0).abs() < EPS, "ψ = {psi}°, γ = {gamma}°");
        assert!((psi - 17.5).abs() < EPS, "ψ = {psi}°");
    }

    #[test]
    fn arrows_end_where_the_vectors_point() {
        let c = build(&Options::default()).unwrap();
        let d = Diagram { origin: ORIGIN, unit: UNIT };
        let s = vectors();
        for v in [s.n, s.l, s.r, s.v, h_vector(s.l, s.v)] {
            assert!(has_arrow_to(&c, d.origin, d.at(v)), "no arrow to {v:?}");
        }
    }
}
