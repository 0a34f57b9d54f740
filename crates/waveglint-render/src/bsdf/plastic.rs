//! `plastic`: a diffuse base under a smooth dielectric coating (Mitsuba 3's
//! `plastic`, after Weidlich and Wilkie 2007's layering).
//!
//! | parameter            | type          | default                 | meaning                                        |
//! |----------------------|---------------|-------------------------|------------------------------------------------|
//! | diffuse_reflectance  | rgb, float    | 0.5                     | the base's albedo ρ                            |
//! | specular_reflectance | rgb, float    | 1                       | a factor on the coating's reflection           |
//! | int_ior              | float, string | polypropylene (1.49)    | the coating's IOR; a name from [`super::ior`]  |
//! | ext_ior              | float, string | air (1.000277)          | IOR outside                                    |
//! | nonlinear            | boolean       | false                   | account for the colour shift of light bounced inside the coating |
//!
//! One-sided. The coating reflects a Dirac delta of weight F(θ_o) (the
//! dielectric Fresnel term, [`dielectric_fresnel`]); what it transmits
//! scatters off the base and out again:
//!
//! `f_d = ρ / (1 − F_dr,int) · (1 − F(θ_i)) (1 − F(θ_o)) / (π η²)`,
//!
//! with `F_dr,int` the coating's diffuse reflectance from the inside
//! ([`diffuse_fresnel_reflectance`] at 1/η), which sums the light reflected
//! back to the base; `nonlinear` writes `ρ F_dr,int` for `F_dr,int`, so that
//! the colour saturates as light bounces. A sample chooses the specular lobe
//! with probability `F s / (F s + (1 − F)(1 − s))`, s the specular colour's
//! share `mean(specular) / (mean(diffuse) + mean(specular))`, and the
//! cosine-weighted hemisphere otherwise.

use std::f64::consts::FRAC_1_PI;

use glam::DVec3;

use super::fresnel::{dielectric_fresnel, diffuse_fresnel_reflectance};
use super::{BsdfFlags, BsdfSample, PrepareContext};
use crate::spectrum::SampledSpectrum;
use crate::warp;

/// A smooth plastic.
#[derive(Clone, Debug, PartialEq)]
pub struct Plastic {
    pub diffuse_reflectance: DVec3,
    pub specular_reflectance: DVec3,
    /// int_ior / ext_ior.
    pub eta: f64,
    pub nonlinear: bool,
}

/// The diffuse base's factor `ρ / (1 − F_dr)` or, nonlinear, `ρ / (1 − ρ F_dr)`.
pub(super) fn base(rho: SampledSpectrum, fdr: f64, nonlinear: bool) -> SampledSpectrum {
    rho.map(|r| r / (1.0 - if nonlinear { r * fdr } else { fdr }))
}

/// The specular colour's share of the two lobes' mean colours.
pub(super) fn specular_share(diffuse: DVec3, specular: DVec3) -> f64 {
    let (d, s) = (diffuse.element_sum() / 3.0, specular.element_sum() / 3.0);
    if d + s > 0.0 {
        s / (d + s)
    } else {
        0.5
    }
}

impl Plastic {
    pub(super) fn prepare(&self, ctx: &PrepareContext) -> PlasticBsdf {
        let rho = ctx.upsampler.reflectance(self.diffuse_reflectance);
        PlasticBsdf {
            eta: self.eta,
            diffuse: base(
                rho,
                diffuse_fresnel_reflectance(1.0 / self.eta),
                self.nonlinear,
            ) * (FRAC_1_PI / (self.eta * self.eta)),
            specular: ctx.upsampler.reflectance(self.specular_reflectance),
            share: specular_share(self.diffuse_reflectance, self.specular_reflectance),
        }
    }
}

/// A smooth plastic at the render's wavelengths.
#[derive(Clone, Debug, PartialEq)]
pub struct PlasticBsdf {
    eta: f64,
    /// `ρ / ((1 − F_dr) π η²)` (or its nonlinear form).
    diffuse: SampledSpectrum,
    specular: SampledSpectrum,
    share: f64,
}

impl PlasticBsdf {
    fn fresnel(&self, cos: f64) -> f64 {
        dielectric_fresnel(cos, self.eta).r
    }

    /// The probability of choosing the specular lobe, at F(θ_o) = `f`.
    fn specular_probability(&self, f: f64) -> f64 {
        choose_specular(f * self.share, (1.0 - f) * (1.0 - self.share))
    }

    /// f_d(ω_i, ω_o) (the delta lobe has no value here).
    #[must_use]
    pub fn eval(&self, wi: DVec3, wo: DVec3) -> SampledSpectrum {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return self.diffuse * 0.0;
        }
        self.diffuse * ((1.0 - self.fresnel(wi.z)) * (1.0 - self.fresnel(wo.z)))
    }

    /// The mirror direction or a cosine-weighted one (`u[0]` chooses).
    #[must_use]
    pub fn sample(&self, wo: DVec3, u: [f64; 4]) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let f = self.fresnel(wo.z);
        let ps = self.specular_probability(f);
        if u[0] < ps {
            let wi = DVec3::new(-wo.x, -wo.y, wo.z);
            return Some(BsdfSample {
                wi,
                f: self.specular * (f / wi.z),
                pdf: ps,
                flags: BsdfFlags::DELTA,
            });
        }
        let wi = warp::square_to_cosine_hemisphere([u[2], u[3]]);
        let pdf = self.pdf(wi, wo);
        (pdf > 0.0).then(|| BsdfSample {
            wi,
            f: self.eval(wi, wo),
            pdf,
            flags: BsdfFlags::DIFFUSE,
        })
    }

    /// The diffuse lobe's share times cos θ_i / π.
    #[must_use]
    pub fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        (1.0 - self.specular_probability(self.fresnel(wo.z))) * warp::cosine_hemisphere_pdf(wi)
    }
}

/// The probability of the specular lobe of a plastic whose lobes carry
/// `specular` and `diffuse` (as Mitsuba weighs them); 1/2 where neither
/// carries light, since either will do.
pub(super) fn choose_specular(specular: f64, diffuse: f64) -> f64 {
    if specular + diffuse > 0.0 {
        specular / (specular + diffuse)
    } else {
        0.5
    }
}
