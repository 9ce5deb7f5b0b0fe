//! The scene file: a serde mirror of the TOML (unknown keys refused), then `validate` into
//! the checked domain types of [`super`]. A scene names only what it uses: every key has a
//! documented default, and a key that the object's kind does not use is an error rather
//! than silently ignored.
//!
//! Errors name the file, the key path (`light[2].direction`) and, for TOML and type errors,
//! the line and column.

use super::overrides::Override;
use super::{Antialias, ImageSettings, Object, Scene, Shading, default_camera, rules};
use crate::camera::{Camera, Projection};
use crate::color::Encoding;
use crate::error::{Error, Result};
use crate::lighting::{Attenuation, Emitter, Light, Material, Rgb, SpecularModel, SpotCone};
use crate::limits;
use crate::surface::{Bump, HeightKind, HeightMap, Heightfield, PolySphere, Sphere, Surface, Wave};
use glam::{DVec2, DVec3};
use serde::Deserialize;
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use std::cell::{Cell, RefCell};
use std::fmt;
use std::path::{Path, PathBuf};

/// Where a scene's relative paths (heightmaps) are resolved, whether they may leave it,
/// and the keys the command line overrides.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadOptions {
    /// Folder that relative paths are relative to; `None` is the current folder.
    pub base_dir: Option<PathBuf>,
    /// Allow heightmap paths that resolve outside `base_dir` (absolute paths, `..`, links).
    pub allow_outside_paths: bool,
    /// `--set KEY=VALUE` overrides, applied in order to the file before it is read.
    pub overrides: Vec<Override>,
}

/// Reads a scene file (at most [`limits::MAX_SCENE_BYTES`]) and validates it; returns the
/// scene and every file it read (the scene file first, then its heightmaps).
pub(super) fn load(path: &Path, options: &LoadOptions) -> Result<(Scene, Vec<PathBuf>)> {
    let name = path.display().to_string();
    let bytes = read_bounded(path, limits::MAX_SCENE_BYTES).map_err(|e| e.into_error(path, &name))?;
    let base_dir = path.parent().map(|p| if p.as_os_str().is_empty() { Path::new(".") } else { p });
    let options = LoadOptions { base_dir: base_dir.map(Path::to_owned), ..options.clone() };
    let (scene, mut inputs) = parse_text(&bytes, &name, &options)?;
    inputs.insert(0, path.to_owned());
    Ok((scene, inputs))
}

/// Why a bounded read failed.
pub(crate) enum Bounded {
    /// The operating system's error, or a file that is not a regular file.
    Io(std::io::Error),
    /// More bytes than the limit.
    TooLong,
}

impl Bounded {
    /// The error of a scene file `name` (read from `path`) that could not be read.
    pub(crate) fn into_error(self, path: &Path, name: &str) -> Error {
        match self {
            Bounded::Io(source) => Error::Io { path: path.to_owned(), source },
            Bounded::TooLong => Error::Invalid {
                file: name.to_owned(),
                key: "(file)".into(),
                message: format!("is over the limit of {} bytes", limits::MAX_SCENE_BYTES),
            },
        }
    }
}

/// At most `limit` bytes of a regular file (a FIFO, device or folder is refused before it
/// is opened for reading), read through a bounded reader: the size the file reports is
/// not trusted (`/dev/zero` reports 0).
pub(crate) fn read_bounded(path: &Path, limit: u64) -> std::result::Result<Vec<u8>, Bounded> {
    let meta = std::fs::metadata(path).map_err(Bounded::Io)?;
    if !meta.is_file() {
        return Err(Bounded::Io(std::io::Error::other("is not a regular file")));
    }
    read_limited(std::fs::File::open(path).map_err(Bounded::Io)?, limit)
}

/// At most `limit` bytes of `reader` (standard input, say).
pub(crate) fn read_limited(reader: impl std::io::Read, limit: u64) -> std::result::Result<Vec<u8>, Bounded> {
    use std::io::Read;
    let mut bytes = Vec::new();
    reader.take(limit + 1).read_to_end(&mut bytes).map_err(Bounded::Io)?;
    if bytes.len() as u64 > limit {
        return Err(Bounded::TooLong);
    }
    Ok(bytes)
}

/// Validates scene-file bytes (UTF-8 TOML); returns the scene and the heightmaps it read.
pub(super) fn parse_text(bytes: &[u8], name: &str, options: &LoadOptions) -> Result<(Scene, Vec<PathBuf>)> {
    let text = std::str::from_utf8(bytes).map_err(|e| Error::Syntax {
        file: name.to_owned(),
        line: 1,
        column: 1,
        key: String::new(),
        message: format!("not UTF-8: {e}"),
    })?;
    parse_with_inputs(text, name, options)
}

/// Parses and validates a scene from TOML text.
pub(super) fn parse(text: &str, name: &str, options: &LoadOptions) -> Result<Scene> {
    parse_with_inputs(text, name, options).map(|(scene, _)| scene)
}

/// [`parse`], and the heightmaps it read.
fn parse_with_inputs(text: &str, name: &str, options: &LoadOptions) -> Result<(Scene, Vec<PathBuf>)> {
    let syntax = |e: toml::de::Error, key: String| {
        let (line, column) = e.span().map_or((1, 1), |s| line_column(text, s.start));
        let message = readable(&key, e.message().trim(), e.span().map(|s| &text[s]));
        let key = if key.is_empty() { key } else { format!("{key}: ") };
        Error::Syntax { file: name.into(), line, column, key, message }
    };
    let de = toml::Deserializer::parse(text).map_err(|e| syntax(e, String::new()))?;
    let from_text = |de| {
        serde_path_to_error::deserialize::<_, SceneFile>(de).map_err(|e| {
            let key = e.path().to_string();
            let key = if key == "." { String::new() } else { key };
            syntax(e.into_inner(), key)
        })
    };
    let file = if options.overrides.is_empty() {
        from_text(de)?
    } else {
        with_overrides(text, name, &options.overrides, || {
            from_text(toml::Deserializer::parse(text).map_err(|e| syntax(e, String::new()))?)
        })?
    };
    let v = Validator {
        file: name,
        overrides: &options.overrides,
        options,
        heightmap_pixels: Cell::new(0),
        inputs: RefCell::new(Vec::new()),
        decoded: RefCell::new(Vec::new()),
    };
    let scene = v.scene(file)?;
    Ok((scene, v.inputs.into_inner()))
}

/// The file with `overrides` applied to its table. A type error at an overridden key names
/// the override; one elsewhere is the file's own, reported with its line by `located`.
fn with_overrides(
    text: &str,
    name: &str,
    overrides: &[Override],
    located: impl FnOnce() -> Result<SceneFile>,
) -> Result<SceneFile> {
    let mut table: toml::Table = match text.parse() {
        Ok(t) => t,
        Err(_) => return located(),
    };
    for o in overrides {
        o.apply(&mut table)?;
    }
    serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
        let key = e.path().to_string();
        let message = readable(&key, e.inner().message().trim(), None);
        match overrides.iter().rev().find(|o| o.covers(&key)) {
            Some(o) => Error::Invalid { file: o.source.clone(), key, message },
            None => located().err().unwrap_or(Error::Invalid { file: name.to_owned(), key, message }),
        }
    })
}

/// The tables of a scene file, which `[[…]]` (an array of tables) cannot stand for.
const TABLES: [&str; 5] = ["image", "camera", "material", "tessellation", "domain"];

/// The parser's message in the words of the scene format: "a whole number" and "a number"
/// for Rust's types, the name of a duplicate key (from the text at the error), a table
/// written as an array of tables, and how many elements an array has.
fn readable(key: &str, message: &str, at: Option<&str>) -> String {
    let table = key.strip_suffix("[0]").filter(|k| k.rsplit('.').next().is_some_and(|t| TABLES.contains(&t)));
    if let Some(t) = table {
        // sphere[2].material → sphere.material, as its header is written.
        let header: String =
            t.split('.').map(|part| part.split('[').next().unwrap_or(part)).collect::<Vec<_>>().join(".");
        return format!("`{header}` is a table, not an array of tables: write [{header}], not [[{header}]]");
    }
    if message.starts_with("duplicate key") {
        let name = at.and_then(|t| t.split(['=', ']', '\n']).next()).map(str::trim).filter(|k| !k.is_empty());
        if let Some(k) = name {
            return format!("duplicate key `{k}`: it is already set above in the same table");
        }
    }
    let mut m = message.to_owned();
    for (rust, words) in [("u32", "a whole number"), ("u64", "a whole number"), ("f64", "a number")] {
        m = m.replace(&format!("expected {rust}"), &format!("expected {words}"));
    }
    match m.strip_prefix("invalid length ") {
        Some(rest) => match rest.split_once(", expected ") {
            Some((n, what)) => format!("has {n} elements; expected {what}"),
            None => m,
        },
        None => m,
    }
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
    background: Option<Background>,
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
    eye: Option<Exact<3>>,
    target: Option<Exact<3>>,
    up: Option<Exact<3>>,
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
    center: Option<Exact<3>>,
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
    min: Exact<2>,
    max: Exact<2>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BumpFile {
    center: Option<Exact<2>>,
    height: f64,
    width: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WaveFile {
    amplitude: f64,
    wavelength: f64,
    direction: Option<Exact<2>>,
    phase_deg: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LightFile {
    #[serde(rename = "type")]
    kind: LightName,
    intensity: Option<Colour>,
    position: Option<Exact<3>>,
    direction: Option<Exact<3>>,
    attenuation: Option<Exact<3>>,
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

/// An array of exactly N numbers (`center = [0.5, 0, 0, 999]` is refused, not cut to 3).
#[derive(Clone, Copy)]
struct Exact<const N: usize>([f64; N]);

impl<'de, const N: usize> Deserialize<'de> for Exact<N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        d.deserialize_seq(ExactVisitor::<N>)
    }
}

struct ExactVisitor<const N: usize>;

impl<'de, const N: usize> Visitor<'de> for ExactVisitor<N> {
    type Value = Exact<N>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "an array of exactly {N} numbers")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> std::result::Result<Exact<N>, A::Error> {
        exact_numbers(seq, &self).map(Exact)
    }
}

/// Exactly N numbers from `seq`, else an error that says how many there were.
fn exact_numbers<'de, const N: usize, A: SeqAccess<'de>>(
    mut seq: A,
    expected: &dyn de::Expected,
) -> std::result::Result<[f64; N], A::Error> {
    let mut v = [0.0; N];
    for (i, slot) in v.iter_mut().enumerate() {
        *slot = seq.next_element()?.ok_or_else(|| de::Error::invalid_length(i, expected))?;
    }
    let mut extra = 0;
    while seq.next_element::<de::IgnoredAny>()?.is_some() {
        extra += 1;
    }
    if extra > 0 {
        return Err(de::Error::invalid_length(N + extra, expected));
    }
    Ok(v)
}

/// The background: a colour, or `"none"` for a transparent one.
enum Background {
    Colour(Colour),
    None,
}

impl<'de> Deserialize<'de> for Background {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        d.deserialize_any(BackgroundVisitor)
    }
}

struct BackgroundVisitor;

impl<'de> Visitor<'de> for BackgroundVisitor {
    type Value = Background;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a colour (one number or [r, g, b]) or \"none\" (transparent)")
    }

    fn visit_str<E: de::Error>(self, v: &str) -> std::result::Result<Background, E> {
        if v == "none" {
            Ok(Background::None)
        } else {
            Err(de::Error::invalid_value(de::Unexpected::Str(v), &self))
        }
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> std::result::Result<Background, E> {
        ColourVisitor.visit_f64(v).map(Background::Colour)
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> std::result::Result<Background, E> {
        ColourVisitor.visit_i64(v).map(Background::Colour)
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> std::result::Result<Background, E> {
        ColourVisitor.visit_u64(v).map(Background::Colour)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> std::result::Result<Background, A::Error> {
        ColourVisitor.visit_seq(seq).map(Background::Colour)
    }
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

    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> std::result::Result<Colour, A::Error> {
        exact_numbers(seq, &self).map(Colour)
    }
}

// ---------------------------------------------------------------------------------------
// From the mirror to domain types. What is the file's own (defaults, keys a kind does not
// use, required keys, degrees, directions normalised, heightmaps read) is done here; every
// rule about the values is one of `super::rules`, applied to each part as it is built.

struct Validator<'a> {
    file: &'a str,
    /// Errors at these keys name the override, not the file.
    overrides: &'a [Override],
    options: &'a LoadOptions,
    /// Heightmap pixels read so far: all of a scene's heightmaps share one budget.
    heightmap_pixels: Cell<u64>,
    /// The heightmaps read so far.
    inputs: RefCell<Vec<PathBuf>>,
    /// Each heightmap file decoded so far, by its canonical path.
    decoded: RefCell<Vec<(PathBuf, super::heightmap::Decoded)>>,
}

type Key<'k> = &'k str;

impl Validator<'_> {
    /// The file, or the last override that set `key` or a key above it.
    fn source(&self, key: Key) -> &str {
        self.overrides.iter().rev().find(|o| o.covers(key)).map_or(self.file, |o| o.source.as_str())
    }

    fn invalid(&self, key: Key, message: impl Into<String>) -> Error {
        Error::Invalid { file: self.source(key).into(), key: key.into(), message: message.into() }
    }

    /// A broken rule as an error of this file (or of the override that set the key).
    fn rule(&self, r: rules::Rule) -> Result<()> {
        r.map_err(|v| {
            let source = self.source(&v.key).to_owned();
            v.in_source(&source)
        })
    }

    fn scene(&self, mut f: SceneFile) -> Result<Scene> {
        let background = f.background.take();
        let objects = f.sphere.len() + f.heightfield.len();
        let tessellations = f.sphere.iter().filter_map(|s| s.tessellation.as_ref());
        let polygons = tessellations.map(|t| u64::from(t.segments) * u64::from(t.rings)).sum();
        self.rule(rules::counts(f.light.len(), objects, polygons))?;
        let mut scene = Scene {
            model: match f.model.unwrap_or(ModelName::BlinnPhong) {
                ModelName::Phong => SpecularModel::Phong,
                ModelName::BlinnPhong => SpecularModel::BlinnPhong,
            },
            ambient: self.colour("ambient", f.ambient, Rgb::ZERO)?,
            background: match &background {
                Some(Background::Colour(Colour(c))) => {
                    self.colour("background", Some(Colour(*c)), Rgb::ZERO)?
                }
                _ => Rgb::ZERO,
            },
            image: self.image(f.image)?,
            camera: match f.camera {
                Some(c) => self.camera(c)?,
                None => default_camera(),
            },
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
        scene.image.transparent = matches!(background, Some(Background::None));
        self.rule(rules::coverage(&scene))?;
        Ok(scene)
    }

    fn image(&self, f: Option<ImageFile>) -> Result<ImageSettings> {
        let d = ImageSettings::default();
        let Some(f) = f else { return Ok(d) };
        let image = ImageSettings {
            width: f.width.unwrap_or(d.width),
            height: f.height.unwrap_or(d.height),
            samples: f.samples.unwrap_or(d.samples),
            encoding: match f.encoding.unwrap_or(EncodingName::Srgb) {
                EncodingName::Srgb => Encoding::Srgb,
                EncodingName::Linear => Encoding::Linear,
            },
            antialias: match f.antialias.unwrap_or(AntialiasName::Supersample) {
                AntialiasName::Supersample => Antialias::Supersample,
                AntialiasName::Coverage => Antialias::Coverage,
            },
            transparent: false,
        };
        self.rule(rules::image(&image))?;
        Ok(image)
    }

    fn camera(&self, f: CameraFile) -> Result<Camera> {
        let projection = match f.projection.unwrap_or(ProjectionName::Orthographic) {
            ProjectionName::Orthographic => {
                let user = "an orthographic camera (it uses view_height)";
                self.unused("camera.fov_deg", f.fov_deg.is_some(), user)?;
                Projection::Orthographic { view_height: f.view_height.unwrap_or(2.5) }
            }
            ProjectionName::Perspective => {
                let user = "a perspective camera (it uses fov_deg)";
                self.unused("camera.view_height", f.view_height.is_some(), user)?;
                Projection::Perspective { fov_y: self.degrees("camera.fov_deg", f.fov_deg.unwrap_or(30.0))? }
            }
        };
        let eye = self.point("camera.eye", f.eye.map_or([0.0, 0.0, 10.0], |v| v.0))?;
        let target = self.point("camera.target", f.target.map_or([0.0; 3], |v| v.0))?;
        let up = self.direction("camera.up", f.up.map_or([0.0, 1.0, 0.0], |v| v.0))?;
        if (target - eye).length() == 0.0 {
            return Err(self.invalid("camera.target", "equals camera.eye: the camera looks nowhere"));
        }
        let camera = Camera::look_at(eye, target, up, projection).ok_or_else(|| {
            self.invalid("camera.up", "is parallel to the viewing direction (target − eye)")
        })?;
        self.rule(rules::camera(&camera))?;
        Ok(camera)
    }

    fn sphere(&self, key: Key, f: SphereFile) -> Result<Object> {
        let center = self.point(&format!("{key}.center"), f.center.map_or([0.0; 3], |v| v.0))?;
        let sphere = Sphere { center, radius: f.radius.unwrap_or(1.0) };
        self.rule(rules::sphere(key, &sphere))?;
        let material = self.material(&format!("{key}.material"), f.material)?;
        let (surface, shading) = match f.tessellation {
            None => {
                if f.shading.is_some() {
                    return Err(self.invalid(&format!("{key}.shading"), "needs a tessellation: an analytic sphere is always shaded per pixel with its exact normal"));
                }
                (Surface::Sphere(sphere), Shading::Phong)
            }
            Some(t) => {
                self.rule(rules::tessellation(key, t.segments.into(), t.rings.into()))?;
                let shading = match f.shading.unwrap_or(ShadingName::Phong) {
                    ShadingName::Flat => Shading::Flat,
                    ShadingName::Gouraud => Shading::Gouraud,
                    ShadingName::Phong => Shading::Phong,
                };
                (Surface::Polygonal(PolySphere::new(sphere, t.segments as usize, t.rings as usize)), shading)
            }
        };
        Ok(Object { surface, material, shading })
    }

    fn material(&self, key: Key, f: Option<MaterialFile>) -> Result<Material> {
        let f = f.unwrap_or_default();
        let d = Material::default();
        let material = Material {
            k_e: self.colour(&format!("{key}.ke"), f.ke, d.k_e)?,
            k_a: self.colour(&format!("{key}.ka"), f.ka, d.k_a)?,
            k_d: self.colour(&format!("{key}.kd"), f.kd, d.k_d)?,
            k_s: self.colour(&format!("{key}.ks"), f.ks, d.k_s)?,
            alpha: f.shininess.unwrap_or(d.alpha),
        };
        self.rule(rules::material(key, &material))?;
        Ok(material)
    }

    fn heightfield(&self, key: Key, f: HeightfieldFile) -> Result<Object> {
        let sub = |name: &str| format!("{key}.{name}");
        let (min, max) = match &f.domain {
            Some(d) => (DVec2::from_array(d.min.0), DVec2::from_array(d.max.0)),
            None => (DVec2::splat(-2.0), DVec2::splat(2.0)),
        };
        let base = f.base.unwrap_or(0.0);
        let uses = |name: &str, present: bool, used_by: KindName| {
            self.unused(&sub(name), present && f.kind != used_by, &format!("kind = \"{}\"", kind_str(f.kind)))
        };
        uses("bumps", f.bumps.is_some(), KindName::Bumps)?;
        uses("waves", f.waves.is_some(), KindName::Waves)?;
        uses("image", f.image.is_some(), KindName::Image)?;
        uses("height_scale", f.height_scale.is_some(), KindName::Image)?;
        // The domain and base first: a heightmap is read only for a heightfield that can be.
        self.rule(rules::heightfield(key, &HeightKind::Plane, base, min, max))?;
        let kind = match f.kind {
            KindName::Plane => HeightKind::Plane,
            KindName::Bumps => HeightKind::Bumps(self.bumps(&sub("bumps"), f.bumps)?),
            KindName::Waves => HeightKind::Waves(self.waves(&sub("waves"), f.waves)?),
            KindName::Image => {
                let path = f.image.ok_or_else(|| {
                    self.invalid(&sub("image"), "kind = \"image\" needs image = \"path.png\"")
                })?;
                let scale = f.height_scale.unwrap_or(1.0);
                self.rule(rules::number(&sub("height_scale"), scale))?;
                HeightKind::Image(self.heightmap(&sub("image"), &path, scale)?)
            }
        };
        self.rule(rules::heightfield(key, &kind, base, min, max))?;
        let material = self.material(&sub("material"), f.material)?;
        Ok(Object {
            surface: Surface::Heightfield(Heightfield::new(kind, base, min, max)),
            material,
            shading: Shading::Phong,
        })
    }

    fn bumps(&self, key: Key, f: Option<Vec<BumpFile>>) -> Result<Vec<Bump>> {
        let list = self.terms_list(key, f, "bumps = [{ center = [0, 0], height = 0.5, width = 0.3 }]")?;
        let bump = |b: BumpFile| Bump {
            center: DVec2::from_array(b.center.map_or([0.0; 2], |c| c.0)),
            height: b.height,
            width: b.width,
        };
        Ok(list.into_iter().map(bump).collect())
    }

    fn waves(&self, key: Key, f: Option<Vec<WaveFile>>) -> Result<Vec<Wave>> {
        let list = self.terms_list(key, f, "waves = [{ amplitude = 0.1, wavelength = 1 }]")?;
        list.into_iter()
            .enumerate()
            .map(|(i, w)| {
                let k = format!("{key}[{i}]");
                let direction = DVec2::from_array(w.direction.map_or([1.0, 0.0], |d| d.0));
                let phase = w.phase_deg.unwrap_or(0.0);
                self.rule(rules::number(&format!("{k}.phase_deg"), phase))?;
                Ok(Wave {
                    amplitude: w.amplitude,
                    wavelength: w.wavelength,
                    direction: self.rule_value(rules::normalised2(&format!("{k}.direction"), direction))?,
                    phase: phase.to_radians(),
                })
            })
            .collect()
    }

    fn terms_list<T>(&self, key: Key, f: Option<Vec<T>>, example: &str) -> Result<Vec<T>> {
        let list = f.ok_or_else(|| self.invalid(key, format!("is missing; e.g. {example}")))?;
        self.rule(rules::terms(key, list.len()))?;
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
        // Every failure names the scene file and the key, then the heightmap and the reason.
        let bad = |message: String| self.invalid(key, format!("{}: {message}", full.display()));
        let io = |e: std::io::Error| bad(e.to_string());
        let meta = std::fs::metadata(&full).map_err(io)?;
        if !meta.is_file() {
            return Err(bad("is not a regular file".into()));
        }
        let (w, h) = super::heightmap::size(&full).map_err(bad)?;
        self.rule(rules::heightmap_size(key, w.into(), h.into()))?;
        let total = self.heightmap_pixels.get() + u64::from(w) * u64::from(h);
        self.rule(rules::heightmap_total(key, total))?;
        self.heightmap_pixels.set(total);
        // Each file is decoded once, however many heightfields use it.
        let canonical = full.canonicalize().map_err(io)?;
        let cached = self.decoded.borrow().iter().find(|(p, _)| *p == canonical).map(|(_, d)| d.clone());
        let map = match cached {
            Some(d) => d,
            None => {
                let d = super::heightmap::decode(&full, w, h).map_err(bad)?;
                self.decoded.borrow_mut().push((canonical, d.clone()));
                self.inputs.borrow_mut().push(full.clone());
                d
            }
        };
        Ok(HeightMap { width: map.width, height: map.height, samples: map.samples, scale })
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
        let need = |name: &str, v: Option<Exact<3>>| {
            v.map(|v| v.0).ok_or_else(|| self.invalid(&sub(name), format!("is required for {kind}")))
        };
        let attenuation = || {
            let [a0, a1, a2] = f.attenuation.map_or([1.0, 0.0, 0.0], |v| v.0);
            Attenuation { a0, a1, a2 }
        };
        let emitter = match f.kind {
            LightName::Directional => Emitter::Directional {
                direction: self.direction(&sub("direction"), need("direction", f.direction)?)?,
            },
            LightName::Point => Emitter::Point {
                position: self.point(&sub("position"), need("position", f.position)?)?,
                attenuation: attenuation(),
            },
            LightName::Spot => {
                let axis = self.direction(&sub("direction"), need("direction", f.direction)?)?;
                let focus = f.focus.unwrap_or(1.0);
                let outer = self.degrees(&sub("outer_angle_deg"), f.outer_angle_deg.unwrap_or(45.0))?;
                let cone = SpotCone::new(axis, focus, outer).expect("the axis was normalised");
                Emitter::Spot {
                    position: self.point(&sub("position"), need("position", f.position)?)?,
                    attenuation: attenuation(),
                    cone,
                }
            }
        };
        let light = Light { intensity, emitter };
        self.rule(rules::light(key, &light))?;
        Ok(light)
    }

    fn unused(&self, key: Key, present: bool, user: &str) -> Result<()> {
        if present {
            return Err(self.invalid(key, format!("is not used by {user}; remove it")));
        }
        Ok(())
    }

    fn rule_value<T>(&self, r: std::result::Result<T, rules::Violation>) -> Result<T> {
        r.map_err(|v| {
            let source = self.source(&v.key).to_owned();
            v.in_source(&source)
        })
    }

    /// An angle given in degrees (a number), in radians.
    fn degrees(&self, key: Key, v: f64) -> Result<f64> {
        self.rule(rules::number(key, v))?;
        Ok(v.to_radians())
    }

    fn point(&self, key: Key, v: [f64; 3]) -> Result<DVec3> {
        self.rule(rules::vector(key, &v))?;
        Ok(DVec3::from_array(v))
    }

    fn direction(&self, key: Key, v: [f64; 3]) -> Result<DVec3> {
        self.rule_value(rules::normalised(key, DVec3::from_array(v)))
    }

    fn colour(&self, key: Key, v: Option<Colour>, default: Rgb) -> Result<Rgb> {
        let Some(Colour(c)) = v else {
            return Ok(default);
        };
        let c = Rgb::from_array(c);
        self.rule(rules::colour(key, c))?;
        Ok(c)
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

#[cfg(test)]
mod tests;
