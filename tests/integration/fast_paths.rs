//! The fast path against the f64 path on every shipped scene and on scenes built to be
//! hard for it (grazing views of heightfields, fine tessellations, an eye on a heightfield
//! or inside a polygonal sphere): no channel may differ by more than one 8-bit level.

use phongfig::Scene;
use phongfig::render::{Layer, encode, fast, render, render_linear};

/// The largest channel difference between `render` (the fast path) and the f64 path, and
/// how many pixels differ at all.
pub fn fast_vs_f64(scene: &Scene) -> (u8, usize) {
    assert!(fast::supports(scene), "the fast path should take this scene");
    let fast = render(scene).unwrap();
    let exact = encode(&render_linear(scene, &[Layer::Total]).unwrap()[0], scene.image.encoding);
    let diffs = fast
        .data()
        .chunks_exact(4)
        .zip(exact.data().chunks_exact(4))
        .map(|(a, b)| (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap());
    diffs.fold((0, 0), |(max, n), d| (max.max(d), n + usize::from(d > 0)))
}

fn scenes_in(dir: &str) -> Vec<(String, Scene)> {
    let dir = crate::support::root().join(dir);
    let mut paths: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    paths.retain(|p| p.extension().is_some_and(|e| e == "toml"));
    paths.sort();
    paths.into_iter().map(|p| (p.display().to_string(), Scene::load(&p, false).unwrap())).collect()
}

/// Every shipped scene at its own size and samples.
#[test]
fn shipped_scenes_within_one_level_of_the_f64_path() {
    for (name, scene) in scenes_in("scenes") {
        let (max, n) = fast_vs_f64(&scene);
        eprintln!("{name}: max {max}, {n} pixels differ");
        assert!(max <= 1, "{name}: {max} levels ({n} pixels differ)");
    }
}

/// The speed-measurement scenes (grazing views, 128 × 64 spheres, a mixed scene), at 256².
#[test]
fn bench_scenes_within_one_level_of_the_f64_path() {
    for (name, mut scene) in scenes_in("benches/scenes") {
        (scene.image.width, scene.image.height) = (256, 256);
        let (max, n) = fast_vs_f64(&scene);
        eprintln!("{name}: max {max}, {n} pixels differ");
        assert!(max <= 1, "{name}: {max} levels ({n} pixels differ)");
    }
}

use glam::{DVec2, DVec3};
use phongfig::camera::{Camera, Projection, sample_uv};
use phongfig::color::Encoding;
use phongfig::lighting::{Attenuation, Emitter, Light, Material, Rgb, SpecularModel};
use phongfig::scene::{ImageSettings, Object, Shading};
use phongfig::surface::{Bump, HeightKind, HeightMap, Heightfield, Surface, Wave};

/// Each kind of heightfield, the plane included.
fn kinds() -> Vec<(&'static str, HeightKind)> {
    let b = |x, y, height, width| Bump { center: DVec2::new(x, y), height, width };
    let samples =
        (0..63).map(|i| ((i % 9) as f32 * 0.7).sin().abs() * ((i / 9) as f32 * 0.9).cos().abs()).collect();
    vec![
        ("plane", HeightKind::Plane),
        (
            "bumps",
            HeightKind::Bumps(vec![b(0.0, 0.0, 0.6, 0.5), b(1.0, -0.5, 0.3, 0.25), b(-1.2, 0.8, -0.2, 0.4)]),
        ),
        (
            "waves",
            HeightKind::Waves(vec![
                Wave { amplitude: 0.1, wavelength: 0.7, direction: DVec2::X, phase: 0.3 },
                Wave { amplitude: 0.05, wavelength: 0.31, direction: DVec2::new(0.6, 0.8), phase: 0.0 },
            ]),
        ),
        ("heightmap", HeightKind::Image(HeightMap { width: 9, height: 7, samples, scale: 0.4 })),
    ]
}

/// A heightfield over [−2, 2]² seen from `elevation_deg` above its base plane, 160 × 120,
/// under a low directional light and a close point light, shiny.
fn grazing_scene(kind: HeightKind, elevation_deg: f64, projection: Projection) -> Scene {
    let e = elevation_deg.to_radians();
    let target = DVec3::new(0.0, 0.0, 0.1);
    let eye = target + 6.0 * DVec3::new(0.0, -e.cos(), e.sin());
    let camera = Camera::look_at(eye, target, DVec3::Z, projection).unwrap();
    let material = Material {
        k_a: Rgb::splat(0.3),
        k_d: Rgb::splat(0.7),
        k_s: Rgb::splat(0.6),
        alpha: 40.0,
        ..Material::default()
    };
    let field = Heightfield::new(kind, 0.0, DVec2::splat(-2.0), DVec2::splat(2.0));
    let lights = vec![
        Light {
            intensity: Rgb::splat(1.0),
            emitter: Emitter::Directional { direction: DVec3::new(0.3, 0.9, -0.2).normalize() },
        },
        Light {
            intensity: Rgb::new(1.5, 1.2, 0.8),
            emitter: Emitter::Point {
                position: DVec3::new(0.5, 0.8, 0.7),
                attenuation: Attenuation { a0: 1.0, a1: 0.2, a2: 0.3 },
            },
        },
    ];
    Scene {
        model: SpecularModel::BlinnPhong,
        ambient: Rgb::splat(0.1),
        background: Rgb::new(0.2, 0.4, 0.9),
        image: ImageSettings {
            width: 160,
            height: 120,
            samples: 1,
            encoding: Encoding::Srgb,
            ..ImageSettings::default()
        },
        camera,
        objects: vec![Object { surface: Surface::Heightfield(field), material, shading: Shading::Phong }],
        lights,
    }
}

/// Views from 0.5° to 10° above every kind of heightfield, in perspective and
/// orthographically: the fast path within one level of the f64 path everywhere.
#[test]
fn grazing_views_within_one_level_of_the_f64_path() {
    for (name, kind) in kinds() {
        for elevation in [0.5, 2.0, 10.0] {
            for projection in
                [Projection::Perspective { fov_y: 0.6 }, Projection::Orthographic { view_height: 1.5 }]
            {
                let scene = grazing_scene(kind.clone(), elevation, projection);
                let (max, n) = fast_vs_f64(&scene);
                assert!(max <= 1, "{name} at {elevation}° ({projection:?}): {max} levels, {n} pixels");
            }
        }
    }
}

/// No holes at grazing angles: seen from 0.5° above a plane, every pixel whose ray meets
/// the plane inside the domain (worked out here, exactly) shows the plane, on both paths.
#[test]
fn no_holes_in_a_plane_seen_at_half_a_degree() {
    let scene = grazing_scene(HeightKind::Plane, 0.5, Projection::Perspective { fov_y: 0.6 });
    let background = phongfig::color::encode_rgb(scene.background, Encoding::Srgb);
    let (w, h) = (scene.image.width, scene.image.height);
    let fast = render(&scene).unwrap();
    let exact = encode(&render_linear(&scene, &[Layer::Total]).unwrap()[0], Encoding::Srgb);
    let mut inside = 0;
    for j in 0..h {
        for i in 0..w {
            let (u, v) = sample_uv(i, j, 0, 0, 1, w, h);
            let ray = scene.camera.ray(u, v, f64::from(w) / f64::from(h));
            let t = -ray.origin.z / ray.dir.z;
            let p = ray.at(t);
            // Well inside the domain (away from its edges, where rounding may decide).
            if !(t > 0.0 && p.x.abs() < 1.999 && p.y.abs() < 1.999) {
                continue;
            }
            inside += 1;
            let k = 4 * (j * w + i) as usize;
            for img in [&fast, &exact] {
                assert_ne!(img.data()[k..k + 3], background, "hole at pixel ({i}, {j})");
            }
        }
    }
    assert!(inside > 300, "{inside}");
}

/// A plane seen from far away through a narrow field of view (the same view from 10 to
/// 10⁶ units, where f32 positions relative to the plane lose digits; beyond 100
/// half-diagonals the plane is traced in f64), from 2° to 60° above it, under a point
/// light 0.2 above the surface and a sharp highlight: within one level.
#[test]
fn a_plane_seen_from_far_away_within_one_level_of_the_f64_path() {
    for distance in [10.0, 100.0, 1000.0, 1e4, 1e5, 1e6] {
        for elevation in [2.0f64, 15.0, 60.0] {
            let mut scene =
                grazing_scene(HeightKind::Plane, elevation, Projection::Perspective { fov_y: 0.6 });
            let e = elevation.to_radians();
            let target = DVec3::new(0.0, 0.0, 0.1);
            let eye = target + distance * DVec3::new(0.0, -e.cos(), e.sin());
            let fov_y = 2.0 * (0.3f64.tan() * 6.0 / distance).atan();
            scene.camera = Camera::look_at(eye, target, DVec3::Z, Projection::Perspective { fov_y }).unwrap();
            scene.lights[1].emitter = Emitter::Point {
                position: DVec3::new(0.3, 0.4, 0.2),
                attenuation: Attenuation { a0: 0.2, a1: 0.0, a2: 4.0 },
            };
            scene.objects[0].material.alpha = 400.0;
            let (max, n) = fast_vs_f64(&scene);
            assert!(max <= 1, "{distance} away at {elevation}°: {max} levels, {n} pixels");
        }
    }
}
