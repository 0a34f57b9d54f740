//! The density's per-query constants and its terms: `T(ψ̄ + ξ3 H'_k)` for
//! linear and curvature kernels, and the box test that skips a block whose
//! terms are all 0 (docs/kernel-lobe.md).

use std::f64::consts::TAU;

use super::curvature::covariance;
use super::Frame;
use crate::simd::lanes::{self, round_f64};
use crate::wave::hierarchy::BLOCK;
use crate::wave::query::CUT_SIGMAS;

/// A [`Frame`] with ψ̄: what the density's terms need.
pub(super) struct Window {
    pub(super) frame: Frame,
    pub(super) psi: [f64; 2],
    /// (3 s_d)²: the directional cut.
    pub(super) cut2: f64,
    /// 1/(2 s_d²).
    pub(super) inv_2s2: f64,
    /// −log₂e/(2 s_d²): the f32 terms' exponent in base 2 per unit |d|².
    pub(super) neg_log2e_inv_2s2: f64,
}

impl Window {
    /// `|d|²` for `d = ψ̄ + ξ3 H'_k`.
    #[inline(always)]
    pub(super) fn d2(&self, slope: [f32; 2]) -> f64 {
        let dx = offset(self.psi[0], self.frame.xi3, f64::from(slope[0]));
        let dy = offset(self.psi[1], self.frame.xi3, f64::from(slope[1]));
        dx * dx + dy * dy
    }

    /// `exp(−|d|²/2s_d²)`, 0 beyond `|d| = 3 s_d` (branch-free: the
    /// exponential is computed and then dropped).
    #[inline(always)]
    pub(super) fn term<const FMA: bool>(&self, d2: f64) -> f64 {
        let t = exp_neg::<FMA>(-d2 * self.inv_2s2);
        if d2 <= self.cut2 {
            t
        } else {
            0.0
        }
    }

    /// `acc[j] += py px[j] term(d2(H'_j))` for one row of a block, lane
    /// by lane so that the compiler keeps the row in one f32 vector; the
    /// rows of a block are independent, so their exponentials overlap.
    /// |d|² and the cut are computed in f64 as in [`Window::term`] (so a
    /// term is 0 exactly where the oracle's is, and where the box test
    /// skips), the exponential in f32 ([`lanes::exp2`], 2.1·10⁻⁷ relative)
    /// and the products and sums in f32: the density is the oracle's to a
    /// few 10⁻⁷ relative, for a third of the f64 term's cost.
    #[inline(always)]
    pub(super) fn accumulate(
        &self,
        acc: &mut [f32; BLOCK],
        py: f32,
        px: &[f32; BLOCK],
        hx: &[f32; BLOCK],
        hy: &[f32; BLOCK],
    ) {
        for j in 0..BLOCK {
            let d2 = self.d2([hx[j], hy[j]]);
            let t = lanes::exp2((d2 * self.neg_log2e_inv_2s2) as f32);
            let t = if d2 <= self.cut2 { t } else { 0.0 };
            acc[j] += py * px[j] * t;
        }
    }

    /// Whether every term of a block with slope box `b` is 0, its terms
    /// vanishing beyond `|d|² = cut2`. ψ̄ + ξ3 H' is computed by [`offset`]
    /// as in [`Window::d2`]; rounding is monotone, so each term's |d|² is at
    /// least the box's least |d|² as computed here.
    #[inline]
    pub(super) fn misses(&self, b: &[f64; 4], cut2: f64) -> bool {
        let gap = |psi: f64, lo: f64, hi: f64| {
            let (lo, hi) = (
                offset(psi, self.frame.xi3, lo),
                offset(psi, self.frame.xi3, hi),
            );
            if lo > 0.0 {
                lo
            } else if hi < 0.0 {
                -hi
            } else {
                0.0
            }
        };
        let gx = gap(self.psi[0], b[0], b[1]);
        let gy = gap(self.psi[1], b[2], b[3]);
        gx * gx + gy * gy > cut2
    }

    /// The `|d|²` beyond which every curvature term of a block vanishes,
    /// for `rho2` ≥ its Hessians' squared spectral radii: `dᵀΣ⁻¹d ≥
    /// |d|²/λ_max(Σ)` and `λ_max(Σ) ≤ s_d² + ½σ_k²ξ3²ρ²`; widened by 10⁻⁶
    /// over the rounding of the terms' quadratic forms.
    #[inline]
    pub(super) fn curved_cut2(&self, rho2: f64) -> f64 {
        let f = &self.frame;
        CUT_SIGMAS * CUT_SIGMAS * (f.sd * f.sd + f.curvature * rho2) * (1.0 + 1e-6)
    }

    /// A curvature kernel's term relative to a linear one's normalisation,
    /// `(s_d²/√det Σ) exp(−½ dᵀΣ⁻¹d)` with `d = ψ̄ + ξ3 H'`, 0 where
    /// `dᵀΣ⁻¹d > 9`; for H'' = 0 the linear term (to rounding).
    #[inline(always)]
    pub(super) fn curved_term<const FMA: bool>(&self, slope: [f32; 2], h: [f32; 3]) -> f64 {
        let dx = offset(self.psi[0], self.frame.xi3, f64::from(slope[0]));
        let dy = offset(self.psi[1], self.frame.xi3, f64::from(slope[1]));
        let s2 = self.frame.sd * self.frame.sd;
        let [m11, m22, m12] = covariance(s2, self.frame.curvature, h);
        let inv_det = 1.0 / (m11 * m22 - m12 * m12);
        let q = (m22 * dx * dx - 2.0 * m12 * dx * dy + m11 * dy * dy) * inv_det;
        let t = exp_neg::<FMA>(-0.5 * q) * s2 * inv_det.sqrt();
        if q <= CUT_SIGMAS * CUT_SIGMAS {
            t
        } else {
            0.0
        }
    }

    /// [`Window::accumulate`] for curvature kernels: `slopes` = (H'x, H'y)
    /// and `hessians` = (H''xx, H''yy, H''xy) of one row of a block.
    #[inline(always)]
    pub(super) fn accumulate_curved<const FMA: bool>(
        &self,
        acc: &mut [f64; BLOCK],
        py: f64,
        px: &[f64; BLOCK],
        slopes: [&[f32; BLOCK]; 2],
        hessians: [&[f32; BLOCK]; 3],
    ) {
        for j in 0..BLOCK {
            let h = [hessians[0][j], hessians[1][j], hessians[2][j]];
            acc[j] += py * px[j] * self.curved_term::<FMA>([slopes[0][j], slopes[1][j]], h);
        }
    }

    /// `1/(2π s_d² (1 − e^{−9/2}))`, the normalisation of T.
    pub(super) fn norm(&self, disc_mass: f64) -> f64 {
        1.0 / (TAU * self.frame.sd * self.frame.sd * disc_mass)
    }
}

/// `ψ + ξ3 h`: one coordinate of `d = ψ̄ + ξ3 H'_k`, monotone in h for ξ3 > 0.
#[inline(always)]
pub(super) fn offset(psi: f64, xi3: f64, h: f64) -> f64 {
    psi + xi3 * h
}

/// e^x for x ∈ [−5, 0] (the terms' exponents lie in [−9/2, 0]), branch-free
/// so that it vectorises: `x = n ln 2 + r` with n an integer and
/// |r| ≤ ½ ln 2 (Cody–Waite, ln 2 in two parts), the Taylor series of e^r to
/// degree 13 (truncation below 1e-17) by Estrin's scheme, whose products
/// overlap, and 2^n set in the exponent bits: within 5e-16 relative of
/// `f64::exp` (tested). With `FMA` each a·b + c is
/// one fused operation (callers compiled for AVX2 or AVX-512; elsewhere
/// `mul_add` is a slow library call): results differ by an ulp or so.
#[inline(always)]
pub(super) fn exp_neg<const FMA: bool>(x: f64) -> f64 {
    const LN2_HI: f64 = 6.931_471_803_691_238e-1;
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    let madd = |a: f64, b: f64, c: f64| if FMA { a.mul_add(b, c) } else { a * b + c };
    let x = x.clamp(-5.0, 0.0);
    let n = round_f64(x * std::f64::consts::LOG2_E);
    let r = madd(n, -LN2_LO, madd(n, -LN2_HI, x));
    let c = &INV_FACTORIAL;
    let pair = |k: usize| madd(c[k + 1], r, c[k]);
    let r2 = r * r;
    let r4 = r2 * r2;
    let low = madd(madd(pair(6), r2, pair(4)), r4, madd(pair(2), r2, pair(0)));
    let high = madd(pair(12), r4, madd(pair(10), r2, pair(8)));
    let p = madd(high, r4 * r4, low);
    let two_n = f64::from_bits((n + TWO_52_PLUS_BIAS).to_bits() << 52);
    p * two_n
}

/// 1/k! for k = 0..=13.
pub(super) const INV_FACTORIAL: [f64; 14] = [
    1.0,
    1.0,
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5040.0,
    1.0 / 40_320.0,
    1.0 / 362_880.0,
    1.0 / 3_628_800.0,
    1.0 / 39_916_800.0,
    1.0 / 479_001_600.0,
    1.0 / 6_227_020_800.0,
];

/// 2⁵² + 1023: adding it to an integer n ∈ [−1022, 0] leaves n + 1023 in the
/// low mantissa bits, which a shift by 52 moves into the exponent: 2^n.
pub(super) const TWO_52_PLUS_BIAS: f64 = 4_503_599_627_371_519.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_neg_matches_std() {
        let mut worst = [0.0f64; 2];
        for k in 0..=500_000 {
            let x = -5.0 * k as f64 / 500_000.0;
            let e = x.exp();
            worst[0] = worst[0].max((exp_neg::<false>(x) - e).abs() / e);
            worst[1] = worst[1].max((exp_neg::<true>(x) - e).abs() / e);
        }
        assert!(
            worst[0] < 5e-16 && worst[1] < 5e-16,
            "worst relative errors {worst:?}"
        );
        assert_eq!(exp_neg::<false>(0.0), 1.0);
        assert_eq!(exp_neg::<true>(0.0), 1.0);
    }
}
