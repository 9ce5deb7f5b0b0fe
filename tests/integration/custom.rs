//! Figures from a scene file (`phongfig terms`, `grid`, `grid --animate`): snapshots of one
//! of each from the shipped scenes (references in figures/examples/), their geometry, the
//! exact sum of the terms, and bad sweeps.

use crate::support::{Scratch, phongfig, root, stderr};
use phongfig::figures::custom::{self, GridOptions, Source, Sweep, Vary};
use phongfig::figures::{Format, Options, encode_canvas};
use phongfig::metrics::compare;
use phongfig::render::{Layer, render_linear};
use phongfig::scene::LoadOptions;
use phongfig::{Scene, lighting::Term};
use std::path::Path;

fn sphere_source<'a>(path: &'a Path, options: &'a LoadOptions) -> Source<'a> {
    Source { path, options }
}

fn small() -> LoadOptions {
    let set = ["image.width=160", "image.height=160"]
        .map(|s| phongfig::scene::Override::parse(s, "--set").unwrap());
    LoadOptions { overrides: set.to_vec(), ..LoadOptions::default() }
}

/// The example the README shows: α swept over Phong and Blinn-Phong, with ΔRMS and a profile.
fn example_grid() -> phongfig::draw::Canvas {
    let load = small();
    let sweep = Sweep {
        cols: Vary::parse("sphere[0].material.shininess=8,32,128").unwrap(),
        rows: Some(Vary::parse("model=phong,blinn-phong").unwrap()),
    };
    let options =
        GridOptions { delta: true, profile: Some(60), caption: Some("$α$ swept under both models.".into()) };
    let path = root().join("scenes/sphere.toml");
    let scenes = sweep.scenes(&sphere_source(&path, &load)).unwrap();
    custom::grid(&sweep, &scenes, &options, &Options::default()).unwrap()
}

fn example_terms() -> phongfig::draw::Canvas {
    let text = std::fs::read_to_string(root().join("scenes/terms.toml")).unwrap();
    let scene = Scene::from_toml(&text, "terms.toml", &LoadOptions::default()).unwrap();
    custom::terms(&scene, &Options::default()).unwrap()
}

/// Compares `png` with figures/examples/NAME (writes it when blessing).
fn snapshot(name: &str, png: &[u8]) {
    let reference = root().join("figures/examples").join(name);
    if std::env::var_os("PHONGFIG_BLESS").is_some() {
        std::fs::create_dir_all(reference.parent().unwrap()).unwrap();
        std::fs::write(&reference, png).unwrap();
        return;
    }
    let expected =
        image::open(&reference).unwrap_or_else(|e| panic!("{}: {e}", reference.display())).into_rgba8();
    let actual = image::load_from_memory(png).unwrap().into_rgba8();
    let c = compare(&expected, &actual, 2).unwrap_or_else(|| panic!("{name}: the size changed"));
    assert!(c.passes(0.0005), "{name}: {c:?}");
}

#[test]
fn the_example_grid_and_terms_match_their_references_and_keep_their_labels_apart() {
    for (name, canvas) in [("grid-shininess.png", example_grid()), ("terms.png", example_terms())] {
        assert!(canvas.overlapping_text().is_empty(), "{name}: {:?}", canvas.overlapping_text());
        assert!(canvas.out_of_bounds().is_empty(), "{name}: {:?}", canvas.out_of_bounds());
        assert!(canvas.labels_on_arrows().is_empty(), "{name}");
        snapshot(name, &encode_canvas(&canvas, Format::Png, None).unwrap());
    }
}

#[test]
fn the_example_animation_has_a_frame_per_value_and_the_same_bytes_every_run() {
    let load = small();
    let path = root().join("scenes/sphere.toml");
    let sweep = Sweep {
        cols: Vary::parse("light[0].position=[3,4,6],[0,5,6],[-3,4,6],[0,0,7]").unwrap(),
        rows: None,
    };
    let scenes = sweep.scenes(&sphere_source(&path, &load)).unwrap();
    let make = || custom::animation(&sweep, &scenes, 2, &Options::default()).unwrap();
    let apng = make();
    assert!(apng == make(), "the animation differs between runs");
    let reader = png::Decoder::new(std::io::Cursor::new(&apng)).read_info().unwrap();
    let control = reader.info().animation_control.unwrap();
    assert_eq!((control.num_frames, control.num_plays), (4, 0));
    snapshot("sweep.png", &apng);
}

#[test]
fn an_animation_of_a_sweep_over_the_image_size_has_equal_frames() {
    let load = small();
    let path = root().join("scenes/sphere.toml");
    let sweep = Sweep { cols: Vary::parse("image.width=40,60").unwrap(), rows: None };
    let scenes = sweep.scenes(&sphere_source(&path, &load)).unwrap();
    let apng = custom::animation(&sweep, &scenes, 2, &Options::default()).unwrap();
    let mut reader = png::Decoder::new(std::io::Cursor::new(&apng)).read_info().unwrap();
    assert_eq!(reader.info().animation_control.unwrap().num_frames, 2);
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    for _ in 0..2 {
        reader.next_frame(&mut buf).unwrap();
    }
}

#[test]
fn the_terms_add_up_to_the_total_exactly_in_linear_rgb() {
    let text = std::fs::read_to_string(root().join("scenes/terms.toml")).unwrap();
    let mut scene = Scene::from_toml(&text, "terms.toml", &LoadOptions::default()).unwrap();
    scene.image.width = 96;
    scene.image.height = 96;
    let terms = [Term::Emission, Term::Ambient, Term::Diffuse, Term::Specular].map(Layer::Term);
    let mut layers = vec![Layer::Total];
    layers.extend(terms);
    let images = render_linear(&scene, &layers).unwrap();
    for (k, total) in images[0].pixels.iter().enumerate() {
        let sum: phongfig::DVec3 = images[1..].iter().map(|img| img.pixels[k]).sum();
        assert!(
            (sum - *total).abs().max_element() <= 1e-12 * total.max_element().max(1.0),
            "pixel {k}: {sum} vs {total}"
        );
    }
    assert!(custom::term_panels(&scene).len() == 5, "every term of terms.toml is non-zero");
}

#[test]
fn bad_sweeps_are_refused_naming_vary_and_nothing_is_written() {
    let dir = Scratch::new("bad-vary");
    let out = dir.path("g.png");
    let out = out.to_str().unwrap();
    for (vary, words) in [
        ("light[5].focus=1,2", &["--vary light[5].focus=1", "does not exist"][..]),
        ("sphere[0].material.shininess=8,-1", &["--vary sphere[0].material.shininess=-1", "negative"]),
        ("sphere[0].material.shininess=8,\"x\"", &["--vary", "expected a number"]),
        ("sphere[0].material.shininess=", &["--vary", "empty"]),
        ("sphere[0].material.shinyness=1,2", &["unknown field `shinyness`"]),
    ] {
        let o = phongfig(&["grid", "scenes/sphere.toml", "--vary", vary, "-o", out]);
        let err = stderr(&o);
        assert!(!o.status.success(), "{vary}");
        for w in words {
            assert!(err.contains(w), "{vary}: {err:?} lacks {w:?}");
        }
    }
    let many: Vec<String> = (1..=9).map(|i| i.to_string()).collect();
    let (a, b) =
        (format!("sphere[0].material.shininess={}", many.join(",")), format!("ambient={}", many.join(",")));
    let o = phongfig(&["grid", "scenes/sphere.toml", "--vary", &a, "--vary", &b, "-o", out]);
    assert!(
        !o.status.success() && stderr(&o).contains("81 panels is over the limit of 64"),
        "{}",
        stderr(&o)
    );
    let o = phongfig(&[
        "grid",
        "scenes/sphere.toml",
        "--vary",
        "model=phong",
        "-o",
        dir.path("g.jpg").to_str().unwrap(),
    ]);
    assert!(!o.status.success() && stderr(&o).contains(".png, .svg or .pdf"), "{}", stderr(&o));
    assert!(dir.files().is_empty(), "{:?}", dir.files());
}
