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
//! # Load, render, save
//!
//! ```
//! # fn main() -> phongfig::Result<()> {
//! use phongfig::{Scene, output, render};
//! let mut scene = Scene::load(std::path::Path::new("scenes/sphere.toml"), false)?;
//! scene.image.width = 64; // any key can be changed; render checks the scene again
//! scene.image.height = 64;
//! let image = render(&scene)?;
//! let dir = tempfile::tempdir().expect("a temporary folder");
//! output::save_png(&image, &dir.path().join("sphere.png"))?;
//! # Ok(()) }
//! ```
//!
//! # A scene built in code
//!
//! A scene in code meets the same rules as a file ([`Scene::validate`]), with the same
//! messages:
//!
//! ```
//! use phongfig::lighting::{Emitter, Light, Material, Rgb};
//! use phongfig::scene::{Object, Shading};
//! use phongfig::surface::{Sphere, Surface};
//! use phongfig::{DVec3, Scene, render};
//!
//! let sphere = Object {
//!     surface: Surface::Sphere(Sphere { center: DVec3::ZERO, radius: 1.0 }),
//!     material: Material { k_d: Rgb::new(0.8, 0.3, 0.2), ..Material::default() },
//!     shading: Shading::Phong,
//! };
//! let light = Light { intensity: Rgb::ONE, emitter: Emitter::Directional { direction: -DVec3::Z } };
//! let mut scene = Scene { objects: vec![sphere], lights: vec![light], ..Scene::default() };
//! scene.image.width = 32;
//! scene.image.height = 32;
//! let image = render(&scene).unwrap();
//! // Lit head-on, the centre is k_d·I (sRGB-encoded): red above green and blue.
//! let centre = image.pixel(16, 16).unwrap();
//! assert!(centre.red() > centre.green() && centre.green() > 0);
//!
//! // A direction that is not of unit length is an error, as it is in a file.
//! scene.lights[0].emitter = Emitter::Directional { direction: DVec3::new(0.0, 0.0, -5.0) };
//! let err = render(&scene).unwrap_err().to_string();
//! assert!(err.contains("light[0].direction"), "{err}");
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
/// The vector types of the public API (positions, directions, colours are `DVec3`).
pub use glam::{DVec2, DVec3};
pub use render::{Layer, render, render_layers};
pub use scene::Scene;
/// The 2-D types of the drawing API (pixmaps, colours, points, paths).
pub use tiny_skia::{Color, Path, Pixmap, Point};
/// The crates whose types appear in the public API, for everything else they offer.
pub use {glam, tiny_skia};
