//! `phongfig render`: every shipped scene renders; bad input exits non-zero with a message
//! naming the file and key, and leaves nothing on disk.

use crate::support::{Scratch, phongfig, read_png, root, stderr};

#[test]
fn every_shipped_scene_renders() {
    let out = Scratch::new("scenes");
    let mut n = 0;
    for entry in std::fs::read_dir(root().join("scenes")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let png = out.path(&format!("{}.png", path.file_stem().unwrap().to_string_lossy()));
        // Small and 1 sample: this checks the scenes, not the renderer's speed.
        let o = phongfig(&[
            "render",
            path.to_str().unwrap(),
            "-o",
            png.to_str().unwrap(),
            "--width",
            "64",
            "--height",
            "48",
            "--samples",
            "1",
        ]);
        assert!(o.status.success(), "{}: {}", path.display(), stderr(&o));
        let img = read_png(&png);
        assert_eq!(img.dimensions(), (64, 48));
        let distinct: std::collections::BTreeSet<[u8; 4]> = img.pixels().map(|p| p.0).collect();
        assert!(distinct.len() > 5, "{}: an almost uniform image", path.display());
        n += 1;
    }
    assert!(n >= 8, "only {n} scenes");
}

#[test]
fn terms_writes_each_term_alone() {
    let out = Scratch::new("terms");
    let png = out.path("t.png");
    let o = phongfig(&[
        "render",
        "scenes/terms.toml",
        "-o",
        png.to_str().unwrap(),
        "--width",
        "40",
        "--height",
        "40",
        "--terms",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(out.files(), ["t.ambient.png", "t.diffuse.png", "t.emission.png", "t.png", "t.specular.png"]);
}

#[test]
fn bad_scene_exits_non_zero_naming_file_line_and_key() {
    let dir = Scratch::new("bad");
    let scene = dir.write("bad.toml", "[[light]]\ntype = \"directional\"\ndirection = [0, 0, 0]\n");
    let png = dir.path("out.png");
    let o = phongfig(&["render", scene.to_str().unwrap(), "-o", png.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(
        err.starts_with("error: ") && err.contains("bad.toml") && err.contains("light[0].direction"),
        "{err}"
    );
    assert!(!png.exists());
    let scene = dir.write("typo.toml", "[image]\nwidth = 10\nheigth = 10\n");
    let err = stderr(&phongfig(&["render", scene.to_str().unwrap(), "-o", png.to_str().unwrap()]));
    assert!(err.contains("typo.toml:3:") && err.contains("heigth"), "{err}");
    assert_eq!(dir.files(), ["bad.toml", "typo.toml"], "something was written");
}

#[test]
fn missing_output_folder_and_missing_scene_fail_cleanly() {
    let o = phongfig(&[
        "render",
        "scenes/sphere.toml",
        "-o",
        "target/no/such/folder/x.png",
        "--width",
        "8",
        "--height",
        "8",
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("no/such/folder"), "{}", stderr(&o));
    let o = phongfig(&["render", "scenes/nope.toml", "-o", "target/x.png"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("nope.toml"), "{}", stderr(&o));
}

#[test]
fn a_failed_render_keeps_the_previous_image() {
    let dir = Scratch::new("keep");
    let png = dir.path("keep.png");
    std::fs::write(&png, b"previous").unwrap();
    let scene = dir.write("s.toml", "[[sphere]]\nradius = -1\n");
    let o = phongfig(&["render", scene.to_str().unwrap(), "-o", png.to_str().unwrap()]);
    assert!(!o.status.success());
    assert_eq!(std::fs::read(&png).unwrap(), b"previous");
}

#[test]
fn overrides_are_checked() {
    for args in [["--samples", "0"], ["--samples", "100"], ["--width", "0"], ["--width", "999999"]] {
        let mut all = vec!["render", "scenes/sphere.toml", "-o", "target/never.png"];
        all.extend(args);
        let o = phongfig(&all);
        assert!(!o.status.success(), "{args:?} accepted");
    }
    let o = phongfig(&[
        "render",
        "scenes/sphere.toml",
        "-o",
        "target/never.png",
        "--width",
        "16384",
        "--height",
        "16384",
    ]);
    assert!(!o.status.success() && stderr(&o).contains("budget"), "{}", stderr(&o));
}

#[test]
fn same_input_same_bytes() {
    let dir = Scratch::new("det");
    let (a, b) = (dir.path("a.png"), dir.path("b.png"));
    for p in [&a, &b] {
        let o = phongfig(&[
            "render",
            "scenes/polygonal.toml",
            "-o",
            p.to_str().unwrap(),
            "--width",
            "120",
            "--height",
            "60",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert_eq!(std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
}

#[test]
fn help_explains() {
    let o = phongfig(&["render", "--help"]);
    let help = String::from_utf8_lossy(&o.stdout);
    for w in ["--terms", "--samples", "--model", "OUT.png", "temporary"] {
        assert!(help.contains(w), "render --help lacks {w}:\n{help}");
    }
}

#[test]
fn figures_list_says_what_cannot_be_computed() {
    let o = phongfig(&["figures", "--list"]);
    assert!(o.status.success());
    let list = String::from_utf8_lossy(&o.stdout);
    assert_eq!(list.lines().filter(|l| l.starts_with("fig")).count(), 14, "{list}");
    let fig01 = list.lines().find(|l| l.starts_with("fig01")).unwrap();
    assert!(fig01.contains("photograph") && fig01.contains("cannot be computed"), "{fig01}");
    assert!(!list.contains('$'), "raw markup in --list:\n{list}");
}

#[test]
fn figures_only_writes_the_chosen_figures_in_both_languages() {
    let dir = Scratch::new("figs");
    let out = dir.0.to_str().unwrap();
    let o = phongfig(&[
        "figures",
        "--only",
        "fig04-angular-falloff,fig13-halfway-vector",
        "--lang",
        "all",
        "--out",
        out,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(dir.files(), ["fig04-angular-falloff.png", "fig13-halfway-vector.png", "ru"]);
    let ru: Vec<_> = std::fs::read_dir(dir.path("ru")).unwrap().collect();
    assert_eq!(ru.len(), 2);
    let o = phongfig(&["figures", "--only", "fig99-nope", "--out", out]);
    assert!(!o.status.success() && stderr(&o).contains("fig99-nope"), "{}", stderr(&o));
    let o = phongfig(&["figures", "--scale", "100", "--out", out]);
    assert!(!o.status.success());
}

#[test]
fn a_failed_figures_run_keeps_the_previous_figures() {
    let dir = Scratch::new("figs-keep");
    std::fs::write(dir.path("fig01-phong-sphere.png"), b"previous").unwrap();
    std::fs::create_dir(dir.path("fig02-vectors.png")).unwrap(); // cannot become a file
    let out = dir.0.to_str().unwrap();
    let o = phongfig(&["figures", "--only", "fig01-phong-sphere,fig02-vectors", "--out", out]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("fig02-vectors.png"), "{}", stderr(&o));
    assert_eq!(std::fs::read(dir.path("fig01-phong-sphere.png")).unwrap(), b"previous");
    assert_eq!(dir.files(), ["fig01-phong-sphere.png", "fig02-vectors.png"], "leftovers");
    // Asking for one figure twice writes it once.
    let o = phongfig(&["figures", "--only", "fig04-angular-falloff,fig04-angular-falloff", "--out", out]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// Runs `phongfig` with standard output a pipe whose reader is already gone (EPIPE on the
/// first write, as in `phongfig figures --list | head -0`).
fn with_closed_stdout(args: &[&str]) -> std::process::Output {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    std::process::Command::new(env!("CARGO_BIN_EXE_phongfig"))
        .args(args)
        .current_dir(crate::support::root())
        .stdout(writer)
        .stderr(std::process::Stdio::piped())
        .output()
        .unwrap()
}

#[test]
fn a_reader_that_goes_away_ends_the_output_quietly_and_the_files_are_still_written() {
    let o = with_closed_stdout(&["figures", "--list", "--lang", "all"]);
    assert!(o.status.success(), "{:?}: {}", o.status, stderr(&o));
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
    let dir = Scratch::new("epipe");
    let o = with_closed_stdout(&["figures", "--only", "4,13", "--out", dir.0.to_str().unwrap()]);
    assert!(o.status.success() && stderr(&o).is_empty(), "{:?}: {}", o.status, stderr(&o));
    assert_eq!(dir.files(), ["fig04-angular-falloff.png", "fig13-halfway-vector.png"]);
}

#[test]
fn figures_are_found_by_number_or_unique_prefix_and_listed_in_the_language_asked() {
    let dir = Scratch::new("figs-names");
    let out = dir.0.to_str().unwrap();
    let o = phongfig(&["figures", "--only", "4,fig13,fig02-vec", "--out", out]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(dir.files(), ["fig02-vectors.png", "fig04-angular-falloff.png", "fig13-halfway-vector.png"]);
    let o = phongfig(&["figures", "--only", "fig1", "--out", out]);
    assert!(!o.status.success() && stderr(&o).contains("more than one"), "{}", stderr(&o));
    let o = phongfig(&["figures", "--list", "--lang", "ru"]);
    let list = String::from_utf8_lossy(&o.stdout);
    assert!(
        list.contains("Виды отражений в модели освещения Фонга") && !list.contains("Kinds of reflection"),
        "{list}"
    );
    assert!(list.contains("png, svg, pdf"), "{list}");
}

#[test]
fn dash_is_standard_input_for_the_scene_and_standard_output_for_the_image() {
    let scene = std::fs::read(crate::support::root().join("scenes/sphere.toml")).unwrap();
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_phongfig"))
        .args(["render", "-", "-o", "-", "--width", "32", "--height", "24"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::io::Write::write_all(&mut child.stdin.take().unwrap(), &scene).unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::load_from_memory(&o.stdout).unwrap();
    assert_eq!((img.width(), img.height()), (32, 24));
    let o = phongfig(&["render", "scenes/sphere.toml", "-o", "-", "--terms"]);
    assert!(!o.status.success() && stderr(&o).contains("--terms"), "{}", stderr(&o));
}

#[test]
fn the_output_format_comes_from_the_extension_or_format() {
    let dir = Scratch::new("formats");
    let run = |out: &str, extra: &[&str]| {
        let path = dir.path(out);
        let mut args = vec![
            "render",
            "scenes/sphere.toml",
            "-o",
            path.to_str().unwrap(),
            "--width",
            "16",
            "--height",
            "16",
        ];
        args.extend_from_slice(extra);
        (phongfig(&args), path)
    };
    let (o, svg) = run("a.svg", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<?xml"));
    let (o, pdf) = run("a.pdf", &[]);
    assert!(o.status.success() && std::fs::read(&pdf).unwrap().starts_with(b"%PDF"), "{}", stderr(&o));
    let (o, pfm) = run("a.pfm", &[]);
    assert!(
        o.status.success() && std::fs::read(&pfm).unwrap().starts_with(b"PF\n16 16\n-1.0\n"),
        "{}",
        stderr(&o)
    );
    let (o, png16) = run("b.png", &["--format", "png16"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(matches!(image::open(&png16).unwrap(), image::DynamicImage::ImageRgb16(_)));
    for bad in ["a.jpg", "a.webp", "noext"] {
        let (o, path) = run(bad, &[]);
        assert!(
            !o.status.success() && stderr(&o).contains(".png, .pfm, .svg or .pdf"),
            "{bad}: {}",
            stderr(&o)
        );
        assert!(!path.exists());
    }
    let o =
        phongfig(&["bench", "--quick", "--figure-runs", "0", "--plot", dir.path("p.svg").to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read_to_string(dir.path("p.svg")).unwrap().contains("<svg"));
}

#[test]
fn pngs_carry_their_colour_meaning_and_dpi() {
    let dir = Scratch::new("png-chunks");
    let scene = dir.write("lin.toml", "[image]\nwidth = 8\nheight = 8\nencoding = \"linear\"\n[[sphere]]\n");
    let out = dir.path("lin.png");
    let o = phongfig(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--dpi", "300"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(&out).unwrap();
    let reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap();
    assert_eq!(reader.info().gama_chunk, Some(png::ScaledFloat::new(1.0)), "linear output says gamma 1");
    assert!(reader.info().srgb.is_none());
    assert_eq!(reader.info().pixel_dims.map(|d| d.xppu), Some(11811), "300 dpi");
    let o = phongfig(&["figures", "--only", "4", "--scale", "2", "--out", dir.0.to_str().unwrap()]);
    assert!(o.status.success());
    let bytes = std::fs::read(dir.path("fig04-angular-falloff.png")).unwrap();
    let reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap();
    assert!(reader.info().srgb.is_some());
    assert_eq!(reader.info().pixel_dims.map(|d| d.xppu), Some(7559), "scale 2 = 192 dpi");
}

#[test]
fn compare_exits_0_within_the_tolerance_1_outside_and_2_when_it_cannot_compare() {
    let dir = Scratch::new("compare");
    let a = crate::support::root().join("figures/fig04-angular-falloff.png");
    let img = image::open(&a).unwrap().into_rgba8();
    let mut changed = img.clone();
    for x in 0..300 {
        changed.get_pixel_mut(x, 100).0[0] ^= 0x80; // 300 pixels, 0.07 %
    }
    let b = dir.path("b.png");
    changed.save(&b).unwrap();
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    let same = phongfig(&["compare", a, a]);
    assert_eq!(same.status.code(), Some(0), "{}", stderr(&same));
    assert!(String::from_utf8_lossy(&same.stdout).contains("max 0 levels"));
    let diff = dir.path("strip.png");
    let o = phongfig(&["compare", a, b, "--diff", diff.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stdout).contains("300 of"), "{}", String::from_utf8_lossy(&o.stdout));
    let strip = image::open(&diff).unwrap();
    assert_eq!((strip.width(), strip.height()), (3 * img.width(), img.height()));
    assert_eq!(phongfig(&["compare", a, b, "--percent", "0.1"]).status.code(), Some(0));
    let other = crate::support::root().join("figures/fig02-vectors.png");
    let o = phongfig(&["compare", a, other.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("differ in size"), "{}", stderr(&o));
}

#[test]
fn set_overrides_any_key_and_is_checked_like_the_file() {
    let dir = Scratch::new("set");
    let out = dir.path("o.png");
    let out = out.to_str().unwrap();
    let scene = "scenes/spotlights.toml";
    let run = |sets: &[&str]| {
        let mut args = vec!["render", scene, "-o", out, "--width", "48", "--height", "32"];
        for s in sets {
            args.extend(["--set", s]);
        }
        phongfig(&args)
    };
    let base = run(&[]);
    assert!(base.status.success(), "{}", stderr(&base));
    let plain = std::fs::read(out).unwrap();
    let o = run(&["light[0].focus=80", "model=phong", "camera.eye=[0,-6,3]"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_ne!(std::fs::read(out).unwrap(), plain, "the overrides changed nothing");
    for (set, words) in [
        ("light[9].focus=8", &["--set light[9].focus=8", "does not exist"][..]),
        ("light[0].focus=-1", &["--set light[0].focus=-1: light[0].focus", "negative"]),
        ("light[0].focsu=1", &["--set light[0].focsu=1", "unknown field `focsu`"]),
        ("camera.eye=[0,-6]", &["camera.eye", "2 elements"]),
        ("focus", &["--set focus", "KEY=VALUE"]),
    ] {
        let o = run(&[set]);
        let err = stderr(&o);
        assert!(!o.status.success(), "{set}");
        for w in words {
            assert!(err.contains(w), "{set}: {err:?} lacks {w:?}");
        }
    }
}

#[test]
fn quiet_prints_nothing_verbose_says_the_path_and_no_bar_is_drawn_off_a_terminal() {
    let dir = Scratch::new("verbosity");
    let out = dir.0.to_str().unwrap();
    let o = phongfig(&["-q", "figures", "--only", "4", "--out", out]);
    assert!(o.status.success() && o.stdout.is_empty() && o.stderr.is_empty(), "{}", stderr(&o));
    let png = dir.path("w.png");
    // Over a second of work: a terminal would get a progress bar, a pipe gets nothing.
    let o = phongfig(&[
        "render",
        "scenes/waves.toml",
        "-o",
        png.to_str().unwrap(),
        "--width",
        "1024",
        "--height",
        "1024",
        "--samples",
        "4",
    ]);
    assert!(o.status.success() && o.stderr.is_empty(), "{}", stderr(&o));
    let o = phongfig(&["render", "scenes/sphere.toml", "-o", png.to_str().unwrap(), "--verbose"]);
    let err = stderr(&o);
    assert!(
        o.status.success() && err.contains("on the fast path") && err.contains("rendered and encoded in"),
        "{err}"
    );
    let o = phongfig(&["render", "scenes/sphere.toml", "-o", png.to_str().unwrap(), "-q", "-v"]);
    assert!(!o.status.success(), "--quiet and --verbose conflict");
}

#[test]
fn an_output_folder_that_is_a_file_is_named_as_such() {
    let dir = Scratch::new("out-is-file");
    let file = dir.write("afile", "x");
    for out in [file.clone(), file.join("sub")] {
        let o = phongfig(&["figures", "--only", "4", "--out", out.to_str().unwrap()]);
        let err = stderr(&o);
        assert!(!o.status.success() && err.contains("afile: exists and is not a folder"), "{err}");
        assert!(!err.contains("os error 17"), "{err}");
    }
}
