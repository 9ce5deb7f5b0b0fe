//! Criterion benchmarks, so that regressions show: the sphere shader loop (fast path and
//! f64 path), one whole figure, and PNG encoding. `cargo bench`.

use criterion::{Criterion, criterion_group, criterion_main};
use phongfig::bench::sphere_scene;
use phongfig::figures::{Options, find};
use phongfig::output::encode_png;
use phongfig::render::fast::{FastOptions, render_rgba};
use phongfig::render::{Layer, render_linear};
use std::hint::black_box;

fn shader(c: &mut Criterion) {
    let mut group = c.benchmark_group("sphere 1024² Blinn-Phong, point light, 1 sample");
    group.sample_size(20);
    let scene = sphere_scene(1024).expect("shipped scene");
    group.bench_function("fast path (f32x8, fast pow, sRGB table)", |b| {
        b.iter(|| render_rgba(black_box(&scene), FastOptions::default()));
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

criterion_group!(benches, shader, figure);
criterion_main!(benches);
