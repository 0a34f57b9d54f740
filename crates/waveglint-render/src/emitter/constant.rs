//! `constant`: the same radiance from every direction at infinity.
//!
//! | parameter | type                 | default | meaning |
//! |-----------|----------------------|---------|---------|
//! | radiance  | rgb, spectrum, float | 1       | L, W/(m² sr) |
//!
//! Sampled uniformly over the sphere, as Mitsuba 3 does.

use std::f64::consts::PI;

use glam::DVec3;

use super::DirectionSample;
use crate::spectrum::{SampledSpectrum, Upsampler};
use crate::warp;

/// A constant environment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Constant {
    pub radiance: DVec3,
}

impl Constant {
    pub(super) fn prepare(&self, up: &Upsampler) -> ConstantSpectrum {
        ConstantSpectrum {
            radiance: up.illuminant(self.radiance),
        }
    }
}

/// A constant environment at the render's wavelengths.
#[derive(Clone, Debug, PartialEq)]
pub struct ConstantSpectrum {
    radiance: SampledSpectrum,
}

impl ConstantSpectrum {
    /// L in every direction.
    #[must_use]
    pub fn eval(&self) -> SampledSpectrum {
        self.radiance
    }

    /// A direction uniform over the sphere.
    #[must_use]
    pub fn sample_direction(&self, u: [f64; 2]) -> DirectionSample {
        DirectionSample {
            wi: warp::square_to_uniform_sphere(u),
            distance: f64::INFINITY,
            radiance: self.radiance,
            pdf: Self::pdf_direction(),
            delta: false,
        }
    }

    /// 1/4π.
    #[must_use]
    pub fn pdf_direction() -> f64 {
        0.25 / PI
    }
}
