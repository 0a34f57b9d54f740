//! `roughconductor`: a microfacet metal (Walter et al. 2007).
//!
//! | parameter            | type            | default  | meaning                                       |
//! |----------------------|-----------------|----------|-----------------------------------------------|
//! | distribution         | string          | beckmann | `beckmann` or `ggx`                           |
//! | alpha                | float, texture  | 0.1      | roughness α (both axes)                       |
//! | alpha_u, alpha_v     | float, texture  | alpha    | anisotropic roughness along u and v           |
//! | sample_visible       | boolean         | true     | accepted; visible normals are always sampled  |
//! | material, eta, k, specular_reflectance | |      | as for `conductor`                            |
//!
//! A textured α is the texture's luminance at the hit's (u, v), at least
//! 10⁻⁴ (Mitsuba's floor).
//!
//! `f_r = F(ω_i·h) D(h) G(ω_i, ω_o) / (4 cosθ_i cosθ_o)` with Smith's
//! separable shadowing-masking G = G1(ω_i) G1(ω_o) ([`Microfacet`]). Sampled
//! by the normals visible from ω_o, so a sample's weight is F G1(ω_i).

use glam::{DVec2, DVec3};

use super::{reflect, BsdfFlags, BsdfSample, FresnelSpectrum, Microfacet, PrepareContext};
use crate::bsdf::fresnel::ConductorFresnel;
use crate::spectrum::SampledSpectrum;
use crate::texture::Texture;

/// A rough conductor.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughConductor {
    /// The distribution, with α where it is constant.
    pub microfacet: Microfacet,
    /// α_u and α_v where a texture gives them.
    pub alpha: Option<[Texture; 2]>,
    pub fresnel: ConductorFresnel,
}

impl RoughConductor {
    pub(super) fn prepare(&self, ctx: &PrepareContext) -> RoughConductorBsdf {
        RoughConductorBsdf {
            m: self.microfacet,
            alpha: self.alpha.clone(),
            fresnel: self.fresnel.prepare(ctx.wavelengths, ctx.upsampler),
        }
    }
}

/// A rough conductor at the render's wavelengths.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughConductorBsdf {
    m: Microfacet,
    alpha: Option<[Texture; 2]>,
    fresnel: FresnelSpectrum,
}

impl RoughConductorBsdf {
    /// The distribution at `uv`.
    fn microfacet(&self, uv: DVec2) -> Microfacet {
        match &self.alpha {
            None => self.m,
            Some([u, v]) => Microfacet {
                alpha_u: u.eval_1(uv).max(1e-4),
                alpha_v: v.eval_1(uv).max(1e-4),
                ..self.m
            },
        }
    }

    /// f_r(ω_i, ω_o) per wavelength at `uv`.
    #[must_use]
    pub fn eval(&self, wi: DVec3, wo: DVec3, uv: DVec2) -> SampledSpectrum {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return self.fresnel.eval(1.0, uv) * 0.0;
        }
        let m = self.microfacet(uv);
        let h = (wi + wo).normalize();
        let f = m.d(h) * m.g1(wi, h) * m.g1(wo, h) / (4.0 * wi.z * wo.z);
        self.fresnel.eval(wi.dot(h), uv) * f
    }

    /// ω_i reflected about a normal visible from ω_o.
    #[must_use]
    pub fn sample(&self, wo: DVec3, uv: DVec2, u: [f64; 2]) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let h = self.microfacet(uv).sample_visible(wo, u);
        let wi = reflect(wo, h);
        if wi.z <= 0.0 {
            return None;
        }
        let pdf = self.pdf(wi, wo, uv);
        (pdf > 0.0).then(|| BsdfSample {
            wi,
            f: self.eval(wi, wo, uv),
            pdf,
            flags: BsdfFlags::GLOSSY,
        })
    }

    /// `D_ωo(h) / (4 ω_o·h)` per solid angle of ω_i.
    #[must_use]
    pub fn pdf(&self, wi: DVec3, wo: DVec3, uv: DVec2) -> f64 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        let h = (wi + wo).normalize();
        let cos = wo.dot(h);
        if cos <= 0.0 {
            return 0.0;
        }
        self.microfacet(uv).visible_pdf(wo, h) / (4.0 * cos)
    }
}
