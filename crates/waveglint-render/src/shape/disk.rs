//! Mitsuba's `disk`: the unit disk in the plane z = 0 of object space,
//! normal +z, uv = (r, φ/2π) with φ in [0, 2π).

use std::f64::consts::{PI, TAU};

use glam::{DMat4, DVec2, DVec3};

use super::{ellipse_extent, wrapped_phi, Affine, SurfaceHit};
use crate::ray::Ray;

/// A disk placed by an affine `to_world`.
#[derive(Clone, Debug, PartialEq)]
pub struct Disk {
    to_world: Affine,
    flip_normals: bool,
}

impl Disk {
    /// The unit disk in z = 0 mapped by `to_world`; `flip_normals` turns the
    /// +z normal around.
    #[must_use]
    pub fn new(to_world: DMat4, flip_normals: bool) -> Self {
        Self {
            to_world: Affine::new(to_world),
            flip_normals,
        }
    }

    /// World AABB: the image is an ellipse, bounded exactly per axis.
    pub(super) fn bounds(&self) -> (DVec3, DVec3) {
        let c = self.to_world.translation;
        let e = ellipse_extent(
            self.to_world.vector(DVec3::X),
            self.to_world.vector(DVec3::Y),
        );
        (c - e, c + e)
    }

    /// `(t, object-space point)` of the hit in `(t_min, t_max)`.
    pub(super) fn preliminary(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<(f64, [f64; 3])> {
        let r = self.to_world.ray_to_object(ray);
        // Parallel rays give t = ±∞ or NaN: a miss.
        let t = -r.o.z / r.d.z;
        if !(t > t_min && t < t_max) {
            return None;
        }
        let x = r.o.x + t * r.d.x;
        let y = r.o.y + t * r.d.y;
        let r2 = x * x + y * y;
        if r2 > 1.0 || r2.is_nan() {
            return None;
        }
        Some((t, [x, y, 0.0]))
    }

    /// The surface data of a hit that [`Self::preliminary`] found.
    pub(super) fn surface(&self, t: f64, [x, y, _]: [f64; 3]) -> SurfaceHit {
        let radius = (x * x + y * y).sqrt();
        let phi = wrapped_phi(y, x);
        let (sin_phi, cos_phi) = phi.sin_cos();
        let mut n = self.to_world.normal(DVec3::Z);
        if self.flip_normals {
            n = -n;
        }
        SurfaceHit {
            t,
            p: self.to_world.point(DVec3::new(x, y, 0.0)),
            ng: n,
            ns: n,
            uv: DVec2::new(radius, phi / TAU),
            // p = (u cos 2πv, u sin 2πv, 0); ∂p/∂v vanishes at the centre.
            dpdu: self.to_world.vector(DVec3::new(cos_phi, sin_phi, 0.0)),
            dpdv: self.to_world.vector(DVec3::new(-y, x, 0.0) * TAU),
            shape: 0,
        }
    }

    /// π times the area scale of the affine map in the disk's plane.
    /// A point uniform in area (concentric map) and its normal.
    pub(super) fn sample(&self, u: [f64; 2]) -> (DVec3, DVec3) {
        let q = crate::warp::square_to_disk_concentric(u);
        let p = self.to_world.point(DVec3::new(q.x, q.y, 0.0));
        let n = self.to_world.normal(DVec3::Z);
        (p, if self.flip_normals { -n } else { n })
    }

    pub(super) fn area(&self) -> f64 {
        PI * self
            .to_world
            .vector(DVec3::X)
            .cross(self.to_world.vector(DVec3::Y))
            .length()
    }
}
