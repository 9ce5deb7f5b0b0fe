//! The embedded DejaVu faces: parsed once, glyph lookup with fallback, advances,
//! kerning, and the pen adapter that turns glyph outlines into tiny-skia paths.
//!
//! Only bundled fonts are used, never system fonts, so output is identical everywhere.
//! Every face is parsed on first use into a process-wide `OnceLock`. A character the
//! requested face lacks is looked up in the other faces (same family first, then DejaVu
//! Sans, which has the widest coverage); a character no face has is drawn as the
//! requested face's `.notdef` box. Kerning comes from the fonts' `kern` table (DejaVu
//! ships one with format-0 pair subtables alongside GPOS), which covers the Latin,
//! Greek and Cyrillic pairs a figure label needs.

use std::sync::OnceLock;

use tiny_skia::PathBuilder;
use ttf_parser::{GlyphId, OutlineBuilder};

/// One of the embedded DejaVu faces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) enum Face {
    /// DejaVu Sans: plain label text.
    SansRegular,
    /// DejaVu Sans Oblique.
    SansOblique,
    /// DejaVu Sans Bold: bold label text.
    SansBold,
    /// DejaVu Sans Bold Oblique.
    SansBoldOblique,
    /// DejaVu Serif: upright math (digits, operators, function names).
    SerifRegular,
    /// DejaVu Serif Italic: math variables.
    SerifItalic,
    /// DejaVu Serif Bold: upright math in bold text.
    SerifBold,
    /// DejaVu Serif Bold Italic: math variables in bold text.
    SerifBoldItalic,
}

impl Face {
    const ALL: [Face; 8] = [
        Face::SansRegular,
        Face::SansOblique,
        Face::SansBold,
        Face::SansBoldOblique,
        Face::SerifRegular,
        Face::SerifItalic,
        Face::SerifBold,
        Face::SerifBoldItalic,
    ];

    /// The face's TrueType file, embedded in the binary.
    pub(crate) fn data(self) -> &'static [u8] {
        match self {
            Face::SansRegular => dejavu::sans::regular(),
            Face::SansOblique => dejavu::sans::oblique(),
            Face::SansBold => dejavu::sans::bold(),
            Face::SansBoldOblique => dejavu::sans::bold_oblique(),
            Face::SerifRegular => dejavu::serif::regular(),
            Face::SerifItalic => dejavu::serif::italic(),
            Face::SerifBold => dejavu::serif::bold(),
            Face::SerifBoldItalic => dejavu::serif::bold_italic(),
        }
    }

    /// The faces to try, in order, for a character this face may lack.
    fn fallbacks(self) -> [Face; 4] {
        use Face::*;
        match self {
            SansRegular => [SansRegular, SerifRegular, SansOblique, SerifItalic],
            SansOblique => [SansOblique, SansRegular, SerifItalic, SerifRegular],
            SansBold => [SansBold, SerifBold, SansRegular, SerifRegular],
            SansBoldOblique => [SansBoldOblique, SansBold, SerifBoldItalic, SansRegular],
            SerifRegular => [SerifRegular, SansRegular, SerifItalic, SansOblique],
            SerifItalic => [SerifItalic, SerifRegular, SansOblique, SansRegular],
            SerifBold => [SerifBold, SansBold, SerifRegular, SansRegular],
            SerifBoldItalic => [SerifBoldItalic, SerifBold, SansBoldOblique, SansRegular],
        }
    }

    /// True for the italic and oblique faces.
    pub(crate) fn is_slanted(self) -> bool {
        matches!(self, Face::SansOblique | Face::SansBoldOblique | Face::SerifItalic | Face::SerifBoldItalic)
    }
}

/// A parsed face and its size-independent metrics (in em).
pub(crate) struct Font {
    face: ttf_parser::Face<'static>,
    /// 1 / units per em.
    em: f32,
    /// Height of a capital H above the baseline.
    pub cap_height: f32,
    /// Depth of the font's descender below the baseline (positive).
    pub descent: f32,
}

impl Font {
    fn parse(data: &'static [u8]) -> Font {
        // The fonts are compiled into the binary and a unit test parses every one.
        let face = ttf_parser::Face::parse(data, 0).expect("embedded DejaVu font parses");
        let em = 1.0 / f32::from(face.units_per_em().max(1));
        let cap = face
            .glyph_index('H')
            .and_then(|g| face.glyph_bounding_box(g))
            .map_or(0.73, |b| f32::from(b.y_max) * em);
        let descent = -f32::from(face.descender()) * em;
        Font { face, em, cap_height: cap, descent }
    }

    /// Horizontal advance of a glyph, in em.
    pub(crate) fn advance(&self, id: GlyphId) -> f32 {
        f32::from(self.face.glyph_hor_advance(id).unwrap_or(0)) * self.em
    }

    /// Kerning between two glyphs of this face, in em (negative = closer).
    pub(crate) fn kern(&self, left: GlyphId, right: GlyphId) -> f32 {
        let Some(kern) = self.face.tables().kern else { return 0.0 };
        let units: i32 = kern
            .subtables
            .into_iter()
            .filter(|s| s.horizontal && !s.variable && !s.has_cross_stream)
            .filter_map(|s| s.glyphs_kerning(left, right))
            .map(i32::from)
            .sum();
        units as f32 * self.em
    }

    /// Ink box of a glyph in em, y up: `(x_min, y_min, x_max, y_max)`; `None` for blanks.
    pub(crate) fn ink(&self, id: GlyphId) -> Option<[f32; 4]> {
        let b = self.face.glyph_bounding_box(id)?;
        let e = self.em;
        Some([b.x_min, b.y_min, b.x_max, b.y_max].map(|v| f32::from(v) * e))
    }

    /// Appends the outline of a glyph, its origin at `(x, y)` (logical, y down) and its
    /// em square `size` units tall, to `pb`.
    pub(crate) fn outline(&self, id: GlyphId, x: f32, y: f32, size: f32, pb: &mut PathBuilder) {
        let mut pen = Pen { pb, x, y, s: size * self.em };
        // `None` only means the glyph has no outline (a space).
        let _ = self.face.outline_glyph(id, &mut pen);
    }
}

/// A glyph of a particular face.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct GlyphRef {
    pub face: Face,
    pub id: GlyphId,
}

/// The parsed font of a face.
pub(crate) fn font(face: Face) -> &'static Font {
    static FONTS: OnceLock<Vec<Font>> = OnceLock::new();
    let fonts = FONTS.get_or_init(|| Face::ALL.iter().map(|f| Font::parse(f.data())).collect());
    &fonts[face as usize]
}

/// The glyph for `c` in `face`, or in the first fallback face that has it, or the
/// `.notdef` glyph of `face` when no embedded face has it.
pub(crate) fn glyph(face: Face, c: char) -> GlyphRef {
    for f in face.fallbacks() {
        if let Some(id) = font(f).face.glyph_index(c) {
            return GlyphRef { face: f, id };
        }
    }
    GlyphRef { face, id: GlyphId(0) }
}

/// True when some embedded face has a real glyph for `c`.
#[must_use]
pub fn has_glyph(c: char) -> bool {
    Face::ALL.iter().any(|f| font(*f).face.glyph_index(c).is_some())
}

/// `ttf_parser::OutlineBuilder` → `tiny_skia::PathBuilder`: font units are y up, so
/// scale and flip about the glyph origin.
struct Pen<'a> {
    pb: &'a mut PathBuilder,
    x: f32,
    y: f32,
    s: f32,
}

impl Pen<'_> {
    fn map(&self, x: f32, y: f32) -> (f32, f32) {
        (self.x + x * self.s, self.y - y * self.s)
    }
}

impl OutlineBuilder for Pen<'_> {
    fn move_to(&mut self, x: f32, y: f32) {
        let (x, y) = self.map(x, y);
        self.pb.move_to(x, y);
    }

    fn line_to(&mut self, x: f32, y: f32) {
        let (x, y) = self.map(x, y);
        self.pb.line_to(x, y);
    }

    fn quad_to(&mut self, x1: f32, y1: f32, x: f32, y: f32) {
        let ((x1, y1), (x, y)) = (self.map(x1, y1), self.map(x, y));
        self.pb.quad_to(x1, y1, x, y);
    }

    fn curve_to(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, x: f32, y: f32) {
        let ((x1, y1), (x2, y2), (x, y)) = (self.map(x1, y1), self.map(x2, y2), self.map(x, y));
        self.pb.cubic_to(x1, y1, x2, y2, x, y);
    }

    fn close(&mut self) {
        self.pb.close();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_face_parses_and_has_three_scripts() {
        for f in Face::ALL {
            let font = font(f);
            assert!(font.cap_height > 0.6 && font.cap_height < 0.8, "{f:?}");
            for c in "Фонг αβθ Blinn".chars().filter(|c| *c != ' ') {
                assert!(font.face.glyph_index(c).is_some(), "{f:?} lacks {c}");
            }
        }
    }

    #[test]
    fn kerning_pulls_av_together() {
        let f = font(Face::SansRegular);
        let (a, v) = (glyph(Face::SansRegular, 'A'), glyph(Face::SansRegular, 'V'));
        assert!(f.kern(a.id, v.id) < -0.03, "AV kern = {}", f.kern(a.id, v.id));
    }

    #[test]
    fn missing_glyph_falls_back_then_notdef() {
        // U+226A is not in DejaVu Serif but is in DejaVu Sans.
        assert_eq!(glyph(Face::SerifRegular, '≪').face, Face::SansRegular);
        let g = glyph(Face::SerifItalic, '\u{E000}');
        assert_eq!(g, GlyphRef { face: Face::SerifItalic, id: GlyphId(0) });
        assert!(!has_glyph('\u{E000}'));
    }
}
