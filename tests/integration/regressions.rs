//! Regression tests for what the fuzzers, the property tests and review of their targets
//! found: one named test per finding, the input inline, a comment saying what it found.
//!
//! Inputs that hung or exhausted memory run in a child `phongfig` process with a deadline
//! (and, for memory, an address-space limit), so that a regression fails the test instead
//! of hanging or swapping the whole test binary.

use crate::support::{Scratch, stderr};
use phongfig::Scene;
use phongfig::lighting::{Attenuation, Emitter, Lighting, Material, Rgb, SpecularModel, shade};
use phongfig::scene::LoadOptions;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Runs `phongfig render` on `scene` (written to a scratch folder) under `sh -c` with
/// `ulimit -v <limit_kib>`, killing it after `deadline`. `None` when it was killed.
fn render_in_child(name: &str, scene: &str, limit_kib: u64, deadline: Duration) -> Option<Output> {
    let dir = Scratch::new(name);
    let path = dir.write("scene.toml", scene);
    let png = dir.path("out.png");
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {limit_kib}; exec \"$0\" render \"$1\" -o \"$2\""))
        .arg(env!("CARGO_BIN_EXE_phongfig"))
        .arg(&path)
        .arg(&png)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run phongfig");
    let start = Instant::now();
    while start.elapsed() < deadline {
        if child.try_wait().expect("wait for phongfig").is_some() {
            return Some(child.wait_with_output().expect("collect phongfig's output"));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let _ = child.kill();
    let _ = child.wait();
    None
}

/// Found by reviewing the render target's hangs, confirmed with the CLI: the heightfield's
/// march never ends when the camera is far away (here 1e15 units, orthographic; 1e13 is
/// enough). Near t ≈ 1e15 one ulp of t is 0.125, the step |f|/slope and the floor
/// (t1 − t0)/4096 are both below half an ulp, so `t + step == t` and
/// `Heightfield::march`'s loop spins forever. An 8 × 8 render must finish in seconds
/// (fails until march guarantees progress).
#[test]
fn far_camera_over_a_bumpy_heightfield_finishes() {
    let scene = r#"
[image]
width = 8
height = 8
[camera]
eye = [0, 0, 1e15]
[[heightfield]]
kind = "bumps"
bumps = [{ height = 1, width = 0.5 }]
[[light]]
type = "directional"
direction = [0, 0, -1]
"#;
    let out = render_in_child("far-camera", scene, 4 << 20, Duration::from_secs(30));
    let out = out.expect("an 8×8 render of a far-away heightfield was still running after 30 s");
    assert!(out.status.success() || stderr(&out).starts_with("error: "), "{}", stderr(&out));
}

/// Found by reviewing the parse target's allocations (limits.rs promises refusal "before
/// any work or allocation"): every sphere may have the maximum tessellation, 1024 × 512,
/// about 78 MB of faces and vertices each, and a scene may hold 256 of them: ~20 GB
/// allocated while parsing a 13 KB file. With a 2 GiB address-space limit the parse must
/// refuse the scene with an `error:` message (or render it), not abort on a failed
/// allocation (fails until the validator bounds the total tessellation).
#[test]
fn many_finely_tessellated_spheres_are_refused_before_allocating() {
    let mut scene = String::from("[image]\nwidth = 1\nheight = 1\n");
    for _ in 0..256 {
        scene.push_str("[[sphere]]\ntessellation = { segments = 1024, rings = 512 }\n");
    }
    let out = render_in_child("tessellation", &scene, 2 << 20, Duration::from_secs(120));
    let out = out.expect("parsing 256 tessellated spheres was still running after 120 s");
    assert!(
        out.status.success() || stderr(&out).starts_with("error: "),
        "status {:?}, stderr: {}",
        out.status,
        stderr(&out)
    );
}

/// Found by the property test `accepted_attenuation_is_finite_and_positive`: the validator
/// accepts a1 < 0 when a1² < 4·a0·a2 (exactly true here), yet in floating point
/// a0 + a1·d + a2·d² rounds to 0 at the minimum d = −a1/(2·a2), so f_att = +∞ and the
/// diffuse term is ∞ (NaN on a channel where I_j = 0). Accepted coefficients must give a
/// finite, positive factor and finite terms at and around that distance, through the API
/// and through a scene file (fails until the validator keeps a margin or f_att is
/// evaluated robustly).
#[test]
fn borderline_negative_linear_attenuation_stays_finite() {
    let a = Attenuation { a0: 393.5659308429609, a1: -0.7143368174405579, a2: 0.00032413697983090526 };
    let d: f64 = 1101.9057711545452;
    let text = format!(
        "[[light]]\ntype = \"point\"\nposition = [{d:?}, 0, 0]\nintensity = [1, 0, 1]\nattenuation = [{:?}, {:?}, {:?}]\n",
        a.a0, a.a1, a.a2
    );
    let parsed = Scene::from_toml(&text, "attenuation.toml", &LoadOptions::default());
    if !a.is_positive_for_all_distances() {
        assert!(parsed.is_err(), "is_positive_for_all_distances refuses it but the scene file is accepted");
        return;
    }
    let light = parsed.expect("accepted coefficients must parse").lights[0];
    let Emitter::Point { position, attenuation } = light.emitter else { panic!("not a point light") };
    for dist in [d.next_down(), d, d.next_up()] {
        let f = attenuation.factor(dist);
        assert!(f.is_finite() && f > 0.0, "f_att({dist:?}) = {f:e}");
    }
    let material = Material { k_d: Rgb::ONE, k_s: Rgb::ONE, ..Material::default() };
    let lighting = Lighting { I_a: Rgb::ZERO, lights: &[light], model: SpecularModel::BlinnPhong };
    let p = position - glam::DVec3::new(d, 0.0, 0.0);
    let terms = shade(p, glam::DVec3::X, glam::DVec3::X, &material, &lighting);
    assert!(terms.total().is_finite(), "terms at the minimum: {terms:?}");
}
