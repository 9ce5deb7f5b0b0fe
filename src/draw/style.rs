//! How things are drawn, apart from what is drawn: strokes (width, colour, dashes) and the
//! palette of curves. The canvas, the shapes and the text all read these, and none of them
//! owns them.

use tiny_skia::{Color, LineCap, LineJoin, StrokeDash};

/// An opaque colour from 8-bit sRGB, usable in constants.
#[must_use]
#[allow(unsafe_code)]
pub const fn rgb(r: u8, g: u8, b: u8) -> Color {
    let (r, g, b) = (r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0);
    // SAFETY: every component is a u8 divided by 255, so in 0..=1 as the unchecked
    // constructor requires (tiny-skia has no checked `const` constructor).
    unsafe { Color::from_rgba_unchecked(r, g, b, 1.0) }
}

/// A qualitative palette for curves and series (matplotlib's tab10).
pub const SERIES: [Color; 8] = [
    rgb(31, 119, 180),
    rgb(255, 127, 14),
    rgb(44, 160, 44),
    rgb(214, 39, 40),
    rgb(148, 103, 189),
    rgb(140, 86, 75),
    rgb(227, 119, 194),
    rgb(127, 127, 127),
];

/// A dash pattern: `on` units drawn, `off` units skipped, repeating.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dash {
    /// Length of each dash.
    pub on: f32,
    /// Length of each gap.
    pub off: f32,
}

/// How a line is stroked: logical width, colour and an optional dash pattern.
///
/// Lines have butt caps and round joins.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stroke {
    /// Line width in logical units; non-positive or non-finite widths draw nothing.
    pub width: f32,
    /// Colour (straight alpha).
    pub color: Color,
    /// `None` for a solid line.
    pub dash: Option<Dash>,
}

impl Stroke {
    /// A solid stroke.
    #[must_use]
    pub const fn new(width: f32, color: Color) -> Stroke {
        Stroke { width, color, dash: None }
    }

    /// The same stroke dashed with `on`/`off` lengths in logical units.
    #[must_use]
    pub const fn dashed(self, on: f32, off: f32) -> Stroke {
        Stroke { dash: Some(Dash { on, off }), ..self }
    }

    /// True when the width is finite and positive: anything else draws nothing.
    #[must_use]
    pub fn is_drawable(&self) -> bool {
        self.width.is_finite() && self.width > 0.0
    }

    /// The dash lengths every backend draws: `None` for a solid line, and for an invalid
    /// pattern (negative, non-finite or all-zero lengths), which falls back to solid.
    #[must_use]
    pub fn dash_lengths(&self) -> Option<[f32; 2]> {
        let d = self.dash?;
        let ok = d.on.is_finite() && d.off.is_finite() && d.on >= 0.0 && d.off >= 0.0 && d.on + d.off > 0.0;
        ok.then_some([d.on, d.off])
    }

    /// The tiny-skia stroke, `None` when the width is unusable; butt caps, round joins.
    pub(crate) fn to_skia(self) -> Option<tiny_skia::Stroke> {
        if !self.is_drawable() {
            return None;
        }
        let dash = self.dash_lengths().and_then(|d| StrokeDash::new(d.to_vec(), 0.0));
        Some(tiny_skia::Stroke {
            width: self.width,
            line_cap: LineCap::Butt,
            line_join: LineJoin::Round,
            dash,
            ..tiny_skia::Stroke::default()
        })
    }
}
