//! `diffuse`: the Lambertian BSDF.
//!
//! | parameter   | type       | default | meaning                  |
//! |-------------|------------|---------|--------------------------|
//! | reflectance | rgb, float | 0.5     | albedo ρ; f_r = ρ/π      |

use glam::DVec3;

/// A Lambertian reflector of albedo ρ (per channel).
#[derive(Clone, Debug, PartialEq)]
pub struct Diffuse {
    pub reflectance: DVec3,
}

impl Diffuse {
    /// f_r = ρ/π for directions above the surface (local z > 0).
    #[must_use]
    pub fn eval(&self, wi: DVec3, wo: DVec3) -> DVec3 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return DVec3::ZERO;
        }
        self.reflectance * std::f64::consts::FRAC_1_PI
    }
}
