//! BSDFs, named by their scene `type` as in Mitsuba 3.
//!
//! A scene holds each BSDF as its parameters ([`Bsdf`]); a render prepares
//! them ([`Bsdf::prepare`]) into [`Prepared`] BSDFs that own what their
//! queries need at the render's wavelengths: spectra of their colours,
//! Fresnel terms, and for `wave` and `glint` the hierarchies of their
//! heightfields. Every prepared BSDF answers, in its local frame (z the
//! shading normal, x along ∂p/∂u) and with the project's convention that ω_i
//! points towards the light and ω_o towards the viewer (docs/physics.md):
//!
//! - [`Prepared::eval`]: f(ω_i, ω_o) per wavelength (not times cos θ_i);
//! - [`Prepared::sample`]: ω_i drawn for a given ω_o, as a [`BsdfSample`];
//! - [`Prepared::pdf`]: the density of that draw per solid angle of ω_i.

pub mod conductor;
pub mod diffuse;
pub mod fresnel;
pub mod glint;
mod kernels;
pub mod microfacet;
pub mod microgeometry;
pub mod roughconductor;
pub mod wave;

pub use conductor::Conductor;
pub use diffuse::Diffuse;
pub use fresnel::{ConductorFresnel, FresnelSpectrum, Ior};
pub use glint::Glint;
pub use microfacet::{Distribution, Microfacet};
pub use microgeometry::Microgeometry;
pub use roughconductor::RoughConductor;
pub use wave::Wave;

use glam::{DVec2, DVec3};
use waveglint::Heightfield;

use crate::error::Result;
use crate::integrator::SurfaceOptics;
use crate::spectrum::{SampledSpectrum, Upsampler, Wavelengths};

/// What kind of scattering a BSDF, or one of its samples, does (pbrt-v4's
/// `BxDFFlags`, Mitsuba's `BSDFFlags`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BsdfFlags(u8);

impl BsdfFlags {
    /// A Dirac delta in direction: no density, only samples.
    pub const DELTA: Self = Self(1);
    /// A lobe narrower than the hemisphere: microfacets, the wave lobe.
    pub const GLOSSY: Self = Self(2);
    /// A lobe over the whole hemisphere.
    pub const DIFFUSE: Self = Self(4);

    /// Whether every flag of `other` is set.
    #[must_use]
    pub fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }

    /// Whether it has a density that emitter sampling can meet (glossy or
    /// diffuse), as Mitsuba's `BSDFFlags::Smooth`.
    #[must_use]
    pub fn is_smooth(self) -> bool {
        self.0 & (Self::GLOSSY.0 | Self::DIFFUSE.0) != 0
    }
}

/// A direction drawn from a BSDF (pbrt-v4's `BSDFSample`): ω_i, the value f
/// there, the density of the draw per solid angle (for a delta, f carries
/// the delta's weight divided by cos θ_i and pdf is 1, as in pbrt), and
/// what kind of lobe it came from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsdfSample {
    pub wi: DVec3,
    pub f: SampledSpectrum,
    pub pdf: f64,
    pub flags: BsdfFlags,
}

impl BsdfSample {
    /// The sample's weight `f cos θ_i / pdf` per wavelength.
    #[must_use]
    pub fn weight(&self) -> SampledSpectrum {
        self.f * (self.wi.z.abs() / self.pdf)
    }

    /// Whether it came from a delta lobe.
    #[must_use]
    pub fn is_delta(&self) -> bool {
        self.flags.contains(BsdfFlags::DELTA)
    }
}

/// Which lobe a `wave` or `glint` surface shows (paper §5, "Practical
/// rendering pipeline"): the full BRDF for direct light from point lights,
/// the Gaussian part of its Gabor kernels for everything else. Other BSDFs
/// have one lobe and ignore it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lobe {
    /// The full wave BRDF (or geometric patch-NDF for `glint`).
    Full,
    /// The kernels' Gaussian lobe ([`waveglint::wave::KernelLobe`]).
    Kernels,
}

/// The closed set of BSDFs a scene can use, as their parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum Bsdf {
    Diffuse(Diffuse),
    Conductor(Conductor),
    RoughConductor(RoughConductor),
    Wave(Wave),
    Glint(Glint),
}

/// A BSDF and whether it reflects from both sides (Mitsuba's `twosided`
/// wrapper); BSDFs are one-sided otherwise, black from behind.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub bsdf: Bsdf,
    pub two_sided: bool,
}

/// What a render fixes before its BSDFs are prepared.
pub struct PrepareContext<'a, 's> {
    pub wavelengths: &'a Wavelengths,
    pub upsampler: &'a Upsampler,
    pub optics: SurfaceOptics,
    /// The scene's heightfields, by the index in [`Microgeometry::surface`].
    pub surfaces: &'s [Heightfield],
}

impl Bsdf {
    /// The BSDF ready for a render's queries.
    pub fn prepare<'s>(&'s self, ctx: &PrepareContext<'_, 's>) -> Result<Prepared<'s>> {
        Ok(match self {
            Bsdf::Diffuse(d) => Prepared::Diffuse(d.prepare(ctx)),
            Bsdf::Conductor(c) => Prepared::Conductor(c.prepare(ctx)),
            Bsdf::RoughConductor(r) => Prepared::RoughConductor(r.prepare(ctx)),
            Bsdf::Wave(w) => match ctx.optics {
                SurfaceOptics::Wave => Prepared::Wave(w.prepare(ctx)?),
                SurfaceOptics::Geometric => Prepared::Glint(w.as_glint().prepare(ctx)?),
            },
            Bsdf::Glint(g) => Prepared::Glint(g.prepare(ctx)?),
        })
    }
}

/// A BSDF prepared for one render.
pub enum Prepared<'s> {
    Diffuse(diffuse::DiffuseBsdf),
    Conductor(conductor::ConductorBsdf),
    RoughConductor(roughconductor::RoughConductorBsdf),
    Wave(wave::WaveBsdf<'s>),
    Glint(glint::GlintBsdf<'s>),
}

impl Prepared<'_> {
    /// The kinds of lobe it has.
    #[must_use]
    pub fn flags(&self) -> BsdfFlags {
        match self {
            Prepared::Diffuse(_) => BsdfFlags::DIFFUSE,
            Prepared::Conductor(_) => BsdfFlags::DELTA,
            _ => BsdfFlags::GLOSSY,
        }
    }

    /// f(ω_i, ω_o) per wavelength at texture coordinates `uv`.
    pub fn eval(&self, wi: DVec3, wo: DVec3, uv: DVec2, lobe: Lobe) -> Result<SampledSpectrum> {
        Ok(match self {
            Prepared::Diffuse(d) => d.eval(wi, wo, uv),
            Prepared::Conductor(c) => c.eval(uv),
            Prepared::RoughConductor(r) => r.eval(wi, wo, uv),
            Prepared::Wave(w) => w.eval(wi, wo, uv, lobe)?,
            Prepared::Glint(g) => g.eval(wi, wo, uv, lobe),
        })
    }

    /// ω_i drawn for ω_o from four uniform numbers (the first two choose a
    /// kernel of a `wave` or `glint` surface, the last two a direction);
    /// None when the draw fails (below the horizon). `wave` and `glint`
    /// sample, and report, their kernels' Gaussian lobe.
    #[must_use]
    pub fn sample(&self, wo: DVec3, uv: DVec2, u: [f64; 4]) -> Option<BsdfSample> {
        match self {
            Prepared::Diffuse(d) => d.sample(wo, uv, [u[2], u[3]]),
            Prepared::Conductor(c) => c.sample(wo, uv),
            Prepared::RoughConductor(r) => r.sample(wo, uv, [u[2], u[3]]),
            Prepared::Wave(w) => w.sample(wo, uv, u),
            Prepared::Glint(g) => g.sample(wo, uv, u),
        }
    }

    /// The density of [`Prepared::sample`] drawing ω_i for ω_o, per solid angle.
    #[must_use]
    pub fn pdf(&self, wi: DVec3, wo: DVec3, uv: DVec2) -> f64 {
        match self {
            Prepared::Diffuse(d) => d.pdf(wi, wo),
            Prepared::Conductor(_) => 0.0,
            Prepared::RoughConductor(r) => r.pdf(wi, wo, uv),
            Prepared::Wave(w) => w.pdf(wi, wo, uv),
            Prepared::Glint(g) => g.pdf(wi, wo, uv),
        }
    }
}

/// ω reflected about the normal h (unit): `2 (ω·h) h − ω`.
#[must_use]
pub(crate) fn reflect(w: DVec3, h: DVec3) -> DVec3 {
    2.0 * w.dot(h) * h - w
}
