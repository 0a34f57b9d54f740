//! Which wavelengths a render evaluates, and how they become a colour.

use glam::DVec3;
use waveglint::optics::{BinSpacing, SpectralSampling};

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
    /// The wavelengths in µm.
    #[must_use]
    pub fn values(&self) -> &[f64] {
        match self {
            Wavelengths::Spectral(s) => s.wavelengths(),
            Wavelengths::Single(l) => std::slice::from_ref(l),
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

    /// The colour of the spectrum `f(λ)`, λ in µm.
    #[must_use]
    pub fn rgb_of(&self, f: impl Fn(f64) -> f64) -> DVec3 {
        let v: Vec<f64> = self.values().iter().map(|&l| f(l)).collect();
        self.to_rgb(&v)
    }
}
