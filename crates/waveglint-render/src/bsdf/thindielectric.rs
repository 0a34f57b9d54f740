//! `thindielectric`: a thin pane of dielectric (a window), whose two
//! parallel interfaces reflect and pass light without bending it.
//!
//! | parameter              | type          | default        | meaning                                   |
//! |------------------------|---------------|----------------|-------------------------------------------|
//! | int_ior                | float, string | bk7 (1.5046)   | IOR of the pane; a name from [`super::ior`] |
//! | ext_ior                | float, string | air (1.000277) | IOR around it                             |
//! | specular_reflectance   | rgb, float    | 1              | a factor on the reflected light           |
//! | specular_transmittance | rgb, float    | 1              | a factor on the transmitted light         |
//!
//! The light bouncing between the faces sums to the reflectance
//! `R = 2F / (1 + F)` (F the single interface's Fresnel term at the angle
//! of incidence, [`dielectric_fresnel`]) and the transmittance `T = 1 − R`
//! (the geometric series `F + (1−F)² F Σ F^{2k}`; Mitsuba 3's
//! `thindielectric`). The same from both sides. Both lobes are deltas: the
//! mirror direction and straight through (−ω_o); a sample chooses one with
//! probability R or T, so its weight is the colour factor alone.

use glam::DVec3;

use super::fresnel::dielectric_fresnel;
use super::{BsdfFlags, BsdfSample, PrepareContext};
use crate::spectrum::SampledSpectrum;

/// A thin dielectric pane.
#[derive(Clone, Debug, PartialEq)]
pub struct ThinDielectric {
    /// int_ior / ext_ior.
    pub eta: f64,
    pub specular_reflectance: DVec3,
    pub specular_transmittance: DVec3,
}

impl ThinDielectric {
    pub(super) fn prepare(&self, ctx: &PrepareContext) -> ThinDielectricBsdf {
        ThinDielectricBsdf {
            eta: self.eta,
            reflectance: ctx.upsampler.reflectance(self.specular_reflectance),
            transmittance: ctx.upsampler.reflectance(self.specular_transmittance),
        }
    }
}

/// A thin dielectric at the render's wavelengths.
#[derive(Clone, Debug, PartialEq)]
pub struct ThinDielectricBsdf {
    eta: f64,
    reflectance: SampledSpectrum,
    transmittance: SampledSpectrum,
}

impl ThinDielectricBsdf {
    /// Zero: delta lobes have no value at given directions.
    #[must_use]
    pub fn eval(&self) -> SampledSpectrum {
        self.reflectance * 0.0
    }

    /// The pane's reflectance `R = 2F/(1 + F)` at incidence cosine `cos`.
    #[must_use]
    pub fn pane_reflectance(&self, cos: f64) -> f64 {
        let f = dielectric_fresnel(cos.abs(), self.eta).r;
        2.0 * f / (1.0 + f)
    }

    /// The mirror direction with probability R, −ω_o otherwise.
    #[must_use]
    pub fn sample(&self, wo: DVec3, u: f64) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let r = self.pane_reflectance(wo.z);
        if u < r {
            let wi = DVec3::new(-wo.x, -wo.y, wo.z);
            Some(BsdfSample {
                wi,
                f: self.reflectance * (r / wi.z.abs()),
                pdf: r,
                flags: BsdfFlags::DELTA,
            })
        } else {
            let t = 1.0 - r;
            Some(BsdfSample {
                wi: -wo,
                f: self.transmittance * (t / wo.z.abs()),
                pdf: t,
                flags: BsdfFlags::DELTA | BsdfFlags::TRANSMISSION | BsdfFlags::NULL,
            })
        }
    }
}
