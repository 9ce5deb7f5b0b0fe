//! Polygonal spheres a block at a time. The faces a block of 8 rays meets are found one at
//! a time: the first lane not yet placed is intersected in f64 by the f64 path's own code
//! ([`PolySphere::intersect`]), then every other lane of the block is tested against that
//! face in f32 lanes. A lane is placed on the face only where f32 leaves no doubt (the
//! plane faces the ray, t > 0 and every edge test clear margins from f32's error bound);
//! otherwise it gets its own f64 intersection. A point on a front-facing face's polygon is
//! where the ray enters the (convex) polyhedron, so each lane's face is the one the f64
//! path finds, and flat shading gives its colour exactly. The face a row's last block ended
//! on is tried first for the next block (faces span many pixels), so a block inside one
//! face needs no f64 intersection at all.

use super::lanes::V3;
use super::shader::f3;
use crate::surface::{Hit, Patch, PolySphere, Ray};
use glam::DVec3;
use wide::f32x8;

/// A polygonal sphere's faces in f32, relative to its centre.
pub(super) struct PolyLanes<'a> {
    poly: &'a PolySphere,
    faces: Vec<FaceF>,
}

/// One face: its plane n·p = offset, its edge and diagonal forms m·p − c, 1/areas, and
/// |m_k| (for the error margins).
struct FaceF {
    n: [f32; 3],
    offset: f32,
    m: [[f32; 3]; 4],
    c: [f32; 4],
    m_len: [f32; 4],
    edges: usize,
    diagonal: ([f32; 3], f32),
    inv_area: [f32; 2],
}

/// f32's unit roundoff.
const EPS: f32 = f32::EPSILON * 0.5;
/// Margins in units of EPS × the block's scale: a generous bound of the rounding in
/// p = o + t·d and in m·p − c.
const MARGIN: f32 = 32.0;
/// Faces seen more grazingly than this (|N·d|) are left to f64.
const MIN_FACING: f32 = 1e-3;

impl<'a> PolyLanes<'a> {
    /// The faces of `poly` in f32.
    pub fn new(poly: &'a PolySphere) -> PolyLanes<'a> {
        let c = poly.sphere.center;
        let faces = (0..poly.faces.len()).map(|f| face_f(poly, f, c)).collect();
        PolyLanes { poly, faces }
    }

    /// The hits of the first `lanes` rays, as [`PolySphere::intersect`] gives them (up to
    /// f32 rounding in t, the point and the barycentric coordinates): `visit(lane, hit)`.
    /// `hint` is a face to try first (any index; one past the faces for none), and becomes
    /// the last face found.
    pub fn hits(&self, rays: &[Ray; 8], lanes: usize, hint: &mut usize, visit: &mut impl FnMut(usize, Hit)) {
        let block = Block::new(rays, lanes, self.poly.sphere.center, self.poly.sphere.radius);
        let mut todo = self.candidates(&block, lanes);
        if todo != 0 && *hint < self.faces.len() {
            todo = self.place(*hint, &block, todo, visit);
        }
        while todo != 0 {
            let k = todo.trailing_zeros() as usize;
            todo &= todo - 1;
            let Some(hit) = self.poly.intersect(&rays[k]) else { continue };
            if let Some(p) = hit.patch {
                *hint = p.face;
                todo = self.place(p.face, &block, todo, visit);
            }
            visit(k, hit);
        }
    }

    /// The lanes whose rays may meet the circumscribed sphere (|perp| ≤ r, with a margin).
    fn candidates(&self, b: &Block, lanes: usize) -> u32 {
        let r = self.poly.sphere.radius as f32;
        let along = b.d.dot(&b.o);
        let perp = b.o.sub(&b.d.scale(along));
        let near = perp.dot(&perp).simd_le(f32x8::splat(r * r * (1.0 + 1e-4)));
        near.to_bitmask() & ((1u32 << lanes) - 1)
    }

    /// Places the lanes of `todo` that surely hit face `f` inside its polygon; the lanes
    /// left.
    fn place(&self, f: usize, b: &Block, todo: u32, visit: &mut impl FnMut(usize, Hit)) -> u32 {
        let on = on_plane(&self.faces[f], b);
        let placed = on.sure & todo;
        if placed != 0 {
            self.record(f, &on, placed, visit);
        }
        todo & !placed
    }

    /// The hits of the `placed` lanes on face `f`.
    fn record(&self, f: usize, on: &OnPlane, placed: u32, visit: &mut impl FnMut(usize, Hit)) {
        let face = &self.faces[f];
        let (md, cd) = face.diagonal;
        let diagonal = (V3::splat(md).dot(&on.p) - f32x8::splat(cd)).to_array();
        let side = |k: usize| (V3::splat(face.m[k]).dot(&on.p) - f32x8::splat(face.c[k])).to_array();
        let (s1, s2, s3) = (side(1), side(2), side(3));
        let (t, px, py, pz) = (on.t.to_array(), on.p.x.to_array(), on.p.y.to_array(), on.p.z.to_array());
        let normal = self.poly.faces[f].normal;
        let mut bits = placed;
        while bits != 0 {
            let k = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let offset = DVec3::new(f64::from(px[k]), f64::from(py[k]), f64::from(pz[k]));
            let patch = self.patch(f, [s1[k], s2[k], s3[k]], diagonal[k]);
            let point = self.poly.sphere.center + offset;
            visit(k, Hit { t: f64::from(t[k]), point, normal, patch: Some(patch) });
        }
    }

    /// The triangle of face `f` a point with these sides lies in, and its barycentrics
    /// (as [`PolySphere`]'s own patch lookup does in f64).
    fn patch(&self, f: usize, side: [f32; 3], diagonal: f32) -> Patch {
        let (v, face) = (&self.poly.faces[f].vertices, &self.faces[f]);
        let [s1, s2, s3] = side;
        let (vertices, wa, wb) = if v.len() == 3 {
            ([v[0], v[1], v[2]], s1 * face.inv_area[0], s2 * face.inv_area[0])
        } else if diagonal >= 0.0 {
            ([v[0], v[2], v[3]], s2 * face.inv_area[1], s3 * face.inv_area[1])
        } else {
            ([v[0], v[1], v[2]], s1 * face.inv_area[0], -diagonal * face.inv_area[0])
        };
        let (wa, wb) = (f64::from(wa), f64::from(wb));
        Patch { face: f, vertices, bary: [wa, wb, 1.0 - wa - wb] }
    }
}

/// A block's rays relative to the sphere's centre, in f32, and its scale: twice the
/// largest |origin − centre| plus the radius (t, p and the forms' terms are at most that
/// large, so their rounding is relative to it).
struct Block {
    o: V3,
    d: V3,
    scale: f32,
}

impl Block {
    fn new(rays: &[Ray; 8], lanes: usize, centre: DVec3, radius: f64) -> Block {
        let (mut o, mut d) = ([[0f32; 8]; 3], [[0f32; 8]; 3]);
        let mut scale = 0f64;
        for (k, ray) in rays.iter().enumerate().take(lanes) {
            let rel = ray.origin - centre;
            scale = scale.max(rel.length());
            let (a, b) = (f3(rel), f3(ray.dir));
            for axis in 0..3 {
                (o[axis][k], d[axis][k]) = (a[axis], b[axis]);
            }
        }
        Block { o: V3::from_lanes(&o), d: V3::from_lanes(&d), scale: (2.0 * (scale + radius)) as f32 }
    }
}

/// A block's rays on a face's plane: where, and which lanes surely hit inside the face.
struct OnPlane {
    t: f32x8,
    p: V3,
    /// Bit k: lane k's ray faces the plane, has t > 0 and is inside every edge, each by a
    /// margin above f32's rounding.
    sure: u32,
}

/// The rays of block `b` on `face`'s plane.
fn on_plane(face: &FaceF, b: &Block) -> OnPlane {
    let n = V3::splat(face.n);
    let denom = n.dot(&b.d);
    let t = (f32x8::splat(face.offset) - n.dot(&b.o)) / denom;
    let p = b.o.add(&b.d.scale(t));
    // Rounding of t grows as the plane turns edge-on: the margins grow with 1/|N·d|.
    let slack = f32x8::splat(MARGIN * EPS * b.scale) * (f32x8::ONE - f32x8::ONE / denom);
    let mut sure = denom.simd_lt(f32x8::splat(-MIN_FACING)) & t.simd_gt(slack);
    for k in 0..face.edges {
        let side = V3::splat(face.m[k]).dot(&p) - f32x8::splat(face.c[k]);
        sure &= side.simd_gt(slack * f32x8::splat(face.m_len[k]));
    }
    OnPlane { t, p, sure: sure.to_bitmask() }
}

/// Face `f` in f32 relative to `centre`.
fn face_f(poly: &PolySphere, f: usize, centre: DVec3) -> FaceF {
    let (face, forms) = (&poly.faces[f], poly.forms(f));
    let m = forms.m.map(f3);
    FaceF {
        n: f3(face.normal),
        offset: (face.offset - face.normal.dot(centre)) as f32,
        m,
        c: std::array::from_fn(|k| (forms.c[k] - forms.m[k].dot(centre)) as f32),
        m_len: forms.m.map(|v| v.length() as f32),
        edges: face.vertices.len(),
        diagonal: (f3(forms.diagonal.0), (forms.diagonal.1 - forms.diagonal.0.dot(centre)) as f32),
        inv_area: forms.inv_area.map(|a| a as f32),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::surface::Sphere;

    /// Blocks of 8 neighbouring rays, from outside and from inside, on coarse and fine
    /// meshes: every lane gets the f64 path's face, and t within f32 rounding.
    #[test]
    fn lanes_get_the_f64_paths_faces() {
        for (segments, rings) in [(6, 4), (12, 8), (64, 32), (128, 64), (1024, 7)] {
            let poly =
                PolySphere::new(Sphere { center: DVec3::new(0.3, -0.2, 0.1), radius: 1.3 }, segments, rings);
            let lanes = PolyLanes::new(&poly);
            let (mut placed, mut hits) = (0, 0);
            for i in 0..400 {
                let k = f64::from(i);
                let eye = poly.sphere.center
                    + if i % 5 == 0 {
                        DVec3::new(0.1, 0.2, -0.3)
                    } else {
                        4.0 * DVec3::new(k.sin(), (k * 0.7).cos(), (k * 0.3).sin()).normalize()
                    };
                let target = poly.sphere.center
                    + 0.9 * DVec3::new((k * 1.1).cos(), (k * 0.37).sin(), (k * 0.71).cos());
                let rays: [Ray; 8] = std::array::from_fn(|l| {
                    let d = target + DVec3::new(0.004 * l as f64, 0.0017 * l as f64, 0.0) - eye;
                    Ray { origin: eye, dir: d.normalize() }
                });
                let mut got = [None; 8];
                // A hint of a face elsewhere on the sphere must change nothing but the work.
                let mut hint = (i as usize * 7919) % (poly.faces.len() + 1);
                lanes.hits(&rays, 8, &mut hint, &mut |k, hit| got[k] = Some(hit));
                for (l, ray) in rays.iter().enumerate() {
                    let want = poly.intersect(ray);
                    match (got[l], want) {
                        (Some(a), Some(b)) => {
                            let (fa, fb) = (a.patch.unwrap().face, b.patch.unwrap().face);
                            assert!(fa == fb, "{segments}×{rings}, block {i}, lane {l}: face {fa} vs {fb}");
                            assert!((a.t - b.t).abs() <= 1e-5 * (1.0 + b.t), "t {} vs {}", a.t, b.t);
                            placed += usize::from(a != b);
                            hits += 1;
                        }
                        (None, None) => {}
                        other => panic!("{segments}×{rings}, block {i}, lane {l}: {other:?}"),
                    }
                }
            }
            // Most lanes are placed in f32 rather than by their own f64 intersection (not
            // on needle-thin faces, narrower than the lanes' spacing).
            assert!(
                hits > 1000 && (segments > 256 || placed * 2 > hits),
                "{segments}×{rings}: {placed} of {hits}"
            );
        }
    }
}
