//! `spot`: a point light emitting into a cone, with a linear falloff.
//!
//! | parameter    | type                 | default          | meaning |
//! |--------------|----------------------|------------------|---------|
//! | to_world     | transform            | identity         | position (its origin) and axis (its +z), e.g. a `lookat` |
//! | intensity    | rgb, spectrum, float | 1                | radiant intensity on the axis, W/sr |
//! | cutoff_angle | float                | 20               | half-angle of the cone, degrees |
//! | beam_width   | float                | cutoff_angle·3/4 | half-angle of the full-intensity core, degrees (≤ cutoff_angle) |
//!
//! As Mitsuba 3: the intensity at angle θ from the axis is I times 1 inside
//! the beam, `(cutoff − θ)/(cutoff − beam_width)` between beam and cutoff,
//! and 0 beyond.

use glam::{DMat4, DVec3};

use super::DirectionSample;
use crate::spectrum::{SampledSpectrum, Upsampler};

/// A spot light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spot {
    pub to_world: DMat4,
    pub intensity: DVec3,
    /// Degrees.
    pub cutoff_angle: f64,
    /// Degrees, at most `cutoff_angle`.
    pub beam_width: f64,
}

impl Spot {
    pub(super) fn prepare(&self, up: &Upsampler) -> SpotSpectrum {
        SpotSpectrum {
            position: self.to_world.transform_point3(DVec3::ZERO),
            axis: self.to_world.transform_vector3(DVec3::Z).normalize(),
            intensity: up.illuminant(self.intensity),
            cutoff: self.cutoff_angle.to_radians(),
            beam: self.beam_width.to_radians(),
        }
    }
}

/// A spot light at the render's wavelengths.
#[derive(Clone, Debug, PartialEq)]
pub struct SpotSpectrum {
    position: DVec3,
    axis: DVec3,
    intensity: SampledSpectrum,
    cutoff: f64,
    beam: f64,
}

impl SpotSpectrum {
    /// The falloff at angle θ from the axis.
    fn falloff(&self, cos_theta: f64) -> f64 {
        if cos_theta <= self.cutoff.cos() {
            0.0
        } else if cos_theta >= self.beam.cos() {
            1.0
        } else {
            (self.cutoff - cos_theta.clamp(-1.0, 1.0).acos()) / (self.cutoff - self.beam)
        }
    }

    /// The direction to the light, I falloff / r², as a delta.
    #[must_use]
    pub fn sample_direction(&self, p: DVec3) -> Option<DirectionSample> {
        let (wi, distance, d2) = super::point::toward(self.position, p)?;
        let falloff = self.falloff(self.axis.dot(-wi));
        (falloff > 0.0).then(|| DirectionSample {
            wi,
            distance,
            radiance: self.intensity * (falloff / d2),
            pdf: 1.0,
            delta: true,
        })
    }
}
