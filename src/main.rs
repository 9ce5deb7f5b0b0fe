//! The `phongfig` command line: parse, call the library, print `error: …`, exit non-zero.

// The binary is the one place that prints.
#![allow(clippy::print_stdout, clippy::print_stderr)]

use clap::{Parser, Subcommand, ValueEnum};
use phongfig::draw::markup::plain_text;
use phongfig::export::{self, ImageFormat};
use phongfig::figures::{self, Format, Lang};
use phongfig::lighting::SpecularModel;
use phongfig::render::{self, fast, layer_plan};
use phongfig::scene::{Antialias, LoadOptions, Override};
use phongfig::{Error, Scene, bench, limits, metrics, output};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

#[derive(Parser)]
#[command(name = "phongfig", version, about = "Phong and Blinn-Phong lighting from first principles: render scene files and regenerate the lecture's figures", long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Print nothing but errors: no progress bar, no list of written files.
    #[arg(short, long, global = true, conflicts_with = "verbose")]
    quiet: bool,
    /// Also say what each step did: which renderer path a scene took, how long rendering,
    /// encoding and writing took.
    #[arg(short, long, global = true)]
    verbose: bool,
}

/// How much the CLI says besides its results and errors.
static VERBOSITY: std::sync::atomic::AtomicU8 = std::sync::atomic::AtomicU8::new(1);

fn quiet() -> bool {
    VERBOSITY.load(Ordering::Relaxed) == 0
}

fn verbose() -> bool {
    VERBOSITY.load(Ordering::Relaxed) == 2
}

/// A progress bar with ETA on standard error for the renders of `work` when it takes more
/// than a second: drawn only when standard error is a terminal, and never with --quiet.
fn with_progress<T>(what: &str, work: impl FnOnce() -> T) -> T {
    use std::sync::mpsc::RecvTimeoutError;
    if quiet() {
        return work();
    }
    // The watcher wakes every 100 ms, and at once when `work` ends (the sender is dropped).
    let (finished, wait) = std::sync::mpsc::channel::<()>();
    let watcher = {
        let what = what.to_owned();
        std::thread::spawn(move || {
            let start = std::time::Instant::now();
            let (done0, total0) = render::progress::rows();
            let mut bar: Option<indicatif::ProgressBar> = None;
            while let Err(RecvTimeoutError::Timeout) =
                wait.recv_timeout(std::time::Duration::from_millis(100))
            {
                let (d, t) = render::progress::rows();
                if bar.is_none() && start.elapsed().as_secs_f64() > 1.0 && t > total0 {
                    let b = indicatif::ProgressBar::new(t - total0);
                    let style =
                        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {percent}% (ETA {eta})")
                            .map(|s| s.progress_chars("=> "));
                    if let Ok(s) = style {
                        b.set_style(s);
                    }
                    b.set_message(what.clone());
                    bar = Some(b);
                }
                if let Some(b) = &bar {
                    b.set_length(t - total0);
                    b.set_position(d - done0);
                }
            }
            if let Some(b) = bar {
                b.finish_and_clear();
            }
        })
    };
    let out = work();
    drop(finished);
    let _ = watcher.join();
    out
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene file (TOML) to a PNG.
    ///
    /// The scene format is documented in README.md and every key is shown in scenes/*.toml.
    /// The output is written to a temporary file and renamed, so a failed run never leaves
    /// a partial image; the output folder must exist.
    Render(RenderArgs),
    /// Regenerate the lecture's figures (by default all of them, in English, as PNG, into figures/).
    ///
    /// Each figure is drawn once from first principles — rendered panels through the same
    /// renderer as `phongfig render`, diagrams and plots through the drawing module — and
    /// written as PNG, SVG (text as outlines, panels as embedded PNGs) and/or PDF
    /// (selectable text, lossless panels), side by side: figures/fig04-angular-falloff.{png,svg,pdf}.
    /// `--sheet` writes one multi-page PDF of the figures with their captions and bookmarks
    /// instead. All files are written only once every figure has been built, each to a
    /// temporary file that is then renamed: a failed run leaves the previous files as they were.
    Figures(FiguresArgs),
    /// Measure speed against error of every way of computing an image.
    ///
    /// Times each variant (fastest of several runs, whole image including 8-bit encoding)
    /// and compares it with an f64 reference supersampled 16 × 16 with exact silhouette
    /// coverage: f32 vs f64, pow and sRGB methods, supersampling vs analytic coverage,
    /// Phong vs Blinn-Phong, flat / Gouraud / Phong polygonal spheres; then the wall time
    /// and peak memory of `phongfig figures`. Prints a Markdown table and writes a
    /// speed-against-error plot.
    Bench(BenchArgs),
    /// Figure 10's sum for your scene: each term it produces rendered alone, joined by + and
    /// =, under its formula (with the scene's specular model). PNG, SVG or PDF by the
    /// extension of -o.
    Terms(TermsArgs),
    /// A comparison figure from your scene: one --vary gives a row of panels, two give rows ×
    /// columns, each the scene with those values, headed by the lecture's symbols
    /// (α = 8 for shininess, θ_outer = 20° for outer_angle_deg). --delta adds ΔRMS against
    /// the first panel of each row, --profile ROW the brightness along one image row,
    /// --animate the same sweep as an animated PNG. At most 64 panels.
    Grid(GridArgs),
    /// Compare two images the way the snapshot tests do, for testing another renderer (a GPU
    /// shader, an engine's Phong material) against phongfig's references.
    ///
    /// A pixel differs when a channel (alpha included) is off by more than --max levels; the
    /// images match when at most --percent of their pixels differ. Prints the largest
    /// difference, the RMS and the share of differing pixels. Exit status: 0 when they
    /// match, 1 when they do not, 2 when they cannot be compared (unreadable, or of
    /// different sizes).
    Compare(CompareArgs),
    /// Print a shell completion script: phongfig completions bash > /etc/bash_completion.d/phongfig
    /// (zsh: into a folder of $fpath as _phongfig; fish: ~/.config/fish/completions/phongfig.fish).
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// Print the manual page (roff): phongfig man > phongfig.1; man ./phongfig.1
    Man,
}

#[derive(clap::Args)]
struct FigureFromScene {
    /// The scene file.
    scene: PathBuf,
    /// Override a scene key, as `render --set` does (repeatable).
    #[arg(long, value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Language of the figure's own words: en or ru.
    #[arg(long, value_enum, default_value = "en")]
    lang: OneLang,
    /// A caption under the figure (markup: $…$ for math).
    #[arg(long, value_name = "TEXT")]
    caption: Option<String>,
    /// Device pixels per logical unit of a PNG, 0.25 to 8.
    #[arg(long, default_value_t = 1.0, value_parser = parse_scale)]
    scale: f32,
    /// Device pixels per unit of the rendered panels in SVG and PDF, 0.25 to 8.
    #[arg(long, default_value_t = 2.0, value_parser = parse_scale)]
    raster_scale: f32,
    /// Allow heightmap paths that lead outside the scene file's folder.
    #[arg(long)]
    allow_outside_paths: bool,
}

#[derive(clap::Args)]
struct TermsArgs {
    #[command(flatten)]
    from: FigureFromScene,
    /// The figure: .png, .svg or .pdf.
    #[arg(short, long, value_name = "OUT.png")]
    output: PathBuf,
}

#[derive(clap::Args)]
struct GridArgs {
    #[command(flatten)]
    from: FigureFromScene,
    /// A key and its values, KEY=V1,V2,… (TOML values; commas inside [...] belong to a
    /// value): the first --vary makes the columns, a second the rows.
    #[arg(long, value_name = "KEY=V1,V2,…", required = true)]
    vary: Vec<String>,
    /// The figure: .png, .svg or .pdf.
    #[arg(short, long, value_name = "OUT.png", required_unless_present = "animate")]
    output: Option<PathBuf>,
    /// Print ΔRMS (8-bit levels) of each panel against the first of its row.
    #[arg(long)]
    delta: bool,
    /// Add the brightness along this image row (0 at the top) of the first row's panels.
    #[arg(long, value_name = "ROW")]
    profile: Option<u32>,
    /// Also write the sweep as an animated PNG, a frame per panel, looping.
    #[arg(long, value_name = "OUT.png")]
    animate: Option<PathBuf>,
    /// Frames per second of --animate.
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u16).range(1..=60))]
    fps: u16,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum OneLang {
    En,
    Ru,
}

#[derive(clap::Args)]
struct CompareArgs {
    /// The reference image (PNG).
    expected: PathBuf,
    /// The image to check (PNG).
    actual: PathBuf,
    /// Levels a channel may be off before its pixel counts as differing.
    #[arg(long, default_value_t = 2)]
    max: u8,
    /// Percent of pixels that may differ.
    #[arg(long, default_value_t = 0.05, value_parser = parse_percent)]
    percent: f64,
    /// Also write expected | difference ×8 | actual, side by side, to this PNG.
    #[arg(long, value_name = "OUT.png")]
    diff: Option<PathBuf>,
}

fn parse_percent(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|e| format!("{e}"))?;
    if (0.0..=100.0).contains(&v) { Ok(v) } else { Err(format!("{v} is not in 0..=100")) }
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
    /// Only these figures: ids as in --list, a unique prefix (fig04) or the number (4);
    /// repeat or separate by commas.
    #[arg(long, value_name = "ID", value_delimiter = ',')]
    only: Vec<String>,
    /// File formats, comma-separated: png, svg, pdf, or all.
    #[arg(long, value_enum, value_name = "FORMAT", value_delimiter = ',', default_value = "png")]
    format: Vec<FormatArg>,
    /// Device pixels per logical unit of the rendered panels in SVG and PDF files (and the
    /// sheet), 0.25 to 8: 2 keeps them crisp in print.
    #[arg(long, default_value_t = 2.0, value_parser = parse_scale)]
    raster_scale: f32,
    /// Write one PDF of the figures instead, a page each with its number and caption, and a
    /// bookmark per figure (a handout); needs --lang en or ru.
    #[arg(long, value_name = "FILE.pdf", conflicts_with_all = ["format", "caption", "out"])]
    sheet: Option<PathBuf>,
    /// Language of the text: en, ru, or all (both).
    #[arg(long, value_enum, default_value = "en")]
    lang: LangArg,
    /// Device pixels per logical unit of PNG files, 0.25 to 8: 2 for HiDPI screens.
    #[arg(long, default_value_t = 1.0, value_parser = parse_scale)]
    scale: f32,
    /// Add the lecture's caption below each figure.
    #[arg(long)]
    caption: bool,
    /// A transparent page instead of white paper, for figures placed on slides (the
    /// rendered panels keep their own backgrounds).
    #[arg(long)]
    transparent: bool,
    /// List the formats and the figures (id, number, caption in --lang, what cannot be
    /// computed) and exit.
    #[arg(long)]
    list: bool,
    /// Print the wall time and peak memory (VmHWM) to standard error at the end.
    #[arg(long)]
    stats: bool,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum FormatArg {
    Png,
    Svg,
    Pdf,
    All,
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
    /// The scene file, or - for standard input (heightmap paths then resolve from the
    /// current folder).
    scene: PathBuf,
    /// The image: .png, .pfm, .svg or .pdf, by its extension (or --format); - for standard
    /// output.
    #[arg(short, long, value_name = "OUT.png")]
    output: PathBuf,
    /// The file format, whatever the extension: png (8-bit), png16 (16-bit), pfm (linear
    /// floats before clamping), svg or pdf (the image in a page of its size) [default:
    /// from the extension of --output; png for -].
    #[arg(long, value_name = "FORMAT", value_parser = parse_image_format)]
    format: Option<ImageFormat>,
    /// Pixels per inch: a pHYs chunk in PNGs (so print layouts size the image), the page
    /// size of SVG and PDF (96 when not given).
    #[arg(long, value_parser = parse_dpi)]
    dpi: Option<f32>,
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
    /// OUT.emission.png when a material emits), in the output's format.
    #[arg(long)]
    terms: bool,
    /// Allow heightmap paths that lead outside the scene file's folder.
    #[arg(long)]
    allow_outside_paths: bool,
    /// Override a scene key by its key path, as errors print it, with a TOML value:
    /// light[0].focus=8, sphere[1].material.shininess=128, model=phong, camera.eye=[0,-6,3].
    /// Repeatable; checked exactly like the file.
    #[arg(long, value_name = "KEY=VALUE")]
    set: Vec<String>,
}

fn parse_image_format(s: &str) -> Result<ImageFormat, String> {
    ImageFormat::from_name(s).ok_or_else(|| format!("`{s}` is not one of png, png16, pfm, svg, pdf"))
}

fn parse_dpi(s: &str) -> Result<f32, String> {
    let v: f32 = s.parse().map_err(|e| format!("{e}"))?;
    if (1.0..=100_000.0).contains(&v) { Ok(v) } else { Err(format!("{v} is not in 1..=100000")) }
}

#[derive(Clone, Copy, ValueEnum)]
enum ModelArg {
    Phong,
    BlinnPhong,
}

/// Standard output or error; a reader that went away (EPIPE: `phongfig figures --list |
/// head`) ends the printing quietly, as in other Unix tools, while the work and the files
/// it owes go on.
fn write_to(stream: &mut dyn Write, gone: &AtomicBool, args: std::fmt::Arguments) {
    if !gone.load(Ordering::Relaxed) && stream.write_fmt(args).is_err() {
        // Any failure to print (EPIPE above all) is final for this stream.
        gone.store(true, Ordering::Relaxed);
    }
}

static STDOUT_GONE: AtomicBool = AtomicBool::new(false);
static STDERR_GONE: AtomicBool = AtomicBool::new(false);

macro_rules! out {
    ($($t:tt)*) => { write_to(&mut std::io::stdout().lock(), &STDOUT_GONE, format_args!($($t)*)) };
}
macro_rules! outln {
    ($($t:tt)*) => { out!("{}\n", format_args!($($t)*)) };
}
macro_rules! errln {
    ($($t:tt)*) => { write_to(&mut std::io::stderr().lock(), &STDERR_GONE, format_args!("{}\n", format_args!($($t)*))) };
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    VERBOSITY.store(
        if cli.quiet {
            0
        } else if cli.verbose {
            2
        } else {
            1
        },
        Ordering::Relaxed,
    );
    // On SIGINT or SIGTERM, undo what is not written yet and exit as a shell expects.
    let _ = ctrlc::set_handler(|| {
        output::clean_up_after_signal();
        std::process::exit(130);
    });
    let result = match cli.command {
        Command::Render(args) => run_render(&args),
        Command::Figures(args) => run_figures(&args),
        Command::Bench(args) => run_bench(&args),
        Command::Completions { shell } => {
            let mut buf = Vec::new();
            clap_complete::generate(
                shell,
                &mut <Cli as clap::CommandFactory>::command(),
                "phongfig",
                &mut buf,
            );
            out!("{}", String::from_utf8_lossy(&buf));
            Ok(())
        }
        Command::Man => run_man(),
        Command::Terms(args) => run_terms(&args),
        Command::Grid(args) => run_grid(&args),
        Command::Compare(args) => {
            return match run_compare(&args) {
                Ok(true) => ExitCode::SUCCESS,
                Ok(false) => ExitCode::from(1),
                Err(e) => {
                    errln!("error: {e}");
                    ExitCode::from(2)
                }
            };
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            errln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// `-`: standard input or output, as ImageMagick and resvg read it.
fn is_stdio(path: &Path) -> bool {
    path.as_os_str() == "-"
}

impl FigureFromScene {
    fn load_options(&self) -> Result<LoadOptions, Error> {
        let overrides =
            self.set.iter().map(|s| Override::parse(s, "--set")).collect::<Result<Vec<_>, _>>()?;
        Ok(LoadOptions { base_dir: None, allow_outside_paths: self.allow_outside_paths, overrides })
    }

    /// The figure options for a file in `format`.
    fn options(&self, format: Format) -> figures::Options {
        let lang = if self.lang == OneLang::Ru { Lang::Ru } else { Lang::En };
        let scale = if format == Format::Png { self.scale } else { self.raster_scale };
        figures::Options { lang, scale, caption: false, transparent: false }
    }
}

/// The figure format an output's extension names, with the target checked.
fn figure_format(path: &Path) -> Result<Format, Error> {
    output::check_targets(std::slice::from_ref(&path.to_path_buf()))?;
    let ext = path.extension().map(|e| e.to_string_lossy().into_owned()).unwrap_or_default();
    Format::from_name(&ext).ok_or_else(|| {
        Error::Usage(format!(
            "{}: a figure or plot is written as .png, .svg or .pdf, not `{ext}`",
            path.display()
        ))
    })
}

fn run_terms(args: &TermsArgs) -> Result<(), Error> {
    let format = figure_format(&args.output)?;
    let (scene, inputs) = Scene::load_with_inputs(&args.from.scene, &args.from.load_options()?)?;
    output::check_not_inputs(std::slice::from_ref(&args.output), &inputs)?;
    let mut canvas = figures::custom::terms(&scene, &args.from.options(format))?;
    if let Some(text) = &args.from.caption {
        canvas = figures::common::with_caption_text(canvas, text, &args.from.options(format))?;
    }
    output::write_atomically(&[(
        args.output.clone(),
        figures::encode_canvas(&canvas, format, args.from.caption.as_deref())?,
    )])
}

fn run_grid(args: &GridArgs) -> Result<(), Error> {
    let mut vary = args.vary.iter().map(|v| figures::custom::Vary::parse(v));
    let cols = vary.next().expect("clap requires one --vary")?;
    let rows = vary.next().transpose()?;
    if vary.next().is_some() {
        return Err(Error::Usage("--vary: one gives a row, two give rows × columns; not three".into()));
    }
    let sweep = figures::custom::Sweep { cols, rows };
    let format = args.output.as_deref().map(figure_format).transpose()?;
    let animation_format = args.animate.as_deref().map(figure_format).transpose()?;
    if let (Some(a), Some(f)) = (&args.animate, animation_format)
        && f != Format::Png
    {
        return Err(Error::Usage(format!(
            "--animate {}: an animation is an animated PNG (.png)",
            a.display()
        )));
    }
    // Both targets are checked together, before anything is rendered.
    let targets: Vec<PathBuf> = args.output.iter().chain(&args.animate).cloned().collect();
    output::check_targets(&targets)?;
    output::check_not_inputs(&targets, std::slice::from_ref(&args.from.scene))?;
    let load = args.from.load_options()?;
    let source = figures::custom::Source { path: &args.from.scene, options: &load };
    let scenes = sweep.scenes(&source)?;
    let mut files = Vec::new();
    if let (Some(out), Some(format)) = (&args.output, format) {
        let grid_options = figures::custom::GridOptions {
            delta: args.delta,
            profile: args.profile,
            caption: args.from.caption.clone(),
        };
        let canvas = figures::custom::grid(&sweep, &scenes, &grid_options, &args.from.options(format))?;
        files.push((out.clone(), figures::encode_canvas(&canvas, format, args.from.caption.as_deref())?));
    }
    if let Some(a) = &args.animate {
        files.push((
            a.clone(),
            figures::custom::animation(&sweep, &scenes, args.fps, &args.from.options(Format::Png))?,
        ));
    }
    output::write_atomically(&files)
}

/// True when the images match within the tolerance.
fn run_compare(args: &CompareArgs) -> Result<bool, Error> {
    if let Some(d) = &args.diff {
        output::check_targets(std::slice::from_ref(d))?;
    }
    let read = |p: &Path| {
        let bad = |message: String| Error::Image { path: p.to_owned(), message };
        let bytes = std::fs::read(p).map_err(|source| Error::Io { path: p.to_owned(), source })?;
        image::load_from_memory(&bytes).map(|i| i.into_rgba8()).map_err(|e| bad(e.to_string()))
    };
    let (expected, actual) = (read(&args.expected)?, read(&args.actual)?);
    let c = metrics::compare(&expected, &actual, args.max).ok_or_else(|| {
        Error::Usage(format!(
            "the images differ in size: {} is {}×{}, {} is {}×{}",
            args.expected.display(),
            expected.width(),
            expected.height(),
            args.actual.display(),
            actual.width(),
            actual.height()
        ))
    })?;
    if let Some(d) = &args.diff {
        let strip = metrics::diff_strip(&expected, &actual);
        let mut png = Vec::new();
        strip
            .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
            .map_err(|e| Error::Image { path: d.clone(), message: e.to_string() })?;
        output::write_atomically(&[(d.clone(), png)])?;
    }
    let ok = c.passes(args.percent / 100.0);
    outln!(
        "max {} levels, RMS {:.3}, {:.4} % of pixels over {} levels ({} of {}): {} ({} % allowed)",
        c.max,
        c.rms,
        100.0 * c.share(),
        args.max,
        c.differing,
        c.pixels,
        if ok { "match" } else { "DIFFERENT" },
        args.percent
    );
    Ok(ok)
}

fn run_man() -> Result<(), Error> {
    let mut buf = Vec::new();
    clap_mangen::Man::new(<Cli as clap::CommandFactory>::command())
        .render(&mut buf)
        .map_err(|source| Error::Io { path: "-".into(), source })?;
    out!("{}", String::from_utf8_lossy(&buf));
    Ok(())
}

fn run_render(args: &RenderArgs) -> Result<(), Error> {
    let to_stdout = is_stdio(&args.output);
    if to_stdout && args.terms {
        return Err(Error::Usage("--terms writes several files: give -o a file name, not -".into()));
    }
    let format = match (args.format, to_stdout) {
        (Some(f), _) => f,
        (None, true) => ImageFormat::Png,
        (None, false) => ImageFormat::from_path(&args.output)?,
    };
    let overrides = args.set.iter().map(|s| Override::parse(s, "--set")).collect::<Result<Vec<_>, _>>()?;
    let options = LoadOptions { base_dir: None, allow_outside_paths: args.allow_outside_paths, overrides };
    let (mut scene, inputs) = if is_stdio(&args.scene) {
        Scene::from_reader(std::io::stdin().lock(), "<stdin>", &options)?
    } else {
        Scene::load_with_inputs(&args.scene, &options)?
    };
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
    let file = if is_stdio(&args.scene) { "<stdin>".into() } else { args.scene.display().to_string() };
    let flags =
        args.width.is_some() || args.height.is_some() || args.samples.is_some() || args.model.is_some();
    let source = if flags { format!("{file} with the command-line options") } else { file };
    scene.check().map_err(|v| v.in_source(&source))?;
    if matches!(format, ImageFormat::Png16 | ImageFormat::Pfm) && scene.image.antialias == Antialias::Coverage
    {
        return Err(Error::Invalid {
            file: source,
            key: "image.antialias".into(),
            message: "16-bit and float images (png16, pfm) are rendered on the f64 path, which samples \
                      regularly: \"coverage\" is for 8-bit PNG, SVG and PDF; use \"supersample\""
                .into(),
        });
    }
    let layers = layer_plan(&scene, args.terms);
    let paths: Vec<PathBuf> = layers
        .iter()
        .map(|l| if l.is_total() { args.output.clone() } else { output::sibling(&args.output, l.name()) })
        .collect();
    // Every target is checked before the render, which may take long.
    if !to_stdout {
        output::check_targets(&paths)?;
        output::check_not_inputs(&paths, &inputs)?;
    }
    if verbose() {
        let path = if fast::supports(&scene) { "the fast path (f32 lanes)" } else { "the f64 path" };
        let (w, h, n) = (scene.image.width, scene.image.height, scene.image.samples);
        errln!("render: {w}×{h} pixels, {n}×{n} samples, {} layer(s), on {path}", layers.len());
    }
    let start = std::time::Instant::now();
    let encoded = with_progress("rendering", || {
        export::export(&scene, &layers, format, &export::ExportOptions { dpi: args.dpi })
    })?;
    if verbose() {
        errln!("render: rendered and encoded in {:.3} s", start.elapsed().as_secs_f64());
    }
    if to_stdout {
        let mut out = std::io::stdout().lock();
        return match out.write_all(&encoded[0]).and_then(|()| out.flush()) {
            // A reader that went away (`| head -c 10`) is not an error.
            Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
                Err(Error::Io { path: "-".into(), source: e })
            }
            _ => Ok(()),
        };
    }
    let start = std::time::Instant::now();
    output::write_atomically(&paths.into_iter().zip(encoded).collect::<Vec<_>>())?;
    if verbose() {
        errln!("render: written in {:.3} s", start.elapsed().as_secs_f64());
    }
    Ok(())
}

fn run_figures(args: &FiguresArgs) -> Result<(), Error> {
    let start = std::time::Instant::now();
    let langs: &[Lang] = match args.lang {
        LangArg::En => &[Lang::En],
        LangArg::Ru => &[Lang::Ru],
        LangArg::All => &[Lang::En, Lang::Ru],
    };
    if args.list {
        outln!(
            "Formats: png, svg, pdf (--format, comma-separated, or all); one PDF of them all with --sheet.\n"
        );
        for f in figures::registry() {
            for &lang in langs {
                let status = match f.not_computed {
                    None => "computed".to_owned(),
                    Some(note) => format!("partly computed: {}", plain_text(note.get(lang))),
                };
                outln!(
                    "{:<28} fig. {:>2}  {status}\n    {}",
                    f.id,
                    f.number,
                    plain_text(f.caption.get(lang))
                );
            }
        }
        return Ok(());
    }
    let jobs = figures::jobs(&args.only, langs, &args.out)?;
    let files = match &args.sheet {
        Some(path) => {
            let [lang] = langs else {
                return Err(Error::Usage(
                    "--sheet makes one PDF in one language: use --lang en or --lang ru".into(),
                ));
            };
            output::check_targets(std::slice::from_ref(path))?;
            let chosen: Vec<_> = jobs.iter().map(|j| j.figure).collect();
            vec![(path.clone(), figures::sheet(&chosen, *lang, args.raster_scale)?)]
        }
        None => {
            let formats = formats(&args.format);
            for lang in langs {
                output::create_folder(&args.out.join(lang.folder()))?;
            }
            let paths: Vec<PathBuf> = jobs.iter().flat_map(|j| formats.iter().map(|f| j.path(*f))).collect();
            output::check_targets(&paths)?;
            let options = figures::Options {
                scale: args.scale,
                caption: args.caption,
                transparent: args.transparent,
                ..figures::Options::default()
            };
            with_progress("figures", || figures::build(&jobs, &formats, &options, args.raster_scale))?
        }
    };
    output::write_atomically(&files)?;
    if !quiet() {
        for (path, _) in &files {
            outln!("{}", path.display());
        }
    }
    if args.stats {
        let peak =
            metrics::peak_memory_kib().map_or("unknown".into(), |k| format!("{:.1} MiB", k as f64 / 1024.0));
        errln!(
            "stats: {} files, wall {:.4} s, peak memory {peak}",
            files.len(),
            start.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// The formats the `--format` list names, each once.
fn formats(names: &[FormatArg]) -> Vec<Format> {
    let mut formats: Vec<Format> = names
        .iter()
        .flat_map(|n| match n {
            FormatArg::Png => vec![Format::Png],
            FormatArg::Svg => vec![Format::Svg],
            FormatArg::Pdf => vec![Format::Pdf],
            FormatArg::All => Format::ALL.to_vec(),
        })
        .collect();
    formats.sort();
    formats.dedup();
    formats
}

fn run_bench(args: &BenchArgs) -> Result<(), Error> {
    // The plot's target is checked before benchmarking; a quick run without --plot writes
    // a new file of its own in the temporary folder instead (never the committed plot).
    let plot_path = match (&args.plot, args.quick) {
        (Some(p), _) => Some(p.clone()),
        (None, true) => None,
        (None, false) => Some(PathBuf::from("figures/speed-vs-error.png")),
    };
    let plot_format = plot_path.as_deref().map_or(Ok(Format::Png), figure_format)?;
    let options = if args.quick { bench::BenchOptions::quick() } else { bench::BenchOptions::full() };
    let machine = bench::machine();
    // Figures first, while the process holds little else, so the peak memory is theirs.
    let timing = if args.figure_runs > 0 { Some(figures::time_builds(args.figure_runs)?) } else { None };
    let (rows, self_error) = bench::run(&options, |what| {
        if !quiet() {
            errln!("bench: {what}");
        }
    })?;
    outln!(
        "Machine: {machine}. Sphere scene {0}×{0}, reference {1}×{1} samples per pixel with exact silhouette coverage.",
        options.size,
        options.reference_samples
    );
    outln!(
        "Reference self-check: it differs from a {0}×{0}-sample reference by at most {self_error:.3} levels (before rounding).\n",
        options.reference_samples * 3 / 2
    );
    out!("{}", bench::table(&rows));
    if let Some(t) = timing {
        let peak = t.peak_mib.map_or("unknown".into(), |m| format!("{m:.1} MiB"));
        outln!(
            "\nAll figures (English), built and PNG-encoded in this process: median wall {:.3} s, peak memory {peak}, over {} runs.",
            t.wall,
            args.figure_runs
        );
    }
    let title = format!("Speed against error — {machine}{}", if args.quick { " (quick)" } else { "" });
    let plot = bench::plot(&rows, &title)?;
    let path = match &plot_path {
        Some(p) => {
            output::write_atomically(&[(
                p.clone(),
                figures::encode_canvas(&plot, plot_format, Some(&title))?,
            )])?;
            p.clone()
        }
        None => {
            let png = figures::encode_canvas(&plot, Format::Png, None)?;
            output::save_new_in(&std::env::temp_dir(), "phongfig-speed-vs-error-quick.", ".png", &png)?
        }
    };
    errln!("bench: plot written to {}", path.display());
    Ok(())
}
