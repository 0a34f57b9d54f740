//! Fresnel reflectance of a conductor (a metal) with complex refractive index.

use num_complex::Complex64;

/// Unpolarised Fresnel reflectance of a smooth conductor.
///
/// `eta` = η + iκ is the complex index of the conductor relative to the
/// medium of incidence (κ ≥ 0 is the extinction coefficient), and
/// `cos_theta_i` = cos θᵢ the cosine of the angle of incidence, clamped to
/// [0, 1]. In complex arithmetic (pbrt-v4's `FrComplex`),
/// Snell's law gives the complex cosine of the transmitted angle
///
/// ```text
/// sin²θₜ = sin²θᵢ / η̃²,   cos θₜ = √(1 − sin²θₜ)   (principal branch, Re ≥ 0),
/// ```
///
/// with η̃ = η + iκ, and the amplitude reflection coefficients of the two
/// polarisations are
///
/// ```text
/// r_s = (cos θᵢ − η̃ cos θₜ) / (cos θᵢ + η̃ cos θₜ)     (⊥, TE)
/// r_p = (η̃ cos θᵢ − cos θₜ) / (η̃ cos θᵢ + cos θₜ)     (∥, TM)
/// ```
///
/// so that the reflectance of unpolarised light is
///
/// ```text
/// R = (|r_s|² + |r_p|²) / 2.
/// ```
///
/// At normal incidence this is R = ((η − 1)² + κ²) / ((η + 1)² + κ²); at
/// grazing incidence (cos θᵢ = 0) R = 1 for any η̃ ≠ 1; for κ = 0 it is the
/// dielectric Fresnel equation (with total internal reflection, R = 1, where
/// η < 1 and sin θᵢ > η). The result lies in [0, 1].
///
/// Evaluated in real arithmetic, as Mitsuba 3's `fresnel_conductor`: with
/// `t = η² − κ² − sin²θᵢ`, `a² + b² = √(t² + 4η²κ²)` and `a = √((a² + b² + t)/2)`
/// (η̃ cos θₜ = a + ib),
///
/// ```text
/// |r_s|² = (a² + b² + cos²θᵢ − 2a cos θᵢ) / (a² + b² + cos²θᵢ + 2a cos θᵢ)
/// |r_p|² = |r_s|² · ((a² + b²) cos²θᵢ + sin⁴θᵢ − 2a cos θᵢ sin²θᵢ)
///                 / ((a² + b²) cos²θᵢ + sin⁴θᵢ + 2a cos θᵢ sin²θᵢ)
/// ```
///
/// two square roots and two divisions where the complex form takes a
/// complex square root and two complex divisions; a path vertex on a metal
/// evaluates it at every wavelength. Oracle: the complex form above
/// (`tests::matches_the_complex_form`).
#[must_use]
pub fn conductor_reflectance(cos_theta_i: f64, eta: Complex64) -> f64 {
    let cos_i = cos_theta_i.clamp(0.0, 1.0);
    if eta == Complex64::new(1.0, 0.0) {
        return 0.0; // no interface
    }
    let (er, ei) = (eta.re, eta.im);
    let c2 = cos_i * cos_i;
    let s2 = (1.0 - c2).max(0.0);
    let t = er * er - ei * ei - s2;
    let a2pb2 = t.mul_add(t, 4.0 * ei * ei * er * er).max(0.0).sqrt();
    let a = (0.5 * (a2pb2 + t)).max(0.0).sqrt();
    let (t1, t2) = (a2pb2 + c2, 2.0 * cos_i * a);
    let rs = (t1 - t2) / (t1 + t2);
    let (t3, t4) = (a2pb2.mul_add(c2, s2 * s2), t2 * s2);
    let rp = rs * (t3 - t4) / (t3 + t4);
    // Rounding can put R a hair above 1 near grazing or total reflection.
    (0.5 * (rs + rp)).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The complex form (pbrt-v4's `FrComplex`): Snell's law for the complex
    /// cos θₜ, then the two amplitude coefficients.
    fn complex_form(cos_i: f64, eta: Complex64) -> f64 {
        let one = Complex64::new(1.0, 0.0);
        let sin2_t = (1.0 - cos_i * cos_i) / (eta * eta);
        let cos_t = (one - sin2_t).sqrt();
        let r_s = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
        let r_p = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
        0.5 * (r_s.norm_sqr() + r_p.norm_sqr())
    }

    #[test]
    fn matches_the_complex_form() {
        for eta in [
            Complex64::new(0.2, 3.0),
            Complex64::new(1.5, 1.9),
            Complex64::new(2.9, 3.0),
            Complex64::new(0.05, 5.0),
            Complex64::new(1.5, 0.0),
            Complex64::new(0.7, 0.0),
            Complex64::new(1.0, 0.3),
        ] {
            for i in 1..=40 {
                let c = f64::from(i) / 40.0;
                let (a, b) = (conductor_reflectance(c, eta), complex_form(c, eta));
                assert!((a - b).abs() < 1e-12, "η = {eta}, cos = {c}: {a} vs {b}");
            }
        }
    }
}
