//! `glint`: geometric optics on a heightfield (the patch-NDF of Yan et al.
//! 2016), the comparison of the paper's bottom row in Fig. 12.
//!
//! | parameter            | type            | default  | meaning                                                     |
//! |----------------------|-----------------|----------|-------------------------------------------------------------|
//! | heightfield (and its generator's parameters: size, seed, …), filename, texel, vertical_scale, (nested) heightfield, uv_scale | | | as for `wave`: one of the flat form's `heightfield` (which Mitsuba 3 with waveglint's plugin reads too), a `filename` or a nested `<heightfield>` (waveglint's own) |
//! | coherence            | float           | 10       | σ_c in µm: the footprint is σ_c/√2, as the wave lobe's      |
//! | roughness            | float           | λ/(4√2πσ_c) | σ_r, the intrinsic roughness in slope units (λ = 0.5 µm, or the render's single λ) |
//! | material, eta, k, specular_reflectance | |         | as for `wave`                                               |
//! | lobe_kernels         | integer         | 8        | as for `wave`                                               |
//!
//! [`Lobe::Full`]: `f = D_P(ω_h) F(λ, θ_d) / (4 cosθ_i cosθ_o)` with D_P the
//! patch-NDF of the footprint at the hit point. [`Lobe::Kernels`], for light
//! other than direct point light, and sampling: the Gaussian lobe of the
//! surface's Gabor kernels, as for `wave` (R-OHS), so that Table 1's
//! "Indirect + env." is the same computation for geometric and wave optics.

use glam::{DVec2, DVec3};
use waveglint::geometric::{GeometricBrdf, GeometricSettings};
use waveglint::wave::WaveSettings;

use super::kernels::Kernels;
use super::{BsdfSample, FresnelSpectrum, Lobe, PrepareContext};
use crate::bsdf::fresnel::ConductorFresnel;
use crate::bsdf::microgeometry::Microgeometry;
use crate::bsdf::wave::{cos_d, direction, MIN_COSINE};
use crate::error::Result;
use crate::spectrum::{SampledSpectrum, Wavelengths};

/// The geometric-optics BSDF of one heightfield.
#[derive(Clone, Debug, PartialEq)]
pub struct Glint {
    pub micro: Microgeometry,
    /// The wave optics this BSDF stands beside: σ_c in µm (the footprint's
    /// and the kernel lobe's) and the kernel lobe's model and kernels. R-OHS
    /// with linear kernels for a scene's `glint`; the `wave` BSDF's own when
    /// it renders with geometric optics, so that its kernel lobe is the same.
    pub wave: WaveSettings,
    /// σ_r; `None` for the wave lobe's own blur at the render's wavelength.
    pub roughness: Option<f64>,
    pub fresnel: ConductorFresnel,
    /// Kernels drawn for the kernel lobe at a vertex, 0 for its whole sum.
    pub lobe_kernels: usize,
}

impl Glint {
    /// Fits the position-normal elements of the heightfield and their
    /// hierarchy, and the kernel lobe.
    pub(super) fn prepare<'s>(&self, ctx: &PrepareContext<'_, 's>) -> Result<GlintBsdf<'s>> {
        let hf = &ctx.surfaces[self.micro.surface];
        let lambda = match ctx.wavelengths {
            Wavelengths::Single(l) => *l,
            Wavelengths::Spectral(_) => Wavelengths::REFERENCE,
        };
        let mut settings = GeometricSettings::matching_wave(self.wave.coherence, lambda);
        if let Some(r) = self.roughness {
            settings.roughness = r;
        }
        Ok(GlintBsdf {
            micro: self.micro,
            brdf: GeometricBrdf::new(hf, settings)?,
            kernels: Kernels::new(
                hf,
                self.wave,
                ctx.wavelengths,
                self.lobe_kernels,
                ctx.kernel_lobes,
            )?,
            fresnel: self.fresnel.prepare(ctx.wavelengths, ctx.upsampler),
        })
    }
}

/// A `glint` BSDF prepared for a render.
pub struct GlintBsdf<'s> {
    micro: Microgeometry,
    brdf: GeometricBrdf<'s>,
    kernels: Kernels<'s>,
    fresnel: FresnelSpectrum,
}

impl GlintBsdf<'_> {
    fn center(&self, uv: DVec2) -> [f64; 2] {
        self.micro.center(uv, self.brdf.heightfield())
    }

    /// `f(ω_i, ω_o) F(λ, θ_d)` of `lobe` at texture coordinates `uv`.
    #[must_use]
    pub fn eval(&self, wi: DVec3, wo: DVec3, uv: DVec2, lobe: Lobe) -> SampledSpectrum {
        let f = if wi.z <= MIN_COSINE || wo.z <= MIN_COSINE {
            0.0
        } else {
            let center = self.center(uv);
            match lobe {
                Lobe::Full => self.brdf.eval(center, direction(wi), direction(wo)),
                Lobe::Kernels => self.kernels.f(center, wi, wo),
            }
        };
        self.with_fresnel(f, wi, wo, uv)
    }

    /// [`GlintBsdf::eval`] and [`GlintBsdf::pdf`] at once; for the kernel
    /// lobe from one evaluation of its sum.
    #[must_use]
    pub fn eval_pdf(&self, wi: DVec3, wo: DVec3, uv: DVec2, lobe: Lobe) -> (SampledSpectrum, f64) {
        match lobe {
            Lobe::Full => (self.eval(wi, wo, uv, lobe), self.pdf(wi, wo, uv)),
            Lobe::Kernels => {
                let (f, pdf) = self.kernels.f_pdf(self.center(uv), wi, wo);
                (self.with_fresnel(f, wi, wo, uv), pdf)
            }
        }
    }

    /// `f F(λ, θ_d)`, 0 for an f that is not a positive number.
    fn with_fresnel(&self, f: f64, wi: DVec3, wo: DVec3, uv: DVec2) -> SampledSpectrum {
        // Glinty lobes are 0 in most directions: no Fresnel term there.
        if !f.is_finite() || f <= 0.0 {
            return self.fresnel.zero();
        }
        self.fresnel.eval(cos_d(wi, wo), uv) * f
    }

    /// ω_i from the kernel lobe (`Kernels::sample_bsdf`); the weight is F.
    #[must_use]
    pub fn sample(&self, wo: DVec3, uv: DVec2, u: [f64; 4]) -> Option<BsdfSample> {
        self.kernels
            .sample_bsdf(self.center(uv), wo, u, &self.fresnel, uv)
    }

    /// The kernel lobe's density of ω_i per solid angle.
    #[must_use]
    pub fn pdf(&self, wi: DVec3, wo: DVec3, uv: DVec2) -> f64 {
        self.kernels.pdf(self.center(uv), wi, wo)
    }
}
