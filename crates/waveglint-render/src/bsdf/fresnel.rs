//! A conductor's reflectance F(λ, θ_d): a named metal's table, a given
//! complex IOR, or a perfect mirror, times a colour.

use glam::DVec2;
use num_complex::Complex64;
use waveglint::optics::{conductor_reflectance, Metal};

use crate::scene::xml::Spectrum;
use crate::spectrum::{SampledSpectrum, Upsampler, Wavelengths, MAX_WAVELENGTHS};
use crate::texture::{SpectralTexture, Texture};

/// Where a conductor's η + iκ comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum Ior {
    /// Mitsuba's `material="none"`: reflectance 1 at every angle.
    Perfect,
    /// A metal of [`Metal`], from its published table.
    Metal(Metal),
    /// Given η and κ, each a constant or a spectrum in nm.
    Given { eta: Spectrum, k: Spectrum },
}

/// A conductor's Fresnel term times `specular_reflectance`.
#[derive(Clone, Debug, PartialEq)]
pub struct ConductorFresnel {
    pub ior: Ior,
    pub specular_reflectance: Texture,
}

impl ConductorFresnel {
    /// The complex IOR at λ (µm), or None for a perfect mirror.
    #[must_use]
    pub fn ior_at(&self, wavelength: f64) -> Option<Complex64> {
        match &self.ior {
            Ior::Perfect => None,
            Ior::Metal(m) => Some(m.ior(wavelength)),
            Ior::Given { eta, k } => {
                let nm = wavelength * 1000.0;
                Some(Complex64::new(eta.eval(nm), k.eval(nm)))
            }
        }
    }

    /// The IOR at each of the render's wavelengths and the tint as a
    /// spectrum, so that a path evaluates F without table look-ups.
    #[must_use]
    pub fn prepare(&self, wavelengths: &Wavelengths, up: &Upsampler) -> FresnelSpectrum {
        let mut ior = [None; MAX_WAVELENGTHS];
        for (slot, &l) in ior.iter_mut().zip(wavelengths.values()) {
            *slot = self.ior_at(l);
        }
        FresnelSpectrum {
            ior,
            len: wavelengths.len(),
            tint: self.specular_reflectance.prepare(up),
        }
    }
}

/// F(λ_j, θ_d) at a render's wavelengths.
#[derive(Clone, Debug, PartialEq)]
pub struct FresnelSpectrum {
    ior: [Option<Complex64>; MAX_WAVELENGTHS],
    len: usize,
    tint: SpectralTexture,
}

impl FresnelSpectrum {
    /// `F(λ_j, θ_d) · specular_reflectance(λ_j, uv)` at incidence cosine
    /// `cos_d` (the unpolarised conductor Fresnel equations,
    /// [`conductor_reflectance`]).
    #[must_use]
    pub fn eval(&self, cos_d: f64, uv: DVec2) -> SampledSpectrum {
        let cos_d = cos_d.clamp(0.0, 1.0);
        SampledSpectrum::from_fn(self.len, |j| match self.ior[j] {
            None => 1.0,
            Some(eta) => conductor_reflectance(cos_d, eta),
        }) * self.tint.eval(uv)
    }
}
