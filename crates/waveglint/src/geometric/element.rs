//! Gaussian position-normal elements, one per texel (Yan et al. 2016), and the
//! closed-form integral of one element against the Gaussian footprint.
//!
//! The formulas and their derivation are in the [module docs](super).

use std::f64::consts::PI;

use crate::heightfield::slopes::central_f64;
use crate::heightfield::Heightfield;

/// σ_h / l: the positional standard deviation of an element in texels.
pub const POSITION_SIGMA_PER_TEXEL: f64 = 0.5;

/// The hierarchy skips an element when the query's s lies more than this many
/// standard deviations (of the widest axis of Σ_k) from its mean: it then adds
/// at most `exp(−4²/2) = 3.4·10⁻⁴` of its peak. Four rather than the wave
/// evaluator's three, because the elements are narrow and the extra margin is cheap.
pub const NORMAL_CUT_SIGMAS: f64 = 4.0;

/// The smallest normal standard deviation an element is given: a roughness of
/// 0 would make the element of a flat texel a delta in s, which cannot be
/// evaluated pointwise. 10⁻⁴ is far below any lobe image's pixel.
pub const MIN_ROUGHNESS: f64 = 1e-4;

/// The fitted element of one texel: its projected normal s_k and the Jacobian
/// `jacobian[i][j] = ∂s_i/∂u_j` in 1/µm. Its position is implied by its texel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Element {
    pub normal: [f64; 2],
    pub jacobian: [[f64; 2]; 2],
}

impl Element {
    /// The element of texel (row, col), both taken modulo the grid:
    /// `s_k = −g/q` and `J_k = −(I − g gᵀ/q²)/q · Hess H` (module docs).
    #[must_use]
    pub fn fit(hf: &Heightfield, row: isize, col: isize) -> Self {
        let mut n = [[0f32; 3]; 3];
        for (dr, line) in n.iter_mut().enumerate() {
            for (dc, v) in line.iter_mut().enumerate() {
                *v = hf.at(row + dr as isize - 1, col + dc as isize - 1);
            }
        }
        Self::from_neighbourhood(&n, hf.texel())
    }

    /// The element of the texel whose 3×3 neighbourhood of heights is `n`,
    /// `n[1 + dr][1 + dc] = H[r + dr][c + dc]`, for texel size `l`. The slope
    /// is computed as [`Heightfield::slope`] computes it, to the last bit.
    #[inline]
    #[must_use]
    pub fn from_neighbourhood(n: &[[f32; 3]; 3], l: f64) -> Self {
        let h = |r: usize, c: usize| n[r][c] as f64;
        let inv = 0.5 / l;
        let g = [
            central_f64(h(1, 0), h(1, 2), inv),
            central_f64(h(0, 1), h(2, 1), inv),
        ];
        let inv_l2 = 1.0 / (l * l);
        let h0 = h(1, 1);
        let hxx = (h(1, 2) - 2.0 * h0 + h(1, 0)) * inv_l2;
        let hyy = (h(2, 1) - 2.0 * h0 + h(0, 1)) * inv_l2;
        let hxy = (h(2, 2) - h(2, 0) - h(0, 2) + h(0, 0)) * 0.25 * inv_l2;
        Self::from_derivatives(g, [hxx, hxy, hyy])
    }

    /// The element of a point with gradient `g` = (H'x, H'y) and Hessian
    /// `[Hxx, Hxy, Hyy]`.
    #[inline]
    #[must_use]
    pub fn from_derivatives(g: [f64; 2], [hxx, hxy, hyy]: [f64; 3]) -> Self {
        let q2 = 1.0 + g[0] * g[0] + g[1] * g[1];
        let inv_q = 1.0 / q2.sqrt();
        // −∂s/∂g, symmetric.
        let p00 = (1.0 - g[0] * g[0] / q2) * inv_q;
        let p01 = -g[0] * g[1] / q2 * inv_q;
        let p11 = (1.0 - g[1] * g[1] / q2) * inv_q;
        Self {
            normal: [-g[0] * inv_q, -g[1] * inv_q],
            jacobian: [
                [-(p00 * hxx + p01 * hxy), -(p00 * hxy + p01 * hyy)],
                [-(p01 * hxx + p11 * hxy), -(p01 * hxy + p11 * hyy)],
            ],
        }
    }

    /// ‖J‖²_F.
    #[must_use]
    pub fn jacobian_norm2(&self) -> f64 {
        let j = &self.jacobian;
        j[0][0] * j[0][0] + j[0][1] * j[0][1] + j[1][0] * j[1][0] + j[1][1] * j[1][1]
    }
}

/// What the integral of an element against the footprint depends on besides
/// the element and its offset: σ_c, σ_h, σ_r (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FootprintConstants {
    /// R = cut·√(σ_c² + σ_h²), the radius of the disc of elements.
    pub radius: f64,
    /// 1 / 2(σ_c² + σ_h²), the exponent factor of A_k.
    pub inv_two_var: f64,
    /// β = σ_h²/(σ_c² + σ_h²): the mean normal is `s_k − β J_k d_k`.
    pub beta: f64,
    /// τ² = σ_c²σ_h²/(σ_c² + σ_h²), the positional variance left in the product.
    pub tau2: f64,
    /// σ_r², at least MIN_ROUGHNESS².
    pub rough2: f64,
}

impl FootprintConstants {
    /// The constants for footprint σ_c (µm), roughness σ_r, the disc's radius
    /// in standard deviations of A_k, and texel l (µm).
    #[must_use]
    pub fn new(footprint: f64, roughness: f64, cut: f64, texel: f64) -> Self {
        let sc2 = footprint * footprint;
        let sh = POSITION_SIGMA_PER_TEXEL * texel;
        let sh2 = sh * sh;
        let var = sc2 + sh2;
        let r = roughness.max(MIN_ROUGHNESS);
        Self {
            radius: cut * var.sqrt(),
            inv_two_var: 0.5 / var,
            beta: sh2 / var,
            tau2: sc2 * sh2 / var,
            rough2: r * r,
        }
    }

    /// `A_k · N(s; ŝ_k, Σ_k)` for element `e` at offset `d = m_k − x_c`, in one exp.
    #[inline]
    #[must_use]
    pub fn term(&self, e: &Element, d: [f64; 2], s: [f64; 2]) -> f64 {
        let j = &e.jacobian;
        let b = self.beta;
        let mean = [
            e.normal[0] - b * (j[0][0] * d[0] + j[0][1] * d[1]),
            e.normal[1] - b * (j[1][0] * d[0] + j[1][1] * d[1]),
        ];
        let (ex, ey) = (s[0] - mean[0], s[1] - mean[1]);
        let ([a, bb, c], det) = self.covariance(e);
        let inv_det = 1.0 / det;
        let maha = (c * ex * ex - 2.0 * bb * ex * ey + a * ey * ey) * inv_det;
        let pos = (d[0] * d[0] + d[1] * d[1]) * self.inv_two_var;
        (-pos - 0.5 * maha).exp() * inv_det.sqrt() * (0.5 / PI)
    }

    /// Σ_k = σ_r² I + τ² J_k J_kᵀ of element `e` as `[Σxx, Σxy, Σyy]`, and
    /// det Σ_k expanded so that it does not cancel:
    /// `σ_r⁴ + σ_r² τ² ‖J_k‖²_F + τ⁴ (det J_k)²`.
    #[inline]
    #[must_use]
    pub fn covariance(&self, e: &Element) -> ([f64; 3], f64) {
        let j = &e.jacobian;
        let (t, r2) = (self.tau2, self.rough2);
        let a = r2 + t * (j[0][0] * j[0][0] + j[0][1] * j[0][1]);
        let b = t * (j[0][0] * j[1][0] + j[0][1] * j[1][1]);
        let c = r2 + t * (j[1][0] * j[1][0] + j[1][1] * j[1][1]);
        let det_j = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        let det = r2 * r2 + r2 * t * e.jacobian_norm2() + t * t * det_j * det_j;
        ([a, b, c], det)
    }

    /// A_k alone, the element's share of the footprint.
    #[inline]
    #[must_use]
    pub fn weight(&self, d: [f64; 2]) -> f64 {
        (-(d[0] * d[0] + d[1] * d[1]) * self.inv_two_var).exp()
    }

    /// An upper bound on the standard deviation of Σ_k along any axis:
    /// `√(σ_r² + τ²‖J‖²_F) ≥ √λ_max(Σ_k)`.
    #[inline]
    #[must_use]
    pub fn sigma_bound(&self, e: &Element) -> f64 {
        (self.rough2 + self.tau2 * e.jacobian_norm2()).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// J by finite differences of s(g(u)) on an analytic surface.
    #[test]
    fn jacobian_matches_finite_differences() {
        let hf = |x: f64, y: f64| 0.3 * (0.4 * x).sin() * (0.3 * y).cos() + 0.05 * x * y;
        let grad = |x: f64, y: f64| {
            let e = 1e-5;
            [
                (hf(x + e, y) - hf(x - e, y)) / (2.0 * e),
                (hf(x, y + e) - hf(x, y - e)) / (2.0 * e),
            ]
        };
        let s_of = |x: f64, y: f64| {
            let g = grad(x, y);
            let q = (1.0 + g[0] * g[0] + g[1] * g[1]).sqrt();
            [-g[0] / q, -g[1] / q]
        };
        let (x, y) = (1.3, -0.7);
        let e = 1e-3;
        let hxx = (hf(x + e, y) - 2.0 * hf(x, y) + hf(x - e, y)) / (e * e);
        let hyy = (hf(x, y + e) - 2.0 * hf(x, y) + hf(x, y - e)) / (e * e);
        let hxy = (hf(x + e, y + e) - hf(x + e, y - e) - hf(x - e, y + e) + hf(x - e, y - e))
            / (4.0 * e * e);
        let el = Element::from_derivatives(grad(x, y), [hxx, hxy, hyy]);
        let s0 = s_of(x, y);
        assert!((el.normal[0] - s0[0]).abs() < 1e-9 && (el.normal[1] - s0[1]).abs() < 1e-9);
        for j in 0..2 {
            let (dx, dy) = if j == 0 { (e, 0.0) } else { (0.0, e) };
            let (sp, sm) = (s_of(x + dx, y + dy), s_of(x - dx, y - dy));
            for i in 0..2 {
                let fd = (sp[i] - sm[i]) / (2.0 * e);
                assert!(
                    (el.jacobian[i][j] - fd).abs() < 1e-4,
                    "J[{i}][{j}] = {} vs finite difference {fd}",
                    el.jacobian[i][j]
                );
            }
        }
    }

    /// The closed form `A_k N(s; ŝ_k, Σ_k)` against a direct quadrature of
    /// `∫ G_fp(u) G(u; m_k, σ_h) N(s − s_k − J_k(u − m_k); σ_r) du`, both
    /// divided by `∫ G_fp G(u; m_k) du`'s closed form 2πτ²·A_k / (2πσ_h²).
    #[test]
    fn closed_form_matches_quadrature() {
        let (sc, sr, l) = (1.3, 0.02, 1.0);
        let k = FootprintConstants::new(sc, sr, 3.0, l);
        let sh = POSITION_SIGMA_PER_TEXEL * l;
        let el = Element {
            normal: [0.01, -0.02],
            jacobian: [[0.03, -0.01], [0.02, 0.05]],
        };
        let d = [0.8, -0.5]; // m_k − x_c; put x_c at 0
        let m = d;
        let mut worst: f64 = 0.0;
        for s in [[0.01, -0.02], [0.04, -0.01], [-0.02, 0.0], [0.0, -0.06]] {
            let (n, h) = (400, 0.02);
            let mut sum = 0.0;
            for a in 0..n {
                for b in 0..n {
                    let u = [
                        m[0] + (a as f64 - n as f64 / 2.0 + 0.5) * h,
                        m[1] + (b as f64 - n as f64 / 2.0 + 0.5) * h,
                    ];
                    let gfp = (-(u[0] * u[0] + u[1] * u[1]) / (2.0 * sc * sc)).exp();
                    let du = [u[0] - m[0], u[1] - m[1]];
                    let gpos = (-(du[0] * du[0] + du[1] * du[1]) / (2.0 * sh * sh)).exp()
                        / (2.0 * PI * sh * sh);
                    let j = &el.jacobian;
                    let e = [
                        s[0] - el.normal[0] - j[0][0] * du[0] - j[0][1] * du[1],
                        s[1] - el.normal[1] - j[1][0] * du[0] - j[1][1] * du[1],
                    ];
                    let gn = (-(e[0] * e[0] + e[1] * e[1]) / (2.0 * sr * sr)).exp()
                        / (2.0 * PI * sr * sr);
                    sum += gfp * gpos * gn * h * h;
                }
            }
            // ∫ G_fp G(u; m_k) du = A_k τ²/σ_h² for the normalised G.
            let want = sum / (k.tau2 / (sh * sh));
            let got = k.term(&el, d, s);
            let rel = (got - want).abs() / want;
            worst = worst.max(rel);
            assert!(
                rel < 1e-6,
                "s = {s:?}: closed form {got} vs quadrature {want}"
            );
        }
        eprintln!("closed form vs quadrature: worst relative error {worst:.2e}");
    }
}
