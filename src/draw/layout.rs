//! Panels: splitting a canvas into a grid of titled panels with an optional caption
//! strip, operators ("+", "=") between panels, and greedy word wrap for captions.
//!
//! All sizes are logical, so a figure's layout is the same at every `scale`; only the
//! resolution changes. To place rendered images pixel-exactly, choose the panel size
//! first and get the canvas size from [`Grid::canvas_size`] (with whole-unit sizes and
//! an integer scale every panel starts on a device pixel).

use tiny_skia::Point;

use super::canvas::Canvas;
use super::geom::Rect;
use super::text::{Anchor, HAlign, TextStyle, measure};

/// Line height of wrapped text, in multiples of the font size.
pub const LINE_HEIGHT: f32 = 1.3;

/// Rows and columns beyond this are ignored.
const MAX_CELLS: usize = 256;

/// A grid of equal panels: rows × columns, outer margin, gaps, a title strip at the top
/// of every panel and an optional caption strip at the bottom of the canvas.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Number of rows (1 to 256 are used).
    pub rows: usize,
    /// Number of columns (1 to 256 are used).
    pub cols: usize,
    /// Empty border around everything.
    pub margin: f32,
    /// Horizontal gap between panels (room for "+" and "=").
    pub gap_x: f32,
    /// Vertical gap between rows.
    pub gap_y: f32,
    /// Height of each panel's title strip (0 for none).
    pub title_height: f32,
    /// Height of the caption strip below the panels (0 for none).
    pub caption_height: f32,
}

/// One cell of a [`Grid`]: its title strip and its content rectangle below it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Panel {
    /// Row index from the top.
    pub row: usize,
    /// Column index from the left.
    pub col: usize,
    /// The title strip (zero height when the grid has no titles).
    pub title: Rect,
    /// The content rectangle.
    pub content: Rect,
}

/// The result of [`Grid::split`]: panels in row-major order and the caption strip.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Panels, row by row.
    pub panels: Vec<Panel>,
    /// The caption strip, when the grid has one.
    pub caption: Option<Rect>,
}

impl Grid {
    /// A grid with a 12-unit margin, 16-unit gaps, no titles and no caption.
    #[must_use]
    pub fn new(rows: usize, cols: usize) -> Grid {
        Grid { rows, cols, margin: 12.0, gap_x: 16.0, gap_y: 16.0, title_height: 0.0, caption_height: 0.0 }
    }

    fn dims(&self) -> (usize, usize) {
        (self.rows.clamp(1, MAX_CELLS), self.cols.clamp(1, MAX_CELLS))
    }

    /// The gap between the panels and the caption strip.
    fn caption_gap(&self) -> f32 {
        if self.caption_height > 0.0 { self.gap_y.min(8.0) } else { 0.0 }
    }

    /// Splits a `width × height` canvas. Panels shrink to nothing (never negative)
    /// when the canvas is too small.
    #[must_use]
    pub fn split(&self, width: f32, height: f32) -> Layout {
        let (rows, cols) = self.dims();
        let m = self.margin.max(0.0);
        let caption = self.caption_height.max(0.0);
        let avail_w = width - 2.0 * m - self.gap_x * (cols - 1) as f32;
        let avail_h = height - 2.0 * m - self.gap_y * (rows - 1) as f32 - caption - self.caption_gap();
        let cell_w = (avail_w / cols as f32).max(0.0);
        let cell_h = (avail_h / rows as f32).max(0.0);
        let title_h = self.title_height.max(0.0).min(cell_h);
        let mut panels = Vec::with_capacity(rows * cols);
        for row in 0..rows {
            for col in 0..cols {
                let x = m + col as f32 * (cell_w + self.gap_x);
                let y = m + row as f32 * (cell_h + self.gap_y);
                panels.push(Panel {
                    row,
                    col,
                    title: Rect::from_xywh(x, y, cell_w, title_h),
                    content: Rect::from_xywh(x, y + title_h, cell_w, cell_h - title_h),
                });
            }
        }
        let caption = (caption > 0.0)
            .then(|| Rect::from_xywh(m, height - m - caption, (width - 2.0 * m).max(0.0), caption));
        Layout { panels, caption }
    }

    /// The canvas size at which every panel's content is `panel_width × panel_height`.
    #[must_use]
    pub fn canvas_size(&self, panel_width: f32, panel_height: f32) -> (f32, f32) {
        let (rows, cols) = self.dims();
        let m = self.margin.max(0.0);
        let w = 2.0 * m + cols as f32 * panel_width + (cols - 1) as f32 * self.gap_x;
        let h = 2.0 * m
            + rows as f32 * (panel_height + self.title_height.max(0.0))
            + (rows - 1) as f32 * self.gap_y
            + self.caption_height.max(0.0)
            + self.caption_gap();
        (w, h)
    }
}

impl Layout {
    /// The panel at `(row, col)`, if the grid has it.
    #[must_use]
    pub fn panel(&self, row: usize, col: usize) -> Option<&Panel> {
        self.panels.iter().find(|p| p.row == row && p.col == col)
    }

    /// The centres of the gaps between neighbouring panels of a row, at the height of
    /// the content rectangles' centre: where "+" and "=" go.
    #[must_use]
    pub fn gap_centers(&self, row: usize) -> Vec<Point> {
        let cells: Vec<&Panel> = self.panels.iter().filter(|p| p.row == row).collect();
        cells
            .windows(2)
            .map(|w| Point::from_xy((w[0].content.right + w[1].content.left) / 2.0, w[0].content.center().y))
            .collect()
    }
}

/// Splits markup into lines no wider than `width` when set in `style`, greedily, at
/// spaces outside `$…$` math; `\n` forces a break. A word wider than `width` gets a
/// line of its own (it is never broken).
#[must_use]
pub fn wrap(markup: &str, style: &TextStyle, width: f32) -> Vec<String> {
    let mut lines = Vec::new();
    for paragraph in markup.split('\n') {
        let mut line = String::new();
        for word in words(paragraph) {
            if line.is_empty() {
                line = word;
                continue;
            }
            let candidate = format!("{line} {word}");
            if measure(&candidate, style).width <= width {
                line = candidate;
            } else {
                lines.push(std::mem::replace(&mut line, word));
            }
        }
        lines.push(line);
    }
    lines
}

/// The words of a paragraph: split at spaces that are not inside `$…$`.
fn words(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut word = String::new();
    let (mut math, mut escaped) = (false, false);
    for c in text.chars() {
        if c == ' ' && !math {
            if !word.is_empty() {
                out.push(std::mem::take(&mut word));
            }
            continue;
        }
        if c == '$' && !escaped {
            math = !math;
        }
        escaped = c == '\\' && !escaped;
        word.push(c);
    }
    if !word.is_empty() {
        out.push(word);
    }
    out
}

/// The height [`Canvas::caption`] needs for `markup` wrapped to `width`.
#[must_use]
pub fn caption_height(markup: &str, style: &TextStyle, width: f32) -> f32 {
    wrap(markup, style, width).len() as f32 * LINE_HEIGHT * style.size
}

impl Canvas {
    /// Draws operators (`"+"`, `"="`, markup) centred in the gaps of a row of panels:
    /// `ops[i]` goes between panel `i` and `i + 1`. Returns their boxes.
    pub fn operators(&mut self, layout: &Layout, row: usize, ops: &[&str], style: &TextStyle) -> Vec<Rect> {
        layout
            .gap_centers(row)
            .into_iter()
            .zip(ops)
            .map(|(p, op)| self.text(p, op, style, Anchor::CENTER))
            .collect()
    }

    /// Draws markup wrapped to `rect`'s width, line after line from its top, aligned
    /// left, centred or right. Lines that do not fit the rectangle's height are still
    /// drawn (and show up in [`Canvas::out_of_bounds`] if they leave the canvas).
    /// Returns the union of the line boxes.
    pub fn caption(&mut self, rect: Rect, markup: &str, style: &TextStyle, align: HAlign) -> Rect {
        let lead = LINE_HEIGHT * style.size;
        let mut bounds: Option<Rect> = None;
        let x = match align {
            HAlign::Left => rect.left,
            HAlign::Center => rect.center().x,
            HAlign::Right => rect.right,
        };
        for (i, line) in wrap(markup, style, rect.width()).iter().enumerate() {
            // Baseline so that a line's capitals sit centred in its line box.
            let baseline = rect.top + lead * i as f32 + (lead + 0.72 * style.size) / 2.0;
            let b = self.text(
                Point::from_xy(x, baseline),
                line,
                style,
                Anchor::new(align, super::text::VAlign::Baseline),
            );
            bounds = Some(bounds.map_or(b, |a| a.union(&b)));
        }
        bounds.unwrap_or(Rect::from_xywh(rect.left, rect.top, 0.0, 0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tiny_skia::Color;

    #[test]
    fn panels_fit_and_do_not_overlap() {
        for (rows, cols) in [(1, 4), (2, 3), (3, 1)] {
            let g = Grid { title_height: 20.0, caption_height: 30.0, ..Grid::new(rows, cols) };
            let canvas = Rect::from_xywh(0.0, 0.0, 800.0, 500.0);
            let l = g.split(800.0, 500.0);
            assert_eq!(l.panels.len(), rows * cols);
            let cap = l.caption.unwrap();
            let mut all: Vec<Rect> = l.panels.iter().flat_map(|p| [p.title, p.content]).collect();
            all.push(cap);
            for (i, a) in all.iter().enumerate() {
                assert!(canvas.inset(g.margin).contains_rect(a, 1e-3), "{a:?}");
                for b in &all[i + 1..] {
                    assert!(!a.intersects(b), "{a:?} overlaps {b:?}");
                }
            }
            // All contents have one size.
            let c0 = l.panels[0].content;
            assert!(l.panels.iter().all(|p| (p.content.width() - c0.width()).abs() < 1e-3
                && (p.content.height() - c0.height()).abs() < 1e-3));
        }
    }

    #[test]
    fn canvas_size_inverts_split() {
        let g = Grid { title_height: 24.0, caption_height: 40.0, ..Grid::new(1, 4) };
        let (w, h) = g.canvas_size(200.0, 150.0);
        let l = g.split(w, h);
        for p in &l.panels {
            assert!(
                (p.content.width() - 200.0).abs() < 1e-3 && (p.content.height() - 150.0).abs() < 1e-3,
                "{p:?}"
            );
        }
        assert!((l.panels[1].content.left - (12.0 + 200.0 + 16.0)).abs() < 1e-3);
    }

    #[test]
    fn gap_centres_and_operators() {
        let g = Grid { gap_x: 40.0, ..Grid::new(1, 4) };
        let l = g.split(800.0, 200.0);
        let gaps = l.gap_centers(0);
        assert_eq!(gaps.len(), 3);
        for (p, w) in gaps.iter().zip(l.panels.windows(2)) {
            assert!((p.x - (w[0].content.right + w[1].content.left) / 2.0).abs() < 1e-3);
        }
        let mut c = Canvas::new(800.0, 200.0, 1.0, Color::WHITE).unwrap();
        let boxes = c.operators(&l, 0, &["+", "+", "="], &TextStyle::new(28.0));
        assert_eq!(boxes.len(), 3);
        for (b, w) in boxes.iter().zip(l.panels.windows(2)) {
            assert!(b.left >= w[0].content.right && b.right <= w[1].content.left, "{b:?}");
        }
        assert!(
            g.split(10.0, 10.0).panels.iter().all(|p| p.content.width() >= 0.0 && p.content.height() >= 0.0)
        );
    }

    #[test]
    fn wrap_is_greedy_and_keeps_math_whole() {
        let s = TextStyle::new(12.0);
        let text = "The specular term $k_s max(0, R·V)^α$ depends on the exponent and on the angle";
        let width = 150.0;
        let lines = wrap(text, &s, width);
        assert!(lines.len() > 2, "{lines:?}");
        assert_eq!(lines.join(" "), text);
        assert!(lines.iter().any(|l| l.contains("$k_s max(0, R·V)^α$")), "{lines:?}");
        for (i, l) in lines.iter().enumerate() {
            let w = measure(l, &s).width;
            assert!(w <= width || !l.contains(' ') || l.starts_with("$k_s"), "{l:?} is {w} wide");
            // Greedy: the next word would not have fitted.
            if let Some(next) = lines.get(i + 1) {
                let first = &words(next)[0];
                assert!(measure(&format!("{l} {first}"), &s).width > width, "{l:?} + {first:?}");
            }
        }
        assert_eq!(wrap("a\nb", &s, 500.0), ["a", "b"]);
        assert_eq!(wrap("", &s, 100.0), [""]);
        assert_eq!(wrap("  x  ", &s, 0.0), ["x"]);
    }

    #[test]
    fn caption_lines_do_not_overlap() {
        let s = TextStyle::new(13.0);
        let mut c = Canvas::new(300.0, 200.0, 1.0, Color::WHITE).unwrap();
        let text = "Phong shading interpolates normals across each polygon and renormalises them per pixel; Gouraud interpolates intensities: $I = k_a I_a + k_d (N·L)$.";
        let h = caption_height(text, &s, 280.0);
        let r = c.caption(Rect::from_xywh(10.0, 10.0, 280.0, h), text, &s, HAlign::Left);
        assert!(c.overlapping_text().is_empty());
        assert!(r.bottom <= 10.0 + h + 1e-3 && r.right <= 290.0 + 1e-3, "{r:?} vs height {h}");
    }
}
