//! The tabled spectral kernel (a renderer's default: wavenumbers in
//! arithmetic progression, `k_j = k_0 + jΔ`): one block row's terms for
//! every wavelength from one pass over its leaves. Per texel, from the
//! table's slopes and phasors `P = e^{−i2πξ3Hk_0}` and `S = e^{−i2πξ3HΔ}`
//! and the query's row and column factors at k_0 and at Δ,
//!
//! `z_0 = 2^{−e} · P · R_0 C_0`,  `w_0 = 2^{−r_1 e} · S · R_Δ C_Δ`,  `q = 2^{−r_2 e}`,
//!
//! with `e = a²|ψ̄ + ξ3H'|²` in base 2 for k_0; then step j adds z_j to
//! wavelength j's sum and `z_{j+1} = z_j w_j`, `w_{j+1} = w_j q`
//! (docs/physics.md, "Spectral queries": the same recurrences as
//! `progression.rs`, with the phases from the tables). Three exponentials
//! (ρ_1 and q by `lanes::exp2_taylor`, unbiased near 1, since the steps
//! raise them to powers), no sine or cosine, and a complex multiply and two
//! multiplies a step;
//! the leaf's groups of rows are independent chains. Portable lanes here,
//! AVX-512 intrinsics in `spectral_row_avx512.rs`. Oracle: the untabled
//! recurrences, separate single-wavelength queries and brute force
//! (`tests/fast_path.rs`), and the lane widths against each other
//! (`lane_widths_agree`).

use super::block_row::{part_lanes, BlockRow};

use super::tables::{PHASOR_IM, PHASOR_RE, SLOPE_X, SLOPE_Y, STEP_IM, STEP_RE};
use crate::simd::lanes::{self, complex_mul};
use crate::wave::hierarchy::BLOCK;
use crate::wave::slope_box::box_excess;

/// The most wavelengths the tabled spectral kernel takes: one block row's
/// sums of each live on the stack.
pub(super) const TABLED_STEPS: usize = 16;

/// What the kernel needs of a progression besides the block row.
pub(super) struct Steps<'a> {
    /// Each step's `grow`, non-increasing (ascending wavenumbers).
    pub grows: &'a [f64],
    /// `r_1 = (k_1² − k_0²)/k_0²` and `r_2 = 2Δ²/k_0²`: the exponents of ρ_1
    /// and q in units of z_0's.
    pub ratios: [f32; 2],
}

impl Steps<'_> {
    /// The steps a leaf whose slope box lies `excess` outside ψ̄'s adds to:
    /// those whose `grow` reaches it, a prefix.
    #[inline(always)]
    pub fn active(&self, excess: f64) -> usize {
        self.grows.iter().take_while(|&&g| excess <= g).count()
    }
}

impl<const W: usize> BlockRow<'_, W> {
    /// `Σ_k T_kj` over the row's leaves for every step j of `steps`, added
    /// to `sums[j]` (real, imaginary), and the number of kernels of the
    /// first step (the longest wavelength), in plain lanes.
    #[inline(always)]
    pub(super) fn sum_steps_lanes(&self, steps: &Steps, sums: &mut [[f64; 2]]) -> u64 {
        let group = W / BLOCK;
        let groups = BLOCK / group;
        let offset = self.offsets();
        let (dy2, live) = self.group_dy2();
        // Both sets of the rows' factors: at k_0 and at Δ.
        let mut rows = [[[[0f32; W]; 2]; BLOCK]; 2];
        for (set, factors) in rows.iter_mut().enumerate() {
            self.group_factors(set, factors);
        }
        let [ax, bx, by] = self.a;
        let [r1, r2] = steps.ratios;
        let n = steps.grows.len();
        assert!(n <= TABLED_STEPS && sums.len() == n);
        let mut acc = [[[0f32; W]; 2]; TABLED_STEPS];
        let mut count = [0f32; W];
        for bc in self.cols.0..=self.cols.1 {
            let b = self.tree.leaf_box(bc, self.r0 / BLOCK);
            let m = steps.active(box_excess(self.t, b));
            if m == 0 {
                continue;
            }
            let c0 = bc * BLOCK;
            let dx2 = self.dx2(c0, &offset);
            let block = self.tb.block(c0, self.r0);
            let cols = [self.axes.cols(0, c0), self.axes.cols(1, c0)];
            // Each live group's first term z, step factor w and ratio q, at
            // its rank k among the live groups.
            let mut z = [[[0f32; W]; 2]; BLOCK];
            let mut wf = [[[0f32; W]; 2]; BLOCK];
            let mut qf = [[0f32; W]; BLOCK];
            let mut n_live = 0;
            for (k, g) in (0..groups).filter(|&g| live[g]).enumerate() {
                n_live = k + 1;
                // Part by part, not `[..].map(..)`, as in `BlockRow::sum_lanes`.
                let sx = part_lanes::<W>(block, SLOPE_X, g);
                let sy = part_lanes::<W>(block, SLOPE_Y, g);
                let pr = part_lanes::<W>(block, PHASOR_RE, g);
                let pi = part_lanes::<W>(block, PHASOR_IM, g);
                let sr = part_lanes::<W>(block, STEP_RE, g);
                let si = part_lanes::<W>(block, STEP_IM, g);
                for i in 0..W {
                    let ex = ax.mul_add(sx[i], bx);
                    let ey = ax.mul_add(sy[i], by);
                    let e = ex.mul_add(ex, ey * ey);
                    let inside = if dx2[i] + dy2[g][i] <= self.r2 {
                        1.0
                    } else {
                        0.0
                    };
                    count[i] += inside;
                    let factor = |set: usize| {
                        let (cr, ci) = cols[set];
                        let row = [rows[set][g][0][i], rows[set][g][1][i]];
                        complex_mul(row, [cr[i % BLOCK], ci[i % BLOCK]])
                    };
                    let a0 = inside * lanes::exp2(-e);
                    let [zr, zi] = complex_mul([pr[i], pi[i]], factor(0));
                    [z[k][0][i], z[k][1][i]] = [a0 * zr, a0 * zi];
                    let rho = lanes::exp2_taylor(-(r1 * e));
                    let [wr, wi] = complex_mul([sr[i], si[i]], factor(1));
                    [wf[k][0][i], wf[k][1][i]] = [rho * wr, rho * wi];
                    qf[k][i] = lanes::exp2_taylor(-(r2 * e));
                }
            }
            // Two live groups at a time, their z, w and q kept in registers
            // through the steps: independent chains in flight (1.1× against
            // one, 1.3× against the steps taken across all groups in memory;
            // BENCHMARKS.md, "The tabled block row without a call per
            // group"). Each step's sum still adds the groups in order.
            for k in (0..n_live).step_by(2) {
                let g1 = (k + 1 < n_live).then_some(k + 1);
                let (mut z0, mut w0, q0) = (z[k], wf[k], qf[k]);
                let (mut z1, mut w1, q1) = match g1 {
                    Some(g) => (z[g], wf[g], qf[g]),
                    None => ([[0f32; W]; 2], [[0f32; W]; 2], [0f32; W]),
                };
                for (j, acc) in acc.iter_mut().enumerate().take(m) {
                    for i in 0..W {
                        acc[0][i] += z0[0][i];
                        acc[1][i] += z0[1][i];
                    }
                    if g1.is_some() {
                        for i in 0..W {
                            acc[0][i] += z1[0][i];
                            acc[1][i] += z1[1][i];
                        }
                    }
                    if j + 1 < m {
                        for i in 0..W {
                            [z0[0][i], z0[1][i]] =
                                complex_mul([z0[0][i], z0[1][i]], [w0[0][i], w0[1][i]]);
                            w0[0][i] *= q0[i];
                            w0[1][i] *= q0[i];
                            [z1[0][i], z1[1][i]] =
                                complex_mul([z1[0][i], z1[1][i]], [w1[0][i], w1[1][i]]);
                            w1[0][i] *= q1[i];
                            w1[1][i] *= q1[i];
                        }
                    }
                }
            }
        }
        for (s, a) in sums.iter_mut().zip(&acc) {
            for part in 0..2 {
                s[part] += a[part].iter().map(|&v| v as f64).sum::<f64>();
            }
        }
        lanes::lane_sum(&count) as u64
    }
}
