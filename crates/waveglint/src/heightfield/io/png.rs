//! 8- and 16-bit greyscale PNG heightfields: height = sample value × the
//! vertical scale (docs/architecture.md, "Heightfield files").

use std::path::Path;

use super::{check_size, open, Raster};
use crate::error::{Error, Result};
use crate::heightfield::Heightfield;
use crate::image::encode_png;

/// `hf` as a 16-bit greyscale PNG in memory, sample value
/// `round((h − min) / vertical_scale)`. Fails if the range of heights spans
/// more than 65535 units.
pub(super) fn encode16(path: &Path, hf: &Heightfield, vertical_scale: f64) -> Result<Vec<u8>> {
    let (min, max) = hf
        .data()
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(f64::from(v)), hi.max(f64::from(v)))
        });
    let top = ((max - min) / vertical_scale).round();
    if top > f64::from(u16::MAX) {
        return Err(Error::invalid(format!(
            "heights span {} µm, {top} units of {vertical_scale} µm, but a 16-bit PNG \
             holds at most 65535 units; use a vertical scale of at least {} µm",
            max - min,
            (max - min) / f64::from(u16::MAX)
        )));
    }
    let mut samples = Vec::with_capacity(hf.data().len() * 2);
    for &h in hf.data() {
        let v = ((f64::from(h) - min) / vertical_scale)
            .round()
            .clamp(0.0, f64::from(u16::MAX)) as u16;
        samples.extend_from_slice(&v.to_be_bytes());
    }
    encode_png(
        path,
        hf.width(),
        hf.height(),
        png::ColorType::Grayscale,
        png::BitDepth::Sixteen,
        &samples,
    )
}

/// Reads an 8- or 16-bit greyscale PNG as sample values.
pub(super) fn read(path: &Path) -> Result<Raster> {
    let bad = |what: String| Error::format(path, what);
    let unreadable = |e: png::DecodingError| {
        bad(format!(
            "not a readable PNG ({e}); expected 16-bit greyscale"
        ))
    };

    let mut reader = png::Decoder::new(open(path)?)
        .read_info()
        .map_err(unreadable)?;
    let info = reader.info();
    let (color, depth) = (info.color_type, info.bit_depth);
    let (width, height) = (info.width as usize, info.height as usize);
    if color != png::ColorType::Grayscale
        || !matches!(depth, png::BitDepth::Eight | png::BitDepth::Sixteen)
    {
        return Err(bad(format!(
            "is {} PNG; expected a 16-bit (or 8-bit) greyscale one",
            describe_png(color, depth)
        )));
    }
    check_size(path, width, height)?;
    let len = reader
        .output_buffer_size()
        .ok_or_else(|| bad("PNG too large".into()))?;
    let mut buf = vec![0u8; len];
    reader.next_frame(&mut buf).map_err(unreadable)?;
    // Read on to IEND so that a truncated file is an error.
    reader.finish().map_err(unreadable)?;
    let data: Vec<f32> = match depth {
        png::BitDepth::Sixteen => buf
            .chunks_exact(2)
            .map(|b| f32::from(u16::from_be_bytes([b[0], b[1]])))
            .collect(),
        _ => buf.iter().map(|&b| f32::from(b)).collect(),
    };
    if data.len() != width * height {
        return Err(bad(format!(
            "decoded {} samples for {width} x {height} pixels",
            data.len()
        )));
    }
    Ok(Raster {
        width,
        height,
        data,
        texel: None,
    })
}

/// A PNG's pixel format as a message names it: "an 8-bit RGB".
fn describe_png(color: png::ColorType, depth: png::BitDepth) -> String {
    let bits = match depth {
        png::BitDepth::One => 1,
        png::BitDepth::Two => 2,
        png::BitDepth::Four => 4,
        png::BitDepth::Eight => 8,
        png::BitDepth::Sixteen => 16,
    };
    let kind = match color {
        png::ColorType::Grayscale => "greyscale",
        png::ColorType::Rgb => "RGB",
        png::ColorType::Indexed => "palette",
        png::ColorType::GrayscaleAlpha => "greyscale-with-alpha",
        png::ColorType::Rgba => "RGBA",
    };
    let article = if bits == 8 { "an" } else { "a" };
    format!("{article} {bits}-bit {kind}")
}

#[cfg(test)]
mod tests {
    use super::super::tests::{sample, tmp};
    use super::*;

    #[test]
    fn png16_round_trip_within_quantisation() {
        let dir = tempfile::tempdir().unwrap();
        let path = tmp(&dir, "h.png");
        let hf = sample();
        let scale = 1e-4;
        hf.save_png16(&path, scale).unwrap();
        let back = Heightfield::load(&path, Some(0.5), scale).unwrap();
        assert_eq!((back.width(), back.height()), (37, 23));
        let min = hf.data().iter().copied().fold(f32::INFINITY, f32::min);
        for (b, h) in back.data().iter().zip(hf.data()) {
            let err = (f64::from(*b) - (f64::from(*h) - f64::from(min))).abs();
            assert!(err <= 0.5 * scale + 1e-6, "{b} vs {h} - {min}");
        }
        // A range that needs more than 65535 units is refused.
        assert!(matches!(
            hf.save_png16(&path, 1e-6),
            Err(crate::Error::Invalid(_))
        ));
        // save() refuses PNG and points to save_png16.
        let e = hf.save(&path).unwrap_err().to_string();
        assert!(e.contains("save_png16"), "{e}");
    }

    #[test]
    fn png8_grey_is_read_and_rgb_refused() {
        let dir = tempfile::tempdir().unwrap();
        let grey = tmp(&dir, "g.png");
        let bytes = encode_png(
            &grey,
            3,
            2,
            png::ColorType::Grayscale,
            png::BitDepth::Eight,
            &[0, 1, 2, 3, 4, 255],
        )
        .unwrap();
        std::fs::write(&grey, bytes).unwrap();
        let hf = Heightfield::load(&grey, None, 0.5).unwrap();
        assert_eq!(hf.data(), &[0.0, 0.5, 1.0, 1.5, 2.0, 127.5]);

        let rgb = tmp(&dir, "c.png");
        let bytes = encode_png(
            &rgb,
            2,
            1,
            png::ColorType::Rgb,
            png::BitDepth::Eight,
            &[0; 6],
        )
        .unwrap();
        std::fs::write(&rgb, bytes).unwrap();
        let e = Heightfield::load(&rgb, None, 1.0).unwrap_err();
        assert!(matches!(e, crate::Error::Format { .. }), "{e}");
        assert!(e.to_string().contains("greyscale"), "{e}");
    }
}
