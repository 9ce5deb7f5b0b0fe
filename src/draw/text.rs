//! Text: label markup laid out into positioned glyphs, measured, and filled as paths.
//!
//! [`measure`] and [`Canvas::text`] share one layout pass, so a measured box is exactly
//! the box that gets drawn and recorded. A layout box spans the advance width
//! horizontally and, vertically, the capital height above and the font's descender
//! below the baseline, widened to the ink of every glyph (accents, sub- and
//! superscripts). Using the nominal heights rather than pure ink keeps labels of one
//! row on one baseline whatever letters they contain; [`VAlign::Middle`] centres on the
//! capitals, which is where the eye puts a label's centre.
//!
//! Sub- and superscripts are set at 0.7 of their parent size (never below half the
//! style size), superscripts 0.42 em up (more over a base that is itself taller than a
//! capital), subscripts 0.25 em down; a superscript after an italic letter is moved right
//! by the letter's overhang (TeX's italic correction).

use tiny_skia::{Color, PathBuilder, Point, Transform};

use super::canvas::Canvas;
use super::display::{Item, PlacedGlyph, TextRun};
use super::font::{Face, GlyphRef, font, glyph};
use super::geom::Rect;
use super::markup::{Node, Role, parse};

/// Stroke weight of the text faces.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Weight {
    /// DejaVu Sans / Serif.
    #[default]
    Regular,
    /// DejaVu Sans Bold / Serif Bold.
    Bold,
}

/// How a label is set: size of the em square in logical units, colour, weight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextStyle {
    /// Font size (em height) in logical units; must be finite and positive to draw.
    pub size: f32,
    /// Fill colour (straight alpha).
    pub color: Color,
    /// Regular or bold.
    pub weight: Weight,
}

impl TextStyle {
    /// Black regular text of the given size.
    #[must_use]
    pub fn new(size: f32) -> TextStyle {
        TextStyle { size, color: Color::BLACK, weight: Weight::Regular }
    }

    /// The same style in bold.
    #[must_use]
    pub fn bold(self) -> TextStyle {
        TextStyle { weight: Weight::Bold, ..self }
    }

    /// The same style in another colour.
    #[must_use]
    pub fn with_color(self, color: Color) -> TextStyle {
        TextStyle { color, ..self }
    }

    /// The same style at another size.
    #[must_use]
    pub fn with_size(self, size: f32) -> TextStyle {
        TextStyle { size, ..self }
    }
}

impl Default for TextStyle {
    fn default() -> Self {
        TextStyle::new(12.0)
    }
}

/// The extent of a laid-out label, in logical units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TextMetrics {
    /// Advance width (widened to the ink at the right end).
    pub width: f32,
    /// Extent above the baseline (positive).
    pub ascent: f32,
    /// Extent below the baseline (positive).
    pub descent: f32,
    /// Height of the optical centre above the baseline: half the capital height of the
    /// style, whatever the label contains (see [`VAlign::Middle`]).
    pub middle: f32,
}

impl TextMetrics {
    /// `ascent + descent`.
    #[must_use]
    pub fn height(&self) -> f32 {
        self.ascent + self.descent
    }
}

/// Horizontal alignment of a label relative to its anchor point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HAlign {
    /// The point is at the left edge.
    Left,
    /// The point is at the horizontal centre.
    Center,
    /// The point is at the right edge.
    Right,
}

/// Vertical alignment of a label relative to its anchor point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VAlign {
    /// The point is on the baseline.
    Baseline,
    /// The point is at the top of the layout box.
    Top,
    /// The point is half a capital height above the baseline: the optical centre of a
    /// label. It depends only on the style, so centred titles of one style share a
    /// baseline and a tick label `10⁻⁶` centres its digits, not its exponent, on the tick.
    Middle,
    /// The point is at the bottom of the layout box.
    Bottom,
}

/// Which point of a label's box is placed at the given position.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Anchor {
    /// Horizontal alignment.
    pub h: HAlign,
    /// Vertical alignment.
    pub v: VAlign,
}

impl Anchor {
    /// Left end of the baseline.
    pub const BASELINE_LEFT: Anchor = Anchor::new(HAlign::Left, VAlign::Baseline);
    /// Middle of the baseline.
    pub const BASELINE_CENTER: Anchor = Anchor::new(HAlign::Center, VAlign::Baseline);
    /// Top-left corner.
    pub const TOP_LEFT: Anchor = Anchor::new(HAlign::Left, VAlign::Top);
    /// Middle of the top edge.
    pub const TOP_CENTER: Anchor = Anchor::new(HAlign::Center, VAlign::Top);
    /// Top-right corner.
    pub const TOP_RIGHT: Anchor = Anchor::new(HAlign::Right, VAlign::Top);
    /// Left edge, vertical [`VAlign::Middle`].
    pub const MIDDLE_LEFT: Anchor = Anchor::new(HAlign::Left, VAlign::Middle);
    /// Horizontal centre, vertical [`VAlign::Middle`].
    pub const CENTER: Anchor = Anchor::new(HAlign::Center, VAlign::Middle);
    /// Right edge, vertical [`VAlign::Middle`].
    pub const MIDDLE_RIGHT: Anchor = Anchor::new(HAlign::Right, VAlign::Middle);
    /// Bottom-left corner.
    pub const BOTTOM_LEFT: Anchor = Anchor::new(HAlign::Left, VAlign::Bottom);
    /// Middle of the bottom edge.
    pub const BOTTOM_CENTER: Anchor = Anchor::new(HAlign::Center, VAlign::Bottom);
    /// Bottom-right corner.
    pub const BOTTOM_RIGHT: Anchor = Anchor::new(HAlign::Right, VAlign::Bottom);

    /// An anchor from its two alignments.
    #[must_use]
    pub const fn new(h: HAlign, v: VAlign) -> Anchor {
        Anchor { h, v }
    }

    /// Where the baseline origin goes relative to the anchor point.
    fn origin_offset(self, m: &TextMetrics) -> (f32, f32) {
        let dx = match self.h {
            HAlign::Left => 0.0,
            HAlign::Center => -m.width / 2.0,
            HAlign::Right => -m.width,
        };
        let dy = match self.v {
            VAlign::Baseline => 0.0,
            VAlign::Top => m.ascent,
            VAlign::Middle => m.middle,
            VAlign::Bottom => -m.descent,
        };
        (dx, dy)
    }
}

/// The box a label of metrics `m` occupies when `anchor`'s point is at `pos`.
pub(crate) fn anchored_box(pos: Point, m: &TextMetrics, anchor: Anchor) -> Rect {
    let (dx, dy) = anchor.origin_offset(m);
    let (x, y) = (pos.x + dx, pos.y + dy);
    Rect::from_ltrb(x, y - m.ascent, x + m.width, y + m.descent)
}

/// The `Anchor::CENTER` point for a label of metrics `m` whose box lies just outside
/// distance `d` from `c` in unit direction `u` (its nearest side touches that distance).
pub(crate) fn place_outside(c: Point, u: Point, d: f32, m: &TextMetrics) -> Point {
    // Distance from the box centre to its edge along u (the box's support function).
    let reach = u.x.abs() * m.width / 2.0 + u.y.abs() * m.height() / 2.0;
    let box_center = Point::from_xy(c.x + u.x * (d + reach), c.y + u.y * (d + reach));
    // The CENTER anchor sits `middle` above the baseline, not at the box centre.
    let baseline_below_center = (m.ascent - m.descent) / 2.0;
    Point::from_xy(box_center.x, box_center.y + baseline_below_center - m.middle)
}

/// Measures label markup set in `style` (see the module docs for what the box spans).
///
/// A style whose size is not finite and positive measures as zero.
#[must_use]
pub fn measure(markup: &str, style: &TextStyle) -> TextMetrics {
    layout(markup, style).metrics
}

/// A glyph placed relative to the label's baseline origin (logical units, y down).
struct Placed {
    glyph: GlyphRef,
    /// The character the glyph stands for.
    ch: char,
    x: f32,
    y: f32,
    size: f32,
}

struct Layout {
    glyphs: Vec<Placed>,
    metrics: TextMetrics,
}

/// Ink box `[left, top, right, bottom]` of placed glyphs, y down.
fn ink(glyphs: &[Placed]) -> Option<[f32; 4]> {
    let mut acc: Option<[f32; 4]> = None;
    for p in glyphs {
        let Some([x0, y0, x1, y1]) = font(p.glyph.face).ink(p.glyph.id) else { continue };
        let b = [p.x + x0 * p.size, p.y - y1 * p.size, p.x + x1 * p.size, p.y - y0 * p.size];
        acc = Some(match acc {
            None => b,
            Some(a) => [a[0].min(b[0]), a[1].min(b[1]), a[2].max(b[2]), a[3].max(b[3])],
        });
    }
    acc
}

fn layout(markup: &str, style: &TextStyle) -> Layout {
    let size = style.size;
    if !(size.is_finite() && size > 0.0) {
        return Layout { glyphs: Vec::new(), metrics: TextMetrics::default() };
    }
    let mut ctx = Ctx { glyphs: Vec::new(), weight: style.weight, min_size: size * 0.5 };
    let end = ctx.nodes(&parse(markup), 0.0, 0.0, size);
    let root = font(face_for(Role::Text, style.weight));
    let cap = root.cap_height * size;
    let mut m = TextMetrics { width: end, ascent: cap, descent: root.descent * size, middle: cap / 2.0 };
    if let Some([_, top, right, bottom]) = ink(&ctx.glyphs) {
        m.width = m.width.max(right);
        m.ascent = m.ascent.max(-top);
        m.descent = m.descent.max(bottom);
    }
    Layout { glyphs: ctx.glyphs, metrics: m }
}

fn face_for(role: Role, weight: Weight) -> Face {
    match (role, weight) {
        (Role::Text, Weight::Regular) => Face::SansRegular,
        (Role::Text, Weight::Bold) => Face::SansBold,
        (Role::MathItalic, Weight::Regular) => Face::SerifItalic,
        (Role::MathItalic, Weight::Bold) => Face::SerifBoldItalic,
        (Role::MathUpright, Weight::Regular) => Face::SerifRegular,
        (Role::MathUpright, Weight::Bold) => Face::SerifBold,
    }
}

struct Ctx {
    glyphs: Vec<Placed>,
    weight: Weight,
    min_size: f32,
}

impl Ctx {
    /// Lays out nodes with the origin at `(x, y)`; returns the x after them.
    fn nodes(&mut self, nodes: &[Node], mut x: f32, y: f32, size: f32) -> f32 {
        for n in nodes {
            x = match n {
                Node::Run { text, role } => self.run(text, face_for(*role, self.weight), x, y, size),
                Node::Scripts { base, sub, sup } => self.scripts(base, sub, sup, x, y, size),
            };
        }
        x
    }

    fn run(&mut self, text: &str, face: Face, mut x: f32, y: f32, size: f32) -> f32 {
        let mut prev: Option<GlyphRef> = None;
        for c in text.chars() {
            let c = if c.is_control() { ' ' } else { c };
            let g = glyph(face, c);
            let f = font(g.face);
            if let Some(p) = prev.filter(|p| p.face == g.face) {
                x += f.kern(p.id, g.id) * size;
            }
            self.glyphs.push(Placed { glyph: g, ch: c, x, y, size });
            x += f.advance(g.id) * size;
            prev = Some(g);
        }
        x
    }

    fn scripts(&mut self, base: &[Node], sub: &[Node], sup: &[Node], x: f32, y: f32, size: f32) -> f32 {
        let first = self.glyphs.len();
        let after_base = self.nodes(base, x, y, size);
        let base_glyphs = &self.glyphs[first..];
        let base_ink = ink(base_glyphs);
        // Italic correction: how far the last slanted glyph's ink overhangs its advance.
        let overhang = match (base_glyphs.last(), base_ink) {
            (Some(last), Some(b)) if last.glyph.face.is_slanted() => {
                (b[2] - after_base).clamp(0.0, 0.2 * size)
            }
            _ => 0.0,
        };
        let small = (size * 0.7).max(self.min_size);
        let mut end = after_base;
        if !sup.is_empty() {
            // Over a base taller than a capital, rise with it.
            let top = base_ink.map_or(0.0, |b| y - b[1]);
            let rise = (0.42 * size).max(top - 0.75 * size + 0.42 * size);
            end = end.max(self.nodes(sup, after_base + overhang, y - rise, small));
        }
        if !sub.is_empty() {
            let drop = if sup.is_empty() { 0.25 } else { 0.28 } * size;
            end = end.max(self.nodes(sub, after_base, y + drop, small));
        }
        if sub.is_empty() && sup.is_empty() { end } else { end + 0.05 * small }
    }
}

impl Canvas {
    /// Draws label markup with `anchor`'s point of its box at `pos`; returns the box.
    ///
    /// Nothing is drawn (and an empty box at `pos` is returned) when `pos` or the style
    /// size is not finite. The label is recorded as an [`Item::Text`] unless it is empty.
    pub fn text(&mut self, pos: Point, markup: &str, style: &TextStyle, anchor: Anchor) -> Rect {
        self.text_rotated(pos, markup, style, anchor, 0.0)
    }

    /// Like [`Canvas::text`], with the label turned by `angle` radians about `pos`.
    ///
    /// The angle is in the math sense used throughout this module: positive turns
    /// counter-clockwise on screen. A y-axis title reading bottom to top is
    /// `angle = π/2` (what CSS calls `rotate(-90deg)`). `anchor` refers to the unturned
    /// box; the returned and recorded box is the turned box's axis-aligned bounds.
    pub fn text_rotated(
        &mut self,
        pos: Point,
        markup: &str,
        style: &TextStyle,
        anchor: Anchor,
        angle: f32,
    ) -> Rect {
        let empty = Rect::from_xywh(pos.x, pos.y, 0.0, 0.0);
        if !pos.is_finite() || !angle.is_finite() {
            return empty;
        }
        let lay = layout(markup, style);
        let m = lay.metrics;
        if lay.glyphs.is_empty() || m.width <= 0.0 {
            return empty;
        }
        let (dx, dy) = anchor.origin_offset(&m);
        let mut pb = PathBuilder::new();
        let mut glyphs = Vec::with_capacity(lay.glyphs.len());
        for p in &lay.glyphs {
            let (x, y) = (dx + p.x, dy + p.y);
            font(p.glyph.face).outline(p.glyph.id, x, y, p.size, &mut pb);
            glyphs.push(PlacedGlyph { face: p.glyph.face, id: p.glyph.id.0, x, y, size: p.size, ch: p.ch });
        }
        let ts = Transform::from_translate(pos.x, pos.y).pre_rotate(-angle.to_degrees());
        let b = anchored_box(Point::zero(), &m, anchor);
        let corners = [(b.left, b.top), (b.right, b.top), (b.left, b.bottom), (b.right, b.bottom)];
        let bounds = Rect::from_points(corners.map(|(x, y)| {
            let mut p = Point::from_xy(x, y);
            ts.map_point(&mut p);
            p
        }))
        .unwrap_or(empty);
        let outlines = pb.finish();
        let run = TextRun {
            markup: markup.to_string(),
            bounds,
            outlines,
            transform: ts,
            color: style.color,
            glyphs,
        };
        self.push(Item::Text(run));
        bounds
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: TextStyle = TextStyle { size: 20.0, color: Color::BLACK, weight: Weight::Regular };

    #[test]
    fn width_grows_with_text() {
        let mut last = 0.0;
        for s in ["a", "ab", "abc", "abc d", "abc de"] {
            let w = measure(s, &S).width;
            assert!(w > last, "{s}: {w} <= {last}");
            last = w;
        }
        assert_eq!(measure("", &S).width, 0.0);
        assert!(measure("Blinn", &S.bold()).width > measure("Blinn", &S).width);
    }

    #[test]
    fn kerning_narrows_av() {
        let (av, a, v) = (measure("AV", &S).width, measure("A", &S).width, measure("V", &S).width);
        assert!(av < a + v - 0.5, "AV {av} vs A+V {}", a + v);
    }

    #[test]
    fn scripts_extend_the_box() {
        let plain = measure("$x$", &S);
        let sup = measure("$x^2$", &S);
        let sub = measure("$x_2$", &S);
        let both = measure("$x_1^2$", &S);
        assert!(sup.ascent > plain.ascent + 1.0, "{sup:?} vs {plain:?}");
        assert!(sub.descent > plain.descent, "{sub:?} vs {plain:?}");
        assert!(sup.width > plain.width && sub.width > plain.width);
        // Stacked scripts share one x: no wider than the wider single script.
        assert!(both.width <= sup.width.max(sub.width) + 0.01, "{both:?}");
        assert!(both.ascent >= sup.ascent - 0.01 && both.descent >= sub.descent - 0.01);
        // Nested scripts are smaller still, but present.
        assert!(measure("$e^{x_1}$", &S).width > measure("$e^{x}$", &S).width);
    }

    #[test]
    fn scaling_the_size_scales_the_metrics() {
        let a = measure("$cos^α θ$ Фонг", &S);
        let b = measure("$cos^α θ$ Фонг", &S.with_size(40.0));
        assert!((b.width - 2.0 * a.width).abs() < 1e-3, "{a:?} {b:?}");
        assert!((b.ascent - 2.0 * a.ascent).abs() < 1e-3);
    }

    #[test]
    fn anchors_place_the_box() {
        let mut c = Canvas::new(200.0, 100.0, 1.0, Color::WHITE).unwrap();
        let m = measure("Hello", &S);
        let r = c.text(Point::from_xy(100.0, 50.0), "Hello", &S, Anchor::CENTER);
        assert!((r.center().x - 100.0).abs() < 1e-3 && (r.top + m.ascent - m.middle - 50.0).abs() < 1e-3);
        // Centred labels with and without descenders share a baseline.
        let (a, p) = (measure("ambient", &S), measure("specular", &S));
        assert_eq!(a.ascent, p.ascent);
        assert!((r.width() - m.width).abs() < 1e-3 && (r.height() - m.height()).abs() < 1e-3);
        let r = c.text(Point::from_xy(10.0, 10.0), "Hello", &S, Anchor::TOP_LEFT);
        assert!((r.left - 10.0).abs() < 1e-3 && (r.top - 10.0).abs() < 1e-3);
        let r = c.text(Point::from_xy(190.0, 90.0), "Hello", &S, Anchor::BOTTOM_RIGHT);
        assert!((r.right - 190.0).abs() < 1e-3 && (r.bottom - 90.0).abs() < 1e-3);
        assert_eq!(c.text_boxes().len(), 3);
    }

    #[test]
    fn rotated_box_is_turned() {
        let mut c = Canvas::new(100.0, 200.0, 1.0, Color::WHITE).unwrap();
        let m = measure("Intensity", &S);
        let r = c.text_rotated(
            Point::from_xy(50.0, 100.0),
            "Intensity",
            &S,
            Anchor::CENTER,
            std::f32::consts::FRAC_PI_2,
        );
        assert!((r.height() - m.width).abs() < 1e-2 && (r.width() - m.height()).abs() < 1e-2, "{r:?}");
        // Ink lands inside the box.
        let px = c.to_pixmap().unwrap();
        let dark = (0..px.height())
            .flat_map(|y| (0..px.width()).map(move |x| (x, y)))
            .filter(|&(x, y)| px.pixel(x, y).unwrap().red() < 128)
            .collect::<Vec<_>>();
        assert!(!dark.is_empty());
        for (x, y) in dark {
            assert!(
                r.outset(1.0).contains(Point::from_xy(x as f32 + 0.5, y as f32 + 0.5)),
                "{x},{y} outside {r:?}"
            );
        }
    }

    #[test]
    fn any_string_is_safe() {
        let mut c = Canvas::new(50.0, 50.0, 1.0, Color::WHITE).unwrap();
        for s in ["", "$", "$$", "\u{E000}\u{0}\n\t", "$x_$", "$^{", "}}}{{{", "\\$$\\"] {
            c.text(Point::from_xy(5.0, 25.0), s, &S, Anchor::BASELINE_LEFT);
        }
        c.text(Point::from_xy(f32::NAN, 5.0), "x", &S, Anchor::CENTER);
        c.text(Point::from_xy(5.0, 5.0), "x", &S.with_size(f32::INFINITY), Anchor::CENTER);
        c.text(Point::from_xy(5.0, 5.0), "x", &S.with_size(-1.0), Anchor::CENTER);
    }

    #[test]
    fn all_three_scripts_have_glyphs() {
        for c in "Фонг αβθ Blinn".chars().filter(|c| !c.is_whitespace()) {
            assert!(super::super::font::has_glyph(c), "no glyph for {c}");
        }
        // And they are drawn with ink.
        let mut c = Canvas::new(200.0, 40.0, 1.0, Color::WHITE).unwrap();
        c.text(Point::from_xy(5.0, 30.0), "Фонг αβθ Blinn", &S, Anchor::BASELINE_LEFT);
        let dark = c.to_pixmap().unwrap().pixels().iter().filter(|p| p.red() < 100).count();
        assert!(dark > 200, "{dark} dark pixels");
    }
}
