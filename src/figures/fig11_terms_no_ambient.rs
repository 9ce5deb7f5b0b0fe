//! Figure 11: the same sum without the ambient term: diffuse + specular = the total, whose
//! unlit side is black.

use super::fig10_reflection_terms::{PANELS, TermPanel, build_sum, scene};
use super::{Figure, Options, tr};
use crate::draw::Canvas;
use crate::error::Result;
use crate::render::Layer;

/// The figure.
pub const FIGURE: Figure = Figure {
    id: "fig11-terms-no-ambient",
    number: 11,
    caption: tr(
        "Kinds of reflection in the Phong lighting model without ambient light",
        "Виды отражений без учета фонового освещения в модели освещения Фонга",
    ),
    not_computed: None,
    build,
};

fn build(options: &Options) -> Result<Canvas> {
    let [_, diffuse, specular, total] = PANELS;
    let total =
        TermPanel { layer: Layer::Total, title: tr("Without ambient", "Без фонового"), ..total };
    build_sum(options, &scene(0.0), &[diffuse, specular, total])
}
