//! Mitsuba's `rectangle`: the square [-1,1]² in the plane z = 0 of object
//! space, normal +z, uv = ((x+1)/2, (y+1)/2).

use glam::{DMat4, DVec2, DVec3};

use super::{Affine, SurfaceHit};
use crate::ray::Ray;

/// A rectangle placed by an affine `to_world`.
#[derive(Clone, Debug, PartialEq)]
pub struct Rectangle {
    to_world: Affine,
    flip_normals: bool,
}

impl Rectangle {
    /// The square [-1,1]² × {0} mapped by `to_world`; `flip_normals` turns
    /// the +z normal around.
    #[must_use]
    pub fn new(to_world: DMat4, flip_normals: bool) -> Self {
        Self {
            to_world: Affine::new(to_world),
            flip_normals,
        }
    }

    /// The four world corners.
    fn corners(&self) -> [DVec3; 4] {
        [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .map(|(x, y)| self.to_world.point(DVec3::new(x, y, 0.0)))
    }

    pub(super) fn bounds(&self) -> (DVec3, DVec3) {
        let c = self.corners();
        let lo = c.iter().fold(DVec3::INFINITY, |a, &p| a.min(p));
        let hi = c.iter().fold(DVec3::NEG_INFINITY, |a, &p| a.max(p));
        (lo, hi)
    }

    /// `(t, object-space point)` of the hit in `(t_min, t_max)`.
    pub(super) fn preliminary(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<(f64, [f64; 3])> {
        let r = self.to_world.ray_to_object(ray);
        // A ray parallel to the plane (d.z = 0) gives t = ±∞ or NaN: a miss.
        let t = -r.o.z / r.d.z;
        if !(t > t_min && t < t_max) {
            return None;
        }
        let x = r.o.x + t * r.d.x;
        let y = r.o.y + t * r.d.y;
        // Inclusive edges, so that abutting rectangles leave no crack.
        if !(x.abs() <= 1.0 && y.abs() <= 1.0) {
            return None;
        }
        Some((t, [x, y, 0.0]))
    }

    /// The surface data of a hit that [`Self::preliminary`] found.
    pub(super) fn surface(&self, t: f64, [x, y, _]: [f64; 3]) -> SurfaceHit {
        let mut n = self.to_world.normal(DVec3::Z);
        if self.flip_normals {
            n = -n;
        }
        SurfaceHit {
            t,
            p: self.to_world.point(DVec3::new(x, y, 0.0)),
            ng: n,
            ns: n,
            uv: DVec2::new(0.5 * (x + 1.0), 0.5 * (y + 1.0)),
            dpdu: self.to_world.vector(DVec3::new(2.0, 0.0, 0.0)),
            dpdv: self.to_world.vector(DVec3::new(0.0, 2.0, 0.0)),
            shape: 0,
        }
    }

    /// A point uniform in area and its normal (an affine map keeps the
    /// density uniform).
    pub(super) fn sample(&self, u: [f64; 2]) -> (DVec3, DVec3) {
        let p = self
            .to_world
            .point(DVec3::new(2.0 * u[0] - 1.0, 2.0 * u[1] - 1.0, 0.0));
        let n = self.to_world.normal(DVec3::Z);
        (p, if self.flip_normals { -n } else { n })
    }

    pub(super) fn area(&self) -> f64 {
        // An affine map scales planar areas by |M x̂ × M ŷ|.
        4.0 * self
            .to_world
            .vector(DVec3::X)
            .cross(self.to_world.vector(DVec3::Y))
            .length()
    }
}
