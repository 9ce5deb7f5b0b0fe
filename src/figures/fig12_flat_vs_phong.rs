//! Figure 12: the polygonal sphere of figure 1 shaded three ways, named correctly: flat
//! (one normal per polygon, the polygonal outline and facets visible), Gouraud (lighting at
//! the vertices, intensities interpolated) and Phong (normals interpolated and renormalised,
//! lighting at every pixel). The lecture shows flat and Phong; its text describes Gouraud
//! under Phong's name, so the figure puts Gouraud between them.

use super::fig01_phong_sphere::{FLAT, GOURAUD, PHONG, build_row};
use super::{Figure, Options, tr};
use crate::draw::Canvas;
use crate::error::Result;

/// The figure.
pub const FIGURE: Figure = Figure {
    id: "fig12-flat-vs-phong",
    number: 12,
    caption: tr(
        "Comparison of shading: flat (left); Phong (right)",
        "Сравнение затенений: плоское (слева); по Фонгу (справа)",
    ),
    not_computed: None,
    build,
};

fn build(options: &Options) -> Result<Canvas> {
    build_row(options, &[FLAT, GOURAUD, PHONG], 220.0)
}
