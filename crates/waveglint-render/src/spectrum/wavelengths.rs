//! Which wavelengths a render evaluates, and how they become a colour.

use glam::DVec3;
use waveglint::optics::{BinSpacing, SpectralSampling};

use super::{SampledSpectrum, MAX_WAVELENGTHS};
use crate::error::{Error, Result};

/// The wavelengths of a render.
#[derive(Clone, Debug, PartialEq)]
pub enum Wavelengths {
    /// K bins over 0.36–0.83 µm, integrated against CIE 1931 into linear
    /// sRGB (paper §5). By default 8 bins equal in wavenumber
    /// ([`BinSpacing::Wavenumber`]); the paper's are equal in λ.
    Spectral(SpectralSampling),
    /// One wavelength in µm (the paper's middle row of Fig. 12 uses 0.4),
    /// shown as grey: R = G = B = the value at that wavelength.
    Single(f64),
}

impl Default for Wavelengths {
    /// 8 bins equal in wavenumber 1/λ over 0.36–0.83 µm.
    fn default() -> Self {
        Wavelengths::Spectral(
            SpectralSampling::with_spacing(SpectralSampling::DEFAULT_BINS, BinSpacing::Wavenumber)
                .expect("8 bins are valid"),
        )
    }
}

impl Wavelengths {
    /// The wavelengths the render command's flags ask for: one wavelength
    /// (`--wavelength`), else `samples` bins spaced as `spacing`.
    pub fn from_flags(
        wavelength: Option<f64>,
        samples: usize,
        spacing: BinSpacing,
    ) -> Result<Self> {
        Ok(match wavelength {
            Some(l) => Wavelengths::Single(l),
            None => Wavelengths::Spectral(SpectralSampling::with_spacing(samples, spacing)?),
        })
    }

    /// The wavelength (µm) whose diffraction blur sets the width of the
    /// Gaussian-only lobe of `wave` and `glint` surfaces in spectral renders
    /// (docs/rendering.md), and the default roughness of `glint`.
    pub const REFERENCE: f64 = 0.5;

    /// Checks that a path can carry these wavelengths: at most
    /// [`MAX_WAVELENGTHS`] bins, or one wavelength within the visible range
    /// (0.36–0.83 µm, the CIE and metal tables').
    pub fn validate(&self) -> Result<()> {
        match self {
            Wavelengths::Spectral(s) if s.bin_count() > MAX_WAVELENGTHS => {
                Err(Error::Invalid(format!(
                    "{} spectral samples; a render carries at most {MAX_WAVELENGTHS}",
                    s.bin_count()
                )))
            }
            Wavelengths::Single(l)
                if !SpectralSampling::VISIBLE.contains(l) =>
            {
                Err(Error::Invalid(format!(
                    "wavelength {l} µm is outside the visible range {}–{} µm that colours and metals are tabulated over",
                    SpectralSampling::LAMBDA_MIN,
                    SpectralSampling::LAMBDA_MAX
                )))
            }
            _ => Ok(()),
        }
    }

    /// The wavelengths in µm.
    #[must_use]
    pub fn values(&self) -> &[f64] {
        match self {
            Wavelengths::Spectral(s) => s.wavelengths(),
            Wavelengths::Single(l) => std::slice::from_ref(l),
        }
    }

    /// The number of wavelengths.
    #[must_use]
    pub fn len(&self) -> usize {
        self.values().len()
    }

    /// Whether there is no wavelength (never, for a valid render).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.values().is_empty()
    }

    /// The wavelength of the Gaussian-only lobe: the render's own in
    /// single-wavelength mode, [`Wavelengths::REFERENCE`] in spectral mode.
    #[must_use]
    pub fn lobe_wavelength(&self) -> f64 {
        match self {
            Wavelengths::Spectral(_) => Self::REFERENCE,
            Wavelengths::Single(l) => *l,
        }
    }

    /// The colour of a spectrum given at [`Wavelengths::values`].
    #[must_use]
    pub fn to_rgb(&self, values: &[f64]) -> DVec3 {
        match self {
            Wavelengths::Spectral(s) => DVec3::from(s.to_rgb(values)),
            Wavelengths::Single(_) => DVec3::splat(values[0]),
        }
    }

    /// The colour of a path's spectrum.
    #[must_use]
    pub fn rgb(&self, s: &SampledSpectrum) -> DVec3 {
        self.to_rgb(&s.to_f64()[..s.len()])
    }

    /// The spectrum of `f(λ)`, λ in µm, at the render's wavelengths.
    #[must_use]
    pub fn spectrum_of(&self, f: impl Fn(f64) -> f64) -> SampledSpectrum {
        let v = self.values();
        SampledSpectrum::from_fn(v.len(), |i| f(v[i]))
    }

    /// The colour of the spectrum `f(λ)`, λ in µm.
    #[must_use]
    pub fn rgb_of(&self, f: impl Fn(f64) -> f64) -> DVec3 {
        let v: Vec<f64> = self.values().iter().map(|&l| f(l)).collect();
        self.to_rgb(&v)
    }
}
