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
