//! Hostile input and hostile filesystems, through the command line: outputs that are
//! inputs, targets checked before the work, reads that do not stop, signals, strict arrays
//! and the messages that name what is wrong. One named test per finding of the review.

use crate::support::{Scratch, phongfig, stderr};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const SPHERE: &str = "[[sphere]]\n[[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\n";

#[test]
fn an_output_that_is_the_scene_file_or_a_heightmap_is_refused_by_identity() {
    let dir = Scratch::new("out-is-input");
    let scene = dir.write("s.toml", SPHERE);
    let before = std::fs::read(&scene).unwrap();
    // The same file under another name: ./s.toml through a symbolic link and through "..".
    #[cfg(unix)]
    std::os::unix::fs::symlink(&scene, dir.path("link.png")).unwrap();
    let sub = dir.path("sub");
    std::fs::create_dir(&sub).unwrap();
    for out in [scene.clone(), dir.path("sub/../s.toml")] {
        // --format, or the extension alone would refuse `.toml`.
        let o =
            phongfig(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--format", "png"]);
        assert!(!o.status.success(), "{}", out.display());
        assert!(stderr(&o).contains("an input of this run"), "{}", stderr(&o));
    }
    assert_eq!(std::fs::read(&scene).unwrap(), before, "the scene file was replaced");
    // A heightmap the scene reads.
    std::fs::copy(crate::support::root().join("scenes/heightmap.png"), dir.path("hm.png")).unwrap();
    let hm_scene = dir.write("h.toml", "[[heightfield]]\nkind = \"image\"\nimage = \"hm.png\"\n");
    let o = phongfig(&["render", hm_scene.to_str().unwrap(), "-o", dir.path("hm.png").to_str().unwrap()]);
    assert!(!o.status.success() && stderr(&o).contains("hm.png"), "{}", stderr(&o));
    // --terms siblings are targets too.
    let o =
        phongfig(&["render", scene.to_str().unwrap(), "-o", dir.path("s.png").to_str().unwrap(), "--terms"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// Runs phongfig and returns its output and how long it took.
fn timed(args: &[&str]) -> (std::process::Output, Duration) {
    let start = Instant::now();
    let o = phongfig(args);
    (o, start.elapsed())
}

#[test]
fn targets_are_checked_before_the_work() {
    let dir = Scratch::new("targets-first");
    // A scene that takes seconds to render at its own settings.
    let slow =
        dir.write("slow.toml", &format!("[image]\nwidth = 4096\nheight = 4096\nsamples = 4\n{SPHERE}"));
    let slow = slow.to_str().unwrap();
    let missing = dir.path("no/such/folder/out.png");
    std::fs::create_dir(dir.path("a-folder.png")).unwrap();
    for (target, words) in [
        (missing.to_str().unwrap().to_owned(), "folder does not exist"),
        (dir.path("a-folder.png").to_str().unwrap().to_owned(), "not a regular file"),
    ] {
        let (o, took) = timed(&["render", slow, "-o", &target]);
        assert!(!o.status.success() && stderr(&o).contains(words), "{}", stderr(&o));
        assert!(took < Duration::from_secs(3), "refused only after {took:?} of work");
    }
    assert!(stderr(&phongfig(&["render", slow, "-o", missing.to_str().unwrap()])).contains("no/such/folder"));
    let (o, took) = timed(&["bench", "--plot", missing.to_str().unwrap(), "--figure-runs", "0"]);
    assert!(!o.status.success() && stderr(&o).contains("folder does not exist"), "{}", stderr(&o));
    assert!(took < Duration::from_secs(3), "bench --plot refused only after {took:?}");
}

#[test]
fn a_scene_read_stops_at_the_limit_whatever_the_file_reports() {
    // /dev/zero reports a size of 0 and never ends; it is not a regular file either.
    let (o, took) = timed(&["render", "/dev/zero", "-o", "/tmp/phongfig-never.png"]);
    assert!(!o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
    assert!(took < Duration::from_secs(5));
}

#[cfg(unix)]
#[test]
fn a_heightmap_that_is_a_fifo_is_refused_instead_of_blocking() {
    let dir = Scratch::new("fifo");
    let fifo = dir.path("hm.png");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipped: mkfifo is not available");
        return;
    }
    let scene = dir.write("s.toml", "[[heightfield]]\nkind = \"image\"\nimage = \"hm.png\"\n");
    let (o, took) = timed(&["render", scene.to_str().unwrap(), "-o", dir.path("out.png").to_str().unwrap()]);
    assert!(!o.status.success() && stderr(&o).contains("not a regular file"), "{}", stderr(&o));
    assert!(stderr(&o).contains("heightfield[0].image") && stderr(&o).contains("s.toml"), "{}", stderr(&o));
    assert!(took < Duration::from_secs(5));
}

#[cfg(unix)]
#[test]
fn sigint_and_sigterm_leave_no_temporaries_and_exit_130() {
    for signal in ["INT", "TERM"] {
        let dir = Scratch::new(&format!("signal-{signal}"));
        let slow =
            dir.write("slow.toml", &format!("[image]\nwidth = 4096\nheight = 4096\nsamples = 8\n{SPHERE}"));
        let mut child = Command::new(env!("CARGO_BIN_EXE_phongfig"))
            .args(["render", slow.to_str().unwrap(), "-o", dir.path("out.png").to_str().unwrap()])
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(300));
        let killed = Command::new("kill").args([&format!("-{signal}"), &child.id().to_string()]).status();
        if !killed.is_ok_and(|s| s.success()) {
            let _ = child.kill();
            let _ = child.wait();
            eprintln!("skipped: kill(1) is not available");
            return;
        }
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(130), "SIG{signal}: {status:?}");
        assert_eq!(dir.files(), ["slow.toml"], "SIG{signal} left files behind");
    }
}

#[test]
fn fixed_length_arrays_take_exactly_their_length() {
    let dir = Scratch::new("arrays");
    let out = dir.path("o.png");
    for (scene, key) in [
        ("[[sphere]]\ncenter = [0.5, 0, 0, 999]\n", "sphere[0].center"),
        (
            "[[light]]\ntype = \"directional\"\ndirection = [0, 0, -1, \"junk\", {x = 1}]\n",
            "light[0].direction",
        ),
        ("[camera]\neye = [0, 0, 10, 1e300]\n", "camera.eye"),
        (
            "[[heightfield]]\nkind = \"plane\"\ndomain = { min = [0, 0, 0], max = [1, 1] }\n",
            "heightfield[0].domain.min",
        ),
        (
            "[[heightfield]]\nkind = \"bumps\"\nbumps = [{ center = [0, 0, 1], height = 1, width = 1 }]\n",
            "heightfield[0].bumps[0].center",
        ),
        ("[[sphere]]\ncenter = [0.5, 0]\n", "sphere[0].center"),
    ] {
        let path = dir.write("s.toml", scene);
        let o = phongfig(&["render", path.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        let err = stderr(&o);
        assert!(
            !o.status.success() && err.contains(key) && err.contains("elements; expected"),
            "{scene}: {err}"
        );
    }
    assert!(!out.exists());
}

#[test]
fn messages_name_the_key_and_speak_the_format() {
    let dir = Scratch::new("messages");
    let out = dir.path("o.png");
    for (scene, words) in [
        ("[image]\nwidth = 3\nwidth = 4\n", &["duplicate key `width`"][..]),
        ("[[image]]\nwidth = 3\n", &["`image` is a table", "[image]"]),
        ("[image]\nwidth = 1.5\n", &["image.width", "a whole number"]),
        ("[[sphere]]\nradius = \"big\"\n", &["sphere[0].radius", "expected a number"]),
        ("ambient = 1e308\n", &["1e308 is beyond"]),
    ] {
        let path = dir.write("s.toml", scene);
        let o = phongfig(&["render", path.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        let err = stderr(&o);
        for w in words {
            assert!(err.contains(w), "{scene}: {err:?} lacks {w:?}");
        }
        assert!(!err.contains("u32") && !err.contains("f64") && err.len() < 300, "{err}");
    }
    let many: String = (0..=256).map(|_| "[[sphere]]\n").collect();
    let path = dir.write("s.toml", &many);
    let err = stderr(&phongfig(&["render", path.to_str().unwrap(), "-o", out.to_str().unwrap()]));
    assert!(err.contains("257 spheres and heightfields in all"), "{err}");
    // A heightmap that is not a PNG: the scene file, the key, then the image and why.
    std::fs::write(dir.path("bad.png"), b"not a png").unwrap();
    let path = dir.write("h.toml", "[[heightfield]]\nkind = \"image\"\nimage = \"bad.png\"\n");
    let err = stderr(&phongfig(&["render", path.to_str().unwrap(), "-o", out.to_str().unwrap()]));
    assert!(err.contains("h.toml: heightfield[0].image: ") && err.contains("bad.png"), "{err}");
}

#[cfg(unix)]
#[test]
fn term_files_keep_the_bytes_of_a_name_that_is_not_utf8() {
    use std::os::unix::ffi::OsStrExt;
    let dir = Scratch::new("non-utf8");
    let scene = dir.write("s.toml", "[[sphere]]\n[sphere.material]\nka = 0.2\n[[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\n");
    let name = std::ffi::OsStr::from_bytes(b"caf\xe9.png");
    let out = dir.0.join(name);
    let o = Command::new(env!("CARGO_BIN_EXE_phongfig"))
        .arg("render")
        .arg(&scene)
        .arg("-o")
        .arg(&out)
        .arg("--terms")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    for term in ["ambient", "diffuse", "specular"] {
        let mut want = b"caf\xe9.".to_vec();
        want.extend_from_slice(term.as_bytes());
        want.extend_from_slice(b".png");
        assert!(
            dir.0.join(std::ffi::OsStr::from_bytes(&want)).exists(),
            "no {term} file with the original bytes"
        );
    }
}

/// A 2 × 2 grey PNG whose iCCP chunk inflates to `inflated` bytes (a few hundred KB on disk).
fn png_with_huge_iccp(inflated: usize) -> Vec<u8> {
    let mut out = Vec::new();
    let mut info = png::Info::with_size(2, 2);
    info.color_type = png::ColorType::Grayscale;
    info.icc_profile = Some(std::borrow::Cow::Owned(vec![0; inflated]));
    let mut w = png::Encoder::with_info(&mut out, info).unwrap().write_header().unwrap();
    w.write_image_data(&[0, 64, 128, 255]).unwrap();
    w.finish().unwrap();
    out
}

#[cfg(unix)]
#[test]
fn a_side_chunk_bomb_in_a_heightmap_is_not_inflated() {
    let dir = Scratch::new("chunk-bomb");
    let bomb = png_with_huge_iccp(256 << 20);
    assert!(bomb.len() < 1 << 20, "{} bytes", bomb.len());
    std::fs::write(dir.path("bomb.png"), bomb).unwrap();
    // Forty heightfields on the one file: it is decoded once.
    let one = "[[heightfield]]\nkind = \"image\"\nimage = \"bomb.png\"\n";
    let scene = dir.write("s.toml", &format!("[image]\nwidth = 16\nheight = 16\n{}", one.repeat(40)));
    // 120 MB of address space: the 256 MB the chunk inflates to cannot fit, the heights can.
    let o = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 120000; exec \"$0\" render \"$1\" -o \"$2\"")
        .arg(env!("CARGO_BIN_EXE_phongfig"))
        .arg(&scene)
        .arg(dir.path("out.png"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{:?}: {}", o.status, stderr(&o));
}

/// Waves that cancel each other (pairs of opposite phase), seen edge-on: every ray marches
/// its full length without a hit, 256 terms an evaluation.
fn cancelling_waves(side: u32) -> String {
    let waves: Vec<String> = (0..128)
        .flat_map(|i| {
            let wl = 0.05 + 0.001 * f64::from(i);
            [0, 180].map(|p| {
                format!("{{ amplitude = 0.01, wavelength = {wl}, direction = [1, 0], phase_deg = {p} }}")
            })
        })
        .collect();
    format!(
        "[image]\nwidth = {side}\nheight = {side}\n[camera]\nprojection = \"perspective\"\neye = [-3, 0, 0.5]\n\
         target = [3, 0, 0.5]\nup = [0, 0, 1]\n[[heightfield]]\nkind = \"waves\"\nwaves = [{}]\n\
         [[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\n",
        waves.join(", ")
    )
}

#[test]
fn a_march_that_never_ends_stops_at_the_work_budget() {
    // Found by review: 5.4 KB of such waves at 512² took 1.8 CPU-hours. The march's
    // evaluations are counted as it runs and the render stops past the budget.
    let dir = Scratch::new("march-budget");
    let scene = dir.write("w.toml", &cancelling_waves(192));
    let (o, took) = timed(&["render", scene.to_str().unwrap(), "-o", dir.path("w.png").to_str().unwrap()]);
    assert!(!o.status.success(), "rendered in {took:?}");
    assert!(stderr(&o).contains("need more than 2e9 evaluations"), "{}", stderr(&o));
    assert!(took < Duration::from_secs(120), "stopped only after {took:?}");
    assert!(!dir.path("w.png").exists());
    // The same scene small enough is rendered.
    let small = dir.write("s.toml", &cancelling_waves(32));
    let o = phongfig(&["render", small.to_str().unwrap(), "-o", dir.path("s.png").to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn too_many_spheres_and_lights_at_the_sample_budget_are_refused_before_any_work() {
    // Found by review: 32 nested spheres × 16 spots at the sample budget, 2.5 CPU-hours.
    let dir = Scratch::new("static-budget");
    let spheres: String =
        (0..32).map(|i| format!("[[sphere]]\nradius = {}\n", 1.0 + f64::from(i) * 0.01)).collect();
    let spots: String = (0..16)
        .map(|i| {
            format!(
                "[[light]]\ntype = \"spot\"\nposition = [{}, 0, 5]\ndirection = [0, 0, -1]\n",
                f64::from(i) * 0.1
            )
        })
        .collect();
    let scene =
        dir.write("n.toml", &format!("[image]\nwidth = 4096\nheight = 4096\nsamples = 16\n{spheres}{spots}"));
    let (o, took) = timed(&["render", scene.to_str().unwrap(), "-o", dir.path("n.png").to_str().unwrap()]);
    let err = stderr(&o);
    assert!(!o.status.success() && err.contains("samples × (32 for the objects + 4 × 16 lights)"), "{err}");
    assert!(took < Duration::from_secs(3));
}
