//! Images out: float EXR, sRGB PNG and heat maps, always written atomically.

use std::path::Path;

use crate::atomic::write_atomic;
use crate::error::{Error, Result};
use crate::heightfield::viridis;

/// Writes linear RGB pixels (row-major, `width × height`) as a float32 EXR, atomically.
pub fn write_rgb_exr(path: &Path, width: usize, height: usize, rgb: &[[f32; 3]]) -> Result<()> {
    use exr::prelude::{Image, SpecificChannels, Vec2, WritableImage};
    let image = Image::from_channels(
        (width, height),
        SpecificChannels::rgb(|Vec2(x, y): Vec2<usize>| {
            let p = rgb[y * width + x];
            (p[0], p[1], p[2])
        }),
    );
    let mut bytes = std::io::Cursor::new(Vec::new());
    image
        .write()
        .to_buffered(&mut bytes)
        .map_err(|e| Error::format(path, format!("cannot encode EXR: {e}")))?;
    write_atomic(path, &bytes.into_inner())
}

/// Writes linear RGB pixels (clamped to [0, 1]) as an 8-bit sRGB PNG, atomically.
pub fn write_srgb_png(path: &Path, width: usize, height: usize, rgb: &[[f32; 3]]) -> Result<()> {
    let data: Vec<u8> = rgb
        .iter()
        .flat_map(|p| p.map(|c| (srgb_encode(c) * 255.0 + 0.5) as u8))
        .collect();
    write_rgb8_png(path, width, height, &data)
}

/// The sRGB transfer function of a linear value, clamped to [0, 1].
#[must_use]
pub fn srgb_encode(c: f32) -> f32 {
    let c = if c.is_nan() { 0.0 } else { c.clamp(0.0, 1.0) };
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// Writes `values` (row-major, `width × height`, ≥ 0) as a viridis heat map
/// of log10(1 + value), scaled to the largest: for counts spanning decades,
/// as the kernel evaluations of paper Fig. 9.
pub fn write_heatmap_png(path: &Path, width: usize, height: usize, values: &[f64]) -> Result<()> {
    let top = values
        .iter()
        .map(|v| (1.0 + v.max(0.0)).log10())
        .fold(0.0, f64::max);
    let data: Vec<u8> = values
        .iter()
        .flat_map(|v| {
            let t = if top > 0.0 {
                (1.0 + v.max(0.0)).log10() / top
            } else {
                0.0
            };
            viridis(t)
        })
        .collect();
    write_rgb8_png(path, width, height, &data)
}

/// Writes 8-bit RGB samples (row-major, three bytes a pixel) as a PNG,
/// atomically: the one encoding of every colour image written here.
pub(crate) fn write_rgb8_png(path: &Path, width: usize, height: usize, rgb: &[u8]) -> Result<()> {
    let bytes = encode_png(
        path,
        width,
        height,
        png::ColorType::Rgb,
        png::BitDepth::Eight,
        rgb,
    )?;
    write_atomic(path, &bytes)
}

/// Encodes 8- or 16-bit samples (big-endian) as a PNG in memory.
pub(crate) fn encode_png(
    path: &Path,
    width: usize,
    height: usize,
    color: png::ColorType,
    depth: png::BitDepth,
    samples: &[u8],
) -> Result<Vec<u8>> {
    let too_big = || Error::invalid(format!("{width} x {height} is too large for a PNG"));
    let w = u32::try_from(width).map_err(|_| too_big())?;
    let h = u32::try_from(height).map_err(|_| too_big())?;
    let to_err = |e: png::EncodingError| Error::format(path, format!("cannot encode PNG: {e}"));
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, w, h);
    encoder.set_color(color);
    encoder.set_depth(depth);
    let mut writer = encoder.write_header().map_err(to_err)?;
    writer.write_image_data(samples).map_err(to_err)?;
    writer.finish().map_err(to_err)?;
    Ok(bytes)
}
