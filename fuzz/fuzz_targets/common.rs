//! What both targets share: the folder that heightmap paths resolve in.

use phongfig::scene::LoadOptions;
use std::path::PathBuf;
use std::sync::OnceLock;

/// `base_dir` is a private temporary folder holding the shipped heightmap (so that
/// `image = "heightmap.png"` decodes a real PNG) and a file that is not a PNG; paths may
/// not leave it.
pub fn options() -> &'static LoadOptions {
    static OPTIONS: OnceLock<LoadOptions> = OnceLock::new();
    OPTIONS.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("phongfig-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).expect("create the fuzz folder");
        std::fs::write(dir.join("heightmap.png"), include_bytes!("../../scenes/heightmap.png")).unwrap();
        std::fs::write(dir.join("sub/heightmap.png"), include_bytes!("../../scenes/heightmap.png")).unwrap();
        std::fs::write(dir.join("not.png"), b"not a png\n").unwrap();
        LoadOptions { base_dir: Some(PathBuf::from(dir)), ..LoadOptions::default() }
    })
}
