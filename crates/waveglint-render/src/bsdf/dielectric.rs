//! `dielectric`: a smooth interface between two dielectrics (glass, water),
//! which reflects and refracts.
//!
//! | parameter              | type          | default        | meaning                                   |
//! |------------------------|---------------|----------------|-------------------------------------------|
//! | int_ior                | float, string | bk7 (1.5046)   | IOR inside (the side the normal points away from); a name from [`super::ior`] |
//! | ext_ior                | float, string | air (1.000277) | IOR outside                               |
//! | specular_reflectance   | rgb, float    | 1              | a factor on the reflected light (not physical) |
//! | specular_transmittance | rgb, float    | 1              | a factor on the refracted light (not physical) |
//!
//! Seen from both sides: from the inside the relative IOR η = int/ext
//! inverts. Both lobes are Dirac deltas. A sample chooses reflection with
//! probability F (the dielectric Fresnel term, [`dielectric_fresnel`]) and
//! refraction otherwise, so its weight is the colour factor alone, times
//! (η_i/η_t)² on refraction: radiance, not importance, is transported, and
//! crosses the interface compressed in solid angle (Veach 1997, §5.2), as
//! Mitsuba 3 weights its samples.

use glam::DVec3;

use super::fresnel::{dielectric_fresnel, refract};
use super::{BsdfFlags, BsdfSample, PrepareContext};
use crate::spectrum::SampledSpectrum;

/// A smooth dielectric interface.
#[derive(Clone, Debug, PartialEq)]
pub struct Dielectric {
    /// int_ior / ext_ior.
    pub eta: f64,
    pub specular_reflectance: DVec3,
    pub specular_transmittance: DVec3,
}

impl Dielectric {
    pub(super) fn prepare(&self, ctx: &PrepareContext) -> DielectricBsdf {
        DielectricBsdf {
            eta: self.eta,
            reflectance: ctx.upsampler.reflectance(self.specular_reflectance),
            transmittance: ctx.upsampler.reflectance(self.specular_transmittance),
        }
    }
}

/// A smooth dielectric at the render's wavelengths.
#[derive(Clone, Debug, PartialEq)]
pub struct DielectricBsdf {
    eta: f64,
    reflectance: SampledSpectrum,
    transmittance: SampledSpectrum,
}

impl DielectricBsdf {
    /// int_ior / ext_ior.
    #[must_use]
    pub fn eta(&self) -> f64 {
        self.eta
    }

    /// Zero: delta lobes have no value at given directions.
    #[must_use]
    pub fn eval(&self) -> SampledSpectrum {
        self.reflectance * 0.0
    }

    /// The mirror direction with probability F, the refracted one otherwise
    /// (`u` uniform in [0, 1)).
    #[must_use]
    pub fn sample(&self, wo: DVec3, u: f64) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let fr = dielectric_fresnel(wo.z, self.eta);
        if u < fr.r {
            let wi = DVec3::new(-wo.x, -wo.y, wo.z);
            Some(BsdfSample {
                wi,
                f: self.reflectance * (fr.r / wi.z.abs()),
                pdf: fr.r,
                flags: BsdfFlags::DELTA,
            })
        } else {
            let t = 1.0 - fr.r;
            let wi = refract(wo, DVec3::Z, fr.cos_t, fr.eta_ti);
            Some(BsdfSample {
                wi,
                f: self.transmittance * (t * fr.eta_ti * fr.eta_ti / wi.z.abs()),
                pdf: t,
                flags: BsdfFlags::DELTA | BsdfFlags::TRANSMISSION,
            })
        }
    }
}
