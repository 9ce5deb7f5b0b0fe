//! The rules a scene must satisfy, each stated once.
//!
//! [`Scene::validate`] applies them to a scene however it was made — a scene file, a
//! figure, library code — so a scene built in code gets the same errors as a file, and the
//! renderer can rely on them (the f32 fast path needs nothing more than these ranges). The
//! scene-file layer applies the same functions to the file's values while it builds the
//! domain types, before the constructors that allocate (tessellations) or derive caches
//! (heightfields), and adds the file name to the [`Violation`].
//!
//! Keys are spelled as in a scene file (`light[2].direction`, `sphere[0].material.ks`):
//! objects are numbered per kind, spheres (analytic or polygonal) and heightfields apart.

use super::{Antialias, ImageSettings, Object, Scene, Shading};
use crate::camera::{Camera, Projection};
use crate::error::Error;
use crate::lighting::{Attenuation, Emitter, Light, Material, Rgb, SpotCone};
use crate::limits;
use crate::surface::{HeightKind, Heightfield, Normals, PolySphere, Sphere, Surface};
use glam::{DVec2, DVec3};

/// A broken rule: the key path, as a scene file spells it, and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Violation {
    /// The key path, e.g. `light[2].direction`.
    pub key: String,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl Violation {
    /// A violation of the rule at `key`.
    #[must_use]
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Violation {
        Violation { key: key.into(), message: message.into() }
    }

    /// The library error for this violation in the scene called `source` (a file name, or
    /// `scene` for one built in code).
    #[must_use]
    pub fn in_source(self, source: &str) -> Error {
        Error::Invalid { file: source.to_owned(), key: self.key, message: self.message }
    }
}

/// The outcome of one rule.
pub type Rule = Result<(), Violation>;

impl Scene {
    /// Checks every rule of a scene: numbers within the f32-safe range of [`limits`],
    /// lengths positive, directions of unit length, colours ≥ 0, attenuation positive at
    /// every distance, angles inside their ranges, counts and budgets within the limits,
    /// and coverage antialiasing only where it exists.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming `scene` as the source, the key path as a scene file spells
    /// it and the rule broken.
    pub fn validate(&self) -> crate::Result<()> {
        self.check().map_err(|v| v.in_source("scene"))
    }

    /// [`Scene::validate`] as a [`Violation`], for callers that name the source themselves.
    ///
    /// # Errors
    /// The first rule the scene breaks.
    pub fn check(&self) -> Rule {
        counts(self.lights.len(), self.objects.len(), polygons(&self.objects))?;
        image(&self.image)?;
        camera(&self.camera)?;
        colour("ambient", self.ambient)?;
        colour("background", self.background)?;
        let (mut spheres, mut heightfields) = (0, 0);
        for o in &self.objects {
            let counter =
                if matches!(o.surface, Surface::Heightfield(_)) { &mut heightfields } else { &mut spheres };
            object(&object_key(&o.surface, *counter), o)?;
            *counter += 1;
        }
        for (i, l) in self.lights.iter().enumerate() {
            light(&format!("light[{i}]"), l)?;
        }
        heightmap_total("heightfield", heightmap_pixels(&self.objects))?;
        coverage(self)?;
        work(self)
    }
}

/// `sphere[i]` or `heightfield[i]`.
fn object_key(surface: &Surface, index: usize) -> String {
    match surface {
        Surface::Heightfield(_) => format!("heightfield[{index}]"),
        Surface::Sphere(_) | Surface::Polygonal(_) => format!("sphere[{index}]"),
    }
}

fn polygons(objects: &[Object]) -> u64 {
    let poly = |o: &Object| match &o.surface {
        Surface::Polygonal(p) => Some((p.segments as u64) * (p.rings as u64)),
        _ => None,
    };
    objects.iter().filter_map(poly).sum()
}

fn heightmap_pixels(objects: &[Object]) -> u64 {
    let pixels = |o: &Object| match &o.surface {
        Surface::Heightfield(h) => match h.kind() {
            HeightKind::Image(map) => Some(map.width as u64 * map.height as u64),
            _ => None,
        },
        _ => None,
    };
    objects.iter().filter_map(pixels).sum()
}

fn object(key: &str, o: &Object) -> Rule {
    match &o.surface {
        Surface::Sphere(s) => {
            sphere(key, s)?;
            if o.shading != Shading::Phong {
                return Err(Violation::new(
                    format!("{key}.shading"),
                    "needs a tessellation: an analytic sphere is always shaded per pixel with its exact normal",
                ));
            }
        }
        Surface::Polygonal(p) => polysphere(key, p)?,
        Surface::Heightfield(h) => heightfield_surface(key, h)?,
    }
    material(&format!("{key}.material"), &o.material)
}

/// A number for a message: in full between 10⁻⁴ and 10⁶ and in exponent form outside, so
/// that 1e308 does not print as 309 digits.
#[must_use]
pub fn show(v: f64) -> String {
    // At 15 significant digits, so that an angle turned to radians and back prints as given.
    let v: f64 = format!("{v:.14e}").parse().unwrap_or(v);
    if v == 0.0 || !v.is_finite() || (1e-4..1e6).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// A finite number within ±[`limits::MAX_MAGNITUDE`], where the f32 shader is exact enough.
///
/// # Errors
/// A [`Violation`] at `key` otherwise.
pub fn number(key: &str, v: f64) -> Rule {
    if !v.is_finite() {
        return Err(Violation::new(key, format!("{v} is not a finite number")));
    }
    if v.abs() > limits::MAX_MAGNITUDE {
        return Err(Violation::new(
            key,
            format!(
                "{} is beyond ±{:e}; scale the scene (the fast shader works in f32)",
                show(v),
                limits::MAX_MAGNITUDE
            ),
        ));
    }
    Ok(())
}

/// A length (radius, view height, width, wavelength, a0): a number of at least
/// [`limits::MIN_POSITIVE`].
///
/// # Errors
/// A [`Violation`] at `key` otherwise.
pub fn length(key: &str, v: f64) -> Rule {
    number(key, v)?;
    if v < limits::MIN_POSITIVE {
        return Err(Violation::new(
            key,
            format!("{} must be > 0 (at least {:e})", show(v), limits::MIN_POSITIVE),
        ));
    }
    Ok(())
}

/// An exponent (shininess, focus): a number ≥ 0.
///
/// # Errors
/// A [`Violation`] at `key` otherwise.
pub fn exponent(key: &str, v: f64) -> Rule {
    number(key, v)?;
    if v < 0.0 {
        return Err(Violation::new(key, format!("{} is negative", show(v))));
    }
    Ok(())
}

/// Every component a [`number`]; a bad one is named `key[i]`.
///
/// # Errors
/// A [`Violation`] at the first bad component.
pub fn vector(key: &str, v: &[f64]) -> Rule {
    v.iter().enumerate().try_for_each(|(i, c)| number(&format!("{key}[{i}]"), *c))
}

/// A colour or intensity: linear RGB, each channel a number ≥ 0.
///
/// # Errors
/// A [`Violation`] at `key` (or `key[i]` for a channel that is not a number).
pub fn colour(key: &str, c: Rgb) -> Rule {
    vector(key, &c.to_array())?;
    if let Some(x) = c.to_array().into_iter().find(|x| *x < 0.0) {
        return Err(Violation::new(key, format!("{} is negative; colours and intensities are ≥ 0", show(x))));
    }
    Ok(())
}

/// How far from 1 the length of a direction may be.
const UNIT_TOLERANCE: f64 = 1e-9;

/// A direction: a vector of unit length (within 10⁻⁹).
///
/// # Errors
/// A [`Violation`] at `key` otherwise.
pub fn unit(key: &str, v: &[f64]) -> Rule {
    vector(key, v)?;
    let len = v.iter().map(|c| c * c).sum::<f64>().sqrt();
    if (len - 1.0).abs() > UNIT_TOLERANCE {
        return Err(Violation::new(
            key,
            format!("has length {}; a direction must be a unit vector (normalise it)", show(len)),
        ));
    }
    Ok(())
}

/// The unit vector along `v`, the scene file's reading of a direction.
///
/// # Errors
/// A [`Violation`] at `key` when a component is not a number or `v` has zero length.
pub fn normalised(key: &str, v: DVec3) -> Result<DVec3, Violation> {
    vector(key, &v.to_array())?;
    v.try_normalize().ok_or_else(|| Violation::new(key, "has zero length (or is too long to normalise)"))
}

/// [`normalised`] in the plane.
///
/// # Errors
/// As [`normalised`].
pub fn normalised2(key: &str, v: DVec2) -> Result<DVec2, Violation> {
    vector(key, &v.to_array())?;
    v.try_normalize().ok_or_else(|| Violation::new(key, "has zero length"))
}

/// An angle θ in radians strictly inside (0, π), shown in degrees as a file gives it.
///
/// # Errors
/// A [`Violation`] at `key` otherwise.
pub fn open_angle(key: &str, theta: f64) -> Rule {
    let degrees = theta.to_degrees();
    number(key, degrees)?;
    if !(theta > 0.0 && theta < std::f64::consts::PI) {
        return Err(Violation::new(key, format!("{} is not in (0, 180)", show(degrees))));
    }
    Ok(())
}

/// A whole number in `lo..=hi`.
///
/// # Errors
/// A [`Violation`] at `key` otherwise.
pub fn count(key: &str, v: u64, lo: u64, hi: u64) -> Rule {
    if v < lo || v > hi {
        return Err(Violation::new(key, format!("{v} is not in {lo}..={hi}")));
    }
    Ok(())
}

/// Lights, objects and the polygons of all tessellations together within their limits.
///
/// # Errors
/// A [`Violation`] at `light` or `sphere` naming the limit.
pub fn counts(lights: usize, objects: usize, polygons: u64) -> Rule {
    if lights > limits::MAX_LIGHTS {
        return Err(Violation::new(
            "light",
            format!("{lights} lights is over the limit of {}", limits::MAX_LIGHTS),
        ));
    }
    if objects > limits::MAX_OBJECTS {
        return Err(Violation::new(
            "sphere + heightfield",
            format!("{objects} spheres and heightfields in all is over the limit of {}", limits::MAX_OBJECTS),
        ));
    }
    if polygons > limits::MAX_POLYGONS {
        return Err(Violation::new(
            "sphere",
            format!(
                "the tessellations have {polygons} polygons in all, over the limit of {}",
                limits::MAX_POLYGONS
            ),
        ));
    }
    Ok(())
}

/// Image sides, samples and the pixel and sample budgets of [`limits`].
///
/// # Errors
/// A [`Violation`] at `image.width`, `image.height`, `image.samples` or `image`.
pub fn image(s: &ImageSettings) -> Rule {
    let side = u64::from(limits::MAX_SIDE);
    count("image.width", s.width.into(), 1, side)?;
    count("image.height", s.height.into(), 1, side)?;
    count("image.samples", s.samples.into(), 1, limits::MAX_SAMPLES.into())?;
    limits::check_budget(s.width.into(), s.height.into(), s.samples.into())
        .map_err(|reason| Violation::new("image", reason))
}

/// The work a render of the scene is known to need before it starts within
/// [`limits::MAX_WORK`] ([`limits::check_work`]).
///
/// # Errors
/// A [`Violation`] at `image` naming the product that is too big.
pub fn work(scene: &Scene) -> Rule {
    let s = &scene.image;
    let samples = u64::from(s.width) * u64::from(s.height) * u64::from(s.samples) * u64::from(s.samples);
    let cost = |o: &Object| match &o.surface {
        Surface::Sphere(_) => 1,
        Surface::Polygonal(_) => limits::POLYGON_WALK_COST,
        // A march's evaluations are counted as it runs (limits::MAX_MARCH_WORK).
        Surface::Heightfield(_) => 1,
    };
    let objects: u64 = scene.objects.iter().map(cost).sum();
    limits::check_work(samples, objects, scene.lights.len() as u64).map_err(|m| Violation::new("image", m))
}

/// Coverage antialiasing exists for analytic spheres seen orthographically at one sample
/// per pixel, and nowhere else.
///
/// # Errors
/// A [`Violation`] at `image.samples` or `image.antialias`.
pub fn coverage(scene: &Scene) -> Rule {
    if scene.image.antialias != Antialias::Coverage {
        return Ok(());
    }
    if scene.image.samples > 1 {
        return Err(Violation::new(
            "image.samples",
            "antialias = \"coverage\" takes one sample per pixel inside silhouettes; remove samples",
        ));
    }
    let analytic = scene.objects.iter().all(|o| matches!(o.surface, Surface::Sphere(_)));
    let orthographic = matches!(scene.camera.projection, Projection::Orthographic { .. });
    if !analytic || !orthographic {
        return Err(Violation::new(
            "image.antialias",
            "\"coverage\" needs an orthographic camera and only analytic spheres (no tessellation, no heightfields)",
        ));
    }
    Ok(())
}

/// The eye within range, an orthonormal right-handed frame, and the projection's size:
/// a positive view height or a field of view inside (0°, 180°).
///
/// # Errors
/// A [`Violation`] at a `camera.…` key.
pub fn camera(c: &Camera) -> Rule {
    vector("camera.eye", &c.eye.to_array())?;
    for (key, v) in [("camera.forward", c.forward), ("camera.right", c.right), ("camera.up", c.up)] {
        unit(key, &v.to_array())?;
    }
    if c.right.cross(c.up).distance(-c.forward) > UNIT_TOLERANCE {
        return Err(Violation::new(
            "camera.up",
            "right, up and forward must form an orthonormal right-handed frame (build the camera with Camera::look_at)",
        ));
    }
    match c.projection {
        Projection::Orthographic { view_height } => length("camera.view_height", view_height),
        Projection::Perspective { fov_y } => open_angle("camera.fov_deg", fov_y),
    }
}

/// k_e, k_a, k_d, k_s colours and α an exponent.
///
/// # Errors
/// A [`Violation`] at `key.ke` … `key.shininess`.
pub fn material(key: &str, m: &Material) -> Rule {
    exponent(&format!("{key}.shininess"), m.alpha)?;
    colour(&format!("{key}.ke"), m.k_e)?;
    colour(&format!("{key}.ka"), m.k_a)?;
    colour(&format!("{key}.kd"), m.k_d)?;
    colour(&format!("{key}.ks"), m.k_s)
}

/// a0, a1, a2 numbers, a0 a length, and a0 + a1·d + a2·d² positive at every d ≥ 0 (with
/// the margin of [`Attenuation::is_positive_for_all_distances`]).
///
/// # Errors
/// A [`Violation`] at `key` (or `key[i]`).
pub fn attenuation(key: &str, a: &Attenuation) -> Rule {
    let Attenuation { a0, a1, a2 } = *a;
    vector(key, &[a0, a1, a2])?;
    if a0 < limits::MIN_POSITIVE {
        return Err(Violation::new(
            key,
            format!(
                "a0 = {} must be > 0 (at least {:e}): f_att = 1/a0 at d = 0",
                show(a0),
                limits::MIN_POSITIVE
            ),
        ));
    }
    if !a.is_positive_for_all_distances() {
        return Err(Violation::new(
            key,
            format!(
                "[{}, {}, {}]: a0 + a1·d + a2·d² must be finite and > 0 for every distance d ≥ 0 (e.g. a0 > 0 and a1, a2 ≥ 0)",
                show(a0),
                show(a1),
                show(a2)
            ),
        ));
    }
    Ok(())
}

/// A spot's cone: focus an exponent, θ_outer inside (0°, 180°), a unit axis.
///
/// # Errors
/// A [`Violation`] at `key.focus`, `key.outer_angle_deg` or `key.direction`.
pub fn cone(key: &str, c: &SpotCone) -> Rule {
    unit(&format!("{key}.direction"), &c.axis().to_array())?;
    exponent(&format!("{key}.focus"), c.focus())?;
    open_angle(&format!("{key}.outer_angle_deg"), c.outer_angle())
}

/// A light: its intensity a colour; a directional light's direction of unit length; a
/// point or spot light's position within range and its attenuation valid; a spot's cone.
///
/// # Errors
/// A [`Violation`] at a `key.…` key.
pub fn light(key: &str, l: &Light) -> Rule {
    colour(&format!("{key}.intensity"), l.intensity)?;
    match &l.emitter {
        Emitter::Directional { direction } => unit(&format!("{key}.direction"), &direction.to_array()),
        Emitter::Point { position, attenuation: a } => {
            vector(&format!("{key}.position"), &position.to_array())?;
            attenuation(&format!("{key}.attenuation"), a)
        }
        Emitter::Spot { position, attenuation: a, cone: c } => {
            vector(&format!("{key}.position"), &position.to_array())?;
            attenuation(&format!("{key}.attenuation"), a)?;
            cone(key, c)
        }
    }
}

/// A sphere's centre within range and its radius a length.
///
/// # Errors
/// A [`Violation`] at `key.center` or `key.radius`.
pub fn sphere(key: &str, s: &Sphere) -> Rule {
    vector(&format!("{key}.center"), &s.center.to_array())?;
    length(&format!("{key}.radius"), s.radius)
}

/// Segments in 3..=[`limits::MAX_SEGMENTS`] and rings in 2..=[`limits::MAX_RINGS`].
///
/// # Errors
/// A [`Violation`] at `key.tessellation.segments` or `.rings`.
pub fn tessellation(key: &str, segments: u64, rings: u64) -> Rule {
    count(&format!("{key}.tessellation.segments"), segments, 3, limits::MAX_SEGMENTS.into())?;
    count(&format!("{key}.tessellation.rings"), rings, 2, limits::MAX_RINGS.into())
}

fn polysphere(key: &str, p: &PolySphere) -> Rule {
    sphere(key, &p.sphere)?;
    tessellation(key, p.segments as u64, p.rings as u64)
}

fn heightfield_surface(key: &str, h: &Heightfield) -> Rule {
    heightfield(key, h.kind(), h.base(), h.min(), h.max())?;
    match h.normals() {
        Normals::Analytic => Ok(()),
        Normals::FiniteDifference { step } => length(&format!("{key}.normals.step"), step),
    }
}

/// A heightfield's parts: the domain's corners within range with min below max on both
/// axes, the base a number, and its kind's terms valid.
///
/// # Errors
/// A [`Violation`] at a `key.…` key.
pub fn heightfield(key: &str, kind: &HeightKind, base: f64, min: DVec2, max: DVec2) -> Rule {
    let sub = |name: &str| format!("{key}.{name}");
    vector(&sub("domain.min"), &min.to_array())?;
    vector(&sub("domain.max"), &max.to_array())?;
    if !(min.x < max.x && min.y < max.y) {
        return Err(Violation::new(sub("domain"), "min must be below max on both axes"));
    }
    number(&sub("base"), base)?;
    match kind {
        HeightKind::Plane => Ok(()),
        HeightKind::Bumps(bumps) => {
            terms(&sub("bumps"), bumps.len())?;
            bumps.iter().enumerate().try_for_each(|(i, b)| {
                let k = format!("{key}.bumps[{i}]");
                vector(&format!("{k}.center"), &b.center.to_array())?;
                number(&format!("{k}.height"), b.height)?;
                length(&format!("{k}.width"), b.width)
            })
        }
        HeightKind::Waves(waves) => {
            terms(&sub("waves"), waves.len())?;
            waves.iter().enumerate().try_for_each(|(i, w)| {
                let k = format!("{key}.waves[{i}]");
                number(&format!("{k}.amplitude"), w.amplitude)?;
                length(&format!("{k}.wavelength"), w.wavelength)?;
                unit(&format!("{k}.direction"), &w.direction.to_array())?;
                number(&format!("{k}.phase_deg"), w.phase.to_degrees())
            })
        }
        HeightKind::Image(map) => {
            number(&sub("height_scale"), map.scale)?;
            heightmap_size(&sub("image"), map.width as u64, map.height as u64)?;
            if map.samples.len() as u64 != map.width as u64 * map.height as u64 {
                return Err(Violation::new(sub("image"), "the samples do not fill width × height"));
            }
            Ok(())
        }
    }
}

/// 1..=[`limits::MAX_TERMS`] bumps or waves.
///
/// # Errors
/// A [`Violation`] at `key`.
pub fn terms(key: &str, n: usize) -> Rule {
    if n == 0 || n > limits::MAX_TERMS {
        return Err(Violation::new(key, format!("has {n} entries, not 1..={}", limits::MAX_TERMS)));
    }
    Ok(())
}

/// A heightmap of at least 2 × 2 and at most [`limits::MAX_HEIGHTMAP_PIXELS`] pixels.
///
/// # Errors
/// A [`Violation`] at `key`.
pub fn heightmap_size(key: &str, w: u64, h: u64) -> Rule {
    if w.saturating_mul(h) > limits::MAX_HEIGHTMAP_PIXELS || w < 2 || h < 2 {
        return Err(Violation::new(
            key,
            format!(
                "heightmap is {w}×{h}; it must be at least 2×2 and at most {} pixels",
                limits::MAX_HEIGHTMAP_PIXELS
            ),
        ));
    }
    Ok(())
}

/// All of a scene's heightmaps together within [`limits::MAX_HEIGHTMAP_PIXELS`].
///
/// # Errors
/// A [`Violation`] at `key`.
pub fn heightmap_total(key: &str, total: u64) -> Rule {
    if total > limits::MAX_HEIGHTMAP_PIXELS {
        return Err(Violation::new(
            key,
            format!(
                "the scene's heightmaps have {total} pixels in all, over the limit of {}",
                limits::MAX_HEIGHTMAP_PIXELS
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests;
