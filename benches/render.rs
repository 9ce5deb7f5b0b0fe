//! Criterion benchmarks, so that regressions show: the sphere shader loop (fast path and
//! f64 path), the inner loops of heightfields (the march) and polygonal spheres (the face
//! lookup), each scene kind on the fast path, one whole figure, and PNG encoding.
//! `cargo bench`.

use criterion::{Criterion, criterion_group, criterion_main};
use phongfig::Scene;
use phongfig::bench::{KIND_SCENES, sphere_scene};
use phongfig::camera::sample_uv;
use phongfig::figures::{Options, find};
use phongfig::output::encode_png;
use phongfig::render::fast::{FastOptions, render_rgba};
use phongfig::render::{Layer, render_linear};
use phongfig::scene::LoadOptions;
use phongfig::surface::{Ray, Surface};
use std::hint::black_box;

fn shader(c: &mut Criterion) {
    let mut group = c.benchmark_group("sphere 1024² Blinn-Phong, point light, 1 sample");
    group.sample_size(20);
    let scene = sphere_scene(1024).expect("shipped scene");
    group.bench_function("fast path (f32x8, fast pow, sRGB table)", |b| {
        b.iter(|| render_rgba(black_box(&scene), FastOptions::default()).expect("within the budget"));
    });
    let small = sphere_scene(256).expect("shipped scene");
    group.bench_function("f64 path, 256² (linear, before encoding)", |b| {
        b.iter(|| render_linear(black_box(&small), &[Layer::Total]));
    });
    group.finish();
}

fn figure(c: &mut Criterion) {
    let fig = find("fig10-reflection-terms").expect("registered");
    let mut group = c.benchmark_group("figures");
    group.sample_size(10);
    group.bench_function("fig10-reflection-terms", |b| b.iter(|| fig.render(black_box(&Options::default()))));
    let image = fig.render(&Options::default()).expect("renders");
    group.bench_function("PNG encoding of fig10", |b| b.iter(|| encode_png(black_box(&image))));
    group.finish();
}

/// A shipped or bench scene at `size`², 1 sample.
fn kind_scene(text: &str, size: u32) -> Scene {
    let base_dir = Some(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes").into());
    let mut s = Scene::from_toml(text, "bench", &LoadOptions { base_dir, ..LoadOptions::default() })
        .expect("a shipped scene");
    (s.image.width, s.image.height, s.image.samples) = (size, size, 1);
    s
}

/// The camera rays of a 128² image of `scene`.
fn rays(scene: &Scene) -> Vec<Ray> {
    let n = 128;
    (0..n * n)
        .map(|k| {
            let (u, v) = sample_uv(k % n, k / n, 0, 0, 1, n, n);
            scene.camera.ray(u, v, 1.0)
        })
        .collect()
}

/// The intersection loops alone: every ray of a 128² image against the scene's first
/// heightfield or polygonal sphere (what the fast path calls once per lane).
fn inner_loops(c: &mut Criterion) {
    let mut group = c.benchmark_group("intersection, 128² rays");
    group.sample_size(20);
    for (name, text) in KIND_SCENES {
        let scene = kind_scene(text, 128);
        let Some(surface) =
            scene.objects.iter().map(|o| &o.surface).find(|s| !matches!(s, Surface::Sphere(_)))
        else {
            continue;
        };
        let rays = rays(&scene);
        group.bench_function(*name, |b| {
            b.iter(|| rays.iter().filter_map(|r| surface.intersect(black_box(r))).map(|h| h.t).sum::<f64>());
        });
    }
    group.finish();
}

/// Every scene kind on the fast path at 512², 1 sample, encoding included.
fn kinds(c: &mut Criterion) {
    let mut group = c.benchmark_group("fast path 512², 1 sample");
    group.sample_size(10);
    for (name, text) in KIND_SCENES {
        let scene = kind_scene(text, 512);
        group.bench_function(*name, |b| {
            b.iter(|| render_rgba(black_box(&scene), FastOptions::default()).expect("within the budget"));
        });
    }
    group.finish();
}

criterion_group!(benches, shader, inner_loops, kinds, figure);
criterion_main!(benches);
