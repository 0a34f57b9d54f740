//! `roughconductor`: a microfacet metal (Walter et al. 2007).
//!
//! | parameter            | type            | default  | meaning                                       |
//! |----------------------|-----------------|----------|-----------------------------------------------|
//! | distribution         | string          | beckmann | `beckmann` or `ggx`                           |
//! | alpha                | float           | 0.1      | roughness α (both axes)                       |
//! | alpha_u, alpha_v     | float           | alpha    | anisotropic roughness along u and v           |
//! | material, eta, k, specular_reflectance | |      | as for `conductor`                            |
//!
//! `f_r = F(ω_i·h) D(h) G(ω_i, ω_o) / (4 cosθ_i cosθ_o)` with Smith's
//! separable shadowing-masking G = G1(ω_i) G1(ω_o).

use std::f64::consts::PI;

use glam::DVec3;

use crate::bsdf::fresnel::ConductorFresnel;
use crate::spectrum_mode::Wavelengths;

/// The microfacet normal distribution.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Distribution {
    Beckmann,
    Ggx,
}

/// A rough conductor.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughConductor {
    pub distribution: Distribution,
    pub alpha_u: f64,
    pub alpha_v: f64,
    pub fresnel: ConductorFresnel,
}

impl RoughConductor {
    /// D(h) for a unit half vector h in the local frame.
    #[must_use]
    pub fn d(&self, h: DVec3) -> f64 {
        if h.z <= 0.0 {
            return 0.0;
        }
        let (au, av) = (self.alpha_u, self.alpha_v);
        let c2 = h.z * h.z;
        // tan²θ (cos²φ/α_u² + sin²φ/α_v²), from h's components.
        let e = (h.x * h.x / (au * au) + h.y * h.y / (av * av)) / c2;
        match self.distribution {
            Distribution::Beckmann => (-e).exp() / (PI * au * av * c2 * c2),
            Distribution::Ggx => 1.0 / (PI * au * av * c2 * c2 * (1.0 + e) * (1.0 + e)),
        }
    }

    /// Smith's G1 for direction w (local frame) against half vector h.
    #[must_use]
    pub fn g1(&self, w: DVec3, h: DVec3) -> f64 {
        if w.dot(h) * w.z <= 0.0 {
            return 0.0;
        }
        let sin2 = (1.0 - w.z * w.z).max(0.0);
        if sin2 == 0.0 {
            return 1.0;
        }
        // α along w's azimuth.
        let alpha2 = (w.x * w.x * self.alpha_u * self.alpha_u
            + w.y * w.y * self.alpha_v * self.alpha_v)
            / sin2;
        let tan2 = sin2 / (w.z * w.z);
        match self.distribution {
            Distribution::Ggx => 2.0 / (1.0 + (1.0 + alpha2 * tan2).sqrt()),
            Distribution::Beckmann => {
                // Walter et al.'s rational fit of the Beckmann Smith term.
                let a = 1.0 / (alpha2 * tan2).sqrt();
                if a >= 1.6 {
                    1.0
                } else {
                    (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a)
                }
            }
        }
    }

    /// f_r(ω_i, ω_o) in linear sRGB.
    #[must_use]
    pub fn eval(&self, wi: DVec3, wo: DVec3, wavelengths: &Wavelengths) -> DVec3 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return DVec3::ZERO;
        }
        let h = (wi + wo).normalize();
        let f = self.d(h) * self.g1(wi, h) * self.g1(wo, h) / (4.0 * wi.z * wo.z);
        let ones = vec![1.0; wavelengths.values().len()];
        f * self.fresnel.rgb(wi.dot(h), wavelengths, &ones)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::fresnel::Ior;

    fn rough(distribution: Distribution, au: f64, av: f64) -> RoughConductor {
        RoughConductor {
            distribution,
            alpha_u: au,
            alpha_v: av,
            fresnel: ConductorFresnel {
                ior: Ior::Perfect,
                specular_reflectance: DVec3::ONE,
            },
        }
    }

    /// ∫ D(h) cosθ_h dω_h = 1, by quadrature over the hemisphere.
    #[test]
    fn distributions_are_normalised() {
        for dist in [Distribution::Beckmann, Distribution::Ggx] {
            let r = rough(dist, 0.3, 0.15);
            let (nt, np) = (2000, 256);
            let mut sum = 0.0;
            for i in 0..nt {
                let theta = (i as f64 + 0.5) / nt as f64 * PI / 2.0;
                for j in 0..np {
                    let phi = (j as f64 + 0.5) / np as f64 * 2.0 * PI;
                    let h = DVec3::new(
                        theta.sin() * phi.cos(),
                        theta.sin() * phi.sin(),
                        theta.cos(),
                    );
                    sum += r.d(h) * theta.cos() * theta.sin();
                }
            }
            sum *= (PI / 2.0 / nt as f64) * (2.0 * PI / np as f64);
            // GGX's long tail converges slowly in θ; 1% is the quadrature's error.
            assert!((sum - 1.0).abs() < 0.01, "{dist:?}: {sum}");
        }
    }

    /// A perfect-mirror rough conductor is reciprocal and reflects at most
    /// all the energy (white furnace: albedo ≤ 1, close to 1 when smooth).
    #[test]
    fn reciprocal_and_energy_bounded() {
        let wl = Wavelengths::Single(0.5);
        let r = rough(Distribution::Ggx, 0.2, 0.2);
        let a = DVec3::new(0.3, 0.1, 0.0);
        let wi = DVec3::new(a.x, a.y, (1.0 - a.length_squared()).sqrt());
        let wo = DVec3::new(-0.5, 0.2, (1.0 - 0.29f64).sqrt());
        assert!(
            (r.eval(wi, wo, &wl) - r.eval(wo, wi, &wl))
                .abs()
                .max_element()
                < 1e-12
        );
        let n = 400;
        let mut albedo = 0.0;
        for i in 0..n {
            for j in 0..n {
                let (x, y) = (
                    (i as f64 + 0.5) / n as f64 * 2.0 - 1.0,
                    (j as f64 + 0.5) / n as f64 * 2.0 - 1.0,
                );
                if x * x + y * y < 1.0 {
                    let wo = DVec3::new(x, y, (1.0 - x * x - y * y).sqrt());
                    // dω cosθ = dx dy on the projected disc.
                    albedo += r.eval(wi, wo, &wl).x * (2.0 / n as f64).powi(2);
                }
            }
        }
        assert!(albedo < 1.0 && albedo > 0.9, "{albedo}");
    }
}
