//! One Gabor kernel's term, evaluated plainly in f64: the reference the fast
//! paths are checked against.

use num_complex::Complex64;
use std::f64::consts::TAU;

use super::query::TermConstants;

/// The term of one kernel, without the factor `l²/(√π σ_c)` (docs/physics.md,
/// "The Gabor term", from paper eqs. 7–17):
/// `exp(−|d|²/2σ_c²) ξ2 exp(−2π²σ_k²|ψ̄ + ξ3 H'|²/λ²) exp(−i2π(ξ3 H + ψ̄·d)/λ)`,
/// with `d = m_k − x_c` the kernel's centre relative to the query. With
/// curvature kernels (`t.tau` set) the directional Gaussian becomes
/// [`curvature_factor`] of the texel's Hessian `hessian`.
#[inline]
#[must_use]
pub(crate) fn term(
    t: &TermConstants,
    d: [f64; 2],
    h: f64,
    slope: [f64; 2],
    hessian: [f64; 3],
) -> Complex64 {
    let e = [t.psi[0] + t.xi3 * slope[0], t.psi[1] + t.xi3 * slope[1]];
    let xi2 = t.model.xi2(t.psi, slope);
    let e_pos = -(d[0] * d[0] + d[1] * d[1]) * t.inv_two_sigma_c2;
    let cycles = -(t.xi3 * h + t.psi[0] * d[0] + t.psi[1] * d[1]) * t.inv_lambda;
    match t.tau {
        None => {
            let amp = (e_pos - t.dir_factor * (e[0] * e[0] + e[1] * e[1])).exp() * xi2;
            Complex64::from_polar(amp, TAU * cycles)
        }
        Some(tau) => {
            let directional = curvature_factor(t.dir_factor, tau, e, hessian);
            e_pos.exp() * xi2 * directional * Complex64::from_polar(1.0, TAU * cycles)
        }
    }
}

/// The directional factor of a curvature kernel (docs/physics.md,
/// "Curvature kernels"): with `N = σ_k² A_k = I + iτH''` (complex symmetric),
/// `e = ψ̄ + ξ3 H'` and `κ = 2π²σ_k²/λ²` (`dir_factor`, = ½k²σ_k²),
/// `(1/√det N) · exp(−κ eᵀ N⁻¹ e)`, the principal root (every eigenvalue
/// `1 + iτμ` of N has a positive real part). With H'' = 0 it is the linear
/// kernel's `exp(−κ|e|²)`.
#[must_use]
pub(crate) fn curvature_factor(dir_factor: f64, tau: f64, e: [f64; 2], m: [f64; 3]) -> Complex64 {
    let i = Complex64::i();
    let (a, b, c) = (1.0 + i * tau * m[0], 1.0 + i * tau * m[1], i * tau * m[2]);
    let det = a * b - c * c;
    // N⁻¹ = adj(N)/det N.
    let quad = (b * e[0] * e[0] - 2.0 * c * e[0] * e[1] + a * e[1] * e[1]) / det;
    (-dir_factor * quad).exp() / det.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form against the integral it solves, by quadrature:
    /// `(1/2πσ²) ∫ exp(−|u|²/2σ² − i k e·u − i (kξ3/2) uᵀH''u) du` with
    /// `κ = ½k²σ²`, `τ = σ²kξ3`, for a bowl, a saddle, a ridge and a bowl so
    /// strong that Re det N < 0 (σ = 0.5 µm, λ = 0.5 µm, ξ3 = 2).
    #[test]
    fn curvature_factor_is_the_gaussian_integral() {
        let (sigma, k, xi3) = (0.5, TAU / 0.5, 2.0);
        let (kappa, tau) = (0.5 * k * k * sigma * sigma, sigma * sigma * k * xi3);
        let cases = [
            ([0.05, 0.03, 0.01], [0.3, -0.2]),
            ([0.08, -0.06, 0.02], [-0.1, 0.45]),
            ([0.0, 0.12, 0.0], [0.2, 0.2]),
            ([0.3, 0.25, 0.05], [0.05, -0.1]),
        ];
        assert!(1.0 - tau * tau * (0.3 * 0.25 - 0.05 * 0.05) < 0.0);
        let (step, half) = (sigma / 40.0, 7.0 * sigma);
        let n = (2.0 * half / step) as i32;
        for (m, e) in cases {
            let mut sum = Complex64::new(0.0, 0.0);
            for iy in 0..=n {
                let y = -half + f64::from(iy) * step;
                for ix in 0..=n {
                    let x = -half + f64::from(ix) * step;
                    let quad = m[0] * x * x + 2.0 * m[2] * x * y + m[1] * y * y;
                    let phase = -k * (e[0] * x + e[1] * y) - 0.5 * k * xi3 * quad;
                    let g = (-(x * x + y * y) / (2.0 * sigma * sigma)).exp();
                    sum += Complex64::from_polar(g, phase);
                }
            }
            let numeric = sum * step * step / (TAU * sigma * sigma);
            let closed = curvature_factor(kappa, tau, e, m);
            assert!(
                (numeric - closed).norm() <= 1e-6,
                "H'' {m:?}, e {e:?}: quadrature {numeric}, closed form {closed}"
            );
        }
    }

    /// With H'' = 0 the curvature factor is the linear kernel's Gaussian.
    #[test]
    fn no_curvature_is_the_linear_kernel() {
        let f = curvature_factor(3.7, 2.1, [0.3, -0.4], [0.0; 3]);
        let linear = (-3.7f64 * 0.25).exp();
        assert!((f - Complex64::from(linear)).norm() <= 1e-15 * linear);
    }
}
