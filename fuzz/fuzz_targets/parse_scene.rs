//! Arbitrary bytes → UTF-8 → `Scene::from_toml`: must return Ok or Err, never panic.
#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;
use phongfig::Scene;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = Scene::from_toml(text, "fuzz.toml", common::options());
    }
});
