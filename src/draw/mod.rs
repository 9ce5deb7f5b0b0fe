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
mod font;
mod frame;
mod geom;
mod icons;
mod layout;
pub mod markup;
mod plot;
mod polar;
mod sample;
mod shapes;
mod text;
pub mod ticks;

pub use axis::{Axis, AxisKind, Tick};
pub use canvas::{Canvas, Drawn, TextBox};
pub use font::{Face, has_glyph};
pub use frame::{Frame, Scale};
pub use geom::Rect;
pub use layout::{Grid, LINE_HEIGHT, Layout, Panel, caption_height, wrap};
pub use plot::{Corner, Marker, MarkerShape, Plot, PlotStyle};
pub use polar::{PolarPlot, PolarStyle};
pub use shapes::{AngleStyle, ArrowStyle, Dash, Stroke};
pub use text::{Anchor, HAlign, TextMetrics, TextStyle, VAlign, Weight, measure};
pub use ticks::{Ticks, nice_ticks};
pub use tiny_skia::{Color, Pixmap, Point};
