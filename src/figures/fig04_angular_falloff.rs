//! Figure 4: the spot's angular falloff f(θ) = cos^α θ for focus α from ≪ 1 (soft light) to
//! ≫ 1 (a narrow beam): as curves over θ ∈ [0°, 90°], and as polar lobes about the axis.

use super::common::{SERIES, canvas, legend_strip, panel_title};
use super::{Figure, Options, Tr, tr};
use crate::draw::{Axis, Canvas, Grid, Plot, PolarPlot, Stroke};
use crate::error::Result;
use std::f64::consts::{FRAC_PI_2, PI};

/// The figure.
pub const FIGURE: Figure = Figure {
    id: "fig04-angular-falloff",
    number: 4,
    caption: tr(
        "Angular falloff of light intensity depending on the angle θ and the focus exponent α",
        "Интенсивность затухания света в зависимости от угла θ и коэффициента фокусировки α",
    ),
    not_computed: None,
    build,
};

/// The focus exponents shown: soft (α ≪ 1) to laser-like (α ≫ 1).
pub const ALPHAS: [f64; 7] = [0.1, 0.5, 1.0, 2.0, 5.0, 20.0, 100.0];

const CURVES: Tr = tr("$f(θ) = cos^α θ$", "$f(θ) = cos^α θ$");
const LOBES: Tr = tr("Polar lobes about the spot's axis", "Полярные диаграммы вокруг оси прожектора");
const ANGLE: Tr = tr("angle $θ$ between $D$ and the ray", "угол $θ$ между $D$ и лучом");
const FALLOFF: Tr = tr("falloff $cos^α θ$", "затухание $cos^α θ$");

/// cos^α θ, 0 beyond 90°.
fn falloff(theta: f64, alpha: f64) -> f64 {
    theta.cos().max(0.0).powf(alpha)
}

fn build(options: &Options) -> Result<Canvas> {
    let legend_h = 34.0;
    let grid = Grid { title_height: 30.0, gap_x: 28.0, caption_height: legend_h, ..Grid::new(1, 2) };
    let (w, h) = grid.canvas_size(440.0, 360.0);
    let mut c = canvas(w, h, options)?;
    let layout = grid.split(w, h);
    let (left, right) = (layout.panels[0], layout.panels[1]);
    panel_title(&mut c, left.title, CURVES, options);
    panel_title(&mut c, right.title, LOBES, options);
    let strokes: Vec<Stroke> = (0..ALPHAS.len()).map(|i| Stroke::new(2.0, SERIES[i])).collect();

    let lang = options.lang;
    let plot = Plot::new(
        left.content,
        Axis::degrees(0.0, FRAC_PI_2, ANGLE.get(lang)),
        Axis::linear(0.0, 1.0, FALLOFF.get(lang)),
    );
    plot.draw_frame(&mut c);
    for (&alpha, stroke) in ALPHAS.iter().zip(&strokes) {
        plot.curve(&mut c, &|t| falloff(t, alpha), stroke);
    }

    // The axis D points up; the lobe at angle φ (math sense) has radius cos^α(φ − 90°).
    let polar = PolarPlot::fit(right.content, 1.0, (0.0, PI)).labels_from(FRAC_PI_2, true);
    polar.draw_frame(&mut c);
    for (&alpha, stroke) in ALPHAS.iter().zip(&strokes) {
        polar.curve(&mut c, &|phi| falloff(phi - FRAC_PI_2, alpha), stroke);
    }
    let entries: Vec<(String, Stroke)> =
        ALPHAS.iter().zip(strokes).map(|(a, s)| (format!("$α = {a}$"), s)).collect();
    legend_strip(&mut c, layout.caption.expect("the grid has a legend strip"), &entries);
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::Rect;
    use crate::figures::Lang;

    #[test]
    fn the_outer_radius_label_keeps_clear_of_the_90_degree_label() {
        let mut c = Canvas::new(500.0, 400.0, 1.0, super::super::common::PAPER).unwrap();
        let polar = PolarPlot::fit(Rect::from_xywh(20.0, 20.0, 440.0, 360.0), 1.0, (0.0, PI))
            .labels_from(FRAC_PI_2, true);
        polar.draw_frame(&mut c);
        let boxes = c.text_boxes();
        let radius_labels: Vec<Rect> =
            boxes.iter().filter(|b| !b.text.ends_with('°')).map(|b| b.bounds).collect();
        let right_90 = boxes
            .iter()
            .filter(|b| b.text == "90°")
            .max_by(|a, b| a.bounds.left.total_cmp(&b.bounds.left))
            .expect("a 90° label");
        let one = radius_labels.last().unwrap();
        let end = polar.center().x + polar.radius();
        assert!(one.right <= end + 1e-3, "{one:?} passes the ring's end {end}");
        assert!(right_90.bounds.left - one.right >= 6.0, "{one:?} crowds {:?}", right_90.bounds);
        // Seven degree labels and the radius labels, nothing else.
        assert_eq!(boxes.len(), 7 + radius_labels.len());
        assert!(c.overlapping_text().is_empty());
    }

    #[test]
    fn falloff_is_cos_to_the_alpha_and_zero_beyond_90_degrees() {
        assert!((falloff(60f64.to_radians(), 2.0) - 0.25).abs() < 1e-12);
        assert_eq!(falloff(100f64.to_radians(), 0.5), 0.0);
        for lang in [Lang::En, Lang::Ru] {
            let c = build(&Options { lang, ..Options::default() }).unwrap();
            assert!(c.overlapping_text().is_empty() && c.out_of_bounds().is_empty());
        }
    }
}
