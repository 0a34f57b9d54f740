//! `directional`: a distant light of one direction (the sun's kind).
//!
//! | parameter  | type                 | default  | meaning |
//! |------------|----------------------|----------|---------|
//! | irradiance | rgb, spectrum, float | 1        | irradiance E on a surface facing it, W/m² |
//! | direction  | vector               | (0,0,1)  | the direction the light travels (not towards the light) |
//! | to_world   | transform            | identity | or: its +z is the direction (not both) |

use glam::DVec3;

use super::DirectionSample;
use crate::spectrum::{SampledSpectrum, Upsampler};

/// A directional light: light travelling along `direction` (unit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Directional {
    pub direction: DVec3,
    pub irradiance: DVec3,
}

impl Directional {
    pub(super) fn prepare(&self, up: &Upsampler) -> DirectionalSpectrum {
        DirectionalSpectrum {
            direction: self.direction,
            irradiance: up.illuminant(self.irradiance),
        }
    }
}

/// A directional light at the render's wavelengths.
#[derive(Clone, Debug, PartialEq)]
pub struct DirectionalSpectrum {
    direction: DVec3,
    irradiance: SampledSpectrum,
}

impl DirectionalSpectrum {
    /// Towards the light, E, as a delta at infinite distance.
    #[must_use]
    pub fn sample_direction(&self) -> DirectionSample {
        DirectionSample {
            wi: -self.direction,
            distance: f64::INFINITY,
            radiance: self.irradiance,
            pdf: 1.0,
            delta: true,
        }
    }
}
