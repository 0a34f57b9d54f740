//! Emitters, named by their scene `type` as in Mitsuba 3, with Mitsuba's
//! parameters, conventions and orientations.
//!
//! A scene holds each emitter as its parameters ([`Emitter`], colours in
//! RGB); a render prepares them ([`Emitter::prepare`]) into [`Prepared`]
//! emitters whose values are spectra at the render's wavelengths. A
//! prepared emitter answers, for a shading point p:
//!
//! - [`Prepared::sample_direction`]: a direction towards the emitter, its
//!   distance, the radiance arriving along it and the density of the draw
//!   per solid angle (1 for a delta, whose "radiance" is then the value the
//!   delta integrates to: I/r² for a point light, E for a directional one);
//! - [`Prepared::pdf_direction`]: that density for a direction found another
//!   way (by BSDF sampling), for multiple importance sampling;
//! - [`Prepared::eval_surface`] and [`Prepared::eval_infinite`]: the
//!   radiance a ray sees when it meets an area emitter or escapes the scene.

pub mod area;
pub mod constant;
pub mod directional;
pub mod envmap;
pub mod point;
pub mod spot;
pub mod studio;

pub use area::Area;
pub use constant::Constant;
pub use directional::Directional;
pub use envmap::Envmap;
pub use point::PointLight;
pub use spot::Spot;

use glam::DVec3;

use crate::error::Result;
use crate::shape::Shape;
use crate::spectrum::{SampledSpectrum, Upsampler};

/// What kind of emitter it is (Mitsuba's `EmitterFlags`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EmitterFlags(u8);

impl EmitterFlags {
    /// Emits from a single point (point, spot).
    pub const DELTA_POSITION: Self = Self(1);
    /// Emits along a single direction (directional).
    pub const DELTA_DIRECTION: Self = Self(2);
    /// Emits from the surface of a shape (area).
    pub const SURFACE: Self = Self(4);
    /// Surrounds the scene at infinity (constant, envmap).
    pub const INFINITE: Self = Self(8);

    /// Whether every flag of `other` is set.
    #[must_use]
    pub fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }

    /// Whether it is a delta in position or direction: only emitter sampling
    /// reaches it, and the paper's point-light components hold its light.
    #[must_use]
    pub fn is_delta(self) -> bool {
        self.0 & (Self::DELTA_POSITION.0 | Self::DELTA_DIRECTION.0) != 0
    }
}

/// The closed set of emitters a scene can use, as their parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum Emitter {
    Point(PointLight),
    Spot(Spot),
    Directional(Directional),
    /// Nested in the shape of index `shape` of the scene's accel.
    Area(Area),
    Constant(Constant),
    Envmap(Envmap),
}

/// A direction towards an emitter from a shading point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionSample {
    /// Unit direction from the shading point towards the emitter (world).
    pub wi: DVec3,
    /// Distance to the emitted point (∞ for an emitter at infinity).
    pub distance: f64,
    /// Radiance arriving along `wi` (for a delta, what it integrates to).
    pub radiance: SampledSpectrum,
    /// Density of the draw per solid angle, including the choice of this
    /// emitter among others where the caller made one; 1 for a delta.
    pub pdf: f64,
    /// Whether it is a delta (no other technique can find it).
    pub delta: bool,
}

impl Emitter {
    /// The kinds of emission.
    #[must_use]
    pub fn flags(&self) -> EmitterFlags {
        match self {
            Emitter::Point(_) | Emitter::Spot(_) => EmitterFlags::DELTA_POSITION,
            Emitter::Directional(_) => EmitterFlags::DELTA_DIRECTION,
            Emitter::Area(_) => EmitterFlags::SURFACE,
            Emitter::Constant(_) | Emitter::Envmap(_) => EmitterFlags::INFINITE,
        }
    }

    /// The emitter at a render's wavelengths; `shapes` are the scene's
    /// shapes (an area emitter's is among them). Fails for an area emitter on
    /// a shape that cannot be sampled (the scene loader checks this first).
    pub fn prepare<'s>(&'s self, up: &Upsampler, shapes: &'s [Shape]) -> Result<Prepared<'s>> {
        Ok(match self {
            Emitter::Point(p) => Prepared::Point(p.prepare(up)),
            Emitter::Spot(s) => Prepared::Spot(s.prepare(up)),
            Emitter::Directional(d) => Prepared::Directional(d.prepare(up)),
            Emitter::Area(a) => Prepared::Area(a.prepare(up, &shapes[a.shape])?),
            Emitter::Constant(c) => Prepared::Constant(c.prepare(up)),
            Emitter::Envmap(e) => Prepared::Envmap(Box::new(e.prepare(up))),
        })
    }
}

/// An emitter prepared for one render.
pub enum Prepared<'s> {
    Point(point::PointLightSpectrum),
    Spot(spot::SpotSpectrum),
    Directional(directional::DirectionalSpectrum),
    Area(area::AreaSpectrum<'s>),
    Constant(constant::ConstantSpectrum),
    Envmap(Box<envmap::EnvmapSpectrum<'s>>),
}

impl Prepared<'_> {
    /// Whether it is a delta in position or direction.
    #[must_use]
    pub fn is_delta(&self) -> bool {
        matches!(
            self,
            Prepared::Point(_) | Prepared::Spot(_) | Prepared::Directional(_)
        )
    }

    /// Asks the cache for what [`Prepared::sample_direction`] of `u` reads
    /// first, where that is a large table (an environment map's), so that
    /// the read overlaps the work before it.
    pub fn prefetch_sample(&self, u: [f64; 2]) {
        if let Prepared::Envmap(e) = self {
            e.prefetch_sample(u);
        }
    }

    /// A direction towards the emitter from `p`, from uniform numbers `u`.
    #[must_use]
    pub fn sample_direction(&self, p: DVec3, u: [f64; 2]) -> Option<DirectionSample> {
        match self {
            Prepared::Point(e) => e.sample_direction(p),
            Prepared::Spot(e) => e.sample_direction(p),
            Prepared::Directional(e) => Some(e.sample_direction()),
            Prepared::Area(e) => e.sample_direction(p, u),
            Prepared::Constant(e) => Some(e.sample_direction(u)),
            Prepared::Envmap(e) => e.sample_direction(u),
        }
    }

    /// The density per solid angle with which [`Prepared::sample_direction`]
    /// from `p` draws `wi`, which meets the emitter at `hit` (point and
    /// normal; None for an emitter at infinity). 0 for a delta.
    #[must_use]
    pub fn pdf_direction(&self, p: DVec3, wi: DVec3, hit: Option<(DVec3, DVec3)>) -> f64 {
        match self {
            Prepared::Area(e) => hit.map_or(0.0, |(q, n)| e.pdf_direction(p, wi, q, n)),
            Prepared::Constant(_) => constant::ConstantSpectrum::pdf_direction(),
            Prepared::Envmap(e) => e.pdf_direction(wi),
            _ => 0.0,
        }
    }

    /// The radiance leaving an area emitter's surface of normal `n` towards
    /// `towards` (unit, world): its radiance on the side its normal faces.
    #[must_use]
    pub fn eval_surface(&self, n: DVec3, towards: DVec3) -> Option<SampledSpectrum> {
        match self {
            Prepared::Area(e) => Some(e.eval(n, towards)),
            _ => None,
        }
    }

    /// The radiance arriving from direction `d` (unit, world, pointing away
    /// from the scene) from an emitter at infinity.
    #[must_use]
    pub fn eval_infinite(&self, d: DVec3) -> Option<SampledSpectrum> {
        match self {
            Prepared::Constant(e) => Some(e.eval()),
            Prepared::Envmap(e) => Some(e.eval(d)),
            _ => None,
        }
    }

    /// [`Prepared::eval_infinite`] and the density of sampling `d`
    /// ([`Prepared::pdf_direction`]), for a ray that escaped the scene.
    #[must_use]
    pub fn eval_infinite_pdf(&self, d: DVec3) -> Option<(SampledSpectrum, f64)> {
        match self {
            Prepared::Constant(e) => Some((e.eval(), constant::ConstantSpectrum::pdf_direction())),
            Prepared::Envmap(e) => Some(e.eval_pdf(d)),
            _ => None,
        }
    }
}
