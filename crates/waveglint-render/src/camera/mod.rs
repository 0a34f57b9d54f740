//! Sensors: the cameras that turn film positions into rays.

pub mod orthographic;
pub mod perspective;

pub use orthographic::Orthographic;
pub use perspective::{focal_length_fov, FovAxis, Perspective};

use glam::{DVec2, DVec3};

use crate::ray::Ray;

/// The closed set of sensors a scene can use.
#[derive(Clone, Debug, PartialEq)]
pub enum Camera {
    Perspective(Perspective),
    Orthographic(Orthographic),
}

impl Camera {
    /// Where the camera is: the pinhole, or the centre of the film plane.
    #[must_use]
    pub fn position(&self) -> DVec3 {
        match self {
            Camera::Perspective(c) => c.position(),
            Camera::Orthographic(c) => c.position(),
        }
    }

    /// The ray through film position `film` ∈ \[0,1\]², (0,0) the top-left
    /// corner, with a unit direction.
    #[must_use]
    pub fn ray(&self, film: DVec2) -> Ray {
        match self {
            Camera::Perspective(c) => c.ray(film),
            Camera::Orthographic(c) => c.ray(film),
        }
    }

    /// Where a world point projects on the film (\[0,1\]², top-left origin),
    /// or `None` when the camera cannot see it (behind it).
    #[must_use]
    pub fn project(&self, p: DVec3) -> Option<DVec2> {
        match self {
            Camera::Perspective(c) => c.project(p),
            Camera::Orthographic(c) => c.project(p),
        }
    }
}
