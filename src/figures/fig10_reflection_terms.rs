//! Figure 10: the Phong model as a sum, ambient + diffuse + specular = Phong. Each panel
//! is the same sphere rendered by the shader with only that term. As in the lecture, I_j
//! is the light's intensity and I the total.

use super::common::{self, canvas, draw_layers, label_style, operator_style, panel_title};
use super::{Figure, Options, Tr, tr};
use crate::camera::{Camera, Projection};
use crate::draw::{Anchor, Canvas, Grid, Rect};
use crate::error::Result;
use crate::lighting::{Material, Rgb, SpecularModel, Term};
use crate::render::Layer;
use crate::scene::Scene;
use glam::DVec3;

/// The figure.
pub const FIGURE: Figure = Figure {
    id: "fig10-reflection-terms",
    number: 10,
    caption: tr("Kinds of reflection in the Phong lighting model", "Виды отражений в модели освещения Фонга"),
    not_computed: None,
    build,
};

/// One panel: what it shows, its title and the formula under it.
pub struct TermPanel {
    /// The total or one term.
    pub layer: Layer,
    /// Panel title.
    pub title: Tr,
    /// The term's formula (I_j the light's intensity, I the total).
    pub formula: Tr,
}

/// The panels of figure 10, left to right.
pub const PANELS: [TermPanel; 4] = [
    TermPanel {
        layer: Layer::Term(Term::Ambient),
        title: tr("Ambient", "Фоновое"),
        formula: tr("$k_a I_a$", "$k_a I_a$"),
    },
    TermPanel {
        layer: Layer::Term(Term::Diffuse),
        title: tr("Diffuse", "Диффузное"),
        formula: tr("$k_d I_j max(0, N·L)$", "$k_d I_j max(0, N·L)$"),
    },
    TermPanel {
        layer: Layer::Term(Term::Specular),
        title: tr("Specular", "Зеркальное"),
        formula: tr("$k_s I_j max(0, R·V)^α$", "$k_s I_j max(0, R·V)^α$"),
    },
    TermPanel {
        layer: Layer::Total,
        title: tr("Phong reflection", "Модель Фонга"),
        formula: tr("$I$", "$I$"),
    },
];

/// The sphere both figures 10 and 11 show: an orange-red plastic ball lit from the upper
/// left, Phong specular, under dim ambient light `ambient`.
#[must_use]
pub fn scene(ambient: f64) -> Scene {
    let material = Material {
        k_a: Rgb::new(0.8, 0.22, 0.08),
        k_d: Rgb::new(0.8, 0.22, 0.08),
        k_s: Rgb::splat(0.9),
        alpha: 24.0,
        ..Material::default()
    };
    Scene {
        model: SpecularModel::Phong,
        ambient: Rgb::splat(ambient),
        background: Rgb::splat(0.012),
        camera: Camera::look_at(
            DVec3::new(0.0, 0.0, 10.0),
            DVec3::ZERO,
            DVec3::Y,
            Projection::Orthographic { view_height: 2.4 },
        )
        .expect("fixed camera"),
        objects: vec![common::sphere(DVec3::ZERO, 1.0, material)],
        lights: vec![common::directional(DVec3::new(0.9, -1.0, -1.1), 1.0)],
        ..Scene::default()
    }
}

/// Draws a row of term panels with operators between them (shared with figure 11).
///
/// # Errors
/// As [`crate::render::render`].
pub fn build_sum(options: &Options, scene: &Scene, panels: &[TermPanel]) -> Result<Canvas> {
    build_sum_sized(options, scene, panels, (200.0, 200.0), 3)
}

/// [`build_sum`] with panels `width × height` units rendered at `samples` × `samples`
/// (for a user's scene, at its own aspect and samples).
///
/// # Errors
/// As [`crate::render::render`].
pub fn build_sum_sized(
    options: &Options,
    scene: &Scene,
    panels: &[TermPanel],
    (side_w, side): (f32, f32),
    samples: u32,
) -> Result<Canvas> {
    let formula_h = 34.0;
    let grid = Grid { title_height: 30.0, gap_x: 44.0, margin: 14.0, ..Grid::new(1, panels.len()) };
    let (w, h) = grid.canvas_size(side_w, side + formula_h);
    let mut c = canvas(w, h, options)?;
    let layout = grid.split(w, h);
    let mut renders = Vec::new();
    for (panel, cell) in panels.iter().zip(&layout.panels) {
        panel_title(&mut c, cell.title, panel.title, options);
        let image = Rect::from_xywh(cell.content.left, cell.content.top, side_w, side);
        renders.push((panel.layer, image));
        let formula_at = crate::draw::Point::from_xy(image.center().x, image.bottom + formula_h * 0.55);
        c.text(formula_at, panel.formula.get(options.lang), &label_style(), Anchor::CENTER);
    }
    draw_layers(&mut c, scene, &renders, samples, options)?;
    let mut ops = vec!["+"; panels.len().saturating_sub(2)];
    ops.push("=");
    // The operators sit at the middle of the images, not of the image + formula cells.
    let centres = layout.gap_centers(0);
    for (op, centre) in ops.iter().zip(centres) {
        let at = crate::draw::Point::from_xy(centre.x, layout.panels[0].content.top + side / 2.0);
        c.text(at, op, &operator_style(), Anchor::CENTER);
    }
    Ok(c)
}

fn build(options: &Options) -> Result<Canvas> {
    build_sum(options, &scene(0.25), &PANELS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_light_is_i_j_and_the_total_is_i() {
        for lang in [super::super::Lang::En, super::super::Lang::Ru] {
            for panel in &PANELS[1..3] {
                assert!(panel.formula.get(lang).contains(" I_j "), "{}", panel.formula.get(lang));
            }
            assert_eq!(PANELS[3].formula.get(lang), "$I$");
        }
    }
}
