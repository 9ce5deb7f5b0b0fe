//! Arbitrary bytes → UTF-8 → `Scene::from_toml`; an accepted scene is clamped to at most
//! 16 × 16 pixels and 2 × 2 samples and rendered: no panic, no hang, every pixel opaque.
#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;
use phongfig::Scene;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(mut scene) = Scene::from_toml(text, "fuzz.toml", common::options()) else { return };
    let image = &mut scene.image;
    image.width = image.width.min(16);
    image.height = image.height.min(16);
    image.samples = image.samples.min(2);
    let (width, height) = (image.width, image.height);
    // An error (e.g. coverage antialiasing on a scene it does not support) is fine; a
    // panic is not.
    if let Ok(pixmap) = phongfig::render::render(&scene) {
        assert_eq!((pixmap.width(), pixmap.height()), (width, height));
        assert!(pixmap.pixels().iter().all(|p| p.alpha() == 255), "a pixel is not opaque");
    }
});
