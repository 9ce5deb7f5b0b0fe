//! The SVG backend: a canvas's display list as SVG 1.1, one user unit per logical unit.
//!
//! Text is written as glyph outlines (paths), so the figure looks the same in every viewer
//! with no font installed; each label's path carries a `<title>` with its text. Rendered
//! panels are embedded as PNG `<image>`s (data: URIs). Clips become `<clipPath>`s, and
//! each part of the figure a `<g>` with an id (`plot`, `legend`, `panel`, …, made unique
//! with `-2`, `-3` …) that a user can restyle. Numbers are written to 1/1000 of a unit,
//! so the bytes are the same on every run.
//!
//! Written by hand with `write!`: the format needs five elements, and the crates that
//! write XML either leave `&` unescaped (xmlwriter) or build a map per element (svg).

use std::collections::BTreeMap;
use std::fmt::Write;

use base64::Engine;
use tiny_skia::{Color, Path, PathSegment};

use super::canvas::Canvas;
use super::display::{Item, TextRun};
use super::geom::Rect;
use super::markup::plain_text;
use super::style::Stroke;
use crate::error::Result;

/// The canvas as an SVG document; `title` (plain text) becomes its `<title>`.
///
/// # Errors
/// [`crate::Error::Image`] if a rendered panel cannot be PNG-encoded (it can for valid
/// pixmaps).
pub fn to_svg(canvas: &Canvas, title: Option<&str>) -> Result<String> {
    let mut w = Writer::default();
    let (width, height) = (num(canvas.width()), num(canvas.height()));
    let _ = write!(
        w.out,
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" \
         xmlns:xlink=\"http://www.w3.org/1999/xlink\" version=\"1.1\" width=\"{width}\" height=\"{height}\" \
         viewBox=\"0 0 {width} {height}\">\n"
    );
    if let Some(t) = title {
        let _ = writeln!(w.out, "<title>{}</title>", escape(t));
    }
    if canvas.background().alpha() > 0.0 {
        let _ = writeln!(w.out, "<rect width=\"{width}\" height=\"{height}\"{}/>", fill(canvas.background()));
    }
    for item in canvas.items() {
        w.item(item)?;
    }
    w.out.push_str("</svg>\n");
    Ok(w.out)
}

#[derive(Default)]
struct Writer {
    out: String,
    clips: usize,
    ids: BTreeMap<&'static str, usize>,
}

impl Writer {
    fn item(&mut self, item: &Item) -> Result<()> {
        match item {
            Item::Fill { path, color } => self.path(path, &fill(*color), None),
            Item::Stroke { path, stroke: s } => self.path(path, &stroke(s), None),
            Item::Arrow { shaft, head, stroke: s, .. } => {
                if let Some(shaft) = shaft {
                    self.path(shaft, &stroke(s), None);
                }
                if let Some(head) = head {
                    self.path(head, &fill(s.color), None);
                }
            }
            Item::Text(run) => self.text(run),
            Item::Image { image, rect } => self.image(image.png()?, *rect),
            Item::ClipBegin(path) => {
                self.clips += 1;
                let id = self.clips;
                let _ = writeln!(self.out, "<clipPath id=\"clip{id}\"><path d=\"{}\"/></clipPath>", d(path));
                let _ = writeln!(self.out, "<g clip-path=\"url(#clip{id})\">");
            }
            Item::ClipEnd | Item::GroupEnd => self.out.push_str("</g>\n"),
            Item::GroupBegin(name) => {
                let n = self.ids.entry(name).or_insert(0);
                *n += 1;
                let id = if *n == 1 { (*name).to_owned() } else { format!("{name}-{n}") };
                let _ = writeln!(self.out, "<g id=\"{id}\">");
            }
        }
        Ok(())
    }

    fn path(&mut self, path: &Path, paint: &str, title: Option<&str>) {
        let _ = write!(self.out, "<path d=\"{}\"{paint}", d(path));
        match title {
            Some(t) => {
                let _ = writeln!(self.out, "><title>{}</title></path>", escape(t));
            }
            None => self.out.push_str("/>\n"),
        }
    }

    fn text(&mut self, run: &TextRun) {
        let Some(path) = run.outlines.clone().and_then(|p| p.transform(run.transform)) else { return };
        self.path(&path, &fill(run.color), Some(&plain_text(&run.markup)));
    }

    fn image(&mut self, png: &[u8], rect: Rect) {
        let data = base64::engine::general_purpose::STANDARD.encode(png);
        let _ = writeln!(
            self.out,
            "<image x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" preserveAspectRatio=\"none\" \
             xlink:href=\"data:image/png;base64,{data}\"/>",
            num(rect.left),
            num(rect.top),
            num(rect.width()),
            num(rect.height())
        );
    }
}

/// ` fill="#rrggbb"` and its opacity when not 1.
fn fill(c: Color) -> String {
    format!(" fill=\"{}\"{}", hex(c), opacity("fill-opacity", c))
}

/// The stroke's attributes: butt caps (SVG's default), round joins, dashes.
fn stroke(s: &Stroke) -> String {
    let mut a = format!(
        " fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" stroke-linejoin=\"round\"{}",
        hex(s.color),
        num(s.width),
        opacity("stroke-opacity", s.color)
    );
    if let Some([on, off]) = s.dash_lengths() {
        let _ = write!(a, " stroke-dasharray=\"{} {}\"", num(on), num(off));
    }
    a
}

fn hex(c: Color) -> String {
    let u = c.to_color_u8();
    format!("#{:02x}{:02x}{:02x}", u.red(), u.green(), u.blue())
}

fn opacity(name: &str, c: Color) -> String {
    if c.alpha() >= 1.0 { String::new() } else { format!(" {name}=\"{}\"", num(c.alpha())) }
}

/// Path data: absolute commands, numbers to 1/1000.
fn d(path: &Path) -> String {
    let mut s = String::new();
    let p = |s: &mut String, c: &str, pts: &[tiny_skia::Point]| {
        s.push_str(c);
        for (i, q) in pts.iter().enumerate() {
            if i > 0 {
                s.push(' ');
            }
            let _ = write!(s, "{} {}", num(q.x), num(q.y));
        }
    };
    for seg in path.segments() {
        match seg {
            PathSegment::MoveTo(a) => p(&mut s, "M", &[a]),
            PathSegment::LineTo(a) => p(&mut s, "L", &[a]),
            PathSegment::QuadTo(a, b) => p(&mut s, "Q", &[a, b]),
            PathSegment::CubicTo(a, b, c) => p(&mut s, "C", &[a, b, c]),
            PathSegment::Close => s.push('Z'),
        }
    }
    s
}

/// A number to 1/1000, without trailing zeros or a negative zero.
fn num(v: f32) -> String {
    let r = (f64::from(v) * 1000.0).round() / 1000.0;
    if r == 0.0 { "0".to_owned() } else { format!("{r}") }
}

/// Text and attribute values with `&`, `<`, `>` and `"` escaped.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c if c.is_control() && c != '\n' && c != '\t' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::{Anchor, ArrowStyle, TextStyle};
    use tiny_skia::Point;

    #[test]
    fn numbers_escapes_and_colours() {
        assert_eq!(num(1.23456), "1.235");
        assert_eq!(num(-0.0001), "0");
        assert_eq!(num(12.0), "12");
        assert_eq!(escape("a & <b> \"c\""), "a &amp; &lt;b&gt; &quot;c&quot;");
        assert_eq!(fill(Color::from_rgba8(255, 0, 16, 128)), " fill=\"#ff0010\" fill-opacity=\"0.502\"");
        let dashed = Stroke::new(1.5, Color::BLACK).dashed(4.0, 2.0);
        assert!(stroke(&dashed).ends_with(" stroke-dasharray=\"4 2\""));
        assert!(!stroke(&Stroke::new(1.5, Color::BLACK).dashed(0.0, 0.0)).contains("dasharray"));
    }

    #[test]
    fn a_drawing_becomes_paths_groups_and_clips() {
        let mut c = Canvas::new(100.0, 50.0, 2.0, Color::WHITE).unwrap();
        c.group("legend", |c| {
            c.arrow(Point::from_xy(5.0, 5.0), Point::from_xy(40.0, 5.0), &ArrowStyle::new(2.0, Color::BLACK));
        });
        c.group("legend", |c| {
            c.with_clip_rect(Rect::from_xywh(0.0, 0.0, 50.0, 50.0), |c| {
                c.text(Point::from_xy(10.0, 30.0), "$α$ & β", &TextStyle::new(12.0), Anchor::BASELINE_LEFT);
            });
        });
        let svg = to_svg(&c, Some("Figure 1. <test>")).unwrap();
        assert!(svg.contains("<title>Figure 1. &lt;test&gt;</title>"), "{svg}");
        assert!(svg.contains("<g id=\"legend\">") && svg.contains("<g id=\"legend-2\">"), "{svg}");
        assert!(svg.contains("<clipPath id=\"clip1\">") && svg.contains("clip-path=\"url(#clip1)\""));
        assert!(svg.contains("<title>α &amp; β</title>"), "{svg}");
        assert_eq!(svg.matches("<g").count(), svg.matches("</g>").count());
        assert!(!svg.contains("<text"), "text is outlines");
    }
}
