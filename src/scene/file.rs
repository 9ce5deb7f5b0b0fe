//! The scene file: a serde mirror of the TOML (unknown keys refused), then `validate` into
//! the checked domain types of [`super`]. A scene names only what it uses: every key has a
//! documented default, and a key that the object's kind does not use is an error rather
//! than silently ignored.
//!
//! Errors name the file, the key path (`light[2].direction`) and, for TOML and type errors,
//! the line and column.

use super::{Antialias, ImageSettings, Object, Scene, Shading, default_camera};
use crate::camera::{Camera, Projection};
use crate::color::Encoding;
use crate::error::{Error, Result};
use crate::lighting::{Attenuation, Emitter, Light, Material, Rgb, SpecularModel, SpotCone};
use crate::limits;
use crate::surface::{Bump, HeightKind, HeightMap, Heightfield, PolySphere, Sphere, Surface, Wave};
use glam::{DVec2, DVec3};
use serde::Deserialize;
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use std::fmt;
use std::path::{Path, PathBuf};

/// Where a scene's relative paths (heightmaps) are resolved and whether they may leave it.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LoadOptions {
    /// Folder that relative paths are relative to; `None` is the current folder.
    pub base_dir: Option<PathBuf>,
    /// Allow heightmap paths that resolve outside `base_dir` (absolute paths, `..`, links).
    pub allow_outside_paths: bool,
}

/// Reads a scene file (at most [`limits::MAX_SCENE_BYTES`]) and validates it.
pub(super) fn load(path: &Path, allow_outside_paths: bool) -> Result<Scene> {
    let io = |source| Error::Io { path: path.to_owned(), source };
    let size = std::fs::metadata(path).map_err(io)?.len();
    if size > limits::MAX_SCENE_BYTES {
        return Err(Error::Invalid {
            file: path.display().to_string(),
            key: "(file)".into(),
            message: format!("{size} bytes is over the limit of {} bytes", limits::MAX_SCENE_BYTES),
        });
    }
    let bytes = std::fs::read(path).map_err(io)?;
    let name = path.display().to_string();
    let text = String::from_utf8(bytes).map_err(|e| Error::Syntax {
        file: name.clone(),
        line: 1,
        column: 1,
        key: String::new(),
        message: format!("not UTF-8: {e}"),
    })?;
    let base_dir = path.parent().map(|p| if p.as_os_str().is_empty() { Path::new(".") } else { p });
    let options = LoadOptions { base_dir: base_dir.map(Path::to_owned), allow_outside_paths };
    parse(&text, &name, &options)
}

/// Parses and validates a scene from TOML text.
pub(super) fn parse(text: &str, name: &str, options: &LoadOptions) -> Result<Scene> {
    let syntax = |e: toml::de::Error, key: String| {
        let (line, column) = e.span().map_or((1, 1), |s| line_column(text, s.start));
        Error::Syntax { file: name.into(), line, column, key, message: e.message().trim().to_owned() }
    };
    let de = toml::Deserializer::parse(text).map_err(|e| syntax(e, String::new()))?;
    let file: SceneFile = serde_path_to_error::deserialize(de).map_err(|e| {
        let key = e.path().to_string();
        let key = if key == "." || key.is_empty() { String::new() } else { format!("{key}: ") };
        syntax(e.into_inner(), key)
    })?;
    Validator { file: name, options, heightmap_pixels: std::cell::Cell::new(0) }.scene(file)
}

/// 1-based line and column (in characters) of byte offset `at`.
fn line_column(text: &str, at: usize) -> (usize, usize) {
    let before = &text[..text.floor_char_boundary(at.min(text.len()))];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

// ---------------------------------------------------------------------------------------
// The serde mirror. Every field is optional unless the scene cannot mean anything without
// it; defaults are applied in validation, where they are documented.

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    model: Option<ModelName>,
    ambient: Option<Colour>,
    background: Option<Colour>,
    image: Option<ImageFile>,
    camera: Option<CameraFile>,
    #[serde(default)]
    sphere: Vec<SphereFile>,
    #[serde(default)]
    heightfield: Vec<HeightfieldFile>,
    #[serde(default)]
    light: Vec<LightFile>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "kebab-case")]
enum ModelName {
    Phong,
    BlinnPhong,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ImageFile {
    width: Option<u32>,
    height: Option<u32>,
    samples: Option<u32>,
    encoding: Option<EncodingName>,
    antialias: Option<AntialiasName>,
}

#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "kebab-case")]
enum AntialiasName {
    Supersample,
    Coverage,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "kebab-case")]
enum EncodingName {
    Srgb,
    Linear,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraFile {
    projection: Option<ProjectionName>,
    eye: Option<[f64; 3]>,
    target: Option<[f64; 3]>,
    up: Option<[f64; 3]>,
    view_height: Option<f64>,
    fov_deg: Option<f64>,
}

#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "kebab-case")]
enum ProjectionName {
    Orthographic,
    Perspective,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SphereFile {
    center: Option<[f64; 3]>,
    radius: Option<f64>,
    tessellation: Option<TessellationFile>,
    shading: Option<ShadingName>,
    material: Option<MaterialFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TessellationFile {
    segments: u32,
    rings: u32,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "kebab-case")]
enum ShadingName {
    Flat,
    Gouraud,
    Phong,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct MaterialFile {
    ke: Option<Colour>,
    ka: Option<Colour>,
    kd: Option<Colour>,
    ks: Option<Colour>,
    shininess: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct HeightfieldFile {
    kind: KindName,
    base: Option<f64>,
    domain: Option<DomainFile>,
    bumps: Option<Vec<BumpFile>>,
    waves: Option<Vec<WaveFile>>,
    image: Option<String>,
    height_scale: Option<f64>,
    material: Option<MaterialFile>,
}

#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "kebab-case")]
enum KindName {
    Plane,
    Bumps,
    Waves,
    Image,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DomainFile {
    min: [f64; 2],
    max: [f64; 2],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BumpFile {
    center: Option<[f64; 2]>,
    height: f64,
    width: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WaveFile {
    amplitude: f64,
    wavelength: f64,
    direction: Option<[f64; 2]>,
    phase_deg: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LightFile {
    #[serde(rename = "type")]
    kind: LightName,
    intensity: Option<Colour>,
    position: Option<[f64; 3]>,
    direction: Option<[f64; 3]>,
    attenuation: Option<[f64; 3]>,
    focus: Option<f64>,
    outer_angle_deg: Option<f64>,
}

#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "kebab-case")]
enum LightName {
    Directional,
    Point,
    Spot,
}

/// A colour: `[r, g, b]` or one number for grey.
struct Colour([f64; 3]);

impl<'de> Deserialize<'de> for Colour {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        d.deserialize_any(ColourVisitor)
    }
}

struct ColourVisitor;

impl<'de> Visitor<'de> for ColourVisitor {
    type Value = Colour;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a colour: one number (grey) or an array [r, g, b]")
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> std::result::Result<Colour, E> {
        Ok(Colour([v; 3]))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> std::result::Result<Colour, E> {
        Ok(Colour([v as f64; 3]))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> std::result::Result<Colour, E> {
        Ok(Colour([v as f64; 3]))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<Colour, A::Error> {
        let mut c = [0.0; 3];
        for (i, slot) in c.iter_mut().enumerate() {
            *slot = seq.next_element()?.ok_or_else(|| de::Error::invalid_length(i, &self))?;
        }
        if seq.next_element::<de::IgnoredAny>()?.is_some() {
            return Err(de::Error::invalid_length(4, &self));
        }
        Ok(Colour(c))
    }
}

// ---------------------------------------------------------------------------------------
// Validation into domain types.

struct Validator<'a> {
    file: &'a str,
    options: &'a LoadOptions,
    /// Heightmap pixels read so far: all of a scene's heightmaps share one budget.
    heightmap_pixels: std::cell::Cell<u64>,
}

type Key<'k> = &'k str;

impl Validator<'_> {
    fn invalid(&self, key: Key, message: impl Into<String>) -> Error {
        Error::Invalid { file: self.file.into(), key: key.into(), message: message.into() }
    }

    fn scene(&self, f: SceneFile) -> Result<Scene> {
        if f.light.len() > limits::MAX_LIGHTS {
            return Err(self.invalid(
                "light",
                format!("{} lights is over the limit of {}", f.light.len(), limits::MAX_LIGHTS),
            ));
        }
        let objects = f.sphere.len() + f.heightfield.len();
        if objects > limits::MAX_OBJECTS {
            return Err(self.invalid(
                "sphere",
                format!("{objects} objects is over the limit of {}", limits::MAX_OBJECTS),
            ));
        }
        let polygons: u64 = f
            .sphere
            .iter()
            .filter_map(|s| s.tessellation.as_ref())
            .map(|t| u64::from(t.segments) * u64::from(t.rings))
            .sum();
        if polygons > limits::MAX_POLYGONS {
            return Err(self.invalid(
                "sphere",
                format!(
                    "the tessellations have {polygons} polygons in all, over the limit of {}",
                    limits::MAX_POLYGONS
                ),
            ));
        }
        let image = self.image(f.image)?;
        let camera = match f.camera {
            Some(c) => self.camera(c)?,
            None => default_camera(),
        };
        let mut scene = Scene {
            model: match f.model.unwrap_or(ModelName::BlinnPhong) {
                ModelName::Phong => SpecularModel::Phong,
                ModelName::BlinnPhong => SpecularModel::BlinnPhong,
            },
            ambient: self.colour("ambient", f.ambient, Rgb::ZERO)?,
            background: self.colour("background", f.background, Rgb::ZERO)?,
            image,
            camera,
            objects: Vec::with_capacity(objects),
            lights: Vec::with_capacity(f.light.len()),
        };
        for (i, s) in f.sphere.into_iter().enumerate() {
            scene.objects.push(self.sphere(&format!("sphere[{i}]"), s)?);
        }
        for (i, h) in f.heightfield.into_iter().enumerate() {
            scene.objects.push(self.heightfield(&format!("heightfield[{i}]"), h)?);
        }
        for (i, l) in f.light.into_iter().enumerate() {
            scene.lights.push(self.light(&format!("light[{i}]"), l)?);
        }
        if scene.image.antialias == Antialias::Coverage {
            let analytic = scene.objects.iter().all(|o| matches!(o.surface, Surface::Sphere(_)));
            let ortho = matches!(scene.camera.projection, Projection::Orthographic { .. });
            if !analytic || !ortho {
                return Err(self.invalid(
                    "image.antialias",
                    "\"coverage\" needs an orthographic camera and only analytic spheres (no tessellation, no heightfields)",
                ));
            }
        }
        Ok(scene)
    }

    fn image(&self, f: Option<ImageFile>) -> Result<ImageSettings> {
        let d = ImageSettings::default();
        let Some(f) = f else { return Ok(d) };
        let width = self.side("image.width", f.width.unwrap_or(d.width))?;
        let height = self.side("image.height", f.height.unwrap_or(d.height))?;
        let samples = f.samples.unwrap_or(d.samples);
        if samples == 0 || samples > limits::MAX_SAMPLES {
            return Err(
                self.invalid("image.samples", format!("{samples} is not in 1..={}", limits::MAX_SAMPLES))
            );
        }
        check_budget(
            &format!("{}: image", self.file),
            u64::from(width),
            u64::from(height),
            u64::from(samples),
        )?;
        let encoding = match f.encoding.unwrap_or(EncodingName::Srgb) {
            EncodingName::Srgb => Encoding::Srgb,
            EncodingName::Linear => Encoding::Linear,
        };
        let antialias = match f.antialias.unwrap_or(AntialiasName::Supersample) {
            AntialiasName::Supersample => Antialias::Supersample,
            AntialiasName::Coverage if samples > 1 => {
                return Err(self.invalid(
                    "image.samples",
                    "antialias = \"coverage\" takes one sample per pixel inside silhouettes; remove samples",
                ));
            }
            AntialiasName::Coverage => Antialias::Coverage,
        };
        Ok(ImageSettings { width, height, samples, encoding, antialias })
    }

    fn side(&self, key: Key, v: u32) -> Result<u32> {
        if v == 0 || v > limits::MAX_SIDE {
            return Err(self.invalid(key, format!("{v} is not in 1..={}", limits::MAX_SIDE)));
        }
        Ok(v)
    }

    fn camera(&self, f: CameraFile) -> Result<Camera> {
        let projection_name = f.projection.unwrap_or(ProjectionName::Orthographic);
        let projection = match projection_name {
            ProjectionName::Orthographic => {
                self.unused(
                    "camera.fov_deg",
                    f.fov_deg.is_some(),
                    "an orthographic camera (it uses view_height)",
                )?;
                let view_height = self.positive("camera.view_height", f.view_height.unwrap_or(2.5))?;
                Projection::Orthographic { view_height }
            }
            ProjectionName::Perspective => {
                self.unused(
                    "camera.view_height",
                    f.view_height.is_some(),
                    "a perspective camera (it uses fov_deg)",
                )?;
                let fov = self.number("camera.fov_deg", f.fov_deg.unwrap_or(30.0))?;
                if !(fov > 0.0 && fov < 180.0) {
                    return Err(self.invalid("camera.fov_deg", format!("{fov} is not in (0, 180)")));
                }
                Projection::Perspective { fov_y: fov.to_radians() }
            }
        };
        let eye = self.point("camera.eye", f.eye.unwrap_or([0.0, 0.0, 10.0]))?;
        let target = self.point("camera.target", f.target.unwrap_or([0.0; 3]))?;
        let up = self.direction("camera.up", f.up.unwrap_or([0.0, 1.0, 0.0]))?;
        if (target - eye).length() == 0.0 {
            return Err(self.invalid("camera.target", "equals camera.eye: the camera looks nowhere"));
        }
        Camera::look_at(eye, target, up, projection)
            .ok_or_else(|| self.invalid("camera.up", "is parallel to the viewing direction (target − eye)"))
    }

    fn sphere(&self, key: Key, f: SphereFile) -> Result<Object> {
        let center = self.point(&format!("{key}.center"), f.center.unwrap_or([0.0; 3]))?;
        let radius = self.positive(&format!("{key}.radius"), f.radius.unwrap_or(1.0))?;
        let sphere = Sphere { center, radius };
        let material = self.material(&format!("{key}.material"), f.material)?;
        let (surface, shading) = match f.tessellation {
            None => {
                if f.shading.is_some() {
                    return Err(self.invalid(&format!("{key}.shading"), "needs a tessellation: an analytic sphere is always shaded per pixel with its exact normal"));
                }
                (Surface::Sphere(sphere), Shading::Phong)
            }
            Some(t) => {
                let tkey = format!("{key}.tessellation");
                let segments =
                    self.count(&format!("{tkey}.segments"), t.segments, 3, limits::MAX_SEGMENTS)?;
                let rings = self.count(&format!("{tkey}.rings"), t.rings, 2, limits::MAX_RINGS)?;
                let shading = match f.shading.unwrap_or(ShadingName::Phong) {
                    ShadingName::Flat => Shading::Flat,
                    ShadingName::Gouraud => Shading::Gouraud,
                    ShadingName::Phong => Shading::Phong,
                };
                (Surface::Polygonal(PolySphere::new(sphere, segments as usize, rings as usize)), shading)
            }
        };
        Ok(Object { surface, material, shading })
    }

    fn count(&self, key: Key, v: u32, lo: u32, hi: u32) -> Result<u32> {
        if v < lo || v > hi {
            return Err(self.invalid(key, format!("{v} is not in {lo}..={hi}")));
        }
        Ok(v)
    }

    fn material(&self, key: Key, f: Option<MaterialFile>) -> Result<Material> {
        let f = f.unwrap_or_default();
        let d = Material::default();
        let alpha = self.number(&format!("{key}.shininess"), f.shininess.unwrap_or(d.alpha))?;
        if alpha < 0.0 {
            return Err(self.invalid(&format!("{key}.shininess"), format!("{alpha} is negative")));
        }
        Ok(Material {
            k_e: self.colour(&format!("{key}.ke"), f.ke, d.k_e)?,
            k_a: self.colour(&format!("{key}.ka"), f.ka, d.k_a)?,
            k_d: self.colour(&format!("{key}.kd"), f.kd, d.k_d)?,
            k_s: self.colour(&format!("{key}.ks"), f.ks, d.k_s)?,
            alpha,
        })
    }

    fn heightfield(&self, key: Key, f: HeightfieldFile) -> Result<Object> {
        let sub = |name: &str| format!("{key}.{name}");
        let (min, max) = match &f.domain {
            Some(d) => (self.point2(&sub("domain.min"), d.min)?, self.point2(&sub("domain.max"), d.max)?),
            None => (DVec2::splat(-2.0), DVec2::splat(2.0)),
        };
        if !(min.x < max.x && min.y < max.y) {
            return Err(self.invalid(&sub("domain"), "min must be below max on both axes"));
        }
        let base = self.number(&sub("base"), f.base.unwrap_or(0.0))?;
        let uses = |name: &str, present: bool, used_by: KindName| {
            self.unused(&sub(name), present && f.kind != used_by, &format!("kind = \"{}\"", kind_str(f.kind)))
        };
        uses("bumps", f.bumps.is_some(), KindName::Bumps)?;
        uses("waves", f.waves.is_some(), KindName::Waves)?;
        uses("image", f.image.is_some(), KindName::Image)?;
        uses("height_scale", f.height_scale.is_some(), KindName::Image)?;
        let kind = match f.kind {
            KindName::Plane => HeightKind::Plane,
            KindName::Bumps => HeightKind::Bumps(self.bumps(&sub("bumps"), f.bumps)?),
            KindName::Waves => HeightKind::Waves(self.waves(&sub("waves"), f.waves)?),
            KindName::Image => {
                let path = f.image.ok_or_else(|| {
                    self.invalid(&sub("image"), "kind = \"image\" needs image = \"path.png\"")
                })?;
                let scale = self.number(&sub("height_scale"), f.height_scale.unwrap_or(1.0))?;
                HeightKind::Image(self.heightmap(&sub("image"), &path, scale)?)
            }
        };
        let material = self.material(&sub("material"), f.material)?;
        Ok(Object {
            surface: Surface::Heightfield(Heightfield::new(kind, base, min, max)),
            material,
            shading: Shading::Phong,
        })
    }

    fn bumps(&self, key: Key, f: Option<Vec<BumpFile>>) -> Result<Vec<Bump>> {
        let list = self.terms_list(key, f, "bumps = [{ center = [0, 0], height = 0.5, width = 0.3 }]")?;
        list.into_iter()
            .enumerate()
            .map(|(i, b)| {
                let k = format!("{key}[{i}]");
                Ok(Bump {
                    center: self.point2(&format!("{k}.center"), b.center.unwrap_or([0.0; 2]))?,
                    height: self.number(&format!("{k}.height"), b.height)?,
                    width: self.positive(&format!("{k}.width"), b.width)?,
                })
            })
            .collect()
    }

    fn waves(&self, key: Key, f: Option<Vec<WaveFile>>) -> Result<Vec<Wave>> {
        let list = self.terms_list(key, f, "waves = [{ amplitude = 0.1, wavelength = 1 }]")?;
        list.into_iter()
            .enumerate()
            .map(|(i, w)| {
                let k = format!("{key}[{i}]");
                let d = w.direction.unwrap_or([1.0, 0.0]);
                let dk = format!("{k}.direction");
                let direction = self
                    .point2(&dk, d)?
                    .try_normalize()
                    .ok_or_else(|| self.invalid(&dk, "has zero length"))?;
                Ok(Wave {
                    amplitude: self.number(&format!("{k}.amplitude"), w.amplitude)?,
                    wavelength: self.positive(&format!("{k}.wavelength"), w.wavelength)?,
                    direction,
                    phase: self.number(&format!("{k}.phase_deg"), w.phase_deg.unwrap_or(0.0))?.to_radians(),
                })
            })
            .collect()
    }

    fn terms_list<T>(&self, key: Key, f: Option<Vec<T>>, example: &str) -> Result<Vec<T>> {
        let list = f.ok_or_else(|| self.invalid(key, format!("is missing; e.g. {example}")))?;
        if list.is_empty() || list.len() > limits::MAX_TERMS {
            return Err(
                self.invalid(key, format!("has {} entries, not 1..={}", list.len(), limits::MAX_TERMS))
            );
        }
        Ok(list)
    }

    fn heightmap(&self, key: Key, path: &str, scale: f64) -> Result<HeightMap> {
        let base = self.options.base_dir.clone().unwrap_or_else(|| PathBuf::from("."));
        let full = base.join(path);
        let io = |source| Error::Io { path: full.clone(), source };
        if !self.options.allow_outside_paths {
            let root = base.canonicalize().map_err(|source| Error::Io { path: base.clone(), source })?;
            let resolved = full.canonicalize().map_err(io)?;
            if !resolved.starts_with(&root) {
                return Err(self.invalid(key, format!(
                    "\"{path}\" resolves to {}, outside the scene's folder {}; pass --allow-outside-paths to read it",
                    resolved.display(),
                    root.display()
                )));
            }
        }
        let bad = |message: String| Error::Image { path: full.clone(), message };
        let reader = image::ImageReader::open(&full).map_err(io)?.with_guessed_format().map_err(io)?;
        let (w, h) = reader.into_dimensions().map_err(|e| bad(e.to_string()))?;
        if u64::from(w) * u64::from(h) > limits::MAX_HEIGHTMAP_PIXELS || w < 2 || h < 2 {
            return Err(self.invalid(
                key,
                format!(
                    "heightmap is {w}×{h}; it must be at least 2×2 and at most {} pixels",
                    limits::MAX_HEIGHTMAP_PIXELS
                ),
            ));
        }
        let total = self.heightmap_pixels.get() + u64::from(w) * u64::from(h);
        if total > limits::MAX_HEIGHTMAP_PIXELS {
            return Err(self.invalid(
                key,
                format!(
                    "the scene's heightmaps have {total} pixels in all, over the limit of {}",
                    limits::MAX_HEIGHTMAP_PIXELS
                ),
            ));
        }
        self.heightmap_pixels.set(total);
        // Decode under limits that match what was just checked, and trust only the decoded
        // image's own size (the file may have changed since its header was read).
        let mut reader = image::ImageReader::open(&full).map_err(io)?.with_guessed_format().map_err(io)?;
        let mut decoder_limits = image::Limits::default();
        decoder_limits.max_image_width = Some(w);
        decoder_limits.max_image_height = Some(h);
        decoder_limits.max_alloc = Some(limits::MAX_HEIGHTMAP_PIXELS * 8);
        reader.limits(decoder_limits);
        let img = reader.decode().map_err(|e| bad(e.to_string()))?.into_luma16();
        let (width, height) = (img.width() as usize, img.height() as usize);
        if width < 2 || height < 2 {
            return Err(bad(format!("decoded as {width}×{height}, not at least 2×2")));
        }
        let samples = img.pixels().map(|p| f32::from(p.0[0]) / 65535.0).collect();
        Ok(HeightMap { width, height, samples, scale })
    }

    fn light(&self, key: Key, f: LightFile) -> Result<Light> {
        let sub = |name: &str| format!("{key}.{name}");
        let intensity = self.colour(&sub("intensity"), f.intensity, Rgb::ONE)?;
        let kind = match f.kind {
            LightName::Directional => "a directional light",
            LightName::Point => "a point light",
            LightName::Spot => "a spot light",
        };
        let is_local = f.kind != LightName::Directional;
        self.unused(&sub("position"), f.position.is_some() && !is_local, kind)?;
        self.unused(&sub("attenuation"), f.attenuation.is_some() && !is_local, kind)?;
        self.unused(&sub("direction"), f.direction.is_some() && f.kind == LightName::Point, kind)?;
        self.unused(&sub("focus"), f.focus.is_some() && f.kind != LightName::Spot, kind)?;
        self.unused(&sub("outer_angle_deg"), f.outer_angle_deg.is_some() && f.kind != LightName::Spot, kind)?;
        let need = |name: &str, v: Option<[f64; 3]>| {
            v.ok_or_else(|| self.invalid(&sub(name), format!("is required for {kind}")))
        };
        let emitter = match f.kind {
            LightName::Directional => Emitter::Directional {
                direction: self.direction(&sub("direction"), need("direction", f.direction)?)?,
            },
            LightName::Point => Emitter::Point {
                position: self.point(&sub("position"), need("position", f.position)?)?,
                attenuation: self.attenuation(&sub("attenuation"), f.attenuation)?,
            },
            LightName::Spot => {
                let axis = self.direction(&sub("direction"), need("direction", f.direction)?)?;
                let focus = self.number(&sub("focus"), f.focus.unwrap_or(1.0))?;
                if focus < 0.0 {
                    return Err(self.invalid(&sub("focus"), format!("{focus} is negative")));
                }
                let outer = self.number(&sub("outer_angle_deg"), f.outer_angle_deg.unwrap_or(45.0))?;
                if !(outer > 0.0 && outer < 180.0) {
                    return Err(self.invalid(&sub("outer_angle_deg"), format!("{outer} is not in (0, 180)")));
                }
                Emitter::Spot {
                    position: self.point(&sub("position"), need("position", f.position)?)?,
                    attenuation: self.attenuation(&sub("attenuation"), f.attenuation)?,
                    cone: SpotCone::new(axis, focus, outer.to_radians()).expect("axis checked non-zero"),
                }
            }
        };
        Ok(Light { intensity, emitter })
    }

    fn attenuation(&self, key: Key, f: Option<[f64; 3]>) -> Result<Attenuation> {
        let [a0, a1, a2] = f.unwrap_or([1.0, 0.0, 0.0]);
        for (i, c) in [a0, a1, a2].iter().enumerate() {
            self.number(&format!("{key}[{i}]"), *c)?;
        }
        if a0 < limits::MIN_POSITIVE {
            return Err(self.invalid(
                key,
                format!("a0 = {a0} must be > 0 (at least {:e}): f_att = 1/a0 at d = 0", limits::MIN_POSITIVE),
            ));
        }
        let a = Attenuation { a0, a1, a2 };
        if !a.is_positive_for_all_distances() {
            return Err(self.invalid(key, format!(
                "[{a0}, {a1}, {a2}]: a0 + a1·d + a2·d² must be finite and > 0 for every distance d ≥ 0 (e.g. a0 > 0 and a1, a2 ≥ 0)"
            )));
        }
        Ok(a)
    }

    fn unused(&self, key: Key, present: bool, user: &str) -> Result<()> {
        if present {
            return Err(self.invalid(key, format!("is not used by {user}; remove it")));
        }
        Ok(())
    }

    /// A finite number within ±[`limits::MAX_MAGNITUDE`].
    fn number(&self, key: Key, v: f64) -> Result<f64> {
        if !v.is_finite() {
            return Err(self.invalid(key, format!("{v} is not a finite number")));
        }
        if v.abs() > limits::MAX_MAGNITUDE {
            return Err(self.invalid(
                key,
                format!(
                    "{v} is beyond ±{:e}; scale the scene (the fast shader works in f32)",
                    limits::MAX_MAGNITUDE
                ),
            ));
        }
        Ok(v)
    }

    /// A length: a number of at least [`limits::MIN_POSITIVE`].
    fn positive(&self, key: Key, v: f64) -> Result<f64> {
        if self.number(key, v)? < limits::MIN_POSITIVE {
            return Err(self.invalid(key, format!("{v} must be > 0 (at least {:e})", limits::MIN_POSITIVE)));
        }
        Ok(v)
    }

    fn point(&self, key: Key, v: [f64; 3]) -> Result<DVec3> {
        for (i, c) in v.iter().enumerate() {
            self.number(&format!("{key}[{i}]"), *c)?;
        }
        Ok(DVec3::from_array(v))
    }

    fn point2(&self, key: Key, v: [f64; 2]) -> Result<DVec2> {
        for (i, c) in v.iter().enumerate() {
            self.number(&format!("{key}[{i}]"), *c)?;
        }
        Ok(DVec2::from_array(v))
    }

    fn direction(&self, key: Key, v: [f64; 3]) -> Result<DVec3> {
        self.point(key, v)?
            .try_normalize()
            .ok_or_else(|| self.invalid(key, "has zero length (or is too long to normalise)"))
    }

    fn colour(&self, key: Key, v: Option<Colour>, default: Rgb) -> Result<Rgb> {
        let Some(Colour(c)) = v else {
            return Ok(default);
        };
        for (i, x) in c.iter().enumerate() {
            let x = self.number(&format!("{key}[{i}]"), *x)?;
            if x < 0.0 {
                return Err(self.invalid(key, format!("{x} is negative; colours and intensities are ≥ 0")));
            }
        }
        Ok(Rgb::from_array(c))
    }
}

fn kind_str(k: KindName) -> &'static str {
    match k {
        KindName::Plane => "plane",
        KindName::Bumps => "bumps",
        KindName::Waves => "waves",
        KindName::Image => "image",
    }
}

/// Refuses a render whose pixels or samples are over the budget in [`limits`].
///
/// # Errors
/// [`Error::TooLarge`] naming `what` and the limit it is over.
pub fn check_budget(what: &str, width: u64, height: u64, samples: u64) -> Result<()> {
    let pixels = width.saturating_mul(height);
    let work = pixels.saturating_mul(samples.saturating_mul(samples));
    let side = u64::from(limits::MAX_SIDE);
    let reason = if width == 0 || height == 0 {
        format!("{width}×{height} pixels: a side is 0")
    } else if width > side || height > side {
        format!("{width}×{height} pixels: a side is over the limit of {side}")
    } else if pixels > limits::MAX_PIXELS {
        format!("{width}×{height} = {pixels} pixels is over the budget of {} pixels", limits::MAX_PIXELS)
    } else if samples == 0 || samples > u64::from(limits::MAX_SAMPLES) {
        format!("{samples}×{samples} samples per pixel: n must be in 1..={}", limits::MAX_SAMPLES)
    } else if work > limits::MAX_SAMPLE_WORK {
        format!(
            "{width}×{height} pixels × {samples}×{samples} samples = {work} samples is over the budget of {} samples",
            limits::MAX_SAMPLE_WORK
        )
    } else {
        return Ok(());
    };
    Err(Error::TooLarge { what: what.into(), reason })
}

#[cfg(test)]
mod tests;
