//! Mitsuba's `sphere`: `to_world · translate(center) · scale(radius)` applied
//! to the unit sphere; outward normal; uv = (φ/2π, θ/π) in object space with
//! φ = atan2(y, x) wrapped to [0, 2π) and θ = acos(z).

use std::f64::consts::{PI, TAU};

use glam::{DMat3, DMat4, DVec2, DVec3};

use super::{quadratic_roots, wrapped_phi, Affine, SurfaceHit};
use crate::ray::Ray;

/// A sphere (an ellipsoid under a non-uniform `to_world`).
#[derive(Clone, Debug, PartialEq)]
pub struct Sphere {
    /// Unit sphere → world.
    to_world: Affine,
    flip_normals: bool,
}

impl Sphere {
    /// The sphere of `radius` about `center`, then mapped by `to_world`;
    /// `flip_normals` makes the normal point inward.
    #[must_use]
    pub fn new(center: DVec3, radius: f64, to_world: DMat4, flip_normals: bool) -> Self {
        let m =
            to_world * DMat4::from_translation(center) * DMat4::from_scale(DVec3::splat(radius));
        Self {
            to_world: Affine::new(m),
            flip_normals,
        }
    }

    /// World AABB: the ellipsoid's exact per-axis extent, the lengths of the
    /// rows of the linear map.
    pub(super) fn bounds(&self) -> (DVec3, DVec3) {
        let c = self.to_world.translation;
        let rows = self.to_world.linear.transpose();
        let e = DVec3::new(
            rows.x_axis.length(),
            rows.y_axis.length(),
            rows.z_axis.length(),
        );
        (c - e, c + e)
    }

    /// `(t, object-space point)` of the nearest hit in `(t_min, t_max)`;
    /// from inside, the far side is hit.
    pub(super) fn preliminary(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<(f64, [f64; 3])> {
        let r = self.to_world.ray_to_object(ray);
        let a = r.d.length_squared();
        let b = r.o.dot(r.d);
        let c = r.o.length_squared() - 1.0;
        // b² − ac via the closest approach to the centre: no cancellation
        // for far origins (Haines et al., Ray Tracing Gems, ch. 7).
        let l = r.o - (b / a) * r.d;
        let disc = a * (1.0 - l.length_squared());
        let t = quadratic_roots(a, b, c, disc)?
            .into_iter()
            .find(|&t| t > t_min && t < t_max)?;
        Some((t, r.at(t).to_array()))
    }

    /// The surface data of a hit that [`Self::preliminary`] found.
    pub(super) fn surface(&self, t: f64, local: [f64; 3]) -> SurfaceHit {
        // Re-project onto the sphere to remove the residual of the solve.
        let local = DVec3::from_array(local).normalize();
        let phi = wrapped_phi(local.y, local.x);
        let theta = local.z.clamp(-1.0, 1.0).acos();
        let (sin_phi, cos_phi) = phi.sin_cos();
        let rd = local.x.hypot(local.y);
        let mut n = self.to_world.normal(local);
        if self.flip_normals {
            n = -n;
        }
        SurfaceHit {
            t,
            p: self.to_world.point(local),
            ng: n,
            ns: n,
            uv: DVec2::new(phi / TAU, theta / PI),
            // p = (sin θ cos φ, sin θ sin φ, cos θ), φ = 2πu, θ = πv;
            // ∂p/∂u vanishes at the poles.
            dpdu: self
                .to_world
                .vector(DVec3::new(-local.y, local.x, 0.0) * TAU),
            dpdv: self
                .to_world
                .vector(DVec3::new(local.z * cos_phi, local.z * sin_phi, -rd) * PI),
            shape: 0,
        }
    }

    /// Centre and radius in world space when `to_world` is a similarity (so
    /// the sphere stays round), else None.
    pub(super) fn round(&self) -> Option<(DVec3, f64)> {
        Some((self.to_world.translation, self.to_world.uniform_scale()?))
    }

    /// Whether the outward normal is flipped inwards.
    pub(super) fn flipped(&self) -> bool {
        self.flip_normals
    }

    /// 4π(sr)² for similarity maps; an ellipsoid has no closed form, so
    /// otherwise integrate |∂p/∂θ × ∂p/∂φ| (Simpson in θ, midpoint in φ,
    /// which is spectrally accurate for the periodic φ integrand).
    pub(super) fn area(&self) -> f64 {
        if let Some(s) = self.to_world.uniform_scale() {
            return 4.0 * PI * s * s;
        }
        ellipsoid_area(self.to_world.linear)
    }
}

/// Area of the image of the unit sphere under `m`.
fn ellipsoid_area(m: DMat3) -> f64 {
    const N_THETA: usize = 1024; // even, for Simpson
    const N_PHI: usize = 256;
    let h = PI / N_THETA as f64;
    let ring = |theta: f64| -> f64 {
        let (st, ct) = theta.sin_cos();
        (0..N_PHI)
            .map(|j| {
                let (sp, cp) = ((j as f64 + 0.5) * TAU / N_PHI as f64).sin_cos();
                let d_theta = m * DVec3::new(ct * cp, ct * sp, -st);
                let d_phi = m * DVec3::new(-st * sp, st * cp, 0.0);
                d_theta.cross(d_phi).length()
            })
            .sum::<f64>()
            * (TAU / N_PHI as f64)
    };
    let sum: f64 = (0..=N_THETA)
        .map(|i| {
            let w = if i == 0 || i == N_THETA {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            w * ring(i as f64 * h)
        })
        .sum();
    sum * h / 3.0
}
