//! Fresnel reflectance of a conductor (a metal) with complex refractive index.

use num_complex::Complex64;

/// Unpolarised Fresnel reflectance of a smooth conductor.
///
/// `eta` = η + iκ is the complex index of the conductor relative to the
/// medium of incidence (κ ≥ 0 is the extinction coefficient), and
/// `cos_theta_i` = cos θᵢ the cosine of the angle of incidence, clamped to
/// [0, 1]. With complex arithmetic throughout (as pbrt-v4's `FrComplex`),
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
pub fn conductor_reflectance(cos_theta_i: f64, eta: Complex64) -> f64 {
    let cos_i = cos_theta_i.clamp(0.0, 1.0);
    if eta == Complex64::new(1.0, 0.0) {
        return 0.0; // no interface
    }
    let sin2_i = (1.0 - cos_i * cos_i).max(0.0);
    let sin2_t = sin2_i / (eta * eta);
    let cos_t = (Complex64::new(1.0, 0.0) - sin2_t).sqrt();
    let r_s = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    let r_p = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    let r = 0.5 * (r_s.norm_sqr() + r_p.norm_sqr());
    // Rounding can put R a hair above 1 near grazing or total reflection.
    r.min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_real_form_of_mitsuba_3() {
        // Mitsuba 3's `fresnel_conductor`, in real arithmetic, as an independent check.
        fn mitsuba(cos_i: f64, eta: Complex64) -> f64 {
            let (er, ei) = (eta.re, eta.im);
            let c2 = cos_i * cos_i;
            let s2 = 1.0 - c2;
            let s4 = s2 * s2;
            let t1 = er * er - ei * ei - s2;
            let a2pb2 = (t1 * t1 + 4.0 * ei * ei * er * er).max(0.0).sqrt();
            let a = (0.5 * (a2pb2 + t1)).max(0.0).sqrt();
            let term1 = a2pb2 + c2;
            let term2 = 2.0 * cos_i * a;
            let rs = (term1 - term2) / (term1 + term2);
            let term3 = a2pb2 * c2 + s4;
            let term4 = term2 * s2;
            let rp = rs * (term3 - term4) / (term3 + term4);
            0.5 * (rs + rp)
        }
        for eta in [
            Complex64::new(0.2, 3.0),
            Complex64::new(1.5, 1.9),
            Complex64::new(2.9, 3.0),
            Complex64::new(0.05, 5.0),
        ] {
            for i in 1..=20 {
                let c = f64::from(i) / 20.0;
                let (a, b) = (conductor_reflectance(c, eta), mitsuba(c, eta));
                assert!((a - b).abs() < 1e-12, "η = {eta}, cos = {c}: {a} vs {b}");
            }
        }
    }
}
