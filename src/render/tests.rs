//! Renderer tests: formula values at known pixels, supersampling, layers, determinism and
//! the hard numerical cases that need a whole image.

use super::*;
use crate::camera::{Camera, Projection};
use crate::color::{Encoding, encode_channel};
use crate::lighting::{Attenuation, Emitter, Light, Material, SpecularModel, SpotCone};
use crate::scene::{ImageSettings, Object, Scene, Shading};
use crate::surface::{PolySphere, Sphere, Surface};
use crate::testutil::assert_close;
use glam::DVec3;

fn sphere_object(center: DVec3, radius: f64, material: Material) -> Object {
    Object { surface: Surface::Sphere(Sphere { center, radius }), material, shading: Shading::Phong }
}

fn head_on_light() -> Light {
    Light { intensity: Rgb::ONE, emitter: Emitter::Directional { direction: -DVec3::Z } }
}

fn scene_with(objects: Vec<Object>, lights: Vec<Light>, size: u32) -> Scene {
    Scene {
        image: ImageSettings { width: size, height: size, ..ImageSettings::default() },
        objects,
        lights,
        ..Scene::default()
    }
}

/// A camera at `eye` looking at the origin, +y up.
fn looking_at_origin(eye: DVec3, projection: Projection) -> Camera {
    Camera::look_at(eye, DVec3::ZERO, DVec3::Y, projection).unwrap()
}

fn px(p: &Pixmap, x: u32, y: u32) -> [u8; 3] {
    let c = p.pixel(x, y).unwrap();
    [c.red(), c.green(), c.blue()]
}

#[test]
fn centre_pixel_is_the_formula_value() {
    // Odd size: the centre pixel's sample is exactly on the axis, N = V = L = z.
    let m = Material {
        k_a: Rgb::splat(0.2),
        k_d: Rgb::new(0.5, 0.3, 0.1),
        k_s: Rgb::splat(0.25),
        alpha: 10.0,
        ..Material::default()
    };
    let mut scene = scene_with(vec![sphere_object(DVec3::ZERO, 1.0, m)], vec![head_on_light()], 101);
    scene.ambient = Rgb::splat(0.5);
    let img = render(&scene).unwrap();
    let want = Rgb::splat(0.1) + m.k_d + m.k_s;
    let c = px(&img, 50, 50);
    for ch in 0..3 {
        assert_eq!(c[ch], encode_channel(want[ch], Encoding::Srgb), "channel {ch}");
    }
    // A corner pixel misses the sphere: background.
    assert_eq!(px(&img, 0, 0), [0, 0, 0]);
}

#[test]
fn off_centre_pixel_matches_the_model() {
    let m = Material { k_d: Rgb::splat(0.7), k_s: Rgb::splat(0.3), alpha: 20.0, ..Material::default() };
    let light = Light {
        intensity: Rgb::splat(1.5),
        emitter: Emitter::Point {
            position: DVec3::new(2.0, 3.0, 4.0),
            attenuation: Attenuation { a0: 1.0, a1: 0.1, a2: 0.01 },
        },
    };
    let scene = scene_with(vec![sphere_object(DVec3::ZERO, 1.0, m)], vec![light], 64);
    let linear = render_linear(&scene, &[Layer::Total]).unwrap().remove(0);
    // Pixel (40, 20): the sample at its centre.
    let (u, v) = sample_uv(40, 20, 0, 0, 1, 64, 64);
    let (x, y) = (u * 2.5, v * 2.5);
    let p = DVec3::new(x, y, (1.0 - x * x - y * y).sqrt());
    let lighting = Lighting { I_a: Rgb::ZERO, lights: &scene.lights, model: SpecularModel::BlinnPhong };
    let want = shade(p, p, DVec3::Z, &m, &lighting).total();
    let got = linear.pixels[20 * 64 + 40];
    assert!((got - want).abs().max_element() < 1e-12, "{got} vs {want}");
}

#[test]
fn supersamples_are_averaged_in_linear() {
    // A 1×1 image whose 2×2 samples: half the view is an emissive sphere edge... use a
    // sphere covering exactly the left half-plane's samples: centre far left, huge radius.
    let m = Material { k_e: Rgb::ONE, k_d: Rgb::ZERO, ..Material::default() };
    let big = sphere_object(DVec3::new(-1e3, 0.0, 0.0), 1e3, m);
    let mut scene = scene_with(vec![big], vec![], 1);
    scene.image.samples = 2;
    let linear = render_linear(&scene, &[Layer::Total]).unwrap().remove(0);
    assert_close(linear.pixels[0].x, 0.5, 1e-15);
    // Linear 0.5 is sRGB 188, not 128: averaging happened before encoding.
    assert_eq!(px(&render(&scene).unwrap(), 0, 0), [188, 188, 188]);
}

#[test]
fn layers_sum_to_the_total() {
    let m = Material {
        k_e: Rgb::splat(0.05),
        k_a: Rgb::splat(0.3),
        k_d: Rgb::splat(0.6),
        k_s: Rgb::splat(0.4),
        alpha: 16.0,
    };
    let light = Light {
        intensity: Rgb::ONE,
        emitter: Emitter::Directional { direction: DVec3::new(-1.0, -1.0, -1.0).normalize() },
    };
    let mut scene = scene_with(vec![sphere_object(DVec3::ZERO, 1.0, m)], vec![light], 48);
    scene.ambient = Rgb::splat(0.2);
    scene.image.samples = 3;
    let layers = [
        Layer::Total,
        Layer::Term(Term::Emission),
        Layer::Term(Term::Ambient),
        Layer::Term(Term::Diffuse),
        Layer::Term(Term::Specular),
    ];
    let imgs = render_linear(&scene, &layers).unwrap();
    for i in 0..imgs[0].pixels.len() {
        let hit_sum: Rgb = imgs[1..].iter().map(|img| img.pixels[i]).sum();
        // Background (black) appears in every layer, so the sum equals the total.
        assert!((hit_sum - imgs[0].pixels[i]).abs().max_element() < 1e-12);
    }
}

#[test]
fn identical_bytes_whatever_the_thread_count() {
    let m = Material { k_d: Rgb::splat(0.7), k_s: Rgb::splat(0.5), alpha: 40.0, ..Material::default() };
    let mut scene = scene_with(vec![sphere_object(DVec3::ZERO, 1.0, m)], vec![head_on_light()], 96);
    scene.image.samples = 2;
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| render(&scene).unwrap()).data().to_vec()
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(7));
}

fn polygonal(shading: Shading, segments: usize, rings: usize) -> Scene {
    let poly = PolySphere::new(Sphere { center: DVec3::ZERO, radius: 1.0 }, segments, rings);
    let m = Material { k_d: Rgb::splat(0.8), k_s: Rgb::splat(0.4), alpha: 20.0, ..Material::default() };
    let light = Light {
        intensity: Rgb::ONE,
        emitter: Emitter::Directional { direction: DVec3::new(-0.5, -0.6, -1.0).normalize() },
    };
    scene_with(vec![Object { surface: Surface::Polygonal(poly), material: m, shading }], vec![light], 80)
}

#[test]
fn flat_shading_is_one_colour_per_polygon() {
    let scene = polygonal(Shading::Flat, 10, 6);
    let prepared = Prepared::new(&scene);
    let Precomputed::PerFace(faces) = &prepared.precomputed[0] else { panic!("flat precomputes per face") };
    let aspect = 1.0;
    for j in 0..80 {
        for i in 0..80 {
            let (u, v) = sample_uv(i, j, 0, 0, 1, 80, 80);
            let ray = scene.camera.ray(u, v, aspect);
            let Some(hit) = scene.objects[0].surface.intersect(&ray) else {
                continue;
            };
            let t = prepared.trace(&ray).unwrap();
            assert_eq!(t, faces[hit.patch.unwrap().face]);
        }
    }
}

#[test]
fn gouraud_and_phong_agree_at_vertices_and_differ_inside() {
    let g = polygonal(Shading::Gouraud, 12, 8);
    let p = polygonal(Shading::Phong, 12, 8);
    let (pg, pp) = (Prepared::new(&g), Prepared::new(&p));
    let Surface::Polygonal(poly) = &g.objects[0].surface else { unreachable!() };
    // A ray straight at a front vertex.
    let v = poly.vertices.iter().copied().find(|v| v.z > 0.5 && v.y.abs() > 0.1).unwrap();
    let ray = Ray { origin: v + DVec3::Z * 5.0, dir: -DVec3::Z };
    let (tg, tp) = (pg.trace(&ray).unwrap(), pp.trace(&ray).unwrap());
    assert!((tg.total() - tp.total()).abs().max_element() < 1e-9);
    // The images as a whole differ (Gouraud smears the highlight).
    assert_ne!(render(&g).unwrap().data(), render(&p).unwrap().data());
}

#[test]
fn unit_sphere_from_a_million_units_shades_like_from_ten() {
    let m = Material { k_d: Rgb::splat(0.6), k_s: Rgb::splat(0.4), alpha: 30.0, ..Material::default() };
    let light = Light {
        intensity: Rgb::ONE,
        emitter: Emitter::Directional { direction: DVec3::new(-1.0, -1.0, -2.0).normalize() },
    };
    let near = scene_with(vec![sphere_object(DVec3::ZERO, 1.0, m)], vec![light], 64);
    let mut far = near.clone();
    far.camera = looking_at_origin(DVec3::new(0.0, 0.0, 1e6), Projection::Orthographic { view_height: 2.5 });
    assert_eq!(render(&near).unwrap().data(), render(&far).unwrap().data());
}

#[test]
fn spheres_of_radius_1e_minus_6_and_1e6_look_alike() {
    let m = Material { k_d: Rgb::splat(0.6), k_s: Rgb::splat(0.4), alpha: 30.0, ..Material::default() };
    let light = Light {
        intensity: Rgb::ONE,
        emitter: Emitter::Directional { direction: DVec3::new(-1.0, -1.0, -2.0).normalize() },
    };
    let reference = render(&scene_with(vec![sphere_object(DVec3::ZERO, 1.0, m)], vec![light], 64)).unwrap();
    for r in [1e-6, 1e6] {
        let mut s = scene_with(vec![sphere_object(DVec3::ZERO, r, m)], vec![light], 64);
        s.camera = looking_at_origin(
            DVec3::new(0.0, 0.0, 10.0 * r),
            Projection::Orthographic { view_height: 2.5 * r },
        );
        let img = render(&s).unwrap();
        let max_diff = img.data().iter().zip(reference.data()).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
        assert!(max_diff <= 1, "radius {r}: {max_diff} levels");
    }
}

#[test]
fn hostile_values_give_no_nan_born_pixels() {
    // Shininess 0 and 1e6, a light on the surface, one inside, a spot near 180°, and as
    // many lights as a scene may have, each a million times too bright: every pixel
    // finite, clamped, never wrapped to dark.
    let shiny = Material { k_d: Rgb::splat(0.5), k_s: Rgb::ONE, alpha: 1e6, ..Material::default() };
    let matte = Material { k_s: Rgb::ONE, alpha: 0.0, ..Material::default() };
    let mut lights = vec![
        Light {
            intensity: Rgb::ONE,
            emitter: Emitter::Point {
                position: DVec3::new(0.0, 0.0, 1.0),
                attenuation: Attenuation::default(),
            },
        },
        Light {
            intensity: Rgb::ONE,
            emitter: Emitter::Point {
                position: DVec3::new(0.1, 0.0, 0.0),
                attenuation: Attenuation::default(),
            },
        },
        Light {
            intensity: Rgb::ONE,
            emitter: Emitter::Spot {
                position: DVec3::new(0.0, 0.0, 5.0),
                attenuation: Attenuation::default(),
                cone: SpotCone::new(-DVec3::Z, 0.0, 179.9999f64.to_radians()).unwrap(),
            },
        },
    ];
    let bright = Light { intensity: Rgb::splat(1e6), ..head_on_light() };
    lights.resize(crate::limits::MAX_LIGHTS, bright);
    let objects = vec![
        sphere_object(DVec3::new(-0.6, 0.0, 0.0), 0.5, shiny),
        sphere_object(DVec3::new(0.6, 0.0, 0.0), 0.5, matte),
    ];
    let scene = scene_with(objects, lights, 40);
    let linear = render_linear(&scene, &[Layer::Total]).unwrap().remove(0);
    assert!(linear.pixels.iter().all(|p| p.is_finite() && p.min_element() >= 0.0));
    let img = render(&scene).unwrap();
    let (cx, cy) = (scene.camera.project(DVec3::new(0.6, 0.0, 0.5), 40.0, 40.0).unwrap().x as u32, 20);
    assert_eq!(px(&img, cx, cy), [255, 255, 255]);
}

#[test]
fn nearest_object_wins() {
    let red = Material { k_e: Rgb::new(1.0, 0.0, 0.0), k_d: Rgb::ZERO, ..Material::default() };
    let blue = Material { k_e: Rgb::new(0.0, 0.0, 1.0), k_d: Rgb::ZERO, ..Material::default() };
    let scene = scene_with(
        vec![sphere_object(DVec3::ZERO, 1.0, red), sphere_object(DVec3::new(0.0, 0.0, 2.0), 0.5, blue)],
        vec![],
        21,
    );
    assert_eq!(px(&render(&scene).unwrap(), 10, 10), [0, 0, 255]);
}

/// Scenes of analytic spheres with every light kind, for comparing the two paths.
fn sphere_scenes() -> Vec<Scene> {
    let m1 = Material {
        k_a: Rgb::splat(0.1),
        k_d: Rgb::new(0.7, 0.4, 0.2),
        k_s: Rgb::splat(0.5),
        alpha: 40.0,
        ..Material::default()
    };
    let m2 = Material {
        k_e: Rgb::new(0.0, 0.02, 0.0),
        k_d: Rgb::splat(0.5),
        k_s: Rgb::splat(0.8),
        alpha: 500.0,
        ..Material::default()
    };
    let lights = vec![
        Light {
            intensity: Rgb::splat(0.6),
            emitter: Emitter::Directional { direction: DVec3::new(-1.0, -0.5, -1.0).normalize() },
        },
        Light {
            intensity: Rgb::new(1.0, 0.8, 0.6),
            emitter: Emitter::Point {
                position: DVec3::new(2.0, 2.0, 3.0),
                attenuation: Attenuation { a0: 1.0, a1: 0.1, a2: 0.05 },
            },
        },
        Light {
            intensity: Rgb::new(0.3, 0.5, 1.5),
            emitter: Emitter::Spot {
                position: DVec3::new(-1.0, 2.0, 4.0),
                attenuation: Attenuation::default(),
                cone: SpotCone::new(DVec3::new(0.2, -0.5, -1.0), 6.0, 0.5).unwrap(),
            },
        },
    ];
    let objects = vec![
        sphere_object(DVec3::new(-0.4, 0.1, 0.0), 0.7, m1),
        sphere_object(DVec3::new(0.6, -0.3, 0.5), 0.45, m2),
    ];
    let mut out = Vec::new();
    for model in [SpecularModel::BlinnPhong, SpecularModel::Phong] {
        for projection in
            [Projection::Orthographic { view_height: 2.5 }, Projection::Perspective { fov_y: 0.5 }]
        {
            let mut s = scene_with(objects.clone(), lights.clone(), 120);
            s.model = model;
            s.ambient = Rgb::splat(0.3);
            s.camera = looking_at_origin(DVec3::new(0.5, 1.0, 6.0), projection);
            out.push(s);
        }
    }
    out
}

#[test]
fn fast_path_agrees_with_the_f64_path() {
    for (n, scene) in sphere_scenes().iter().enumerate() {
        for samples in [1, 2] {
            let mut scene = scene.clone();
            scene.image.samples = samples;
            assert!(fast::supports(&scene));
            let fast = render(&scene).unwrap();
            let exact = encode(&render_linear(&scene, &[Layer::Total]).unwrap()[0], Encoding::Srgb);
            let diffs: Vec<u8> = fast.data().iter().zip(exact.data()).map(|(a, b)| a.abs_diff(*b)).collect();
            let max = diffs.iter().max().copied().unwrap();
            let differing = diffs.chunks(4).filter(|p| p.iter().any(|&d| d > 0)).count();
            let share = differing as f64 / f64::from(120 * 120);
            // Silhouette samples whose f32 and f64 discriminants disagree may flip.
            let flips = diffs.chunks(4).filter(|p| p.iter().any(|&d| d > 1)).count();
            assert!(max <= 1 || flips <= 3, "scene {n}, {samples} spp: max {max}, {flips} pixels > 1 level");
            assert!(share < 0.01, "scene {n}, {samples} spp: {share} of pixels differ");
        }
    }
}

/// RMS difference in levels over the pixels where `a` or `b` differ from `bg` partially
/// (the silhouette band of the 1-sample image and its neighbours).
fn rms_levels(a: &Pixmap, b: &Pixmap) -> f64 {
    let sum: f64 = a.data().iter().zip(b.data()).map(|(x, y)| f64::from(x.abs_diff(*y)).powi(2)).sum();
    (sum / a.data().len() as f64).sqrt()
}

#[test]
fn coverage_antialiasing_beats_supersampling_at_silhouettes() {
    let mut scene = sphere_scenes().remove(0);
    let mut dense = scene.clone();
    dense.image.samples = 16;
    let want = encode(&render_linear(&dense, &[Layer::Total]).unwrap()[0], Encoding::Srgb);
    let error = |antialias, samples| {
        let mut s = scene.clone();
        s.image.antialias = antialias;
        s.image.samples = samples;
        rms_levels(&render(&s).unwrap(), &want)
    };
    let coverage = error(crate::scene::Antialias::Coverage, 1);
    let one = error(crate::scene::Antialias::Supersample, 1);
    let four = error(crate::scene::Antialias::Supersample, 2);
    assert!(coverage < 0.5 * four && four < one, "RMS levels: coverage {coverage}, 2×2 {four}, 1 {one}");
    scene.image.antialias = crate::scene::Antialias::Coverage;
    assert!(render_linear(&scene, &[Layer::Total]).is_err(), "the f64 path refuses coverage");
}

#[test]
fn spheres_behind_or_around_the_eye_look_the_same_on_both_paths() {
    let m = Material { k_e: Rgb::splat(0.1), k_d: Rgb::splat(0.7), ..Material::default() };
    let light = Light {
        intensity: Rgb::ONE,
        emitter: Emitter::Point { position: DVec3::new(0.0, 0.0, 9.0), attenuation: Attenuation::default() },
    };
    let cases = [
        // Behind the orthographic image plane (the eye is at z = 10).
        (sphere_object(DVec3::new(0.0, 0.0, 20.0), 1.0, m), Projection::Orthographic { view_height: 2.5 }),
        // The image plane inside the sphere: the far side shows.
        (sphere_object(DVec3::new(0.0, 0.0, 10.0), 1.0, m), Projection::Orthographic { view_height: 2.5 }),
        // The perspective eye inside the sphere.
        (sphere_object(DVec3::new(0.0, 0.0, 10.5), 3.0, m), Projection::Perspective { fov_y: 0.8 }),
    ];
    for (k, (object, projection)) in cases.into_iter().enumerate() {
        let mut scene = scene_with(vec![object], vec![light], 64);
        scene.camera = looking_at_origin(DVec3::new(0.0, 0.0, 10.0), projection);
        let fast = render(&scene).unwrap();
        let exact = encode(&render_linear(&scene, &[Layer::Total]).unwrap()[0], Encoding::Srgb);
        let worst = fast.data().iter().zip(exact.data()).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
        assert!(worst <= 1, "case {k}: {worst} levels apart");
    }
}

#[test]
fn coverage_with_a_silhouette_across_a_short_last_block() {
    // Widths that leave 7, 5 and 1 pixels in the last 8-pixel block, the sphere across the
    // right edge: every edge pixel is inside the row.
    for width in [63, 61, 57] {
        let m = Material { k_d: Rgb::splat(0.8), ..Material::default() };
        let mut scene =
            scene_with(vec![sphere_object(DVec3::new(1.3, 0.0, 0.0), 1.0, m)], vec![head_on_light()], 64);
        scene.image.width = width;
        scene.image.antialias = crate::scene::Antialias::Coverage;
        assert_eq!(render(&scene).unwrap().width(), width);
    }
}

#[test]
fn coverage_orders_overlapping_spheres_by_depth_at_the_pixel() {
    // A big red sphere whose nearest point is closest, and a small blue one in front of it
    // where they overlap on screen: the blue one must win at its silhouette.
    let red = Material { k_e: Rgb::new(1.0, 0.0, 0.0), k_d: Rgb::ZERO, ..Material::default() };
    let blue = Material { k_e: Rgb::new(0.0, 0.0, 1.0), k_d: Rgb::ZERO, ..Material::default() };
    let objects = vec![
        sphere_object(DVec3::new(0.0, 0.0, -10.0), 10.0, red),
        sphere_object(DVec3::new(10.0, 0.0, -2.0), 1.5, blue),
    ];
    let mut scene = scene_with(objects, vec![], 96);
    scene.camera =
        looking_at_origin(DVec3::new(0.0, 0.0, 10.0), Projection::Orthographic { view_height: 30.0 });
    let mut dense = scene.clone();
    dense.image.samples = 16;
    let want = encode(&render_linear(&dense, &[Layer::Total]).unwrap()[0], Encoding::Srgb);
    scene.image.antialias = crate::scene::Antialias::Coverage;
    let got = render(&scene).unwrap();
    let worst = got.data().iter().zip(want.data()).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
    assert!(worst <= 40, "{worst} levels from 16 × 16 supersampling");
}

#[test]
fn scenes_beyond_the_f32_safe_range_are_refused_like_files() {
    let m = Material { k_d: Rgb::splat(0.6), ..Material::default() };
    for (r, key) in [(1e-25, "sphere[0].radius"), (1e30, "sphere[0].center"), (1e30, "sphere[0].radius")] {
        let mut s = scene_with(vec![sphere_object(DVec3::ZERO, r, m)], vec![head_on_light()], 32);
        s.camera =
            looking_at_origin(DVec3::new(0.0, 0.0, 10.0), Projection::Orthographic { view_height: 2.5 });
        if key.ends_with("center") {
            s.objects[0].surface = Surface::Sphere(Sphere { center: DVec3::splat(r), radius: 1.0 });
        }
        let err = render(&s).unwrap_err().to_string();
        assert!(err.starts_with("scene: ") && err.contains(key), "{err}");
    }
    let mut bright = scene_with(vec![sphere_object(DVec3::ZERO, 1.0, m)], vec![head_on_light()], 16);
    bright.background = Rgb::splat(1e39);
    assert!(render(&bright).unwrap_err().to_string().contains("background[0]"));
}

#[test]
fn very_sharp_highlights_zoomed_in_stay_within_a_level_of_the_f64_path() {
    // Shininess 10⁶ … 10⁸, the camera zoomed onto the highlight so that it covers many
    // pixels: cosines within 10⁻⁸ of 1, which f32 cannot tell from 1 (or rounds above it).
    let l = DVec3::new(1.0, 1.0, 1.0).normalize();
    let light = Light { intensity: Rgb::ONE, emitter: Emitter::Directional { direction: -l } };
    for model in [SpecularModel::BlinnPhong, SpecularModel::Phong] {
        // Where N = H (Blinn-Phong) or R = V (Phong) on the unit sphere seen along −z.
        let spot = (l + DVec3::Z).normalize();
        for alpha in [1e6, 1e7, 1e8] {
            let m = Material { k_d: Rgb::splat(0.2), k_s: Rgb::ONE, alpha, ..Material::default() };
            let mut s = scene_with(vec![sphere_object(DVec3::ZERO, 1.0, m)], vec![light], 48);
            s.model = model;
            let width = 8.0 / alpha.sqrt(); // a few highlight widths
            let eye = DVec3::new(spot.x, spot.y, 10.0);
            s.camera = Camera::look_at(
                eye,
                DVec3::new(spot.x, spot.y, 0.0),
                DVec3::Y,
                Projection::Orthographic { view_height: width },
            )
            .unwrap();
            let fast = render(&s).unwrap();
            let exact = encode(&render_linear(&s, &[Layer::Total]).unwrap()[0], Encoding::Srgb);
            let worst = fast.data().iter().zip(exact.data()).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
            let lit = exact.data().chunks_exact(4).filter(|p| p[0] > 200).count();
            assert!(lit > 50, "{model:?} α {alpha}: the highlight covers {lit} pixels");
            assert!(worst <= 1, "{model:?} α {alpha}: {worst} levels from the f64 path");
        }
    }
}

#[test]
fn every_rule_of_the_model_agrees_on_both_paths() {
    // One scene per row of the table in `lighting`'s docs, where that rule decides the
    // pixels; the f32 lanes within one level of the f64 path on each.
    let plastic = Material {
        k_a: Rgb::splat(0.2),
        k_d: Rgb::new(0.7, 0.3, 0.2),
        k_s: Rgb::splat(0.8),
        alpha: 40.0,
        ..Material::default()
    };
    let point = |position: DVec3, attenuation: Attenuation| Light {
        intensity: Rgb::splat(1.5),
        emitter: Emitter::Point { position, attenuation },
    };
    let spot = |focus: f64, outer_deg: f64| Light {
        intensity: Rgb::splat(2.0),
        emitter: Emitter::Spot {
            position: DVec3::new(0.0, 0.0, 3.0),
            attenuation: Attenuation::default(),
            cone: SpotCone::new(-DVec3::Z, focus, outer_deg.to_radians()).unwrap(),
        },
    };
    let side = Light {
        intensity: Rgb::ONE,
        emitter: Emitter::Directional { direction: DVec3::new(-1.0, -0.3, -0.2).normalize() },
    };
    let cases: Vec<(&str, Material, Vec<Light>, SpecularModel)> = vec![
        (
            "I = k_e + k_a·I_a + the lights' sum",
            Material { k_e: Rgb::new(0.1, 0.0, 0.05), ..plastic },
            vec![head_on_light()],
            SpecularModel::BlinnPhong,
        ),
        (
            "no diffuse or specular where k_d = k_s = 0",
            Material { k_d: Rgb::ZERO, k_s: Rgb::ZERO, ..plastic },
            vec![head_on_light()],
            SpecularModel::Phong,
        ),
        ("nothing where N·L ≤ 0", plastic, vec![side], SpecularModel::Phong),
        ("directional L = −direction", plastic, vec![side, head_on_light()], SpecularModel::BlinnPhong),
        (
            "f_att quadratic and constant",
            plastic,
            vec![
                point(DVec3::new(1.0, 1.0, 2.0), Attenuation { a0: 0.5, a1: 0.3, a2: 0.2 }),
                point(DVec3::new(-2.0, 0.0, 1.0), Attenuation { a0: 2.0, a1: 0.0, a2: 0.0 }),
            ],
            SpecularModel::Phong,
        ),
        (
            "a light at the shaded point adds nothing",
            plastic,
            vec![point(DVec3::new(0.0, 0.0, 1.0), Attenuation::default())],
            SpecularModel::BlinnPhong,
        ),
        ("spot cutoff", plastic, vec![spot(1.0, 12.0)], SpecularModel::BlinnPhong),
        (
            "spot falloff, 0^0 = 1 and a sharp one",
            plastic,
            vec![spot(0.0, 30.0), spot(300.0, 60.0)],
            SpecularModel::Phong,
        ),
        (
            "Phong S",
            Material { alpha: 200.0, ..plastic },
            vec![side, point(DVec3::new(0.5, 1.0, 3.0), Attenuation::default())],
            SpecularModel::Phong,
        ),
        (
            "Blinn-Phong S",
            Material { alpha: 0.0, ..plastic },
            vec![point(DVec3::new(0.0, -3.0, -0.5), Attenuation::default()), head_on_light()],
            SpecularModel::BlinnPhong,
        ),
    ];
    for (rule, material, lights, model) in cases {
        let mut s = scene_with(vec![sphere_object(DVec3::ZERO, 1.0, material)], lights, 64);
        s.model = model;
        s.ambient = Rgb::splat(0.3);
        let fast = render(&s).unwrap();
        let exact = encode(&render_linear(&s, &[Layer::Total]).unwrap()[0], Encoding::Srgb);
        let worst = fast.data().iter().zip(exact.data()).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
        assert!(worst <= 1, "{rule}: {worst} levels apart");
        assert!(fast.data().chunks_exact(4).any(|p| p[0] > 10), "{rule}: the image is black");
    }
}

#[test]
fn a_transparent_background_gives_alpha_the_covered_share_on_both_paths() {
    let m = Material { k_d: Rgb::new(0.8, 0.4, 0.2), ..Material::default() };
    let mut s = scene_with(vec![sphere_object(DVec3::ZERO, 1.0, m)], vec![head_on_light()], 40);
    s.image.samples = 4;
    s.image.transparent = true;
    s.background = Rgb::new(1.0, 0.0, 1.0); // ignored
    let fast = render(&s).unwrap();
    let exact = render_layers_f64(&s, &[Layer::Total]).unwrap().remove(0);
    for img in [&fast, &exact] {
        assert_eq!(img.pixel(0, 0).unwrap().alpha(), 0, "a corner is empty");
        assert_eq!(img.pixel(20, 20).unwrap().alpha(), 255, "the centre is covered");
        let partial = img.pixels().iter().filter(|p| p.alpha() > 0 && p.alpha() < 255).count();
        assert!(partial > 20, "the silhouette is partly covered: {partial} pixels");
        assert!(img.pixels().iter().all(|p| p.red() >= p.blue()), "no magenta from the background");
    }
    let worst = fast.data().iter().zip(exact.data()).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
    assert!(worst <= 1, "{worst} levels apart");
    s.image.samples = 1;
    s.image.antialias = crate::scene::Antialias::Coverage;
    let covered = render(&s).unwrap();
    assert!(
        covered.pixels().iter().any(|p| p.alpha() > 0 && p.alpha() < 255),
        "coverage mode keeps partial alpha"
    );
}
