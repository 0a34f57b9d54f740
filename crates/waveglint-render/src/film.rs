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
        if crop.width == 0 || crop.height == 0 {
            return Err(Error::Invalid(format!(
                "the crop is {}×{} pixels; it needs at least one",
                crop.width, crop.height
            )));
        }
        let right = u64::from(crop.x) + u64::from(crop.width);
        let bottom = u64::from(crop.y) + u64::from(crop.height);
        if right > u64::from(self.width) || bottom > u64::from(self.height) {
            return Err(Error::Invalid(format!(
                "the crop reaches column {right} and row {bottom}, past the {}×{} frame",
                self.width, self.height
            )));
        }
        Ok(())
    }
}

/// A rendered region: linear sRGB, row-major from the top-left corner, and
/// named layers of the same size (the components a frame is the sum of).
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<[f32; 3]>,
    pub layers: Vec<Layer>,
}

/// A named RGB layer of an [`Image`], written to EXR as channels
/// `name.R`, `name.G`, `name.B`.
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    pub name: String,
    pub rgb: Vec<[f32; 3]>,
}

impl Image {
    /// The pixel at column x, row y.
    #[must_use]
    pub fn at(&self, x: u32, y: u32) -> [f32; 3] {
        self.rgb[(y * self.width + x) as usize]
    }

    /// A black image of `width × height` with the layers of `names`.
    #[must_use]
    pub fn black(width: u32, height: u32, names: &[&str]) -> Self {
        let n = (width as usize) * (height as usize);
        Self {
            width,
            height,
            rgb: vec![[0.0; 3]; n],
            layers: names
                .iter()
                .map(|name| Layer {
                    name: (*name).to_string(),
                    rgb: vec![[0.0; 3]; n],
                })
                .collect(),
        }
    }

    /// The layer called `name`.
    #[must_use]
    pub fn layer(&self, name: &str) -> Option<&Layer> {
        self.layers.iter().find(|l| l.name == name)
    }

    /// Copies `tile`, rendered for `crop`, into this image at the crop's place
    /// (to reassemble a frame rendered in pieces), layers included.
    pub fn paste(&mut self, tile: &Image, crop: Crop) -> Result<()> {
        let same_layers = tile.layers.len() == self.layers.len()
            && tile
                .layers
                .iter()
                .zip(&self.layers)
                .all(|(a, b)| a.name == b.name);
        let fits = crop.width == tile.width
            && crop.height == tile.height
            && crop.x + crop.width <= self.width
            && crop.y + crop.height <= self.height;
        if !fits || !same_layers {
            return Err(Error::Invalid(format!(
                "a {}×{} tile does not fit at {},{} in a {}×{} image with the same layers",
                tile.width, tile.height, crop.x, crop.y, self.width, self.height
            )));
        }
        let copy = |dst_px: &mut [[f32; 3]], src_px: &[[f32; 3]]| {
            for row in 0..tile.height {
                let src = (row * tile.width) as usize;
                let dst = ((crop.y + row) * self.width + crop.x) as usize;
                dst_px[dst..dst + tile.width as usize]
                    .copy_from_slice(&src_px[src..src + tile.width as usize]);
            }
        };
        copy(&mut self.rgb, &tile.rgb);
        for (d, s) in self.layers.iter_mut().zip(&tile.layers) {
            copy(&mut d.rgb, &s.rgb);
        }
        Ok(())
    }

    /// Writes the sum as R, G, B and each layer as `name.R`, `name.G`,
    /// `name.B`, float32, in one EXR, atomically.
    pub fn write_exr(&self, path: &Path) -> Result<()> {
        use exr::prelude::{
            AnyChannel, AnyChannels, FlatSamples, Image as ExrImage, SmallVec, WritableImage,
        };
        let mut channels: SmallVec<[AnyChannel<FlatSamples>; 4]> = SmallVec::new();
        let mut push = |name: String, px: &[[f32; 3]]| {
            for (c, suffix) in ["R", "G", "B"].iter().enumerate() {
                let values: Vec<f32> = px.iter().map(|p| p[c]).collect();
                let full = if name.is_empty() {
                    (*suffix).to_string()
                } else {
                    format!("{name}.{suffix}")
                };
                channels.push(AnyChannel::new(full.as_str(), FlatSamples::F32(values)));
            }
        };
        push(String::new(), &self.rgb);
        for l in &self.layers {
            push(l.name.clone(), &l.rgb);
        }
        let image = ExrImage::from_channels(
            (self.width as usize, self.height as usize),
            AnyChannels::sort(channels),
        );
        let mut bytes = std::io::Cursor::new(Vec::new());
        image
            .write()
            .to_buffered(&mut bytes)
            .map_err(|e| Error::Invalid(format!("{}: cannot encode EXR: {e}", path.display())))?;
        waveglint::atomic::write_atomic(path, &bytes.into_inner())?;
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
