//! `BlockRow::sum_steps_lanes` (`spectral_row.rs`) for 16 lanes in
//! AVX-512 intrinsics: the same terms and recurrences. A leaf's four groups
//! of two rows set up their first term, step factor and ratio straight-line,
//! then run their recurrences side by side, one step at a time for all four,
//! so that four independent chains of complex multiplies are in flight; each
//! step's block-row sums stay in a register pair while the groups add to
//! them. Oracle: `sum_steps_lanes` at 16 lanes (`lane_widths_agree`).

use std::arch::x86_64::*;

use super::block_row::BlockRow;
use super::block_row_avx512::{pair, LOW_HALF_TWICE};
use super::spectral_row::{Steps, TABLED_STEPS};
use super::tables::{BLOCK2, PHASOR_IM, PHASOR_RE, SLOPE_X, SLOPE_Y, STEP_IM, STEP_RE};
use crate::simd::lanes::{EXP2_FLOOR, EXP2_FRACTION, EXP2_TAYLOR};
use crate::simd::Avx512;
use crate::wave::hierarchy::BLOCK;

/// A complex value in two registers of 16 lanes, real and imaginary parts.
type Complex = [__m512; 2];

impl<const W: usize> BlockRow<'_, W> {
    /// See the module docs; for `W = 16`.
    #[target_feature(enable = "avx2,fma,avx512f,avx512vl,avx512dq,popcnt")]
    pub(super) fn sum_steps_avx512(&self, _: Avx512, steps: &Steps, sums: &mut [[f64; 2]]) -> u64 {
        let n = steps.grows.len();
        let (x, l, w) = self.x;
        let offset = self.offsets_avx512();
        let dy2: [__m512; 4] =
            std::array::from_fn(|g| pair([self.dy2[2 * g], self.dy2[2 * g + 1]]));
        let rows: [[Complex; 4]; 2] = std::array::from_fn(|set| {
            std::array::from_fn(|g| {
                let q = &self.q[set];
                [0, 1].map(|part| pair([q[2 * g][part], q[2 * g + 1][part]]))
            })
        });
        let [ax, bx, by] = self.a.map(|v| _mm512_set1_ps(v));
        let [r1, r2] = steps.ratios.map(|v| _mm512_set1_ps(v));
        let r2_disc = _mm512_set1_ps(self.r2);
        let floor = _mm512_set1_ps(EXP2_FLOOR);
        // 2^{−e} for e ≥ 0 in the lanes of `keep` (0 in the others), as
        // `lanes::exp2` (coefficients `c`): f = x − round(x), then 2^f by
        // its polynomial times 2^round(x) (`vscalefps`).
        let exp2 = |e: __m512, keep: __mmask16, c: &[f32]| {
            let x = _mm512_max_ps(_mm512_sub_ps(_mm512_setzero_ps(), e), floor);
            let f = _mm512_reduce_ps::<{ _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC }>(x);
            let k = _mm512_sub_ps(x, f);
            let (last, rest) = c.split_last().expect("coefficients");
            let mut poly = _mm512_set1_ps(*last);
            for &ck in rest.iter().rev() {
                poly = _mm512_fmadd_ps(poly, f, _mm512_set1_ps(ck));
            }
            _mm512_maskz_scalef_ps(keep, poly, k)
        };
        let mul = |[ar, ai]: Complex, [br, bi]: Complex| -> Complex {
            [
                _mm512_fmsub_ps(ar, br, _mm512_mul_ps(ai, bi)),
                _mm512_fmadd_ps(ar, bi, _mm512_mul_ps(ai, br)),
            ]
        };
        let scale =
            |a: __m512, [r, i]: Complex| -> Complex { [_mm512_mul_ps(a, r), _mm512_mul_ps(a, i)] };
        let parts = [SLOPE_X, SLOPE_Y, PHASOR_RE, PHASOR_IM, STEP_RE, STEP_IM].map(|p| p * BLOCK2);
        let (first, last) = self.cols;
        let stride = self.tb.stride;
        assert!(W == 16 && n <= TABLED_STEPS && sums.len() == n);
        assert!(parts.iter().all(|&p| p + BLOCK2 <= stride));
        let blocks = &self.tb.block_row(self.r0)[first * stride..(last + 1) * stride];
        let n_cols = (last + 1 - first) * BLOCK;
        let cols = [0, 1].map(|set| self.axes.cols_from(set, first * BLOCK, n_cols));
        // `box_gaps` in four f64 lanes, as in `block_row_avx512.rs`.
        let (x3, p) = (self.t.xi3, self.t.psi);
        let x3 = _mm256_set1_pd(x3);
        let sign = _mm256_setr_pd(1.0, -1.0, 1.0, -1.0);
        let shift = _mm256_setr_pd(p[0], -p[0], p[1], -p[1]);
        let mut count = 0;
        let mut acc = [[_mm512_setzero_ps(); 2]; TABLED_STEPS];
        for bc in first..=last {
            let b = self.tree.leaf_box(bc, self.r0 / BLOCK);
            // SAFETY: `b` holds the four floats the load reads.
            let b = unsafe { _mm_loadu_ps(b.as_ptr()) };
            let gaps = _mm256_fmadd_pd(sign, _mm256_mul_pd(x3, _mm256_cvtps_pd(b)), shift);
            let mut g4 = [0f64; 4];
            // SAFETY: `g4` holds the four doubles the store writes.
            unsafe { _mm256_storeu_pd(g4.as_mut_ptr(), gaps) };
            let m = steps.active(g4[0].max(g4[1]).max(g4[2]).max(g4[3]));
            if m == 0 {
                continue;
            }
            let c0 = bc * BLOCK;
            let half = (1u16 << (w - c0).min(BLOCK)) - 1;
            let columns: __mmask16 = half | half << BLOCK;
            let dx = _mm512_add_ps(_mm512_set1_ps(((c0 as f64 + 0.5) * l - x) as f32), offset);
            let dx2 = _mm512_mul_ps(dx, dx);
            let block = &blocks[(bc - first) * stride..][..stride];
            // SAFETY: `o` is below a part's offset plus BLOCK2 (its group's
            // 16 lanes end there), inside the block: checked by the asserts.
            let at = |o: usize| unsafe { _mm512_loadu_ps(block.as_ptr().add(o)) };
            let at_col = (bc - first) * BLOCK;
            let dup = |v: &[f32]| {
                let v = &v[at_col..at_col + BLOCK];
                // SAFETY: `v` holds the 8 floats the load reads.
                let v = unsafe { _mm512_castps256_ps512(_mm256_loadu_ps(v.as_ptr())) };
                _mm512_shuffle_f32x4::<LOW_HALF_TWICE>(v, v)
            };
            let col: [Complex; 2] = cols.map(|(re, im)| [dup(re), dup(im)]);
            let mut z = [[_mm512_setzero_ps(); 2]; 4];
            let mut wf = [[_mm512_setzero_ps(); 2]; 4];
            let mut q = [_mm512_setzero_ps(); 4];
            for g in 0..4 {
                let inside = _mm512_mask_cmp_ps_mask::<_CMP_LE_OQ>(
                    columns,
                    _mm512_add_ps(dx2, dy2[g]),
                    r2_disc,
                );
                count += inside.count_ones();
                let o = g * 16;
                let [sx, sy, pr, pi, sr, si] = parts.map(|part| at(part + o));
                let ex = _mm512_fmadd_ps(ax, sx, bx);
                let ey = _mm512_fmadd_ps(ax, sy, by);
                let e = _mm512_fmadd_ps(ex, ex, _mm512_mul_ps(ey, ey));
                let first_term = mul([pr, pi], mul(rows[0][g], col[0]));
                z[g] = scale(exp2(e, inside, &EXP2_FRACTION), first_term);
                let step = mul([sr, si], mul(rows[1][g], col[1]));
                wf[g] = scale(exp2(_mm512_mul_ps(r1, e), !0, &EXP2_TAYLOR), step);
                q[g] = exp2(_mm512_mul_ps(r2, e), !0, &EXP2_TAYLOR);
            }
            for (j, acc) in acc.iter_mut().enumerate().take(m) {
                let sum = |part: usize| {
                    let a = _mm512_add_ps(z[0][part], z[1][part]);
                    let b = _mm512_add_ps(z[2][part], z[3][part]);
                    _mm512_add_ps(acc[part], _mm512_add_ps(a, b))
                };
                *acc = [sum(0), sum(1)];
                if j + 1 < m {
                    for g in 0..4 {
                        z[g] = mul(z[g], wf[g]);
                        wf[g] = scale(q[g], wf[g]);
                    }
                }
            }
        }
        let to_f64 = |v: __m512| {
            let lo = _mm512_cvtps_pd(_mm512_castps512_ps256(v));
            let hi = _mm512_cvtps_pd(_mm512_extractf32x8_ps::<1>(v));
            _mm512_reduce_add_pd(_mm512_add_pd(lo, hi))
        };
        for (s, a) in sums.iter_mut().zip(&acc) {
            s[0] += to_f64(a[0]);
            s[1] += to_f64(a[1]);
        }
        count as u64
    }
}
