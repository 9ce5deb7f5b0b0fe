//! Scenes built in code meet the same rules, and the same messages, as scene files.

use super::*;
use crate::lighting::SpotCone;
use crate::scene::{LoadOptions, default_camera};
use crate::surface::{Bump, Wave};

fn lit_sphere() -> Scene {
    Scene {
        objects: vec![Object {
            surface: Surface::Sphere(Sphere { center: DVec3::ZERO, radius: 1.0 }),
            material: Material::default(),
            shading: Shading::Phong,
        }],
        lights: vec![Light { intensity: Rgb::ONE, emitter: Emitter::Directional { direction: -DVec3::Z } }],
        ..Scene::default()
    }
}

#[track_caller]
fn refused(scene: &Scene, key: &str, words: &[&str]) {
    let v = scene.check().expect_err("accepted");
    assert_eq!(v.key, key, "{v:?}");
    for w in words {
        assert!(v.message.contains(w), "{v:?} lacks {w:?}");
    }
    let e = scene.validate().unwrap_err().to_string();
    assert!(e.starts_with(&format!("scene: {key}: ")), "{e}");
}

#[test]
fn the_default_scene_and_every_shipped_scene_pass() {
    Scene::default().validate().unwrap();
    lit_sphere().validate().unwrap();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let scene = Scene::load(&path, false).unwrap();
            scene.validate().unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        }
    }
}

#[test]
fn a_nan_intensity_is_refused_not_rendered_black() {
    let mut s = lit_sphere();
    s.lights[0].intensity = Rgb::new(1.0, f64::NAN, 1.0);
    refused(&s, "light[0].intensity[1]", &["not a finite number"]);
}

#[test]
fn a_direction_that_is_not_unit_is_refused_not_rendered_five_times_too_bright() {
    let mut s = lit_sphere();
    s.lights[0].emitter = Emitter::Directional { direction: DVec3::new(0.0, 0.0, -5.0) };
    refused(&s, "light[0].direction", &["length 5", "unit"]);
    s.lights[0].emitter = Emitter::Directional { direction: DVec3::ZERO };
    refused(&s, "light[0].direction", &["length 0"]);
}

#[test]
fn a_negative_radius_is_refused() {
    let mut s = lit_sphere();
    s.objects[0].surface = Surface::Sphere(Sphere { center: DVec3::ZERO, radius: -1.0 });
    refused(&s, "sphere[0].radius", &["> 0"]);
}

#[test]
fn objects_are_numbered_per_kind_as_in_a_file() {
    let mut s = lit_sphere();
    let plane = Heightfield::new(HeightKind::Plane, 0.0, DVec2::splat(-1.0), DVec2::splat(1.0));
    let bad = Material { k_d: Rgb::splat(-0.5), ..Material::default() };
    s.objects
        .insert(0, Object { surface: Surface::Heightfield(plane), material: bad, shading: Shading::Phong });
    refused(&s, "heightfield[0].material.kd", &["negative"]);
    s.objects[0].material = Material::default();
    s.objects.push(Object { material: bad, ..s.objects[1].clone() });
    refused(&s, "sphere[1].material.kd", &["negative"]);
}

#[test]
fn heightfield_parts_are_checked() {
    let hf = |kind| {
        let mut s = lit_sphere();
        let h = Heightfield::new(kind, 0.0, DVec2::splat(-1.0), DVec2::splat(1.0));
        s.objects = vec![Object {
            surface: Surface::Heightfield(h),
            material: Material::default(),
            shading: Shading::Phong,
        }];
        s
    };
    let bump = Bump { center: DVec2::ZERO, height: 1.0, width: 0.0 };
    refused(&hf(HeightKind::Bumps(vec![bump])), "heightfield[0].bumps[0].width", &["> 0"]);
    refused(&hf(HeightKind::Bumps(vec![])), "heightfield[0].bumps", &["0 entries"]);
    let wave = Wave { amplitude: 1.0, wavelength: 1.0, direction: DVec2::new(3.0, 0.0), phase: 0.0 };
    refused(&hf(HeightKind::Waves(vec![wave])), "heightfield[0].waves[0].direction", &["unit"]);
}

#[test]
fn a_camera_frame_that_is_not_orthonormal_is_refused() {
    let mut s = lit_sphere();
    s.camera.up = DVec3::new(0.0, 2.0, 0.0);
    refused(&s, "camera.up", &["unit"]);
    s.camera = default_camera();
    s.camera.right = -s.camera.right;
    refused(&s, "camera.up", &["right-handed"]);
    s.camera = default_camera();
    s.camera.projection = Projection::Perspective { fov_y: std::f64::consts::PI };
    refused(&s, "camera.fov_deg", &["180 is not in (0, 180)"]);
}

#[test]
fn spot_cones_and_attenuation_are_checked() {
    let mut s = lit_sphere();
    let cone = SpotCone::new(-DVec3::Z, -1.0, 0.5).unwrap();
    let attenuation = Attenuation { a0: 1.0, a1: -2.0, a2: 1.0 };
    s.lights[0].emitter = Emitter::Spot { position: DVec3::Z, attenuation, cone };
    refused(&s, "light[0].attenuation", &["> 0 for every distance"]);
    s.lights[0].emitter = Emitter::Spot { position: DVec3::Z, attenuation: Attenuation::default(), cone };
    refused(&s, "light[0].focus", &["negative"]);
}

#[test]
fn coverage_is_refused_where_it_does_not_exist() {
    let mut s = lit_sphere();
    s.image.antialias = Antialias::Coverage;
    s.validate().unwrap();
    s.image.samples = 2;
    refused(&s, "image.samples", &["one sample"]);
    s.image.samples = 1;
    s.camera.projection = Projection::Perspective { fov_y: 0.5 };
    refused(&s, "image.antialias", &["orthographic"]);
}

#[test]
fn budgets_are_the_limits_modules() {
    let mut s = lit_sphere();
    s.image.width = 16384;
    s.image.height = 16384;
    refused(&s, "image", &["budget"]);
    s.image.width = 0;
    refused(&s, "image.width", &["1..=16384"]);
    let mut many = lit_sphere();
    many.lights = vec![many.lights[0]; limits::MAX_LIGHTS + 1];
    refused(&many, "light", &["limit"]);
}

#[test]
fn a_file_and_code_give_the_same_message() {
    let file = "[[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\nintensity = [1, -2, 1]";
    let from_file = Scene::from_toml(file, "s.toml", &LoadOptions::default()).unwrap_err().to_string();
    let mut s = lit_sphere();
    s.lights[0].intensity = Rgb::new(1.0, -2.0, 1.0);
    let from_code = s.validate().unwrap_err().to_string();
    assert_eq!(from_file.strip_prefix("s.toml"), from_code.strip_prefix("scene"));
}

#[test]
fn huge_and_tiny_numbers_print_in_exponent_form() {
    assert_eq!(show(1e308), "1e308");
    assert_eq!(show(-2.5e-7), "-2.5e-7");
    assert_eq!(show(270f64.to_radians().to_degrees()), "270");
    assert_eq!(show(0.5), "0.5");
    assert_eq!(show(f64::NAN), "NaN");
}
