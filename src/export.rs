//! A rendered scene as the file its name asks for, as image tools do (ImageMagick's
//! `convert`, resvg, matplotlib's `savefig`): the format comes from the extension or is
//! named outright.
//!
//! - `png`: 8 bits a channel, with the chunk that says what the levels mean (`sRGB`, or
//!   `gAMA` 1.0 for `encoding = "linear"`) and, with a DPI, a `pHYs` chunk.
//! - `png16`: 16 bits a channel, from the f64 path's linear values (clamped, encoded).
//! - `pfm`: the linear values themselves, before clamping, as 32-bit floats: for comparing
//!   another renderer with phongfig at more than 8 bits.
//! - `svg`, `pdf`: the image in a page of its size (96 pixels an inch unless a DPI is
//!   given), embedded losslessly, for documents that take only vector formats.
//!
//! JPEG and WebP are not offered: lossy files would hide the 1-level differences phongfig's
//! comparisons are about, and would add codecs to the build.

use crate::color::encode_channel16;
use crate::draw::{Canvas, Color, Pixmap, Rect};
use crate::error::{Error, Result};
use crate::output::{PngMeta, encode_pfm, encode_png_with, encode_png16};
use crate::render::{Layer, for_each_layer, render_linear};
use crate::scene::Scene;
use std::path::Path;

/// A file format for a rendered image.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    /// 8-bit PNG.
    Png,
    /// 16-bit PNG.
    Png16,
    /// Linear 32-bit floats (portable float map).
    Pfm,
    /// The image in an SVG.
    Svg,
    /// The image in a PDF.
    Pdf,
}

impl ImageFormat {
    /// Every format, by the name `--format` takes.
    pub const ALL: [(ImageFormat, &'static str); 5] = [
        (ImageFormat::Png, "png"),
        (ImageFormat::Png16, "png16"),
        (ImageFormat::Pfm, "pfm"),
        (ImageFormat::Svg, "svg"),
        (ImageFormat::Pdf, "pdf"),
    ];

    /// The format called `name` (`png`, `png16`, `pfm`, `svg`, `pdf`; any case).
    #[must_use]
    pub fn from_name(name: &str) -> Option<ImageFormat> {
        ImageFormat::ALL.iter().find(|(_, n)| n.eq_ignore_ascii_case(name)).map(|(f, _)| *f)
    }

    /// The format a file name asks for by its extension (`.png` is 8-bit PNG).
    ///
    /// # Errors
    /// [`Error::Usage`] for an extension that is not a format, naming the ones there are.
    pub fn from_path(path: &Path) -> Result<ImageFormat> {
        let ext = path.extension().map(|e| e.to_string_lossy().into_owned()).unwrap_or_default();
        ImageFormat::from_name(&ext).filter(|f| *f != ImageFormat::Png16).ok_or_else(|| {
            Error::Usage(format!(
                "{}: the extension `{ext}` is not a format phongfig writes; use .png, .pfm, .svg or .pdf \
                 (or --format png16 for 16-bit PNG; JPEG and WebP are lossy and not offered)",
                path.display()
            ))
        })
    }
}

/// How an image is exported besides its format.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ExportOptions {
    /// Pixels per inch: a PNG's `pHYs` chunk, an SVG's or PDF's page size.
    pub dpi: Option<f32>,
}

/// Renders `layers` of `scene` and encodes each as `format`.
///
/// # Errors
/// As [`crate::render::render_layers`] (or [`render_linear`] for `png16` and `pfm`, which
/// do not take coverage antialiasing), and encoding errors.
pub fn export(
    scene: &Scene,
    layers: &[Layer],
    format: ImageFormat,
    options: &ExportOptions,
) -> Result<Vec<Vec<u8>>> {
    if scene.image.transparent && matches!(format, ImageFormat::Png16 | ImageFormat::Pfm) {
        return Err(Error::Usage(
            "background = \"none\" (transparent) is written as png, svg or pdf; png16 and pfm are opaque"
                .into(),
        ));
    }
    let meta = PngMeta { encoding: scene.image.encoding, dpi: options.dpi };
    let (w, h) = (scene.image.width, scene.image.height);
    match format {
        ImageFormat::Png16 | ImageFormat::Pfm => {
            let images = render_linear(scene, layers)?;
            images
                .iter()
                .map(|img| {
                    let channels = img.pixels.iter().flat_map(|p| p.to_array());
                    if format == ImageFormat::Pfm {
                        Ok(encode_pfm(w, h, &channels.map(|v| v as f32).collect::<Vec<_>>()))
                    } else {
                        let levels: Vec<u16> =
                            channels.map(|v| encode_channel16(v, scene.image.encoding)).collect();
                        encode_png16(w, h, &levels, &meta)
                    }
                })
                .collect()
        }
        _ => {
            // Each layer encoded as soon as it is rendered: one image in memory at a time
            // on the fast path.
            let mut files = Vec::with_capacity(layers.len());
            for_each_layer(scene, layers, |_, p| {
                files.push(encode_pixmap(&p, format, &meta)?);
                Ok(())
            })?;
            Ok(files)
        }
    }
}

/// An 8-bit image as PNG, or embedded in an SVG or PDF page of its size.
fn encode_pixmap(pixmap: &Pixmap, format: ImageFormat, meta: &PngMeta) -> Result<Vec<u8>> {
    if format == ImageFormat::Png {
        return encode_png_with(pixmap, meta);
    }
    let scale = meta.dpi.filter(|d| d.is_finite() && *d > 0.0).unwrap_or(96.0) / 96.0;
    let (w, h) = (pixmap.width() as f32 / scale, pixmap.height() as f32 / scale);
    let too_large =
        || Error::TooLarge { what: "page".into(), reason: format!("{w}×{h} units at scale {scale}") };
    let mut canvas = Canvas::new(w, h, scale, Color::TRANSPARENT).ok_or_else(too_large)?;
    canvas.group("panel", |c| c.draw_image(pixmap, Rect::from_xywh(0.0, 0.0, w, h)));
    match format {
        ImageFormat::Svg => Ok(canvas.to_svg(None)?.into_bytes()),
        _ => canvas.to_pdf(None),
    }
}
