//! Mitsuba's `cylinder`: an open tube (no caps) of radius `radius` from `p0`
//! to `p1`, placed as `to_world · translate(p0) · frame(p1 − p0) ·
//! scale(r, r, |p1 − p0|)` applied to the unit tube x² + y² = 1, 0 ≤ z ≤ 1.
//! Outward normal; uv = (φ/2π, z).

use std::f64::consts::TAU;

use glam::{DMat4, DVec2, DVec3};

use super::{ellipse_extent, quadratic_roots, wrapped_phi, Affine, SurfaceHit};
use crate::ray::Ray;

/// An open cylinder (an elliptic one under a non-uniform `to_world`).
#[derive(Clone, Debug, PartialEq)]
pub struct Cylinder {
    /// Unit tube → world.
    to_world: Affine,
    flip_normals: bool,
}

impl Cylinder {
    /// The tube of `radius` about the segment `p0`–`p1`, then mapped by
    /// `to_world`; `flip_normals` makes the normal point inward. The φ = 0
    /// direction is Mitsuba's: the first vector of the Frisvad/Duff basis of
    /// the axis.
    #[must_use]
    pub fn new(p0: DVec3, p1: DVec3, radius: f64, to_world: DMat4, flip_normals: bool) -> Self {
        let axis = p1 - p0;
        let length = axis.length();
        let n = axis / length;
        // Same basis as Mitsuba's `coordinate_system` (Duff et al. 2017).
        let (s, t) = n.any_orthonormal_pair();
        let frame = DMat4::from_cols(
            s.extend(0.0),
            t.extend(0.0),
            n.extend(0.0),
            DVec3::ZERO.extend(1.0),
        );
        let m = to_world
            * DMat4::from_translation(p0)
            * frame
            * DMat4::from_scale(DVec3::new(radius, radius, length));
        Self {
            to_world: Affine::new(m),
            flip_normals,
        }
    }

    /// World AABB: the union of the exact boxes of the two end ellipses.
    pub(super) fn bounds(&self) -> (DVec3, DVec3) {
        let c0 = self.to_world.point(DVec3::ZERO);
        let c1 = self.to_world.point(DVec3::Z);
        let e = ellipse_extent(
            self.to_world.vector(DVec3::X),
            self.to_world.vector(DVec3::Y),
        );
        (c0.min(c1) - e, c0.max(c1) + e)
    }

    /// `(t, object-space point)` of the nearest hit in `(t_min, t_max)`,
    /// from outside or inside the tube.
    pub(super) fn preliminary(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<(f64, [f64; 3])> {
        let r = self.to_world.ray_to_object(ray);
        let (o, d) = (r.o.truncate(), r.d.truncate());
        let a = d.length_squared();
        let b = o.dot(d);
        let c = o.length_squared() - 1.0;
        // b² − ac via the closest approach to the axis (no cancellation);
        // a ray along the axis has a = 0 and misses.
        let l = o - (b / a) * d;
        let disc = a * (1.0 - l.length_squared());
        let (t, local) = quadratic_roots(a, b, c, disc)?
            .into_iter()
            .filter(|&t| t > t_min && t < t_max)
            .map(|t| (t, r.at(t)))
            .find(|(_, p)| (0.0..=1.0).contains(&p.z))?;
        Some((t, local.to_array()))
    }

    /// The surface data of a hit that [`Self::preliminary`] found.
    pub(super) fn surface(&self, t: f64, local: [f64; 3]) -> SurfaceHit {
        let local = DVec3::from_array(local);
        // Re-project onto the tube to remove the residual of the solve.
        let radial = local.truncate().normalize();
        let local = radial.extend(local.z);
        let phi = wrapped_phi(local.y, local.x);
        let mut n = self.to_world.normal(radial.extend(0.0));
        if self.flip_normals {
            n = -n;
        }
        SurfaceHit {
            t,
            p: self.to_world.point(local),
            ng: n,
            ns: n,
            uv: DVec2::new(phi / TAU, local.z),
            dpdu: self
                .to_world
                .vector(DVec3::new(-local.y, local.x, 0.0) * TAU),
            dpdv: self.to_world.vector(DVec3::Z),
            shape: 0,
        }
    }

    /// Whether uniform (φ, z) is uniform in area: the tube's cross-section is
    /// a circle and its axis orthogonal to it.
    pub(super) fn is_circular(&self) -> bool {
        let (x, y, z) = (
            self.to_world.vector(DVec3::X),
            self.to_world.vector(DVec3::Y),
            self.to_world.vector(DVec3::Z),
        );
        let tol = 1e-9 * x.length_squared().max(y.length_squared());
        (x.length_squared() - y.length_squared()).abs() <= tol
            && x.dot(y).abs() <= tol
            && x.dot(z).abs() <= 1e-9 * x.length() * z.length()
            && y.dot(z).abs() <= 1e-9 * y.length() * z.length()
    }

    /// A point uniform in (φ, z) and its normal: uniform in area when
    /// [`Cylinder::is_circular`].
    pub(super) fn sample(&self, u: [f64; 2]) -> (DVec3, DVec3) {
        let (s, c) = (TAU * u[0]).sin_cos();
        let p = self.to_world.point(DVec3::new(c, s, u[1]));
        let n = self.to_world.normal(DVec3::new(c, s, 0.0));
        (p, if self.flip_normals { -n } else { n })
    }

    /// ∫ |∂p/∂u × ∂p/∂v| du dv; the integrand depends on φ only and is
    /// smooth and periodic, so the midpoint rule converges spectrally (and
    /// is exact for a circular tube).
    pub(super) fn area(&self) -> f64 {
        const N: usize = 4096;
        let dpdv = self.to_world.vector(DVec3::Z);
        (0..N)
            .map(|j| {
                let (s, c) = ((j as f64 + 0.5) * TAU / N as f64).sin_cos();
                self.to_world
                    .vector(DVec3::new(-s, c, 0.0) * TAU)
                    .cross(dpdv)
                    .length()
            })
            .sum::<f64>()
            / N as f64
    }
}
