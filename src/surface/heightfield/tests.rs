//! Heightfield tests: heights and gradients by hand, bounds, and the march against brute force.

use super::*;
use crate::testutil::{assert_close, assert_vec_close};

fn bumps() -> Heightfield {
    let b = |x, y, height, width| Bump { center: DVec2::new(x, y), height, width };
    let kind =
        HeightKind::Bumps(vec![b(0.0, 0.0, 0.6, 0.5), b(1.0, -0.5, 0.3, 0.25), b(-1.2, 0.8, -0.2, 0.4)]);
    Heightfield::new(kind, 0.1, DVec2::splat(-2.0), DVec2::splat(2.0))
}

fn waves() -> Heightfield {
    let kind = HeightKind::Waves(vec![
        Wave { amplitude: 0.1, wavelength: 0.7, direction: DVec2::X, phase: 0.3 },
        Wave { amplitude: 0.05, wavelength: 0.31, direction: DVec2::new(0.6, 0.8), phase: 0.0 },
    ]);
    Heightfield::new(kind, 0.0, DVec2::splat(-2.0), DVec2::splat(2.0))
}

pub(super) fn image() -> Heightfield {
    let (w, h) = (9, 7);
    let samples =
        (0..w * h).map(|i| (((i % w) as f32 * 0.7).sin() * ((i / w) as f32 * 0.9).cos()).abs()).collect();
    let kind = HeightKind::Image(HeightMap { width: w, height: h, samples, scale: 0.4 });
    Heightfield::new(kind, 0.0, DVec2::new(-2.0, -1.5), DVec2::new(2.0, 1.5))
}

/// The direction of a ray coming down at `elevation` (radians) above the xy-plane, from
/// `azimuth` (radians from +x).
pub(super) fn downwards(elevation: f64, azimuth: f64) -> DVec3 {
    -DVec3::new(azimuth.cos() * elevation.cos(), azimuth.sin() * elevation.cos(), elevation.sin())
}

#[test]
fn bump_height_and_gradient_by_hand() {
    let h = Heightfield::new(
        HeightKind::Bumps(vec![Bump { center: DVec2::ZERO, height: 2.0, width: 1.0 }]),
        0.5,
        DVec2::splat(-3.0),
        DVec2::splat(3.0),
    );
    assert_close(h.height(DVec2::ZERO), 2.5, 1e-15);
    // At r = w: h = 2·e^(−1/2) = 1.2130613, ∂h/∂x = −x/w²·h = −1.2130613.
    assert_close(h.height(DVec2::X), 0.5 + 2.0 * (-0.5f64).exp(), 1e-15);
    assert_vec_close(h.gradient(DVec2::X).extend(0.0), DVec3::new(-2.0 * (-0.5f64).exp(), 0.0, 0.0), 1e-15);
}

#[test]
fn wave_height_by_hand() {
    let h = Heightfield::new(
        HeightKind::Waves(vec![Wave { amplitude: 0.2, wavelength: 4.0, direction: DVec2::X, phase: 0.0 }]),
        0.0,
        DVec2::splat(-3.0),
        DVec2::splat(3.0),
    );
    // x = 1 is a quarter wavelength: the crest, slope 0.
    assert_close(h.height(DVec2::new(1.0, 0.7)), 0.2, 1e-15);
    assert_close(h.gradient(DVec2::new(1.0, 0.0)).length(), 0.0, 1e-15);
    // At x = 0 the slope is A·2π/λ = 0.1π.
    assert_close(h.gradient(DVec2::ZERO).x, 0.1 * std::f64::consts::PI, 1e-15);
}

#[test]
fn analytic_gradient_matches_finite_differences() {
    for hf in [bumps(), waves(), image()] {
        for i in 0..200 {
            let k = f64::from(i);
            let p = DVec2::new((k * 0.37).sin() * 1.4, (k * 0.73).cos() * 1.1);
            let fd = hf.normal_finite_difference(p, 1e-6);
            assert_vec_close(hf.normal(p), fd, 1e-6);
        }
    }
}

#[test]
fn catmull_rom_passes_through_the_samples() {
    let hf = image();
    let HeightKind::Image(map) = &hf.kind else { unreachable!() };
    for (r, c) in [(0usize, 0usize), (3, 4), (6, 8), (2, 7)] {
        let p = DVec2::new(-2.0 + 4.0 * c as f64 / 8.0, 1.5 - 3.0 * r as f64 / 6.0);
        assert_close(hf.height(p), 0.4 * f64::from(map.samples[r * 9 + c]), 1e-7);
    }
}

#[test]
fn bounds_contain_the_surface_and_lipschitz_bounds_the_slope() {
    for hf in [bumps(), waves(), image()] {
        let (lo, hi) = hf.z_range();
        for i in 0..2000 {
            let k = f64::from(i);
            let p = DVec2::new((k * 0.123).sin() * 2.0, (k * 0.311).cos() * 1.5);
            let z = hf.height(p);
            assert!(z >= lo - 1e-12 && z <= hi + 1e-12, "{z} not in [{lo}, {hi}]");
            assert!(hf.gradient(p).length() <= hf.lipschitz + 1e-12);
        }
    }
}

/// The first sign change of f found by tiny uniform steps.
fn brute_first_root(hf: &Heightfield, ray: &Ray) -> Option<f64> {
    let (t0, t1) = hf.clip(ray)?;
    let n = 200_000;
    let mut prev = hf.f(ray, t0);
    for i in 1..=n {
        let t = t0 + (t1 - t0) * f64::from(i) / f64::from(n);
        let f = hf.f(ray, t);
        if f.signum() != prev.signum() {
            return Some(t);
        }
        prev = f;
    }
    None
}

#[test]
fn marching_finds_the_first_hit_even_at_grazing_angles() {
    for hf in [bumps(), waves(), image()] {
        let mut hits = 0;
        for i in 0..60 {
            let k = f64::from(i);
            // Elevation from 60° down to 1.5°: the low ones skim the crests.
            let elevation = (60.0 - k).max(1.5).to_radians();
            let azimuth = k * 0.7;
            let dir = downwards(elevation, azimuth);
            let target = DVec3::new((k * 0.3).sin() * 0.8, (k * 0.5).cos() * 0.8, 0.0);
            let ray = Ray { origin: target - 6.0 * dir, dir };
            let got = hf.intersect(&ray).map(|h| h.t);
            let want = brute_first_root(&hf, &ray);
            match (got, want) {
                (Some(t), Some(w)) => {
                    assert!((t - w).abs() < 1e-3, "ray {i}: {t} vs {w}");
                    assert!(hf.f(&ray, t).abs() < 1e-9, "ray {i} not on the surface");
                    hits += 1;
                }
                (None, None) => {}
                other => panic!("ray {i}: {other:?}"),
            }
        }
        assert!(hits > 30, "{hits}");
    }
}

/// Checks the grid's bounds at many points of the domain: h, |∇h| and the Hessian's norm
/// (from differences of the analytic gradient) within each cell's.
fn assert_cell_bounds_hold(hf: &Heightfield) {
    let grid = hf.grid.as_ref().expect("every kind but the plane gets a grid");
    let size = hf.max - hf.min;
    for i in 0..20_000 {
        let k = f64::from(i);
        let u = DVec2::new(0.5 + 0.5 * (k * 0.1234).sin(), 0.5 + 0.5 * (k * 0.3111).cos());
        let p = hf.min + u * size;
        let cell = (p - hf.min) / grid.cell;
        let (ci, cj) = ((cell.x as usize).min(grid.nx - 1), (cell.y as usize).min(grid.ny - 1));
        let b = grid.bounds[cj * grid.nx + ci];
        let z = hf.height(p);
        assert!(b.lo <= z && z <= b.hi, "{z} not in [{}, {}] at {p}", b.lo, b.hi);
        assert!(hf.gradient(p).length() <= b.k, "slope above {} at {p}", b.k);
        let step = 1e-5;
        // A heightmap's second derivatives jump across cell edges: differences there are
        // of two patches.
        let near_edge = |c: f64| (c - c.round()).abs() < 2.0 * step / grid.cell.min_element();
        if near_edge(cell.x) || near_edge(cell.y) {
            continue;
        }
        let hx = (hf.gradient(p + DVec2::X * step) - hf.gradient(p - DVec2::X * step)) / (2.0 * step);
        let hy = (hf.gradient(p + DVec2::Y * step) - hf.gradient(p - DVec2::Y * step)) / (2.0 * step);
        let (mean, half, off) = ((hx.x + hy.y) / 2.0, (hx.x - hy.y) / 2.0, (hx.y + hy.x) / 2.0);
        let norm = mean.abs() + (half * half + off * off).sqrt();
        assert!(norm <= b.m + 1e-6, "curvature {norm} above {} at {p}", b.m);
    }
}

#[test]
fn cell_bounds_contain_the_surface_and_its_slope() {
    for hf in [bumps(), waves(), image()] {
        assert_cell_bounds_hold(&hf);
    }
    let hf = bumps();
    let grid = hf.grid.as_ref().unwrap();
    assert!(grid.nx > 4 && grid.ny > 4, "{}×{}", grid.nx, grid.ny);
    // Far from the bumps the bounds are nearly flat, near them well under the global K.
    let corner = grid.bounds[0];
    assert!(corner.hi - corner.lo < 1e-3 && corner.k < 1e-2 && corner.m < 0.1, "{corner:?}");
    assert!(grid.bounds.iter().all(|c| c.k <= hf.lipschitz * (1.0 + 1e-9)));
    let (lo, hi) = hf.z_range();
    assert!(hi < 0.1 + 0.6 + 0.3 && lo > 0.1 - 0.2, "tighter than the sums: [{lo}, {hi}]");
}

/// A heightmap with sharp steps between neighbours, where Catmull-Rom overshoots most.
#[test]
fn heightmap_cell_bounds_hold_on_steps_and_spikes() {
    let (w, h) = (7, 6);
    let samples = (0..w * h).map(|i| if (i % w + i / w) % 3 == 0 { 1.0 } else { 0.0 }).collect();
    let kind = HeightKind::Image(HeightMap { width: w, height: h, samples, scale: -0.7 });
    assert_cell_bounds_hold(&Heightfield::new(kind, 0.2, DVec2::new(-1.0, -2.0), DVec2::new(3.0, 1.0)));
}

#[test]
fn grid_march_agrees_with_the_global_march() {
    for hf in [bumps(), waves(), image()] {
        assert_grid_march_agrees(&hf);
    }
}

fn assert_grid_march_agrees(with_grid: &Heightfield) {
    let without = Heightfield { grid: None, ..with_grid.clone() };
    let mut hits = 0;
    for i in 0..400 {
        let k = f64::from(i);
        let elevation = (0.5 + 89.0 * ((k * 0.618).fract())).to_radians();
        let azimuth = k * 2.3;
        let dir = downwards(elevation, azimuth);
        let target = DVec3::new((k * 0.37).sin() * 1.9, (k * 0.53).cos() * 1.9, 0.1 + 0.3 * (k * 0.7).sin());
        let ray = Ray { origin: target - 8.0 * dir, dir };
        match (with_grid.intersect(&ray), without.intersect(&ray)) {
            (Some(a), Some(b)) => {
                // Both stop within the tolerance of f, so at grazing angles t may differ more.
                assert!((a.t - b.t).abs() < 1e-6, "ray {i}: {} vs {}", a.t, b.t);
                hits += 1;
            }
            (None, None) => {}
            other => panic!("ray {i}: {other:?}"),
        }
    }
    assert!(hits > 200, "{hits}");
}

#[test]
fn a_far_away_ray_still_ends() {
    // At t ≈ 1e15 an ulp of t is 0.125: steps below half of that must still move on
    // (whether the ray then hits is up to rounding); a million units away it must hit.
    for hf in [bumps(), waves()] {
        for dir in [-DVec3::Z, DVec3::new(0.3, 0.2, -1.0).normalize()] {
            for distance in [1e6, 1e15] {
                let ray = Ray { origin: DVec3::new(0.1, 0.2, 0.0) - distance * dir, dir };
                let hit = hf.intersect(&ray);
                if distance < 1e9 {
                    let p = hit.expect("the ray comes down inside the domain").point;
                    assert!((p.z - hf.height(p.truncate())).abs() < 1e-6, "{p}");
                }
            }
        }
    }
}

#[test]
fn plane_is_hit_exactly_and_only_inside_the_domain() {
    let hf = Heightfield::new(HeightKind::Plane, 0.25, DVec2::splat(-1.0), DVec2::splat(1.0));
    let ray = Ray { origin: DVec3::new(0.5, 0.5, 2.0), dir: DVec3::new(0.0, -0.6, -0.8) };
    let hit = hf.intersect(&ray).unwrap();
    assert_close(hit.point.z, 0.25, 1e-15);
    assert_vec_close(hit.normal, DVec3::Z, 0.0);
    let outside = Ray { origin: DVec3::new(0.5, 1.5, 2.0), dir: -DVec3::Z };
    assert!(hf.intersect(&outside).is_none());
}

#[test]
fn an_eye_on_the_surface_sees_nothing_at_t_zero() {
    // From a point exactly on the surface (z = h), looking down into it, along it or up:
    // never a hit at t = 0; looking down across a valley, the far side.
    for hf in [bumps(), waves(), image()] {
        for i in 0..50 {
            let k = f64::from(i);
            let xy = DVec2::new((k * 0.7).sin(), (k * 0.3).cos());
            let origin = xy.extend(hf.height(xy));
            let dir = DVec3::new((k * 1.3).cos(), (k * 1.3).sin(), (k * 0.37).sin()).normalize();
            if let Some(hit) = hf.intersect(&Ray { origin, dir }) {
                assert!(hit.t > 0.0, "{i}: t = {}", hit.t);
            }
        }
    }
    let plane = Heightfield::new(HeightKind::Plane, 0.5, DVec2::splat(-1.0), DVec2::splat(1.0));
    let on = Ray { origin: DVec3::new(0.0, 0.0, 0.5), dir: DVec3::new(0.6, 0.0, -0.8) };
    assert!(plane.intersect(&on).is_none());
}

#[test]
fn accessors_agree_with_the_constructor() {
    let hf = Heightfield::new(HeightKind::Plane, 5.0, DVec2::splat(-1.0), DVec2::splat(2.0));
    assert_eq!((hf.base(), hf.min(), hf.max()), (5.0, DVec2::splat(-1.0), DVec2::splat(2.0)));
    assert_eq!(hf.height(DVec2::ZERO), 5.0);
    assert_eq!(hf.z_range(), (5.0, 5.0));
    let fd = hf.clone().with_normals(Normals::FiniteDifference { step: 1e-3 });
    assert_eq!(fd.normals(), Normals::FiniteDifference { step: 1e-3 });
    assert!(matches!(fd.kind(), HeightKind::Plane));
}

#[test]
fn bicubic_patches_equal_the_weighted_samples() {
    let hf = image();
    let HeightKind::Image(map) = hf.kind() else { unreachable!() };
    let patches = hf.bicubic.as_ref().expect("a small map gets patches");
    let size = hf.max - hf.min;
    for i in 0..5000 {
        let k = f64::from(i);
        let g = DVec2::new(4.0 + 4.0 * (k * 0.377).sin(), 3.0 + 3.0 * (k * 0.911).cos());
        let (h, grad) = map.sample(g, size);
        let (hp, gp) = patches.value_and_gradient(g);
        assert_close(hp, h, 1e-12);
        assert_close(patches.value(g), h, 1e-12);
        assert_vec_close(gp.extend(0.0), grad.extend(0.0), 1e-11);
    }
}

/// The normal a hit gets from the march's last evaluation is the normal at the hit point,
/// bit for bit, for every kind and at grazing angles too.
#[test]
fn a_hits_normal_is_the_normal_at_its_point() {
    for hf in [bumps(), waves(), image()] {
        let mut hits = 0;
        for i in 0..300 {
            let k = f64::from(i);
            let elevation = (1.0 + 80.0 * ((k * 0.618).fract())).to_radians();
            let azimuth = k * 2.3;
            let dir = downwards(elevation, azimuth);
            let target = DVec3::new((k * 0.37).sin() * 1.5, (k * 0.53).cos() * 1.2, 0.1);
            let Some(hit) = hf.intersect(&Ray { origin: target - 6.0 * dir, dir }) else { continue };
            assert_eq!(hit.normal, hf.normal(hit.point.truncate()), "ray {i}");
            hits += 1;
        }
        assert!(hits > 200, "{hits}");
    }
}

/// Heightmaps one sample wide or tall, a single patch and a single sample (their patches
/// degenerate along an axis) are hit where f first changes sign, as larger ones are.
#[test]
fn thin_heightmaps_are_hit_at_the_first_root() {
    for (w, h) in [(1, 1), (1, 5), (5, 1), (2, 2), (3, 2)] {
        let samples = (0..w * h).map(|i| 0.2 + 0.6 * ((i as f32) * 0.77).sin().abs()).collect();
        let kind = HeightKind::Image(HeightMap { width: w, height: h, samples, scale: 0.5 });
        let hf = Heightfield::new(kind, 0.0, DVec2::new(-1.5, -1.0), DVec2::new(1.5, 1.0));
        let mut hits = 0;
        for i in 0..40 {
            let k = f64::from(i);
            let elevation = (5.0 + 2.0 * k).to_radians();
            let azimuth = k * 0.9;
            let dir = downwards(elevation, azimuth);
            let target = DVec3::new((k * 0.37).sin(), (k * 0.53).cos() * 0.8, 0.2);
            let ray = Ray { origin: target - 5.0 * dir, dir };
            match (hf.intersect(&ray).map(|hit| hit.t), brute_first_root(&hf, &ray)) {
                (Some(t), Some(want)) => {
                    assert!((t - want).abs() < 1e-3, "{w}×{h}, ray {i}: {t} vs {want}");
                    hits += 1;
                }
                (None, None) => {}
                other => panic!("{w}×{h}, ray {i}: {other:?}"),
            }
        }
        assert!(hits > 20, "{w}×{h}: {hits} hits");
    }
}

/// Bounds over a rectangle hold for h, |∇h| and the Hessian's norm (by differences) at
/// points inside it, lie within the domain's heights and are tighter somewhere; a
/// rectangle round the whole domain gets the domain's heights.
#[test]
fn bounds_over_a_rectangle_hold_inside_it() {
    for hf in [bumps(), waves(), image()] {
        let (z_lo, z_hi) = hf.z_range();
        let mut tighter = false;
        for i in 0..200 {
            let k = f64::from(i);
            let c = DVec2::new((k * 0.37).sin() * 1.6, (k * 0.53).cos() * 1.2);
            let half = DVec2::new(0.01 + 0.2 * (k * 0.7).sin().abs(), 0.01 + 0.3 * (k * 0.3).cos().abs());
            let b = hf.bounds_over(c - half, c + half).unwrap();
            assert!(b.lo >= z_lo - 1e-12 && b.hi <= z_hi + 1e-12, "[{}, {}] in [{z_lo}, {z_hi}]", b.lo, b.hi);
            tighter |= b.hi - b.lo < 0.5 * (z_hi - z_lo);
            for j in 0..50 {
                let s = f64::from(j);
                let p = c + half * DVec2::new((s * 0.9).sin(), (s * 1.3).cos()) * 0.999;
                if p.cmplt(hf.min()).any() || p.cmpgt(hf.max()).any() {
                    continue;
                }
                let z = hf.height(p);
                assert!(z >= b.lo - 1e-12 && z <= b.hi + 1e-12, "{z} not in [{}, {}]", b.lo, b.hi);
                assert!(hf.gradient(p).length() <= b.k + 1e-9, "slope at {p}");
                let e = 1e-5;
                let dx = (hf.gradient(p + DVec2::X * e) - hf.gradient(p - DVec2::X * e)) / (2.0 * e);
                assert!(dx.length() <= b.m * (1.0 + 1e-4) + 1e-6, "curvature at {p}");
            }
        }
        assert!(tighter, "some rectangle bounds h tighter than the domain");
        let whole = hf.bounds_over(hf.min() - 1.0, hf.max() + 1.0).unwrap();
        assert_eq!((whole.lo, whole.hi), (z_lo, z_hi), "beyond the domain: all of it");
    }
}

/// The levels of blocks give bounds that hold those of every cell the rectangle overlaps
/// (folded one by one here), and are those exactly where it overlaps at most 2 × 2 cells.
#[test]
fn bounds_over_levels_hold_the_cells_they_cover() {
    for hf in [bumps(), waves(), image()] {
        let grid = hf.grid.as_ref().unwrap();
        for i in 0..300 {
            let k = f64::from(i);
            let c = DVec2::new((k * 0.37).sin() * 2.2, (k * 0.53).cos() * 1.7);
            let half = DVec2::new(0.3 * (k * 0.7).sin().abs(), 1.2 * (k * 0.3).cos().abs().powi(3));
            let (lo, hi) = (c - half, c + half);
            let got = grid.over(hf.min(), lo, hi);
            let index = |x: f64, cell: f64, n: usize| (((x / cell).max(0.0)) as usize).min(n - 1);
            let (i0, i1) = (
                index(lo.x - hf.min().x, grid.cell.x, grid.nx),
                index(hi.x - hf.min().x, grid.cell.x, grid.nx),
            );
            let (j0, j1) = (
                index(lo.y - hf.min().y, grid.cell.y, grid.ny),
                index(hi.y - hf.min().y, grid.cell.y, grid.ny),
            );
            let mut exact = bounds::CellBounds { lo: f64::INFINITY, hi: f64::NEG_INFINITY, k: 0.0, m: 0.0 };
            for j in j0..=j1 {
                for i in i0..=i1 {
                    let b = grid.bounds[j * grid.nx + i];
                    exact = bounds::CellBounds {
                        lo: exact.lo.min(b.lo),
                        hi: exact.hi.max(b.hi),
                        k: exact.k.max(b.k),
                        m: exact.m.max(b.m),
                    };
                }
            }
            assert!(
                got.lo <= exact.lo && got.hi >= exact.hi && got.k >= exact.k && got.m >= exact.m,
                "{got:?} vs {exact:?}"
            );
            if i1 - i0 <= 1 && j1 - j0 <= 1 {
                assert_eq!(got, exact);
            }
        }
    }
}
