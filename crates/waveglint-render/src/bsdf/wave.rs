//! `wave`: the wave-optics BRDF of a heightfield (the paper's method).
//!
//! | parameter            | type            | default  | meaning                                                   |
//! |----------------------|-----------------|----------|-----------------------------------------------------------|
//! | heightfield          | string          | —        | the surface, generated at load: isotropic, brushed, scratched or flat (the flat form, which Mitsuba 3 with waveglint's plugin reads too) |
//! | size, seed, …        | integer, float  | the generator's | the generator's parameters, on the BSDF itself (see [`crate::scene::heightfield`]) |
//! | filename             | string          | —        | or: a heightfield file (EXR, 8- or 16-bit PNG, .npy, X3P, GSF), heights in µm |
//! | texel                | float           | file's, or 1 | µm per texel (of the file, or of the generator)      |
//! | vertical_scale       | float           | 1        | µm per unit of a PNG's sample values (0–65535, or 0–255; a file only) |
//! | (nested) heightfield | `<heightfield>` | —        | or: the surface as a nested element with the same parameters (waveglint's own form; Mitsuba's parser refuses it) |
//!
//! The BSDF takes exactly one of `heightfield`, `filename` and a nested
//! `<heightfield>`. Its other parameters:
//!
//! | parameter            | type            | default  | meaning                                                   |
//! |----------------------|-----------------|----------|-----------------------------------------------------------|
//! | uv_scale             | float           | 10000    | µm of surface per unit of uv                              |
//! | model                | string          | rohs     | ohs, ghs, rohs, rghs, kirchhoff                           |
//! | coherence            | float           | 10       | σ_c, the coherence kernel's standard deviation, in µm     |
//! | subdivide            | integer, string | 1        | n×n Gabor kernels per texel (paper Fig. 7), 1 to 16; or `auto`: the fewest that `accuracy` predicts enough ([`Wave::plan`]) |
//! | accuracy             | float           | 1        | with `subdivide` `auto`: the largest relative L2 error from the FFT ground truth, in per cent (0.5 to 50) |
//! | kernel               | string          | linear   | linear (the paper's) or curvature (docs/physics.md, "Curvature kernels") |
//! | material             | string          | Al       | Al, Ag, Au, Cu, Fe or none                                |
//! | eta, k               | float, spectrum | —        | complex IOR instead of `material`                         |
//! | specular_reflectance | rgb, float      | 1        | a factor on F                                             |
//! | lobe_kernels         | integer         | 8        | kernels of the coherence area drawn by their weights for the kernel lobe at each vertex, 1 to 16; 0 sums them all (docs/kernel-lobe.md, "Drawn kernels") |
//!
//! Two lobes (paper §5; docs/rendering.md):
//! - [`Lobe::Full`], for direct light from point lights: one coherence-area
//!   query of the pruned Gabor evaluator at the hit point's µm coordinates,
//!   `f_r(λ) F(λ, θ_d)` at every wavelength of the render;
//! - [`Lobe::Kernels`], for all other light: the Gaussian part of the
//!   kernels ([`KernelLobe`](waveglint::wave::KernelLobe)) at the render's lobe wavelength
//!   ([`Wavelengths::lobe_wavelength`](crate::spectrum::Wavelengths::lobe_wavelength)), times F(λ, θ_d). It is what
//!   [`WaveBsdf::sample`] draws from, with weight F: the paper's "sampling
//!   weight 1" times Fresnel. By default that lobe is estimated at each
//!   vertex from 8 kernels drawn by their weights (`lobe_kernels`), an
//!   unbiased estimate that costs 8 terms instead of the coherence area's
//!   thousands.
//!
//! The kernel lobe is taken with ω_o (towards the viewer, known when a path
//! samples) as its given direction; for OHS and R-OHS it depends on ω_i + ω_o
//! only, so the roles do not matter. It has one kernel a texel of the
//! heightfield whatever `subdivide`: subdividing refines the full lobe's
//! accuracy (paper Fig. 7), while narrower kernels would only widen the
//! Gaussian lobe's diffraction blur, an artefact of the discretisation.
//! `kernel` sets both: with curvature kernels the kernel lobe's Gaussians
//! are theirs too, each an ellipse widened by its texel's Hessian
//! (docs/kernel-lobe.md, "Curvature kernels").

use glam::{DVec2, DVec3};
use waveglint::optics::Direction;
use waveglint::wave::accuracy::{self, Plan, Roughness};
use waveglint::wave::{Optics, WaveBrdf, WaveSettings};

use super::kernels::Kernels;
use super::{BsdfSample, FresnelSpectrum, Glint, Lobe, PrepareContext};
use crate::bsdf::fresnel::ConductorFresnel;
use crate::bsdf::microgeometry::Microgeometry;
use crate::error::Result;
use crate::spectrum::SampledSpectrum;

/// Directions this close to the horizon reflect nothing (the models' c_i,
/// c_o factors vanish there anyway).
pub const MIN_COSINE: f64 = 1e-4;

/// The wave BSDF of one heightfield.
#[derive(Clone, Debug, PartialEq)]
pub struct Wave {
    pub micro: Microgeometry,
    pub settings: WaveSettings,
    pub subdivide: Subdivide,
    pub fresnel: ConductorFresnel,
    /// Kernels drawn for the kernel lobe at a vertex, 0 for its whole sum
    /// (the `lobe_kernels` parameter).
    pub lobe_kernels: usize,
}

/// How many Gabor kernels a texel side a `wave` BSDF uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Subdivide {
    /// n×n, 1 to [`accuracy::MAX_SUBDIVISION`].
    Fixed(usize),
    /// The fewest whose predicted error from the FFT ground truth is below
    /// `target` (a fraction, [`accuracy::plan`]), for a surface of
    /// `roughness` (measured once, when the scene loads).
    Auto { target: f64, roughness: Roughness },
}

impl Wave {
    /// The settings and kernels a texel side this BSDF renders with at
    /// `wavelengths` (µm): its own for [`Subdivide::Fixed`]; for
    /// [`Subdivide::Auto`] those of [`accuracy::plan`] at the shortest
    /// wavelength (more kernels, a wider position cut), with the plan.
    pub fn plan(&self, wavelengths: &[f64]) -> Result<(WaveSettings, usize, Option<Plan>)> {
        match self.subdivide {
            Subdivide::Fixed(n) => Ok((self.settings, n, None)),
            Subdivide::Auto { target, roughness } => {
                let lambda_min = wavelengths.iter().copied().fold(f64::INFINITY, f64::min);
                let p = accuracy::plan(&roughness, &self.settings, lambda_min, target)?;
                let settings = WaveSettings {
                    position_cut: p.position_cut,
                    ..self.settings
                };
                Ok((settings, p.subdivide, Some(p)))
            }
        }
    }

    /// Builds the pruning hierarchy over the heightfield of `self.micro`
    /// (subdivided as asked), the per-texel phase tables of the render's
    /// wavelengths ([`WaveBrdf::with_wavelengths`]: OHS and R-OHS, within its
    /// memory budget), and the kernel lobe on the same kernels.
    pub(super) fn prepare<'s>(&'s self, ctx: &PrepareContext<'_, 's>) -> Result<WaveBsdf<'s>> {
        let hf = &ctx.surfaces[self.micro.surface];
        let (settings, n, _) = self.plan(ctx.wavelengths.values())?;
        let brdf =
            WaveBrdf::subdivided(hf, settings, n)?.with_wavelengths(ctx.wavelengths.values());
        Ok(WaveBsdf {
            wave: self,
            brdf,
            kernels: Kernels::new(
                hf,
                self.settings,
                ctx.wavelengths,
                self.lobe_kernels,
                ctx.kernel_lobes,
            )?,
            fresnel: self.fresnel.prepare(ctx.wavelengths, ctx.upsampler),
            wavelengths: ctx.wavelengths.values().to_vec(),
        })
    }

    /// The same surface, σ_c and metal in geometric optics (the paper's
    /// comparison, Fig. 12's bottom row); its kernel lobe keeps this BSDF's
    /// settings (model and kernels), so that light other than direct point
    /// light renders the same.
    #[must_use]
    pub fn as_glint(&self) -> Glint {
        Glint {
            micro: self.micro,
            wave: self.settings,
            roughness: None,
            fresnel: self.fresnel.clone(),
            lobe_kernels: self.lobe_kernels,
        }
    }
}

/// A `wave` BSDF prepared for a render.
pub struct WaveBsdf<'s> {
    wave: &'s Wave,
    brdf: WaveBrdf<'s>,
    kernels: Kernels<'s>,
    fresnel: FresnelSpectrum,
    wavelengths: Vec<f64>,
}

impl WaveBsdf<'_> {
    fn center(&self, uv: DVec2) -> [f64; 2] {
        self.wave.micro.center(uv, self.brdf.heightfield())
    }

    /// `f(ω_i, ω_o; λ) F(λ, θ_d)` of `lobe` at texture coordinates `uv`.
    pub fn eval(&self, wi: DVec3, wo: DVec3, uv: DVec2, lobe: Lobe) -> Result<SampledSpectrum> {
        match lobe {
            Lobe::Full => self.full(wi, wo, uv),
            Lobe::Kernels => Ok(self.kernel_lobe(wi, wo, uv).0),
        }
    }

    /// [`WaveBsdf::eval`] and [`WaveBsdf::pdf`] at once; for the kernel
    /// lobe from one evaluation of its sum.
    pub fn eval_pdf(
        &self,
        wi: DVec3,
        wo: DVec3,
        uv: DVec2,
        lobe: Lobe,
    ) -> Result<(SampledSpectrum, f64)> {
        match lobe {
            Lobe::Full => Ok((self.full(wi, wo, uv)?, self.pdf(wi, wo, uv))),
            Lobe::Kernels => Ok(self.kernel_lobe(wi, wo, uv)),
        }
    }

    /// The full lobe, `f_r(λ) F(λ, θ_d)` at every wavelength of the render
    /// from one pruned query; 0 below the horizon.
    fn full(&self, wi: DVec3, wo: DVec3, uv: DVec2) -> Result<SampledSpectrum> {
        let n = self.wavelengths.len();
        if wi.z <= MIN_COSINE || wo.z <= MIN_COSINE {
            return Ok(SampledSpectrum::zero(n));
        }
        let f = self.brdf.eval_spectral(
            Optics::Wave,
            self.center(uv),
            direction(wi),
            direction(wo),
            &self.wavelengths,
        )?;
        Ok(SampledSpectrum::from_fn(n, |j| f[j]) * self.fresnel.eval(cos_d(wi, wo), uv))
    }

    /// The kernel lobe's `f F(λ, θ_d)` and its pdf, from one sum; 0 below
    /// the horizon.
    fn kernel_lobe(&self, wi: DVec3, wo: DVec3, uv: DVec2) -> (SampledSpectrum, f64) {
        let n = self.wavelengths.len();
        if wi.z <= MIN_COSINE || wo.z <= MIN_COSINE {
            return (SampledSpectrum::zero(n), 0.0);
        }
        let (f, pdf) = self.kernels.f_pdf(self.center(uv), wi, wo);
        // The lobe is 0 in most directions: no Fresnel term there.
        if f == 0.0 {
            return (SampledSpectrum::zero(n), pdf);
        }
        (
            SampledSpectrum::splat(n, f) * self.fresnel.eval(cos_d(wi, wo), uv),
            pdf,
        )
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

/// A local unit vector as the library's [`Direction`].
pub(crate) fn direction(w: DVec3) -> Direction {
    Direction {
        x: w.x,
        y: w.y,
        z: w.z,
    }
}

/// cos θ_d, between ω_i and the half vector (docs/physics.md: Fresnel's angle).
pub(crate) fn cos_d(wi: DVec3, wo: DVec3) -> f64 {
    wi.dot((wi + wo).normalize()).clamp(0.0, 1.0)
}
