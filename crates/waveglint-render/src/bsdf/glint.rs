//! `glint`: geometric optics on a heightfield (the patch-NDF of Yan et al.
//! 2016), the comparison of the paper's bottom row in Fig. 12.
//!
//! | parameter            | type            | default  | meaning                                                     |
//! |----------------------|-----------------|----------|-------------------------------------------------------------|
//! | heightfield, filename, texel, vertical_scale, uv_scale | | | as for `wave`                                 |
//! | coherence            | float           | 10       | σ_c in µm: the footprint is σ_c/√2, as the wave lobe's      |
//! | roughness            | float           | λ/(4√2πσ_c) | σ_r, the intrinsic roughness in slope units (λ = 0.5 µm, or the render's single λ) |
//! | material, eta, k, specular_reflectance | |         | as for `wave`                                               |
//!
//! `f = D_P(ω_h) F(λ, θ_d) / (4 cosθ_i cosθ_o)` with D_P the patch-NDF of the
//! footprint at the hit point.

use glam::{DVec2, DVec3};
use waveglint::geometric::{GeometricBrdf, GeometricSettings};
use waveglint::Heightfield;

use crate::bsdf::fresnel::ConductorFresnel;
use crate::bsdf::microgeometry::Microgeometry;
use crate::bsdf::wave::{cos_d, direction, MIN_COSINE};
use crate::error::Result;
use crate::spectrum_mode::Wavelengths;

/// The wavelength (µm) whose diffraction blur sets the default roughness in
/// spectral renders.
pub const REFERENCE_WAVELENGTH: f64 = 0.5;

/// The geometric-optics BSDF of one heightfield.
#[derive(Clone, Debug, PartialEq)]
pub struct Glint {
    pub micro: Microgeometry,
    /// σ_c in µm.
    pub coherence: f64,
    /// σ_r; `None` for the wave lobe's own blur at the render's wavelength.
    pub roughness: Option<f64>,
    pub fresnel: ConductorFresnel,
}

impl Glint {
    /// Fits the position-normal elements of `hf` and their hierarchy.
    pub fn prepare<'a>(
        &self,
        hf: &'a Heightfield,
        wavelengths: &Wavelengths,
    ) -> Result<GeometricBrdf<'a>> {
        let lambda = match wavelengths {
            Wavelengths::Single(l) => *l,
            Wavelengths::Spectral(_) => REFERENCE_WAVELENGTH,
        };
        let mut settings = GeometricSettings::matching_wave(self.coherence, lambda);
        if let Some(r) = self.roughness {
            settings.roughness = r;
        }
        Ok(GeometricBrdf::new(hf, settings)?)
    }

    /// `f(ω_i, ω_o) F(λ, θ_d)` at texture coordinates `uv`, in linear sRGB.
    #[must_use]
    pub fn eval(
        &self,
        brdf: &GeometricBrdf,
        wavelengths: &Wavelengths,
        wi: DVec3,
        wo: DVec3,
        uv: DVec2,
    ) -> DVec3 {
        if wi.z <= MIN_COSINE || wo.z <= MIN_COSINE {
            return DVec3::ZERO;
        }
        let center = self.micro.center(uv, brdf.heightfield());
        let f = brdf.eval(center, direction(wi), direction(wo));
        if !f.is_finite() || f <= 0.0 {
            return DVec3::ZERO;
        }
        let f = vec![f; wavelengths.values().len()];
        self.fresnel.rgb(cos_d(wi, wo), wavelengths, &f)
    }
}
