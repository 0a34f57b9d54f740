//! `roughconductor`: a microfacet metal (Walter et al. 2007).
//!
//! | parameter            | type            | default  | meaning                                       |
//! |----------------------|-----------------|----------|-----------------------------------------------|
//! | distribution         | string          | beckmann | `beckmann` or `ggx`                           |
//! | alpha                | float           | 0.1      | roughness α (both axes)                       |
//! | alpha_u, alpha_v     | float           | alpha    | anisotropic roughness along u and v           |
//! | sample_visible       | boolean         | true     | accepted; visible normals are always sampled  |
//! | material, eta, k, specular_reflectance | |      | as for `conductor`                            |
//!
//! `f_r = F(ω_i·h) D(h) G(ω_i, ω_o) / (4 cosθ_i cosθ_o)` with Smith's
//! separable shadowing-masking G = G1(ω_i) G1(ω_o) ([`Microfacet`]). Sampled
//! by the normals visible from ω_o, so a sample's weight is F G1(ω_i).

use glam::DVec3;

use super::{reflect, BsdfFlags, BsdfSample, FresnelSpectrum, Microfacet, PrepareContext};
use crate::bsdf::fresnel::ConductorFresnel;
use crate::spectrum::SampledSpectrum;

/// A rough conductor.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughConductor {
    pub microfacet: Microfacet,
    pub fresnel: ConductorFresnel,
}

impl RoughConductor {
    pub(super) fn prepare(&self, ctx: &PrepareContext) -> RoughConductorBsdf {
        RoughConductorBsdf {
            m: self.microfacet,
            fresnel: self.fresnel.prepare(ctx.wavelengths, ctx.upsampler),
        }
    }
}

/// A rough conductor at the render's wavelengths.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughConductorBsdf {
    m: Microfacet,
    fresnel: FresnelSpectrum,
}

impl RoughConductorBsdf {
    /// f_r(ω_i, ω_o) per wavelength.
    #[must_use]
    pub fn eval(&self, wi: DVec3, wo: DVec3) -> SampledSpectrum {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return self.fresnel.eval(1.0) * 0.0;
        }
        let h = (wi + wo).normalize();
        let f = self.m.d(h) * self.m.g1(wi, h) * self.m.g1(wo, h) / (4.0 * wi.z * wo.z);
        self.fresnel.eval(wi.dot(h)) * f
    }

    /// ω_i reflected about a normal visible from ω_o.
    #[must_use]
    pub fn sample(&self, wo: DVec3, u: [f64; 2]) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let h = self.m.sample_visible(wo, u);
        let wi = reflect(wo, h);
        if wi.z <= 0.0 {
            return None;
        }
        let pdf = self.pdf(wi, wo);
        (pdf > 0.0).then(|| BsdfSample {
            wi,
            f: self.eval(wi, wo),
            pdf,
            flags: BsdfFlags::GLOSSY,
        })
    }

    /// `D_ωo(h) / (4 ω_o·h)` per solid angle of ω_i.
    #[must_use]
    pub fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        let h = (wi + wo).normalize();
        let cos = wo.dot(h);
        if cos <= 0.0 {
            return 0.0;
        }
        self.m.visible_pdf(wo, h) / (4.0 * cos)
    }
}
