//! `point`: an isotropic point light.
//!
//! | parameter | type                 | default                | meaning |
//! |-----------|----------------------|------------------------|---------|
//! | position  | point                | the origin of to_world | where it is |
//! | to_world  | transform            | identity               | places it (instead of `position`) |
//! | intensity | rgb, spectrum, float | 1                      | radiant intensity I, W/sr |
//!
//! The irradiance at distance r facing it is I/r².

use glam::DVec3;

use super::DirectionSample;
use crate::spectrum::{SampledSpectrum, Upsampler};

/// An isotropic point light: radiant intensity I (per colour channel, in
/// W/sr) at `position`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    pub position: DVec3,
    pub intensity: DVec3,
}

impl PointLight {
    pub(super) fn prepare(&self, up: &Upsampler) -> PointLightSpectrum {
        PointLightSpectrum {
            position: self.position,
            intensity: up.illuminant(self.intensity),
        }
    }
}

/// A point light at the render's wavelengths.
#[derive(Clone, Debug, PartialEq)]
pub struct PointLightSpectrum {
    pub position: DVec3,
    pub intensity: SampledSpectrum,
}

/// The unit direction from `p` to a light at `position`, the distance and
/// its square; None where they coincide (or are not finite).
pub(crate) fn toward(position: DVec3, p: DVec3) -> Option<(DVec3, f64, f64)> {
    let to = position - p;
    let d2 = to.length_squared();
    if d2.is_nan() || d2 <= 0.0 {
        return None;
    }
    let distance = d2.sqrt();
    Some((to / distance, distance, d2))
}

impl PointLightSpectrum {
    /// The direction to the light, I/r², as a delta.
    #[must_use]
    pub fn sample_direction(&self, p: DVec3) -> Option<DirectionSample> {
        let (wi, distance, d2) = toward(self.position, p)?;
        Some(DirectionSample {
            wi,
            distance,
            radiance: self.intensity / d2,
            pdf: 1.0,
            delta: true,
        })
    }
}
