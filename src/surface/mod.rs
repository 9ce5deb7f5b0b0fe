//! The surfaces the lecture's scenes need, and nothing more: the analytic sphere, the
//! polygonal (UV-tessellated) sphere and the heightfield z = h(x, y).
//!
//! Surfaces are a closed set matched in one place ([`Surface::intersect`]); an intersection
//! returns an optional [`Hit`]. Where lighting is evaluated on a polygonal sphere (per face,
//! per vertex, per pixel) is the renderer's decision, not the surface's.

mod heightfield;
mod polysphere;
mod sphere;

pub use heightfield::{Bump, FLOOR_STEPS, HeightKind, HeightMap, Heightfield, Normals, RegionBounds, Wave};
pub use polysphere::{Face, FaceForms, PolySphere};
pub use sphere::Sphere;

use glam::DVec3;

/// A ray origin + t·dir, t ≥ 0, with `dir` of unit length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where the ray starts.
    pub origin: DVec3,
    /// Unit direction.
    pub dir: DVec3,
}

impl Ray {
    /// The point at parameter t.
    #[must_use]
    pub fn at(&self, t: f64) -> DVec3 {
        self.origin + t * self.dir
    }
}

/// Where a ray first meets a surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter of the hit.
    pub t: f64,
    /// The hit point.
    pub point: DVec3,
    /// Unit normal of the surface at the point (for a polygonal sphere, the face's plane
    /// normal; the renderer chooses what to shade with).
    pub normal: DVec3,
    /// For a polygonal sphere: the face and the point's barycentric coordinates in it.
    pub patch: Option<Patch>,
}

/// Position of a hit inside one triangle of a polygonal sphere's face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Patch {
    /// Index of the face in [`PolySphere::faces`].
    pub face: usize,
    /// The triangle's three vertex indices.
    pub vertices: [usize; 3],
    /// Barycentric coordinates of the hit in that triangle (sum 1).
    pub bary: [f64; 3],
}

/// One of the lecture's surfaces.
#[derive(Clone, Debug, PartialEq)]
pub enum Surface {
    /// An implicit sphere with its exact normal.
    Sphere(Sphere),
    /// A UV-tessellated sphere.
    Polygonal(PolySphere),
    /// z = h(x, y) over a rectangle.
    Heightfield(Heightfield),
}

impl Surface {
    /// The first hit with t > 0, if any.
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        match self {
            Surface::Sphere(s) => s.intersect(ray),
            Surface::Polygonal(p) => p.intersect(ray),
            Surface::Heightfield(h) => h.intersect(ray),
        }
    }
}
