//! Warps from the unit square onto the shapes that sampling needs (Mitsuba 3's
//! `warp` namespace): each takes uniform numbers in [0, 1)² and has its
//! density beside it, in the measure stated.

use std::f64::consts::{FRAC_PI_4, PI, TAU};

use glam::{DVec2, DVec3};

/// A point of the unit disc, uniform in area, by Shirley and Chiu's concentric
/// map (low distortion, so stratification survives).
#[must_use]
pub fn square_to_disk_concentric(u: [f64; 2]) -> DVec2 {
    let (a, b) = (2.0 * u[0] - 1.0, 2.0 * u[1] - 1.0);
    if a == 0.0 && b == 0.0 {
        return DVec2::ZERO;
    }
    let (r, phi) = if a.abs() > b.abs() {
        (a, FRAC_PI_4 * (b / a))
    } else {
        (b, 2.0 * FRAC_PI_4 - FRAC_PI_4 * (a / b))
    };
    let (s, c) = phi.sin_cos();
    DVec2::new(r * c, r * s)
}

/// A direction of the upper hemisphere (z > 0) with density cos θ / π per
/// solid angle (Malley's method).
#[must_use]
pub fn square_to_cosine_hemisphere(u: [f64; 2]) -> DVec3 {
    let p = square_to_disk_concentric(u);
    let z = (1.0 - p.length_squared()).max(0.0).sqrt();
    DVec3::new(p.x, p.y, z)
}

/// The density of [`square_to_cosine_hemisphere`] per solid angle.
#[must_use]
pub fn cosine_hemisphere_pdf(w: DVec3) -> f64 {
    if w.z > 0.0 {
        w.z / PI
    } else {
        0.0
    }
}

/// A direction uniform over the unit sphere (density 1/4π per solid angle).
#[must_use]
pub fn square_to_uniform_sphere(u: [f64; 2]) -> DVec3 {
    let z = 1.0 - 2.0 * u[0];
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (s, c) = (TAU * u[1]).sin_cos();
    DVec3::new(r * c, r * s, z)
}

/// A direction uniform over the cone `z ≥ cos_max` about +z (density
/// `1 / (2π (1 − cos_max))` per solid angle).
#[must_use]
pub fn square_to_uniform_cone(u: [f64; 2], cos_max: f64) -> DVec3 {
    let z = 1.0 - u[0] * (1.0 - cos_max);
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (s, c) = (TAU * u[1]).sin_cos();
    DVec3::new(r * c, r * s, z)
}

/// The density of [`square_to_uniform_cone`] per solid angle.
#[must_use]
pub fn uniform_cone_pdf(cos_max: f64) -> f64 {
    1.0 / (TAU * (1.0 - cos_max))
}

/// Barycentrics (b1, b2) uniform over a triangle (the square-root
/// parametrisation); the point is `(1 − b1 − b2) p0 + b1 p1 + b2 p2`.
#[must_use]
pub fn square_to_triangle(u: [f64; 2]) -> (f64, f64) {
    let s = u[0].sqrt();
    (1.0 - s, u[1] * s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn warps_land_where_they_should() {
        for i in 0..64 {
            for j in 0..64 {
                let u = [(i as f64 + 0.5) / 64.0, (j as f64 + 0.5) / 64.0];
                assert!(square_to_disk_concentric(u).length() <= 1.0 + 1e-12);
                let w = square_to_cosine_hemisphere(u);
                assert!((w.length() - 1.0).abs() < 1e-12 && w.z >= 0.0);
                assert!((square_to_uniform_sphere(u).length() - 1.0).abs() < 1e-12);
                assert!(square_to_uniform_cone(u, 0.9).z >= 0.9 - 1e-12);
                let (b1, b2) = square_to_triangle(u);
                assert!(b1 >= 0.0 && b2 >= 0.0 && b1 + b2 <= 1.0 + 1e-12);
            }
        }
        // The mean of cos θ under the cosine density is 2/3.
        let n = 200;
        let mut mean = 0.0;
        for i in 0..n {
            for j in 0..n {
                let u = [(i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64];
                mean += square_to_cosine_hemisphere(u).z;
            }
        }
        mean /= f64::from(n * n);
        assert!((mean - 2.0 / 3.0).abs() < 1e-3, "{mean}");
    }
}
