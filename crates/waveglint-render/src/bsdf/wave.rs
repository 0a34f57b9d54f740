//! `wave`: the wave-optics BRDF of a heightfield (the paper's method).
//!
//! | parameter            | type            | default  | meaning                                                   |
//! |----------------------|-----------------|----------|-----------------------------------------------------------|
//! | (nested) heightfield | `<heightfield>` | —        | the surface, generated at load (see [`crate::scene::heightfield`]) |
//! | filename             | string          | —        | or: a heightfield file (EXR, 16-bit PNG, .npy), heights in µm |
//! | texel                | float           | file's, or 1 | µm per texel                                          |
//! | vertical_scale       | float           | 1        | µm per unit of a 16-bit PNG's [0, 1] values               |
//! | uv_scale             | float           | 10000    | µm of surface per unit of uv                              |
//! | model                | string          | rohs     | ohs, ghs, rohs, rghs, kirchhoff                           |
//! | coherence            | float           | 10       | σ_c, the coherence kernel's standard deviation, in µm     |
//! | subdivide            | integer         | 1        | n×n Gabor kernels per texel (paper Fig. 7)                |
//! | material             | string          | Al       | Al, Ag, Au, Cu, Fe or none                                |
//! | eta, k               | float, spectrum | —        | complex IOR instead of `material`                         |
//! | specular_reflectance | rgb, float      | 1        | a factor on F                                             |
//!
//! Each camera sample is one coherence-area query at the hit point's µm
//! coordinates: `f_r(λ) F(λ, θ_d)` at every wavelength of the render.

use glam::{DVec2, DVec3};
use waveglint::optics::Direction;
use waveglint::wave::{Optics, WaveBrdf, WaveSettings};
use waveglint::Heightfield;

use crate::bsdf::fresnel::ConductorFresnel;
use crate::bsdf::microgeometry::Microgeometry;
use crate::error::Result;
use crate::spectrum_mode::Wavelengths;

/// Directions this close to the horizon reflect nothing (the models' c_i,
/// c_o factors vanish there anyway).
pub const MIN_COSINE: f64 = 1e-4;

/// The wave BSDF of one heightfield.
#[derive(Clone, Debug, PartialEq)]
pub struct Wave {
    pub micro: Microgeometry,
    pub settings: WaveSettings,
    pub subdivide: usize,
    pub fresnel: ConductorFresnel,
}

impl Wave {
    /// Builds the pruning hierarchy over `hf`, the heightfield of `self.micro`,
    /// and the per-texel phase tables of the render's `wavelengths`
    /// ([`WaveBrdf::with_wavelengths`]: OHS and R-OHS, within its memory
    /// budget), which every query of the render then uses.
    pub fn prepare<'a>(&self, hf: &'a Heightfield, wavelengths: &[f64]) -> Result<WaveBrdf<'a>> {
        Ok(WaveBrdf::subdivided(hf, self.settings, self.subdivide)?.with_wavelengths(wavelengths))
    }

    /// `f_r(ω_i, ω_o; λ) F(λ, θ_d)` at texture coordinates `uv`, in linear
    /// sRGB; ω_i and ω_o are unit vectors in the local frame.
    #[must_use]
    pub fn eval(
        &self,
        brdf: &WaveBrdf,
        wavelengths: &Wavelengths,
        wi: DVec3,
        wo: DVec3,
        uv: DVec2,
    ) -> DVec3 {
        if wi.z <= MIN_COSINE || wo.z <= MIN_COSINE {
            return DVec3::ZERO;
        }
        let center = self.micro.center(uv, brdf.heightfield());
        let f = brdf
            .eval_spectral(
                Optics::Wave,
                center,
                direction(wi),
                direction(wo),
                wavelengths.values(),
            )
            .unwrap_or_default();
        if f.is_empty() {
            return DVec3::ZERO;
        }
        self.fresnel.rgb(cos_d(wi, wo), wavelengths, &f)
    }
}

/// A local unit vector as the library's [`Direction`].
pub(crate) fn direction(w: DVec3) -> Direction {
    Direction {
        x: w.x,
        y: w.y,
        z: w.z,
    }
}

/// cos θ_d, between ω_i and the half vector (PHYSICS.md: Fresnel's angle).
pub(crate) fn cos_d(wi: DVec3, wo: DVec3) -> f64 {
    wi.dot((wi + wo).normalize()).clamp(0.0, 1.0)
}
