//! Scene-file parsing: defaults, every kind of bad input, and the messages' key paths.

use super::*;
use crate::testutil::{assert_close, assert_vec_close};

fn parse_ok(text: &str) -> Scene {
    parse(text, "test.toml", &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn parse_err(text: &str) -> String {
    match parse(text, "test.toml", &LoadOptions::default()) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[track_caller]
fn assert_err(text: &str, wanted: &[&str]) {
    let msg = parse_err(text);
    for w in wanted {
        assert!(msg.contains(w), "message {msg:?} lacks {w:?}");
    }
    assert!(msg.starts_with("test.toml"), "message {msg:?} does not name the file");
}

#[test]
fn empty_file_gives_the_documented_defaults() {
    let s = parse_ok("");
    assert_eq!(s.model, SpecularModel::BlinnPhong);
    assert_eq!(s.image, ImageSettings::default());
    assert_eq!(s.camera, default_camera());
    assert!(s.objects.is_empty() && s.lights.is_empty());
}

#[test]
fn a_full_scene() {
    let s = parse_ok(
        r#"
        model = "phong"
        ambient = 0.1
        background = [0.1, 0.2, 0.3]
        [image]
        width = 320
        height = 200
        samples = 3
        encoding = "linear"
        [camera]
        projection = "perspective"
        eye = [0, 0, 8]
        fov_deg = 40
        [[sphere]]
        center = [1, 0, 0]
        radius = 0.5
        tessellation = { segments = 16, rings = 8 }
        shading = "gouraud"
        [sphere.material]
        kd = [0.8, 0.2, 0.2]
        ks = 0.5
        shininess = 64
        [[light]]
        type = "spot"
        position = [0, 0, 5]
        direction = [0, 0, -2]
        attenuation = [1, 0.1, 0.01]
        focus = 8
        outer_angle_deg = 30
        "#,
    );
    assert_eq!(s.model, SpecularModel::Phong);
    assert_vec_close(s.ambient, Rgb::splat(0.1), 0.0);
    assert_eq!((s.image.width, s.image.height, s.image.samples), (320, 200, 3));
    assert_eq!(s.image.encoding, Encoding::Linear);
    assert!(
        matches!(s.camera.projection, Projection::Perspective { fov_y } if (fov_y - 40f64.to_radians()).abs() < 1e-15)
    );
    assert_eq!(s.objects[0].shading, Shading::Gouraud);
    assert_close(s.objects[0].material.alpha, 64.0, 0.0);
    let Emitter::Spot { cone, attenuation, .. } = s.lights[0].emitter else { panic!("not a spot") };
    assert_vec_close(cone.axis(), -DVec3::Z, 0.0);
    assert_close(cone.focus(), 8.0, 0.0);
    assert_close(attenuation.a2, 0.01, 0.0);
}

#[test]
fn heightfield_kinds() {
    let s = parse_ok(
        r#"
        [[heightfield]]
        kind = "bumps"
        domain = { min = [-3, -2], max = [3, 2] }
        bumps = [{ center = [0, 0], height = 0.5, width = 0.4 }, { center = [1, 1], height = -0.2, width = 0.3 }]
        [[heightfield]]
        kind = "waves"
        base = -1
        waves = [{ amplitude = 0.1, wavelength = 2, direction = [0, 3] }]
        [[heightfield]]
        kind = "plane"
        "#,
    );
    assert_eq!(s.objects.len(), 3);
    let Surface::Heightfield(h) = &s.objects[1].surface else { panic!() };
    let HeightKind::Waves(w) = h.kind() else { panic!() };
    assert_vec_close(w[0].direction.extend(0.0), DVec3::Y, 0.0);
    assert_close(h.base(), -1.0, 0.0);
}

#[test]
fn toml_syntax_errors_give_the_line() {
    assert_err("model = \"phong\"\n[image\nwidth = 3", &["test.toml:2:"]);
    assert_err("[image]\nwidth = 3\nwidth = 4", &["test.toml:3:"]);
}

#[test]
fn unknown_keys_are_refused_with_line_and_name() {
    assert_err("[image]\nwidht = 10", &["test.toml:2:", "widht"]);
    assert_err("[[light]]\ntype = \"point\"\nposition = [0,0,1]\ncolour = 1", &["test.toml:4:", "colour"]);
    assert_err("spheres = []", &["spheres"]);
}

#[test]
fn wrong_types_name_the_key_path() {
    assert_err(
        "[[light]]\ntype = \"point\"\nposition = [0,0,1]\n[[light]]\ntype = \"directional\"\ndirection = \"down\"",
        &["test.toml:6:", "light[1].direction"],
    );
    assert_err("[image]\nwidth = -5", &["image.width", "test.toml:2:"]);
    assert_err("[image]\nwidth = 1.5", &["image.width"]);
    assert_err("[[sphere]]\n[sphere.material]\nkd = [1, 2]", &["sphere[0].material.kd", "test.toml:3:"]);
    assert_err("[[sphere]]\n[sphere.material]\nkd = \"red\"", &["sphere[0].material.kd"]);
    assert_err("model = \"gouraud\"", &["model", "phong", "blinn-phong"]);
    assert_err("[[light]]\nposition = [0,0,1]", &["light[0]", "type"]);
}

#[test]
fn nan_and_infinite_numbers_are_refused() {
    assert_err("[[sphere]]\nradius = nan", &["sphere[0].radius", "not a finite number"]);
    assert_err("[[sphere]]\ncenter = [0, inf, 0]", &["sphere[0].center[1]"]);
    assert_err("ambient = -inf", &["ambient"]);
    assert_err("[camera]\nview_height = inf", &["camera.view_height"]);
}

#[test]
fn negative_or_zero_sizes_are_refused() {
    assert_err("[[sphere]]\nradius = -1", &["sphere[0].radius", "> 0"]);
    assert_err("[[sphere]]\nradius = 0", &["sphere[0].radius"]);
    assert_err("[[sphere]]\n[sphere.material]\nshininess = -2", &["sphere[0].material.shininess"]);
    assert_err("[[sphere]]\n[sphere.material]\nks = [0, -0.1, 0]", &["sphere[0].material.ks", "negative"]);
    assert_err(
        "[[heightfield]]\nkind = \"bumps\"\nbumps = [{ height = 1, width = 0 }]",
        &["heightfield[0].bumps[0].width"],
    );
    assert_err(
        "[[heightfield]]\nkind = \"plane\"\ndomain = { min = [1, 0], max = [0, 1] }",
        &["heightfield[0].domain"],
    );
}

#[test]
fn zero_length_directions_are_refused() {
    assert_err(
        "[[light]]\ntype = \"directional\"\ndirection = [0, 0, 0]",
        &["light[0].direction", "zero length"],
    );
    assert_err(
        "[[light]]\ntype = \"spot\"\nposition = [0,0,1]\ndirection = [0, 0, 0]",
        &["light[0].direction"],
    );
    assert_err("[camera]\nup = [0, 0, 0]", &["camera.up"]);
    assert_err("[camera]\nup = [0, 0, 1]", &["camera.up", "parallel"]);
    assert_err("[camera]\neye = [0, 0, 0]", &["camera.target", "camera.eye"]);
    assert_err(
        "[[heightfield]]\nkind = \"waves\"\nwaves = [{ amplitude = 1, wavelength = 1, direction = [0, 0] }]",
        &["heightfield[0].waves[0].direction"],
    );
}

#[test]
fn attenuation_must_stay_positive_at_every_distance() {
    let light = |a: &str| format!("[[light]]\ntype = \"point\"\nposition = [0,0,1]\nattenuation = {a}");
    assert_err(&light("[0, 0, 1]"), &["light[0].attenuation", "> 0"]);
    assert_err(&light("[1, -0.5, 0]"), &["light[0].attenuation"]);
    assert_err(&light("[1, -2, 1]"), &["light[0].attenuation"]);
    assert_err(&light("[-1, 0, 0]"), &["light[0].attenuation"]);
    parse_ok(&light("[1, -1, 1]"));
    parse_ok(&light("[0.5, 0, 0]"));
}

#[test]
fn outer_angle_must_be_inside_0_180() {
    let spot = |a: &str| {
        format!("[[light]]\ntype = \"spot\"\nposition = [0,0,1]\ndirection = [0,0,-1]\nouter_angle_deg = {a}")
    };
    for bad in ["0", "180", "-5", "270"] {
        assert_err(&spot(bad), &["light[0].outer_angle_deg", "(0, 180)"]);
    }
    parse_ok(&spot("0.0001"));
    parse_ok(&spot("179.9999"));
}

#[test]
fn samples_and_sizes_have_limits() {
    assert_err("[image]\nsamples = 0", &["image.samples"]);
    assert_err("[image]\nsamples = 1000", &["image.samples"]);
    assert_err("[image]\nwidth = 0", &["image.width"]);
    assert_err("[image]\nwidth = 100000", &["image.width"]);
    assert_err("[image]\nwidth = 16384\nheight = 16384", &["budget"]);
    assert_err("[image]\nwidth = 8192\nheight = 8192\nsamples = 16", &["budget"]);
    assert_err("[image]\nwidth = 99999999999", &["image.width"]);
}

#[test]
fn keys_a_kind_does_not_use_are_refused() {
    assert_err(
        "[[light]]\ntype = \"directional\"\ndirection = [0,0,-1]\nposition = [1,1,1]",
        &["light[0].position", "directional"],
    );
    assert_err("[[light]]\ntype = \"point\"\nposition = [0,0,1]\nfocus = 3", &["light[0].focus"]);
    assert_err(
        "[[light]]\ntype = \"point\"\nposition = [0,0,1]\ndirection = [0,0,1]",
        &["light[0].direction"],
    );
    assert_err("[camera]\nfov_deg = 30", &["camera.fov_deg", "orthographic"]);
    assert_err("[camera]\nprojection = \"perspective\"\nview_height = 3", &["camera.view_height"]);
    assert_err(
        "[[heightfield]]\nkind = \"plane\"\nwaves = [{ amplitude = 1, wavelength = 1 }]",
        &["heightfield[0].waves", "plane"],
    );
    assert_err("[[sphere]]\nshading = \"flat\"", &["sphere[0].shading", "tessellation"]);
    assert_err("[[light]]\ntype = \"spot\"\nposition = [0,0,1]", &["light[0].direction", "required"]);
}

#[test]
fn tessellation_limits() {
    assert_err(
        "[[sphere]]\ntessellation = { segments = 2, rings = 4 }",
        &["sphere[0].tessellation.segments"],
    );
    assert_err("[[sphere]]\ntessellation = { segments = 8, rings = 1 }", &["sphere[0].tessellation.rings"]);
    assert_err(
        "[[sphere]]\ntessellation = { segments = 100000, rings = 4 }",
        &["sphere[0].tessellation.segments"],
    );
}

#[test]
fn too_many_lights() {
    let text: String = (0..=limits::MAX_LIGHTS)
        .map(|_| "[[light]]\ntype = \"directional\"\ndirection = [0,0,-1]\n")
        .collect();
    assert_err(&text, &["light", "limit"]);
}

#[test]
fn heightmap_paths_stay_inside_the_scene_folder() {
    let dir = std::env::temp_dir().join(format!("phongfig-hm-{}", std::process::id()));
    let inner = dir.join("scenes");
    std::fs::create_dir_all(&inner).unwrap();
    let img = image::GrayImage::from_fn(4, 3, |x, y| image::Luma([(x * 60 + y * 10) as u8]));
    img.save(dir.join("outside.png")).unwrap();
    img.save(inner.join("inside.png")).unwrap();
    let scene = |p: &str| format!("[[heightfield]]\nkind = \"image\"\nimage = \"{p}\"\nheight_scale = 0.5");
    let opts = |allow| LoadOptions {
        base_dir: Some(inner.clone()),
        allow_outside_paths: allow,
        ..LoadOptions::default()
    };
    let ok = parse(&scene("inside.png"), "s.toml", &opts(false)).unwrap();
    let Surface::Heightfield(h) = &ok.objects[0].surface else { panic!() };
    let HeightKind::Image(map) = h.kind() else { panic!() };
    assert_eq!((map.width, map.height), (4, 3));
    let err = parse(&scene("../outside.png"), "s.toml", &opts(false)).unwrap_err().to_string();
    assert!(err.contains("heightfield[0].image") && err.contains("--allow-outside-paths"), "{err}");
    parse(&scene("../outside.png"), "s.toml", &opts(true)).unwrap();
    let err = parse(&scene("missing.png"), "s.toml", &opts(false)).unwrap_err().to_string();
    assert!(err.contains("missing.png"), "{err}");
    std::fs::write(inner.join("garbage.png"), b"not a png").unwrap();
    let err = parse(&scene("garbage.png"), "s.toml", &opts(false)).unwrap_err().to_string();
    assert!(err.contains("garbage.png"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn line_column_counts_characters() {
    assert_eq!(line_column("ab\nαβγ = x", 3 + 6), (2, 4));
    assert_eq!(line_column("", 10), (1, 1));
}

#[test]
fn all_tessellations_together_have_a_budget() {
    let one = "[[sphere]]\ntessellation = { segments = 1024, rings = 512 }\n";
    parse_ok(&one.repeat(2));
    assert_err(&one.repeat(5), &["polygons", "limit"]);
}

#[test]
fn magnitudes_stay_where_the_f32_shader_is_exact() {
    assert_err("background = 1e39", &["background[0]", "beyond"]);
    assert_err(
        "[[light]]\ntype = \"directional\"\ndirection = [0,0,-1]\nintensity = 1e10",
        &["light[0].intensity[0]"],
    );
    assert_err("[[sphere]]\n[sphere.material]\nshininess = 1e300", &["sphere[0].material.shininess"]);
    assert_err("[[sphere]]\nradius = 1e-25", &["sphere[0].radius", "at least"]);
    assert_err("[[sphere]]\ncenter = [1e30, 0, 0]", &["sphere[0].center[0]"]);
    assert_err(
        "[[heightfield]]\nkind = \"bumps\"\nbumps = [{ height = 1, width = 1e-170 }]",
        &["heightfield[0].bumps[0].width"],
    );
    assert_err(
        "[[heightfield]]\nkind = \"waves\"\nwaves = [{ amplitude = 1, wavelength = 1e-310 }]",
        &["heightfield[0].waves[0].wavelength"],
    );
    assert_err(
        "[[light]]\ntype = \"point\"\nposition = [0,0,1]\nattenuation = [1e-10, 0, 0]",
        &["light[0].attenuation", "a0"],
    );
    assert_err(
        "[[light]]\ntype = \"point\"\nposition = [0,0,1]\nattenuation = [1, 1e12, 0]",
        &["light[0].attenuation[1]"],
    );
    parse_ok("[[sphere]]\nradius = 1e-6\n[[sphere]]\nradius = 1e6\n[sphere.material]\nshininess = 1e6");
}

#[test]
fn background_none_is_transparent() {
    let s = parse_ok("background = \"none\"\n[[sphere]]\n");
    assert!(s.image.transparent && s.background == Rgb::ZERO);
    assert!(!parse_ok("background = 0.2").image.transparent);
    assert_err("background = \"red\"", &["background", "\"none\""]);
}
