//! phongfig: the Phong and Blinn-Phong lighting models from first principles, and the
//! figures of a lecture on them.
//!
//! # Conventions
//! - World space is right-handed and y-up; image pixels are y-down, row 0 at the top.
//! - N, L, V, R and H are unit vectors pointing away from the surface (see [`lighting`]).
//! - Angles are radians in the code and `_deg` in scene files.
//! - Colours are linear RGB until the one encode step ([`color`]).
//!
//! ```
//! use phongfig::lighting::{reflect, halfway};
//! use glam::DVec3;
//! let N = DVec3::Z;
//! let L = DVec3::new(1.0, 0.0, 1.0).normalize();
//! // R = 2(N·L)N − L mirrors L about N.
//! assert!((reflect(N, L) - DVec3::new(-1.0, 0.0, 1.0).normalize()).length() < 1e-15);
//! // H bisects L and V.
//! let H = halfway(L, N).unwrap();
//! assert!((H.angle_between(N) - H.angle_between(L)).abs() < 1e-15);
//! ```
//!
//! # Modules
//! - [`mod@bench`]: speed against error of every way of computing an image.
//! - [`lighting`]: the model as pure math (materials, lights, terms, `shade`).
//! - [`color`]: clamping and sRGB encoding.
//! - [`surface`]: analytic sphere, polygonal sphere, heightfield.
//! - [`camera`]: orthographic and perspective views.
//! - [`mod@render`]: supersampled, parallel, per-pixel rendering to a pixmap.
//! - [`scene`]: scene files (TOML), validated into domain types.
//! - [`draw`]: text, shapes, plots and layout on tiny-skia.
//! - [`figures`]: the lecture's figures and their registry.
//! - [`output`]: PNG and PFM encoding, target checks and atomic writes.
//! - [`export`]: a rendered scene as PNG (8 or 16 bits), PFM, SVG or PDF.
//! - [`metrics`]: image error in 8-bit levels, peak memory.
//! - [`limits`]: every budget and the f32-safe range of values.

pub mod bench;
pub mod camera;
pub mod color;
pub mod draw;
pub mod error;
pub mod export;
pub mod figures;
pub mod lighting;
pub mod limits;
pub mod metrics;
pub mod output;
pub mod render;
pub mod scene;
pub mod surface;

#[cfg(test)]
mod testutil;

pub use error::{Error, Result};
pub use render::{Layer, render, render_layers};
pub use scene::Scene;
