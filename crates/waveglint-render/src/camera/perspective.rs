//! The `perspective` sensor: a pinhole camera in Mitsuba 3's conventions.
//!
//! | parameter    | type      | default  | meaning |
//! |--------------|-----------|----------|---------|
//! | fov          | float     | —        | field of view in degrees along `fov_axis` |
//! | fov_axis     | string    | x        | x, y, diagonal, smaller or larger |
//! | focal_length | string    | 50mm     | instead of `fov`: a 35 mm film equivalent (36 × 24 mm), as a diagonal field of view |
//! | to_world     | transform | identity | camera to world |
//! | near_clip, far_clip, focus_distance | float | | accepted, unused |

use glam::{DMat4, DVec2, DVec3};

use crate::error::{Error, Result};
use crate::ray::Ray;

/// Which side of the film `fov` spans (Mitsuba's `fov_axis`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FovAxis {
    X,
    Y,
    Diagonal,
    Smaller,
    Larger,
}

impl std::str::FromStr for FovAxis {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        Ok(match s {
            "x" => Self::X,
            "y" => Self::Y,
            "diagonal" => Self::Diagonal,
            "smaller" => Self::Smaller,
            "larger" => Self::Larger,
            _ => {
                return Err(format!(
                    "fov_axis \"{s}\" is not one of x, y, diagonal, smaller, larger"
                ))
            }
        })
    }
}

/// A pinhole camera. Camera space looks down +z with +y up and +x to the
/// image's left, as Mitsuba's `look_at` builds it, so a scene's `to_world`
/// works unchanged.
#[derive(Clone, Debug, PartialEq)]
pub struct Perspective {
    to_world: DMat4,
    /// tan of half the field of view along the image's x and y.
    tan_half: DVec2,
}

impl Perspective {
    /// A camera with field of view `fov_deg` along `axis` for a film of
    /// `width`×`height` pixels.
    pub fn new(
        to_world: DMat4,
        fov_deg: f64,
        axis: FovAxis,
        width: u32,
        height: u32,
    ) -> Result<Self> {
        if !(fov_deg > 0.0 && fov_deg < 180.0) {
            return Err(Error::Invalid(format!(
                "fov = {fov_deg}° is not in (0°, 180°)"
            )));
        }
        let aspect = f64::from(width) / f64::from(height);
        let t = (fov_deg.to_radians() / 2.0).tan();
        let axis = match axis {
            FovAxis::Smaller if aspect > 1.0 => FovAxis::Y,
            FovAxis::Smaller => FovAxis::X,
            FovAxis::Larger if aspect > 1.0 => FovAxis::X,
            FovAxis::Larger => FovAxis::Y,
            a => a,
        };
        let tan_half = match axis {
            FovAxis::X => DVec2::new(t, t / aspect),
            FovAxis::Y => DVec2::new(t * aspect, t),
            _ => {
                let d = t / (1.0 + 1.0 / (aspect * aspect)).sqrt();
                DVec2::new(d, d / aspect)
            }
        };
        Ok(Self { to_world, tan_half })
    }

    /// The world-space position of the pinhole.
    #[must_use]
    pub fn position(&self) -> DVec3 {
        self.to_world.transform_point3(DVec3::ZERO)
    }

    /// The ray through film position `film` ∈ \[0,1\]², (0,0) the top-left
    /// corner, with a unit direction.
    #[must_use]
    pub fn ray(&self, film: DVec2) -> Ray {
        let local = DVec3::new(
            (1.0 - 2.0 * film.x) * self.tan_half.x,
            (1.0 - 2.0 * film.y) * self.tan_half.y,
            1.0,
        );
        let d = self.to_world.transform_vector3(local).normalize();
        Ray::new(self.position(), d)
    }

    /// Where a world point projects on the film (\[0,1\]², top-left origin),
    /// or `None` when it lies behind the camera. The inverse of [`Perspective::ray`].
    #[must_use]
    pub fn project(&self, p: DVec3) -> Option<DVec2> {
        let local = self.to_world.inverse().transform_point3(p);
        if local.z <= 0.0 {
            return None;
        }
        Some(DVec2::new(
            0.5 * (1.0 - local.x / (local.z * self.tan_half.x)),
            0.5 * (1.0 - local.y / (local.z * self.tan_half.y)),
        ))
    }
}

/// The diagonal field of view (degrees) of a 35 mm film equivalent
/// `focal_length` such as "50mm" (or "50"): `2 atan(√(36² + 24²) / 2f)`, as
/// Mitsuba reads it (to go with [`FovAxis::Diagonal`]).
pub fn focal_length_fov(focal_length: &str) -> std::result::Result<f64, String> {
    let number = focal_length
        .trim()
        .strip_suffix("mm")
        .unwrap_or(focal_length.trim());
    match number.trim().parse::<f64>() {
        Ok(f) if f.is_finite() && f > 0.0 => {
            Ok(2.0 * ((36.0f64 * 36.0 + 24.0 * 24.0).sqrt() / (2.0 * f)).atan().to_degrees())
        }
        _ => Err(format!(
            "focal_length \"{focal_length}\" is not a positive length in millimetres such as \"50mm\""
        )),
    }
}
