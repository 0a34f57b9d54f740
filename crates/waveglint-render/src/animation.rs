//! Animated PNG (APNG, which browsers play) of rendered frames.
//!
//! Touches only the file it writes (atomically: a temporary name, then a
//! rename).

use std::path::Path;

use crate::error::{Error, Result};
use crate::film::Image;

/// A scene `<default>` that moves over the frames of an animation:
/// `NAME=FROM:TO` (`waveglint animate --vary`, `waveglint.distributed`'s
/// `vary`).
#[derive(Clone, Debug, PartialEq)]
pub struct Vary {
    pub name: String,
    pub from: f64,
    pub to: f64,
}

impl Vary {
    /// The value at frame `k` of `n`: FROM + (TO − FROM) k / (n − 1),
    /// exactly FROM and TO at the ends.
    #[must_use]
    pub fn at(&self, k: u32, n: u32) -> f64 {
        if k == 0 || n == 1 {
            self.from
        } else if k == n - 1 {
            self.to
        } else {
            self.from + (self.to - self.from) * f64::from(k) / f64::from(n - 1)
        }
    }

    /// A value as the define (`-D NAME=value`) that sets it.
    #[must_use]
    pub fn define_value(value: f64) -> String {
        value.to_string()
    }
}

impl std::str::FromStr for Vary {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        let (name, range) = s
            .split_once('=')
            .ok_or_else(|| Error::Invalid(format!("expected NAME=FROM:TO, got '{s}'")))?;
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(Error::Invalid(format!(
                "'{name}' is not a default's name (letters, digits and _)"
            )));
        }
        let (a, b) = range.split_once(':').ok_or_else(|| {
            Error::Invalid(format!("expected FROM:TO after '{name}=', got '{range}'"))
        })?;
        let num = |t: &str| {
            t.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    Error::Invalid(format!("'{t}' is not a finite number (in {name}=FROM:TO)"))
                })
        };
        Ok(Vary {
            name: name.to_string(),
            from: num(a)?,
            to: num(b)?,
        })
    }
}

/// The most frames an animation has.
pub const MAX_FRAMES: u32 = 10_000;

/// The most bytes of 8-bit frames an animation holds in memory (2 GiB).
pub const MAX_BYTES: u64 = 1 << 31;

/// Checks, before anything is rendered, that `frames` frames of
/// `width × height` fit in [`MAX_BYTES`] as 8-bit RGB.
///
/// # Errors
/// [`Error::Invalid`] when they do not, or `frames` is 0.
pub fn check_size(width: u32, height: u32, frames: u32) -> Result<()> {
    let bytes = u64::from(width) * u64::from(height) * 3 * u64::from(frames);
    if frames == 0 || bytes > MAX_BYTES {
        return Err(Error::Invalid(format!(
            "{frames} frames of {width}×{height} pixels would take {bytes} bytes as 8-bit RGB; an animation holds 1 to {MAX_BYTES} bytes"
        )));
    }
    Ok(())
}

/// The frame's linear values times `exposure`, sRGB-encoded to 8-bit RGB
/// as [`Image::write_png`] writes them.
#[must_use]
pub fn srgb8(image: &Image, exposure: f64) -> Vec<u8> {
    let scale = exposure as f32;
    image
        .rgb
        .iter()
        .flat_map(|p| p.map(|c| (waveglint::image::srgb_encode(c * scale) * 255.0 + 0.5) as u8))
        .collect()
}

/// Writes `frames` (8-bit RGB, `width × height` each) as an animated PNG
/// that shows each for 1/`fps` s and loops forever.
///
/// # Errors
/// [`Error::Invalid`] when there are no frames, one has the wrong size or
/// `fps` is 0; an error writing the file.
pub fn write_apng(
    path: &Path,
    width: u32,
    height: u32,
    frames: &[Vec<u8>],
    fps: u16,
) -> Result<()> {
    let invalid = |m: String| Error::Invalid(format!("{}: {m}", path.display()));
    let size = width as usize * height as usize * 3;
    if frames.is_empty() || fps == 0 || frames.iter().any(|f| f.len() != size) {
        return Err(invalid(format!(
            "an animation needs 1 or more frames of {width}×{height} RGB and a frame rate above 0"
        )));
    }
    let count = u32::try_from(frames.len()).map_err(|_| invalid("too many frames".into()))?;
    let mut bytes = Vec::new();
    let encode = |bytes: &mut Vec<u8>| -> std::result::Result<(), png::EncodingError> {
        let mut e = png::Encoder::new(bytes, width, height);
        e.set_color(png::ColorType::Rgb);
        e.set_depth(png::BitDepth::Eight);
        e.set_animated(count, 0)?;
        e.set_frame_delay(1, fps)?;
        let mut w = e.write_header()?;
        for f in frames {
            w.write_image_data(f)?;
        }
        w.finish()
    };
    encode(&mut bytes).map_err(|e| invalid(format!("cannot encode the animation: {e}")))?;
    waveglint::atomic::write_atomic(path, &bytes)?;
    Ok(())
}
