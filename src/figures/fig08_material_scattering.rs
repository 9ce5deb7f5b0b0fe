//! Figure 8: how a material scatters light arriving along L, as a polar diagram over the
//! surface point: the distance from P in direction V is the share of light sent towards V.
//! The diffuse (Lambert) lobe N·V is a circle touching P; the specular (Phong) lobes
//! (R·V)^α gather around the mirror direction R and narrow as the shininess α grows.
//! The specular lobes are the shader's own [`specular_factor`].

use super::common::{COLOR_L, COLOR_N, COLOR_R, SERIES, canvas, label_style, note_style, rgb};
use super::diagram::{Diagram, Surface, label_beyond, unit, vector_style, vectors};
use super::{Figure, Options, Tr, tr};
use crate::draw::{Anchor, ArrowStyle, Canvas, Color, Point, PolarPlot, Stroke, measure};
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
/// Where the legend starts.
const LEGEND_TOP: f32 = 382.0;
/// P on the canvas, and the radius of r = 1.
const ORIGIN: Point = Point { x: WIDTH / 2.0, y: 326.0 };
const RADIUS: f32 = 230.0;

const NOTE: Tr = tr(
    "Distance from $P$ in direction $V$: the light sent towards $V$",
    "Расстояние от $P$ в направлении $V$ — доля света, отражённого к $V$",
);
const INCIDENT: Tr = tr("incident light", "падающий свет");
const DIFFUSE_LABEL: Tr = tr("diffuse (Lambert) $N·V$", "диффузное (Ламберт) $N·V$");
const SPECULAR_LABEL: Tr = tr("specular (Phong) $(R·V)^α$:", "зеркальное (Фонг) $(R·V)^α$:");

/// The diffuse lobe's radius towards V (Lambert's cosine law).
fn diffuse(n: DVec3, v: DVec3) -> f64 {
    n.dot(v).max(0.0)
}

/// The specular lobe's radius towards V, as the shader computes it.
fn specular(n: DVec3, l: DVec3, v: DVec3, alpha: f64) -> f64 {
    specular_factor(SpecularModel::Phong, n, l, v, alpha)
}

fn build(options: &Options) -> Result<Canvas> {
    let lang = options.lang;
    let diffuse_stroke = Stroke::new(2.0, DIFFUSE);
    let strokes = LOBE_COLORS.map(|col| Stroke::new(2.0, col));
    let mut specular_group = vec![(SPECULAR_LABEL.get(lang).to_string(), None)];
    specular_group.extend(ALPHAS.iter().zip(strokes).map(|(a, st)| (format!("$α = {a}$"), Some(st))));
    let groups = vec![vec![(DIFFUSE_LABEL.get(lang).to_string(), Some(diffuse_stroke))], specular_group];
    let rows = legend_rows(groups, WIDTH - 32.0);
    let legend_top = LEGEND_TOP;
    let h = legend_top + ROW * rows.len() as f32 + 8.0;
    let mut c = canvas(WIDTH, h, options)?;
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

    // N and R under the lobes, so the narrowest lobe stays visible along R.
    d.vector(&mut c, s.n, 1.12, COLOR_N, "$N$");
    d.vector(&mut c, s.r, 1.12, COLOR_R, "$R$");
    let center = d.at(s.n * 0.5);
    c.circle(center, RADIUS / 2.0, Some(DIFFUSE_FILL), None);
    polar.curve(&mut c, &|t| diffuse(s.n, unit(t.to_degrees())), &diffuse_stroke);
    for (&alpha, stroke) in ALPHAS.iter().zip(&strokes) {
        polar.curve(&mut c, &|t| specular(s.n, s.l, unit(t.to_degrees()), alpha), stroke);
    }

    incident_ray(&mut c, &d, s.l, lang);

    c.text(Point::from_xy(16.0, 14.0), NOTE.get(lang), &note_style(), Anchor::TOP_LEFT);
    legend(&mut c, legend_top, &rows);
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

/// One legend entry: a label, after a line sample when it has a stroke.
type Entry = (String, Option<Stroke>);

const SAMPLE: f32 = 26.0;
const SAMPLE_GAP: f32 = 6.0;
const SPACING: f32 = 20.0;
const ROW: f32 = 22.0;

fn entry_width((label, stroke): &Entry) -> f32 {
    measure(label, &label_style()).width + if stroke.is_some() { SAMPLE + SAMPLE_GAP } else { 0.0 }
}

fn row_width(entries: &[Entry]) -> f32 {
    entries.iter().map(entry_width).sum::<f32>() + SPACING * (entries.len().max(1) - 1) as f32
}

/// The legend's rows: all groups on one line when they fit in `width`, else one per group.
fn legend_rows(groups: Vec<Vec<Entry>>, width: f32) -> Vec<Vec<Entry>> {
    let one: Vec<Entry> = groups.concat();
    if row_width(&one) <= width { vec![one] } else { groups }
}

/// Draws centred legend rows from `top`, `ROW` apart.
fn legend(canvas: &mut Canvas, top: f32, rows: &[Vec<Entry>]) {
    let style = label_style();
    for (i, row) in rows.iter().enumerate() {
        let y = top + ROW * (i as f32 + 0.5);
        let mut x = (canvas.width() - row_width(row)) / 2.0;
        for entry in row {
            let (label, stroke) = entry;
            let mut at = x;
            if let Some(st) = stroke {
                canvas.line(Point::from_xy(x, y), Point::from_xy(x + SAMPLE, y), st);
                at += SAMPLE + SAMPLE_GAP;
            }
            canvas.text(Point::from_xy(at, y), label, &style, Anchor::MIDDLE_LEFT);
            x += entry_width(entry) + SPACING;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::diagram::L_DEG;
    use super::super::diagram::checks::{assert_labels_clear_of_arrows, has_arrow_to};
    use super::*;
    use crate::figures::Lang;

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
        assert!(has_arrow_to(&c, d.origin, d.at(s.n * 1.12)));
        assert!(has_arrow_to(&c, d.origin, d.at(s.r * 1.12)));
        assert!((s.r - unit(180.0 - L_DEG)).length() < 1e-12);
    }

    #[test]
    fn labels_keep_off_the_arrows() {
        for lang in [Lang::En, Lang::Ru] {
            let c = build(&Options { lang, ..Options::default() }).unwrap();
            assert_labels_clear_of_arrows(&c);
            assert!(c.overlapping_text().is_empty() && c.out_of_bounds().is_empty());
        }
    }
}
