//! The `hdrfilm` sensor film, crops of it, and rendered images.

use std::path::Path;

use crate::error::{Error, Result};

/// The film: the full frame's size in pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Film {
    pub width: u32,
    pub height: u32,
}

/// A rectangle of the film's pixels: columns x..x+width, rows y..y+height.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Crop {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

impl Film {
    /// The whole frame as a crop.
    #[must_use]
    pub fn full(&self) -> Crop {
        Crop {
            x: 0,
            y: 0,
            width: self.width,
            height: self.height,
        }
    }

    /// Checks that `crop` is non-empty and lies inside the frame.
    pub fn check(&self, crop: Crop) -> Result<()> {
        let inside = u64::from(crop.x) + u64::from(crop.width) <= u64::from(self.width)
            && u64::from(crop.y) + u64::from(crop.height) <= u64::from(self.height);
        if crop.width == 0 || crop.height == 0 || !inside {
            return Err(Error::Invalid(format!(
                "crop {},{},{},{} is not a non-empty region of the {}×{} frame",
                crop.x, crop.y, crop.width, crop.height, self.width, self.height
            )));
        }
        Ok(())
    }
}

/// A rendered region: linear sRGB, row-major from the top-left corner.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<[f32; 3]>,
}

impl Image {
    /// The pixel at column x, row y.
    #[must_use]
    pub fn at(&self, x: u32, y: u32) -> [f32; 3] {
        self.rgb[(y * self.width + x) as usize]
    }

    /// Copies `tile`, rendered for `crop`, into this image at the crop's place
    /// (to reassemble a frame rendered in pieces).
    pub fn paste(&mut self, tile: &Image, crop: Crop) -> Result<()> {
        let fits = crop.width == tile.width
            && crop.height == tile.height
            && crop.x + crop.width <= self.width
            && crop.y + crop.height <= self.height;
        if !fits {
            return Err(Error::Invalid(format!(
                "a {}×{} tile does not fit at {},{} in a {}×{} image",
                tile.width, tile.height, crop.x, crop.y, self.width, self.height
            )));
        }
        for row in 0..tile.height {
            let src = (row * tile.width) as usize;
            let dst = ((crop.y + row) * self.width + crop.x) as usize;
            self.rgb[dst..dst + tile.width as usize]
                .copy_from_slice(&tile.rgb[src..src + tile.width as usize]);
        }
        Ok(())
    }

    /// Writes linear RGB as a float EXR, atomically.
    pub fn write_exr(&self, path: &Path) -> Result<()> {
        waveglint::image::write_rgb_exr(
            path,
            self.width as usize,
            self.height as usize,
            &self.rgb,
        )?;
        Ok(())
    }

    /// Writes an sRGB-encoded 8-bit PNG of the linear values times
    /// `exposure`, atomically.
    pub fn write_png(&self, path: &Path, exposure: f64) -> Result<()> {
        let scale = exposure as f32;
        let scaled: Vec<[f32; 3]> = self.rgb.iter().map(|p| p.map(|c| c * scale)).collect();
        waveglint::image::write_srgb_png(path, self.width as usize, self.height as usize, &scaled)?;
        Ok(())
    }
}
