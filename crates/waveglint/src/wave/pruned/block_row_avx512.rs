//! [`BlockRow::sum_lanes`] for 16 lanes in AVX-512 intrinsics, the same
//! terms summed in the same order (the compiler kept the portable version's
//! accumulators and constants in memory, and called a function per group).
//! A leaf's four groups run straight-line; the disc test is a mask, which
//! zeroes the exponential's scaling (`vscalefps`). At random x_c this loop
//! waits on its table's bytes from L3 more than on its arithmetic
//! (BENCHMARKS.md). Oracle: `sum_lanes` at 16 lanes (`lane_widths_agree`).

use std::arch::x86_64::*;

use super::block_row::BlockRow;
use super::tables::{BLOCK2, PHASOR_IM, PHASOR_RE, SLOPE_X, SLOPE_Y};
use crate::simd::lanes::{EXP2_FLOOR, EXP2_FRACTION};
use crate::simd::Avx512;
use crate::wave::hierarchy::BLOCK;

/// The lanes of the second row of a group: rows 2g and 2g + 1 of a leaf go
/// to the low and high 8 lanes.
const HIGH_ROW: __mmask16 = 0xff00;

/// `_mm512_shuffle_f32x4` selector of 128-bit blocks 0, 1, 0, 1: the low
/// 8 lanes twice, one leaf's columns for both rows of a group.
pub(super) const LOW_HALF_TWICE: i32 = 0b01_00_01_00;

/// The four lane comparisons of the slope-box test all hold.
const ALL_GAPS: __mmask8 = 0b1111;

/// Group g's 16 lanes of a per-row value `v` of rows 2g and 2g + 1: the
/// first in the low half, the second in the high.
#[inline]
#[target_feature(enable = "avx2,fma,avx512f,avx512vl,avx512dq,popcnt")]
pub(super) fn pair(v: [f32; 2]) -> __m512 {
    _mm512_mask_mov_ps(_mm512_set1_ps(v[0]), HIGH_ROW, _mm512_set1_ps(v[1]))
}

impl<const W: usize> BlockRow<'_, W> {
    /// Lane i's x offset from its leaf's first column, `(i % BLOCK)·l`:
    /// both rows of a group hold the same columns.
    #[inline]
    #[target_feature(enable = "avx2,fma,avx512f,avx512vl,avx512dq,popcnt")]
    pub(super) fn offsets_avx512(&self) -> __m512 {
        _mm512_mul_ps(
            _mm512_setr_ps(
                0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0,
            ),
            _mm512_set1_ps(self.x.1 as f32),
        )
    }

    /// See the module docs; for `W = 16`.
    #[target_feature(enable = "avx2,fma,avx512f,avx512vl,avx512dq,popcnt")]
    pub(super) fn sum_avx512(&self, _: Avx512) -> ([f64; 2], u64) {
        const C: [f32; 6] = EXP2_FRACTION;
        let (x, l, w) = self.x;
        let offset = self.offsets_avx512();
        let dy2: [__m512; 4] =
            std::array::from_fn(|g| pair([self.dy2[2 * g], self.dy2[2 * g + 1]]));
        let groups = BLOCK / 2;
        let qr: [__m512; 4] =
            std::array::from_fn(|g| pair([self.q[0][2 * g][0], self.q[0][2 * g + 1][0]]));
        let qi: [__m512; 4] =
            std::array::from_fn(|g| pair([self.q[0][2 * g][1], self.q[0][2 * g + 1][1]]));
        let [ax, bx, by] = self.a.map(|v| _mm512_set1_ps(v));
        let r2 = _mm512_set1_ps(self.r2);
        let floor = _mm512_set1_ps(EXP2_FLOOR);
        let [sx_at, sy_at, pr_at, pi_at] =
            [SLOPE_X, SLOPE_Y, PHASOR_RE, PHASOR_IM].map(|p| p * BLOCK2);
        // The chord's leaves' data and column factors, whose bounds the
        // unchecked loads below rely on.
        let (first, last) = self.cols;
        let stride = self.tb.stride;
        assert!(
            W == 16
                && [sx_at, sy_at, pr_at, pi_at]
                    .iter()
                    .all(|&p| p + BLOCK2 <= stride)
        );
        let blocks = &self.tb.block_row(self.r0)[first * stride..(last + 1) * stride];
        let (cols_re, cols_im) = self
            .axes
            .cols_from(0, first * BLOCK, (last + 1 - first) * BLOCK);
        // `box_gaps` in four f64 lanes, with the same roundings: ξ3·b, then
        // ±(ξ3·b) ± ψ̄ (an exact ±1 product, one rounding).
        let (x3, p) = (self.t.xi3, self.t.psi);
        let x3 = _mm256_set1_pd(x3);
        let sign = _mm256_setr_pd(1.0, -1.0, 1.0, -1.0);
        let shift = _mm256_setr_pd(p[0], -p[0], p[1], -p[1]);
        let grow = _mm256_set1_pd(self.grow);
        let mut count = 0;
        let (mut acc_re, mut acc_im) = (_mm512_setzero_ps(), _mm512_setzero_ps());
        for bc in first..=last {
            // [b0, b1, b2, b3] → lanes [b0 + p0, −b1 − p0, b2 + p1, −b3 − p1]
            // up to order: the gaps of `box_gaps`, all ≤ grow to pass.
            let b = self.tree.leaf_box(bc, self.r0 / BLOCK);
            // SAFETY: `b` holds the four floats the load reads.
            let b = unsafe { _mm_loadu_ps(b.as_ptr()) };
            let b = _mm256_mul_pd(x3, _mm256_cvtps_pd(b));
            let gaps = _mm256_fmadd_pd(sign, b, shift);
            if _mm256_cmp_pd_mask::<_CMP_LE_OQ>(gaps, grow) != ALL_GAPS {
                continue;
            }
            let c0 = bc * BLOCK;
            let n = (w - c0).min(BLOCK);
            // Columns past the heightfield's edge never pass the disc test.
            let half = (1u16 << n) - 1;
            let columns: __mmask16 = half | half << BLOCK;
            let dx = _mm512_add_ps(_mm512_set1_ps(((c0 as f64 + 0.5) * l - x) as f32), offset);
            let dx2 = _mm512_mul_ps(dx, dx);
            let block = &blocks[(bc - first) * stride..][..stride];
            // SAFETY: `o` is below a part's offset plus BLOCK2 (its group's
            // 16 lanes end there), inside the block: checked by the assert.
            let at = |o: usize| unsafe { _mm512_loadu_ps(block.as_ptr().add(o)) };
            let (mut re, mut im) = (_mm512_setzero_ps(), _mm512_setzero_ps());
            for g in 0..groups {
                let d2 = _mm512_add_ps(dx2, dy2[g]);
                let inside = _mm512_mask_cmp_ps_mask::<_CMP_LE_OQ>(columns, d2, r2);
                count += inside.count_ones();
                let o = g * 16;
                let ex = _mm512_fmadd_ps(ax, at(sx_at + o), bx);
                let ey = _mm512_fmadd_ps(ax, at(sy_at + o), by);
                let e = _mm512_fnmsub_ps(ex, ex, _mm512_mul_ps(ey, ey));
                let e = _mm512_max_ps(e, floor);
                // f = e − round(e) in one instruction, then round(e) exactly.
                let f = _mm512_reduce_ps::<{ _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC }>(e);
                let k = _mm512_sub_ps(e, f);
                let mut poly = _mm512_set1_ps(C[5]);
                for &ck in C[..5].iter().rev() {
                    poly = _mm512_fmadd_ps(poly, f, _mm512_set1_ps(ck));
                }
                let amp = _mm512_maskz_scalef_ps(inside, poly, k);
                let tr = _mm512_mul_ps(amp, at(pr_at + o));
                let ti = _mm512_mul_ps(amp, at(pi_at + o));
                re = _mm512_fmadd_ps(qr[g], tr, re);
                re = _mm512_fnmadd_ps(qi[g], ti, re);
                im = _mm512_fmadd_ps(qr[g], ti, im);
                im = _mm512_fmadd_ps(qi[g], tr, im);
            }
            let at_col = (bc - first) * BLOCK;
            let dup = |v: &[f32]| {
                let v = &v[at_col..at_col + BLOCK];
                // SAFETY: `v` holds the 8 floats the load reads.
                let v = unsafe { _mm512_castps256_ps512(_mm256_loadu_ps(v.as_ptr())) };
                _mm512_shuffle_f32x4::<LOW_HALF_TWICE>(v, v)
            };
            let (cr, ci) = (dup(cols_re), dup(cols_im));
            acc_re = _mm512_fmadd_ps(cr, re, acc_re);
            acc_re = _mm512_fnmadd_ps(ci, im, acc_re);
            acc_im = _mm512_fmadd_ps(cr, im, acc_im);
            acc_im = _mm512_fmadd_ps(ci, re, acc_im);
        }
        let sum = |v: __m512| {
            let mut lanes = [0f32; 16];
            // SAFETY: `lanes` holds the 16 floats the store writes.
            unsafe { _mm512_storeu_ps(lanes.as_mut_ptr(), v) };
            lanes.iter().map(|&v| v as f64).sum::<f64>()
        };
        ([sum(acc_re), sum(acc_im)], count as u64)
    }
}
