//! `roughdielectric`: a microfacet interface between two dielectrics
//! (frosted glass; Walter et al. 2007, "Microfacet Models for Refraction
//! through Rough Surfaces").
//!
//! | parameter              | type          | default        | meaning                                   |
//! |------------------------|---------------|----------------|-------------------------------------------|
//! | distribution           | string        | beckmann       | `beckmann` or `ggx`                       |
//! | alpha                  | float         | 0.1            | roughness α (both axes)                   |
//! | alpha_u, alpha_v       | float         | alpha          | anisotropic roughness along u and v       |
//! | sample_visible         | boolean       | true           | accepted; visible normals are always sampled |
//! | int_ior, ext_ior       | float, string | bk7, air       | as for `dielectric`; they must differ     |
//! | specular_reflectance   | rgb, float    | 1              | a factor on the reflected light           |
//! | specular_transmittance | rgb, float    | 1              | a factor on the refracted light           |
//!
//! With η the relative IOR seen from ω_o's side (int/ext outside, its
//! inverse inside) and h the microfacet normal (upper hemisphere):
//!
//! - reflection (ω_i, ω_o on one side), h ∝ ω_i + ω_o:
//!   `f_r = F(ω_o·h) D(h) G(ω_i, ω_o) / (4 |cosθ_i cosθ_o|)`;
//! - refraction, h ∝ ω_o + η ω_i: Walter's eq. 21 times (η_i/η_t)² = 1/η²
//!   for radiance (as Mitsuba's "radiance" mode),
//!   `f_t = (1 − F) D G |ω_i·h| |ω_o·h| / (|cosθ_i cosθ_o| (ω_o·h + η ω_i·h)²)`.
//!
//! A sample draws h from the normals visible from ω_o (flipped to the upper
//! side), then reflects with probability F and refracts otherwise, so its
//! density is `D_ωo(h) F |∂h/∂ω_i|` (or with 1 − F), `∂h/∂ω_i` being
//! `1/(4 ω_i·h)` or `η² ω_i·h / (ω_o·h + η ω_i·h)²` (Walter eqs. 14, 17).

use glam::DVec3;

use super::fresnel::{dielectric_fresnel, refract};
use super::{reflect, BsdfFlags, BsdfSample, Microfacet, PrepareContext};
use crate::spectrum::SampledSpectrum;

/// A rough dielectric interface.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughDielectric {
    pub microfacet: Microfacet,
    /// int_ior / ext_ior.
    pub eta: f64,
    pub specular_reflectance: DVec3,
    pub specular_transmittance: DVec3,
}

impl RoughDielectric {
    pub(super) fn prepare(&self, ctx: &PrepareContext) -> RoughDielectricBsdf {
        RoughDielectricBsdf {
            m: self.microfacet,
            eta: self.eta,
            reflectance: ctx.upsampler.reflectance(self.specular_reflectance),
            transmittance: ctx.upsampler.reflectance(self.specular_transmittance),
        }
    }
}

/// A rough dielectric at the render's wavelengths.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughDielectricBsdf {
    m: Microfacet,
    eta: f64,
    reflectance: SampledSpectrum,
    transmittance: SampledSpectrum,
}

/// The geometry of a pair of directions: whether it reflects, the relative
/// IOR seen from ω_o's side, and the microfacet normal (upper side).
struct Pair {
    reflect: bool,
    eta: f64,
    h: DVec3,
}

impl RoughDielectricBsdf {
    /// int_ior / ext_ior.
    #[must_use]
    pub fn eta(&self) -> f64 {
        self.eta
    }

    fn pair(&self, wi: DVec3, wo: DVec3) -> Option<Pair> {
        if wo.z == 0.0 || wi.z == 0.0 {
            return None;
        }
        let reflect = wi.z * wo.z > 0.0;
        let eta = if wo.z > 0.0 { self.eta } else { 1.0 / self.eta };
        let h = (wo + wi * if reflect { 1.0 } else { eta }).normalize();
        if !h.is_finite() {
            return None;
        }
        let h = if h.z < 0.0 { -h } else { h };
        // The micro- and macro-surface must agree on each direction's side.
        (wo.dot(h) * wo.z > 0.0 && wi.dot(h) * wi.z > 0.0).then_some(Pair { reflect, eta, h })
    }

    /// f(ω_i, ω_o) per wavelength: f_r or f_t as the sides say.
    #[must_use]
    pub fn eval(&self, wi: DVec3, wo: DVec3) -> SampledSpectrum {
        let Some(Pair { reflect, eta, h }) = self.pair(wi, wo) else {
            return self.reflectance * 0.0;
        };
        let d = self.m.d(h);
        let g = self.m.g1(wi, h) * self.m.g1(wo, h);
        let f = dielectric_fresnel(wo.dot(h), self.eta).r;
        let cos = (wi.z * wo.z).abs();
        if reflect {
            self.reflectance * (f * d * g / (4.0 * cos))
        } else {
            let denom = wo.dot(h) + eta * wi.dot(h);
            let v = (1.0 - f) * d * g * (wi.dot(h) * wo.dot(h)).abs() / (cos * denom * denom);
            self.transmittance * v
        }
    }

    /// ω_i by a normal visible from ω_o, reflected with probability F and
    /// refracted otherwise (`u[0]` chooses, `u[2..]` draw the normal).
    #[must_use]
    pub fn sample(&self, wo: DVec3, u: [f64; 4]) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let up = if wo.z > 0.0 { wo } else { -wo };
        let h = self.m.sample_visible(up, [u[2], u[3]]);
        let fr = dielectric_fresnel(wo.dot(h), self.eta);
        let reflected = u[0] < fr.r;
        let wi = if reflected {
            reflect(wo, h)
        } else {
            refract(wo, h, fr.cos_t, fr.eta_ti)
        };
        // A direction on the side its lobe does not reach is a failed draw.
        if (wi.z * wo.z > 0.0) != reflected || wi.z == 0.0 {
            return None;
        }
        let pdf = self.pdf(wi, wo);
        (pdf > 0.0).then(|| BsdfSample {
            wi,
            f: self.eval(wi, wo),
            pdf,
            flags: if reflected {
                BsdfFlags::GLOSSY
            } else {
                BsdfFlags::GLOSSY | BsdfFlags::TRANSMISSION
            },
        })
    }

    /// `D_ωo(h) · (F or 1 − F) · |∂h/∂ω_i|` per solid angle of ω_i.
    #[must_use]
    pub fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        let Some(Pair { reflect, eta, h }) = self.pair(wi, wo) else {
            return 0.0;
        };
        let up = if wo.z > 0.0 { wo } else { -wo };
        let f = dielectric_fresnel(wo.dot(h), self.eta).r;
        let (choice, jacobian) = if reflect {
            (f, 1.0 / (4.0 * wi.dot(h)))
        } else {
            let denom = wo.dot(h) + eta * wi.dot(h);
            (1.0 - f, eta * eta * wi.dot(h) / (denom * denom))
        };
        self.m.visible_pdf(up, h) * choice * jacobian.abs()
    }
}
