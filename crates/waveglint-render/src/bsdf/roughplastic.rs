//! `roughplastic`: a diffuse base under a rough dielectric coating (Mitsuba
//! 3's `roughplastic`).
//!
//! | parameter            | type          | default              | meaning                                        |
//! |----------------------|---------------|----------------------|------------------------------------------------|
//! | distribution         | string        | beckmann             | `beckmann` or `ggx`                            |
//! | alpha                | float         | 0.1                  | roughness α (isotropic only, as in Mitsuba)    |
//! | sample_visible       | boolean       | true                 | accepted; visible normals are always sampled   |
//! | diffuse_reflectance  | rgb, float    | 0.5                  | the base's albedo ρ                            |
//! | specular_reflectance | rgb, float    | 1                    | a factor on the coating's reflection           |
//! | int_ior, ext_ior     | float, string | polypropylene, air   | as for `plastic`; they must differ             |
//! | nonlinear            | boolean       | false                | as for `plastic`                               |
//!
//! One-sided. `f = f_spec + f_d`:
//!
//! - `f_spec = F(ω_i·h) D(h) G(ω_i, ω_o) / (4 cosθ_i cosθ_o)`, the rough
//!   conductor's microfacet lobe with the dielectric Fresnel term;
//! - `f_d = ρ / (1 − R_int) · T(θ_i) T(θ_o) / (π η²)`, where T(θ) is the
//!   share of light the rough coating transmits at θ (its transmission
//!   lobe's albedo, the Walter et al. refraction lobe of `roughdielectric`
//!   integrated over the visible normals) and `R_int = ∫ 2 μ R(μ, 1/η) dμ`
//!   the share it reflects back of diffuse light from the inside;
//!   `nonlinear` writes `ρ R_int` for `R_int`.
//!
//! T is tabulated at 64 cosines and interpolated linearly, as Mitsuba
//! does; both integrals are midpoint rules over the visible-normal
//! sampler's unit square, and R_int's over μ a midpoint rule too. Mitsuba
//! 3 takes R_int as the mean of `2 μ R(μ)` at 64 evenly spaced μ *including
//! both ends*, about (63/64) of the integral: its R_int is ≈ 1.5 % lower
//! (0.575 against 0.583 for Beckmann α = 0.1, η = 1.49), so its diffuse
//! part is ≈ 2 % darker than this one (1.3 % for GGX α = 0.3), measured by
//! evaluating both at fixed directions. A sample chooses the specular lobe with
//! probability `(1 − T(θ_o)) s / ((1 − T) s + T (1 − s))` (s as for
//! `plastic`), the cosine-weighted hemisphere otherwise; its density is the
//! mixture of both.

use std::f64::consts::FRAC_1_PI;

use glam::DVec3;

use super::fresnel::{dielectric_fresnel, refract};
use super::plastic::{base, specular_share};
use super::{reflect, BsdfFlags, BsdfSample, Microfacet, PrepareContext};
use crate::spectrum::SampledSpectrum;
use crate::warp;

/// Cosines at which T(θ) is tabulated.
const TABLE: usize = 64;
/// Nodes per axis of the visible-normal quadrature.
const NODES: usize = 32;

/// A rough plastic; [`RoughPlastic::new`] integrates its coating's tables.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughPlastic {
    pub microfacet: Microfacet,
    pub diffuse_reflectance: DVec3,
    pub specular_reflectance: DVec3,
    /// int_ior / ext_ior.
    pub eta: f64,
    pub nonlinear: bool,
    /// T(μ_j) at μ_j = j/63.
    transmittance: Vec<f64>,
    /// R_int.
    internal_reflectance: f64,
}

/// `E_{h ~ D_w}[g(h)]`, the mean of `g` over the normals visible from `w`
/// (w.z > 0), by the midpoint rule on the sampler's unit square.
fn visible_mean(m: &Microfacet, w: DVec3, n: usize, g: impl Fn(DVec3) -> f64) -> f64 {
    let mut sum = 0.0;
    for i in 0..n {
        for j in 0..n {
            let u = [(i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64];
            sum += g(m.sample_visible(w, u));
        }
    }
    sum / (n * n) as f64
}

fn direction(mu: f64) -> DVec3 {
    DVec3::new((1.0 - mu * mu).max(0.0).sqrt(), 0.0, mu)
}

/// The share of light from `w` that a rough interface of relative IOR
/// `eta` transmits: `E_h[(1 − F(w·h)) G1(ω_t, h)]`, ω_t refracted.
fn transmittance(m: &Microfacet, w: DVec3, eta: f64) -> f64 {
    visible_mean(m, w, NODES, |h| {
        let fr = dielectric_fresnel(w.dot(h), eta);
        let wt = refract(w, h, fr.cos_t, fr.eta_ti);
        if wt.z * w.z >= 0.0 {
            return 0.0;
        }
        (1.0 - fr.r) * m.g1(wt, h)
    })
}

/// The share it reflects: `E_h[F(w·h) G1(ω_r, h)]`, ω_r reflected.
fn reflectance(m: &Microfacet, w: DVec3, eta: f64) -> f64 {
    visible_mean(m, w, 2 * NODES, |h| {
        let wr = reflect(w, h);
        if wr.z <= 0.0 {
            return 0.0;
        }
        dielectric_fresnel(w.dot(h), eta).r * m.g1(wr, h)
    })
}

impl RoughPlastic {
    /// A rough plastic, with its coating's T(θ) and R_int integrated.
    #[must_use]
    pub fn new(
        microfacet: Microfacet,
        diffuse_reflectance: DVec3,
        specular_reflectance: DVec3,
        eta: f64,
        nonlinear: bool,
    ) -> Self {
        let transmittance = (0..TABLE)
            .map(|j| {
                let mu = (j as f64 / (TABLE - 1) as f64).max(1e-6);
                transmittance(&microfacet, direction(mu), eta)
            })
            .collect();
        let k = TABLE / 2;
        let internal_reflectance = (0..k)
            .map(|j| {
                let mu = (j as f64 + 0.5) / k as f64;
                2.0 * mu * reflectance(&microfacet, direction(mu), 1.0 / eta)
            })
            .sum::<f64>()
            / k as f64;
        Self {
            microfacet,
            diffuse_reflectance,
            specular_reflectance,
            eta,
            nonlinear,
            transmittance,
            internal_reflectance,
        }
    }

    /// T(θ) at cosine `mu`, interpolated in the table.
    #[must_use]
    pub fn transmittance(&self, mu: f64) -> f64 {
        let x = mu.clamp(0.0, 1.0) * (TABLE - 1) as f64;
        let i = (x as usize).min(TABLE - 2);
        let t = x - i as f64;
        self.transmittance[i] * (1.0 - t) + self.transmittance[i + 1] * t
    }

    /// R_int, the coating's diffuse reflectance from the inside.
    #[must_use]
    pub fn internal_reflectance(&self) -> f64 {
        self.internal_reflectance
    }

    pub(super) fn prepare(&self, ctx: &PrepareContext) -> RoughPlasticBsdf<'_> {
        let rho = ctx.upsampler.reflectance(self.diffuse_reflectance);
        RoughPlasticBsdf {
            params: self,
            diffuse: base(rho, self.internal_reflectance, self.nonlinear)
                * (FRAC_1_PI / (self.eta * self.eta)),
            specular: ctx.upsampler.reflectance(self.specular_reflectance),
            share: specular_share(self.diffuse_reflectance, self.specular_reflectance),
        }
    }
}

/// A rough plastic at the render's wavelengths.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughPlasticBsdf<'s> {
    params: &'s RoughPlastic,
    /// `ρ / ((1 − R_int) π η²)` (or its nonlinear form).
    diffuse: SampledSpectrum,
    specular: SampledSpectrum,
    share: f64,
}

impl RoughPlasticBsdf<'_> {
    fn specular_probability(&self, wo: DVec3) -> f64 {
        let t = self.params.transmittance(wo.z);
        super::plastic::choose_specular((1.0 - t) * self.share, t * (1.0 - self.share))
    }

    /// f(ω_i, ω_o) = f_spec + f_d per wavelength.
    #[must_use]
    pub fn eval(&self, wi: DVec3, wo: DVec3) -> SampledSpectrum {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return self.diffuse * 0.0;
        }
        let m = &self.params.microfacet;
        let h = (wi + wo).normalize();
        let f = dielectric_fresnel(wi.dot(h), self.params.eta).r;
        let spec = f * m.d(h) * m.g1(wi, h) * m.g1(wo, h) / (4.0 * wi.z * wo.z);
        let t = self.params.transmittance(wi.z) * self.params.transmittance(wo.z);
        self.specular * spec + self.diffuse * t
    }

    /// ω_i reflected about a visible normal, or cosine-weighted (`u[0]`
    /// chooses, `u[2..]` draw).
    #[must_use]
    pub fn sample(&self, wo: DVec3, u: [f64; 4]) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let (wi, flags) = if u[0] < self.specular_probability(wo) {
            let h = self.params.microfacet.sample_visible(wo, [u[2], u[3]]);
            (reflect(wo, h), BsdfFlags::GLOSSY)
        } else {
            (
                warp::square_to_cosine_hemisphere([u[2], u[3]]),
                BsdfFlags::DIFFUSE,
            )
        };
        if wi.z <= 0.0 {
            return None;
        }
        let pdf = self.pdf(wi, wo);
        (pdf > 0.0).then(|| BsdfSample {
            wi,
            f: self.eval(wi, wo),
            pdf,
            flags,
        })
    }

    /// `p_s D_ωo(h)/(4 ω_o·h) + (1 − p_s) cos θ_i / π`.
    #[must_use]
    pub fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        let ps = self.specular_probability(wo);
        let h = (wi + wo).normalize();
        let spec = self.params.microfacet.visible_pdf(wo, h) / (4.0 * wo.dot(h));
        ps * spec + (1.0 - ps) * warp::cosine_hemisphere_pdf(wi)
    }
}
