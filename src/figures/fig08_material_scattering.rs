//! Figure 8: how a material scatters light arriving along L, as a polar diagram over the
//! surface point: the distance from P in direction V is the light sent towards V. The
//! diffuse (Lambert) lobe follows Lambert's cosine law: the radiant intensity is ∝ cos of
//! the angle from N, a circle touching P, so that the surface looks equally bright from
//! every direction (the model's diffuse term k_d·max(0, N·L) does not depend on V). The
//! specular (Phong) lobes (R·V)^α gather around the mirror direction R and narrow as the
//! shininess α grows; they are the shader's own [`specular_factor`].

use super::common::{
    COLOR_L, COLOR_N, COLOR_R, SERIES, canvas, legend_height, legend_strip, note_style, panel_title, rgb,
};
use super::diagram::{Diagram, Surface, label_beyond, unit, vector_style, vectors};
use super::{Figure, Options, Tr, tr};
use crate::draw::{Anchor, ArrowStyle, Canvas, Color, Point, PolarPlot, Rect, Stroke};
use crate::error::Result;
use crate::lighting::{SpecularModel, specular_factor};
use glam::DVec3;
use std::f64::consts::PI;

/// The figure.
pub const FIGURE: Figure = Figure {
    id: "fig08-material-scattering",
    number: 8,
    caption: tr("Scattering of light in a material", "Рассеивание света в материале"),
    not_computed: None,
    build,
};

/// The shininess exponents of the specular lobes.
pub const ALPHAS: [f64; 3] = [5.0, 20.0, 100.0];
/// Their colours (kept apart from the vectors' colours).
const LOBE_COLORS: [Color; 3] = [SERIES[3], SERIES[4], SERIES[5]];
/// The diffuse lobe's outline and fill.
const DIFFUSE: Color = rgb(90, 90, 90);
const DIFFUSE_FILL: Color = rgb(238, 238, 238);

/// Logical width; the height grows with the legend's rows.
const WIDTH: f32 = 720.0;
/// The title's strip at the top.
const TITLE: Rect = Rect { left: 12.0, top: 8.0, right: WIDTH - 12.0, bottom: 38.0 };
/// Where the legend starts.
const LEGEND_TOP: f32 = 394.0;
/// P on the canvas, and the radius of r = 1.
const ORIGIN: Point = Point { x: WIDTH / 2.0, y: 338.0 };
const RADIUS: f32 = 230.0;
/// Length of the drawn N and R, in units of r.
const ARROW: f64 = 1.12;

const TITLE_TEXT: Tr = tr(
    "Light sent towards $V$: the distance from $P$ in direction $V$",
    "Свет, отражённый к $V$: расстояние от $P$ в направлении $V$",
);
const INCIDENT: Tr = tr("incident light", "падающий свет");
const DIFFUSE_LABEL: Tr = tr(
    "diffuse (Lambert): $∝ cos$ of the angle from $N$, the same brightness from every direction",
    "диффузное (Ламберт): $∝ cos$ угла от $N$, одинаковая яркость со всех направлений",
);
const SPECULAR_LABEL: Tr = tr("specular (Phong) $(R·V)^α$:", "зеркальное (Фонг) $(R·V)^α$:");

/// The diffuse lobe's radius in direction `v`: Lambert's cosine law, radiant intensity
/// ∝ cos of the angle between `v` and N (independent of L's direction but for its
/// amount, and seen as the same brightness from every `v`).
fn diffuse(n: DVec3, v: DVec3) -> f64 {
    n.dot(v).max(0.0)
}

/// The specular lobe's radius towards V, as the shader computes it.
fn specular(n: DVec3, l: DVec3, v: DVec3, alpha: f64) -> f64 {
    specular_factor(SpecularModel::Phong, n, l, v, alpha)
}

/// The legend: the diffuse lobe, then the specular heading and its exponents.
fn legend_entries(options: &Options) -> Vec<(String, Option<Stroke>)> {
    let lang = options.lang;
    let mut entries = vec![
        (DIFFUSE_LABEL.get(lang).to_owned(), Some(Stroke::new(2.0, DIFFUSE))),
        (SPECULAR_LABEL.get(lang).to_owned(), None),
    ];
    entries.extend(
        ALPHAS.iter().zip(LOBE_COLORS).map(|(a, col)| (format!("$α = {a}$"), Some(Stroke::new(2.0, col)))),
    );
    entries
}

fn build(options: &Options) -> Result<Canvas> {
    let entries = legend_entries(options);
    let legend_w = WIDTH - 32.0;
    let legend_h = legend_height(&entries, legend_w);
    let mut c = canvas(WIDTH, LEGEND_TOP + legend_h + 8.0, options)?;
    panel_title(&mut c, TITLE, TITLE_TEXT, options);
    let d = Diagram { origin: ORIGIN, unit: RADIUS };
    let s = vectors();
    let polar = PolarPlot::new(ORIGIN, RADIUS, 1.0, (0.0, PI));

    // Rings at r = 0.5 and 1, labelled where they meet the surface on the right.
    let ring = Stroke::new(1.0, rgb(215, 215, 215));
    for r in [0.5f32, 1.0] {
        c.arc(ORIGIN, r * RADIUS, 0.0, std::f32::consts::PI, &ring);
        let at = Point::from_xy(ORIGIN.x + r * RADIUS + 3.0, ORIGIN.y - 3.0);
        c.text(at, if r < 1.0 { "0.5" } else { "1" }, &note_style(), Anchor::BOTTOM_LEFT);
    }
    d.surface(&mut c, &Surface { k: 0.03, half_width: 1.45 });

    // The diffuse disc's fill first, then N and R over it, then the lobes' outlines over
    // them (so the narrowest lobe stays visible along R).
    c.circle(d.at(s.n * 0.5), RADIUS / 2.0, Some(DIFFUSE_FILL), None);
    d.vector(&mut c, s.n, ARROW, COLOR_N, "$N$");
    d.vector(&mut c, s.r, ARROW, COLOR_R, "$R$");
    polar.curve(&mut c, &|t| diffuse(s.n, unit(t.to_degrees())), &entries[0].1.expect("a line sample"));
    for (&alpha, (_, stroke)) in ALPHAS.iter().zip(&entries[2..]) {
        let stroke = stroke.expect("a line sample");
        polar.curve(&mut c, &|t| specular(s.n, s.l, unit(t.to_degrees()), alpha), &stroke);
    }

    incident_ray(&mut c, &d, s.l, options.lang);
    legend_strip(&mut c, Rect::from_xywh(16.0, LEGEND_TOP, legend_w, legend_h), &entries);
    Ok(c)
}

/// The lamp up along L and a ray from it down to P, named beside its middle.
fn incident_ray(canvas: &mut Canvas, d: &Diagram, l: DVec3, lang: super::Lang) {
    let lamp = 1.34;
    canvas.lamp(d.at(l * lamp), 44.0);
    canvas.arrow(d.at(l * (lamp - 0.12)), d.origin, &ArrowStyle::new(2.0, COLOR_L));
    // Below-left of the ray, perpendicular to it.
    let side = DVec3::new(l.y, -l.x, 0.0) * -1.0;
    let side = if side.y < 0.0 { side } else { -side };
    let at = d.at(l * 0.95 + side * (6.0 / f64::from(d.unit)));
    label_beyond(canvas, at, side, INCIDENT.get(lang), &vector_style(COLOR_L).with_size(14.0));
}

#[cfg(test)]
mod tests {
    use super::super::diagram::L_DEG;
    use super::super::diagram::checks::has_arrow_to;
    use super::*;

    #[test]
    fn the_diffuse_lobe_is_a_circle_touching_p() {
        let s = vectors();
        // r = cos(angle from N) is the circle of diameter 1 on N through P.
        for deg in [1.0, 20.0, 45.0, 90.0, 130.0, 179.0] {
            let v = unit(deg);
            let point = v * diffuse(s.n, v);
            let dist = (point - s.n * 0.5).length();
            assert!((dist - 0.5).abs() < 1e-12, "{deg}°: {dist}");
        }
    }

    #[test]
    fn specular_lobes_peak_at_r_and_narrow_with_alpha() {
        let s = vectors();
        let r_deg = 180.0 - L_DEG;
        let mut last_width = f64::INFINITY;
        for &alpha in &ALPHAS {
            let peak = specular(s.n, s.l, unit(r_deg), alpha);
            assert!((peak - 1.0).abs() < 1e-12, "α = {alpha}: peak {peak}");
            assert!(specular(s.n, s.l, unit(r_deg + 1.0), alpha) < peak);
            // Half width at half maximum: acos(0.5^(1/α)).
            let half = 0.5f64.powf(1.0 / alpha).acos().to_degrees();
            let v = specular(s.n, s.l, unit(r_deg + half), alpha);
            assert!((v - 0.5).abs() < 1e-9, "α = {alpha}: {v} at {half}°");
            assert!(half < last_width);
            last_width = half;
        }
    }

    #[test]
    fn n_and_r_arrows_point_the_right_way() {
        let c = build(&Options::default()).unwrap();
        let d = Diagram { origin: ORIGIN, unit: RADIUS };
        let s = vectors();
        assert!(has_arrow_to(&c, d.origin, d.at(s.n * ARROW)));
        assert!(has_arrow_to(&c, d.origin, d.at(s.r * ARROW)));
        assert!((s.r - unit(180.0 - L_DEG)).length() < 1e-12);
    }

    #[test]
    fn the_diffuse_disc_is_filled_before_n_and_r_are_drawn() {
        let c = build(&Options::default()).unwrap();
        let d = Diagram { origin: ORIGIN, unit: RADIUS };
        let s = vectors();
        let centre = d.at(s.n * 0.5);
        let disc = c
            .drawn()
            .iter()
            .position(|x| {
                let b = x.bounds();
                matches!(x, crate::draw::Drawn::Shape { .. })
                    && (b.center().x - centre.x).abs() < 0.5
                    && (b.center().y - centre.y).abs() < 0.5
                    && (b.width() - RADIUS).abs() < 0.5
            })
            .expect("the disc");
        let first_arrow =
            c.drawn().iter().position(|x| matches!(x, crate::draw::Drawn::Arrow { .. })).unwrap();
        assert!(disc < first_arrow, "the disc (#{disc}) is filled over an arrow (#{first_arrow})");
    }
}
