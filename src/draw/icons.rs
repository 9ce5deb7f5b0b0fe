//! Pictograms for the vector diagrams: a lamp (light source) and an eye (viewer).
//!
//! Both are built as paths in a unit box around the origin and then scaled, turned
//! and moved into place, so they stay crisp at any canvas scale.

use tiny_skia::{Color, Path, PathBuilder, Point, Transform};

use super::canvas::Canvas;
use super::shapes::push_arc;
use super::style::Stroke;

fn outline() -> Color {
    Color::from_rgba8(60, 60, 60, 255)
}
fn glass() -> Color {
    Color::from_rgba8(255, 224, 102, 255)
}
fn rays() -> Color {
    Color::from_rgba8(235, 160, 0, 255)
}
fn socket() -> Color {
    Color::from_rgba8(150, 150, 150, 255)
}
fn iris() -> Color {
    Color::from_rgba8(70, 125, 185, 255)
}

/// Glass radius of the lamp, in units of the icon size.
const GLASS_R: f32 = 0.26;

fn mapped(pb: PathBuilder, ts: Transform) -> Option<Path> {
    pb.finish()?.transform(ts)
}

impl Canvas {
    /// Draws a light bulb with short rays, about `size` tall; `center` is the centre of
    /// the glass (where the light comes from), the screw socket hangs below it.
    /// Nothing is drawn unless `center` is finite and `size` is finite and positive.
    pub fn lamp(&mut self, center: Point, size: f32) {
        if !(center.is_finite() && size.is_finite() && size > 0.0) {
            return;
        }
        let ts = Transform::from_row(size, 0.0, 0.0, size, center.x, center.y);
        let line = |w: f32, color| Stroke::new((w * size).max(0.75), color);
        let r = GLASS_R;
        // Rays fanning over the top half.
        for i in 0..7 {
            let a = (i as f32 * 30.0).to_radians();
            let (c, s) = (a.cos(), -a.sin());
            let mut pb = PathBuilder::new();
            pb.move_to(c * (r + 0.07), s * (r + 0.07));
            pb.line_to(c * (r + 0.17), s * (r + 0.17));
            if let Some(p) = mapped(pb, ts) {
                self.stroke_path(&p, &line(0.035, rays()));
            }
        }
        // Glass: a circle running into a tapering neck.
        let (neck, neck_y) = (0.1, 0.38);
        let mut pb = PathBuilder::new();
        push_arc(&mut pb, Point::from_xy(0.0, 0.0), r, 230f32.to_radians(), -50f32.to_radians(), true);
        let (ex, ey) = (r * 50f32.to_radians().cos(), r * 50f32.to_radians().sin());
        pb.quad_to(neck, 0.28, neck, neck_y);
        pb.line_to(-neck, neck_y);
        pb.quad_to(-neck, 0.28, -ex, ey);
        pb.close();
        if let Some(p) = mapped(pb, ts) {
            self.fill_and_stroke(&p, Some(glass()), Some(&line(0.03, outline())));
        }
        // Filament.
        let mut pb = PathBuilder::new();
        pb.move_to(-0.045, neck_y - 0.02);
        pb.line_to(-0.045, 0.08);
        pb.quad_to(0.0, -0.02, 0.045, 0.08);
        pb.line_to(0.045, neck_y - 0.02);
        if let Some(p) = mapped(pb, ts) {
            self.stroke_path(&p, &line(0.02, outline()));
        }
        // Screw socket and contact.
        let mut pb = PathBuilder::new();
        pb.move_to(-neck, neck_y);
        pb.line_to(neck, neck_y);
        pb.line_to(neck, neck_y + 0.13);
        pb.line_to(-neck, neck_y + 0.13);
        pb.close();
        if let Some(p) = mapped(pb, ts) {
            self.fill_and_stroke(&p, Some(socket()), Some(&line(0.03, outline())));
        }
        let mut pb = PathBuilder::new();
        for k in 1..3 {
            let y = neck_y + 0.13 * k as f32 / 3.0;
            pb.move_to(-neck, y);
            pb.line_to(neck, y);
        }
        if let Some(p) = mapped(pb, ts) {
            self.stroke_path(&p, &line(0.02, outline()));
        }
        let mut pb = PathBuilder::new();
        pb.move_to(-0.05, neck_y + 0.13);
        pb.quad_to(0.0, neck_y + 0.22, 0.05, neck_y + 0.13);
        pb.close();
        if let Some(p) = mapped(pb, ts) {
            self.fill_path(&p, outline());
        }
    }

    /// Draws an eye `size` wide centred at `center`, looking towards the math-sense
    /// angle `look` (radians, counter-clockwise from +x, y up): a level almond whose
    /// iris and pupil are turned towards the gaze, the way a face glances sideways.
    /// Nothing is drawn unless all inputs are finite and `size > 0`.
    pub fn eye(&mut self, center: Point, size: f32, look: f32) {
        if !(center.is_finite() && size.is_finite() && size > 0.0 && look.is_finite()) {
            return;
        }
        let ts = Transform::from_row(size, 0.0, 0.0, size, center.x, center.y);
        let mut pb = PathBuilder::new();
        pb.move_to(-0.5, 0.0);
        pb.cubic_to(-0.25, -0.34, 0.25, -0.34, 0.5, 0.0);
        pb.cubic_to(0.25, 0.34, -0.25, 0.34, -0.5, 0.0);
        pb.close();
        let Some(almond) = mapped(pb, ts) else { return };
        self.fill_path(&almond, Color::WHITE);
        self.with_clip_path(&almond, |c| {
            // Unit gaze direction on screen; the iris moves less vertically, as the
            // almond is flatter than it is wide.
            let (gx, gy) = (look.cos(), -look.sin());
            let at = |x: f32, y: f32| {
                let mut p = Point::from_xy(x, y);
                ts.map_point(&mut p);
                p
            };
            c.circle(at(0.15 * gx, 0.06 * gy), 0.2 * size, Some(iris()), None);
            c.circle(at(0.19 * gx, 0.08 * gy), 0.09 * size, Some(Color::BLACK), None);
            c.circle(at(0.15 * gx + 0.06, 0.06 * gy - 0.07), 0.035 * size, Some(Color::WHITE), None);
        });
        self.stroke_path(&almond, &Stroke::new((0.045 * size).max(0.75), outline()));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn icons_stay_near_their_size() {
        let mut c = Canvas::new(200.0, 100.0, 1.0, Color::WHITE).unwrap();
        c.lamp(Point::from_xy(50.0, 50.0), 60.0);
        c.eye(Point::from_xy(150.0, 50.0), 60.0, 2.5);
        assert!(c.out_of_bounds().is_empty());
        let all = c.drawn().iter().map(|d| d.bounds()).reduce(|a, b| a.union(&b)).unwrap();
        assert!(all.height() < 70.0, "{all:?}");
        c.lamp(Point::from_xy(f32::NAN, 0.0), 10.0);
        c.eye(Point::from_xy(10.0, 10.0), 0.0, 1.0);
    }
}
