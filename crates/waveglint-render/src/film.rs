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
        // Each layer as large as its image (an Image made by hand may not be).
        for (image, what) in [(&*self, "image"), (tile, "tile")] {
            let n = image.width as usize * image.height as usize;
            let layers = image.layers.iter().map(|l| (l.name.as_str(), l.rgb.len()));
            if let Some((name, len)) = std::iter::once(("rgb", image.rgb.len()))
                .chain(layers)
                .find(|&(_, len)| len != n)
            {
                return Err(Error::Invalid(format!(
                    "the {what}'s {name} has {len} pixels; a {}×{} {what} has {n}",
                    image.width, image.height
                )));
            }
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
        self.write_exr_with(path, &[])
    }

    /// [`Image::write_exr`] with text attributes in the header (e.g. a
    /// part's, [`crate::parts`]).
    pub fn write_exr_with(&self, path: &Path, attributes: &[(&str, String)]) -> Result<()> {
        use exr::prelude::{
            AnyChannel, AnyChannels, AttributeValue, FlatSamples, Image as ExrImage, SmallVec,
            Text, WritableImage,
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
        let mut image = ExrImage::from_channels(
            (self.width as usize, self.height as usize),
            AnyChannels::sort(channels),
        );
        for (name, value) in attributes {
            image.layer_data.attributes.other.insert(
                Text::from(*name),
                AttributeValue::Text(Text::from(value.as_str())),
            );
        }
        let mut bytes = std::io::Cursor::new(Vec::new());
        image
            .write()
            .to_buffered(&mut bytes)
            .map_err(|e| Error::Invalid(format!("{}: cannot encode EXR: {e}", path.display())))?;
        waveglint::atomic::write_atomic(path, &bytes.into_inner())?;
        Ok(())
    }

    /// Reads an EXR that [`Image::write_exr_with`] wrote: R, G, B and the
    /// layers' `name.R`, `name.G`, `name.B`, with the header's text
    /// attributes.
    pub fn read_exr(path: &Path) -> Result<(Image, Vec<(String, String)>)> {
        use exr::prelude::{read, AttributeValue, ReadChannels, ReadLayers};
        let bad = |e: String| Error::Invalid(format!("{}: cannot read EXR: {e}", path.display()));
        let exr = read()
            .no_deep_data()
            .largest_resolution_level()
            .all_channels()
            .first_valid_layer()
            .all_attributes()
            .from_file(path)
            .map_err(|e| match e {
                exr::error::Error::Io(source) => Error::Io {
                    path: path.to_owned(),
                    source,
                },
                other => bad(other.to_string()),
            })?;
        let layer = &exr.layer_data;
        let (width, height) = (layer.size.width() as u32, layer.size.height() as u32);
        let channel = |name: &str| -> Option<Vec<f32>> {
            let c = layer
                .channel_data
                .list
                .iter()
                .find(|c| c.name.to_string() == name)?;
            Some(c.sample_data.values_as_f32().collect())
        };
        let rgb_of = |prefix: &str| -> Option<Vec<[f32; 3]>> {
            let [r, g, b] = ["R", "G", "B"].map(|s| {
                channel(&if prefix.is_empty() {
                    s.to_string()
                } else {
                    format!("{prefix}.{s}")
                })
            });
            let (r, g, b) = (r?, g?, b?);
            Some((0..r.len()).map(|i| [r[i], g[i], b[i]]).collect())
        };
        let rgb = rgb_of("").ok_or_else(|| bad("it has no R, G, B channels".into()))?;
        let mut names: Vec<String> = layer
            .channel_data
            .list
            .iter()
            .filter_map(|c| c.name.to_string().strip_suffix(".R").map(str::to_string))
            .collect();
        names.sort();
        let layers = names
            .iter()
            .map(|n| {
                rgb_of(n)
                    .map(|rgb| Layer {
                        name: n.clone(),
                        rgb,
                    })
                    .ok_or_else(|| bad(format!("layer {n} lacks a channel")))
            })
            .collect::<Result<Vec<_>>>()?;
        let attributes = layer
            .attributes
            .other
            .iter()
            .filter_map(|(k, v)| match v {
                AttributeValue::Text(t) => Some((k.to_string(), t.to_string())),
                _ => None,
            })
            .collect();
        Ok((
            Image {
                width,
                height,
                rgb,
                layers,
            },
            attributes,
        ))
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A tile whose layer is smaller than its rgb (as Python's `assemble`
    /// could pass) is an error, not a panic; a matching one is copied.
    #[test]
    fn paste_checks_every_layer_of_the_tile() {
        let mut frame = Image::black(4, 2, &["direct"]);
        let mut tile = Image::black(4, 1, &["direct"]);
        tile.rgb = vec![[1.0; 3]; 4];
        let crop = Crop {
            x: 0,
            y: 1,
            width: 4,
            height: 1,
        };
        let mut short = tile.clone();
        short.layers[0].rgb.truncate(1);
        let err = frame.paste(&short, crop).unwrap_err().to_string();
        assert!(err.contains("tile's direct has 1 pixels"), "{err}");
        frame.paste(&tile, crop).unwrap();
        assert_eq!(frame.rgb[4..], [[1.0; 3]; 4]);
    }
}
