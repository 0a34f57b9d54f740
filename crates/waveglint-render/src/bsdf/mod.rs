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
//!
//! Most BSDFs reflect from their front only (z > 0, the side the shading
//! normal points to; `twosided` mirrors the back onto the front). Those
//! that tell their sides apart ([`Prepared::both_sides`]: the dielectrics
//! and `mask`) are given ω_o on either side, z < 0 from behind, and their ω_i
//! may lie on the other side than ω_o: transmission.
//!
//! `normalmap` and `bumpmap` evaluate a nested BSDF in a tilted frame
//! ([`perturbed`]); a bump map's tilt depends on the surface's ∂p/∂u and
//! ∂p/∂v, which the `_at` queries ([`Prepared::eval_at`]) take and the
//! plain ones assume to be a unit square's ([`Geometry::FLAT`]).

pub mod bumpmap;
pub mod conductor;
pub mod dielectric;
pub mod diffuse;
pub mod fresnel;
pub mod glint;
pub mod ior;
mod kernels;
pub mod mask;
pub mod microfacet;
pub mod microgeometry;
pub mod normalmap;
pub mod perturbed;
pub mod plastic;
pub mod roughconductor;
pub mod roughdielectric;
pub mod roughplastic;
pub mod thindielectric;
pub mod wave;

pub use bumpmap::BumpMap;
pub use conductor::Conductor;
pub use dielectric::Dielectric;
pub use diffuse::Diffuse;
pub use fresnel::{ConductorFresnel, FresnelSpectrum, Ior};
pub use glint::Glint;
pub use kernels::DEFAULT_DRAWN;
pub use mask::Mask;
pub use microfacet::{Distribution, Microfacet};
pub use microgeometry::Microgeometry;
pub use normalmap::NormalMap;
pub use perturbed::Geometry;
pub use plastic::Plastic;
pub use roughconductor::RoughConductor;
pub use roughdielectric::RoughDielectric;
pub use roughplastic::RoughPlastic;
pub use thindielectric::ThinDielectric;
pub use wave::{Subdivide, Wave};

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
    /// Light that passes to the other side (refraction, a mask's or thin
    /// pane's straight-through lobe); combined with the kind of lobe.
    pub const TRANSMISSION: Self = Self(8);
    /// Light passing straight through, unbent (Mitsuba's `Null`: a mask's
    /// transparent part, a thin pane's transmission); with `DELTA` and
    /// `TRANSMISSION`.
    pub const NULL: Self = Self(16);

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

impl std::ops::BitOr for BsdfFlags {
    type Output = Self;
    fn bitor(self, rhs: Self) -> Self {
        Self(self.0 | rhs.0)
    }
}

/// A direction drawn from a BSDF (pbrt-v4's `BSDFSample`): ω_i, the value f
/// there, the density of the draw per solid angle, and what kind of lobe it
/// came from. For a delta lobe, as in pbrt, pdf is the probability of
/// choosing that lobe (1 where it is the only one) and f the delta's weight
/// divided by |cos θ_i|, so that [`BsdfSample::weight`] is the lobe's weight
/// over its probability. On refraction the weight includes (η_i/η_t)²
/// (radiance is transported, as in Mitsuba 3 and pbrt).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsdfSample {
    pub wi: DVec3,
    pub f: SampledSpectrum,
    pub pdf: f64,
    pub flags: BsdfFlags,
}

impl BsdfSample {
    /// The sample's weight `f |cos θ_i| / pdf` per wavelength.
    #[must_use]
    pub fn weight(&self) -> SampledSpectrum {
        self.f * (self.wi.z.abs() / self.pdf)
    }

    /// Whether it passes to the other side of the surface.
    #[must_use]
    pub fn is_transmission(&self) -> bool {
        self.flags.contains(BsdfFlags::TRANSMISSION)
    }

    /// Whether it refracts: transmitted, and not by a null lobe.
    #[must_use]
    pub fn is_refraction(&self) -> bool {
        self.is_transmission() && !self.flags.contains(BsdfFlags::NULL)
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
    Dielectric(Dielectric),
    ThinDielectric(ThinDielectric),
    RoughDielectric(RoughDielectric),
    Plastic(Plastic),
    RoughPlastic(RoughPlastic),
    Mask(Mask),
    NormalMap(NormalMap),
    BumpMap(BumpMap),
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
    /// Whether `wave` and `glint` build their kernel lobes: only light
    /// other than direct point light asks for them
    /// ([`Integrator::lights_beyond_point_direct`]), and at 8192² they take
    /// seconds and gigabytes.
    ///
    /// [`Integrator::lights_beyond_point_direct`]: crate::integrator::Integrator::lights_beyond_point_direct
    pub kernel_lobes: bool,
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
            Bsdf::Dielectric(d) => Prepared::Dielectric(d.prepare(ctx)),
            Bsdf::ThinDielectric(d) => Prepared::ThinDielectric(d.prepare(ctx)),
            Bsdf::RoughDielectric(d) => Prepared::RoughDielectric(d.prepare(ctx)),
            Bsdf::Plastic(p) => Prepared::Plastic(p.prepare(ctx)),
            Bsdf::RoughPlastic(p) => Prepared::RoughPlastic(p.prepare(ctx)),
            Bsdf::Mask(m) => Prepared::Mask(Box::new(m.prepare(ctx)?)),
            Bsdf::NormalMap(m) => Prepared::Perturbed(Box::new(perturbed::PerturbedBsdf {
                tilt: perturbed::Tilt::Normal(m.normalmap.clone()),
                nested: Box::new(m.nested.prepare(ctx)?),
                len: ctx.wavelengths.len(),
            })),
            Bsdf::BumpMap(m) => Prepared::Perturbed(Box::new(perturbed::PerturbedBsdf {
                tilt: perturbed::Tilt::Bump {
                    height: m.height.clone(),
                    scale: m.scale,
                },
                nested: Box::new(m.nested.prepare(ctx)?),
                len: ctx.wavelengths.len(),
            })),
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
    Dielectric(dielectric::DielectricBsdf),
    ThinDielectric(thindielectric::ThinDielectricBsdf),
    RoughDielectric(roughdielectric::RoughDielectricBsdf),
    Plastic(plastic::PlasticBsdf),
    RoughPlastic(roughplastic::RoughPlasticBsdf<'s>),
    Mask(Box<mask::MaskBsdf<'s>>),
    /// `normalmap` or `bumpmap`.
    Perturbed(Box<perturbed::PerturbedBsdf<'s>>),
}

impl Prepared<'_> {
    /// The kinds of lobe it has.
    #[must_use]
    pub fn flags(&self) -> BsdfFlags {
        match self {
            Prepared::Diffuse(_) => BsdfFlags::DIFFUSE,
            Prepared::Conductor(_) => BsdfFlags::DELTA,
            Prepared::Dielectric(_) => BsdfFlags::DELTA | BsdfFlags::TRANSMISSION,
            Prepared::ThinDielectric(_) => {
                BsdfFlags::DELTA | BsdfFlags::TRANSMISSION | BsdfFlags::NULL
            }
            Prepared::RoughDielectric(_) => BsdfFlags::GLOSSY | BsdfFlags::TRANSMISSION,
            Prepared::Plastic(_) => BsdfFlags::DELTA | BsdfFlags::DIFFUSE,
            Prepared::RoughPlastic(_) => BsdfFlags::GLOSSY | BsdfFlags::DIFFUSE,
            Prepared::Mask(m) => m.flags(),
            Prepared::Perturbed(p) => p.flags(),
            Prepared::RoughConductor(_) | Prepared::Wave(_) | Prepared::Glint(_) => {
                BsdfFlags::GLOSSY
            }
        }
    }

    /// η_t/η_i for light refracted from ω_o's side into the other (Mitsuba's
    /// `BSDFSample::eta`): int/ext from outside, its inverse from inside; 1
    /// for BSDFs that do not refract. Paths multiply it up for Russian
    /// roulette, as Mitsuba's `path` does.
    #[must_use]
    pub fn eta(&self, wo: DVec3) -> f64 {
        let relative = |eta: f64| if wo.z >= 0.0 { eta } else { 1.0 / eta };
        match self {
            Prepared::Dielectric(d) => relative(d.eta()),
            Prepared::RoughDielectric(d) => relative(d.eta()),
            Prepared::Mask(m) => m.eta(wo),
            _ => 1.0,
        }
    }

    /// Whether it tells its two sides apart, and so is given ω_o from behind
    /// too (z < 0) rather than black there or mirrored by `twosided`.
    #[must_use]
    pub fn both_sides(&self) -> bool {
        matches!(
            self,
            Prepared::Dielectric(_)
                | Prepared::ThinDielectric(_)
                | Prepared::RoughDielectric(_)
                | Prepared::Mask(_)
        )
    }

    /// f(ω_i, ω_o) per wavelength at texture coordinates `uv`, on a surface
    /// whose ∂p/∂u and ∂p/∂v are a unit square's.
    pub fn eval(&self, wi: DVec3, wo: DVec3, uv: DVec2, lobe: Lobe) -> Result<SampledSpectrum> {
        self.eval_at(wi, wo, uv, &Geometry::FLAT, lobe)
    }

    /// f(ω_i, ω_o) per wavelength at texture coordinates `uv` on a surface
    /// of geometry `geo` (which only a bump map reads).
    pub fn eval_at(
        &self,
        wi: DVec3,
        wo: DVec3,
        uv: DVec2,
        geo: &Geometry,
        lobe: Lobe,
    ) -> Result<SampledSpectrum> {
        Ok(match self {
            Prepared::Diffuse(d) => d.eval(wi, wo, uv),
            Prepared::Conductor(c) => c.eval(uv),
            Prepared::RoughConductor(r) => r.eval(wi, wo, uv),
            Prepared::Wave(w) => w.eval(wi, wo, uv, lobe)?,
            Prepared::Glint(g) => g.eval(wi, wo, uv, lobe),
            Prepared::Dielectric(d) => d.eval(),
            Prepared::ThinDielectric(d) => d.eval(),
            Prepared::RoughDielectric(d) => d.eval(wi, wo),
            Prepared::Plastic(p) => p.eval(wi, wo),
            Prepared::RoughPlastic(p) => p.eval(wi, wo),
            Prepared::Mask(m) => m.eval(wi, wo, uv, lobe)?,
            Prepared::Perturbed(p) => p.eval(wi, wo, uv, geo, lobe)?,
        })
    }

    /// [`Prepared::eval`] and [`Prepared::pdf`] of one ω_i at once, as
    /// Mitsuba 3's `eval_pdf`: `wave` and `glint` then sum their kernel lobe
    /// once for both.
    pub fn eval_pdf(
        &self,
        wi: DVec3,
        wo: DVec3,
        uv: DVec2,
        lobe: Lobe,
    ) -> Result<(SampledSpectrum, f64)> {
        self.eval_pdf_at(wi, wo, uv, &Geometry::FLAT, lobe)
    }

    /// [`Prepared::eval_pdf`] on a surface of geometry `geo`.
    pub fn eval_pdf_at(
        &self,
        wi: DVec3,
        wo: DVec3,
        uv: DVec2,
        geo: &Geometry,
        lobe: Lobe,
    ) -> Result<(SampledSpectrum, f64)> {
        match self {
            Prepared::Wave(w) => w.eval_pdf(wi, wo, uv, lobe),
            Prepared::Glint(g) => Ok(g.eval_pdf(wi, wo, uv, lobe)),
            _ => Ok((
                self.eval_at(wi, wo, uv, geo, lobe)?,
                self.pdf_at(wi, wo, uv, geo),
            )),
        }
    }

    /// ω_i drawn for ω_o from four uniform numbers (the first, or with
    /// `lobe_kernels` 0 the first two, choose a kernel of a `wave` or `glint`
    /// surface, the first a lobe of the others, the last two a direction);
    /// None when the draw fails (below the horizon). `wave` and `glint`
    /// sample, and report, their kernels' Gaussian lobe. The surface's ∂p/∂u
    /// and ∂p/∂v are a unit square's.
    #[must_use]
    pub fn sample(&self, wo: DVec3, uv: DVec2, u: [f64; 4]) -> Option<BsdfSample> {
        self.sample_at(wo, uv, u, &Geometry::FLAT)
    }

    /// [`Prepared::sample`] on a surface of geometry `geo`.
    #[must_use]
    pub fn sample_at(
        &self,
        wo: DVec3,
        uv: DVec2,
        u: [f64; 4],
        geo: &Geometry,
    ) -> Option<BsdfSample> {
        match self {
            Prepared::Diffuse(d) => d.sample(wo, uv, [u[2], u[3]]),
            Prepared::Conductor(c) => c.sample(wo, uv),
            Prepared::RoughConductor(r) => r.sample(wo, uv, [u[2], u[3]]),
            Prepared::Wave(w) => w.sample(wo, uv, u),
            Prepared::Glint(g) => g.sample(wo, uv, u),
            Prepared::Dielectric(d) => d.sample(wo, u[0]),
            Prepared::ThinDielectric(d) => d.sample(wo, u[0]),
            Prepared::RoughDielectric(d) => d.sample(wo, u),
            Prepared::Plastic(p) => p.sample(wo, u),
            Prepared::RoughPlastic(p) => p.sample(wo, u),
            Prepared::Mask(m) => m.sample(wo, uv, u),
            Prepared::Perturbed(p) => p.sample(wo, uv, u, geo),
        }
    }

    /// The density of [`Prepared::sample`] drawing ω_i for ω_o, per solid angle.
    #[must_use]
    pub fn pdf(&self, wi: DVec3, wo: DVec3, uv: DVec2) -> f64 {
        self.pdf_at(wi, wo, uv, &Geometry::FLAT)
    }

    /// The density of [`Prepared::sample_at`] on a surface of geometry `geo`.
    #[must_use]
    pub fn pdf_at(&self, wi: DVec3, wo: DVec3, uv: DVec2, geo: &Geometry) -> f64 {
        match self {
            Prepared::Diffuse(d) => d.pdf(wi, wo),
            Prepared::Conductor(_) | Prepared::Dielectric(_) | Prepared::ThinDielectric(_) => 0.0,
            Prepared::RoughConductor(r) => r.pdf(wi, wo, uv),
            Prepared::Wave(w) => w.pdf(wi, wo, uv),
            Prepared::Glint(g) => g.pdf(wi, wo, uv),
            Prepared::RoughDielectric(d) => d.pdf(wi, wo),
            Prepared::Plastic(p) => p.pdf(wi, wo),
            Prepared::RoughPlastic(p) => p.pdf(wi, wo),
            Prepared::Mask(m) => m.pdf(wi, wo, uv),
            Prepared::Perturbed(p) => p.pdf(wi, wo, uv, geo),
        }
    }
}

/// ω reflected about the normal h (unit): `2 (ω·h) h − ω`.
#[must_use]
pub(crate) fn reflect(w: DVec3, h: DVec3) -> DVec3 {
    2.0 * w.dot(h) * h - w
}
