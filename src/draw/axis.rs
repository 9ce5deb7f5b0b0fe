//! A plot axis: its range, scale, title and kind; tick positions and labels come from
//! here, never from figure code.

use super::frame::Scale;
use super::ticks::{
    Ticks, degree_ticks, format_degrees, format_log_tick, format_tick, log_ticks, nice_ticks,
};

/// What the values on an axis are.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum AxisKind {
    /// Plain numbers: 1-2-5 ticks.
    #[default]
    Plain,
    /// Angles: data in **radians**, ticks at 5/10/15/30/45/90° steps, labelled in
    /// degrees with a `°` suffix.
    Degrees,
}

/// One axis of a plot.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// `(start, end)` data values at the left/bottom and right/top ends.
    pub range: (f64, f64),
    /// Linear or log10.
    pub scale: Scale,
    /// Title, as label markup (may be empty).
    pub label: String,
    /// Plain numbers or angles.
    pub kind: AxisKind,
}

/// A tick on an axis: its data value and, for a major tick, its label markup.
#[derive(Clone, Debug, PartialEq)]
pub struct Tick {
    /// Data value.
    pub value: f64,
    /// Label markup for a major tick, `None` for a minor one.
    pub label: Option<String>,
}

impl Axis {
    /// A linear axis from `min` to `max`.
    #[must_use]
    pub fn linear(min: f64, max: f64, label: &str) -> Axis {
        Axis { range: (min, max), scale: Scale::Linear, label: label.to_string(), kind: AxisKind::Plain }
    }

    /// A log10 axis from `min` to `max` (both must be positive to show anything).
    #[must_use]
    pub fn log(min: f64, max: f64, label: &str) -> Axis {
        Axis { scale: Scale::Log, ..Axis::linear(min, max, label) }
    }

    /// A linear angle axis from `min_rad` to `max_rad`, labelled in degrees.
    #[must_use]
    pub fn degrees(min_rad: f64, max_rad: f64, label: &str) -> Axis {
        Axis { kind: AxisKind::Degrees, ..Axis::linear(min_rad, max_rad, label) }
    }

    /// The raw tick values for about `target` labelled ticks.
    #[must_use]
    pub fn tick_values(&self, target: usize) -> Ticks {
        let (a, b) = self.range;
        match (self.scale, self.kind) {
            (Scale::Log, _) => log_ticks(a, b),
            (Scale::Linear, AxisKind::Degrees) => degree_ticks(a, b, target),
            (Scale::Linear, AxisKind::Plain) => nice_ticks(a, b, target),
        }
    }

    /// About `target` labelled ticks (log axes choose their own count), majors
    /// with labels and minors without, in ascending order of value.
    #[must_use]
    pub fn ticks(&self, target: usize) -> Vec<Tick> {
        let t = self.tick_values(target);
        let label = |v: f64| match (self.scale, self.kind) {
            (Scale::Log, _) => format_log_tick(v),
            (Scale::Linear, AxisKind::Degrees) => format_degrees(v, t.step),
            (Scale::Linear, AxisKind::Plain) => format_tick(v, t.step),
        };
        let mut out: Vec<Tick> = t.major.iter().map(|&v| Tick { value: v, label: Some(label(v)) }).collect();
        out.extend(t.minor.iter().map(|&v| Tick { value: v, label: None }));
        out.sort_by(|a, b| a.value.total_cmp(&b.value));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degree_axis_labels() {
        let a = Axis::degrees(0.0, std::f64::consts::FRAC_PI_2, "$θ$");
        let labels: Vec<String> = a.ticks(4).into_iter().filter_map(|t| t.label).collect();
        assert_eq!(labels, ["0°", "30°", "60°", "90°"]);
    }

    #[test]
    fn log_axis_has_minors() {
        let a = Axis::log(0.1, 10.0, "d");
        let t = a.ticks(5);
        let major: Vec<String> = t.iter().filter_map(|t| t.label.clone()).collect();
        assert_eq!(major, ["0.1", "0.2", "0.5", "1", "2", "5", "10"]);
        assert!(t.iter().any(|t| t.label.is_none()));
        assert!(t.windows(2).all(|w| w[0].value < w[1].value));
    }

    #[test]
    fn linear_axis_labels_use_minus_sign() {
        let labels: Vec<String> =
            Axis::linear(-1.0, 1.0, "").ticks(5).into_iter().filter_map(|t| t.label).collect();
        assert_eq!(labels, ["\u{2212}1", "\u{2212}0.5", "0", "0.5", "1"]);
    }
}
