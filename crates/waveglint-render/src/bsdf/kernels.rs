//! The Gaussian lobe of a surface's Gabor kernels as a BSDF lobe (paper §5,
//! "Importance sampling"), shared by `wave` and `glint`: what light other
//! than direct point light sees on those surfaces, and what their samples
//! are drawn from.

use glam::{DVec2, DVec3};
use waveglint::wave::{KernelLobe, WaveSettings};
use waveglint::Heightfield;

use super::{BsdfFlags, BsdfSample, FresnelSpectrum};
use crate::bsdf::wave::{cos_d, direction, MIN_COSINE};
use crate::error::Result;
use crate::spectrum::Wavelengths;

/// [`KernelLobe`] at the render's lobe wavelength, with ω_o (towards the
/// viewer) as its given direction.
pub(crate) struct Kernels<'s> {
    lobe: KernelLobe<'s>,
    wavelength: f64,
}

impl<'s> Kernels<'s> {
    pub fn new(hf: &'s Heightfield, settings: WaveSettings, wl: &Wavelengths) -> Result<Self> {
        Ok(Self {
            lobe: KernelLobe::new(hf, settings)?,
            wavelength: wl.lobe_wavelength(),
        })
    }

    /// The lobe's f(ω_i, ω_o) at x_c, in 1/sr (= its density p(ψ̄)).
    pub fn f(&self, center: [f64; 2], wi: DVec3, wo: DVec3) -> f64 {
        if wi.z <= MIN_COSINE || wo.z <= MIN_COSINE {
            return 0.0;
        }
        self.lobe
            .density(center, direction(wo), direction(wi), self.wavelength)
    }

    /// ω_i drawn for ω_o and its f (the density of ψ̄).
    pub fn sample(&self, center: [f64; 2], wo: DVec3, u: [f64; 4]) -> Option<(DVec3, f64)> {
        if wo.z <= MIN_COSINE {
            return None;
        }
        let d = self
            .lobe
            .sample(center, direction(wo), self.wavelength, u)?;
        let wi = DVec3::new(d.x, d.y, d.z);
        let f = self.f(center, wi, wo);
        (f > 0.0).then_some((wi, f))
    }

    /// A BSDF sample of `wave` or `glint` from this lobe: ω_i drawn for ω_o
    /// (a kernel picked by its weight, then its directional Gaussian, paper
    /// §5), with f = F(θ_d) times the lobe, so that the weight is F.
    pub fn sample_bsdf(
        &self,
        center: [f64; 2],
        wo: DVec3,
        u: [f64; 4],
        fresnel: &FresnelSpectrum,
        uv: DVec2,
    ) -> Option<BsdfSample> {
        let (wi, f) = self.sample(center, wo, u)?;
        Some(BsdfSample {
            wi,
            f: fresnel.eval(cos_d(wi, wo), uv) * f,
            pdf: f * wi.z,
            flags: BsdfFlags::GLOSSY,
        })
    }

    /// The density of [`Kernels::sample`] per solid angle of ω_i: p(ψ̄) cos θ_i
    /// (dψ̄ = cos θ_i dω_i).
    pub fn pdf(&self, center: [f64; 2], wi: DVec3, wo: DVec3) -> f64 {
        self.f_pdf(center, wi, wo).1
    }

    /// [`Kernels::f`] and [`Kernels::pdf`] from one evaluation of the sum.
    pub fn f_pdf(&self, center: [f64; 2], wi: DVec3, wo: DVec3) -> (f64, f64) {
        let f = self.f(center, wi, wo);
        (f, f * wi.z.max(0.0))
    }
}
