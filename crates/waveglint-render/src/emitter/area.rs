//! `area`: a shape that emits, nested in the shape as in Mitsuba 3.
//!
//! | parameter | type                 | default | meaning |
//! |-----------|----------------------|---------|---------|
//! | radiance  | rgb, spectrum, float | 1       | L, W/(m² sr), leaving the side the shape's normal faces |
//!
//! One-sided as Mitsuba's: `flip_normals` on the shape turns it around.
//! Sampled uniformly in area, or in solid angle for a sphere seen from
//! outside ([`ShapeSampler`]).

use glam::DVec3;

use super::DirectionSample;
use crate::error::{Error, Result};
use crate::shape::{Shape, ShapeSampler};
use crate::spectrum::{SampledSpectrum, Upsampler};

/// An area emitter on the shape of index `shape` in the scene's accel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Area {
    pub shape: usize,
    pub radiance: DVec3,
}

impl Area {
    pub(super) fn prepare<'s>(&self, up: &Upsampler, shape: &'s Shape) -> Result<AreaSpectrum<'s>> {
        Ok(AreaSpectrum {
            sampler: ShapeSampler::new(shape).map_err(Error::Invalid)?,
            radiance: up.illuminant(self.radiance),
        })
    }
}

/// An area emitter at the render's wavelengths.
#[derive(Clone, Debug)]
pub struct AreaSpectrum<'s> {
    sampler: ShapeSampler<'s>,
    radiance: SampledSpectrum,
}

impl AreaSpectrum<'_> {
    /// L towards `towards` from a point of normal `n`: L on the normal's
    /// side, 0 behind.
    #[must_use]
    pub fn eval(&self, n: DVec3, towards: DVec3) -> SampledSpectrum {
        if n.dot(towards) > 0.0 {
            self.radiance
        } else {
            self.radiance * 0.0
        }
    }

    /// A point of the shape drawn for shading point `p`.
    #[must_use]
    pub fn sample_direction(&self, p: DVec3, u: [f64; 2]) -> Option<DirectionSample> {
        let s = self.sampler.sample(p, u)?;
        let to = s.p - p;
        let distance = to.length();
        if distance.is_nan() || distance <= 0.0 {
            return None;
        }
        let wi = to / distance;
        let radiance = self.eval(s.n, -wi);
        Some(DirectionSample {
            wi,
            distance,
            radiance,
            pdf: s.pdf,
            delta: false,
        })
    }

    /// The density per solid angle of drawing `q` (normal `n`) from `p`.
    #[must_use]
    pub fn pdf_direction(&self, p: DVec3, _wi: DVec3, q: DVec3, n: DVec3) -> f64 {
        self.sampler.pdf(p, q, n)
    }
}
