//! The `orthographic` sensor: parallel rays, in Mitsuba 3's conventions.
//!
//! | parameter | type      | default  | meaning |
//! |-----------|-----------|----------|---------|
//! | to_world  | transform | identity | camera to world; its scale sets the extent |
//! | near_clip | float     | 0.01     | rays start on the plane z = near_clip of camera space |
//! | far_clip  | float     | 10000    | accepted, unused |
//!
//! In camera space the film spans x ∈ [−1, 1] and y ∈ [−1/a, 1/a] (a the
//! film's width / height), +x to the image's left and +y up as for
//! `perspective`, and every ray runs along +z; `to_world` (e.g. a `scale`
//! then a `lookat`) maps that to the world, so `<scale x="10" y="10"/>`
//! makes the film 20 units wide.

use glam::{DMat4, DVec2, DVec3};

use crate::error::{Error, Result};
use crate::ray::Ray;

/// An orthographic camera.
#[derive(Clone, Debug, PartialEq)]
pub struct Orthographic {
    to_world: DMat4,
    /// Half the film's extent in camera space along x and y: (1, 1/aspect).
    half: DVec2,
    near_clip: f64,
}

impl Orthographic {
    /// A camera for a film of `width`×`height` pixels whose rays start
    /// `near_clip` in front of the film plane.
    pub fn new(to_world: DMat4, near_clip: f64, width: u32, height: u32) -> Result<Self> {
        if !(near_clip.is_finite() && near_clip >= 0.0) {
            return Err(Error::Invalid(format!(
                "near_clip = {near_clip} is not a non-negative number"
            )));
        }
        let direction = to_world.transform_vector3(DVec3::Z);
        if !(direction.length() > 0.0 && to_world.determinant().abs() > 0.0) {
            return Err(Error::Invalid("to_world is singular".into()));
        }
        let aspect = f64::from(width) / f64::from(height);
        Ok(Self {
            to_world,
            half: DVec2::new(1.0, 1.0 / aspect),
            near_clip,
        })
    }

    /// The world-space centre of the film plane.
    #[must_use]
    pub fn position(&self) -> DVec3 {
        self.to_world.transform_point3(DVec3::ZERO)
    }

    /// The ray through film position `film` ∈ \[0,1\]², (0,0) the top-left
    /// corner, with a unit direction.
    #[must_use]
    pub fn ray(&self, film: DVec2) -> Ray {
        let local = DVec3::new(
            (1.0 - 2.0 * film.x) * self.half.x,
            (1.0 - 2.0 * film.y) * self.half.y,
            self.near_clip,
        );
        let d = self.to_world.transform_vector3(DVec3::Z).normalize();
        Ray::new(self.to_world.transform_point3(local), d)
    }

    /// Where a world point projects on the film (\[0,1\]², top-left origin),
    /// or `None` when it lies behind the near plane. The inverse of
    /// [`Orthographic::ray`].
    #[must_use]
    pub fn project(&self, p: DVec3) -> Option<DVec2> {
        let local = self.to_world.inverse().transform_point3(p);
        if local.z < self.near_clip {
            return None;
        }
        Some(DVec2::new(
            0.5 * (1.0 - local.x / self.half.x),
            0.5 * (1.0 - local.y / self.half.y),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The film's corners lie at camera-space (±1, ±1/aspect), scaled by
    /// to_world, and every ray is parallel.
    #[test]
    fn extent_follows_the_scale_and_aspect() {
        let to_world = DMat4::from_translation(DVec3::new(0.0, 0.0, -5.0))
            * DMat4::from_scale(DVec3::new(10.0, 10.0, 1.0));
        let c = Orthographic::new(to_world, 0.01, 200, 100).unwrap();
        let top_left = c.ray(DVec2::ZERO);
        assert!(
            (top_left.o - DVec3::new(10.0, 5.0, -4.99)).length() < 1e-12,
            "{}",
            top_left.o
        );
        let bottom_right = c.ray(DVec2::ONE);
        assert!((bottom_right.o - DVec3::new(-10.0, -5.0, -4.99)).length() < 1e-12);
        assert_eq!(top_left.d, DVec3::Z);
        let p = DVec3::new(3.0, -1.0, 2.0);
        let film = c.project(p).unwrap();
        let back = c.ray(film);
        assert!(((p - back.o).cross(back.d)).length() < 1e-12);
    }
}
