//! The camera: orthographic (default) or perspective, looking from `eye` at `target`.
//!
//! Pixel (i, j), row 0 at the top, samples the image plane at u = (i + 0.5)/W − 0.5,
//! v = 0.5 − (j + 0.5)/H, on the plane spanned by the camera's right and up vectors, with
//! aspect W/H. Orthographic rays are parallel (V = −forward); perspective rays leave the
//! eye (V = normalize(eye − P)).

use crate::surface::Ray;
use glam::{DVec2, DVec3};

/// How the image plane maps to rays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// Parallel rays; the image is `view_height` world units tall.
    Orthographic {
        /// World height of the image.
        view_height: f64,
    },
    /// Rays from the eye; `fov_y` is the vertical field of view in radians, in (0, π).
    Perspective {
        /// Vertical field of view, radians.
        fov_y: f64,
    },
}

impl Projection {
    /// The image plane's height: the view height (orthographic), or 2·tan(fov_y/2), its
    /// height at unit distance from the eye (perspective).
    #[must_use]
    pub fn plane_height(&self) -> f64 {
        match *self {
            Projection::Orthographic { view_height } => view_height,
            Projection::Perspective { fov_y } => 2.0 * (0.5 * fov_y).tan(),
        }
    }
}

/// A right-handed camera frame: `right` × `up` = −`forward`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Position of the eye (for orthographic, the centre of the image plane).
    pub eye: DVec3,
    /// Unit viewing direction.
    pub forward: DVec3,
    /// Unit right vector of the image.
    pub right: DVec3,
    /// Unit up vector of the image (orthogonal to forward).
    pub up: DVec3,
    /// Orthographic or perspective.
    pub projection: Projection,
}

impl Camera {
    /// A camera at `eye` looking at `target` with `up` roughly up; `None` when eye = target
    /// or `up` is parallel to the viewing direction.
    #[must_use]
    pub fn look_at(eye: DVec3, target: DVec3, up: DVec3, projection: Projection) -> Option<Camera> {
        let forward = (target - eye).try_normalize()?;
        let right = forward.cross(up).try_normalize()?;
        let up = right.cross(forward);
        Some(Camera { eye, forward, right, up, projection })
    }

    /// The ray through image-plane point (u, v) ∈ [−½, ½]², for an image of `aspect` = W/H.
    #[must_use]
    pub fn ray(&self, u: f64, v: f64, aspect: f64) -> Ray {
        let h = self.projection.plane_height();
        match self.projection {
            Projection::Orthographic { .. } => Ray {
                origin: self.eye + (u * aspect * h) * self.right + (v * h) * self.up,
                dir: self.forward,
            },
            Projection::Perspective { .. } => {
                let d = self.forward + (u * aspect * h) * self.right + (v * h) * self.up;
                Ray { origin: self.eye, dir: d.normalize() }
            }
        }
    }

    /// V, the unit vector from `p` towards the viewer.
    #[must_use]
    pub fn view_vector(&self, p: DVec3) -> DVec3 {
        match self.projection {
            Projection::Orthographic { .. } => -self.forward,
            Projection::Perspective { .. } => self.view_direction(p).try_normalize().unwrap_or(-self.forward),
        }
    }

    /// [`Camera::view_vector`] before it is normalised: −forward (a unit vector already) or
    /// eye − p (the fast path normalises eight at a time).
    #[must_use]
    pub fn view_direction(&self, p: DVec3) -> DVec3 {
        match self.projection {
            Projection::Orthographic { .. } => -self.forward,
            Projection::Perspective { .. } => self.eye - p,
        }
    }

    /// Where world point `p` lands in an image of `width` × `height` pixels, in pixel
    /// coordinates (x right, y down, (0, 0) the top-left corner of the top-left pixel);
    /// `None` for a point behind a perspective eye. The inverse of [`Camera::ray`].
    #[must_use]
    pub fn project(&self, p: DVec3, width: f64, height: f64) -> Option<DVec2> {
        let aspect = width / height;
        let rel = p - self.eye;
        let (x, y, z) = (rel.dot(self.right), rel.dot(self.up), rel.dot(self.forward));
        let h = self.projection.plane_height();
        let (u, v) = match self.projection {
            Projection::Orthographic { .. } => (x / (aspect * h), y / h),
            Projection::Perspective { .. } => {
                if z <= 0.0 {
                    return None;
                }
                (x / (z * aspect * h), y / (z * h))
            }
        };
        Some(DVec2::new((u + 0.5) * width, (0.5 - v) * height))
    }
}

/// The image-plane coordinates (u, v) of sample (k, l) of an n × n grid in pixel (i, j).
#[must_use]
pub fn sample_uv(i: u32, j: u32, k: u32, l: u32, n: u32, width: u32, height: u32) -> (f64, f64) {
    let n = f64::from(n);
    let x = f64::from(i) + (f64::from(k) + 0.5) / n;
    let y = f64::from(j) + (f64::from(l) + 0.5) / n;
    (x / f64::from(width) - 0.5, 0.5 - y / f64::from(height))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{assert_close, assert_vec_close};

    fn front(projection: Projection) -> Camera {
        Camera::look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, DVec3::Y, projection).unwrap()
    }

    #[test]
    fn frame_is_right_handed() {
        let c = front(Projection::Orthographic { view_height: 2.5 });
        assert_vec_close(c.forward, -DVec3::Z, 0.0);
        assert_vec_close(c.right, DVec3::X, 0.0);
        assert_vec_close(c.up, DVec3::Y, 0.0);
        assert!(Camera::look_at(DVec3::ZERO, DVec3::ZERO, DVec3::Y, c.projection).is_none());
        assert!(Camera::look_at(DVec3::Z, DVec3::ZERO, DVec3::Z, c.projection).is_none());
    }

    #[test]
    fn pixel_centres() {
        // 4×2 image: pixel (0,0) centre at u = 0.125 − 0.5, v = 0.5 − 0.25.
        let (u, v) = sample_uv(0, 0, 0, 0, 1, 4, 2);
        assert_close(u, -0.375, 0.0);
        assert_close(v, 0.25, 0.0);
        // 2×2 supersamples of pixel (3,1): offsets 0.25 and 0.75.
        let (u, v) = sample_uv(3, 1, 1, 1, 2, 4, 2);
        assert_close(u, 3.75 / 4.0 - 0.5, 0.0);
        assert_close(v, 0.5 - 1.75 / 2.0, 0.0);
    }

    #[test]
    fn orthographic_rays_span_view_height_times_aspect() {
        let c = front(Projection::Orthographic { view_height: 2.0 });
        let r = c.ray(0.5, -0.5, 2.0);
        assert_vec_close(r.origin, DVec3::new(2.0, -1.0, 10.0), 1e-15);
        assert_vec_close(c.view_vector(DVec3::ZERO), DVec3::Z, 0.0);
    }

    #[test]
    fn perspective_top_edge_is_half_the_field_of_view() {
        let c = front(Projection::Perspective { fov_y: 60f64.to_radians() });
        let r = c.ray(0.0, 0.5, 1.0);
        assert_close(r.dir.angle_between(-DVec3::Z), 30f64.to_radians(), 1e-12);
        assert_vec_close(c.view_vector(DVec3::new(0.0, 0.0, 5.0)), DVec3::Z, 0.0);
    }

    #[test]
    fn project_inverts_ray() {
        for projection in
            [Projection::Orthographic { view_height: 3.0 }, Projection::Perspective { fov_y: 0.7 }]
        {
            let c =
                Camera::look_at(DVec3::new(1.0, 4.0, 6.0), DVec3::new(0.0, 0.5, 0.0), DVec3::Z, projection)
                    .unwrap();
            let (u, v) = sample_uv(37, 11, 0, 0, 1, 64, 48);
            let r = c.ray(u, v, 64.0 / 48.0);
            let px = c.project(r.at(3.0), 64.0, 48.0).unwrap();
            assert_close(px.x, 37.5, 1e-9);
            assert_close(px.y, 11.5, 1e-9);
        }
    }
}
