//! Polygonal spheres, and heightfields that neither `plane.rs` nor `march.rs` takes (far
//! from the eye, normals by finite differences, heightmaps too large for patches), on the
//! fast path. A polygonal sphere's rays are placed on its faces in lanes where f32 is
//! sure (`poly.rs`); every other ray is intersected in f64 by the same code as on the f64
//! path (so the same hit, face and normal), and only the lighting is evaluated in f32
//! lanes; flat and Gouraud shading take the f64 path's per-face and per-vertex terms,
//! computed once.
#![allow(non_snake_case)] // N, P, V as in the lecture.

use super::lanes::V3;
use super::poly::PolyLanes;
use super::pow::PowMethod;
use super::shader::{Shader, f3};
use crate::camera::Camera;
use crate::lighting::Rgb;
use crate::render::{Precomputed, interpolated_direction, precompute};
use crate::scene::{Object, Scene};
use crate::surface::{Heightfield, Hit, PolySphere, Ray, Surface};
use glam::DVec3;
use wide::f32x8;

/// A polygonal sphere or a heightfield, ready for the fast path.
pub(super) struct TracedF<'a> {
    surface: &'a Surface,
    colouring: Colouring<'a>,
    /// A polygonal sphere's faces in f32, to place a block's rays on them.
    lanes: Option<PolyLanes<'a>>,
}

/// How a hit gets its colour.
enum Colouring<'a> {
    /// Flat shading: one colour per face.
    Faces(Vec<[f32; 3]>),
    /// Gouraud shading: colours at the vertices, interpolated in f64.
    Vertices(Vec<Rgb>),
    /// The model at every hit, in f32 lanes, in a frame at `origin` with the world's axes;
    /// on a polygonal sphere with the interpolated vertex normals (Phong shading).
    Pixels { shader: Shader, origin: DVec3, poly: Option<&'a PolySphere> },
}

/// What the shading stage needs of one lane's hit, in the object's frame: N and V not yet
/// normalised (the stage normalises eight at a time).
#[derive(Clone, Copy, Default)]
pub(super) struct LanePoint {
    pub N: [f32; 3],
    pub P: [f32; 3],
    pub V: [f32; 3],
}

/// One lane's colour: known already, or to be shaded with the others of its object.
pub(super) enum LaneColour {
    Done([f32; 3]),
    Shade(LanePoint),
}

impl<'a> TracedF<'a> {
    /// `object` (not an analytic sphere) prepared for `scene`.
    pub fn new(scene: &'a Scene, object: &'a Object, pow: PowMethod) -> TracedF<'a> {
        let total = |terms: &[crate::lighting::Terms]| terms.iter().map(|t| t.total()).collect::<Vec<Rgb>>();
        let colouring = match precompute(scene, object) {
            Precomputed::PerFace(faces) => Colouring::Faces(total(&faces).into_iter().map(f3).collect()),
            Precomputed::PerVertex(vertices) => Colouring::Vertices(total(&vertices)),
            Precomputed::None => {
                let origin = frame_origin(&object.surface);
                let shader = Shader::new(scene, &|v| v, origin, &object.material, pow);
                let poly = match &object.surface {
                    Surface::Polygonal(p) => Some(p),
                    _ => None,
                };
                Colouring::Pixels { shader, origin, poly }
            }
        };
        let lanes = match &object.surface {
            Surface::Polygonal(p) => Some(PolyLanes::new(p)),
            _ => None,
        };
        TracedF { surface: &object.surface, colouring, lanes }
    }

    /// The first hits with t > 0 of the first `lanes` rays, as on the f64 path (a
    /// polygonal sphere's a block at a time, [`PolyLanes::hits`], starting with the face
    /// `hint`): `visit(lane, hit)`.
    pub fn hits(&self, rays: &[Ray; 8], lanes: usize, hint: &mut usize, visit: &mut impl FnMut(usize, Hit)) {
        match &self.lanes {
            Some(poly) => poly.hits(rays, lanes, hint, visit),
            None => {
                for (k, ray) in rays.iter().enumerate().take(lanes) {
                    if let Some(hit) = self.surface.intersect(ray) {
                        visit(k, hit);
                    }
                }
            }
        }
    }

    /// The colour of a hit, or what shading it needs.
    #[must_use]
    pub fn colour(&self, hit: &Hit, camera: &Camera) -> LaneColour {
        let patch = hit.patch.as_ref();
        match (&self.colouring, patch) {
            (Colouring::Faces(faces), Some(p)) => LaneColour::Done(faces[p.face]),
            (Colouring::Vertices(vertices), Some(p)) => {
                let c: Rgb = (0..3).map(|k| vertices[p.vertices[k]] * p.bary[k]).sum();
                LaneColour::Done(f3(c))
            }
            (Colouring::Pixels { origin, poly, .. }, _) => {
                let N = match (poly, patch) {
                    (Some(poly), Some(p)) => {
                        let n = interpolated_direction(poly, p);
                        // Where the vertex normals cancel, the face's (as on the f64 path).
                        if n.length_squared() > 1e-12 { n } else { poly.faces[p.face].normal }
                    }
                    _ => hit.normal,
                };
                let V = camera.view_direction(hit.point);
                LaneColour::Shade(LanePoint { N: f3(N), P: f3(hit.point - *origin), V: f3(V) })
            }
            _ => LaneColour::Done([0.0; 3]),
        }
    }

    /// The model at up to 8 points (lanes not hit are ignored by the caller).
    #[must_use]
    pub fn shade(&self, points: &[LanePoint; 8]) -> [f32x8; 3] {
        let Colouring::Pixels { shader, .. } = &self.colouring else { return [f32x8::ZERO; 3] };
        let lanes = |f: fn(&LanePoint) -> [f32; 3]| {
            let mut v = [[0f32; 8]; 3];
            for (k, p) in points.iter().enumerate() {
                let c = f(p);
                (v[0][k], v[1][k], v[2][k]) = (c[0], c[1], c[2]);
            }
            V3::from_lanes(&v)
        };
        shader.shade(&lanes(|p| p.N).normalized(), &lanes(|p| p.P), &lanes(|p| p.V).normalized())
    }
}

impl TracedF<'_> {
    /// A sphere holding the object: a polygonal sphere's own (its faces lie inside it), or
    /// the one round a heightfield's box.
    #[must_use]
    pub fn bounding_sphere(&self) -> (DVec3, f64) {
        match self.surface {
            Surface::Sphere(s) => (s.center, s.radius),
            Surface::Polygonal(p) => (p.sphere.center, p.sphere.radius),
            Surface::Heightfield(h) => {
                let (lo, hi) = h.z_range();
                (frame_origin(self.surface), 0.5 * (h.max() - h.min()).extend(hi - lo).length())
            }
        }
    }
}

/// Where an object's shading frame is: the polygonal sphere's centre, or the middle of the
/// heightfield's bounding box (what the range rule measures from the eye, too).
#[must_use]
pub(super) fn frame_origin(surface: &Surface) -> DVec3 {
    match surface {
        Surface::Sphere(s) => s.center,
        Surface::Polygonal(p) => p.sphere.center,
        Surface::Heightfield(h) => {
            let (lo, hi) = h.z_range();
            (0.5 * (h.min() + h.max())).extend(0.5 * (lo + hi))
        }
    }
}

/// The size of a heightfield's frame: its positions are at most about this far from the
/// origin.
#[must_use]
pub(super) fn frame_size(h: &Heightfield) -> f64 {
    let (lo, hi) = h.z_range();
    (h.max() - h.min()).max_element().max(hi - lo)
}
