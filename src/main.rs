//! The `phongfig` command line: parse, call the library, print `error: …`, exit non-zero.

use clap::{Parser, Subcommand, ValueEnum};
use phongfig::figures::{self, Lang};
use phongfig::lighting::{SpecularModel, Term};
use phongfig::render::{Layer, render_layers};
use phongfig::scene::file::check_budget;
use phongfig::{Error, Scene, limits, output};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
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
    /// Device pixels per logical unit: 2 for HiDPI screens or print.
    #[arg(long, default_value_t = 1.0, value_parser = parse_scale)]
    scale: f32,
    /// Add the lecture's caption below each figure.
    #[arg(long)]
    caption: bool,
    /// List the figures (id, number, caption, what cannot be computed) and exit.
    #[arg(long)]
    list: bool,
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
    check_budget(
        &args.output.display().to_string(),
        image.width.into(),
        image.height.into(),
        image.samples.into(),
    )?;
    if let Some(m) = args.model {
        scene.model = match m {
            ModelArg::Phong => SpecularModel::Phong,
            ModelArg::BlinnPhong => SpecularModel::BlinnPhong,
        };
    }
    let mut layers = vec![(Layer::Total, args.output.clone())];
    if args.terms {
        let emits = scene.objects.iter().any(|o| o.material.k_e != glam::DVec3::ZERO);
        let mut terms =
            vec![(Term::Ambient, "ambient"), (Term::Diffuse, "diffuse"), (Term::Specular, "specular")];
        if emits {
            terms.insert(0, (Term::Emission, "emission"));
        }
        for (term, name) in terms {
            layers.push((Layer::Term(term), sibling(&args.output, name)));
        }
    }
    let which: Vec<Layer> = layers.iter().map(|(l, _)| *l).collect();
    let images = render_layers(&scene, &which)?;
    let files = images
        .iter()
        .zip(&layers)
        .map(|(img, (_, path))| Ok((path.clone(), output::encode_png(img)?)))
        .collect::<Result<Vec<_>, Error>>()?;
    output::write_atomically(&files)
}

fn run_figures(args: &FiguresArgs) -> Result<(), Error> {
    if args.list {
        for f in figures::registry() {
            let status = match f.not_computed {
                None => "computed".to_owned(),
                Some(note) => format!("partly computed: {}", note.en),
            };
            println!("{:<28} fig. {:>2}  {status}\n    {}", f.id, f.number, f.caption.en);
        }
        return Ok(());
    }
    let chosen: Vec<&figures::Figure> = if args.only.is_empty() {
        figures::registry().iter().collect()
    } else {
        args.only.iter().map(|id| figures::find(id)).collect::<Result<_, _>>()?
    };
    let langs: &[(Lang, &str)] = match args.lang {
        LangArg::En => &[(Lang::En, "")],
        LangArg::Ru => &[(Lang::Ru, "ru")],
        LangArg::All => &[(Lang::En, ""), (Lang::Ru, "ru")],
    };
    let mut files = Vec::new();
    for &(lang, sub) in langs {
        let options = figures::Options { lang, scale: args.scale, caption: args.caption };
        let dir = args.out.join(sub);
        std::fs::create_dir_all(&dir).map_err(|source| Error::Io { path: dir.clone(), source })?;
        let images = figures::render_all(&chosen, &options)?;
        for (f, image) in chosen.iter().zip(images) {
            files.push((dir.join(format!("{}.png", f.id)), image));
        }
    }
    let encoded = files
        .par_iter()
        .map(|(path, image)| Ok((path.clone(), output::encode_png(image)?)))
        .collect::<Result<Vec<_>, Error>>()?;
    output::write_atomically(&encoded)?;
    for (path, _) in &encoded {
        println!("{}", path.display());
    }
    Ok(())
}

/// OUT.png → OUT.<name>.png.
fn sibling(out: &Path, name: &str) -> PathBuf {
    let stem = out.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let ext = out.extension().map(|e| e.to_string_lossy().into_owned()).unwrap_or_else(|| "png".into());
    out.with_file_name(format!("{stem}.{name}.{ext}"))
}
