//! A legend strip that several panels share: per entry an optional line sample and a label,
//! on one line when they fit, else wrapped into centred rows.

use tiny_skia::Point;

use super::canvas::Canvas;
use super::geom::Rect;
use super::style::Stroke;
use super::text::{Anchor, TextStyle, measure};

/// Distance between the rows of a [`legend_strip`].
pub const LEGEND_ROW: f32 = 22.0;

/// A legend centred in `rect`, for a legend that several panels share: per entry a line
/// sample (when it has a stroke) and a label. The entries run on one line when they fit in
/// the rect's width, else they wrap into rows [`LEGEND_ROW`] apart, the block of rows
/// centred on the rect's middle ([`legend_height`] says how tall it is). A label without a
/// line sample heads the entries after it: a row never ends with one. Returns the rows'
/// box.
pub fn legend_strip<S: Into<Option<Stroke>> + Copy>(
    canvas: &mut Canvas,
    rect: Rect,
    entries: &[(String, S)],
    style: &TextStyle,
) -> Rect {
    canvas.group("legend", |canvas| {
        let rows = legend_rows(entries, rect.width(), style);
        let top = rect.center().y - LEGEND_ROW * rows.len() as f32 / 2.0;
        let mut all: Option<Rect> = None;
        for (i, row) in rows.iter().enumerate() {
            let y = top + LEGEND_ROW * (i as f32 + 0.5);
            let mut x = rect.center().x - row_width(entries, row, style) / 2.0;
            for &k in row {
                let (label, stroke) = &entries[k];
                let start = x;
                if let Some(stroke) = (*stroke).into() {
                    canvas.line(Point::from_xy(x, y), Point::from_xy(x + LEGEND_SAMPLE, y), &stroke);
                    x += LEGEND_SAMPLE + LEGEND_SAMPLE_GAP;
                }
                let b = canvas.text(Point::from_xy(x, y), label, style, Anchor::MIDDLE_LEFT);
                let b = b.union(&Rect::from_xywh(start, y, 0.0, 0.0));
                all = Some(all.map_or(b, |a| a.union(&b)));
                x = b.right + LEGEND_SPACING;
            }
        }
        all.unwrap_or(Rect::from_xywh(rect.center().x, rect.center().y, 0.0, 0.0))
    })
}

/// The height of the rows [`legend_strip`] draws for `entries` in `width`.
#[must_use]
pub fn legend_height<S: Into<Option<Stroke>> + Copy>(
    entries: &[(String, S)],
    width: f32,
    style: &TextStyle,
) -> f32 {
    LEGEND_ROW * legend_rows(entries, width, style).len() as f32
}

/// Length of a legend's line sample, the gap after it, and the space between entries.
const LEGEND_SAMPLE: f32 = 26.0;
const LEGEND_SAMPLE_GAP: f32 = 6.0;
const LEGEND_SPACING: f32 = 22.0;

fn entry_width<S: Into<Option<Stroke>> + Copy>((label, stroke): &(String, S), style: &TextStyle) -> f32 {
    let sample = if (*stroke).into().is_some() { LEGEND_SAMPLE + LEGEND_SAMPLE_GAP } else { 0.0 };
    sample + measure(label, style).width
}

fn row_width<S: Into<Option<Stroke>> + Copy>(
    entries: &[(String, S)],
    row: &[usize],
    style: &TextStyle,
) -> f32 {
    row.iter().map(|&k| entry_width(&entries[k], style)).sum::<f32>()
        + LEGEND_SPACING * (row.len().max(1) - 1) as f32
}

/// The entries' indices row by row: greedily as many as fit in `width`, a heading (an
/// entry without a sample) kept with the entry after it; one over-wide unit gets a row.
fn legend_rows<S: Into<Option<Stroke>> + Copy>(
    entries: &[(String, S)],
    width: f32,
    style: &TextStyle,
) -> Vec<Vec<usize>> {
    // Units that must not be split: headings with the entry they introduce.
    let mut units: Vec<Vec<usize>> = Vec::new();
    let mut pending: Vec<usize> = Vec::new();
    for (k, (_, stroke)) in entries.iter().enumerate() {
        pending.push(k);
        if (*stroke).into().is_some() {
            units.push(std::mem::take(&mut pending));
        }
    }
    if !pending.is_empty() {
        units.push(pending);
    }
    let mut rows: Vec<Vec<usize>> = Vec::new();
    for unit in units {
        match rows.last_mut() {
            Some(row) if row_width(entries, &[row.as_slice(), &unit].concat(), style) <= width => {
                row.extend(unit);
            }
            _ => rows.push(unit),
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;
    use tiny_skia::Color;

    const S: TextStyle = TextStyle { size: 14.0, color: Color::BLACK, weight: super::super::Weight::Regular };

    fn entries() -> Vec<(String, Option<Stroke>)> {
        let s = Some(Stroke::new(2.0, Color::BLACK));
        ["diffuse", "specular:", "$α = 5$", "$α = 20$"]
            .iter()
            .enumerate()
            .map(|(i, l)| ((*l).to_owned(), if i == 1 { None } else { s }))
            .collect()
    }

    #[test]
    fn a_legend_stays_on_one_line_when_it_fits() {
        let e = entries();
        let wide = row_width(&e, &[0, 1, 2, 3], &S) + 1.0;
        assert_eq!(legend_rows(&e, wide, &S), vec![vec![0, 1, 2, 3]]);
        assert_eq!(legend_height(&e, wide, &S), LEGEND_ROW);
    }

    #[test]
    fn a_heading_wraps_with_the_entry_after_it() {
        let e = entries();
        // Room for the first entry and the heading, not for the heading's first entry too.
        let width = row_width(&e, &[0, 1], &S) + 2.0;
        assert!(width < row_width(&e, &[0, 1, 2], &S));
        let rows = legend_rows(&e, width, &S);
        assert_eq!(rows[0], vec![0]);
        assert_eq!(rows[1][..2], [1, 2]);
        // The drawn rows stay inside the rect's width and are centred on it.
        let mut c = Canvas::new(400.0, 100.0, 1.0, Color::WHITE).unwrap();
        let rect = Rect::from_xywh(200.0 - width / 2.0, 10.0, width, 80.0);
        let b = legend_strip(&mut c, rect, &e, &S);
        assert!(b.left >= rect.left - 0.5 && b.right <= rect.right + 0.5, "{b:?} in {rect:?}");
        assert!((b.center().y - rect.center().y).abs() < 3.0);
    }
}
