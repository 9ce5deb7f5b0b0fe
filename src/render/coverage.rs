//! Analytic silhouette coverage: the exact share of a pixel covered by a disc.
//!
//! With G(X, Y) the area of the disc x² + y² ≤ r² where x ≤ X and y ≤ Y, the area inside
//! the rectangle [x0, x1] × [y0, y1] is G(x1, y1) − G(x0, y1) − G(x1, y0) + G(x0, y0).
//! G is integrated in closed form with H(x) = ∫ √(r² − x²) dx = ½(x·√(r² − x²) + r²·asin(x/r)).
//! Everything is in pixel units, where the values are of the order of r² and f64 keeps
//! about 1e-11 of a pixel.
//!
//! Coverage antialiasing composites an edge pixel from each sphere's exact coverage
//! ([`disc_rect_area`]) and its f64 shading, front to back (`edge_pixel`).
#![allow(non_snake_case)] // N as in the lecture.

use crate::camera::Camera;
use crate::lighting::{Lighting, Material, shade};
use crate::scene::Scene;
use glam::DVec3;

/// A sphere as coverage compositing sees it.
pub(crate) struct EdgeSphere<'a> {
    /// Centre relative to the eye, in camera axes (right, up, back).
    pub c: DVec3,
    /// Centre in the world.
    pub center: DVec3,
    /// Radius.
    pub radius: f64,
    /// Its material.
    pub material: &'a Material,
}

/// Area of the disc of radius `r` centred at (cx, cy) inside [x0, x1] × [y0, y1].
#[must_use]
pub fn disc_rect_area(cx: f64, cy: f64, r: f64, x0: f64, x1: f64, y0: f64, y1: f64) -> f64 {
    let g = |x: f64, y: f64| corner_area(x - cx, y - cy, r);
    (g(x1, y1) - g(x0, y1) - g(x1, y0) + g(x0, y0)).clamp(0.0, (x1 - x0) * (y1 - y0))
}

/// G(X, Y): area of the origin-centred disc of radius r with x ≤ X and y ≤ Y.
fn corner_area(x: f64, y: f64, r: f64) -> f64 {
    let xc = x.clamp(-r, r);
    if y <= -r || xc <= -r {
        return 0.0;
    }
    let h_int = |t: f64| {
        let t = t.clamp(-r, r);
        0.5 * (t * (r * r - t * t).max(0.0).sqrt() + r * r * (t / r).clamp(-1.0, 1.0).asin())
    };
    if y >= r {
        return 2.0 * (h_int(xc) - h_int(-r));
    }
    // |x| < w is where the chord at height y is inside the disc.
    let w = (r * r - y * y).max(0.0).sqrt();
    // On |x| < w the column below y has height y + h(x); outside it, 2h(x) if y > 0, else 0.
    let middle = |a: f64, b: f64| if b > a { y * (b - a) + h_int(b) - h_int(a) } else { 0.0 };
    let outer = |a: f64, b: f64| if b > a && y > 0.0 { 2.0 * (h_int(b) - h_int(a)) } else { 0.0 };
    outer(-r, xc.min(-w)) + middle(-w, xc.min(w)) + outer(w, xc)
}

/// An edge pixel composited from each sphere's exact coverage and its
/// shading averaged over the 4 × 4 sub-samples inside its disc, in f64.
pub(crate) fn edge_pixel(scene: &Scene, step: [f64; 2], spheres: &[EdgeSphere], i: u32, j: u32) -> DVec3 {
    let (colour, left) = edge_pixel_over(scene, step, spheres, i, j);
    colour + left * scene.background
}

/// [`edge_pixel`] before the background: the spheres' colour, weighted by their coverage
/// (premultiplied), and the share of the pixel they leave uncovered.
pub(crate) fn edge_pixel_over(
    scene: &Scene,
    step: [f64; 2],
    spheres: &[EdgeSphere],
    i: u32,
    j: u32,
) -> (DVec3, f64) {
    let (sx, sy) = (step[0], step[1]);
    let (w, h) = (f64::from(scene.image.width), f64::from(scene.image.height));
    // Pixel rectangle on the image plane (y up).
    let x0 = (f64::from(i) - 0.5 * w) * sx;
    let y1 = (0.5 * h - f64::from(j)) * sy;
    let lighting = scene.lighting();
    let mut layers: Vec<(f64, f64, DVec3)> = Vec::new();
    for s in spheres {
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
            if let Some((c, d)) = shade_exact(&scene.camera, s, (px - cx) * sx, (py - cy) * sy, &lighting) {
                (sum, depth, count) = (sum + c, depth + d, count + 1);
            }
        }
        if count == 0 {
            // No sub-sample inside: the disc point nearest the pixel centre.
            let (dx, dy) = (px0 + 0.5 - cx, py0 + 0.5 - cy);
            let k = (r * (1.0 - 1e-9)) / dx.hypot(dy).max(f64::MIN_POSITIVE);
            let Some((c, d)) = shade_exact(&scene.camera, s, dx * k * sx, dy * k * sy, &lighting) else {
                continue;
            };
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
    (colour, left)
}

/// The f64 model and the hit's depth (along the view, from the image plane) at offset
/// (dx, dy) from a sphere's centre on the image plane, if the sample hits it in front of
/// the image plane (the far side when the eye is inside).
fn shade_exact(cam: &Camera, s: &EdgeSphere, dx: f64, dy: f64, lighting: &Lighting) -> Option<(DVec3, f64)> {
    let z2 = s.radius * s.radius - dx * dx - dy * dy;
    if z2 < 0.0 {
        return None;
    }
    let centre = -s.c.z;
    let z = if centre - z2.sqrt() > 0.0 { z2.sqrt() } else { -z2.sqrt() };
    if centre - z <= 0.0 {
        return None;
    }
    let offset = dx * cam.right + dy * cam.up - z * cam.forward;
    let N = offset / s.radius;
    let colour = shade(s.center + offset, N.normalize(), -cam.forward, s.material, lighting).total();
    Some((colour, centre - z))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::assert_close;
    use std::f64::consts::PI;

    #[test]
    fn whole_disc_and_quarters() {
        assert_close(disc_rect_area(0.0, 0.0, 1.0, -2.0, 2.0, -2.0, 2.0), PI, 1e-14);
        assert_close(disc_rect_area(0.0, 0.0, 1.0, 0.0, 2.0, 0.0, 2.0), PI / 4.0, 1e-14);
        assert_close(disc_rect_area(0.0, 0.0, 1.0, -2.0, 2.0, 0.0, 2.0), PI / 2.0, 1e-14);
        assert_close(disc_rect_area(0.0, 0.0, 1.0, 2.0, 3.0, -1.0, 1.0), 0.0, 0.0);
    }

    #[test]
    fn circular_segment() {
        // The segment beyond x = 0.5 of the unit disc: r²·acos(d/r) − d·√(r² − d²).
        let want = (0.5f64).acos() - 0.5 * 0.75f64.sqrt();
        assert_close(disc_rect_area(0.0, 0.0, 1.0, 0.5, 2.0, -2.0, 2.0), want, 1e-14);
        assert_close(disc_rect_area(0.0, 0.0, 1.0, -2.0, 2.0, -2.0, -0.5), want, 1e-14);
    }

    #[test]
    fn matches_dense_sampling_on_edge_pixels() {
        // A big disc in pixel units; pixels straddling its edge at several angles.
        let (cx, cy, r) = (0.37, -0.21, 40.3);
        for k in 0..24 {
            let a = f64::from(k) * 0.27;
            let (px, py) = ((cx + r * a.cos()).floor(), (cy + r * a.sin()).floor());
            let n = 2000;
            let mut inside = 0u64;
            for j in 0..n {
                for i in 0..n {
                    let x = px + (f64::from(i) + 0.5) / f64::from(n);
                    let y = py + (f64::from(j) + 0.5) / f64::from(n);
                    inside += u64::from((x - cx).powi(2) + (y - cy).powi(2) <= r * r);
                }
            }
            let want = inside as f64 / f64::from(n * n);
            assert_close(disc_rect_area(cx, cy, r, px, px + 1.0, py, py + 1.0), want, 1e-4);
        }
    }

    #[test]
    fn disc_smaller_than_a_pixel() {
        assert_close(disc_rect_area(0.5, 0.5, 0.1, 0.0, 1.0, 0.0, 1.0), PI * 0.01, 1e-15);
        assert_close(disc_rect_area(0.0, 0.5, 0.1, 0.0, 1.0, 0.0, 1.0), PI * 0.005, 1e-15);
    }
}
