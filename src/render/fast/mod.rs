//! The fast path: the same model in f32, eight pixels at a time (`wide::f32x8`),
//! specialised to the scene's lights and terms, rows in parallel, a few buffers per row
//! and no allocation per block (but for coverage-mode edge lists).
//!
//! Analytic spheres are intersected in f32 lanes in their own frames (`fast/sphere.rs`),
//! and so are plane heightfields (`fast/plane.rs`); bumps, waves and heightmaps are
//! marched in f32 lanes by the f64 march's rules with rounding margins (`fast/march.rs`).
//! In each, the lanes f32 cannot decide are left to the f64 path's own code. Polygonal
//! spheres find their faces in lanes and fall back to the f64 search (`fast/poly.rs`), and
//! the heightfields the lanes do not take are intersected in f64; both are lit in f32
//! lanes (`fast/traced.rs`), and a block whose rays all pass such an object's bounding
//! sphere skips it. Lights are moved into each object's frame once per image, in f64.
//! Work the scene does not use is skipped per 8-pixel block: no specular factor where
//! k_s = 0, no attenuation where a1 = a2 = 0, no cone test without spots, and an
//! orthographic row of spheres only visits the pixel span they can cover.
//!
//! The measured error of each choice here (f32, the pow and sRGB methods) against the f64
//! reference is printed by `phongfig bench`.
#![allow(non_snake_case)] // N, L, V, H as in the lecture.

mod lanes;
mod march;
mod plane;
mod poly;
mod pow;
mod shader;
mod sphere;
mod traced;

pub use pow::PowMethod;

use super::coverage::{EdgeSphere, edge_pixel, edge_pixel_over};
use crate::camera::{Camera, Projection};
use crate::color::{Encoding, encode_channel, srgb_lut};
use crate::lighting::Material;
use crate::limits::work::Meter;
use crate::scene::{Antialias, Scene};
use crate::surface::{Ray, Surface};
use glam::DVec3;
use lanes::{Axes, lane_x};
use march::MarchF;
use plane::PlaneF;
use rayon::prelude::*;
use shader::{Shader, f3};
use sphere::{Hit8, SphereF, orthographic_hit, perspective_hit};
use traced::{LaneColour, LanePoint, TracedF};
use wide::f32x8;

/// How linear values become 8-bit sRGB levels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EncodeMethod {
    /// The sRGB formula in f64 for each channel.
    Exact,
    /// A 2560-entry table indexed by the f32's exponent and top 7 mantissa bits, each entry
    /// a level and the one threshold inside the bucket: exactly the formula's rounding.
    Lut,
}

/// The fast path's choices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FastOptions {
    /// Pow method.
    pub pow: PowMethod,
    /// sRGB method.
    pub encode: EncodeMethod,
}

impl Default for FastOptions {
    /// Fast pow and the lookup table: both within the error bounds `phongfig bench` shows.
    fn default() -> Self {
        FastOptions { pow: PowMethod::Fast, encode: EncodeMethod::Lut }
    }
}

/// Whether the fast path renders `scene`: the one rule per kind — analytic and polygonal
/// spheres always, a heightfield when its extent is within 10⁻¹² … 10⁴ units (it is lit in one f32 frame). Values
/// need no check here: [`Scene::validate`], which every render runs first, keeps them
/// within the f32-safe range of [`crate::limits`].
#[must_use]
pub fn supports(scene: &Scene) -> bool {
    scene.objects.iter().all(|o| match &o.surface {
        Surface::Sphere(_) | Surface::Polygonal(_) => true,
        Surface::Heightfield(h) => HEIGHTFIELD_EXTENT.contains(&traced::frame_size(h)),
    })
}

/// A heightfield is lit in one f32 frame at the middle of its box, so points of it are up
/// to half its extent from the frame's origin: beyond 10⁴ units f32 would lose more than
/// about 10⁻⁴ of a unit there, which a light that close to the surface would show.
const HEIGHTFIELD_EXTENT: std::ops::RangeInclusive<f64> = 1e-12..=1e4;

/// Renders a scene into RGBA8 bytes (opaque, row-major), its rows charging a work
/// [`Meter`] of [`crate::limits::MAX_MARCH_WORK`] units (the f64 marches and polygon searches
/// of traced objects do). Precondition: [`supports`] is true and the scene passed
/// [`Scene::validate`].
///
/// # Errors
/// [`crate::Error::TooLarge`] when the render used more than its work budget.
pub fn render_rgba(scene: &Scene, options: FastOptions) -> crate::Result<Vec<u8>> {
    let plan = Plan::new(scene, options);
    let w = scene.image.width as usize;
    let mut data = vec![0u8; w * scene.image.height as usize * 4];
    let meter = Meter::new(crate::limits::MAX_MARCH_WORK);
    super::progress::start(u64::from(scene.image.height));
    data.par_chunks_mut(w * 4).enumerate().for_each(|(j, out)| {
        if !meter.is_over() {
            meter.run(|| plan.row(j as u32, out));
        }
        super::progress::row_done();
    });
    super::over_budget_error(&meter)?;
    Ok(data)
}

/// Everything per image: the frame, the objects, options.
struct Plan<'a> {
    scene: &'a Scene,
    camera: Camera,
    spheres: Vec<SphereF<'a>>,
    planes: Vec<PlaneF<'a>>,
    marched: Vec<MarchF<'a>>,
    traced: Vec<TracedF<'a>>,
    /// Per traced object, the eye relative to its bounding sphere's centre and the
    /// sphere's radius with a margin: blocks whose rays all pass it by skip the object.
    traced_spheres: Vec<([f32; 3], f32)>,
    axes: Axes,
    options: FastOptions,
    background: [f32; 3],
    background_bytes: [u8; 4],
    /// Image-plane size of a pixel (orthographic: world units; perspective: tan units).
    step: [f64; 2],
    /// The image plane's height: view_height, or 2·tan(fov_y/2) at unit distance.
    plane_height: f64,
}

/// One pass of samples over a row: the sample's offset in its pixel and image-plane v.
#[derive(Clone, Copy)]
struct Pass {
    /// (k + ½)/n: the sample's x offset inside its pixel.
    offset: f64,
    v: f64,
    weight: f32,
}

/// A row's buffers: linear colour and covered share per pixel (accumulated over the passes),
/// and per traced object the face its last block ended on ([`traced::TracedF::hits`]).
struct Buffers<'r> {
    acc: &'r mut [f32],
    covered: &'r mut [f32],
    hints: &'r mut [usize],
}

/// What a block of 8 samples saw: colours, and depths (∞ where a lane hit nothing).
struct BlockColour {
    colour: [f32x8; 3],
    depth: f32x8,
}

impl<'a> Plan<'a> {
    fn new(scene: &'a Scene, options: FastOptions) -> Plan<'a> {
        let camera = scene.camera;
        let (w, h) = (f64::from(scene.image.width), f64::from(scene.image.height));
        let plane_height = camera.projection.plane_height();
        let step = [plane_height * (w / h) / w, plane_height / h];
        let bg = scene.background;
        let background_bytes =
            std::array::from_fn(|c| if c < 3 { encode_channel(bg[c], scene.image.encoding) } else { 255 });
        let plane_size = plane_height * w / h;
        // Each object other than an analytic sphere goes to lanes as a plane or a march
        // where those take it, else it is traced.
        let (mut planes, mut marched, mut traced) = (Vec::new(), Vec::new(), Vec::new());
        for o in scene.objects.iter().filter(|o| !is_sphere(o)) {
            if let Some(hf) = plane_in_lanes(&camera, o) {
                planes.push(PlaneF::new(scene, o, hf, options.pow, plane_size));
            } else if let Some(m) = march_in_lanes(scene, o, options.pow, plane_size) {
                marched.push(m);
            } else {
                traced.push(TracedF::new(scene, o, options.pow));
            }
        }
        let traced_spheres = traced
            .iter()
            .map(|t| {
                let (centre, radius) = t.bounding_sphere();
                let eye = camera.eye - centre;
                // f32 rays are off the f64 path's by about 10⁻⁷ of the distance travelled.
                let margin = 1e-4 * (eye.length() + radius) + 1e-3 * radius;
                (f3(eye), (radius + margin) as f32)
            })
            .collect();
        Plan {
            scene,
            camera,
            spheres: sphere_frames(scene, 0.5 * step[0].hypot(step[1]) * 1.0001, options),
            planes,
            marched,
            traced,
            traced_spheres,
            axes: Axes::of(&camera),
            options,
            background: f3(bg),
            background_bytes,
            step,
            plane_height,
        }
    }

    /// One row: sample, shade, accumulate in linear f32, then encode.
    fn row(&self, j: u32, out: &mut [u8]) {
        let s = self.scene.image;
        let w = s.width as usize;
        let n = s.samples;
        let mut acc = vec![0f32; 3 * w];
        // The share of each pixel's samples that hit an object; the rest is background.
        let mut covered = vec![0f32; w];
        let mut edges: Vec<u32> = Vec::new();
        // Per traced object, the face its last block ended on.
        let mut hints = vec![usize::MAX; self.traced.len()];
        let coverage = s.antialias == Antialias::Coverage;
        let weight = 1.0 / (n * n) as f32;
        for l in 0..n {
            let v = 0.5 - (f64::from(j) + (f64::from(l) + 0.5) / f64::from(n)) / f64::from(s.height);
            for k in 0..n {
                let pass = Pass { offset: (f64::from(k) + 0.5) / f64::from(n), v, weight };
                let buffers = Buffers { acc: &mut acc, covered: &mut covered, hints: &mut hints };
                self.sample_row(pass, buffers, coverage.then_some(&mut edges));
            }
        }
        if coverage {
            self.composite_edges(j, &mut edges, &mut acc, &mut covered);
        }
        self.encode_row(&acc, &covered, out);
    }

    /// Coverage mode: replaces the listed edge pixels by their exact compositing.
    fn composite_edges(&self, j: u32, edges: &mut Vec<u32>, acc: &mut [f32], covered: &mut [f32]) {
        edges.sort_unstable();
        edges.dedup();
        let discs: Vec<EdgeSphere> = self
            .spheres
            .iter()
            .map(|s| EdgeSphere { c: s.c, center: s.center, radius: s.radius, material: s.material })
            .collect();
        for &i in edges.iter() {
            let (c, cover) = if self.scene.image.transparent {
                let (c, left) = edge_pixel_over(self.scene, self.step, &discs, i, j);
                (c, (1.0 - left) as f32)
            } else {
                (edge_pixel(self.scene, self.step, &discs, i, j), 1.0)
            };
            acc[3 * i as usize..3 * i as usize + 3].copy_from_slice(&[c.x as f32, c.y as f32, c.z as f32]);
            covered[i as usize] = cover;
        }
    }

    /// Adds one sample per pixel of the row.
    fn sample_row(&self, pass: Pass, buffers: Buffers, mut edges: Option<&mut Vec<u32>>) {
        let Buffers { acc, covered, hints } = buffers;
        // No face yet: blocks go left to right along the row, so the hints are the same
        // whatever the thread count.
        hints.fill(usize::MAX);
        let u0 = pass.offset / f64::from(self.scene.image.width) - 0.5;
        let x0 = u0 * f64::from(self.scene.image.width) * self.step[0];
        let y = pass.v * f64::from(self.scene.image.height) * self.step[1];
        let (lo, hi) = self.span(x0, y);
        let mut i = lo;
        while i < hi {
            if !(self.traced.is_empty() && self.marched.is_empty()) && crate::limits::work::over_budget() {
                break;
            }
            let lanes = (hi - i).min(8);
            let x_first = x0 + i as f64 * self.step[0];
            let mut block =
                self.block(pass, i, lanes, x_first, y, edges.as_deref_mut().map(|e| (e, i as u32, lanes)));
            if !self.traced.is_empty() && self.may_meet_traced(x_first, y) {
                block = self.traced_block(block, pass, i, lanes, hints);
            }
            if let Some(BlockColour { colour, depth }) = block {
                let hit = depth.simd_lt(f32x8::splat(f32::INFINITY));
                let weight = f32x8::splat(pass.weight);
                let [r, g, b] = colour.map(|c| (c * weight).to_array());
                let cover = hit.select(weight, f32x8::ZERO).to_array();
                for k in 0..lanes {
                    let p = 3 * (i + k);
                    acc[p] += r[k];
                    acc[p + 1] += g[k];
                    acc[p + 2] += b[k];
                    covered[i + k] += cover[k];
                }
            }
            i += 8;
        }
    }

    /// The pixel span [lo, hi) of a row that any object can cover (all of it in perspective
    /// or with objects other than analytic spheres).
    fn span(&self, x0: f64, y: f64) -> (usize, usize) {
        let w = self.scene.image.width as usize;
        let only_spheres = self.traced.is_empty() && self.planes.is_empty() && self.marched.is_empty();
        if !matches!(self.camera.projection, Projection::Orthographic { .. }) || !only_spheres {
            return (0, w);
        }
        let margin = 2.0 * self.step[0];
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for s in &self.spheres {
            let r = f64::from(s.r) + margin;
            if (y - s.c.y).abs() <= r {
                lo = lo.min(s.c.x - r);
                hi = hi.max(s.c.x + r);
            }
        }
        if lo > hi {
            return (0, 0);
        }
        let to_px = |x: f64| ((x - x0) / self.step[0]).clamp(0.0, w as f64);
        (to_px(lo).floor() as usize, (to_px(hi).ceil() as usize).min(w))
    }

    /// The colour of 8 samples at image-plane x (lanes) and y on the analytic spheres and
    /// planes (the first `lanes` of the block of pixels from `first`, in `pass`) and the
    /// mask of lanes that hit (missed lanes are 0), or `None` if all miss.
    /// In coverage mode, lanes near a silhouette are listed in `edges` instead.
    fn block(
        &self,
        pass: Pass,
        first: usize,
        lanes: usize,
        x_first: f64,
        y: f64,
        mut edges: Option<(&mut Vec<u32>, u32, usize)>,
    ) -> Option<BlockColour> {
        let mut best = f32x8::splat(f32::INFINITY);
        let mut colour = [f32x8::ZERO; 3];
        let mut any = false;
        for s in &self.spheres {
            let Some(hit) = self.sphere_hit(s, x_first, y) else { continue };
            if let Some((list, first, lanes)) = edges.as_mut() {
                list_edge_lanes(s, &hit, list, *first, *lanes);
            }
            any |= nearer_take_colour(&s.shader, &hit, &mut colour, &mut best);
        }
        let x = lane_x(x_first, self.step[0]);
        for p in &self.planes {
            let Some(hit) = p.hits(&self.camera, x, y as f32, lanes, &|k| self.ray(pass, first + k)) else {
                continue;
            };
            any |= nearer_take_colour(&p.shader, &hit, &mut colour, &mut best);
        }
        for m in &self.marched {
            let Some(hit) = m.hits(&self.camera, x, y as f32, lanes, &|k| self.ray(pass, first + k)) else {
                continue;
            };
            any |= nearer_take_colour(&m.shader, &hit, &mut colour, &mut best);
        }
        any.then_some(BlockColour { colour, depth: best })
    }

    /// 8 ray–sphere hits of a block.
    fn sphere_hit(&self, s: &SphereF, x_first: f64, y: f64) -> Option<Hit8> {
        match self.camera.projection {
            Projection::Orthographic { .. } => orthographic_hit(s, x_first, y, self.step[0]),
            Projection::Perspective { .. } => perspective_hit(s, lane_x(x_first, self.step[0]), y as f32),
        }
    }

    /// Whether a block's rays (samples at image-plane x_first + k·step, y) may meet a traced
    /// object: whether any passes within the margin of one's bounding sphere.
    fn may_meet_traced(&self, x_first: f64, y: f64) -> bool {
        let x = lane_x(x_first, self.step[0]);
        self.traced_spheres.iter().any(|&(eye, radius)| {
            let (o, d) = self.axes.rays(self.camera.projection, eye, x, y as f32);
            let along = d.dot(&o);
            let perp = o.sub(&d.scale(along));
            perp.dot(&perp).simd_le(f32x8::splat(radius * radius)).any()
        })
    }

    /// Adds the polygonal spheres and heightfields to a block: each lane's ray intersected
    /// as on the f64 path, nearer hits coloured, per-pixel lighting in lanes.
    fn traced_block(
        &self,
        block: Option<BlockColour>,
        pass: Pass,
        first: usize,
        lanes: usize,
        hints: &mut [usize],
    ) -> Option<BlockColour> {
        let none = BlockColour { colour: [f32x8::ZERO; 3], depth: f32x8::splat(f32::INFINITY) };
        let mut b = block.unwrap_or(none);
        // The analytic objects' depths, and per lane the nearest traced hit so far (the first
        // of equals, as on the f64 path) where it is nearer than those.
        let analytic = b.depth.to_array();
        let mut depth = analytic;
        let mut nearest = [f64::INFINITY; 8];
        let mut owner = [usize::MAX; 8];
        let mut points = [LanePoint::default(); 8];
        let mut rgb = b.colour.map(|c| c.to_array());
        let rays: [Ray; 8] = std::array::from_fn(|k| self.ray(pass, first + k.min(lanes - 1)));
        for ((o, traced), hint) in self.traced.iter().enumerate().zip(hints) {
            traced.hits(&rays, lanes, hint, &mut |k, hit| {
                if hit.t >= nearest[k] || hit.t as f32 >= analytic[k] {
                    return;
                }
                (nearest[k], depth[k]) = (hit.t, hit.t as f32);
                match traced.colour(&hit, &self.camera) {
                    LaneColour::Done(c) => {
                        (rgb[0][k], rgb[1][k], rgb[2][k]) = (c[0], c[1], c[2]);
                        owner[k] = usize::MAX;
                    }
                    LaneColour::Shade(p) => (owner[k], points[k]) = (o, p),
                }
            });
        }
        self.shade_owned(&owner, &points, &mut rgb);
        b.colour = rgb.map(f32x8::new);
        b.depth = f32x8::new(depth);
        depth.iter().any(|d| d.is_finite()).then_some(b)
    }

    /// Shades the lanes each traced object owns, one call per object.
    fn shade_owned(&self, owner: &[usize; 8], points: &[LanePoint; 8], rgb: &mut [[f32; 8]; 3]) {
        for (o, traced) in self.traced.iter().enumerate() {
            if !owner.contains(&o) {
                continue;
            }
            let c = traced.shade(points).map(|c| c.to_array());
            for k in (0..8).filter(|&k| owner[k] == o) {
                (rgb[0][k], rgb[1][k], rgb[2][k]) = (c[0][k], c[1][k], c[2][k]);
            }
        }
    }

    /// The f64 path's ray for pixel `i` of this pass: [`Camera::ray`]'s arithmetic, with the
    /// image plane's height (a tangent in perspective) computed once per image.
    fn ray(&self, pass: Pass, i: usize) -> Ray {
        let s = self.scene.image;
        let u = (i as f64 + pass.offset) / f64::from(s.width) - 0.5;
        let (cam, h, aspect) = (&self.camera, self.plane_height, f64::from(s.width) / f64::from(s.height));
        match cam.projection {
            Projection::Orthographic { .. } => Ray {
                origin: cam.eye + (u * aspect * h) * cam.right + (pass.v * h) * cam.up,
                dir: cam.forward,
            },
            Projection::Perspective { .. } => {
                let d = cam.forward + (u * aspect * h) * cam.right + (pass.v * h) * cam.up;
                Ray { origin: cam.eye, dir: d.normalize() }
            }
        }
    }

    /// Adds the background's share, clamps and encodes a row; pixels no sample hit are the
    /// background's bytes exactly.
    fn encode_row(&self, acc: &[f32], covered: &[f32], out: &mut [u8]) {
        let encoding = self.scene.image.encoding;
        let lut = (self.options.encode == EncodeMethod::Lut && encoding == Encoding::Srgb).then(srgb_lut);
        let transparent = self.scene.image.transparent;
        for (i, px) in out.chunks_exact_mut(4).enumerate() {
            if covered[i] == 0.0 {
                px.copy_from_slice(if transparent { &[0; 4] } else { &self.background_bytes });
                continue;
            }
            if transparent {
                // Straight colour over the share covered, then premultiplied.
                let level = |x: f32| match lut {
                    Some(t) => t.encode(x),
                    None => encode_channel(f64::from(x), encoding),
                };
                let a = covered[i].min(1.0);
                let straight = [0, 1, 2].map(|ch| level(acc[3 * i + ch] / a));
                px.copy_from_slice(&super::premultiplied(straight, f64::from(a)));
                continue;
            }
            let rest = (1.0 - covered[i]).max(0.0);
            for ch in 0..3 {
                let x = acc[3 * i + ch] + rest * self.background[ch];
                px[ch] = match lut {
                    Some(t) => t.encode(x),
                    None => encode_channel(f64::from(x), encoding),
                };
            }
            px[3] = 255;
        }
    }
}

/// The lanes of `hit` nearer than `best` take `shader`'s colour there and their depth;
/// whether any did.
fn nearer_take_colour(shader: &Shader, hit: &Hit8, colour: &mut [f32x8; 3], best: &mut f32x8) -> bool {
    let mask = hit.mask & hit.depth.simd_lt(*best);
    if mask.none() {
        return false;
    }
    let c = shader.shade(&hit.N, &hit.P, &hit.V);
    for ch in 0..3 {
        colour[ch] = mask.select(c[ch], colour[ch]);
    }
    *best = mask.select(hit.depth, *best);
    true
}

/// Coverage mode: lists the lanes of a block within half a pixel diagonal of a sphere's
/// outline, (r − h)² ≤ d² ≤ (r + h)², that are pixels of the row (the last block may be short).
fn list_edge_lanes(s: &SphereF, hit: &Hit8, list: &mut Vec<u32>, first: u32, lanes: usize) {
    let band = hit.d2.simd_ge(f32x8::splat(s.band[0])) & hit.d2.simd_le(f32x8::splat(s.band[1]));
    let mut bits = band.to_bitmask() & ((1u32 << lanes) - 1);
    while bits != 0 {
        list.push(first + bits.trailing_zeros());
        bits &= bits - 1;
    }
}

/// A world vector in the camera's axes (right, up, back): the frame of analytic spheres and
/// planes in lanes.
fn camera_axes(camera: &Camera, v: DVec3) -> DVec3 {
    DVec3::new(v.dot(camera.right), v.dot(camera.up), -v.dot(camera.forward))
}

/// The heightfield of an object that is a plane near enough the eye for f32 lanes
/// ([`plane::near_enough`]); other planes are traced in f64.
fn plane_in_lanes<'o>(
    camera: &Camera,
    o: &'o crate::scene::Object,
) -> Option<&'o crate::surface::Heightfield> {
    match &o.surface {
        Surface::Heightfield(h)
            if matches!(h.kind(), crate::surface::HeightKind::Plane) && plane::near_enough(camera, o, h) =>
        {
            Some(h)
        }
        _ => None,
    }
}

/// A bumps, waves or heightmap heightfield marched in f32 lanes ([`MarchF::new`] says which).
fn march_in_lanes<'a>(
    scene: &'a Scene,
    o: &'a crate::scene::Object,
    pow: PowMethod,
    plane_size: f64,
) -> Option<MarchF<'a>> {
    match &o.surface {
        Surface::Heightfield(h) => MarchF::new(scene, o, h, pow, plane_size),
        _ => None,
    }
}

/// Whether an object is an analytic sphere.
fn is_sphere(o: &crate::scene::Object) -> bool {
    matches!(o.surface, Surface::Sphere(_))
}

/// The scene's analytic spheres in their frames; `half_diag` is half a pixel's diagonal on
/// the image plane (coverage mode's edge band).
fn sphere_frames(scene: &Scene, half_diag: f64, options: FastOptions) -> Vec<SphereF<'_>> {
    let frame = |o| match o {
        &crate::scene::Object { surface: Surface::Sphere(s), ref material, .. } => {
            Some(sphere_f(scene, s.center, s.radius, material, half_diag, options))
        }
        _ => None,
    };
    scene.objects.iter().filter_map(frame).collect()
}

/// A sphere in its frame: centred on it, with the camera's axes (right, up, back).
fn sphere_f<'a>(
    scene: &Scene,
    center: DVec3,
    radius: f64,
    m: &'a Material,
    half_diag: f64,
    options: FastOptions,
) -> SphereF<'a> {
    let camera = scene.camera;
    let axes = |v: DVec3| camera_axes(&camera, v);
    let (lo, hi) = ((radius - half_diag).max(0.0), radius + half_diag);
    SphereF {
        c: axes(center - camera.eye),
        r: radius as f32,
        shader: Shader::new(scene, &axes, center, m, options.pow),
        band: [(lo * lo) as f32, (hi * hi) as f32],
        center,
        radius,
        material: m,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::sample_uv;
    use crate::scene::ImageSettings;
    use crate::testutil::{bare_scene, object};

    #[test]
    fn one_rule_per_kind_sends_huge_heightfields_to_the_f64_path() {
        use crate::surface::{HeightKind, Heightfield};
        let camera = Camera::look_at(
            DVec3::new(0.0, -5.0, 3.0),
            DVec3::ZERO,
            DVec3::Z,
            Projection::Perspective { fov_y: 0.8 },
        )
        .unwrap();
        let field = |half: f64| {
            let (lo, hi) = (glam::DVec2::splat(-half), glam::DVec2::splat(half));
            object(Surface::Heightfield(Heightfield::new(HeightKind::Plane, 0.0, lo, hi)))
        };
        let scene = |half| bare_scene(camera, ImageSettings::default(), vec![field(half)]);
        assert!(supports(&scene(200.0)));
        assert!(!supports(&scene(1e5)));
    }

    #[test]
    fn rays_are_the_f64_paths_bit_for_bit() {
        for projection in
            [Projection::Orthographic { view_height: 2.7 }, Projection::Perspective { fov_y: 0.9 }]
        {
            let camera =
                Camera::look_at(DVec3::new(0.3, -4.0, 2.5), DVec3::ZERO, DVec3::Z, projection).unwrap();
            let image = ImageSettings { width: 37, height: 23, samples: 3, ..ImageSettings::default() };
            let scene = bare_scene(camera, image, Vec::new());
            let plan = Plan::new(&scene, FastOptions::default());
            for (i, j, k, l) in [(0, 0, 0, 0), (36, 22, 2, 2), (17, 5, 1, 0), (3, 19, 0, 2)] {
                let n = f64::from(image.samples);
                let v = 0.5 - (f64::from(j) + (f64::from(l) + 0.5) / n) / f64::from(image.height);
                let pass = Pass { offset: (f64::from(k) + 0.5) / n, v, weight: 1.0 };
                let (u, v) = sample_uv(i, j, k, l, image.samples, image.width, image.height);
                let want = camera.ray(u, v, f64::from(image.width) / f64::from(image.height));
                assert_eq!(plan.ray(pass, i as usize), want, "pixel ({i}, {j}) sample ({k}, {l})");
            }
        }
    }

    /// The bounding-sphere test never drops a block with a lane that meets a traced
    /// object (polygonal spheres near the view's edges and far off, a far heightfield),
    /// under both projections, and drops most blocks that miss.
    #[test]
    fn blocks_that_skip_traced_objects_miss_them() {
        use crate::surface::{Bump, HeightKind, Heightfield, PolySphere, Sphere};
        let poly = |x: f64, y: f64, z: f64, r: f64| {
            let sphere = Sphere { center: DVec3::new(x, y, z), radius: r };
            object(Surface::Polygonal(PolySphere::new(sphere, 12, 6)))
        };
        let bump = Bump { center: glam::DVec2::ZERO, height: 0.3, width: 0.5 };
        let (lo, hi) = (glam::DVec2::new(-40.0, 590.0), glam::DVec2::new(-39.0, 591.0));
        let far_field =
            object(Surface::Heightfield(Heightfield::new(HeightKind::Bumps(vec![bump]), 0.0, lo, hi)));
        let (mut skipped, mut blocks) = (0, 0);
        for projection in
            [Projection::Perspective { fov_y: 0.9 }, Projection::Orthographic { view_height: 4.0 }]
        {
            let camera =
                Camera::look_at(DVec3::new(0.0, -6.0, 1.0), DVec3::ZERO, DVec3::Z, projection).unwrap();
            let image = ImageSettings { width: 200, height: 120, samples: 1, ..ImageSettings::default() };
            let objects = vec![
                poly(0.0, 0.0, 0.0, 0.7),
                poly(2.4, 1.0, 1.2, 0.5),
                poly(-0.3, 40.0, 3.0, 2.0),
                far_field.clone(),
            ];
            let scene = bare_scene(camera, image, objects);
            let plan = Plan::new(&scene, FastOptions::default());
            assert_eq!(plan.traced.len(), 4, "all four are traced");
            for j in 0..image.height {
                let v = 0.5 - (f64::from(j) + 0.5) / f64::from(image.height);
                let pass = Pass { offset: 0.5, v, weight: 1.0 };
                let u0 = pass.offset / f64::from(image.width) - 0.5;
                let x0 = u0 * f64::from(image.width) * plan.step[0];
                let y = pass.v * f64::from(image.height) * plan.step[1];
                for i in (0..image.width as usize).step_by(8) {
                    blocks += 1;
                    if plan.may_meet_traced(x0 + i as f64 * plan.step[0], y) {
                        continue;
                    }
                    skipped += 1;
                    for k in i..(i + 8).min(image.width as usize) {
                        let ray = plan.ray(pass, k);
                        for o in &scene.objects {
                            assert!(o.surface.intersect(&ray).is_none(), "pixel ({k}, {j}) {projection:?}");
                        }
                    }
                }
            }
        }
        assert!(skipped * 2 > blocks, "{skipped} of {blocks} blocks skipped");
    }
}
