//! One Gabor kernel's term, evaluated plainly in f64: the reference the fast
//! paths are checked against.

use num_complex::Complex64;
use std::f64::consts::TAU;

use super::query::TermConstants;

/// The term of one kernel, without the factor `l²/(√π σ_c)` (docs/physics.md,
/// "The Gabor term", from paper eqs. 7–17):
/// `exp(−|d|²/2σ_c²) ξ2 exp(−2π²σ_k²|ψ̄ + ξ3 H'|²/λ²) exp(−i2π(ξ3 H + ψ̄·d)/λ)`,
/// with `d = m_k − x_c` the kernel's centre relative to the query.
#[inline]
#[must_use]
pub(crate) fn term(t: &TermConstants, d: [f64; 2], h: f64, slope: [f64; 2]) -> Complex64 {
    let ex = t.psi[0] + t.xi3 * slope[0];
    let ey = t.psi[1] + t.xi3 * slope[1];
    let amp = (-(d[0] * d[0] + d[1] * d[1]) * t.inv_two_sigma_c2
        - t.dir_factor * (ex * ex + ey * ey))
        .exp()
        * t.model.xi2(t.psi, slope);
    let cycles = -(t.xi3 * h + t.psi[0] * d[0] + t.psi[1] * d[1]) * t.inv_lambda;
    Complex64::from_polar(amp, TAU * cycles)
}
