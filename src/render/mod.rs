//! The renderer: per pixel, n × n regular supersamples at offsets (k + 0.5)/n, each traced
//! to the nearest hit and shaded, averaged in linear RGB, then clamped and encoded once.
//!
//! Rows are rendered in parallel with rayon; every pixel is a pure function of its
//! coordinates, so the bytes are the same whatever the thread count.
//!
//! Where lighting is evaluated on a polygonal sphere — per face (flat), per vertex
//! (Gouraud) or per pixel (Phong) — is decided here, in `Prepared::shade_hit`, and
//! nowhere else. Work the scene does not need is not done: per-face and per-vertex terms are
//! computed once before the pixel loop, and the lighting model skips terms whose
//! coefficients are zero.

use crate::camera::sample_uv;
use crate::color::{Encoding, encode_rgb};
use crate::error::Result;
use crate::lighting::{Lighting, Rgb, Term, Terms, shade};
use crate::limits::{self, work::Meter};
use crate::scene::{Antialias, Object, Scene, Shading};
use crate::surface::{Hit, PolySphere, Ray, Surface};
use rayon::prelude::*;
use tiny_skia::{IntSize, Pixmap};

/// What an output image shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Layer {
    /// The whole model, I.
    Total,
    /// One term alone.
    Term(Term),
}

impl Layer {
    /// What a file of the layer is called beside the total: `ambient`, `diffuse`, … (and
    /// `total` for the total).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Layer::Total => "total",
            Layer::Term(Term::Emission) => "emission",
            Layer::Term(Term::Ambient) => "ambient",
            Layer::Term(Term::Diffuse) => "diffuse",
            Layer::Term(Term::Specular) => "specular",
        }
    }

    /// True for [`Layer::Total`].
    #[must_use]
    pub fn is_total(self) -> bool {
        self == Layer::Total
    }

    fn of(self, terms: &Terms) -> Rgb {
        match self {
            Layer::Total => terms.total(),
            Layer::Term(t) => terms.get(t),
        }
    }
}

/// The layers `phongfig render --terms` writes: the total, then emission when a material
/// emits, ambient, diffuse and specular; only the total without `terms`.
#[must_use]
pub fn layer_plan(scene: &Scene, terms: bool) -> Vec<Layer> {
    let mut layers = vec![Layer::Total];
    if terms {
        if scene.objects.iter().any(|o| o.material.k_e != Rgb::ZERO) {
            layers.push(Layer::Term(Term::Emission));
        }
        layers.extend([Term::Ambient, Term::Diffuse, Term::Specular].map(Layer::Term));
    }
    layers
}

/// Linear RGB, row-major, before clamping: the renderer's exact output.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Pixel values.
    pub pixels: Vec<Rgb>,
}

/// Renders the scene's total colour: through the fast path ([`fast`]) when [`fast::supports`]
/// the scene, else through the f64 path of this module.
///
/// # Errors
/// [`crate::Error::Invalid`] for a scene that breaks a rule of [`Scene::validate`];
/// [`crate::Error::TooLarge`] for one over a work budget ([`crate::limits`]).
pub fn render(scene: &Scene) -> Result<Pixmap> {
    Ok(render_layers(scene, &[Layer::Total])?.remove(0))
}

/// Renders several layers (the total and terms alone). On the fast path each term is a
/// render of the scene with every material reduced to that term ([`Material::only`]);
/// otherwise all layers come from one pass of the f64 path, encoded row by row (4 bytes
/// per pixel and layer are all that is kept).
///
/// [`Material::only`]: crate::lighting::Material::only
///
/// # Errors
/// As [`render`].
pub fn render_layers(scene: &Scene, layers: &[Layer]) -> Result<Vec<Pixmap>> {
    scene.validate()?;
    let s = scene.image;
    if fast::supports(scene) {
        let fast = |layer| fast::render_rgba(&scene_for_layer(scene, layer), fast::FastOptions::default());
        return layers.iter().map(|&layer| Ok(pixmap(fast(layer)?, s.width, s.height))).collect();
    }
    render_layers_f64(scene, layers)
}

/// [`render_layers`], each layer handed to `f` as soon as it exists and dropped after it, so
/// that a caller encoding layer by layer keeps one image at a time: on the fast path each
/// layer is its own render (4 bytes a pixel at a time); the f64 path renders all layers in
/// one pass (4 bytes a pixel and layer).
///
/// # Errors
/// As [`render_layers`], and whatever `f` returns.
pub fn for_each_layer(
    scene: &Scene,
    layers: &[Layer],
    mut f: impl FnMut(Layer, Pixmap) -> Result<()>,
) -> Result<()> {
    if fast::supports(scene) {
        scene.validate()?;
        for &layer in layers {
            f(layer, render_layers(scene, &[layer])?.remove(0))?;
        }
        return Ok(());
    }
    for (&layer, image) in layers.iter().zip(render_layers_f64(scene, layers)?) {
        f(layer, image)?;
    }
    Ok(())
}

/// [`render_layers`] on the f64 path whatever the scene: the fast path's reference, and
/// what scenes outside [`fast::supports`] get.
///
/// # Errors
/// As [`render`].
pub fn render_layers_f64(scene: &Scene, layers: &[Layer]) -> Result<Vec<Pixmap>> {
    check_f64(scene)?;
    let s = scene.image;
    let prepared = Prepared::new(scene);
    let w = s.width as usize;
    let data = per_row(scene, layers.len(), 4, |j, out| {
        let (row, alpha) = prepared.row_with_alpha(j, layers);
        for (l, dst) in out.iter_mut().enumerate() {
            for (i, (px, c)) in dst.chunks_exact_mut(4).zip(&row[l * w..(l + 1) * w]).enumerate() {
                let rgba = if s.transparent {
                    premultiplied(encode_rgb(*c / alpha[i].max(f64::MIN_POSITIVE), s.encoding), alpha[i])
                } else {
                    let [r, g, b] = encode_rgb(*c, s.encoding);
                    [r, g, b, 255]
                };
                px.copy_from_slice(&rgba);
            }
        }
    })?;
    Ok(data.into_iter().map(|d| pixmap(d, s.width, s.height)).collect())
}

/// Straight 8-bit levels and a coverage in [0, 1] as the premultiplied RGBA of a pixmap.
pub(crate) fn premultiplied([r, g, b]: [u8; 3], alpha: f64) -> [u8; 4] {
    let a = (alpha.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
    let c = tiny_skia::ColorU8::from_rgba(r, g, b, a).premultiply();
    [c.red(), c.green(), c.blue(), c.alpha()]
}

/// What the f64 path takes: a valid scene, sampled regularly (coverage antialiasing exists
/// only on the fast path).
fn check_f64(scene: &Scene) -> Result<()> {
    scene.validate()?;
    if scene.image.antialias == Antialias::Coverage {
        return Err(crate::Error::Invalid {
            file: "scene".into(),
            key: "image.antialias".into(),
            message: "the f64 path (16-bit and float images) samples regularly; \"coverage\" is drawn \
                      only by the fast path (8-bit images): use \"supersample\""
                .into(),
        });
    }
    Ok(())
}

/// Fills `layers` buffers of `width × height × unit` elements, rows in parallel:
/// `fill(j, rows)` writes row j of layer l into `rows[l]`. Each layer is its own buffer from
/// the start, so a render keeps exactly its output (no second copy to split). The rows
/// charge a [`Meter`] of [`limits::MAX_MARCH_WORK`] units and stop once it is spent.
///
/// # Errors
/// [`crate::Error::TooLarge`] when the render used more than its work budget.
fn per_row<T: Copy + Default + Send + Sync>(
    scene: &Scene,
    layers: usize,
    unit: usize,
    fill: impl Fn(u32, &mut [&mut [T]]) + Sync,
) -> Result<Vec<Vec<T>>> {
    let (w, h) = (scene.image.width as usize, scene.image.height as usize);
    let mut data: Vec<Vec<T>> = (0..layers).map(|_| vec![T::default(); w * unit * h]).collect();
    let mut rows: Vec<Vec<&mut [T]>> = (0..h).map(|_| Vec::with_capacity(layers)).collect();
    for layer in &mut data {
        for (j, chunk) in layer.chunks_mut(w * unit).enumerate() {
            rows[j].push(chunk);
        }
    }
    let meter = Meter::new(limits::MAX_MARCH_WORK);
    progress::start(h as u64);
    rows.into_par_iter().enumerate().for_each(|(j, mut out)| {
        if !meter.is_over() {
            meter.run(|| fill(j as u32, &mut out));
        }
        progress::row_done();
    });
    over_budget_error(&meter)?;
    Ok(data)
}

/// [`crate::Error::TooLarge`] when `meter` ran over.
pub(crate) fn over_budget_error(meter: &Meter) -> Result<()> {
    if !meter.is_over() {
        return Ok(());
    }
    Err(crate::Error::TooLarge {
        what: "render".into(),
        reason: format!(
            "its heightfield marches and polygon searches need more than {:e} evaluations \
             (up to a minute on 2 cores; see Limits in the README): lower the image size or samples, \
             give the heightfields fewer terms or look at them less grazingly",
            limits::MAX_MARCH_WORK
        ),
    })
}

/// The scene with every material reduced to one term (or unchanged for the total).
#[must_use]
pub fn scene_for_layer(scene: &Scene, layer: Layer) -> Scene {
    let mut s = scene.clone();
    if let Layer::Term(term) = layer {
        for o in &mut s.objects {
            o.material = o.material.only(term);
        }
    }
    s
}

fn pixmap(data: Vec<u8>, width: u32, height: u32) -> Pixmap {
    let size = IntSize::from_wh(width, height).expect("checked by the pixel budget");
    Pixmap::from_vec(data, size).expect("size matches the data")
}

/// Renders layers to linear images (supersamples averaged, nothing clamped) on the f64 path.
///
/// # Errors
/// As [`render`]; coverage antialiasing exists only on the fast path.
pub fn render_linear(scene: &Scene, layers: &[Layer]) -> Result<Vec<LinearImage>> {
    check_f64(scene)?;
    let prepared = Prepared::new(scene);
    let w = scene.image.width as usize;
    let data = per_row(scene, layers.len(), 1, |j, out| {
        let row = prepared.row(j, layers);
        for (l, dst) in out.iter_mut().enumerate() {
            dst.copy_from_slice(&row[l * w..(l + 1) * w]);
        }
    })?;
    let (width, height) = (scene.image.width, scene.image.height);
    Ok(data.into_iter().map(|pixels| LinearImage { width, height, pixels }).collect())
}

/// Clamps and encodes a linear image into an opaque pixmap (premultiplied = straight).
#[must_use]
pub fn encode(img: &LinearImage, encoding: Encoding) -> Pixmap {
    let mut data = Vec::with_capacity(img.pixels.len() * 4);
    for &c in &img.pixels {
        let [r, g, b] = encode_rgb(c, encoding);
        data.extend_from_slice(&[r, g, b, 255]);
    }
    pixmap(data, img.width, img.height)
}

/// Terms computed once per face or per vertex, before the pixel loop.
pub(crate) enum Precomputed {
    None,
    PerFace(Vec<Terms>),
    PerVertex(Vec<Terms>),
}

/// A scene ready to shade: lighting gathered, polygon terms precomputed.
struct Prepared<'a> {
    scene: &'a Scene,
    lighting: Lighting<'a>,
    precomputed: Vec<Precomputed>,
}

impl<'a> Prepared<'a> {
    fn new(scene: &'a Scene) -> Prepared<'a> {
        let lighting = scene.lighting();
        let precomputed = scene.objects.iter().map(|o| precompute(scene, o)).collect();
        Prepared { scene, lighting, precomputed }
    }

    /// One row of every layer, layer after layer.
    fn row(&self, j: u32, layers: &[Layer]) -> Vec<Rgb> {
        self.row_with_alpha(j, layers).0
    }

    /// [`Prepared::row`], and each pixel's share of samples that hit an object (its alpha
    /// with a transparent background, where misses add nothing).
    fn row_with_alpha(&self, j: u32, layers: &[Layer]) -> (Vec<Rgb>, Vec<f64>) {
        let s = self.scene.image;
        let aspect = f64::from(s.width) / f64::from(s.height);
        let w = s.width as usize;
        let mut out = vec![Rgb::ZERO; w * layers.len()];
        let mut alpha = vec![0.0; w];
        let background = if s.transparent { Rgb::ZERO } else { self.scene.background };
        let inv = 1.0 / f64::from(s.samples * s.samples);
        for i in 0..s.width {
            if limits::work::over_budget() {
                break;
            }
            for l in 0..s.samples {
                for k in 0..s.samples {
                    let (u, v) = sample_uv(i, j, k, l, s.samples, s.width, s.height);
                    let sample = self.trace(&self.scene.camera.ray(u, v, aspect));
                    if sample.is_some() {
                        alpha[i as usize] += inv;
                    }
                    for (n, layer) in layers.iter().enumerate() {
                        let c = sample.as_ref().map_or(background, |t| layer.of(t));
                        out[n * w + i as usize] += c * inv;
                    }
                }
            }
        }
        (out, alpha)
    }

    /// The terms seen along `ray`, or `None` for the background.
    fn trace(&self, ray: &Ray) -> Option<Terms> {
        let (index, hit) = self
            .scene
            .objects
            .iter()
            .enumerate()
            .filter_map(|(i, o)| o.surface.intersect(ray).map(|h| (i, h)))
            .min_by(|a, b| a.1.t.total_cmp(&b.1.t))?;
        Some(self.shade_hit(index, &hit))
    }

    /// The one place that decides where lighting is evaluated.
    #[allow(non_snake_case)]
    fn shade_hit(&self, index: usize, hit: &Hit) -> Terms {
        let object = &self.scene.objects[index];
        let patch = hit.patch.as_ref();
        match (&object.surface, &self.precomputed[index], patch) {
            (Surface::Polygonal(_), Precomputed::PerFace(faces), Some(p)) => faces[p.face],
            (Surface::Polygonal(_), Precomputed::PerVertex(vertices), Some(p)) => {
                (0..3).fold(Terms::default(), |acc, k| acc.add(&vertices[p.vertices[k]].scale(p.bary[k])))
            }
            (Surface::Polygonal(poly), _, Some(p)) => {
                let N = interpolated_normal(poly, p);
                self.shade_point(object, hit, N)
            }
            _ => self.shade_point(object, hit, hit.normal),
        }
    }

    #[allow(non_snake_case)]
    fn shade_point(&self, object: &Object, hit: &Hit, N: glam::DVec3) -> Terms {
        let V = self.scene.camera.view_vector(hit.point);
        shade(hit.point, N, V, &object.material, &self.lighting)
    }
}

/// A polygonal sphere's terms per face (flat shading) or per vertex (Gouraud shading).
pub(crate) fn precompute(scene: &Scene, object: &Object) -> Precomputed {
    let Surface::Polygonal(poly) = &object.surface else {
        return Precomputed::None;
    };
    let lighting = scene.lighting();
    let shade_at = |p, n| shade(p, n, scene.camera.view_vector(p), &object.material, &lighting);
    match object.shading {
        Shading::Flat => {
            Precomputed::PerFace(poly.faces.iter().map(|f| shade_at(f.centroid, f.normal)).collect())
        }
        Shading::Gouraud => Precomputed::PerVertex(
            (0..poly.vertices.len()).map(|i| shade_at(poly.vertices[i], poly.vertex_normal(i))).collect(),
        ),
        Shading::Phong => Precomputed::None,
    }
}

/// Phong shading's normal: the vertex normals interpolated and renormalised (the face's
/// normal where they cancel).
#[must_use]
pub(crate) fn interpolated_normal(poly: &PolySphere, p: &crate::surface::Patch) -> glam::DVec3 {
    interpolated_direction(poly, p).try_normalize().unwrap_or(poly.faces[p.face].normal)
}

/// [`interpolated_normal`] before it is renormalised: Σ_k b_k·N_k over the triangle's
/// vertices (the fast path renormalises eight at a time).
#[must_use]
pub(crate) fn interpolated_direction(poly: &PolySphere, p: &crate::surface::Patch) -> glam::DVec3 {
    (0..3).map(|k| p.bary[k] * poly.vertex_normal(p.vertices[k])).sum()
}

pub mod coverage;
pub mod fast;

/// How far the renders under way in this process are, for a progress display: rows done
/// and rows in all (each render adds its rows when it starts, so the total grows while
/// several renders start one after another).
pub mod progress {
    use std::sync::atomic::{AtomicU64, Ordering};

    static DONE: AtomicU64 = AtomicU64::new(0);
    static TOTAL: AtomicU64 = AtomicU64::new(0);

    /// (rows done, rows in all) of every render this process has started.
    #[must_use]
    pub fn rows() -> (u64, u64) {
        (DONE.load(Ordering::Relaxed), TOTAL.load(Ordering::Relaxed))
    }

    pub(crate) fn start(rows: u64) {
        TOTAL.fetch_add(rows, Ordering::Relaxed);
    }

    pub(crate) fn row_done() {
        DONE.fetch_add(1, Ordering::Relaxed);
    }
}

#[cfg(test)]
mod tests;
