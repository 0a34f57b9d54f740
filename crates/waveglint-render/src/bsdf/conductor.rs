//! `conductor`: a smooth metal, a perfect mirror scaled by Fresnel.
//!
//! | parameter            | type             | default | meaning                                           |
//! |----------------------|------------------|---------|---------------------------------------------------|
//! | material             | string           | none    | Al, Ag, Au, Cu, Fe (published tables) or none (F = 1) |
//! | eta, k               | float, spectrum, rgb | —   | complex IOR η + iκ instead of `material` (an rgb: [`Ior::Rgb`]) |
//! | specular_reflectance | rgb, float, texture | 1    | a factor on F                                     |
//!
//! Its BRDF is a Dirac delta: it has no value for a given pair of
//! directions, so point lights, which are deltas too, never reach the camera
//! through it (black in a direct-light render, by physics); paths find
//! other light through it by sampling its mirror direction.

use glam::{DVec2, DVec3};

#[cfg(doc)]
use super::Ior;

use super::{BsdfFlags, BsdfSample, FresnelSpectrum, PrepareContext};
use crate::bsdf::fresnel::ConductorFresnel;
use crate::spectrum::SampledSpectrum;

/// A smooth conductor.
#[derive(Clone, Debug, PartialEq)]
pub struct Conductor {
    pub fresnel: ConductorFresnel,
}

impl Conductor {
    pub(super) fn prepare(&self, ctx: &PrepareContext) -> ConductorBsdf {
        ConductorBsdf {
            fresnel: self.fresnel.prepare(ctx.wavelengths, ctx.upsampler),
        }
    }
}

/// A smooth conductor at the render's wavelengths.
#[derive(Clone, Debug, PartialEq)]
pub struct ConductorBsdf {
    fresnel: FresnelSpectrum,
}

impl ConductorBsdf {
    /// Zero: a delta lobe has no value at given directions.
    #[must_use]
    pub fn eval(&self, uv: DVec2) -> SampledSpectrum {
        self.fresnel.eval(1.0, uv) * 0.0
    }

    /// The mirror direction, with weight F(θ_o).
    #[must_use]
    pub fn sample(&self, wo: DVec3, uv: DVec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let wi = DVec3::new(-wo.x, -wo.y, wo.z);
        Some(BsdfSample {
            wi,
            f: self.fresnel.eval(wo.z, uv) / wi.z,
            pdf: 1.0,
            flags: BsdfFlags::DELTA,
        })
    }
}
