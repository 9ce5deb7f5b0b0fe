//! A UV-tessellated sphere: `segments` meridians × `rings` latitude bands, vertices on the
//! sphere, the poles on ±y. Bands next to a pole are triangles, the others planar quads
//! (isosceles trapezoids), so the polyhedron is convex and its silhouette is the polygon
//! outline, not the circle.
//!
//! Intersection uses convexity: a ray enters a convex polyhedron through the front-facing
//! face plane it crosses last. Before it gets there the ray stays outside the ball of radius
//! d_min (the nearest face plane's distance from the centre), which the polyhedron contains,
//! so the hit's direction from the centre is within ρ = 2·acos(d_min/r) of the point where
//! the ray enters the circumscribed sphere. Only faces whose cells come within ρ of that
//! point (widened by how far a latitude chord bulges out of its band) are tested, however
//! unbalanced the tessellation; the hit is then verified to lie inside the chosen face,
//! which is exact (a point on a face's polygon is on the polyhedron).

use super::{Hit, Patch, Ray, Sphere};
use glam::DVec3;
use std::f64::consts::PI;

/// One polygon of the tessellation.
#[derive(Clone, Debug, PartialEq)]
pub struct Face {
    /// Vertex indices, counter-clockwise seen from outside; 3 or 4 of them.
    pub vertices: Vec<usize>,
    /// Outward unit plane normal (the flat-shading normal).
    pub normal: DVec3,
    /// Plane offset: normal·P for every point P of the face.
    pub offset: f64,
    /// Mean of the vertices, where flat shading evaluates the lighting.
    pub centroid: DVec3,
}

/// A polygonal sphere.
#[derive(Clone, Debug, PartialEq)]
pub struct PolySphere {
    /// The circumscribed sphere; every vertex lies on it.
    pub sphere: Sphere,
    /// Meridians (≥ 3).
    pub segments: usize,
    /// Latitude bands (≥ 2).
    pub rings: usize,
    /// Vertex positions: the north pole, rings−1 rings of `segments` each, the south pole.
    pub vertices: Vec<DVec3>,
    /// Faces, band by band from the north pole, `segments` per band.
    pub faces: Vec<Face>,
    /// Unit normals of the smooth sphere at the vertices.
    normals: Vec<DVec3>,
    /// ρ: how far (radians, seen from the centre) a hit can be from where its ray enters
    /// the circumscribed sphere.
    reach: f64,
    /// How many bands a face's central projection can stick out of its own band.
    bulge_bands: usize,
    /// For each face, the face across each of its edges (edge k runs from vertex k to k + 1).
    across: Vec<[usize; 4]>,
    /// For each face, its edges and triangles as linear forms.
    forms: Vec<FaceForms>,
}

/// A face's edges as linear forms, side_k(p) = m_k·p − c_k = ((b − a) × (p − a))·N for the
/// edge a → b from vertex k to k + 1 (≥ 0 inside), a quad's first diagonal (vertex 0 to 2)
/// likewise, and 1/area of each triangle ((b − a) × (c − a))·N, so that containment is a
/// dot product per edge and barycentric coordinates are sides over areas: a point on the
/// face's plane is in triangle [v0, v1, v2] (weights side_1/area_0 and −diagonal/area_0 of
/// v0 and v1) where the diagonal's side is < 0, else in [v0, v2, v3] (side_2/area_1 and
/// side_3/area_1), or in a triangle face [v0, v1, v2] (side_1/area_0, side_2/area_0).
#[derive(Clone, Debug, PartialEq)]
pub struct FaceForms {
    /// m_k for each edge (unused past the face's vertex count).
    pub m: [DVec3; 4],
    /// c_k for each edge.
    pub c: [f64; 4],
    /// (m, c) of the diagonal from vertex 0 to vertex 2.
    pub diagonal: (DVec3, f64),
    /// 1/area of [v0, v1, v2] and of [v0, v2, v3].
    pub inv_area: [f64; 2],
}

impl FaceForms {
    fn new(face: &Face, vertices: &[DVec3]) -> FaceForms {
        let v: Vec<DVec3> = face.vertices.iter().map(|&i| vertices[i]).collect();
        let n = face.normal;
        let form = |a: DVec3, b: DVec3| {
            let m = n.cross(b - a);
            (m, m.dot(a))
        };
        let mut forms =
            FaceForms { m: [DVec3::ZERO; 4], c: [0.0; 4], diagonal: form(v[0], v[2]), inv_area: [0.0; 2] };
        for k in 0..v.len() {
            (forms.m[k], forms.c[k]) = form(v[k], v[(k + 1) % v.len()]);
        }
        let area = |a: DVec3, b: DVec3, c: DVec3| 1.0 / (b - a).cross(c - a).dot(n);
        forms.inv_area = [area(v[0], v[1], v[2]), area(v[0], v[2], v[v.len() - 1])];
        forms
    }

    /// side_k(p).
    #[must_use]
    fn side(&self, k: usize, p: DVec3) -> f64 {
        self.m[k].dot(p) - self.c[k]
    }
}

/// Steps a walk from face to face may take before the search takes over.
const WALK_STEPS: usize = 6;

/// Up to this many faces every face is tested.
const BRUTE_FACES: usize = 64;

impl PolySphere {
    /// Tessellates `sphere`. Preconditions: segments ≥ 3, rings ≥ 2 (the scene validator
    /// checks them).
    #[must_use]
    pub fn new(sphere: Sphere, segments: usize, rings: usize) -> PolySphere {
        let vertices = uv_vertices(&sphere, segments, rings);
        let normals = vertices.iter().map(|&v| (v - sphere.center).normalize()).collect();
        let mut poly = PolySphere {
            sphere,
            segments,
            rings,
            vertices,
            faces: Vec::new(),
            normals,
            reach: PI,
            bulge_bands: rings,
            across: Vec::new(),
            forms: Vec::new(),
        };
        poly.faces = (0..rings)
            .flat_map(|band| (0..segments).map(move |seg| (band, seg)))
            .map(|(band, seg)| poly.make_face(band, seg))
            .collect();
        let d_min =
            poly.faces.iter().map(|f| f.offset - f.normal.dot(sphere.center)).fold(f64::INFINITY, f64::min);
        poly.reach = 2.0 * (d_min / sphere.radius).clamp(-1.0, 1.0).acos() + 1e-9;
        poly.bulge_bands = chord_bulge_bands(segments, rings);
        poly.across = across_edges(&poly.faces);
        poly.forms = poly.faces.iter().map(|f| FaceForms::new(f, &poly.vertices)).collect();
        poly
    }

    /// Index of vertex `seg` on ring `ring` (0 = north pole, `rings` = south pole).
    fn vertex_index(&self, ring: usize, seg: usize) -> usize {
        if ring == 0 {
            0
        } else if ring == self.rings {
            self.vertices.len() - 1
        } else {
            1 + (ring - 1) * self.segments + seg % self.segments
        }
    }

    fn make_face(&self, band: usize, seg: usize) -> Face {
        let mut ids = vec![
            self.vertex_index(band, seg),
            self.vertex_index(band + 1, seg),
            self.vertex_index(band + 1, seg + 1),
            self.vertex_index(band, seg + 1),
        ];
        ids.dedup();
        if ids.first() == ids.last() {
            ids.pop();
        }
        let pts: Vec<DVec3> = ids.iter().map(|&i| self.vertices[i]).collect();
        let centroid = pts.iter().copied().sum::<DVec3>() / pts.len() as f64;
        let mut normal = newell_normal(&pts);
        if normal.dot(centroid - self.sphere.center) < 0.0 {
            normal = -normal;
            ids.reverse();
        }
        Face { offset: normal.dot(pts[0]), vertices: ids, normal, centroid }
    }

    /// Face `f`'s edges and triangles as linear forms.
    #[must_use]
    pub fn forms(&self, f: usize) -> &FaceForms {
        &self.forms[f]
    }

    /// Unit normal of the smooth sphere at vertex `i` (what Gouraud and Phong interpolate).
    #[must_use]
    pub fn vertex_normal(&self, i: usize) -> DVec3 {
        self.normals[i]
    }

    /// The first hit with t > 0 on the polyhedron, with its face and barycentric coordinates:
    /// where the ray enters it, or, from an eye inside it, where the ray leaves it (the far
    /// wall, as an analytic sphere shows it).
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let crossing = self.sphere.crossing(ray)?;
        if crossing.t[1] <= 0.0 {
            return None;
        }
        let (t, f) = match self.entry(ray, crossing.offset[0])? {
            (t, f) if t > 0.0 => (t, f),
            _ => self.exit(ray, crossing.offset[1]).filter(|&(t, _)| t > 0.0)?,
        };
        let point = ray.at(t);
        let face = &self.faces[f];
        let patch = self.patch(f, point);
        Some(Hit { t, point, normal: face.normal, patch: Some(patch) })
    }

    /// Where the ray enters the polyhedron (t may be ≤ 0) and through which face. A point
    /// on a front-facing face's polygon is the entry (the polyhedron is convex), so the face
    /// of the cell the ray enters the circumscribed sphere in is tried alone first.
    fn entry(&self, ray: &Ray, offset: DVec3) -> Option<(f64, usize)> {
        if let Some(hit) = self.walk(ray, self.cell_of(offset), true) {
            return Some(hit);
        }
        // The entry face was not the guess: the best of its neighbours, else every face
        // within reach, verified (a ray through a corner of the sphere may miss).
        let (t, f) = match self.best_plane(ray, |visit| self.for_each_neighbour(offset, visit)) {
            Some((t, f)) if self.face_contains(f, ray.at(t)) => (t, f),
            _ => self.best_plane(ray, |visit| self.for_each_candidate(offset, visit))?,
        };
        self.face_contains(f, ray.at(t)).then_some((t, f))
    }

    /// Where a ray from inside leaves the polyhedron: the back-facing face whose plane it
    /// crosses first, verified; the cell where it leaves the circumscribed sphere is tried
    /// first, then every face.
    fn exit(&self, ray: &Ray, offset: DVec3) -> Option<(f64, usize)> {
        if let Some(hit) = self.walk(ray, self.cell_of(offset), false) {
            return Some(hit);
        }
        crate::limits::work::charge(self.faces.len() as u64);
        let (t, f) = (0..self.faces.len())
            .filter_map(|f| self.plane_hit(f, ray, false).map(|t| (t, f)))
            .min_by(|a, b| a.0.total_cmp(&b.0))?;
        self.face_contains(f, ray.at(t)).then_some((t, f))
    }

    /// From face `f`, across the edge the ray's point on its plane lies beyond, until a face
    /// holds its point (then it is the entry, or with `front` false the exit): `None` if
    /// the walk meets a face the ray does not cross the right way or takes too long.
    fn walk(&self, ray: &Ray, mut f: usize, front: bool) -> Option<(f64, usize)> {
        for _ in 0..WALK_STEPS {
            let t = self.plane_hit(f, ray, front)?;
            match self.edge_beyond(f, ray.at(t)) {
                None => return Some((t, f)),
                Some(e) => f = self.across[f][e],
            }
        }
        None
    }

    /// The edge of face `f` that `p` (on its plane) lies farthest beyond, or `None` if `p`
    /// is inside (the tolerance of [`Self::face_contains`]).
    fn edge_beyond(&self, f: usize, p: DVec3) -> Option<usize> {
        let forms = &self.forms[f];
        let eps = 1e-12 * self.sphere.radius * self.sphere.radius;
        let (mut worst, mut edge) = (-eps, None);
        for i in 0..self.faces[f].vertices.len() {
            let side = forms.side(i, p);
            if side < worst {
                (worst, edge) = (side, Some(i));
            }
        }
        edge
    }

    /// Where the ray crosses face `f`'s plane, if it crosses it from outside (`front`) or
    /// from inside.
    fn plane_hit(&self, f: usize, ray: &Ray, front: bool) -> Option<f64> {
        let face = &self.faces[f];
        let denom = face.normal.dot(ray.dir);
        let facing = if front { denom < 0.0 } else { denom > 0.0 };
        facing.then(|| (face.offset - face.normal.dot(ray.origin)) / denom)
    }

    /// The face of the (band, segment) cell that direction `offset` from the centre points
    /// into, from angles good to 10⁻⁵ radians (callers verify the face).
    fn cell_of(&self, offset: DVec3) -> usize {
        let across = (offset.x * offset.x + offset.z * offset.z).sqrt();
        let theta = fast_atan2(across, offset.y);
        let phi = fast_atan2(offset.z, offset.x);
        let phi = if phi < 0.0 { phi + 2.0 * PI } else { phi };
        let band = ((theta * (self.rings as f64 / PI)) as usize).min(self.rings - 1);
        let seg = ((phi * (self.segments as f64 / (2.0 * PI))) as usize).min(self.segments - 1);
        band * self.segments + seg
    }

    /// Among the faces `faces` visits, the front-facing one whose plane the ray crosses
    /// last, and where.
    fn best_plane(&self, ray: &Ray, faces: impl FnOnce(&mut dyn FnMut(usize))) -> Option<(f64, usize)> {
        let mut best: Option<(f64, usize)> = None;
        let mut visited = 0;
        faces(&mut |f| {
            visited += 1;
            let face = &self.faces[f];
            let denom = face.normal.dot(ray.dir);
            if denom < 0.0 {
                let t = (face.offset - face.normal.dot(ray.origin)) / denom;
                if best.is_none_or(|(bt, _)| t > bt) {
                    best = Some((t, f));
                }
            }
        });
        crate::limits::work::charge(visited);
        best
    }

    /// The face of the cell in direction `offset` and its eight neighbours.
    fn for_each_neighbour(&self, offset: DVec3, visit: &mut dyn FnMut(usize)) {
        let (theta, phi) = polar_angles(offset);
        let band = ((theta / PI * self.rings as f64) as usize).min(self.rings - 1);
        let seg = ((phi / (2.0 * PI) * self.segments as f64) as isize).min(self.segments as isize - 1);
        for b in band.saturating_sub(1)..=(band + 1).min(self.rings - 1) {
            for ds in -1..=1 {
                visit(b * self.segments + (seg + ds).rem_euclid(self.segments as isize) as usize);
            }
        }
    }

    /// Calls `visit` with every face that can be the entry face of a ray entering the
    /// circumscribed sphere in direction `offset` from the centre.
    fn for_each_candidate(&self, offset: DVec3, visit: &mut dyn FnMut(usize)) {
        if self.faces.len() <= BRUTE_FACES {
            (0..self.faces.len()).for_each(visit);
            return;
        }
        let (theta, phi) = polar_angles(offset);
        let (band_angle, seg_angle) = (PI / self.rings as f64, 2.0 * PI / self.segments as f64);
        let rho = self.reach;
        let extra = self.bulge_bands as f64 + 1.0;
        let lo = (((theta - rho) / band_angle).floor() - extra).max(0.0) as usize;
        let hi = (((theta + rho) / band_angle).floor() + extra).min(self.rings as f64 - 1.0) as usize;
        // The azimuths within ρ of the entry point: all of them if the cap holds a pole.
        let all = rho >= theta.min(PI - theta) || {
            let spread = (rho.sin() / theta.sin()).min(1.0).asin();
            2.0 * (spread / seg_angle).ceil() + 3.0 >= self.segments as f64
        };
        let reach = if all { 0 } else { ((rho.sin() / theta.sin()).asin() / seg_angle).ceil() as isize + 1 };
        let seg = ((phi / seg_angle) as isize).min(self.segments as isize - 1);
        for b in lo..=hi {
            let row = b * self.segments;
            if all {
                (row..row + self.segments).for_each(&mut *visit);
            } else {
                for ds in -reach..=reach {
                    visit(row + (seg + ds).rem_euclid(self.segments as isize) as usize);
                }
            }
        }
    }

    /// Whether `p`, on face `f`'s plane, lies inside its polygon (edges included, with a
    /// tolerance of 1e-12 of the radius).
    fn face_contains(&self, f: usize, p: DVec3) -> bool {
        self.edge_beyond(f, p).is_none()
    }

    /// The triangle of face `f` that contains `p` (a quad is split along its first
    /// diagonal) and `p`'s barycentric coordinates in it.
    fn patch(&self, f: usize, p: DVec3) -> Patch {
        let (v, forms) = (&self.faces[f].vertices, &self.forms[f]);
        let (vertices, wa, wb) = if v.len() == 3 {
            ([v[0], v[1], v[2]], forms.side(1, p) * forms.inv_area[0], forms.side(2, p) * forms.inv_area[0])
        } else {
            let (m, c) = forms.diagonal;
            let diagonal = m.dot(p) - c;
            if diagonal >= 0.0 {
                (
                    [v[0], v[2], v[3]],
                    forms.side(2, p) * forms.inv_area[1],
                    forms.side(3, p) * forms.inv_area[1],
                )
            } else {
                ([v[0], v[1], v[2]], forms.side(1, p) * forms.inv_area[0], -diagonal * forms.inv_area[0])
            }
        };
        Patch { face: f, vertices, bary: [wa, wb, 1.0 - wa - wb] }
    }
}

/// Vertices of the UV sphere: poles on ±y, ring i at polar angle π·i/rings, meridian j at
/// azimuth 2π·j/segments measured from +x towards +z.
fn uv_vertices(sphere: &Sphere, segments: usize, rings: usize) -> Vec<DVec3> {
    let mut v = vec![sphere.center + sphere.radius * DVec3::Y];
    for i in 1..rings {
        let theta = PI * i as f64 / rings as f64;
        for j in 0..segments {
            let phi = 2.0 * PI * j as f64 / segments as f64;
            let dir = DVec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin());
            v.push(sphere.center + sphere.radius * dir);
        }
    }
    v.push(sphere.center - sphere.radius * DVec3::Y);
    v
}

/// The polar angle from +y and the azimuth from +x towards +z of a direction.
fn polar_angles(offset: DVec3) -> (f64, f64) {
    let r = offset.length().max(f64::MIN_POSITIVE);
    ((offset.y / r).clamp(-1.0, 1.0).acos(), offset.z.atan2(offset.x).rem_euclid(2.0 * PI))
}

/// How many bands the central projection of a latitude chord reaches beyond its ring: the
/// great circle through two ring vertices a segment apart leaves colatitude θ for
/// atan(tan θ·cos(Δφ/2)) at its middle.
fn chord_bulge_bands(segments: usize, rings: usize) -> usize {
    let half = PI / segments as f64;
    let band = PI / rings as f64;
    (1..rings)
        .map(|i| {
            let theta = band * i as f64;
            let mid = (theta.sin() * half.cos()).atan2(theta.cos());
            ((theta - mid).abs() / band).ceil() as usize
        })
        .max()
        .unwrap_or(0)
}

/// For each face, the face sharing each of its edges.
fn across_edges(faces: &[Face]) -> Vec<[usize; 4]> {
    let mut owner = std::collections::HashMap::new();
    for (f, face) in faces.iter().enumerate() {
        let n = face.vertices.len();
        for k in 0..n {
            owner.insert((face.vertices[k], face.vertices[(k + 1) % n]), f);
        }
    }
    faces
        .iter()
        .map(|face| {
            let n = face.vertices.len();
            // The neighbour runs the shared edge the other way round.
            std::array::from_fn(|k| {
                let (a, b) = (face.vertices[k % n], face.vertices[(k + 1) % n]);
                owner.get(&(b, a)).copied().unwrap_or(0)
            })
        })
        .collect()
}

/// atan2(y, x) in (−π, π] to about 10⁻⁵ radians: a degree-11 odd polynomial for atan on
/// [0, 1] and the octant symmetries. 0 for (0, 0).
#[must_use]
fn fast_atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let (num, den) = if ay > ax { (ax, ay) } else { (ay, ax) };
    if den == 0.0 {
        return 0.0;
    }
    let z = num / den;
    let z2 = z * z;
    let p = -0.011_721_20f64;
    let p = p * z2 + 0.052_653_32;
    let p = p * z2 - 0.116_432_87;
    let p = p * z2 + 0.193_543_46;
    let p = p * z2 - 0.332_623_47;
    let p = p * z2 + 0.999_977_26;
    let mut a = z * p;
    if ay > ax {
        a = 0.5 * PI - a;
    }
    if x < 0.0 {
        a = PI - a;
    }
    if y < 0.0 { -a } else { a }
}

/// Newell's polygon normal, normalised.
fn newell_normal(pts: &[DVec3]) -> DVec3 {
    let n = pts.len();
    let sum: DVec3 = (0..n).map(|i| pts[i].cross(pts[(i + 1) % n])).sum();
    sum.normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_search_through_faces_is_charged_to_the_render() {
        // Each plane a search tests is a unit of the render's work (the walk is not).
        let p = PolySphere::new(Sphere { center: DVec3::ZERO, radius: 1.0 }, 64, 32);
        let meter = crate::limits::work::Meter::new(u64::MAX);
        let ray = Ray { origin: DVec3::new(0.0, 0.0, 5.0), dir: -DVec3::Z };
        let best = meter.run(|| p.best_plane(&ray, |visit| (0..p.faces.len()).for_each(visit)));
        assert!(best.is_some());
        assert_eq!(meter.used(), p.faces.len() as u64);
    }
    use crate::testutil::assert_close;

    fn unit(segments: usize, rings: usize) -> PolySphere {
        PolySphere::new(Sphere { center: DVec3::new(0.5, -0.25, 0.0), radius: 1.0 }, segments, rings)
    }

    /// The exact entry over all faces (convex polyhedron as an intersection of half-spaces).
    fn brute(p: &PolySphere, ray: &Ray) -> Option<(f64, usize)> {
        let (mut t_in, mut t_out, mut face) = (f64::NEG_INFINITY, f64::INFINITY, usize::MAX);
        for (i, f) in p.faces.iter().enumerate() {
            let denom = f.normal.dot(ray.dir);
            let t = (f.offset - f.normal.dot(ray.origin)) / denom;
            if denom < 0.0 && t > t_in {
                (t_in, face) = (t, i);
            } else if denom > 0.0 && t < t_out {
                t_out = t;
            }
        }
        (t_in <= t_out && t_in > 0.0).then_some((t_in, face))
    }

    #[test]
    fn counts_and_planarity() {
        let p = unit(16, 8);
        assert_eq!(p.vertices.len(), 2 + 7 * 16);
        assert_eq!(p.faces.len(), 16 * 8);
        for f in &p.faces {
            assert!(f.vertices.len() == 3 || f.vertices.len() == 4);
            for &v in &f.vertices {
                assert_close(f.normal.dot(p.vertices[v]), f.offset, 1e-12);
            }
            assert!(f.normal.dot(f.centroid - p.sphere.center) > 0.0);
        }
    }

    #[test]
    fn polyhedron_is_convex() {
        let p = unit(20, 9);
        for f in &p.faces {
            for v in &p.vertices {
                assert!(f.normal.dot(*v) <= f.offset + 1e-12);
            }
        }
    }

    #[test]
    fn neighbourhood_search_matches_brute_force() {
        // Balanced and very unbalanced meshes, seen from the side and from above a pole.
        let meshes =
            [(6, 4), (16, 8), (32, 16), (64, 32), (128, 64), (256, 8), (1024, 7), (13, 128), (32, 128)];
        for (segments, rings) in meshes {
            let p = unit(segments, rings);
            for view in [DVec3::Z, DVec3::Y, DVec3::new(0.3, 0.8, 0.5).normalize()] {
                let (a, b) = view.any_orthonormal_pair();
                let mut hits = 0;
                for i in 0..3000 {
                    let k = f64::from(i);
                    let dir = (-view + 0.3 * (k * 0.37).sin() * a + 0.3 * (k * 0.11).cos() * b).normalize();
                    let across = 1.05 * ((k * 0.713).sin() * a + (k * 1.37).cos() * b);
                    let ray = Ray { origin: p.sphere.center + across + 6.0 * view, dir };
                    let got = p.intersect(&ray).map(|h| (h.t, h.patch.unwrap().face));
                    match (got, brute(&p, &ray)) {
                        (Some((t, f)), Some((tw, fw))) => {
                            assert_close(t, tw, 1e-9);
                            assert!(f == fw || (t - tw).abs() < 1e-12, "face {f} vs {fw}");
                            hits += 1;
                        }
                        (None, None) => {}
                        other => panic!("{segments}×{rings} from {view:?}, ray {i}: {other:?}"),
                    }
                }
                assert!(hits > 300, "{segments}×{rings}: only {hits} hits");
            }
        }
    }

    #[test]
    fn silhouette_is_the_polygon_not_the_circle() {
        // 8 segments: at the equator the silhouette seen from +z is at the vertices (x = ±1)
        // only where a vertex is; between vertices the polygon is inside the circle.
        let p = PolySphere::new(Sphere { center: DVec3::ZERO, radius: 1.0 }, 8, 8);
        let ray_at = |x: f64, y: f64| Ray { origin: DVec3::new(x, y, 5.0), dir: -DVec3::Z };
        // Vertex at azimuth 0 is (1, 0, 0): a ray at x = 0.99 on the equator hits.
        assert!(p.intersect(&ray_at(0.99, 0.0)).is_some());
        // Near 22.5° up the silhouette is at the band's chord: cos(22.5°)·... < circle.
        let y = 0.95 * (PI / 8.0).sin();
        let circle_x = (1.0 - y * y).sqrt();
        assert!(p.intersect(&ray_at(circle_x - 1e-3, y)).is_none());
    }

    #[test]
    fn fast_atan2_is_good_to_ten_microradians() {
        for i in 0..10_000 {
            let a = -PI + 2.0 * PI * f64::from(i) / 10_000.0;
            for r in [1e-9, 1.0, 1e9] {
                let (y, x) = (r * a.sin(), r * a.cos());
                assert!((fast_atan2(y, x) - y.atan2(x)).abs() < 1e-5 || (a.abs() - PI).abs() < 1e-9, "{a}");
            }
        }
        assert_eq!(fast_atan2(0.0, 0.0), 0.0);
    }

    #[test]
    fn eye_inside_sees_the_far_wall() {
        // From the centre every direction leaves through exactly one face, as brute force says.
        let p = unit(16, 8);
        for i in 0..2000 {
            let k = f64::from(i);
            let dir = DVec3::new((k * 0.37).sin(), (k * 0.91).cos(), (k * 0.53).sin() + 0.1).normalize();
            let ray = Ray { origin: p.sphere.center + 0.2 * DVec3::new(0.3, -0.1, 0.2), dir };
            let hit = p.intersect(&ray).expect("an eye inside always sees a wall");
            let (t_out, face) = p
                .faces
                .iter()
                .enumerate()
                .filter(|(_, f)| f.normal.dot(dir) > 0.0)
                .map(|(i, f)| ((f.offset - f.normal.dot(ray.origin)) / f.normal.dot(dir), i))
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .unwrap();
            assert_close(hit.t, t_out, 1e-12);
            let got = hit.patch.unwrap().face;
            assert!(got == face || (hit.t - t_out).abs() < 1e-12, "{got} vs {face}");
            assert!(hit.t > 0.0);
        }
        // Behind the eye, outside: nothing.
        let away = Ray { origin: p.sphere.center + 3.0 * DVec3::Z, dir: DVec3::Z };
        assert!(p.intersect(&away).is_none());
    }

    #[test]
    fn barycentrics_reproduce_the_point() {
        let p = unit(24, 12);
        for i in 0..500 {
            let k = f64::from(i);
            let origin = p.sphere.center + DVec3::new((k * 0.3).sin() * 0.9, (k * 0.7).cos() * 0.9, 4.0);
            let ray = Ray { origin, dir: -DVec3::Z };
            let Some(hit) = p.intersect(&ray) else {
                continue;
            };
            let patch = hit.patch.unwrap();
            let q: DVec3 = (0..3).map(|j| patch.bary[j] * p.vertices[patch.vertices[j]]).sum();
            assert!((q - hit.point).length() < 1e-12);
            assert!(patch.bary.iter().all(|&w| w > -1e-9), "{:?}", patch.bary);
        }
    }
}
