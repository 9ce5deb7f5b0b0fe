//! Speed against error: every way of computing an image, timed and compared with a
//! reference, on the same scenes (`phongfig bench`).
//!
//! # The reference
//! The f64 model ([`crate::lighting::shade`]) at 16 × 16 regular samples per pixel, and at
//! the silhouette the disc's exact share of the pixel ([`crate::render::coverage::disc_rect_area`]) times
//! the mean of the samples that fall inside it. Regular samples alone would misjudge
//! coverage by up to 1/32 of a pixel where the outline runs along a sample row (8 levels);
//! the exact area removes that. Its own error is measured, not assumed: [`run`] renders it
//! again at 24 × 24 and reports the largest difference, in fractions of a level, before
//! rounding.
//!
//! # Errors
//! In 8-bit output levels after encoding: the largest channel difference, the RMS over all
//! channels, and the share of pixels with any channel different.
//!
//! # Speed
//! Wall time of the whole image including encoding to 8 bits (not PNG compression), the
//! fastest of several runs, as Mpix/s on this machine's cores: on a shared machine other
//! work only ever slows a run down, so the fastest run is the nearest to what the code
//! does (medians moved by up to ±30 % between runs here).

use crate::camera::Projection;
use crate::color::{Encoding, encode_rgb};
use crate::error::Result;
use crate::lighting::{Rgb, SpecularModel, shade};
pub use crate::metrics::{Error8, error8};
use crate::render::coverage::disc_rect_area;
use crate::render::fast::{self, EncodeMethod, FastOptions, PowMethod};
use crate::render::{Layer, LinearImage, encode, render, render_layers_f64, render_linear};
use crate::scene::{Antialias, LoadOptions, Object, Scene, Shading};
use crate::surface::{Normals, PolySphere, Sphere, Surface};
use rayon::prelude::*;
use std::time::Instant;

/// The benchmark scene: the shipped `scenes/sphere.toml` (one analytic sphere, one point
/// light, Blinn-Phong), at 1 sample per pixel.
pub const SPHERE_SCENE: &str = include_str!("../scenes/sphere.toml");

/// The numeric variants' group (errors over the pixels no silhouette crosses).
pub const NUMERIC: &str = "numeric (interior pixels)";

/// How much to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BenchOptions {
    /// Image side of the sphere scene (1024 in the full run).
    pub size: u32,
    /// Image side of the polygonal-sphere runs (slower: the f64 path).
    pub poly_size: u32,
    /// Timed runs per variant (the fastest is reported).
    pub runs: usize,
    /// Samples per pixel side of the reference.
    pub reference_samples: u32,
    /// Tessellations (segments; rings are half) for the polygonal group.
    pub segments: &'static [usize],
}

impl BenchOptions {
    /// The full benchmark: 1024², 5 runs, 16 × 16 reference, 8 … 256 segments.
    #[must_use]
    pub fn full() -> BenchOptions {
        BenchOptions {
            size: 1024,
            poly_size: 384,
            runs: 5,
            reference_samples: 16,
            segments: &[8, 16, 32, 64, 128, 256],
        }
    }

    /// A small version (seconds): 256², 3 runs, 8 × 8 reference.
    #[must_use]
    pub fn quick() -> BenchOptions {
        BenchOptions { size: 256, poly_size: 128, runs: 3, reference_samples: 8, segments: &[8, 32, 128] }
    }
}

/// One line of the table.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The group: what is being compared.
    pub group: &'static str,
    /// The variant.
    pub variant: String,
    /// Megapixels per second (None where not timed).
    pub mpix_s: Option<f64>,
    /// Error against the converged reference (over the group's pixels).
    pub error: Error8,
    /// Error against the f64 path at the same samples, for numeric variants.
    pub numeric: Option<Error8>,
}

/// The machine in one line: the CPU's model name (from `/proc/cpuinfo`, where there is
/// one) and the threads the renderer uses.
#[must_use]
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo").ok().and_then(|c| {
        let line = c.lines().find(|l| l.starts_with("model name"))?;
        Some(line.split(':').nth(1)?.trim().to_owned())
    });
    format!("{}, {} threads", cpu.as_deref().unwrap_or("unknown CPU"), rayon::current_num_threads())
}

/// The benchmark sphere scene at `size`², 1 sample.
///
/// # Errors
/// Never for the shipped scene; parsing errors otherwise.
pub fn sphere_scene(size: u32) -> Result<Scene> {
    let mut s = Scene::from_toml(SPHERE_SCENE, "scenes/sphere.toml", &LoadOptions::default())?;
    s.image.width = size;
    s.image.height = size;
    s.image.samples = 1;
    Ok(s)
}

/// The shortest wall time in seconds of `runs` calls of `f`, and the last result.
fn time<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut fastest = f64::INFINITY;
    let mut last = None;
    for _ in 0..runs.max(1) {
        let t = Instant::now();
        last = Some(f());
        fastest = fastest.min(t.elapsed().as_secs_f64());
    }
    (fastest, last.expect("at least one run"))
}

fn mpix(scene: &Scene, seconds: f64) -> f64 {
    f64::from(scene.image.width) * f64::from(scene.image.height) / seconds / 1e6
}

/// The reference image of a scene whose objects are analytic spheres seen orthographically:
/// n × n f64 samples per pixel, exact disc coverage at silhouettes. Linear RGB.
///
/// # Panics
/// If the scene is not analytic spheres under an orthographic camera (the bench's own
/// scenes are).
#[must_use]
pub fn reference(scene: &Scene, n: u32) -> LinearImage {
    let (w, h) = (scene.image.width, scene.image.height);
    let spheres: Vec<(Sphere, &Object)> = scene
        .objects
        .iter()
        .map(|o| match o.surface {
            Surface::Sphere(s) => (s, o),
            _ => panic!("analytic spheres only"),
        })
        .collect();
    assert!(spheres.len() == 1, "one sphere: coverage compositing is exact only then");
    let (sphere, object) = spheres[0];
    let cam = scene.camera;
    let (cx, cy, r) = disc_in_pixels(scene, &sphere).expect("orthographic only");
    let lighting = scene.lighting();
    let aspect = f64::from(w) / f64::from(h);
    let rows: Vec<Vec<Rgb>> = (0..h)
        .into_par_iter()
        .map(|j| {
            (0..w)
                .map(|i| {
                    let cov = disc_rect_area(
                        cx,
                        cy,
                        r,
                        f64::from(i),
                        f64::from(i + 1),
                        f64::from(j),
                        f64::from(j + 1),
                    );
                    if cov <= 0.0 {
                        return scene.background;
                    }
                    let (mut sum, mut count) = (Rgb::ZERO, 0u32);
                    // Silhouette pixels get 4n × 4n samples: the shading changes fastest there.
                    let n = if cov < 1.0 { 4 * n } else { n };
                    for l in 0..n {
                        for k in 0..n {
                            let (u, v) = crate::camera::sample_uv(i, j, k, l, n, w, h);
                            let ray = cam.ray(u, v, aspect);
                            if let Some(hit) = sphere.intersect(&ray) {
                                let view = cam.view_vector(hit.point);
                                sum +=
                                    shade(hit.point, hit.normal, view, &object.material, &lighting).total();
                                count += 1;
                            }
                        }
                    }
                    if count == 0 {
                        // A sliver between samples: shade the disc point nearest the centre.
                        let (dx, dy) = (f64::from(i) + 0.5 - cx, f64::from(j) + 0.5 - cy);
                        let k = r * (1.0 - 1e-9) / dx.hypot(dy);
                        let (u, v) = ((cx + dx * k) / f64::from(w) - 0.5, 0.5 - (cy + dy * k) / f64::from(h));
                        if let Some(hit) = sphere.intersect(&cam.ray(u, v, aspect)) {
                            sum = shade(
                                hit.point,
                                hit.normal,
                                cam.view_vector(hit.point),
                                &object.material,
                                &lighting,
                            )
                            .total();
                            count = 1;
                        }
                    }
                    let mean = if count == 0 { scene.background } else { sum / f64::from(count) };
                    cov * mean + (1.0 - cov) * scene.background
                })
                .collect()
        })
        .collect();
    LinearImage { width: w, height: h, pixels: rows.into_iter().flatten().collect() }
}

/// A sphere's silhouette in pixel units (centre x, centre y with y down, radius) under an
/// orthographic camera; `None` for a perspective one.
fn disc_in_pixels(scene: &Scene, sphere: &Sphere) -> Option<(f64, f64, f64)> {
    let Projection::Orthographic { view_height } = scene.camera.projection else { return None };
    let (w, h) = (f64::from(scene.image.width), f64::from(scene.image.height));
    let px = view_height / h;
    let rel = sphere.center - scene.camera.eye;
    Some((
        rel.dot(scene.camera.right) / px + 0.5 * w,
        0.5 * h - rel.dot(scene.camera.up) / px,
        sphere.radius / px,
    ))
}

/// Pixels that a silhouette crosses (0 < coverage < 1) in the reference's terms.
#[must_use]
pub fn edge_mask(scene: &Scene) -> Vec<bool> {
    let (w, h) = (scene.image.width, scene.image.height);
    let mut mask = vec![false; (w * h) as usize];
    for o in &scene.objects {
        let Surface::Sphere(s) = o.surface else { continue };
        let Some((cx, cy, r)) = disc_in_pixels(scene, &s) else { continue };
        for j in 0..h {
            for i in 0..w {
                let c =
                    disc_rect_area(cx, cy, r, f64::from(i), f64::from(i + 1), f64::from(j), f64::from(j + 1));
                if c > 0.0 && c < 1.0 {
                    mask[(j * w + i) as usize] = true;
                }
            }
        }
    }
    mask
}

/// The largest difference between two linear images after the sRGB curve, in fractional
/// levels (before rounding): the reference's own error.
#[must_use]
pub fn max_level_difference(a: &LinearImage, b: &LinearImage) -> f64 {
    let level = |x: f64| 255.0 * crate::color::srgb_oetf(crate::color::clamp_unit(x));
    a.pixels
        .iter()
        .zip(&b.pixels)
        .map(|(p, q)| (0..3).map(|c| (level(p[c]) - level(q[c])).abs()).fold(0.0, f64::max))
        .fold(0.0, f64::max)
}

fn rgba(img: &LinearImage) -> Vec<u8> {
    img.pixels.iter().flat_map(|&c| encode_rgb(c, Encoding::Srgb).into_iter().chain([255])).collect()
}

/// Runs every group and returns the table; `progress` is told what runs.
///
/// # Errors
/// Only if a scene fails to build (it does not for the bench's own scenes).
///
/// # Panics
/// If one of the bench's own scenes, valid by construction, fails to render.
pub fn run(options: &BenchOptions, mut progress: impl FnMut(&str)) -> Result<(Vec<Row>, f64)> {
    let mut rows = Vec::new();
    let scene = sphere_scene(options.size)?;
    progress("reference");
    let n = options.reference_samples;
    let reference_img = reference(&scene, n);
    let check = reference(&scene, n + n / 2);
    let self_error = max_level_difference(&reference_img, &check);
    let reference_bytes = rgba(&reference_img);
    let edges = edge_mask(&scene);
    let interior: Vec<bool> = edges.iter().map(|e| !e).collect();

    progress("numeric variants");
    let (t, exact) = time(options.runs, || {
        encode(&render_linear(&scene, &[Layer::Total]).expect("bench scene")[0], Encoding::Srgb)
    });
    let same_samples = exact.data().to_vec();
    rows.push(Row {
        group: NUMERIC,
        variant: "f64 scalar path, libm pow, exact sRGB".into(),
        mpix_s: Some(mpix(&scene, t)),
        error: error8(&same_samples, &reference_bytes, Some(&interior)),
        numeric: Some(Error8::default()),
    });
    for (pow, encode_method, name) in [
        (PowMethod::Libm, EncodeMethod::Exact, "f32x8, libm pow, exact sRGB"),
        (PowMethod::Simd, EncodeMethod::Exact, "f32x8, SIMD pow, exact sRGB"),
        (PowMethod::Fast, EncodeMethod::Exact, "f32x8, fast pow, exact sRGB"),
        (PowMethod::Libm, EncodeMethod::Lut, "f32x8, libm pow, sRGB table"),
        (PowMethod::Fast, EncodeMethod::Lut, "f32x8, fast pow, sRGB table (default)"),
    ] {
        let opts = FastOptions { pow, encode: encode_method };
        let (t, bytes) = time(options.runs, || {
            fast::render_rgba(&scene, opts).expect("the bench scene is within the budget")
        });
        rows.push(Row {
            group: NUMERIC,
            variant: name.into(),
            mpix_s: Some(mpix(&scene, t)),
            error: error8(&bytes, &reference_bytes, Some(&interior)),
            numeric: Some(error8(&bytes, &same_samples, None)),
        });
    }

    progress("antialiasing");
    for samples in [1u32, 2, 4, 8] {
        let mut s = scene.clone();
        s.image.samples = samples;
        let (t, img) = time(options.runs, || render(&s).expect("bench scene"));
        rows.push(Row {
            group: "silhouette pixels",
            variant: format!("{samples}×{samples} supersamples"),
            mpix_s: Some(mpix(&s, t)),
            error: error8(img.data(), &reference_bytes, Some(&edges)),
            numeric: None,
        });
    }
    let mut s = scene.clone();
    s.image.antialias = Antialias::Coverage;
    let (t, img) = time(options.runs, || render(&s).expect("bench scene"));
    rows.push(Row {
        group: "silhouette pixels",
        variant: "analytic coverage, 1 sample".into(),
        mpix_s: Some(mpix(&s, t)),
        error: error8(img.data(), &reference_bytes, Some(&edges)),
        numeric: None,
    });

    progress("Phong against Blinn-Phong");
    rows.extend(model_rows(&scene, options)?);

    progress("tessellations");
    rows.extend(tessellation_rows(options, &mut progress)?);

    progress("heightfield normals");
    rows.extend(normal_rows(options)?);

    for (name, text) in KIND_SCENES {
        progress(&format!("scene kinds: {name}"));
        rows.extend(kind_rows(name, text, options)?);
    }
    Ok((rows, self_error))
}

/// The scene-kind group: each kind of surface at 1 sample on the fast path and on the f64
/// path (the reference of the fast path and the fallback outside f32-safe values). In the
/// plot a line joins a scene's two points, labelled at the fast one.
pub const KINDS: &str = "scene kinds, 1 sample (line: f64 path → fast path)";

/// The scenes of the kind rows: a name and the scene file's text.
pub const KIND_SCENES: &[(&str, &str)] = &[
    ("plane, 3 lights", include_str!("../scenes/lights.toml")),
    ("bumps", include_str!("../scenes/bumps.toml")),
    ("waves", include_str!("../scenes/waves.toml")),
    ("heightmap", include_str!("../scenes/heightmap.toml")),
    ("waves, grazing", include_str!("../benches/scenes/grazing-waves.toml")),
    ("bumps, grazing, orthographic", include_str!("../benches/scenes/grazing-bumps-ortho.toml")),
    ("UV sphere 64×32 flat", include_str!("../benches/scenes/uv64-flat.toml")),
    ("UV sphere 64×32 Gouraud", include_str!("../benches/scenes/uv64-gouraud.toml")),
    ("UV sphere 64×32 Phong", include_str!("../benches/scenes/uv64-phong.toml")),
    ("UV sphere 128×64 Phong", include_str!("../benches/scenes/uv128-phong.toml")),
    ("spheres on bumps", include_str!("../benches/scenes/mixed.toml")),
];

/// `text` as a scene of `size`², 1 sample; heightmap files are read from the source tree's
/// scenes/ folder.
fn kind_scene(text: &str, size: u32) -> Result<Scene> {
    let base_dir = Some(std::path::PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes")));
    let mut s = Scene::from_toml(text, "bench scene", &LoadOptions { base_dir, ..LoadOptions::default() })?;
    (s.image.width, s.image.height, s.image.samples) = (size, size, 1);
    Ok(s)
}

/// The f64 path's 8-bit image.
fn f64_path(scene: &Scene) -> Vec<u8> {
    encode(&render_linear(scene, &[Layer::Total]).expect("bench scene")[0], scene.image.encoding)
        .data()
        .to_vec()
}

/// Speed at `size`² (fast path and f64 path) and error at `poly_size`² against the f64 path
/// at n/2 × n/2 samples, for one scene.
fn kind_rows(name: &str, text: &str, options: &BenchOptions) -> Result<Vec<Row>> {
    let timed = kind_scene(text, options.size)?;
    let small = kind_scene(text, options.poly_size)?;
    let mut converged = small.clone();
    converged.image.samples = (options.reference_samples / 2).max(2);
    let reference_bytes = f64_path(&converged);
    let exact = f64_path(&small);
    let fast = fast::render_rgba(&small, FastOptions::default())?;
    let (t_fast, _) = time(options.runs.min(3), || render(&timed).expect("bench scene"));
    let (t_f64, _) =
        time(options.runs.min(3), || render_layers_f64(&timed, &[Layer::Total]).expect("bench scene"));
    let row = |path: &str, t: f64, bytes: &[u8]| Row {
        group: KINDS,
        variant: format!("{name}: {path}"),
        mpix_s: Some(mpix(&timed, t)),
        error: error8(bytes, &reference_bytes, None),
        numeric: Some(error8(bytes, &exact, None)),
    };
    Ok(vec![row("fast path", t_fast, &fast), row("f64 path", t_f64, &exact)])
}

/// Cost of each model and how far apart their images are at α and 4α.
fn model_rows(scene: &Scene, options: &BenchOptions) -> Result<Vec<Row>> {
    let with = |model, alpha: f64| {
        let mut s = scene.clone();
        s.model = model;
        s.objects[0].material.alpha = alpha;
        s
    };
    let alpha = 32.0;
    let phong = with(SpecularModel::Phong, alpha);
    let (tp, phong_img) = time(options.runs, || render(&phong).expect("bench scene"));
    let mut rows = vec![Row {
        group: MODELS,
        variant: format!("Phong, α = {alpha}"),
        mpix_s: Some(mpix(&phong, tp)),
        error: Error8::default(),
        numeric: None,
    }];
    for k in [1.0, 4.0] {
        let blinn = with(SpecularModel::BlinnPhong, k * alpha);
        let (tb, img) = time(options.runs, || render(&blinn).expect("bench scene"));
        rows.push(Row {
            group: MODELS,
            variant: format!("Blinn-Phong, α = {} (vs Phong α = {alpha})", k * alpha),
            mpix_s: Some(mpix(&blinn, tb)),
            error: error8(img.data(), phong_img.data(), None),
            numeric: None,
        });
    }
    Ok(rows)
}

/// Flat, Gouraud and Phong shading of polygonal spheres against the analytic sphere.
fn tessellation_rows(options: &BenchOptions, progress: &mut impl FnMut(&str)) -> Result<Vec<Row>> {
    let mut scene = sphere_scene(options.poly_size)?;
    scene.image.samples = 2;
    let reference_bytes = rgba(&reference(&scene, options.reference_samples));
    let Surface::Sphere(sphere) = scene.objects[0].surface else {
        unreachable!("the bench scene is a sphere")
    };
    let mut rows = Vec::new();
    for &segments in options.segments {
        progress(&format!("tessellation {segments}"));
        let poly = PolySphere::new(sphere, segments, (segments / 2).max(2));
        for (shading, name) in
            [(Shading::Flat, "flat"), (Shading::Gouraud, "Gouraud"), (Shading::Phong, "Phong")]
        {
            let mut s = scene.clone();
            s.objects[0].surface = Surface::Polygonal(poly.clone());
            s.objects[0].shading = shading;
            let (t, img) = time(options.runs.min(3), || render(&s).expect("bench scene"));
            rows.push(Row {
                group: POLYGONAL,
                variant: format!("{name}, {segments}×{} polygons", (segments / 2).max(2)),
                mpix_s: Some(mpix(&s, t)),
                error: error8(img.data(), &reference_bytes, None),
                numeric: None,
            });
        }
    }
    Ok(rows)
}

/// The bumps scene (`scenes/bumps.toml`) at 1 sample.
pub const BUMPS_SCENE: &str = include_str!("../scenes/bumps.toml");

/// Heightfield normals from finite differences of several steps against the analytic
/// gradient, on the bumps scene at the same samples.
fn normal_rows(options: &BenchOptions) -> Result<Vec<Row>> {
    let mut scene = Scene::from_toml(BUMPS_SCENE, "scenes/bumps.toml", &LoadOptions::default())?;
    scene.image.width = options.poly_size * 5 / 3;
    scene.image.height = options.poly_size;
    scene.image.samples = 1;
    let with = |normals| {
        let mut s = scene.clone();
        for o in &mut s.objects {
            if let Surface::Heightfield(h) = &o.surface {
                o.surface = Surface::Heightfield(h.clone().with_normals(normals));
            }
        }
        s
    };
    let analytic = with(Normals::Analytic);
    let (t, reference_img) = time(options.runs.min(3), || render(&analytic).expect("bench scene"));
    let mut rows = vec![Row {
        group: HEIGHTFIELD,
        variant: "analytic gradient".into(),
        mpix_s: Some(mpix(&analytic, t)),
        error: Error8::default(),
        numeric: None,
    }];
    for step in [1e-1, 1e-2, 1e-3, 1e-5, 1e-7, 1e-9] {
        let s = with(Normals::FiniteDifference { step });
        let (t, img) = time(options.runs.min(3), || render(&s).expect("bench scene"));
        rows.push(Row {
            group: HEIGHTFIELD,
            variant: format!("central differences, step {step:e}"),
            mpix_s: Some(mpix(&s, t)),
            error: error8(img.data(), reference_img.data(), None),
            numeric: None,
        });
    }
    Ok(rows)
}

/// The model group: its "errors" are the differences between the two models, so the plot
/// leaves it out.
pub const MODELS: &str = "Phong vs Blinn-Phong";

/// The polygonal-sphere group (errors against the analytic sphere's reference).
pub const POLYGONAL: &str = "polygonal sphere (2×2 samples)";

/// The heightfield group (errors against the analytic-gradient image at the same samples).
pub const HEIGHTFIELD: &str = "heightfield normals: central differences vs analytic";

/// The table as Markdown.
#[must_use]
pub fn table(rows: &[Row]) -> String {
    let mut out = String::from(
        "| group | variant | Mpix/s | max | RMS | differing | vs f64 same samples: max / RMS / differing |\n|---|---|---:|---:|---:|---:|---|\n",
    );
    for r in rows {
        let numeric = r.numeric.map_or(String::from("—"), |e| {
            format!("{} / {:.3} / {:.3} %", e.max, e.rms, 100.0 * e.differing)
        });
        out.push_str(&format!(
            "| {} | {} | {} | {} | {:.3} | {:.3} % | {} |\n",
            r.group,
            r.variant,
            r.mpix_s.map_or("—".into(), |m| format!("{m:.1}")),
            r.error.max,
            r.error.rms,
            100.0 * r.error.differing,
            numeric
        ));
    }
    out
}

/// The speed-against-error plot: one labelled point per variant (log axes), error against
/// the group's reference (RMS levels). Variants of one group that land on the same spot
/// (0 error at similar speed) share one point and one label.
///
/// # Errors
/// [`crate::Error::TooLarge`] never in practice (a fixed 1100 × 720 canvas).
///
/// # Panics
/// Never: the canvas has a fixed, valid size.
pub fn plot(rows: &[Row], title: &str) -> Result<crate::draw::Canvas> {
    use crate::draw::{Anchor, Axis, Canvas, Color, Marker, Plot, Point, Rect, Stroke, TextStyle};
    use crate::draw::{SERIES, legend_strip, rgb};
    let (w, h) = (1100.0, 720.0);
    let mut c = Canvas::new(w, h, 1.0, Color::WHITE).expect("fixed size");
    c.text(Point::from_xy(w / 2.0, 22.0), title, &TextStyle::new(15.0), Anchor::CENTER);
    // Zero errors are drawn at a floor below the smallest non-zero one (and said to be).
    let smallest = rows.iter().map(|r| r.error.rms).filter(|&e| e > 0.0).fold(f64::INFINITY, f64::min);
    let floor = if smallest.is_finite() { 10f64.powf((smallest / 3.0).log10().floor()) } else { 0.01 };
    // (group, x, y, label), merging coincident points of a group. Polygonal spheres are
    // drawn as one line per shading method, labelled at the coarsest and finest mesh.
    let mut points: Vec<(&str, f64, f64, String)> = Vec::new();
    let poly: Vec<&Row> = rows.iter().filter(|r| r.group == POLYGONAL).collect();
    for r in rows.iter().filter(|r| r.group != MODELS) {
        let Some(y) = r.mpix_s else { continue };
        let x = r.error.rms.max(floor);
        let ends = poly.first().zip(poly.last()).map(|(a, b)| (mesh_of(&a.variant), mesh_of(&b.variant)));
        let label = match ends {
            // Each scene once, at its fast-path point; a line joins it to its f64 point.
            _ if r.group == KINDS => r.variant.strip_suffix(": fast path").unwrap_or("").to_owned(),
            Some((coarse, fine)) if r.group == POLYGONAL => {
                // Each line labelled at its coarse end; the fine ends, where the three
                // lines meet, once.
                let mesh = mesh_of(&r.variant);
                if mesh == coarse {
                    short_label(&r.variant)
                } else if mesh == fine && r.variant.starts_with("flat") {
                    format!("{fine}: flat, Gouraud, Phong")
                } else {
                    String::new()
                }
            }
            _ => short_label(&r.variant),
        };
        match points.iter_mut().find(|p| p.0 == r.group && p.1 == x && (p.2 / y).ln().abs() < 0.08) {
            Some(p) if !label.is_empty() => {
                p.3 = if p.3.is_empty() { label } else { merge_labels(&p.3, &label) };
            }
            Some(_) => {}
            None => points.push((r.group, x, y, label)),
        }
    }
    let span = |v: &mut dyn Iterator<Item = f64>| {
        let (lo, hi) = v.fold((f64::INFINITY, 0.0f64), |(lo, hi), x| (lo.min(x), hi.max(x)));
        (10f64.powf(lo.log10().floor()), 10f64.powf((hi * 1.5).log10().ceil()))
    };
    let (x0, x1) = span(&mut points.iter().map(|p| p.1));
    let (y0, y1) = span(&mut points.iter().map(|p| p.2));
    let plot = Plot::new(
        Rect::from_xywh(10.0, 40.0, w - 20.0, h - 110.0),
        Axis::log(x0, x1, &format!("RMS error against the reference (8-bit levels; 0 drawn at {floor})")),
        Axis::log(y0, y1, "speed (Mpix/s, whole image incl. 8-bit encoding)"),
    );
    plot.draw_frame(&mut c);
    // All labels in one call, so that they avoid each other; then each group's markers.
    let all: Vec<(f64, f64)> = points.iter().map(|p| (p.1, p.2)).collect();
    let labels: Vec<&str> = points.iter().map(|p| p.3.as_str()).collect();
    plot.points(&mut c, &all, &Marker::circle(7.0, Color::from_rgba8(120, 120, 120, 255)), &labels);
    let mut groups: Vec<&str> = points.iter().map(|p| p.0).collect();
    groups.dedup();
    let mut legend = Vec::new();
    for (g, group) in groups.iter().enumerate() {
        let colour = SERIES[g % SERIES.len()];
        if *group == POLYGONAL {
            for method in ["flat", "Gouraud", "Phong"] {
                let line: Vec<(f64, f64)> = poly
                    .iter()
                    .filter(|r| r.variant.starts_with(method))
                    .map(|r| (r.error.rms.max(floor), r.mpix_s.unwrap_or(1.0)))
                    .collect();
                plot.polyline(&mut c, &line, &Stroke::new(1.2, colour));
            }
        }
        if *group == KINDS {
            for pair in rows.iter().filter(|r| r.group == KINDS).collect::<Vec<_>>().chunks(2) {
                let line: Vec<(f64, f64)> =
                    pair.iter().map(|r| (r.error.rms.max(floor), r.mpix_s.unwrap_or(1.0))).collect();
                plot.polyline(&mut c, &line, &Stroke::new(1.2, colour));
            }
        }
        let pts: Vec<(f64, f64)> = points.iter().filter(|p| p.0 == *group).map(|p| (p.1, p.2)).collect();
        plot.points(&mut c, &pts, &Marker::circle(7.0, colour), &[]);
        legend.push(((*group).to_owned(), Stroke::new(6.0, colour)));
    }
    let style = TextStyle::new(14.0).with_color(rgb(34, 34, 34));
    legend_strip(&mut c, Rect::from_xywh(10.0, h - 40.0, w - 20.0, 30.0), &legend, &style);
    Ok(c)
}

/// "flat, 16×8 polygons" → "16×8".
fn mesh_of(variant: &str) -> &str {
    variant.split(", ").nth(1).and_then(|m| m.split(' ').next()).unwrap_or("")
}

/// One label for two coincident points: "step 1e-5" + "step 1e-7" → "step 1e-5, 1e-7"
/// when only the last word differs, else both joined by " / ".
fn merge_labels(a: &str, b: &str) -> String {
    let tail = a.rsplit(" / ").next().unwrap_or(a);
    match b.rsplit_once(' ') {
        Some((stem, last)) if tail.starts_with(&format!("{stem} ")) => format!("{a}, {last}"),
        _ => format!("{a} / {b}"),
    }
}

/// A point label: the variant without its parenthesis.
fn short_label(variant: &str) -> String {
    let v = variant.split(" (").next().unwrap_or(variant);
    v.replace("f32x8, ", "").replace(" polygons", "").replace("central differences, step ", "step ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coincident_labels_merge_readably() {
        let a = merge_labels("central differences, step 1e-5", "central differences, step 1e-7");
        assert_eq!(a, "central differences, step 1e-5, 1e-7");
        assert_eq!(
            merge_labels(&a, "central differences, step 1e-9"),
            "central differences, step 1e-5, 1e-7, 1e-9"
        );
        let b = merge_labels("analytic gradient", "central differences, step 1e-5");
        assert_eq!(b, "analytic gradient / central differences, step 1e-5");
        assert_eq!(merge_labels(&b, "central differences, step 1e-9"), format!("{b}, 1e-9"));
    }

    #[test]
    fn reference_converges_and_matches_the_fast_path_in_the_interior() {
        let scene = sphere_scene(128).unwrap();
        let (r8, r12) = (reference(&scene, 8), reference(&scene, 12));
        assert!(max_level_difference(&r8, &r12) < 0.5);
        let edges = edge_mask(&scene);
        assert!(edges.iter().filter(|&&e| e).count() > 100);
        let interior: Vec<bool> = edges.iter().map(|e| !e).collect();
        let fast = crate::render::render(&scene).unwrap();
        // One sample against the pixel's average: curvature near the limb costs a few
        // levels at this size (r ≈ 51 pixels); `phongfig bench` at 1024² shows 1.
        let e = error8(fast.data(), &rgba(&r12), Some(&interior));
        assert!(e.max <= 3 && e.rms < 0.2, "{e:?}");
    }
}
