//! `diffuse`: the Lambertian BSDF.
//!
//! | parameter   | type       | default | meaning                  |
//! |-------------|------------|---------|--------------------------|
//! | reflectance | rgb, float, texture | 0.5 | albedo ρ; f_r = ρ/π      |
//!
//! Sampled by the cosine-weighted hemisphere, so a sample's weight is ρ.

use std::f64::consts::FRAC_1_PI;

use glam::{DVec2, DVec3};

use super::{BsdfFlags, BsdfSample, PrepareContext};
use crate::spectrum::SampledSpectrum;
use crate::texture::{SpectralTexture, Texture};
use crate::warp;

/// A Lambertian reflector of albedo ρ (per channel).
#[derive(Clone, Debug, PartialEq)]
pub struct Diffuse {
    pub reflectance: Texture,
}

impl Diffuse {
    pub(super) fn prepare(&self, ctx: &PrepareContext) -> DiffuseBsdf {
        DiffuseBsdf {
            reflectance: self.reflectance.prepare(ctx.upsampler),
        }
    }
}

/// A diffuse BSDF at the render's wavelengths.
#[derive(Clone, Debug, PartialEq)]
pub struct DiffuseBsdf {
    /// ρ(λ) over (u, v).
    reflectance: SpectralTexture,
}

impl DiffuseBsdf {
    /// f_r = ρ(uv)/π for directions above the surface (local z > 0).
    #[must_use]
    pub fn eval(&self, wi: DVec3, wo: DVec3, uv: DVec2) -> SampledSpectrum {
        let f = self.reflectance.eval(uv) * FRAC_1_PI;
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return f * 0.0;
        }
        f
    }

    /// ω_i from the cosine-weighted hemisphere.
    #[must_use]
    pub fn sample(&self, wo: DVec3, uv: DVec2, u: [f64; 2]) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let wi = warp::square_to_cosine_hemisphere(u);
        let pdf = warp::cosine_hemisphere_pdf(wi);
        (pdf > 0.0).then_some(BsdfSample {
            wi,
            f: self.reflectance.eval(uv) * FRAC_1_PI,
            pdf,
            flags: BsdfFlags::DIFFUSE,
        })
    }

    /// cos θ_i / π above the surface.
    #[must_use]
    pub fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wo.z <= 0.0 {
            return 0.0;
        }
        warp::cosine_hemisphere_pdf(wi)
    }
}
