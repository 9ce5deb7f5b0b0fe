//! Figure 2: the vectors of the Phong model at a surface point P — the normal N, the
//! direction L to the light, its mirror image R = 2(N·L)N − L and the direction V to the
//! viewer, with the equal angles θ of incidence and reflection and the angle γ between R
//! and V that the specular term (R·V)^α = cos^α γ depends on.
//! The construction it shares with figures 8, 9 and 13 is in [`super::diagram`].

use super::common::{COLOR_L, COLOR_N, COLOR_R, COLOR_V, canvas};
use super::diagram::{Diagram, HELPER, ORIGIN, SIZE, Surface, UNIT, key, notes, vectors};
use super::{Figure, Options, Tr, tr};
use crate::draw::{Canvas, Point};
use crate::error::Result;

/// The figure.
pub const FIGURE: Figure = Figure {
    id: "fig02-vectors",
    number: 2,
    caption: tr(
        "Layout of the vectors of the lighting model",
        "Схема расположения векторов модели освещения",
    ),
    not_computed: None,
    build,
};

/// The key naming the vectors (right-aligned at `top_right`).
const KEY: [Tr; 4] = [
    tr("$N$ — the surface normal", "$N$ — нормаль к поверхности"),
    tr("$L$ — towards the light", "$L$ — направление на ИС"),
    tr("$R$ — $L$ reflected about $N$", "$R$ — отражённый луч"),
    tr("$V$ — towards the viewer", "$V$ — направление на наблюдателя"),
];

const NOTES: [Tr; 3] = [
    tr("$N·L = cos θ$", "$N·L = cos θ$"),
    tr("$R = 2(N·L)N − L$", "$R = 2(N·L)N − L$"),
    tr("specular: $(R·V)^α = cos^α γ$", "зеркальная составляющая: $(R·V)^α = cos^α γ$"),
];

fn build(options: &Options) -> Result<Canvas> {
    let (w, h) = SIZE;
    let mut c = canvas(w, h, options)?;
    let d = Diagram { origin: ORIGIN, unit: UNIT };
    let s = vectors();
    d.surface(&mut c, &Surface::STANDARD);
    d.angle_mark(&mut c, s.n, s.l, 0.3, "$θ$", HELPER);
    d.angle_mark(&mut c, s.r, s.n, 0.3, "$θ$", HELPER);
    d.angle_mark(&mut c, s.v, s.r, 0.55, "$γ$", HELPER);
    d.vector(&mut c, s.n, 1.0, COLOR_N, "$N$");
    d.vector(&mut c, s.l, 1.0, COLOR_L, "$L$");
    d.vector(&mut c, s.r, 1.0, COLOR_R, "$R$");
    d.vector(&mut c, s.v, 1.0, COLOR_V, "$V$");
    d.lamp(&mut c, s.l);
    d.eye(&mut c, s.v);
    notes(&mut c, Point::from_xy(16.0, 14.0), &NOTES, options);
    key(&mut c, Point::from_xy(w - 16.0, 14.0), &KEY, options);
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::super::diagram::checks::has_arrow_to;
    use super::super::diagram::*;
    use super::*;
    use glam::DVec3;

    const EPS: f64 = 1e-12;

    #[test]
    fn r_is_the_mirror_image_of_l_about_n() {
        let s = vectors();
        // Unit length, coplanar, and L + R along N (the tangential parts cancel).
        assert!((s.r.length() - 1.0).abs() < EPS, "|R| = {}", s.r.length());
        let sum = s.l + s.r;
        assert!(sum.cross(s.n).length() < EPS, "L + R = {sum:?} is not along N = {:?}", s.n);
        // Equal angles of incidence and reflection, on opposite sides of N.
        let (i, o) = (degrees_between(s.l, s.n), degrees_between(s.r, s.n));
        assert!((i - o).abs() < 1e-9, "θ_in = {i}, θ_out = {o}");
        assert!((i - (L_DEG - 90.0)).abs() < 1e-9, "θ = {i}");
        assert!(s.l.cross(s.n).z * s.r.cross(s.n).z < 0.0, "R on the same side as L");
        // The angle γ between R and V: R at 180° − 130° = 50°, V at 15°.
        assert!((degrees_between(s.r, s.v) - 35.0).abs() < 1e-9);
    }

    #[test]
    fn n_is_the_surface_normal_at_p() {
        let s = Surface::STANDARD;
        let n = s.normal(0.0);
        assert!((n - DVec3::Y).length() < EPS, "{n:?}");
        // Perpendicular to the tangent (a central difference) at a point off the apex too.
        let (x, h) = (0.8, 1e-6);
        let tangent = DVec3::new(2.0 * h, s.y(x + h) - s.y(x - h), 0.0);
        assert!(tangent.normalize().dot(s.normal(x)).abs() < 1e-9);
    }

    #[test]
    fn arrows_end_where_the_vectors_point() {
        let c = build(&Options::default()).unwrap();
        let d = Diagram { origin: ORIGIN, unit: UNIT };
        let s = vectors();
        for v in [s.n, s.l, s.r, s.v] {
            assert!(has_arrow_to(&c, d.origin, d.at(v)), "no arrow to {v:?}");
        }
    }
}
