//! Drawing: the only user of tiny-skia. A canvas in logical units, shapes, arrows and
//! icons for vector diagrams, text with math markup, Cartesian and polar plots, and
//! panel layout — the toolkit the lecture figures are drawn with.
//!
//! # Conventions
//!
//! * **Logical units.** Every coordinate and size is logical (think CSS px). A
//!   [`Canvas`] of `w × h` at `scale` has `ceil(w·scale) × ceil(h·scale)` device
//!   pixels; `scale = 2` doubles the resolution and keeps the layout.
//! * **Canvas y points down**, like pixels. Plots flip y for data ([`Frame`]).
//! * **Angles are radians in the math sense**: counter-clockwise from +x *with y up on
//!   screen* — `π/2` points to the top of the canvas. This holds for arcs, angle marks,
//!   the eye's gaze, polar plots and rotated text (a bottom-to-top y title is `+π/2`).
//!   Angle axes ([`AxisKind::Degrees`]) take radians and label degrees.
//! * **Colours** are [`tiny_skia::Color`], straight (unpremultiplied) alpha; pixmaps are
//!   premultiplied, as tiny-skia's always are.
//! * **Text is markup**: plain text in DejaVu Sans, `$…$` math with italic variables,
//!   upright digits and function names, `_` / `^` scripts ([`markup`] has the grammar).
//!   Only the embedded DejaVu fonts are used, so output is identical everywhere.
//!
//! ```
//! use std::f32::consts::FRAC_PI_2;
//! use phongfig::draw::{Anchor, AngleStyle, ArrowStyle, Canvas, Color, Point, TextStyle};
//!
//! // 200 × 120 logical units at scale 2: 400 × 240 pixels, same layout.
//! let mut canvas = Canvas::new(200.0, 120.0, 2.0, Color::WHITE).unwrap();
//! assert_eq!(canvas.device_size(), (400, 240));
//! // The normal N points up: a math-sense angle of π/2.
//! let p = Point::from_xy(100.0, 100.0);
//! let n = Point::from_xy(p.x + 70.0 * FRAC_PI_2.cos(), p.y - 70.0 * FRAC_PI_2.sin());
//! canvas.arrow(p, n, &ArrowStyle::new(2.0, Color::BLACK));
//! let label = canvas.text(n, "$N$", &TextStyle::new(14.0), Anchor::BOTTOM_CENTER);
//! assert!(label.bottom <= n.y && n.y < 31.0);
//! canvas.angle_mark(p, 30.0, FRAC_PI_2, 2.3, "$θ$", &AngleStyle::default());
//! assert!(canvas.overlapping_text().is_empty() && canvas.out_of_bounds().is_empty());
//! ```
//!
//! # Design
//!
//! Data → pixel mapping ([`Frame`], [`Axis`] ticks) is kept apart from drawing
//! ([`Plot`], [`PolarPlot`]); panels come from splitting the canvas ([`Grid`]).
//! Everything drawn is also recorded ([`Drawn`]) so figure tests can assert geometry —
//! no clipped or overlapping labels ([`Canvas::overlapping_text`],
//! [`Canvas::out_of_bounds`]), arrow tips where they belong — without comparing pixels.
//!
//! Nothing here panics on input: any string is valid markup, and degenerate geometry
//! (NaN, zero-length arrows, empty polylines, non-positive sizes) is skipped — tiny-skia
//! returns `None` for such paths and every call checks it. Output is deterministic: no
//! hash-map iteration, no clocks, no threads.

mod axis;
mod canvas;
mod display;
mod font;
mod frame;
mod geom;
mod icons;
mod layout;
mod legend;
pub mod markup;
mod pdf;
mod plot;
mod polar;
mod raster;
mod sample;
mod shapes;
mod style;
mod svg;
mod text;
pub mod ticks;

pub use axis::{Axis, AxisKind, Tick};
pub use canvas::{Canvas, Drawn, TextBox};
pub use display::{Image, Item, PlacedGlyph, TextRun};
pub use font::has_glyph;
pub use frame::{Frame, Scale};
pub use geom::Rect;
pub use layout::{Grid, LINE_HEIGHT, Layout, Panel, caption_height, wrap};
pub use legend::{LEGEND_ROW, legend_height, legend_strip};
pub use pdf::{POINTS_PER_UNIT, PdfDocument, to_pdf};
pub use plot::{Corner, Marker, MarkerShape, Plot, PlotStyle};
pub use polar::{PolarPlot, PolarStyle};
pub use shapes::{AngleStyle, ArrowStyle};
pub use style::{Dash, SERIES, Stroke, rgb};
pub use svg::to_svg;
pub use text::{Anchor, HAlign, TextMetrics, TextStyle, VAlign, Weight, measure};
pub use ticks::{Ticks, nice_ticks};
pub use tiny_skia::{Color, Pixmap, Point};
