//! A conductor's reflectance F(λ, θ_d): a named metal's table, a given
//! complex IOR, or a perfect mirror, times a colour.

use glam::DVec3;
use num_complex::Complex64;
use waveglint::optics::{conductor_reflectance, Metal};

use crate::scene::xml::Spectrum;
use crate::spectrum_mode::Wavelengths;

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
    pub specular_reflectance: DVec3,
}

impl ConductorFresnel {
    /// The unpolarised reflectance at incidence cosine `cos_d` and wavelength
    /// λ (µm), before `specular_reflectance`.
    #[must_use]
    pub fn reflectance(&self, cos_d: f64, wavelength: f64) -> f64 {
        match &self.ior {
            Ior::Perfect => 1.0,
            Ior::Metal(m) => m.reflectance(cos_d, wavelength),
            Ior::Given { eta, k } => {
                let nm = wavelength * 1000.0;
                conductor_reflectance(cos_d, Complex64::new(eta.eval(nm), k.eval(nm)))
            }
        }
    }

    /// The colour of `F(λ, θ_d) · weight(λ)` over the render's wavelengths,
    /// times `specular_reflectance`: `weight` carries a wavelength-dependent
    /// BRDF (the wave lobe), or is 1.
    #[must_use]
    pub fn rgb(&self, cos_d: f64, wavelengths: &Wavelengths, weight: &[f64]) -> DVec3 {
        let v: Vec<f64> = wavelengths
            .values()
            .iter()
            .zip(weight)
            .map(|(&l, &w)| w * self.reflectance(cos_d, l))
            .collect();
        wavelengths.to_rgb(&v) * self.specular_reflectance
    }
}
