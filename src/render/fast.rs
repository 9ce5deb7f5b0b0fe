//! The fast path for scenes made only of analytic spheres: the same model in f32, eight
//! pixels at a time (`wide::f32x8`), specialised to the scene's lights and terms, rows in
//! parallel, no allocation inside a row.
//!
//! Each sphere is shaded in a frame centred on it with the camera's axes (right, up, back),
//! so positions stay small whatever the distances in the scene (a unit sphere 10⁶ units
//! away keeps full f32 precision). Lights are moved into each sphere's frame once per
//! image, in f64. Work the scene does not use is skipped per 8-pixel block: no specular
//! factor where k_s = 0, no attenuation where a1 = a2 = 0, no cone test without spots, and
//! a row only visits the pixel span a sphere can cover.
//!
//! The measured error of each choice here (f32, the pow and sRGB methods) against the f64
//! reference is printed by `phongfig bench`.
#![allow(non_snake_case)] // N, L, V, H as in the lecture.

use super::coverage::disc_rect_area;
use crate::camera::{Camera, Projection};
use crate::color::{Encoding, encode_channel};
use crate::lighting::{Emitter, Lighting, Material, SpecularModel, shade};
use crate::scene::{Antialias, Scene};
use crate::surface::Surface;
use glam::DVec3;
use rayon::prelude::*;
use std::sync::OnceLock;
use wide::bytemuck::cast;
use wide::{f32x8, i32x8};

/// How x^α is computed for the specular factor and the spot falloff.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PowMethod {
    /// `f32::powf` lane by lane (libm): exact to ½ ulp, not vectorised.
    Libm,
    /// `wide`'s vectorised powf (Cephes-style, about 1 ulp).
    Simd,
    /// exp2(α·log2 x) with short polynomials: |error of log2| < 4e-8, of exp2 < 2e-7 relative.
    Fast,
}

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

/// Whether the fast path renders `scene`: every object an analytic sphere. Values need no
/// check here: [`Scene::validate`], which every render runs first, keeps them within the
/// f32-safe range of [`crate::limits`].
#[must_use]
pub fn supports(scene: &Scene) -> bool {
    scene.objects.iter().all(|o| matches!(o.surface, Surface::Sphere(_)))
}

/// Renders a scene of analytic spheres into RGBA8 bytes (opaque, row-major).
/// Precondition: [`supports`] is true and the scene passed [`Scene::validate`].
#[must_use]
pub fn render_rgba(scene: &Scene, options: FastOptions) -> Vec<u8> {
    let plan = Plan::new(scene, options);
    let w = scene.image.width as usize;
    let mut data = vec![0u8; w * scene.image.height as usize * 4];
    data.par_chunks_mut(w * 4).enumerate().for_each(|(j, out)| plan.row(j as u32, out));
    data
}

/// A sphere in its own frame, with the lights moved into it.
struct SphereF {
    /// Centre relative to the eye, in camera axes (right, up, back), f64.
    c: DVec3,
    r: f32,
    /// k_e + k_a·I_a.
    base: [f32; 3],
    k_d: [f32; 3],
    k_s: [f32; 3],
    alpha: f32,
    lights: Vec<LightF>,
    /// Coverage mode: the squared distances from the axis between which a pixel centre is
    /// near enough the outline for the pixel to be crossed by it, (r ∓ half a diagonal)².
    band: [f32; 2],
    /// The f64 originals, for coverage-mode edge pixels.
    center: DVec3,
    radius: f64,
    material: Material,
}

struct LightF {
    I: [f32; 3],
    source: SourceF,
}

enum SourceF {
    /// Unit L.
    Directional { L: [f32; 3] },
    /// Position relative to the sphere's centre.
    Local { pos: [f32; 3], atten: AttenF, spot: Option<SpotF> },
}

enum AttenF {
    /// 1/a0.
    Constant(f32),
    Quadratic {
        a0: f32,
        a1: f32,
        a2: f32,
    },
}

struct SpotF {
    D: [f32; 3],
    one_minus_cos_outer: f32,
    focus: f32,
}

/// Everything per image: the frame, spheres, options.
struct Plan<'a> {
    scene: &'a Scene,
    camera: Camera,
    spheres: Vec<SphereF>,
    options: FastOptions,
    background: [f32; 3],
    background_bytes: [u8; 4],
    /// Image-plane size of a pixel (orthographic: world units; perspective: tan units).
    step: [f64; 2],
}

impl<'a> Plan<'a> {
    fn new(scene: &'a Scene, options: FastOptions) -> Plan<'a> {
        let camera = scene.camera;
        let (w, h) = (f64::from(scene.image.width), f64::from(scene.image.height));
        let plane_h = camera.projection.plane_height();
        let step = [plane_h * (w / h) / w, plane_h / h];
        let frame = |v: DVec3| DVec3::new(v.dot(camera.right), v.dot(camera.up), -v.dot(camera.forward));
        let half_diag = 0.5 * step[0].hypot(step[1]) * 1.0001;
        let spheres = scene
            .objects
            .iter()
            .filter_map(|o| match o.surface {
                Surface::Sphere(s) => {
                    let mut f = sphere_f(scene, &frame, s.center, s.radius, &o.material);
                    let (lo, hi) = ((s.radius - half_diag).max(0.0), s.radius + half_diag);
                    f.band = [(lo * lo) as f32, (hi * hi) as f32];
                    Some(f)
                }
                _ => None,
            })
            .collect();
        let bg = scene.background;
        let background = [bg.x as f32, bg.y as f32, bg.z as f32];
        let mut background_bytes = [255u8; 4];
        for c in 0..3 {
            background_bytes[c] = encode_channel(bg[c], scene.image.encoding);
        }
        Plan { scene, camera, spheres, options, background, background_bytes, step }
    }

    /// One row: sample, shade, accumulate in linear f32, then encode.
    fn row(&self, j: u32, out: &mut [u8]) {
        let s = self.scene.image;
        let w = s.width as usize;
        let n = s.samples;
        let mut acc = vec![0f32; 3 * w];
        // The share of each pixel's samples that hit a sphere; the rest is background.
        let mut covered = vec![0f32; w];
        let mut edges: Vec<u32> = Vec::new();
        let coverage = s.antialias == Antialias::Coverage;
        let weight = 1.0 / (n * n) as f32;
        for l in 0..n {
            let v = 0.5 - (f64::from(j) + (f64::from(l) + 0.5) / f64::from(n)) / f64::from(s.height);
            for k in 0..n {
                let u0 = (f64::from(k) + 0.5) / f64::from(n) / f64::from(s.width) - 0.5;
                self.sample_row(u0, v, weight, &mut acc, &mut covered, coverage.then_some(&mut edges));
            }
        }
        if coverage {
            edges.sort_unstable();
            edges.dedup();
            for &i in &edges {
                let c = self.edge_pixel(i, j);
                acc[3 * i as usize..3 * i as usize + 3]
                    .copy_from_slice(&[c.x as f32, c.y as f32, c.z as f32]);
                covered[i as usize] = 1.0;
            }
        }
        self.encode_row(&acc, &covered, out);
    }

    /// Adds one sample per pixel of the row (image-plane u of pixel 0's sample is `u0`).
    fn sample_row(
        &self,
        u0: f64,
        v: f64,
        weight: f32,
        acc: &mut [f32],
        covered: &mut [f32],
        mut edges: Option<&mut Vec<u32>>,
    ) {
        let x0 = u0 * f64::from(self.scene.image.width) * self.step[0];
        let y = v * f64::from(self.scene.image.height) * self.step[1];
        let (lo, hi) = self.span(x0, y);
        let mut i = lo;
        while i < hi {
            let lanes = (hi - i).min(8);
            let x_first = x0 + i as f64 * self.step[0];
            let block = self.block(x_first, y, edges.as_deref_mut().map(|e| (e, i as u32, lanes)));
            if let Some((colour, hit)) = block {
                let [r, g, b] = colour.map(|c| (c * f32x8::splat(weight)).to_array());
                let cover = hit.select(f32x8::splat(weight), f32x8::ZERO).to_array();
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

    /// The pixel span [lo, hi) of a row that any sphere can cover (all of it in perspective).
    fn span(&self, x0: f64, y: f64) -> (usize, usize) {
        let w = self.scene.image.width as usize;
        if !matches!(self.camera.projection, Projection::Orthographic { .. }) {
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

    /// The colour of 8 samples at image-plane x (lanes) and y and the mask of lanes that hit
    /// (missed lanes are 0), or `None` if all miss.
    /// In coverage mode, lanes near a silhouette are listed in `edges` instead.
    fn block(
        &self,
        x_first: f64,
        y: f64,
        mut edges: Option<(&mut Vec<u32>, u32, usize)>,
    ) -> Option<([f32x8; 3], f32x8)> {
        let mut best = f32x8::splat(f32::INFINITY);
        let mut colour = [f32x8::ZERO; 3];
        let mut any = false;
        for s in &self.spheres {
            let hit = match self.camera.projection {
                Projection::Orthographic { .. } => orthographic_hit(s, x_first, y, self.step[0]),
                Projection::Perspective { .. } => {
                    let x = f32x8::splat(x_first as f32) + LANES * f32x8::splat(self.step[0] as f32);
                    perspective_hit(s, x, y as f32)
                }
            };
            let Some(hit) = hit else { continue };
            if let Some((list, first, lanes)) = edges.as_mut() {
                // Within half a pixel diagonal of the outline: (r − h)² ≤ d² ≤ (r + h)²; only
                // the lanes that are pixels of the row (the last block may be short).
                let band = hit.d2.simd_ge(f32x8::splat(s.band[0])) & hit.d2.simd_le(f32x8::splat(s.band[1]));
                let mut bits = band.to_bitmask() & ((1u32 << *lanes) - 1);
                while bits != 0 {
                    list.push(*first + bits.trailing_zeros());
                    bits &= bits - 1;
                }
            }
            let mask = hit.mask & hit.depth.simd_lt(best);
            if mask.none() {
                continue;
            }
            any = true;
            let c = self.shade_lanes(s, &hit);
            for ch in 0..3 {
                colour[ch] = mask.select(c[ch], colour[ch]);
            }
            best = mask.select(hit.depth, best);
        }
        any.then_some((colour, best.simd_lt(f32x8::splat(f32::INFINITY))))
    }

    /// The model's total at 8 points of one sphere.
    fn shade_lanes(&self, s: &SphereF, hit: &Hit8) -> [f32x8; 3] {
        let (N, P, V) = (&hit.N, &hit.P, &hit.V);
        let zero = f32x8::ZERO;
        let mut diffuse = [zero; 3];
        let mut specular = [zero; 3];
        let has_diffuse = s.k_d != [0.0; 3];
        let has_specular = s.k_s != [0.0; 3];
        if has_diffuse || has_specular {
            for light in &s.lights {
                let (L, factor) = match &light.source {
                    SourceF::Directional { L } => (V3::splat(*L), None),
                    SourceF::Local { pos, atten, spot } => {
                        let to = V3::splat(*pos).sub(P);
                        let d2 = to.dot(&to);
                        let d = d2.sqrt();
                        let L = to.scale(f32x8::ONE / d);
                        let mut f = match atten {
                            AttenF::Constant(f) => f32x8::splat(*f),
                            AttenF::Quadratic { a0, a1, a2 } => {
                                f32x8::ONE
                                    / (f32x8::splat(*a0) + f32x8::splat(*a1) * d + f32x8::splat(*a2) * d2)
                            }
                        };
                        if let Some(spot) = spot {
                            // 1 − cos θ = ½|u − D|², u = −L.
                            let u_minus_d = L.scale(f32x8::splat(-1.0)).sub(&V3::splat(spot.D));
                            let omc = f32x8::splat(0.5) * u_minus_d.dot(&u_minus_d);
                            let inside = omc.simd_lt(f32x8::splat(spot.one_minus_cos_outer));
                            let cos = (f32x8::ONE - omc).max(zero);
                            f = inside.select(f * pow8(cos, spot.focus, self.options.pow), zero);
                        }
                        // A light exactly at the point contributes nothing.
                        f = d2.simd_gt(zero).select(f, zero);
                        (L, Some(f))
                    }
                };
                let ndl = N.dot(&L);
                let lit = ndl.simd_gt(zero);
                if lit.none() {
                    continue;
                }
                let f = factor.unwrap_or(f32x8::ONE);
                let fd = lit.select(f * ndl, zero);
                let fs =
                    if has_specular { lit.select(f * self.specular(N, &L, V, s.alpha), zero) } else { zero };
                for ch in 0..3 {
                    let I = f32x8::splat(light.I[ch]);
                    diffuse[ch] += fd * I;
                    specular[ch] += fs * I;
                }
            }
        }
        std::array::from_fn(|ch| {
            f32x8::splat(s.base[ch])
                + f32x8::splat(s.k_d[ch]) * diffuse[ch]
                + f32x8::splat(s.k_s[ch]) * specular[ch]
        })
    }

    /// S for the scene's model: max(0, N·H)^α (0 where L + V = 0) or max(0, R·V)^α.
    fn specular(&self, N: &V3, L: &V3, V: &V3, alpha: f32) -> f32x8 {
        let zero = f32x8::ZERO;
        match self.scene.model {
            SpecularModel::BlinnPhong => {
                let h = L.add(V);
                let len2 = h.dot(&h);
                let ndh = N.dot(&h) / len2.sqrt();
                let s = pow8(ndh.max(zero), alpha, self.options.pow);
                len2.simd_gt(zero).select(s, zero)
            }
            SpecularModel::Phong => {
                let ndl = N.dot(L);
                let R = N.scale(f32x8::splat(2.0) * ndl).sub(L);
                pow8(R.dot(V).max(zero), alpha, self.options.pow)
            }
        }
    }

    /// Coverage mode: an edge pixel composited from each sphere's exact coverage and its
    /// shading averaged over the 4 × 4 sub-samples inside its disc, in f64.
    fn edge_pixel(&self, i: u32, j: u32) -> DVec3 {
        let (sx, sy) = (self.step[0], self.step[1]);
        let (w, h) = (f64::from(self.scene.image.width), f64::from(self.scene.image.height));
        // Pixel rectangle on the image plane (y up).
        let x0 = (f64::from(i) - 0.5 * w) * sx;
        let y1 = (0.5 * h - f64::from(j)) * sy;
        let lighting = self.scene.lighting();
        let mut layers: Vec<(f64, f64, DVec3)> = Vec::new();
        for s in &self.spheres {
            let (cx, cy, r) = (s.c.x / sx, s.c.y / sy, s.radius / sx);
            let (px0, py0) = (x0 / sx, (y1 - sy) / sy);
            let cov = disc_rect_area(cx, cy, r, px0, px0 + 1.0, py0, py0 + 1.0);
            if cov <= 0.0 {
                continue;
            }
            let (mut sum, mut depth, mut count) = (DVec3::ZERO, 0.0, 0);
            for q in 0..16 {
                let (a, b) = (f64::from(q % 4) + 0.5, f64::from(q / 4) + 0.5);
                let (px, py) = (px0 + a / 4.0, py0 + 1.0 - b / 4.0);
                if let Some((c, d)) = self.shade_exact(s, (px - cx) * sx, (py - cy) * sy, &lighting) {
                    (sum, depth, count) = (sum + c, depth + d, count + 1);
                }
            }
            if count == 0 {
                // No sub-sample inside: the disc point nearest the pixel centre.
                let (dx, dy) = (px0 + 0.5 - cx, py0 + 0.5 - cy);
                let k = (r * (1.0 - 1e-9)) / dx.hypot(dy).max(f64::MIN_POSITIVE);
                let Some((c, d)) = self.shade_exact(s, dx * k * sx, dy * k * sy, &lighting) else { continue };
                (sum, depth, count) = (c, d, 1);
            }
            // Layers are ordered by their depth here, not by the spheres' nearest points.
            let n = f64::from(count);
            layers.push((depth / n, cov, sum / n));
        }
        layers.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (mut colour, mut left) = (DVec3::ZERO, 1.0);
        for (_, cov, c) in layers {
            colour += left * cov * c;
            left *= 1.0 - cov;
        }
        colour + left * self.scene.background
    }

    /// The f64 model and the hit's depth (along the view, from the image plane) at offset
    /// (dx, dy) from a sphere's centre on the image plane, if the sample hits it in front of
    /// the image plane (the far side when the eye is inside).
    fn shade_exact(&self, s: &SphereF, dx: f64, dy: f64, lighting: &Lighting) -> Option<(DVec3, f64)> {
        let z2 = s.radius * s.radius - dx * dx - dy * dy;
        if z2 < 0.0 {
            return None;
        }
        let cam = &self.camera;
        let centre = -s.c.z;
        let z = if centre - z2.sqrt() > 0.0 { z2.sqrt() } else { -z2.sqrt() };
        if centre - z <= 0.0 {
            return None;
        }
        let offset = dx * cam.right + dy * cam.up - z * cam.forward;
        let N = offset / s.radius;
        let colour = shade(s.center + offset, N.normalize(), -cam.forward, &s.material, lighting).total();
        Some((colour, centre - z))
    }

    /// Adds the background's share, clamps and encodes a row; pixels no sample hit are the
    /// background's bytes exactly.
    fn encode_row(&self, acc: &[f32], covered: &[f32], out: &mut [u8]) {
        let encoding = self.scene.image.encoding;
        let lut = (self.options.encode == EncodeMethod::Lut && encoding == Encoding::Srgb).then(srgb_lut);
        for (i, px) in out.chunks_exact_mut(4).enumerate() {
            if covered[i] == 0.0 {
                px.copy_from_slice(&self.background_bytes);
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

fn sphere_f(
    scene: &Scene,
    frame: &impl Fn(DVec3) -> DVec3,
    center: DVec3,
    radius: f64,
    m: &Material,
) -> SphereF {
    let f3 = |v: DVec3| [v.x as f32, v.y as f32, v.z as f32];
    let c = frame(center - scene.camera.eye);
    let lights = scene
        .lights
        .iter()
        .map(|l| {
            let source = match l.emitter {
                Emitter::Directional { direction } => SourceF::Directional { L: f3(frame(-direction)) },
                Emitter::Point { position, attenuation } | Emitter::Spot { position, attenuation, .. } => {
                    let atten = if attenuation.is_constant() {
                        AttenF::Constant((1.0 / attenuation.a0) as f32)
                    } else {
                        AttenF::Quadratic {
                            a0: attenuation.a0 as f32,
                            a1: attenuation.a1 as f32,
                            a2: attenuation.a2 as f32,
                        }
                    };
                    let spot = match l.emitter {
                        Emitter::Spot { cone, .. } => Some(SpotF {
                            D: f3(frame(cone.axis())),
                            one_minus_cos_outer: cone.one_minus_cos_outer() as f32,
                            focus: cone.focus() as f32,
                        }),
                        _ => None,
                    };
                    SourceF::Local { pos: f3(frame(position - center)), atten, spot }
                }
            };
            LightF { I: f3(l.intensity), source }
        })
        .collect();
    SphereF {
        c,
        r: radius as f32,
        base: f3(m.k_e + m.k_a * scene.ambient),
        k_d: f3(m.k_d),
        k_s: f3(m.k_s),
        alpha: m.alpha as f32,
        lights,
        band: [0.0, 0.0],
        center,
        radius,
        material: *m,
    }
}

/// 0, 1, …, 7: the lane index.
const LANES: f32x8 = f32x8::new([0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);

/// Eight 3-vectors, one per lane.
#[derive(Clone, Copy)]
struct V3 {
    x: f32x8,
    y: f32x8,
    z: f32x8,
}

impl V3 {
    fn splat(v: [f32; 3]) -> V3 {
        V3 { x: f32x8::splat(v[0]), y: f32x8::splat(v[1]), z: f32x8::splat(v[2]) }
    }
    fn dot(&self, o: &V3) -> f32x8 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    fn add(&self, o: &V3) -> V3 {
        V3 { x: self.x + o.x, y: self.y + o.y, z: self.z + o.z }
    }
    fn sub(&self, o: &V3) -> V3 {
        V3 { x: self.x - o.x, y: self.y - o.y, z: self.z - o.z }
    }
    fn scale(&self, k: f32x8) -> V3 {
        V3 { x: self.x * k, y: self.y * k, z: self.z * k }
    }
}

/// Eight ray–sphere hits in the sphere's frame.
struct Hit8 {
    mask: f32x8,
    depth: f32x8,
    /// Squared distance of the sample from the sphere's axis on the image plane
    /// (orthographic; coverage mode uses it).
    d2: f32x8,
    N: V3,
    P: V3,
    V: V3,
}

/// Orthographic: the sample at image-plane (x, y) hits where (x − c_x)² + (y − c_y)² ≤ r²,
/// at the near crossing if it is in front of the image plane, else at the far one (the eye
/// inside the sphere), as [`crate::surface::Sphere::intersect`] does.
fn orthographic_hit(s: &SphereF, x_first: f64, y: f64, step: f64) -> Option<Hit8> {
    let dy = (y - s.c.y) as f32;
    let r = s.r;
    if dy.abs() > r * 1.0001 + step as f32 * 2.0 {
        return None;
    }
    // dx relative to the centre, from f64 so that far-off centres lose nothing.
    let dx = f32x8::splat((x_first - s.c.x) as f32) + LANES * f32x8::splat(step as f32);
    let dy = f32x8::splat(dy);
    let d2 = dx * dx + dy * dy;
    let r2 = f32x8::splat(r * r);
    let z = (r2 - d2).max(f32x8::ZERO).sqrt();
    // Distances along the view from the image plane to the near and far crossings.
    let centre = f32x8::splat(-s.c.z as f32);
    let near = centre - z;
    // No early return when no lane hits: coverage mode needs d² of lanes just outside.
    let (mask, depth, z) = if -s.c.z > s.radius {
        // The whole sphere is in front of the image plane: the near crossing, always.
        (d2.simd_le(r2), near, z)
    } else {
        let far = centre + z;
        let front = near.simd_gt(f32x8::ZERO);
        (d2.simd_le(r2) & (front | far.simd_gt(f32x8::ZERO)), front.select(near, far), front.select(z, -z))
    };
    let inv_r = f32x8::splat(1.0 / r);
    let N = V3 { x: dx * inv_r, y: dy * inv_r, z: z * inv_r };
    let P = V3 { x: dx, y: dy, z };
    Some(Hit8 { mask, depth, d2, N, P, V: V3::splat([0.0, 0.0, 1.0]) })
}

/// Perspective: rays from the eye through image-plane (x, y) at unit distance, the stable
/// quadratic (disc = r² − |perp|²) in the sphere's frame; the near crossing if it is in
/// front of the eye, else the far one.
fn perspective_hit(s: &SphereF, x: f32x8, y: f32) -> Option<Hit8> {
    let y = f32x8::splat(y);
    let len = (x * x + y * y + f32x8::ONE).sqrt();
    let inv = f32x8::ONE / len;
    let d = V3 { x: x * inv, y: y * inv, z: -inv };
    let oc = V3::splat([-s.c.x as f32, -s.c.y as f32, -s.c.z as f32]);
    let b = d.dot(&oc);
    let perp = oc.sub(&d.scale(b));
    let r2 = f32x8::splat(s.r * s.r);
    let p2 = perp.dot(&perp);
    let disc = r2 - p2;
    let sq = disc.max(f32x8::ZERO).sqrt();
    let (near, far) = (-b - sq, -b + sq);
    let front = near.simd_gt(f32x8::ZERO);
    let mask = disc.simd_ge(f32x8::ZERO) & (front | far.simd_gt(f32x8::ZERO));
    if mask.none() {
        return None;
    }
    let sq = front.select(sq, -sq);
    let P = perp.sub(&d.scale(sq));
    let N = P.scale(f32x8::splat(1.0 / s.r));
    let V = d.scale(f32x8::splat(-1.0));
    Some(Hit8 { mask, depth: front.select(near, far), d2: p2, N, P, V })
}

/// x^α for x ≥ 0 with 0^0 = 1, by the chosen method.
fn pow8(x: f32x8, alpha: f32, method: PowMethod) -> f32x8 {
    if alpha == 0.0 {
        return f32x8::ONE;
    }
    if alpha == 1.0 {
        return x;
    }
    match method {
        PowMethod::Libm => f32x8::new(x.to_array().map(|v| v.powf(alpha))),
        PowMethod::Simd => x.powf_simd(f32x8::splat(alpha)),
        PowMethod::Fast => {
            let y = fast_exp2(fast_log2(x) * f32x8::splat(alpha));
            x.simd_gt(f32x8::ZERO).select(y, f32x8::ZERO)
        }
    }
}

/// log2 x for x > 0 (normal): exponent + 2/ln 2·atanh((m − 1)/(m + 1)) with m ∈ [√½, √2),
/// the series to t⁷ (|t| ≤ 0.1716): |error| < 4e-8.
fn fast_log2(x: f32x8) -> f32x8 {
    // Split x = 2^e · m with m ∈ [√½, √2): shift the mantissa's range by half an octave.
    let bits = cast::<f32x8, i32x8>(x) + i32x8::splat(0x004a_fb0d);
    let e = f32x8::from_i32x8((bits >> 23) - i32x8::splat(127));
    let m: f32x8 = cast((bits & i32x8::splat(0x007f_ffff)) + i32x8::splat(0x3f35_04f3));
    let t = (m - f32x8::ONE) / (m + f32x8::ONE);
    let t2 = t * t;
    let p = f32x8::splat(0.412_198_57) * t2 + f32x8::splat(0.577_078_04);
    let p = p * t2 + f32x8::splat(0.961_796_7);
    let p = p * t2 + f32x8::splat(2.885_39);
    e + t * p
}

/// 2^y: round y to n, 2^(y − n) by Cephes' degree-6 polynomial on [−½, ½] (2e-7 relative),
/// times 2^n through the exponent bits; y below −126 gives 0.
fn fast_exp2(y: f32x8) -> f32x8 {
    let y = y.max(f32x8::splat(-126.0)).min(f32x8::splat(126.0));
    let n = y.round();
    let f = y - n;
    let mut p = f32x8::splat(1.535_336_2e-4);
    // Cephes' minimax coefficients; the last is close to, but is not, ln 2.
    #[allow(clippy::approx_constant)]
    for c in [1.339_887_4e-3, 9.618_437e-3, 5.550_332_5e-2, 0.240_226_48, 0.693_147_2] {
        p = p * f + f32x8::splat(c);
    }
    let p = p * f + f32x8::ONE;
    let scale: f32x8 = cast((n.round_int() + i32x8::splat(127)) << 23);
    let out = p * scale;
    y.simd_le(f32x8::splat(-126.0)).select(f32x8::ZERO, out)
}

/// The exactly-rounded sRGB table: see [`EncodeMethod::Lut`].
struct SrgbLut {
    level: Vec<u8>,
    threshold: Vec<f32>,
}

/// Buckets start at 2^−20 (below it every value encodes to 0) and end at 1.
const LUT_FIRST: u32 = (127 - 20) << 7;
const LUT_END: u32 = 127 << 7;

impl SrgbLut {
    fn build() -> SrgbLut {
        let n = (LUT_END - LUT_FIRST) as usize;
        let (mut level, mut threshold) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for b in LUT_FIRST..LUT_END {
            let lo = f32::from_bits(b << 16);
            let hi = f32::from_bits((b + 1) << 16);
            let l0 = encode_channel(f64::from(lo), Encoding::Srgb);
            level.push(l0);
            // The smallest f32 in [lo, hi) that encodes above l0, found by bisection on bits.
            let (mut a, mut z) = (b << 16, (b + 1) << 16);
            if encode_channel(f64::from(f32::from_bits(z - 1)), Encoding::Srgb) == l0 {
                threshold.push(hi);
                continue;
            }
            while z - a > 1 {
                let mid = a + (z - a) / 2;
                if encode_channel(f64::from(f32::from_bits(mid)), Encoding::Srgb) == l0 {
                    a = mid;
                } else {
                    z = mid;
                }
            }
            threshold.push(f32::from_bits(z));
        }
        SrgbLut { level, threshold }
    }

    fn encode(&self, x: f32) -> u8 {
        if x.is_nan() {
            return 0;
        }
        if x >= 1.0 {
            return 255;
        }
        let b = x.to_bits() >> 16;
        if x <= 0.0 || b < LUT_FIRST {
            return 0;
        }
        let k = (b - LUT_FIRST) as usize;
        self.level[k] + u8::from(x >= self.threshold[k])
    }
}

fn srgb_lut() -> &'static SrgbLut {
    static LUT: OnceLock<SrgbLut> = OnceLock::new();
    LUT.get_or_init(SrgbLut::build)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lut_equals_the_formula_for_every_f32_that_matters() {
        let lut = srgb_lut();
        // Every 7th f32 bit pattern in [2^-22, 1.01] and the boundaries.
        let (lo, hi) = ((127u32 - 22) << 23, 1.01f32.to_bits());
        let mut b = lo;
        while b < hi {
            let x = f32::from_bits(b);
            assert_eq!(lut.encode(x), encode_channel(f64::from(x), Encoding::Srgb), "x = {x:e}");
            b += 7;
        }
        for x in [0.0, -0.0, -1.0, 1.0, 2.0, f32::INFINITY, f32::NAN, f32::MIN_POSITIVE] {
            assert_eq!(lut.encode(x), encode_channel(f64::from(x), Encoding::Srgb), "x = {x:e}");
        }
    }

    #[test]
    fn each_bucket_spans_less_than_one_level() {
        let lut = srgb_lut();
        for k in 0..lut.level.len() - 1 {
            assert!(lut.level[k + 1] <= lut.level[k] + 1, "bucket {k}");
        }
    }

    #[test]
    fn fast_log2_and_exp2_errors() {
        let mut worst_log: f64 = 0.0;
        let mut worst_exp: f64 = 0.0;
        for i in 0..100_000 {
            let x = 1e-30f32 * 1.0007f32.powi(i);
            let got = fast_log2(f32x8::splat(x)).to_array()[0];
            let want = f64::from(x).log2();
            // Absolute near x = 1 (where highlights live), relative to |log2 x| elsewhere.
            worst_log = worst_log.max((f64::from(got) - want).abs() / (1.0 + want.abs()));
            let y = -30.0 + 60.0 * i as f32 / 100_000.0;
            let got = fast_exp2(f32x8::splat(y)).to_array()[0];
            worst_exp = worst_exp.max((f64::from(got) / 2f64.powf(f64::from(y)) - 1.0).abs());
        }
        // f32 arithmetic itself limits both to a few ulps.
        assert!(worst_log < 2e-7, "log2 error {worst_log:e}");
        assert!(worst_exp < 5e-7, "exp2 relative error {worst_exp:e}");
    }

    #[test]
    fn pow_methods_agree_and_keep_zero_to_the_zero() {
        for method in [PowMethod::Libm, PowMethod::Simd, PowMethod::Fast] {
            let x = f32x8::new([0.0, 1e-20, 0.1, 0.5, 0.9, 0.999, 1.0, 0.3]);
            for alpha in [0.0f32, 1e-6, 0.5, 1.0, 7.0, 60.0, 1e4] {
                let got = pow8(x, alpha, method).to_array();
                for (k, g) in got.iter().enumerate() {
                    let want = f64::from(x.to_array()[k]).powf(f64::from(alpha));
                    let tol = 1e-5 * want.max(1e-30) + 1e-30;
                    assert!(
                        (f64::from(*g) - want).abs()
                            <= tol.max(want * 2e-4 * f64::from(alpha.max(1.0)).log10().max(1.0)),
                        "{method:?} {x:?}^{alpha}: {g} vs {want}"
                    );
                }
            }
        }
    }
}
