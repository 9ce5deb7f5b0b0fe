//! Figures from the user's own scene file, laid out as the lecture's comparisons are:
//!
//! - [`terms`]: figure 10's sum for any scene — each term the scene produces rendered
//!   alone, joined by + and =, under its formula (with the scene's specular model).
//! - [`grid`]: a parameter sweep — the scene with one key (a row) or two (rows × columns)
//!   set to each value, column and row headers written as the lecture's symbols (`α = 8`
//!   for `shininess`, `θ_outer = 20°`), optionally ΔRMS against the first panel of each
//!   row (figure 14) and the brightness along one image row (figure 1).
//! - [`animation`]: the same sweep as the frames of an animated PNG.
//!
//! Every panel is the scene file read again with the sweep's values as overrides, so each
//! value is checked exactly as the file is, and an error names `--vary` and the value.

use super::common::{canvas, draw_render, label_style, note_style};
use super::fig10_reflection_terms::{TermPanel, build_sum_sized};
use super::{Options, Tr, tr};
use crate::draw::{Anchor, Axis, Canvas, Grid, HAlign, Plot, Point, Rect, SERIES, Stroke, measure};
use crate::error::{Error, Result};
use crate::lighting::{Rgb, SpecularModel, Term};
use crate::metrics::error8;
use crate::render::Layer;
use crate::scene::{LoadOptions, Override, Scene};
use std::path::Path;

/// Most panels a grid or an animation may have.
pub const MAX_PANELS: usize = 64;

// ---------------------------------------------------------------------------------------
// terms

/// The scene's figure-10 sum: the terms it produces (emission where a material emits,
/// ambient where k_a·I_a is not zero, diffuse and specular where lights meet k_d or k_s),
/// +, =, and the total, each under its formula.
///
/// # Errors
/// As [`crate::render::render`].
pub fn terms(scene: &Scene, options: &Options) -> Result<Canvas> {
    let panels = term_panels(scene);
    let (w, h) = (f64::from(scene.image.width), f64::from(scene.image.height));
    // Panels 200 units tall at the scene's aspect (at most 400 wide).
    let side_w = (200.0 * w / h).clamp(60.0, 400.0) as f32;
    build_sum_sized(options, scene, &panels, (side_w, 200.0), scene.image.samples)
}

/// The panels [`terms`] draws for `scene`.
#[must_use]
pub fn term_panels(scene: &Scene) -> Vec<TermPanel> {
    let any = |f: &dyn Fn(&crate::lighting::Material) -> Rgb| {
        scene.objects.iter().any(|o| f(&o.material) != Rgb::ZERO)
    };
    let lit = !scene.lights.is_empty();
    let specular = match scene.model {
        SpecularModel::Phong => "$k_s I_j max(0, R·V)^α$",
        SpecularModel::BlinnPhong => "$k_s I_j max(0, N·H)^α$",
    };
    let candidates = [
        (any(&|m| m.k_e), Term::Emission, tr("Emission", "Излучение"), "$k_e$"),
        (any(&|m| m.k_a) && scene.ambient != Rgb::ZERO, Term::Ambient, tr("Ambient", "Фоновое"), "$k_a I_a$"),
        (lit && any(&|m| m.k_d), Term::Diffuse, tr("Diffuse", "Диффузное"), "$k_d I_j max(0, N·L)$"),
        (lit && any(&|m| m.k_s), Term::Specular, tr("Specular", "Зеркальное"), specular),
    ];
    let mut panels: Vec<TermPanel> = candidates
        .into_iter()
        .filter(|c| c.0)
        .map(|(_, term, title, formula)| TermPanel {
            layer: Layer::Term(term),
            title,
            formula: tr(formula, formula),
        })
        .collect();
    panels.push(TermPanel { layer: Layer::Total, title: tr("Total", "Итог"), formula: tr("$I$", "$I$") });
    panels
}

// ---------------------------------------------------------------------------------------
// grid

/// One swept key and its values, from `--vary KEY=V1,V2,…`.
#[derive(Clone, Debug, PartialEq)]
pub struct Vary {
    /// The key path, as `--set` takes it.
    pub key: String,
    /// Each value as written (TOML).
    pub values: Vec<String>,
}

impl Vary {
    /// Parses `KEY=V1,V2,…`; commas inside `[…]`, `{…}` or quotes belong to a value.
    ///
    /// # Errors
    /// [`Error::Usage`] without `=`, with an empty list, or with an empty value.
    pub fn parse(arg: &str) -> Result<Vary> {
        let usage = |why: &str| {
            Error::Usage(format!(
                "--vary {arg}: {why}; write KEY=V1,V2,…, e.g. sphere[0].material.shininess=8,32,128"
            ))
        };
        let (key, list) = arg.split_once('=').ok_or_else(|| usage("no `=`"))?;
        let values = split_values(list);
        if values.is_empty() || values.iter().any(String::is_empty) {
            return Err(usage("an empty value or list"));
        }
        Override::parse(&format!("{key}={}", values[0]), "--vary")?;
        Ok(Vary { key: key.trim().to_owned(), values })
    }

    /// The override that sets value `i`.
    fn at(&self, i: usize) -> Result<Override> {
        Override::parse(&format!("{}={}", self.key, self.values[i]), "--vary")
    }
}

/// `a,[1,2],"x,y"` → `a`, `[1,2]`, `"x,y"`.
fn split_values(list: &str) -> Vec<String> {
    let (mut out, mut cur, mut depth, mut quoted) = (Vec::new(), String::new(), 0i32, false);
    for c in list.chars() {
        match c {
            '"' => quoted = !quoted,
            '[' | '{' if !quoted => depth += 1,
            ']' | '}' if !quoted => depth -= 1,
            ',' if !quoted && depth == 0 => {
                out.push(cur.trim().to_owned());
                cur.clear();
                continue;
            }
            _ => {}
        }
        cur.push(c);
    }
    out.push(cur.trim().to_owned());
    out
}

/// Where a sweep's scenes come from: the scene file and the `--set` overrides under it.
#[derive(Clone, Debug)]
pub struct Source<'a> {
    /// The scene file.
    pub path: &'a Path,
    /// Its options, `--set` overrides included.
    pub options: &'a LoadOptions,
}

impl Source<'_> {
    /// The scene with `extra` overrides after the `--set` ones.
    fn scene(&self, extra: &[Override]) -> Result<Scene> {
        let mut options = self.options.clone();
        options.overrides.extend_from_slice(extra);
        Scene::load_with_inputs(self.path, &options).map(|(s, _)| s)
    }
}

/// A sweep: the columns' key and, for a grid of rows, the rows' key.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// One panel per value, left to right.
    pub cols: Vary,
    /// One row per value, top to bottom.
    pub rows: Option<Vary>,
}

impl Sweep {
    fn shape(&self) -> (usize, usize) {
        (self.rows.as_ref().map_or(1, |r| r.values.len()), self.cols.values.len())
    }

    /// The scenes, row by row, each checked like the file.
    ///
    /// # Errors
    /// [`Error::Usage`] over [`MAX_PANELS`]; a value the scene refuses, naming `--vary`.
    pub fn scenes(&self, source: &Source) -> Result<Vec<Scene>> {
        let (rows, cols) = self.shape();
        if rows * cols > MAX_PANELS {
            return Err(Error::Usage(format!(
                "{rows} × {cols} = {} panels is over the limit of {MAX_PANELS}",
                rows * cols
            )));
        }
        let mut scenes = Vec::with_capacity(rows * cols);
        for r in 0..rows {
            for c in 0..cols {
                let mut extra = vec![self.cols.at(c)?];
                if let Some(rv) = &self.rows {
                    extra.push(rv.at(r)?);
                }
                scenes.push(source.scene(&extra)?);
            }
        }
        Ok(scenes)
    }
}

/// Refuses scenes that are not one per panel of the sweep.
fn check_panels(sweep: &Sweep, scenes: &[Scene]) -> Result<()> {
    let (rows, cols) = sweep.shape();
    if scenes.len() == rows * cols {
        Ok(())
    } else {
        Err(Error::Usage(format!("{} scenes for a sweep of {rows} × {cols} panels", scenes.len())))
    }
}

/// What a grid shows besides its panels.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GridOptions {
    /// ΔRMS (8-bit levels) of each panel against the first of its row.
    pub delta: bool,
    /// The brightness along this image row of the first row's panels, as a plot.
    pub profile: Option<u32>,
    /// A caption under the figure (markup).
    pub caption: Option<String>,
}

/// The header of a swept value: the lecture's symbol for the key and the value
/// (`$α$ = 8`, `$θ_{outer}$ = 20°`, `$a_2$ = 0.1`), or the key's own text.
#[must_use]
pub fn header(key: &str, value: &str) -> String {
    let last = key.rsplit('.').next().unwrap_or(key);
    let (name, index) = match last.split_once('[') {
        Some((n, i)) => (n, i.strip_suffix(']')),
        None => (last, None),
    };
    let symbol = match (name, index) {
        ("shininess", _) => Some("$α$".to_owned()),
        ("focus", _) => Some("$α_{spot}$".to_owned()),
        ("outer_angle_deg", _) => Some("$θ_{outer}$".to_owned()),
        ("fov_deg", _) => Some("fov".to_owned()),
        ("attenuation", Some(i)) => Some(format!("$a_{i}$")),
        ("attenuation", None) => Some("$(a_0, a_1, a_2)$".to_owned()),
        ("ke" | "ka" | "kd" | "ks", _) => Some(format!("$k_{}$", &name[1..])),
        ("intensity", _) => Some("$I_j$".to_owned()),
        ("ambient", _) => Some("$I_a$".to_owned()),
        ("radius", _) => Some("$r$".to_owned()),
        ("samples", _) => Some("$n$".to_owned()),
        _ => None,
    };
    let degrees = name.ends_with("_deg") && value.parse::<f64>().is_ok();
    let value = if degrees { format!("{value}°") } else { value.replace('"', "") };
    match symbol {
        Some(s) => format!("{s} = {value}"),
        None => format!("{} = {value}", key.replace('_', "\\_")),
    }
}

const PROFILE_X: Tr = tr("$x$ (pixels of the image row)", "$x$ (пиксели строки изображения)");
const PROFILE_Y: Tr = tr("8-bit level (mean of R, G, B)", "8-битный уровень (среднее R, G, B)");

/// The sweep as a grid of rendered panels with headers; `scenes` are the sweep's
/// ([`Sweep::scenes`]), made once for the grid and the animation alike.
///
/// # Errors
/// As [`crate::render::render`]; [`Error::Usage`] for a profile row outside the image, or
/// scenes that are not the sweep's panels.
pub fn grid(
    sweep: &Sweep,
    scenes: &[Scene],
    grid_options: &GridOptions,
    options: &Options,
) -> Result<Canvas> {
    check_panels(sweep, scenes)?;
    let (rows, cols) = sweep.shape();
    let (pw, ph) = (scenes[0].image.width as f32, scenes[0].image.height as f32);
    if let Some(r) = grid_options.profile.filter(|r| *r >= scenes[0].image.height) {
        return Err(Error::Usage(format!(
            "--profile {r}: the image has rows 0 to {}",
            scenes[0].image.height - 1
        )));
    }
    let style = label_style();
    let row_labels: Vec<String> = sweep
        .rows
        .iter()
        .flat_map(|v| (0..v.values.len()).map(move |i| header(&v.key, &v.values[i])))
        .collect();
    let label_w = row_labels.iter().map(|l| measure(l, &style).width).fold(0.0, f32::max);
    let left = if row_labels.is_empty() { 0.0 } else { label_w + 28.0 };
    let delta_h = if grid_options.delta { 22.0 } else { 0.0 };
    let profile_h = if grid_options.profile.is_some() { 260.0 } else { 0.0 };
    let g = Grid { title_height: 28.0, gap_y: 10.0 + delta_h, ..Grid::new(rows, cols) };
    let (gw, gh) = g.canvas_size(pw, ph);
    let caption_w = gw + left - 24.0;
    let caption_h = grid_options
        .caption
        .as_ref()
        .map_or(0.0, |t| crate::draw::caption_height(t, &note_style(), caption_w) + 8.0);
    let (w, h) = (gw + left, gh + delta_h + profile_h + caption_h);
    let mut c = canvas(w, h, options)?;
    let layout = g.split(gw, gh);
    let mut images = Vec::with_capacity(scenes.len());
    for (k, (scene, cell)) in scenes.iter().zip(&layout.panels).enumerate() {
        let content = cell.content.translate(left, 0.0);
        let title = cell.title.translate(left, 0.0);
        if cell.row == 0 {
            let t = header(&sweep.cols.key, &sweep.cols.values[k % cols]);
            c.text(title.center(), &t, &style, Anchor::CENTER);
        }
        if let Some(label) = row_labels.get(cell.row).filter(|_| cell.col == 0) {
            c.text(Point::from_xy(left - 12.0, content.center().y), label, &style, Anchor::MIDDLE_RIGHT);
        }
        let image =
            crate::render::render(&super::common::sized(scene, content, scene.image.samples, options))?;
        c.group("panel", |c| c.draw_image(&image, content));
        images.push((image, content));
    }
    if grid_options.delta {
        for (k, (image, rect)) in images.iter().enumerate() {
            let first = &images[k - k % cols].0;
            let rms = error8(first.data(), image.data(), None).rms;
            let at = Point::from_xy(rect.center().x, rect.bottom + 4.0 + delta_h / 2.0);
            c.text(at, &format!("$Δ_{{\\text{{RMS}}}} = {rms:.2}$"), &note_style(), Anchor::CENTER);
        }
    }
    if let Some(row) = grid_options.profile {
        let area = Rect::from_xywh(left + 12.0, gh + delta_h + 6.0, gw - 24.0, profile_h - 16.0);
        draw_profile(&mut c, area, &scenes[..cols], &images[..cols], sweep, row, options)?;
    }
    if let Some(text) = &grid_options.caption {
        let rect = Rect::from_xywh(12.0, h - caption_h, caption_w, caption_h - 8.0);
        c.group("caption", |c| c.caption(rect, text, &note_style(), HAlign::Left));
    }
    Ok(c)
}

/// Brightness along image row `row` of each panel, with the row marked beside the panels.
fn draw_profile(
    c: &mut Canvas,
    area: Rect,
    scenes: &[Scene],
    images: &[(crate::draw::Pixmap, Rect)],
    sweep: &Sweep,
    row: u32,
    options: &Options,
) -> Result<()> {
    let width = f64::from(scenes[0].image.width);
    let plot = Plot::new(
        area,
        Axis::linear(0.0, width, PROFILE_X.get(options.lang)),
        Axis::linear(0.0, 255.0, PROFILE_Y.get(options.lang)),
    );
    plot.draw_frame(c);
    let mut legend = Vec::new();
    for (k, (image, rect)) in images.iter().enumerate() {
        let colour = SERIES[k % SERIES.len()];
        let stroke = Stroke::new(2.0, colour);
        let y_device =
            ((f64::from(row) + 0.5) / f64::from(scenes[k].image.height) * f64::from(image.height())) as u32;
        let n = image.width();
        let levels: Vec<(f64, f64)> = (0..n)
            .filter_map(|x| image.pixel(x, y_device.min(image.height() - 1)))
            .enumerate()
            .map(|(x, p)| {
                let mean = (f64::from(p.red()) + f64::from(p.green()) + f64::from(p.blue())) / 3.0;
                ((x as f64 + 0.5) / f64::from(n) * width, mean)
            })
            .collect();
        plot.polyline(c, &levels, &stroke);
        // The profiled row, marked at both sides of the panel.
        let y = rect.top + (row as f32 + 0.5) / scenes[k].image.height as f32 * rect.height();
        c.line(Point::from_xy(rect.left - 7.0, y), Point::from_xy(rect.left - 1.0, y), &stroke);
        c.line(Point::from_xy(rect.right + 1.0, y), Point::from_xy(rect.right + 7.0, y), &stroke);
        legend.push((header(&sweep.cols.key, &sweep.cols.values[k]), stroke));
    }
    let entries: Vec<(&str, Stroke)> = legend.iter().map(|(l, s)| (l.as_str(), *s)).collect();
    plot.legend(c, &entries, crate::draw::Corner::TopRight);
    Ok(())
}

// ---------------------------------------------------------------------------------------
// animation

/// The sweep as the frames of an animated PNG, `fps` frames a second, looping: each frame
/// a panel under its header. The bytes depend on the scene and the sweep alone.
///
/// # Errors
/// As [`grid`], and [`Error::Image`] if the encoder fails.
pub fn animation(sweep: &Sweep, scenes: &[Scene], fps: u16, options: &Options) -> Result<Vec<u8>> {
    check_panels(sweep, scenes)?;
    let cols = sweep.cols.values.len();
    // Every frame has the first scene's size (an APNG's frames are equal), as a grid's panels do.
    let size = (scenes[0].image.width as f32, scenes[0].image.height as f32);
    let frames: Vec<crate::draw::Pixmap> = scenes
        .iter()
        .enumerate()
        .map(|(k, scene)| {
            let mut title = header(&sweep.cols.key, &sweep.cols.values[k % cols]);
            if let Some(r) = &sweep.rows {
                title = format!("{}, {title}", header(&r.key, &r.values[k / cols]));
            }
            frame(scene, size, &title, options)
        })
        .collect::<Result<_>>()?;
    apng(&frames, fps)
}

/// One frame: the panel, `size` logical pixels, under a title strip.
fn frame(scene: &Scene, size: (f32, f32), title: &str, options: &Options) -> Result<crate::draw::Pixmap> {
    let g = Grid { title_height: 28.0, ..Grid::new(1, 1) };
    let (w, h) = g.canvas_size(size.0, size.1);
    let mut c = canvas(w, h, options)?;
    let cell = g.split(w, h).panels[0];
    c.text(cell.title.center(), title, &label_style(), Anchor::CENTER);
    draw_render(&mut c, scene, cell.content, scene.image.samples, options)?;
    let (dw, dh) = c.device_size();
    c.to_pixmap()
        .ok_or_else(|| Error::TooLarge { what: "frame".into(), reason: format!("{dw}×{dh} pixels") })
}

/// An APNG of equal-sized frames (the png crate's animation support).
fn apng(frames: &[crate::draw::Pixmap], fps: u16) -> Result<Vec<u8>> {
    let fail = |e: png::EncodingError| Error::Image { path: "<apng>".into(), message: e.to_string() };
    let (w, h) = (frames[0].width(), frames[0].height());
    let mut out = Vec::new();
    let meta = crate::output::PngMeta::default();
    let mut encoder =
        crate::output::png_encoder(&mut out, (w, h), png::ColorType::Rgb, png::BitDepth::Eight, &meta);
    encoder.set_animated(frames.len() as u32, 0).map_err(fail)?;
    encoder.set_frame_delay(1, fps.max(1)).map_err(fail)?;
    let mut writer = encoder.write_header().map_err(fail)?;
    for f in frames {
        writer.write_image_data(&crate::output::rgb_levels(f)).map_err(fail)?;
    }
    writer.finish().map_err(fail)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headers_speak_the_lectures_symbols() {
        assert_eq!(header("sphere[0].material.shininess", "8"), "$α$ = 8");
        assert_eq!(header("light[1].outer_angle_deg", "20"), "$θ_{outer}$ = 20°");
        assert_eq!(header("light[0].attenuation[2]", "0.1"), "$a_2$ = 0.1");
        assert_eq!(header("sphere[0].material.ks", "0.5"), "$k_s$ = 0.5");
        assert_eq!(header("model", "\"phong\""), "model = phong");
        assert_eq!(header("image.antialias", "coverage"), "image.antialias = coverage");
    }

    #[test]
    fn lists_split_at_top_level_commas() {
        assert_eq!(split_values("8, 32,128"), ["8", "32", "128"]);
        assert_eq!(split_values("[0,-6,3],[0,-3,6]"), ["[0,-6,3]", "[0,-3,6]"]);
        assert_eq!(split_values("\"a,b\",c"), ["\"a,b\"", "c"]);
        assert!(Vary::parse("shininess=").is_err() && Vary::parse("shininess").is_err());
        assert!(Vary::parse("sphere[0].material.shininess=8,,3").is_err());
    }

    #[test]
    fn term_panels_follow_the_scene() {
        let scene =
            Scene::from_toml(include_str!("../../scenes/terms.toml"), "terms.toml", &LoadOptions::default())
                .unwrap();
        let names: Vec<Layer> = term_panels(&scene).iter().map(|p| p.layer).collect();
        assert_eq!(names.last(), Some(&Layer::Total));
        let mut dark = scene.clone();
        dark.lights.clear();
        assert!(
            term_panels(&dark)
                .iter()
                .all(|p| !matches!(p.layer, Layer::Term(Term::Diffuse | Term::Specular)))
        );
        assert!(
            term_panels(&scene).iter().any(|p| p.formula.en.contains("N·H") || p.formula.en.contains("R·V"))
        );
    }
}
