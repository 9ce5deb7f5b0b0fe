//! The `phongfig` command line: parse, call the library, print `error: …`, exit non-zero.

// The binary is the one place that prints.
#![allow(clippy::print_stdout, clippy::print_stderr)]

use clap::{Parser, Subcommand, ValueEnum};
use phongfig::figures::{self, Lang};
use phongfig::lighting::SpecularModel;
use phongfig::render::{layer_plan, render_layers};
use phongfig::{Error, Scene, bench, limits, metrics, output};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "phongfig", version, about = "Phong and Blinn-Phong lighting from first principles: render scene files and regenerate the lecture's figures", long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene file (TOML) to a PNG.
    ///
    /// The scene format is documented in README.md and every key is shown in scenes/*.toml.
    /// The output is written to a temporary file and renamed, so a failed run never leaves
    /// a partial image; the output folder must exist.
    Render(RenderArgs),
    /// Regenerate the lecture's figures (by default all of them, in English, into figures/).
    ///
    /// Each figure is drawn from first principles: rendered panels go through the same
    /// renderer as `phongfig render`, diagrams and plots through the drawing module. All
    /// files are written only once every figure has been built, each to a temporary file
    /// that is then renamed: a failed run leaves the previous figures as they were.
    Figures(FiguresArgs),
    /// Measure speed against error of every way of computing an image.
    ///
    /// Times each variant (median of several runs, whole image including 8-bit encoding)
    /// and compares it with an f64 reference supersampled 16 × 16 with exact silhouette
    /// coverage: f32 vs f64, pow and sRGB methods, supersampling vs analytic coverage,
    /// Phong vs Blinn-Phong, flat / Gouraud / Phong polygonal spheres; then the wall time
    /// and peak memory of `phongfig figures`. Prints a Markdown table and writes a
    /// speed-against-error plot.
    Bench(BenchArgs),
}

#[derive(clap::Args)]
struct BenchArgs {
    /// A small version that runs in seconds (256² images, 8 × 8 reference).
    #[arg(long)]
    quick: bool,
    /// Where the speed-against-error plot goes [default: figures/speed-vs-error.png, or a
    /// file in the temporary folder with --quick, so that a quick run never replaces the
    /// committed plot].
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Runs of building every figure to time, in this process (the median is reported; 0
    /// skips it).
    #[arg(long, default_value_t = 7)]
    figure_runs: usize,
}

#[derive(clap::Args)]
struct FiguresArgs {
    /// Output folder (created if missing); Russian figures go to its `ru/` subfolder.
    #[arg(long, default_value = "figures")]
    out: PathBuf,
    /// Only these figures (ids as in --list; repeat or separate by commas).
    #[arg(long, value_name = "ID", value_delimiter = ',')]
    only: Vec<String>,
    /// Language of the text: en, ru, or all (both).
    #[arg(long, value_enum, default_value = "en")]
    lang: LangArg,
    /// Device pixels per logical unit, 0.25 to 8: 2 for HiDPI screens or print.
    #[arg(long, default_value_t = 1.0, value_parser = parse_scale)]
    scale: f32,
    /// Add the lecture's caption below each figure.
    #[arg(long)]
    caption: bool,
    /// List the figures (id, number, caption, what cannot be computed) and exit.
    #[arg(long)]
    list: bool,
    /// Print the wall time and peak memory (VmHWM) to standard error at the end.
    #[arg(long)]
    stats: bool,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum LangArg {
    En,
    Ru,
    All,
}

fn parse_scale(s: &str) -> Result<f32, String> {
    let v: f32 = s.parse().map_err(|e| format!("{e}"))?;
    if (0.25..=8.0).contains(&v) { Ok(v) } else { Err(format!("{v} is not in 0.25..=8")) }
}

#[derive(clap::Args)]
struct RenderArgs {
    /// The scene file.
    scene: PathBuf,
    /// Output PNG.
    #[arg(short, long, value_name = "OUT.png")]
    output: PathBuf,
    /// Override [image] width (pixels).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=limits::MAX_SIDE as i64))]
    width: Option<u32>,
    /// Override [image] height (pixels).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=limits::MAX_SIDE as i64))]
    height: Option<u32>,
    /// Override [image] samples: n × n supersamples per pixel.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=limits::MAX_SAMPLES as i64))]
    samples: Option<u32>,
    /// Override the specular model.
    #[arg(long, value_enum)]
    model: Option<ModelArg>,
    /// Also write each term alone: OUT.ambient.png, OUT.diffuse.png, OUT.specular.png (and
    /// OUT.emission.png when a material emits).
    #[arg(long)]
    terms: bool,
    /// Allow heightmap paths that lead outside the scene file's folder.
    #[arg(long)]
    allow_outside_paths: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum ModelArg {
    Phong,
    BlinnPhong,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(args) => run_render(&args),
        Command::Figures(args) => run_figures(&args),
        Command::Bench(args) => run_bench(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run_render(args: &RenderArgs) -> Result<(), Error> {
    let mut scene = Scene::load(&args.scene, args.allow_outside_paths)?;
    let image = &mut scene.image;
    image.width = args.width.unwrap_or(image.width);
    image.height = args.height.unwrap_or(image.height);
    image.samples = args.samples.unwrap_or(image.samples);
    if let Some(m) = args.model {
        scene.model = match m {
            ModelArg::Phong => SpecularModel::Phong,
            ModelArg::BlinnPhong => SpecularModel::BlinnPhong,
        };
    }
    let source = format!("{} with the command-line options", args.scene.display());
    scene.check().map_err(|v| v.in_source(&source))?;
    let layers = layer_plan(&scene, args.terms);
    let images = render_layers(&scene, &layers)?;
    let files = images
        .iter()
        .zip(&layers)
        .map(|(img, layer)| {
            let path = if layer.is_total() {
                args.output.clone()
            } else {
                output::sibling(&args.output, layer.name())
            };
            Ok((path, output::encode_png(img)?))
        })
        .collect::<Result<Vec<_>, Error>>()?;
    output::write_atomically(&files)
}

fn run_figures(args: &FiguresArgs) -> Result<(), Error> {
    let start = std::time::Instant::now();
    if args.list {
        for f in figures::registry() {
            let status = match f.not_computed {
                None => "computed".to_owned(),
                Some(note) => format!("partly computed: {}", note.en),
            };
            let caption = f.caption.en.replace('$', "");
            println!("{:<28} fig. {:>2}  {status}\n    {caption}", f.id, f.number);
        }
        return Ok(());
    }
    let langs: &[Lang] = match args.lang {
        LangArg::En => &[Lang::En],
        LangArg::Ru => &[Lang::Ru],
        LangArg::All => &[Lang::En, Lang::Ru],
    };
    let jobs = figures::jobs(&args.only, langs, &args.out)?;
    for lang in langs {
        let dir = args.out.join(lang.folder());
        std::fs::create_dir_all(&dir).map_err(|source| Error::Io { path: dir.clone(), source })?;
    }
    let options =
        figures::Options { scale: args.scale, caption: args.caption, ..figures::Options::default() };
    let encoded = figures::build(&jobs, &options)?;
    output::write_atomically(&encoded)?;
    for (path, _) in &encoded {
        println!("{}", path.display());
    }
    if args.stats {
        let peak =
            metrics::peak_memory_kib().map_or("unknown".into(), |k| format!("{:.1} MiB", k as f64 / 1024.0));
        eprintln!(
            "stats: {} files, wall {:.4} s, peak memory {peak}",
            encoded.len(),
            start.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

fn run_bench(args: &BenchArgs) -> Result<(), Error> {
    let options = if args.quick { bench::BenchOptions::quick() } else { bench::BenchOptions::full() };
    let machine = bench::machine();
    // Figures first, while the process holds little else, so the peak memory is theirs.
    let timing = if args.figure_runs > 0 { Some(figures::time_builds(args.figure_runs)?) } else { None };
    let (rows, self_error) = bench::run(&options, |what| eprintln!("bench: {what}"))?;
    println!(
        "Machine: {machine}. Sphere scene {0}×{0}, reference {1}×{1} samples per pixel with exact silhouette coverage.",
        options.size, options.reference_samples
    );
    println!(
        "Reference self-check: it differs from a {0}×{0}-sample reference by at most {self_error:.3} levels (before rounding).\n",
        options.reference_samples * 3 / 2
    );
    print!("{}", bench::table(&rows));
    if let Some(t) = timing {
        let peak = t.peak_mib.map_or("unknown".into(), |m| format!("{m:.1} MiB"));
        println!(
            "\nAll figures (English), built and PNG-encoded in this process: median wall {:.3} s, peak memory {peak}, over {} runs.",
            t.wall, args.figure_runs
        );
    }
    let title = format!("Speed against error — {machine}{}", if args.quick { " (quick)" } else { "" });
    let plot = bench::plot(&rows, &title)?;
    let path = args.plot.clone().unwrap_or_else(|| {
        if args.quick {
            std::env::temp_dir().join("phongfig-speed-vs-error-quick.png")
        } else {
            PathBuf::from("figures/speed-vs-error.png")
        }
    });
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| Error::Io { path: dir.to_owned(), source })?;
    }
    output::save_png(&plot, &path)?;
    eprintln!("bench: plot written to {}", path.display());
    Ok(())
}
