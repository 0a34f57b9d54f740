//! Textures: colours and numbers that vary over a surface's (u, v), as
//! Mitsuba 3's `bitmap` and `checkerboard` plugins, or constants.
//!
//! A BSDF parameter that takes a texture ([`crate::bsdf`]'s tables say
//! which) is an `<rgb>`/`<float>` property, a nested `<texture
//! name="reflectance" type="...">`, or a `<ref name="reflectance" id="..."/>`
//! to a top-level `<texture>`. Colours are upsampled to spectra at the
//! render's wavelengths once, when a render prepares its BSDFs: each texel
//! of a bitmap (each distinct colour once), so that a lookup blends four
//! prepared spectra, as Mitsuba's spectral variants do, and whose colour is
//! the blend of the texels' colours, as its RGB variants compute.
//! Numbers (`alpha`) are the luminance of the colour, as Mitsuba's
//! `eval_1`.

pub mod bitmap;
pub mod checkerboard;
mod uv;

pub use bitmap::{Bitmap, BitmapImage, FilterType, WrapMode};
pub use checkerboard::Checkerboard;
pub use uv::UvTransform;

use std::collections::HashMap;

use glam::{DVec2, DVec3};
use rayon::prelude::*;

use crate::spectrum::{SampledSpectrum, Upsampler};

/// The closed set of textures, by their parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum Texture {
    /// The same colour everywhere.
    Constant(DVec3),
    Bitmap(Bitmap),
    Checkerboard(Checkerboard),
}

impl From<DVec3> for Texture {
    fn from(c: DVec3) -> Self {
        Texture::Constant(c)
    }
}

/// Rec. 709 luminance, with Mitsuba's weights.
#[must_use]
pub fn luminance(c: DVec3) -> f64 {
    0.212_671 * c.x + 0.715_160 * c.y + 0.072_169 * c.z
}

impl Texture {
    /// The linear RGB colour at texture coordinates `uv`.
    #[must_use]
    pub fn eval_rgb(&self, uv: DVec2) -> DVec3 {
        match self {
            Texture::Constant(c) => *c,
            Texture::Bitmap(b) => b.eval_rgb(uv),
            Texture::Checkerboard(c) => c.eval_rgb(uv),
        }
    }

    /// The number at `uv`: the colour's luminance (for `checkerboard`, with
    /// its colours swapped, as Mitsuba's `eval_1`).
    #[must_use]
    pub fn eval_1(&self, uv: DVec2) -> f64 {
        match self {
            Texture::Checkerboard(c) => luminance(c.eval_rgb_1(uv)),
            _ => luminance(self.eval_rgb(uv)),
        }
    }

    /// ∇_(u,v) of [`Texture::eval_1`] (Mitsuba's `eval_1_grad`): zero for a
    /// constant, a bitmap's bilinear gradient; None for a checkerboard,
    /// which is not differentiable.
    #[must_use]
    pub fn eval_1_grad(&self, uv: DVec2) -> Option<DVec2> {
        match self {
            Texture::Constant(_) => Some(DVec2::ZERO),
            Texture::Bitmap(b) => Some(b.eval_1_grad(uv)),
            Texture::Checkerboard(_) => None,
        }
    }

    /// The colour when it is the same everywhere.
    #[must_use]
    pub fn constant(&self) -> Option<DVec3> {
        match self {
            Texture::Constant(c) => Some(*c),
            _ => None,
        }
    }

    /// The texture as reflectance spectra at the upsampler's wavelengths.
    #[must_use]
    pub fn prepare(&self, up: &Upsampler) -> SpectralTexture {
        match self {
            Texture::Constant(c) => SpectralTexture::Constant(up.reflectance(*c)),
            Texture::Checkerboard(c) => SpectralTexture::Checkerboard {
                pattern: c.clone(),
                colours: [up.reflectance(c.color0), up.reflectance(c.color1)],
            },
            Texture::Bitmap(b) => {
                let texels = &b.image.rgb;
                // Each distinct colour is fitted once.
                let mut distinct: HashMap<[u32; 3], usize> = HashMap::new();
                let mut colours = Vec::new();
                let index: Vec<usize> = texels
                    .iter()
                    .map(|p| {
                        *distinct.entry(p.map(f32::to_bits)).or_insert_with(|| {
                            colours.push(*p);
                            colours.len() - 1
                        })
                    })
                    .collect();
                let spectra: Vec<SampledSpectrum> = colours
                    .par_iter()
                    .map(|p| up.reflectance(DVec3::new(p[0].into(), p[1].into(), p[2].into())))
                    .collect();
                let n = up.len();
                let values = index
                    .iter()
                    .flat_map(|&i| spectra[i].as_slice().iter().copied())
                    .collect();
                SpectralTexture::Bitmap {
                    bitmap: b.clone(),
                    values,
                    n,
                }
            }
        }
    }
}

/// A colour texture at a render's wavelengths.
#[derive(Clone, Debug, PartialEq)]
pub enum SpectralTexture {
    Constant(SampledSpectrum),
    /// Each texel's spectrum, `n` values a texel, row-major.
    Bitmap {
        bitmap: Bitmap,
        values: Vec<f32>,
        n: usize,
    },
    Checkerboard {
        pattern: Checkerboard,
        colours: [SampledSpectrum; 2],
    },
}

impl SpectralTexture {
    /// The spectrum at texture coordinates `uv`.
    #[must_use]
    pub fn eval(&self, uv: DVec2) -> SampledSpectrum {
        match self {
            SpectralTexture::Constant(s) => *s,
            SpectralTexture::Checkerboard { pattern, colours } => colours[pattern.which(uv)],
            SpectralTexture::Bitmap { bitmap, values, n } => {
                let mut sum = [0.0f64; crate::spectrum::MAX_WAVELENGTHS];
                for (texel, weight) in bitmap.texels(uv) {
                    let s = &values[texel * n..(texel + 1) * n];
                    for (acc, v) in sum.iter_mut().zip(s) {
                        *acc += weight * f64::from(*v);
                    }
                }
                SampledSpectrum::from_fn(*n, |j| sum[j])
            }
        }
    }
}
