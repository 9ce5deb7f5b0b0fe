//! A scene: checked domain types the renderer takes as they are.
//!
//! [`Scene::from_toml`] parses and validates a scene file completely first (the
//! [`mod@file`] module); [`Scene::validate`] checks a scene however it was built, with the
//! same rules ([`rules`]), and the renderer calls it, so it never meets a value it must
//! guess about.

pub mod file;
mod heightmap;
pub mod overrides;
pub mod rules;

use crate::camera::{Camera, Projection};
use crate::color::Encoding;
use crate::lighting::{Light, Lighting, Material, Rgb, SpecularModel};
use crate::surface::Surface;
use glam::DVec3;

pub use file::LoadOptions;
pub use overrides::Override;
pub use rules::Violation;

/// Where a polygonal sphere's lighting is evaluated (the lesson of figures 1 and 12).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Shading {
    /// Once per polygon, with its plane normal, at its centroid.
    Flat,
    /// At the vertices, with the sphere's normals; intensities interpolated.
    Gouraud,
    /// Per pixel, with the vertex normals interpolated and renormalised. For analytic
    /// surfaces, per pixel with the exact normal (the only choice there).
    #[default]
    Phong,
}

/// A surface with its material.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// The geometry.
    pub surface: Surface,
    /// k_e, k_a, k_d, k_s, α.
    pub material: Material,
    /// Where lighting is evaluated; only polygonal spheres use anything but `Phong`.
    pub shading: Shading,
}

/// How pixels that a silhouette crosses are antialiased.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Antialias {
    /// n × n regular supersamples in every pixel (`samples`).
    #[default]
    Supersample,
    /// One sample per pixel inside and outside the silhouettes; pixels a sphere's outline
    /// crosses get its exact share of the pixel (the disc's area inside the square) and
    /// its shading averaged over the sub-samples inside. Analytic spheres and an
    /// orthographic camera only.
    Coverage,
}

/// Output size, supersampling and encoding.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ImageSettings {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// n: n × n regular supersamples per pixel.
    pub samples: u32,
    /// sRGB or linear output.
    pub encoding: Encoding,
    /// Supersampling or analytic coverage at silhouettes.
    pub antialias: Antialias,
    /// Where nothing is hit, transparent instead of the background colour: the alpha of a
    /// pixel is then the share of it the objects cover (for images placed on slides).
    pub transparent: bool,
}

impl Default for ImageSettings {
    /// 512 × 512, 1 sample, sRGB, supersampling.
    fn default() -> Self {
        ImageSettings {
            width: 512,
            height: 512,
            samples: 1,
            encoding: Encoding::Srgb,
            antialias: Antialias::Supersample,
            transparent: false,
        }
    }
}

/// Everything a render needs.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Phong or Blinn-Phong specular.
    pub model: SpecularModel,
    /// I_a, the ambient intensity.
    pub ambient: Rgb,
    /// Linear colour where no object is hit.
    pub background: Rgb,
    /// Size, samples, encoding.
    pub image: ImageSettings,
    /// The view.
    pub camera: Camera,
    /// Objects; the nearest hit wins.
    pub objects: Vec<Object>,
    /// Lights j = 1..m.
    pub lights: Vec<Light>,
}

impl Default for Scene {
    /// An empty scene with the scene file's defaults: Blinn-Phong, no ambient, black
    /// background, 512², orthographic camera at (0, 0, 10) looking at the origin, 2.5 tall.
    fn default() -> Self {
        Scene {
            model: SpecularModel::BlinnPhong,
            ambient: Rgb::ZERO,
            background: Rgb::ZERO,
            image: ImageSettings::default(),
            camera: default_camera(),
            objects: Vec::new(),
            lights: Vec::new(),
        }
    }
}

/// The default camera: orthographic, eye (0, 0, 10), target the origin, up +y, 2.5 tall.
///
/// # Panics
/// Never: the constant camera is not degenerate.
#[must_use]
pub fn default_camera() -> Camera {
    Camera::look_at(
        DVec3::new(0.0, 0.0, 10.0),
        DVec3::ZERO,
        DVec3::Y,
        Projection::Orthographic { view_height: 2.5 },
    )
    .expect("the default camera is not degenerate")
}

impl Scene {
    /// Parses and validates a scene file's text; `name` is used in error messages and
    /// `options` says where heightmap paths may lead.
    ///
    /// # Errors
    /// [`crate::Error::Syntax`] for TOML and type errors (with line and column),
    /// [`crate::Error::Invalid`] for values out of range (with the key path), and
    /// heightmap read errors.
    pub fn from_toml(text: &str, name: &str, options: &LoadOptions) -> crate::Result<Scene> {
        file::parse(text, name, options)
    }

    /// The scene-wide part of the model that [`crate::lighting::shade`] takes: I_a, the
    /// lights and the specular model.
    #[must_use]
    pub fn lighting(&self) -> Lighting<'_> {
        Lighting { I_a: self.ambient, lights: &self.lights, model: self.model }
    }

    /// Reads and validates a scene file; heightmap paths are relative to its folder.
    ///
    /// # Errors
    /// As [`Scene::from_toml`], and [`crate::Error::Io`] when the file cannot be read.
    pub fn load(path: &std::path::Path, allow_outside_paths: bool) -> crate::Result<Scene> {
        file::load(path, &LoadOptions { allow_outside_paths, ..LoadOptions::default() })
            .map(|(scene, _)| scene)
    }

    /// Reads a scene from `reader` (standard input, say: at most
    /// [`crate::limits::MAX_SCENE_BYTES`] are read, whatever it holds) and validates it;
    /// `name` is used in messages. Returns the scene and the heightmaps it read.
    ///
    /// # Errors
    /// As [`Scene::from_toml`], [`crate::Error::Invalid`] past the size limit and
    /// [`crate::Error::Io`] when reading fails.
    pub fn from_reader(
        reader: impl std::io::Read,
        name: &str,
        options: &LoadOptions,
    ) -> crate::Result<(Scene, Vec<std::path::PathBuf>)> {
        let bytes = file::read_limited(reader, crate::limits::MAX_SCENE_BYTES)
            .map_err(|e| e.into_error(std::path::Path::new(name), name))?;
        file::parse_text(&bytes, name, options)
    }

    /// [`Scene::load`] with `options` (its overrides; its `base_dir` is the file's folder,
    /// whatever it says), and every file it read: the scene file, then its heightmaps (so
    /// that an output can be refused when it is one of them).
    ///
    /// # Errors
    /// As [`Scene::load`].
    pub fn load_with_inputs(
        path: &std::path::Path,
        options: &LoadOptions,
    ) -> crate::Result<(Scene, Vec<std::path::PathBuf>)> {
        file::load(path, options)
    }
}
