//! The tabled single-wavelength kernel (a renderer's single-λ queries):
//! the disc's leaves taken block row by block row, so that what a block
//! row's leaves share (the rows' factors and offsets, the chord) is set up
//! once and a leaf costs its slope-box test, its lanes and one multiply-add
//! of its columns' factors into the row's sums (in f32, then f64 per block
//! row). Portable lanes here, AVX-512 intrinsics in `block_row_avx512.rs`.
//! Oracle: the untabled leaves and brute force (`tests/fast_path.rs`), and
//! the two lane widths against each other (`lane_widths_agree`).

use super::axes::Axes;
use super::spectral_row::{Steps, TABLED_STEPS};
use super::tables::{PhaseTables, BLOCK2, PHASOR_IM, PHASOR_RE, SLOPE_X, SLOPE_Y};
use super::traversal::{block_rows, BlockRowSpan};
use super::LeafConstants;
use crate::heightfield::Heightfield;
use crate::simd::lanes::{self, complex_mul_add};
use crate::simd::Avx512;
use crate::wave::hierarchy::{Hierarchy, BLOCK};
use crate::wave::query::TermConstants;
use crate::wave::slope_box::direction_meets_box;

/// `Σ_k T_k` over the disc around `p` (in the base tile) for each of the
/// tabled wavelengths of `t`, added to `sums` (real, imaginary; in `t`'s
/// order), and the number of kernels of the longest wavelength. One
/// wavelength runs [`BlockRow::sum_lanes`], a progression
/// `BlockRow::sum_steps_lanes` (`spectral_row.rs`); `avx512` selects their
/// intrinsics for `W = 2·BLOCK` lanes.
#[inline(always)]
pub(super) fn disc_tabled<const W: usize>(
    tb: &PhaseTables,
    (hf, tree): (&Heightfield, &Hierarchy),
    (p, axes): ([f64; 2], &Axes),
    (t, c): (&[TermConstants], &LeafConstants),
    avx512: Option<Avx512>,
    sums: &mut [[f64; 2]],
) -> u64 {
    let mut count = 0;
    let (l, w) = (hf.texel(), hf.width());
    let t0 = &t[0];
    let r = t0.radius;
    // The first step of a progression is its longest wavelength.
    let (first, progression) = match &c.progression {
        Some(pr) => (pr.order[0], Some(pr)),
        None => (0, None),
    };
    // 2^{−|a(ψ̄ + ξ3H')|²}, a² = 2π²σ_k² log₂e/λ²: the exponent's factors
    // folded into the slopes'.
    let a = (c.dir_factor[first] * std::f32::consts::LOG2_E).sqrt();
    let mut row = BlockRow::<W> {
        tb,
        tree,
        t: t0,
        grow: t[first].grow,
        axes,
        x: (p[0], l, w),
        a: [a * c.xi3, a * c.psi[0], a * c.psi[1]],
        r2: (r * r) as f32,
        r0: 0,
        cols: (0, 0),
        dy2: [f32::INFINITY; BLOCK],
        q: [[[0.0; 2]; BLOCK]; 2],
    };
    let sets = if progression.is_some() { 2 } else { 1 };
    let mut grows = [0.0; TABLED_STEPS];
    let steps = progression.map(|pr| {
        for (g, &o) in grows.iter_mut().zip(&pr.order) {
            *g = t[o].grow;
        }
        Steps {
            grows: &grows[..t.len()],
            ratios: pr.ratios(),
        }
    });
    let mut step_sums = [[0.0; 2]; TABLED_STEPS];
    let step_sums = &mut step_sums[..t.len()];
    let spans = block_rows(hf, tree, p, t0, row.grow);
    let shared = (p, l, sets, steps.as_ref(), avx512);
    // A progression's block row is summed while the next one's table data
    // is asked for (its leaves lie together, the next row's far away); one
    // wavelength's smaller rows run faster without (BENCHMARKS.md). Loops,
    // not closures: a closure's body is compiled without the SIMD level's
    // features (`simd/mod.rs`), and its `mul_add`s become calls to `fmaf`.
    if progression.is_none() {
        for span in spans {
            count += sum_block_row(&mut row, span, shared, sums, step_sums);
        }
        return count;
    }
    let mut pending: Option<BlockRowSpan> = None;
    for span in spans {
        tb.prefetch(span.rows[0], span.cols);
        if let Some(previous) = pending.replace(span) {
            count += sum_block_row(&mut row, previous, shared, sums, step_sums);
        }
    }
    if let Some(last) = pending {
        count += sum_block_row(&mut row, last, shared, sums, step_sums);
    }
    if let Some(pr) = progression {
        for (&o, s) in pr.order.iter().zip(step_sums.iter()) {
            add(&mut sums[o], *s);
        }
    }
    count
}

/// Sums block row `span` of [`disc_tabled`] into `sums` (one wavelength) or
/// `step_sums` (a progression's steps); returns its kernel count. `shared`:
/// x_c, the texel size, the sets of [`Axes`], a progression's steps and the
/// AVX-512 token.
#[inline(always)]
fn sum_block_row<const W: usize>(
    row: &mut BlockRow<'_, W>,
    span: BlockRowSpan,
    (p, l, sets, steps, avx512): ([f64; 2], f64, usize, Option<&Steps>, Option<Avx512>),
    sums: &mut [[f64; 2]],
    step_sums: &mut [[f64; 2]],
) -> u64 {
    let [r0, r1] = span.rows;
    // Per row: dy² and the row's factors (∞ and 0 past the heightfield).
    row.r0 = r0;
    row.cols = span.cols;
    for (k, dy2) in row.dy2.iter_mut().enumerate() {
        *dy2 = if r0 + k < r1 {
            let d = (((r0 + k) as f64 + 0.5) * l - p[1]) as f32;
            d * d
        } else {
            f32::INFINITY
        };
    }
    for (set, q) in row.q.iter_mut().enumerate().take(sets) {
        let rows = row.axes.rows(set, r0);
        for (k, q) in q.iter_mut().enumerate() {
            *q = if r0 + k < r1 { rows[k] } else { [0.0; 2] };
        }
    }
    match (steps, avx512) {
        #[cfg(target_arch = "x86_64")]
        (None, Some(token)) if W == 2 * BLOCK => {
            // SAFETY: the token proves this CPU runs AVX-512 (only
            // `simd::dispatch` makes one, after detecting it).
            let (s, n) = unsafe { row.sum_avx512(token) };
            add(&mut sums[0], s);
            n
        }
        (None, _) => {
            let (s, n) = row.sum_lanes();
            add(&mut sums[0], s);
            n
        }
        #[cfg(target_arch = "x86_64")]
        (Some(steps), Some(token)) if W == 2 * BLOCK => {
            // SAFETY: as above.
            unsafe { row.sum_steps_avx512(token, steps, step_sums) }
        }
        (Some(steps), _) => row.sum_steps_lanes(steps, step_sums),
    }
}

/// `sum += s`, complex.
#[inline(always)]
fn add(sum: &mut [f64; 2], s: [f64; 2]) {
    sum[0] += s[0];
    sum[1] += s[1];
}

/// Group `g`'s `W` lanes of part `part` (`SLOPE_X`, …) of a leaf's table
/// `block`: its rows `g·W/BLOCK` onwards, as the leaf loops hold them.
#[inline(always)]
pub(super) fn part_lanes<const W: usize>(block: &[f32], part: usize, g: usize) -> &[f32; W] {
    block[part * BLOCK2 + g * W..][..W]
        .try_into()
        .expect("W wide")
}

/// One block row of [`disc_tabled`]: what its leaves share, with lanes as
/// the leaf loops hold them (lane i of group g: row `r0 + g·W/BLOCK +
/// i / BLOCK`, column `i % BLOCK` of the leaf).
pub(super) struct BlockRow<'a, const W: usize> {
    pub tb: &'a PhaseTables,
    pub tree: &'a Hierarchy,
    /// The query's first term: ψ̄ and ξ3 for the slope-box test.
    pub t: &'a TermConstants,
    /// The slope-box test's reach: the longest wavelength's `grow`.
    pub grow: f64,
    pub axes: &'a Axes,
    /// x_c's first coordinate, the texel size and the heightfield's width.
    pub x: (f64, f64, usize),
    /// `a·ξ3`, `a·ψ̄x`, `a·ψ̄y`: the directional exponent in base 2 (of
    /// the longest wavelength).
    pub a: [f32; 3],
    /// The squared radius of the position cut.
    pub r2: f32,
    pub r0: usize,
    /// The leaf blocks of the chord, first and last.
    pub cols: (usize, usize),
    /// Per row of the block, dy² and the row's factors of each set of
    /// [`Axes`] (one, or two for a progression).
    pub dy2: [f32; BLOCK],
    pub q: [[[f32; 2]; BLOCK]; 2],
}

impl<const W: usize> BlockRow<'_, W> {
    /// The leaf's column block `bc` passes the slope-box test
    /// (`BlockRow::sum_avx512` makes the same test in f64 lanes).
    #[inline(always)]
    fn meets(&self, bc: usize) -> bool {
        direction_meets_box(self.t, self.tree.leaf_box(bc, self.r0 / BLOCK), self.grow)
    }

    /// Lane i's x offset from the leaf's first column, `(i % BLOCK)·l`.
    #[inline(always)]
    pub(super) fn offsets(&self) -> [f32; W] {
        let lf = self.x.1 as f32;
        std::array::from_fn(|i| (i % BLOCK) as f32 * lf)
    }

    /// Per group of the leaf loops' rows (lane i of group g: row
    /// `g·W/BLOCK + i / BLOCK` of the block row), each lane's dy², and
    /// whether any of the group's rows meets the disc.
    #[inline(always)]
    pub(super) fn group_dy2(&self) -> ([[f32; W]; BLOCK], [bool; BLOCK]) {
        let group = W / BLOCK;
        let mut dy2 = [[f32::INFINITY; W]; BLOCK];
        let mut live = [false; BLOCK];
        for g in 0..BLOCK / group {
            for sub in 0..group {
                let k = g * group + sub;
                live[g] |= self.dy2[k] <= self.r2;
                dy2[g][sub * BLOCK..][..BLOCK].fill(self.dy2[k]);
            }
        }
        (dy2, live)
    }

    /// Writes the rows' factors of set `set` of [`Axes`] into `q` by lane
    /// as [`BlockRow::group_dy2`] spreads dy², per group real and imaginary
    /// parts. In place: returned by value, the spectral kernel's lanes were
    /// no longer vectorised (twice the instructions at AVX2).
    // An iterator over `q` in place of the index changed the code of both
    // SIMD levels' kernels, so the index stays.
    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    pub(super) fn group_factors(&self, set: usize, q: &mut [[[f32; W]; 2]; BLOCK]) {
        let group = W / BLOCK;
        for g in 0..BLOCK / group {
            for sub in 0..group {
                let k = g * group + sub;
                for (part, lanes) in q[g].iter_mut().enumerate() {
                    lanes[sub * BLOCK..][..BLOCK].fill(self.q[set][k][part]);
                }
            }
        }
    }

    /// Lane i's dx² from x_c in the leaf whose first column is `c0`,
    /// `(dx0 + offset_i)²`; ∞ for columns past the heightfield's edge, which
    /// thus never pass the disc test.
    #[inline(always)]
    pub(super) fn dx2(&self, c0: usize, offset: &[f32; W]) -> [f32; W] {
        let (x, l, w) = self.x;
        let n = (w - c0).min(BLOCK);
        let dx0 = ((c0 as f64 + 0.5) * l - x) as f32;
        let mut dx2 = [0f32; W];
        for i in 0..W {
            let dx = dx0 + offset[i];
            dx2[i] = dx * dx;
        }
        if n < BLOCK {
            for (i, d) in dx2.iter_mut().enumerate() {
                if i % BLOCK >= n {
                    *d = f32::INFINITY;
                }
            }
        }
        dx2
    }

    /// `Σ_k T_k` over the row's leaves that pass the slope-box test, and the
    /// number of kernels, in plain lanes: per texel
    /// `amp = 2^{−(a ξ3 H'x + a ψ̄x)² − (a ξ3 H'y + a ψ̄y)²}` inside the disc
    /// (`dx² + dy² ≤ r²`), times the table's phasor and the row's factor,
    /// summed over the leaf's rows; then the leaf's columns times their
    /// factors.
    #[inline(always)]
    pub(super) fn sum_lanes(&self) -> ([f64; 2], u64) {
        let group = W / BLOCK;
        let offset = self.offsets();
        let (dy2, live) = self.group_dy2();
        let mut q = [[[0f32; W]; 2]; BLOCK];
        self.group_factors(0, &mut q);
        let [ax, bx, by] = self.a;
        let mut count = [0f32; W];
        let (mut acc_re, mut acc_im) = ([0f32; W], [0f32; W]);
        for bc in self.cols.0..=self.cols.1 {
            if !self.meets(bc) {
                continue;
            }
            let c0 = bc * BLOCK;
            let dx2 = self.dx2(c0, &offset);
            let block = self.tb.block(c0, self.r0);
            let (mut re, mut im) = ([0f32; W], [0f32; W]);
            for g in 0..BLOCK / group {
                if !live[g] {
                    continue;
                }
                // Not `[..].map(..)`: that stayed a call per group (8% of a
                // tabled query's time, BENCHMARKS.md).
                let sx = part_lanes::<W>(block, SLOPE_X, g);
                let sy = part_lanes::<W>(block, SLOPE_Y, g);
                let pr = part_lanes::<W>(block, PHASOR_RE, g);
                let pi = part_lanes::<W>(block, PHASOR_IM, g);
                for i in 0..W {
                    let ex = ax.mul_add(sx[i], bx);
                    let ey = ax.mul_add(sy[i], by);
                    let inside = if dx2[i] + dy2[g][i] <= self.r2 {
                        1.0
                    } else {
                        0.0
                    };
                    count[i] += inside;
                    let amp = inside * lanes::exp2(-ex.mul_add(ex, ey * ey));
                    let rotated = [q[g][0][i], q[g][1][i]];
                    complex_mul_add(
                        [&mut re[i], &mut im[i]],
                        rotated,
                        [amp * pr[i], amp * pi[i]],
                    );
                }
            }
            // The leaf's columns times their factors, into the row's sums
            // (lane i holds column i % BLOCK).
            let (cr, ci) = self.axes.cols(0, c0);
            for i in 0..W {
                let factor = [cr[i % BLOCK], ci[i % BLOCK]];
                complex_mul_add([&mut acc_re[i], &mut acc_im[i]], factor, [re[i], im[i]]);
            }
        }
        let mut sum = [0.0; 2];
        for i in 0..W {
            sum[0] += acc_re[i] as f64;
            sum[1] += acc_im[i] as f64;
        }
        (sum, lanes::lane_sum(&count) as u64)
    }
}
