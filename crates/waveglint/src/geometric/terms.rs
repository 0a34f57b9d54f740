//! The terms `A_k N(s; ŝ_k, Σ_k)` of the elements that pass the pruning,
//! evaluated in batches over f64 lanes.
//!
//! One at a time, a term costs two divisions, two square roots and a libm
//! `exp`, each waiting on the last (≈ 150 cycles on the project's machine).
//! The pruned evaluator instead queues the elements it keeps
//! ([`Pending::push`]) and evaluates the queue in one loop that the compiler
//! vectorises (4 f64 lanes under AVX2), with [`exp`] as a branch-free
//! polynomial. The arithmetic is that of [`Element::from_neighbourhood`] and
//! [`FootprintConstants::term`] in f64, so a term agrees with theirs to a few
//! units in the last place (tested below): the f32 heights are the only
//! rounding before it, as in the brute-force oracle.
//!
//! [`Element::from_neighbourhood`]: super::Element::from_neighbourhood

use std::f64::consts::{LOG2_E, PI};

use super::element::FootprintConstants;
use crate::heightfield::slopes::central_f64;

/// e^x in f64 for any x ≤ 0 (and a little above): `2^n · e^r`, n = round(x log₂e),
/// r = x − n ln 2 (Cody–Waite, ln 2 split in two so that r is exact to an
/// ulp), |r| ≤ ½ ln 2, and e^r by its Taylor series to degree 12, whose
/// remainder is below `0.347¹³/13! = 1.7·10⁻¹⁶`. Relative error about 2 ulp.
///
/// Branch-free so that loops calling it vectorise: the rounding and 2^n use
/// the bits of `t + 1.5·2⁵²` (no float-to-int conversion, which AVX2 lacks
/// for f64). Inputs below −708 give e^−708 ≈ 3·10⁻³⁰⁸ instead of a
/// subnormal or 0: the terms are summed against `Σ_k A_k ≥ A_max`, next to
/// which that is nothing. A NaN input gives NaN.
#[inline(always)]
#[must_use]
pub(crate) fn exp(x: f64) -> f64 {
    // `if` rather than `max`, which would turn NaN into −708.
    let x = if x < -708.0 { -708.0 } else { x };
    const SHIFT: f64 = 6_755_399_441_055_744.0; // 1.5·2⁵²
    const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000); // ln 2 to 32 bits
    const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76); // ln 2 − LN2_HI
    let m = x * LOG2_E + SHIFT;
    let n = m - SHIFT;
    let r = (x - n * LN2_HI) - n * LN2_LO;
    let mut p = 1.0 / 479_001_600.0; // 1/12!
    for c in [
        1.0 / 39_916_800.0,
        1.0 / 3_628_800.0,
        1.0 / 362_880.0,
        1.0 / 40_320.0,
        1.0 / 5_040.0,
        1.0 / 720.0,
        1.0 / 120.0,
        1.0 / 24.0,
        1.0 / 6.0,
        0.5,
        1.0,
        1.0,
    ] {
        p = p * r + c;
    }
    // n + 1023 lies in the low bits of n + 1023 + 1.5·2⁵²; shifted by 52 they
    // are exactly the exponent field of 2^n (n ≥ −1022 here).
    let scale = f64::from_bits((n + (SHIFT + 1023.0)).to_bits() << 52);
    p * scale
}

/// How many kept elements are queued before a batch is evaluated.
const CAP: usize = 64;

/// Elements queued for evaluation, in SoA layout: neighbourhood entry
/// `h[3 dr + dc][i]` (heights as `Element::from_neighbourhood` takes them)
/// and offset `d[a][i]` of element i; with the running sum of the terms
/// evaluated so far and their number.
pub(crate) struct Pending {
    h: [[f32; CAP]; 9],
    d: [[f64; CAP]; 2],
    len: usize,
    sum: f64,
    count: u64,
}

/// What the terms depend on besides the element: the footprint constants,
/// the central-difference factors of texel l and the query's s.
#[derive(Clone, Copy)]
pub(crate) struct TermConstants {
    k: FootprintConstants,
    /// 1/2l and 1/l².
    inv_2l: f64,
    inv_l2: f64,
    s: [f64; 2],
}

impl TermConstants {
    pub(crate) fn new(k: &FootprintConstants, texel: f64, s: [f64; 2]) -> Self {
        Self {
            k: *k,
            inv_2l: 0.5 / texel,
            inv_l2: 1.0 / (texel * texel),
            s,
        }
    }
}

impl Pending {
    pub(crate) fn new() -> Self {
        Self {
            h: [[0.0; CAP]; 9],
            d: [[0.0; CAP]; 2],
            len: 0,
            sum: 0.0,
            count: 0,
        }
    }

    /// Queues the element of neighbourhood `n` at offset `d`, evaluating the
    /// queue first when it is full.
    #[inline(always)]
    pub(crate) fn push(&mut self, t: &TermConstants, n: [[f32; 3]; 3], d: [f64; 2]) {
        if self.len == CAP {
            self.flush(t);
        }
        let i = self.len;
        for (dr, row) in n.iter().enumerate() {
            for (dc, &v) in row.iter().enumerate() {
                self.h[3 * dr + dc][i] = v;
            }
        }
        self.d[0][i] = d[0];
        self.d[1][i] = d[1];
        self.len += 1;
    }

    /// Evaluates the queued elements and empties the queue.
    #[inline(always)]
    pub(crate) fn flush(&mut self, t: &TermConstants) {
        let n = self.len;
        let mut vals = [0.0; CAP];
        for (i, v) in vals.iter_mut().enumerate().take(n) {
            let h = |e: usize| f64::from(self.h[e][i]);
            *v = term(
                t,
                [h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8)],
                [self.d[0][i], self.d[1][i]],
            );
        }
        for v in &vals[..n] {
            self.sum += v;
        }
        self.count += n as u64;
        self.len = 0;
    }

    /// The sum of all terms pushed and their number.
    pub(crate) fn finish(mut self, t: &TermConstants) -> (f64, u64) {
        self.flush(t);
        (self.sum, self.count)
    }
}

/// `A_k N(s; ŝ_k, Σ_k)` for the element of neighbourhood `h` (row-major 3×3)
/// at offset d: `Element::from_neighbourhood` and `FootprintConstants::term`
/// fused, with [`exp`] and one division fewer (1/q² once).
#[inline(always)]
fn term(t: &TermConstants, h: [f64; 9], d: [f64; 2]) -> f64 {
    let k = &t.k;
    let g = [
        central_f64(h[3], h[5], t.inv_2l),
        central_f64(h[1], h[7], t.inv_2l),
    ];
    let h0 = h[4];
    let hxx = (h[5] - 2.0 * h0 + h[3]) * t.inv_l2;
    let hyy = (h[7] - 2.0 * h0 + h[1]) * t.inv_l2;
    let hxy = (h[8] - h[6] - h[2] + h[0]) * 0.25 * t.inv_l2;
    let inv_q2 = 1.0 / (1.0 + g[0] * g[0] + g[1] * g[1]);
    let inv_q = inv_q2.sqrt();
    let p00 = (1.0 - g[0] * g[0] * inv_q2) * inv_q;
    let p01 = -g[0] * g[1] * inv_q2 * inv_q;
    let p11 = (1.0 - g[1] * g[1] * inv_q2) * inv_q;
    let j00 = -(p00 * hxx + p01 * hxy);
    let j01 = -(p00 * hxy + p01 * hyy);
    let j10 = -(p01 * hxx + p11 * hxy);
    let j11 = -(p01 * hxy + p11 * hyy);
    let b = k.beta;
    let ex = t.s[0] + g[0] * inv_q + b * (j00 * d[0] + j01 * d[1]);
    let ey = t.s[1] + g[1] * inv_q + b * (j10 * d[0] + j11 * d[1]);
    let (tt, r2) = (k.tau2, k.rough2);
    let jx = j00 * j00 + j01 * j01;
    let jy = j10 * j10 + j11 * j11;
    let a = r2 + tt * jx;
    let bb = tt * (j00 * j10 + j01 * j11);
    let c = r2 + tt * jy;
    let det_j = j00 * j11 - j01 * j10;
    let det = r2 * r2 + r2 * tt * (jx + jy) + tt * tt * det_j * det_j;
    let inv_det = 1.0 / det;
    let maha = (c * ex * ex - 2.0 * bb * ex * ey + a * ey * ey) * inv_det;
    let pos = (d[0] * d[0] + d[1] * d[1]) * k.inv_two_var;
    exp(-pos - 0.5 * maha) * inv_det.sqrt() * (0.5 / PI)
}

#[cfg(test)]
mod tests {
    use super::super::element::Element;
    use super::*;
    use std::f64::consts::LN_2;

    /// The polynomial against libm over the whole range the terms use, and
    /// NaN through.
    #[test]
    fn exp_matches_libm() {
        let mut worst: f64 = 0.0;
        let n = 200_000;
        for i in 0..=n {
            let x = -708.0 * (i as f64 / n as f64).powi(3) + 1e-3;
            let rel = (exp(x) / x.exp() - 1.0).abs();
            worst = worst.max(rel);
        }
        for x in [0.0, -1e-300, -0.5 * LN_2, 0.5 * LN_2, -1.0, -16.0, -707.9] {
            worst = worst.max((exp(x) / x.exp() - 1.0).abs());
        }
        eprintln!("exp: worst relative error {worst:.2e}");
        assert!(worst < 1e-15, "{worst:e}");
        assert!(exp(f64::NAN).is_nan());
        assert!(exp(-1e4) > 0.0 && exp(-1e4) < 1e-307);
    }

    /// A batched term equals `FootprintConstants::term` of the fitted element
    /// to 10⁻¹³ relative, on random neighbourhoods from flat to steep, and the
    /// queue sums all pushed terms across flushes.
    #[test]
    fn batched_terms_match_term() {
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let l = 0.7;
        let k = FootprintConstants::new(5.0, 0.004, 4.0, l);
        let mut worst: f64 = 0.0;
        let mut pending = Pending::new();
        let s = [0.01, -0.02];
        let t = TermConstants::new(&k, l, s);
        let mut want_sum = 0.0;
        let pushes = 3 * CAP + 5;
        for case in 0..pushes {
            let amp = [0.0, 1e-3, 0.02, 0.3][case % 4];
            let base = 100.0 * rnd();
            let n: [[f32; 3]; 3] =
                std::array::from_fn(|_| std::array::from_fn(|_| (base + amp * rnd()) as f32));
            let e = Element::from_neighbourhood(&n, l);
            // Offsets that put s near the element's mean, where terms matter.
            let d = [10.0 * rnd(), 10.0 * rnd()];
            let s_near = [e.normal[0] + 0.01 * rnd(), e.normal[1] + 0.01 * rnd()];
            let want = k.term(&e, d, s_near);
            let got = term(
                &TermConstants::new(&k, l, s_near),
                n.concat()
                    .try_into()
                    .map(|a: [f32; 9]| a.map(f64::from))
                    .unwrap(),
                d,
            );
            if want > 1e-300 {
                worst = worst.max((got / want - 1.0).abs());
            } else {
                assert!(got < 1e-290, "{got} vs {want}");
            }
            want_sum += k.term(&e, d, s);
            pending.push(&t, n, d);
        }
        let (sum, count) = pending.finish(&t);
        eprintln!("batched terms: worst relative error {worst:.2e}");
        assert!(worst < 1e-13, "{worst:e}");
        assert_eq!(count, pushes as u64);
        assert!(
            (sum - want_sum).abs() <= 1e-13 * want_sum,
            "{sum} vs {want_sum}"
        );
    }
}
