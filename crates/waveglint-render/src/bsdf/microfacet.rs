//! Microfacet distributions (Beckmann, GGX), Smith's shadowing, and the
//! sampling of visible normals (Heitz 2018 for GGX; Heitz and d'Eon 2014 for
//! Beckmann), in the local frame (z the macro normal, x along u).
//!
//! - `D(h)`: normalised so that `∫ D(h) cos θ_h dω_h = 1`;
//! - `G1(w, h) = χ⁺(w·h / w.z) / (1 + Λ(w))` with Smith's exact Λ for each
//!   distribution (Beckmann's by erf, not Walter et al.'s rational fit, so
//!   that the visible-normal density `D_w(h) = G1(w, h) max(0, w·h) D(h) / w.z`
//!   integrates to exactly 1, which the χ² tests check);
//! - anisotropic roughness by stretching: α along w's azimuth is
//!   `√(cos²φ α_u² + sin²φ α_v²)`.

use std::f64::consts::{PI, TAU};

use glam::DVec3;

/// The shape of the distribution (Mitsuba's `distribution`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Distribution {
    Beckmann,
    Ggx,
}

/// A microfacet distribution with roughness α_u (along x) and α_v (along y).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Microfacet {
    pub distribution: Distribution,
    pub alpha_u: f64,
    pub alpha_v: f64,
}

impl Microfacet {
    /// D(h) for a unit half vector h.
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

    /// Smith's Λ(w) for a unit direction w.
    #[must_use]
    pub fn lambda(&self, w: DVec3) -> f64 {
        // α² tan²θ along w's azimuth.
        let a2t2 = (w.x * w.x * self.alpha_u * self.alpha_u
            + w.y * w.y * self.alpha_v * self.alpha_v)
            / (w.z * w.z);
        if a2t2.is_nan() || a2t2 <= 0.0 {
            return 0.0;
        }
        match self.distribution {
            Distribution::Ggx => 0.5 * ((1.0 + a2t2).sqrt() - 1.0),
            Distribution::Beckmann => {
                let a = 1.0 / a2t2.sqrt();
                0.5 * (libm::erf(a) - 1.0) + (-a * a).exp() / (2.0 * a * PI.sqrt())
            }
        }
    }

    /// G1(w, h): the fraction of microfacets of normal h visible from w.
    #[must_use]
    pub fn g1(&self, w: DVec3, h: DVec3) -> f64 {
        if w.dot(h) * w.z <= 0.0 {
            return 0.0;
        }
        1.0 / (1.0 + self.lambda(w))
    }

    /// A normal drawn from the normals visible from `w` (w.z > 0), with
    /// density [`Microfacet::visible_pdf`] per solid angle of h.
    #[must_use]
    pub fn sample_visible(&self, w: DVec3, u: [f64; 2]) -> DVec3 {
        // Stretch to unit roughness.
        let ws = DVec3::new(self.alpha_u * w.x, self.alpha_v * w.y, w.z).normalize();
        let (x, y) = match self.distribution {
            Distribution::Ggx => ggx_visible_slopes(ws, u),
            Distribution::Beckmann => beckmann_visible_slopes(ws, u),
        };
        // Unstretch the slopes; the normal is (−x, −y, 1) normalised.
        DVec3::new(-self.alpha_u * x, -self.alpha_v * y, 1.0).normalize()
    }

    /// `D_w(h) = G1(w, h) max(0, w·h) D(h) / w.z`, per solid angle of h.
    #[must_use]
    pub fn visible_pdf(&self, w: DVec3, h: DVec3) -> f64 {
        if w.z <= 0.0 {
            return 0.0;
        }
        self.g1(w, h) * w.dot(h).max(0.0) * self.d(h) / w.z
    }
}

/// The slopes (x, y) of a normal visible from `w` on the unit-roughness GGX
/// surface (Heitz 2018, "Sampling the GGX Distribution of Visible Normals",
/// JCGT 7(4)), in the frame of `w` rotated back to the surface's.
fn ggx_visible_slopes(w: DVec3, u: [f64; 2]) -> (f64, f64) {
    let len2 = w.x * w.x + w.y * w.y;
    let t1 = if len2 > 0.0 {
        DVec3::new(-w.y, w.x, 0.0) / len2.sqrt()
    } else {
        DVec3::X
    };
    let t2 = w.cross(t1);
    let r = u[0].sqrt();
    let (s, c) = (TAU * u[1]).sin_cos();
    let p1 = r * c;
    let s_half = 0.5 * (1.0 + w.z);
    let p2 = (1.0 - s_half) * (1.0 - p1 * p1).max(0.0).sqrt() + s_half * r * s;
    let n = p1 * t1 + p2 * t2 + (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt() * w;
    // A normal on the horizon has infinite slope; keep it finite.
    let nz = n.z.max(1e-12);
    (-n.x / nz, -n.y / nz)
}

/// The slopes of a normal visible from `w` on the unit-roughness Beckmann
/// surface (Heitz and d'Eon 2014, "Importance Sampling Microfacet-Based
/// BSDFs using the Distribution of Visible Normals"): in w's azimuthal frame
/// the slope along w has density ∝ (cot θ − x) e^{−x²} for x < cot θ, and the
/// slope across it is independent, N(0, ½); then rotate by w's azimuth.
fn beckmann_visible_slopes(w: DVec3, u: [f64; 2]) -> (f64, f64) {
    let sin_t = (w.x * w.x + w.y * w.y).sqrt();
    let x = if sin_t < 1e-9 {
        erfinv(2.0 * u[0] - 1.0)
    } else {
        beckmann_visible_x(w.z / sin_t, u[0])
    };
    let y = erfinv(2.0 * u[1] - 1.0);
    let (cos_p, sin_p) = if sin_t < 1e-9 {
        (1.0, 0.0)
    } else {
        (w.x / sin_t, w.y / sin_t)
    };
    (cos_p * x - sin_p * y, sin_p * x + cos_p * y)
}

/// Inverts `CDF(x) = [c√π(1 + erf x) + e^{−x²}] / [c√π(1 + erf c) + e^{−c²}]`
/// (c = cot θ) at `u`, by Newton's method safeguarded by bisection.
fn beckmann_visible_x(c: f64, u: f64) -> f64 {
    let sqrt_pi = PI.sqrt();
    let unnorm = |x: f64| c * sqrt_pi * (1.0 + libm::erf(x)) + (-x * x).exp();
    let total = unnorm(c);
    let target = u * total;
    let (mut lo, mut hi) = (-8.0_f64, c.min(8.0));
    let mut x = 0.5 * (lo + hi);
    for _ in 0..60 {
        let f = unnorm(x) - target;
        if f.abs() <= 1e-15 * total || hi - lo < 1e-13 {
            break;
        }
        if f > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        // d/dx unnorm = 2 (c − x) e^{−x²}
        let df = 2.0 * (c - x) * (-x * x).exp();
        let newton = x - f / df;
        x = if df > 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
    }
    x
}

/// erf⁻¹(y) for y in (−1, 1): Giles' approximation (2010) refined by two
/// Newton steps on erf.
#[must_use]
pub fn erfinv(y: f64) -> f64 {
    let y = y.clamp(-1.0 + 1e-16, 1.0 - 1e-16);
    let w = -((1.0 - y) * (1.0 + y)).ln();
    let mut x = if w < 5.0 {
        let w = w - 2.5;
        let mut p = 2.810_226_36e-08;
        for c in [
            3.432_739_39e-07,
            -3.523_387_7e-06,
            -4.391_506_54e-06,
            0.000_218_580_87,
            -0.001_253_725_03,
            -0.004_177_681_64,
            0.246_640_727,
            1.501_409_41,
        ] {
            p = c + p * w;
        }
        p * y
    } else {
        let w = w.sqrt() - 3.0;
        let mut p = -0.000_200_214_257;
        for c in [
            0.000_100_950_558,
            0.001_349_343_22,
            -0.003_673_428_44,
            0.005_739_507_73,
            -0.007_622_461_3,
            0.009_438_870_47,
            1.001_674_06,
            2.832_976_82,
        ] {
            p = c + p * w;
        }
        p * y
    };
    for _ in 0..2 {
        let err = libm::erf(x) - y;
        x -= err / (2.0 / PI.sqrt() * (-x * x).exp());
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(theta: f64, phi: f64) -> DVec3 {
        DVec3::new(
            theta.sin() * phi.cos(),
            theta.sin() * phi.sin(),
            theta.cos(),
        )
    }

    /// ∫ D(h) cosθ_h dω_h = 1 and ∫ D_w(h) dω_h = 1 (Smith's exact Λ), by
    /// quadrature over the hemisphere.
    #[test]
    fn distributions_and_visible_normals_are_normalised() {
        for distribution in [Distribution::Beckmann, Distribution::Ggx] {
            let m = Microfacet {
                distribution,
                alpha_u: 0.3,
                alpha_v: 0.15,
            };
            let w = dir(1.0, 0.4);
            let (nt, np) = (4000, 256);
            let (mut d, mut v) = (0.0, 0.0);
            for i in 0..nt {
                // θ = (π/2)·s² concentrates nodes near the pole, where D peaks.
                let s = (i as f64 + 0.5) / nt as f64;
                let theta = 0.5 * PI * s * s;
                let jac = PI * s / nt as f64;
                for j in 0..np {
                    let h = dir(theta, (j as f64 + 0.5) / np as f64 * TAU);
                    let dw = theta.sin() * jac * TAU / np as f64;
                    d += m.d(h) * h.z * dw;
                    v += m.visible_pdf(w, h) * dw;
                }
            }
            assert!((d - 1.0).abs() < 2e-3, "{distribution:?}: ∫D cos = {d}");
            assert!((v - 1.0).abs() < 2e-3, "{distribution:?}: ∫D_w = {v}");
        }
    }

    #[test]
    fn erfinv_inverts_erf() {
        for i in 1..200 {
            let y = -1.0 + i as f64 / 100.0;
            let x = erfinv(y);
            assert!((libm::erf(x) - y).abs() < 1e-14, "{y}");
        }
        assert!((erfinv(1.0 - 1e-12) - 5.0420).abs() < 1e-3);
    }

    /// The Beckmann visible-slope inverse CDF lands on the CDF it inverts.
    #[test]
    fn beckmann_slope_cdf_inverts() {
        for c in [0.05, 0.7, 3.0, 40.0] {
            for i in 1..50 {
                let u = i as f64 / 50.0;
                let x = beckmann_visible_x(c, u);
                let sp = PI.sqrt();
                let cdf = (c * sp * (1.0 + libm::erf(x)) + (-x * x).exp())
                    / (c * sp * (1.0 + libm::erf(c)) + (-c * c).exp());
                assert!((cdf - u).abs() < 1e-9, "c {c} u {u}: {cdf}");
            }
        }
    }
}
