//! The analytic sphere |P − C| = r, intersected with the numerically stable quadratic.

use super::{Hit, Ray};
use glam::DVec3;

/// An implicit sphere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// C.
    pub center: DVec3,
    /// r > 0.
    pub radius: f64,
}

/// The two ray parameters where a ray crosses a sphere, and the crossing points relative
/// to the centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    /// Near and far parameters, t_near ≤ t_far.
    pub t: [f64; 2],
    /// P − C at the near and far crossings.
    pub offset: [DVec3; 2],
}

impl Sphere {
    /// Where the ray's line crosses the sphere, if it does.
    ///
    /// Stable for any distance: with b = d·(o − C) and the perpendicular part
    /// p = (o − C) − b·d, the discriminant is r² − |p|² = (r − |p|)(r + |p|), computed
    /// without subtracting two large squares; the crossing points are C + p ∓ √disc·d, so
    /// they keep full precision even when t ≈ 10⁶·r.
    #[must_use]
    pub fn crossing(&self, ray: &Ray) -> Option<Crossing> {
        let oc = ray.origin - self.center;
        let b = oc.dot(ray.dir);
        let perp = oc - b * ray.dir;
        let h = perp.length();
        let disc = (self.radius - h) * (self.radius + h);
        if disc.is_nan() || disc < 0.0 {
            return None;
        }
        let s = disc.sqrt();
        Some(Crossing { t: [-b - s, -b + s], offset: [perp - s * ray.dir, perp + s * ray.dir] })
    }

    /// The first hit with t > 0 and the exact outward normal there.
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let c = self.crossing(ray)?;
        let k = if c.t[0] > 0.0 {
            0
        } else if c.t[1] > 0.0 {
            1
        } else {
            return None;
        };
        let offset = c.offset[k];
        let normal = offset.try_normalize().unwrap_or(-ray.dir);
        Some(Hit { t: c.t[k], point: self.center + offset, normal, patch: None })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{assert_close, assert_vec_close};

    fn down_z(x: f64, y: f64, z: f64) -> Ray {
        Ray { origin: DVec3::new(x, y, z), dir: -DVec3::Z }
    }

    #[test]
    fn head_on_hit_and_normal() {
        let s = Sphere { center: DVec3::ZERO, radius: 1.0 };
        let hit = s.intersect(&down_z(0.0, 0.0, 10.0)).unwrap();
        assert_close(hit.t, 9.0, 1e-15);
        assert_vec_close(hit.normal, DVec3::Z, 1e-15);
        // x = 0.6: z = 0.8 on the sphere.
        let hit = s.intersect(&down_z(0.6, 0.0, 10.0)).unwrap();
        assert_vec_close(hit.point, DVec3::new(0.6, 0.0, 0.8), 1e-15);
        assert!(s.intersect(&down_z(1.01, 0.0, 10.0)).is_none());
    }

    #[test]
    fn unit_sphere_seen_from_a_million_units() {
        // The naive b² − c loses every digit here (both ≈ 1e12); the stable form keeps them.
        let s = Sphere { center: DVec3::new(3.0, -2.0, 0.0), radius: 1.0 };
        let ray = Ray { origin: DVec3::new(3.6, -2.0, 1e6), dir: -DVec3::Z };
        let hit = s.intersect(&ray).unwrap();
        assert_vec_close(hit.normal, DVec3::new(0.6, 0.0, 0.8), 1e-12);
        assert_close(hit.t, 1e6 - 0.8, 1e-9);
    }

    #[test]
    fn tiny_and_huge_spheres() {
        for r in [1e-6, 1e6] {
            let s = Sphere { center: DVec3::ZERO, radius: r };
            let hit = s.intersect(&down_z(0.6 * r, 0.0, 10.0 * r)).unwrap();
            assert_vec_close(hit.normal, DVec3::new(0.6, 0.0, 0.8), 1e-12);
            assert_close(hit.point.z / r, 0.8, 1e-12);
        }
    }

    #[test]
    fn silhouette_with_tiny_discriminant_either_side() {
        let s = Sphere { center: DVec3::ZERO, radius: 1.0 };
        let inside = s.intersect(&down_z(1.0 - 1e-15, 0.0, 5.0)).unwrap();
        assert!(inside.normal.is_finite());
        assert_close(inside.normal.length(), 1.0, 1e-12);
        assert!(inside.normal.z >= 0.0 && inside.normal.z < 1e-6);
        let grazing = s.intersect(&down_z(1.0, 0.0, 5.0)).unwrap();
        assert_vec_close(grazing.normal, DVec3::X, 1e-15);
        assert!(s.intersect(&down_z(1.0 + 1e-15, 0.0, 5.0)).is_none());
    }

    #[test]
    fn ray_from_inside_hits_the_far_side() {
        let s = Sphere { center: DVec3::ZERO, radius: 1.0 };
        let hit = s.intersect(&down_z(0.0, 0.0, 0.0)).unwrap();
        assert_close(hit.t, 1.0, 1e-15);
        assert!(s.intersect(&down_z(0.0, 0.0, -2.0)).is_none());
    }
}
