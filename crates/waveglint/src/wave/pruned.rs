//! The `wave` evaluator: Gabor kernels with hierarchical pruning (paper §5),
//! for one wavelength or several sharing one traversal.

use std::f64::consts::{PI, TAU};

use super::hierarchy::{Hierarchy, BLOCK};
use super::lanes::{self, Simd};
use super::query::{TermConstants, CUT_SIGMAS};
use rayon::prelude::*;

use std::cell::RefCell;

use crate::heightfield::Heightfield;
use crate::quadtree::{periodic_copies, Quadtree};

/// `f_r ≈ ξ1 |Σ_k T_k|²` for each wavelength of `t` (one [`TermConstants`]
/// per wavelength, same directions and model), over the kernels that
/// survive pruning, written to `out`. Returns the number of kernels evaluated
/// for the longest wavelength.
///
/// A node is skipped when its texel centres all miss the disc of radius
/// `CUT_SIGMAS·σ_c` around x_c, or when ψ̄ lies outside `−ξ3·(slope box)`
/// grown by `CUT_SIGMAS·λ/(2πσ_k)`. The traversal uses the longest
/// wavelength, whose window is the widest; each leaf then adds its terms only
/// to the wavelengths whose own window it meets, so the result for every
/// wavelength is exactly that of a query for it alone (a leaf's box lies
/// inside its ancestors', so passing the leaf test implies passing theirs).
/// Each periodic copy of the heightfield that meets the disc is traversed with
/// x_c moved into the base tile. Leaves are evaluated in f32 with positions
/// relative to x_c (PHYSICS.md: phases stay exact only that way).
pub(crate) fn eval(
    hf: &Heightfield,
    tree: &Hierarchy,
    center: [f64; 2],
    t: &[TermConstants],
    out: &mut [f64],
    tables: Option<&PhaseTables>,
) -> u64 {
    let simd = match Simd::detect() {
        // One wavelength without tables measured faster with the AVX2 code.
        Simd::Avx512 if tables.is_none() && t.len() == 1 => Simd::Avx2,
        simd => simd,
    };
    SCRATCH.with_borrow_mut(|s| match simd {
        // SAFETY: `Simd::detect` reports only what the CPU runs.
        #[cfg(target_arch = "x86_64")]
        Simd::Avx512 => unsafe { eval_avx512(s, hf, tree, center, t, out, tables) },
        #[cfg(target_arch = "x86_64")]
        Simd::Avx2 => unsafe { eval_avx2(s, hf, tree, center, t, out, tables) },
        _ => eval_impl::<BLOCK>(s, hf, tree, center, t, out, tables),
    })
}

/// [`eval`] compiled with AVX-512: leaf rows go two at a time, in 16 lanes.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma,avx512f,avx512vl")]
unsafe fn eval_avx512(
    s: &mut Scratch,
    hf: &Heightfield,
    tree: &Hierarchy,
    center: [f64; 2],
    t: &[TermConstants],
    out: &mut [f64],
    tables: Option<&PhaseTables>,
) -> u64 {
    eval_impl::<MAX_LANES>(s, hf, tree, center, t, out, tables)
}

/// [`eval`] compiled with AVX2 and FMA: one leaf row in 8 lanes.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn eval_avx2(
    s: &mut Scratch,
    hf: &Heightfield,
    tree: &Hierarchy,
    center: [f64; 2],
    t: &[TermConstants],
    out: &mut [f64],
    tables: Option<&PhaseTables>,
) -> u64 {
    eval_impl::<BLOCK>(s, hf, tree, center, t, out, tables)
}

/// The most lanes a leaf loop uses: two rows of a leaf block, one AVX-512
/// register of f32.
const MAX_LANES: usize = 2 * BLOCK;

/// One wavelength's lane accumulators, real and imaginary parts; lane i
/// holds column `i % BLOCK` of the leaf (a loop of W lanes uses the first W).
type Lanes = [[f32; MAX_LANES]; 2];

/// Per-thread buffers of [`eval`], kept between queries: a renderer makes
/// millions, and their allocations showed in the profile.
#[derive(Default)]
struct Scratch {
    axes: Axes,
    consts: LeafConstants,
    table_index: Vec<usize>,
    grows: Vec<f64>,
    /// Per wavelength, f64 sums of the terms by leaf column (real, imaginary).
    acc: Vec<[[f64; BLOCK]; 2]>,
    lanes: Vec<Lanes>,
    active: Vec<usize>,
    leaves: Vec<([usize; 4], [f32; 4])>,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::default();
}

/// [`eval`] with leaf loops `W` lanes wide (`BLOCK` or `2·BLOCK`: one or
/// two rows of a leaf block a vector).
#[inline(always)]
fn eval_impl<const W: usize>(
    s: &mut Scratch,
    hf: &Heightfield,
    tree: &Hierarchy,
    center: [f64; 2],
    t: &[TermConstants],
    out: &mut [f64],
    tables: Option<&PhaseTables>,
) -> u64 {
    debug_assert_eq!(t.len(), out.len());
    let Scratch {
        axes,
        consts,
        table_index,
        grows,
        acc,
        lanes,
        active,
        leaves,
    } = s;
    // The tabled leaf loop serves a query only when every wavelength has its table.
    let tabled = tables.filter(|tb| tb.lookup(t, table_index));
    let sigma_k = 0.5 * hf.texel();
    let t0 = &t[0];
    let r = t0.radius;
    grows.clear();
    grows.extend(
        t.iter()
            .map(|tj| CUT_SIGMAS / (2.0 * PI * sigma_k * tj.inv_lambda)),
    );
    let grow_max = grows.iter().cloned().fold(0.0, f64::max);
    consts.set(t);
    debug_assert!(t.iter().all(|tj| tj.psi == t0.psi && tj.xi3 == t0.xi3));
    acc.clear();
    acc.resize(t.len(), [[0.0; BLOCK]; 2]);
    lanes.resize(t.len(), [[0.0; MAX_LANES]; 2]);
    let mut count = 0;
    for (_, local) in periodic_copies(hf.extent(), center, r) {
        if tabled.is_some() {
            axes.build(hf, local, r, t);
        }
        if let (Some(tb), [t0]) = (tabled, t) {
            let (sum, n) = disc_tabled::<W>(
                tb,
                table_index[0],
                hf,
                tree,
                local,
                (t0, grows[0]),
                consts,
                axes,
            );
            acc[0][0][0] += sum[0];
            acc[0][1][0] += sum[1];
            count += n;
            continue;
        }
        // The leaves that survive, first: the tabled loop then fetches each
        // leaf's data while it evaluates the one before.
        leaves_meeting(hf, tree, local, r, t0, grow_max, leaves);
        for (k, &(range, b)) in leaves.iter().enumerate() {
            // The wavelengths share ψ̄ and ξ3, so one distance serves all.
            let excess = box_excess(t0, b);
            active.clear();
            active.extend((0..t.len()).filter(|&j| excess <= grows[j]));
            for &j in active.iter() {
                lanes[j] = [[0.0; MAX_LANES]; 2];
            }
            if let Some(tb) = tabled {
                if let Some(&([c0, _, r0, _], _)) = leaves.get(k + 1) {
                    tb.prefetch(c0, r0, table_index);
                }
                count += leaf_tabled::<W>(
                    tb,
                    table_index,
                    hf,
                    range,
                    local,
                    r,
                    consts,
                    active,
                    lanes,
                    axes,
                );
                // Σ_columns (column factor) × (sum over the rows), column by
                // column into f64 accumulators.
                for &j in active.iter() {
                    let (cr, ci) = axes.cols(j, range[0]);
                    let [lr, li] = &lanes[j];
                    let (mut pr, mut pi) = ([0f32; BLOCK], [0f32; BLOCK]);
                    for i in 0..BLOCK {
                        let (re, im) = (lr[i] + lr[BLOCK + i], li[i] + li[BLOCK + i]);
                        pr[i] = cr[i].mul_add(re, -ci[i] * im);
                        pi[i] = cr[i].mul_add(im, ci[i] * re);
                    }
                    let [ar, ai] = &mut acc[j];
                    for i in 0..BLOCK {
                        ar[i] += pr[i] as f64;
                        ai[i] += pi[i] as f64;
                    }
                }
            } else {
                if let Some(&(next, _)) = leaves.get(k + 1) {
                    prefetch_rows(hf, next);
                }
                let active_steps = consts
                    .progression
                    .as_ref()
                    .map_or(0, |p| p.active_steps(|j| excess <= grows[j]));
                count += match &consts.progression {
                    Some(p) if W == MAX_LANES => {
                        leaf_pairs(hf, range, local, r, (consts, p), active_steps, lanes)
                    }
                    _ => leaf(hf, range, local, r, consts, (active, active_steps), lanes),
                };
                // Column by column into f64, as the tabled loop does: no
                // horizontal sum per leaf.
                for &j in active.iter() {
                    for (a, l) in acc[j].iter_mut().zip(&lanes[j]) {
                        let folded: [f32; BLOCK] = std::array::from_fn(|i| l[i] + l[BLOCK + i]);
                        for i in 0..BLOCK {
                            a[i] += folded[i] as f64;
                        }
                    }
                }
            }
        }
    }
    for ((o, a), tj) in out.iter_mut().zip(acc.iter()).zip(t) {
        let [re, im] = a.map(|column| column.iter().sum::<f64>());
        *o = tj.xi1 * tj.norm2 * (re * re + im * im);
    }
    count
}

/// One tabled wavelength's `Σ_k T_k` over the disc around `p` (in the base
/// tile) and the number of kernels: [`leaf_tabled`]'s terms, with the
/// leaves taken block row by block row, so that what a block row's leaves
/// share (the rows' factors and offsets, the chord) is set up once and a
/// leaf costs its slope-box test, its lanes and one multiply-add of its
/// columns' factors into the row's sums (in f32, then f64 per block row);
/// `grow` is the directional window's growth. For the renderer's
/// queries the per-leaf setup of the general loop cost as much as the
/// terms themselves.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn disc_tabled<const W: usize>(
    tb: &PhaseTables,
    table: usize,
    hf: &Heightfield,
    tree: &Hierarchy,
    p: [f64; 2],
    (t, grow): (&TermConstants, f64),
    c: &LeafConstants,
    axes: &Axes,
) -> ([f64; 2], u64) {
    let mut sum = [0.0f64; 2];
    let mut count = 0;
    if !direction_meets_box(t, tree.slope_box(tree.root()), grow) {
        return (sum, 0);
    }
    let (l, w, h) = (hf.texel(), hf.width(), hf.height());
    let r = t.radius;
    let rw = widened(r, l);
    let span = |a: f64, b: f64, n: usize| texel_span(a, b, n, l);
    let Some((row_lo, row_hi)) = span(p[1] - rw, p[1] + rw, h) else {
        return (sum, 0);
    };
    // 2^{−|a(ψ̄ + ξ3H')|²}, a² = 2π²σ_k² log₂e/λ², as in `leaf_tabled`.
    let a = (c.dir_factor[0] * std::f32::consts::LOG2_E).sqrt();
    let mut row = BlockRow::<W> {
        tb,
        parts: [2 + 2 * table, 3 + 2 * table],
        tree,
        t,
        grow,
        axes,
        x: (p[0], l, w),
        a: [a * c.xi3, a * c.psi[0], a * c.psi[1]],
        r2: (r * r) as f32,
        r0: 0,
        cols: (0, 0),
        dy2: [f32::INFINITY; BLOCK],
        q: [[0.0; 2]; BLOCK],
    };
    for br in row_lo / BLOCK..=row_hi / BLOCK {
        let Some(([r0, r1], (col_lo, col_hi))) = block_row_chord(p, rw, br, l, [w, h]) else {
            continue;
        };
        // Per row: dy² and the row's factor (∞ and 0 past the heightfield).
        let rows = axes.rows(0, r0);
        row.r0 = r0;
        row.cols = (col_lo / BLOCK, col_hi / BLOCK);
        for (k, (dy2, q)) in row.dy2.iter_mut().zip(&mut row.q).enumerate() {
            (*dy2, *q) = if r0 + k < r1 {
                let d = (((r0 + k) as f64 + 0.5) * l - p[1]) as f32;
                (d * d, rows[k])
            } else {
                (f32::INFINITY, [0.0; 2])
            };
        }
        let (s, n) = row.sum();
        sum[0] += s[0];
        sum[1] += s[1];
        count += n;
    }
    (sum, count)
}

/// One block row of [`disc_tabled`]: what its leaves share, with lanes as
/// the leaf loops hold them (lane i of group g: row `r0 + g·W/BLOCK +
/// i / BLOCK`, column `i % BLOCK` of the leaf).
struct BlockRow<'a, const W: usize> {
    tb: &'a PhaseTables,
    /// The table parts of the wavelength's phasor, real and imaginary.
    parts: [usize; 2],
    tree: &'a Hierarchy,
    t: &'a TermConstants,
    grow: f64,
    axes: &'a Axes,
    /// x_c's first coordinate, the texel size and the heightfield's width.
    x: (f64, f64, usize),
    /// `a·ξ3`, `a·ψ̄x`, `a·ψ̄y`: the directional exponent in base 2.
    a: [f32; 3],
    /// The squared radius of the position cut.
    r2: f32,
    r0: usize,
    /// The leaf blocks of the chord, first and last.
    cols: (usize, usize),
    /// Per row of the block, dy² and the row's factor of [`Axes`].
    dy2: [f32; BLOCK],
    q: [[f32; 2]; BLOCK],
}

impl<const W: usize> BlockRow<'_, W> {
    /// `Σ_k T_k` over the row's leaves that pass the slope-box test, and the
    /// number of kernels, with AVX-512 intrinsics where the lanes fill one
    /// register.
    #[inline(always)]
    fn sum(&self) -> ([f64; 2], u64) {
        #[cfg(target_arch = "x86_64")]
        if W == MAX_LANES {
            // SAFETY: `eval` runs `W = MAX_LANES` only on a CPU with AVX-512.
            return unsafe { self.sum_avx512() };
        }
        self.sum_lanes()
    }

    /// The leaf's column block `bc` passes the slope-box test
    /// ([`BlockRow::sum_avx512`] makes the same test in f64 lanes).
    #[inline(always)]
    fn meets(&self, bc: usize) -> bool {
        direction_meets_box(self.t, self.tree.leaf_box(bc, self.r0 / BLOCK), self.grow)
    }

    /// [`BlockRow::sum`] in plain lanes.
    #[inline(always)]
    fn sum_lanes(&self) -> ([f64; 2], u64) {
        let group = W / BLOCK;
        let (x, l, w) = self.x;
        let lf = l as f32;
        let offset: [f32; W] = std::array::from_fn(|i| (i % BLOCK) as f32 * lf);
        // Per group of rows: dy² and the rows' factors by lane, and whether
        // any of its rows meets the disc.
        let mut dy2 = [[f32::INFINITY; W]; BLOCK];
        let mut q = [[[0f32; W]; BLOCK]; 2];
        let mut live = [false; BLOCK];
        for g in 0..BLOCK / group {
            for sub in 0..group {
                let k = g * group + sub;
                live[g] |= self.dy2[k] <= self.r2;
                dy2[g][sub * BLOCK..][..BLOCK].fill(self.dy2[k]);
                q[0][g][sub * BLOCK..][..BLOCK].fill(self.q[k][0]);
                q[1][g][sub * BLOCK..][..BLOCK].fill(self.q[k][1]);
            }
        }
        let mut count = [0f32; W];
        let (mut acc_re, mut acc_im) = ([0f32; W], [0f32; W]);
        for bc in self.cols.0..=self.cols.1 {
            if !self.meets(bc) {
                continue;
            }
            let c0 = bc * BLOCK;
            let n = (w - c0).min(BLOCK);
            let dx0 = ((c0 as f64 + 0.5) * l - x) as f32;
            let mut dx2 = [0f32; W];
            for i in 0..W {
                let dx = dx0 + offset[i];
                dx2[i] = dx * dx;
            }
            if n < BLOCK {
                // Columns past the heightfield's edge never pass the disc test.
                for (i, d) in dx2.iter_mut().enumerate() {
                    if i % BLOCK >= n {
                        *d = f32::INFINITY;
                    }
                }
            }
            let block = self.tb.block(c0, self.r0);
            let rows_of = |part: usize, g: usize| -> &[f32; W] {
                block[part * BLOCK2 + g * W..][..W]
                    .try_into()
                    .expect("W wide")
            };
            let (mut re, mut im) = ([0f32; W], [0f32; W]);
            for g in 0..BLOCK / group {
                if !live[g] {
                    continue;
                }
                let [pr, pi] = self.parts;
                let table = [0, 1, pr, pi].map(|part| rows_of(part, g));
                let disc = (&dx2, &dy2[g], self.r2);
                tabled_terms(
                    table,
                    disc,
                    [&q[0][g], &q[1][g]],
                    self.a,
                    &mut count,
                    [&mut re, &mut im],
                );
            }
            // The leaf's columns times their factors, into the row's sums
            // (lane i holds column i % BLOCK).
            let (cr, ci) = self.axes.cols(0, c0);
            let cr: [f32; W] = std::array::from_fn(|i| cr[i % BLOCK]);
            let ci: [f32; W] = std::array::from_fn(|i| ci[i % BLOCK]);
            for i in 0..W {
                acc_re[i] = cr[i].mul_add(re[i], acc_re[i]);
                acc_re[i] = (-ci[i]).mul_add(im[i], acc_re[i]);
                acc_im[i] = cr[i].mul_add(im[i], acc_im[i]);
                acc_im[i] = ci[i].mul_add(re[i], acc_im[i]);
            }
        }
        let mut sum = [0.0; 2];
        for i in 0..W {
            sum[0] += acc_re[i] as f64;
            sum[1] += acc_im[i] as f64;
        }
        (sum, lane_sum(&count) as u64)
    }

    /// [`BlockRow::sum_lanes`] for 16 lanes in AVX-512 intrinsics, the
    /// same terms summed in the same order (the compiler kept the plain
    /// version's accumulators and constants in memory, and called a
    /// function per group). A leaf's four groups run straight-line; the
    /// disc test is a mask, which zeroes the exponential's scaling
    /// (`vscalefps`). At random x_c this loop waits on its table's bytes
    /// from L3 more than on its arithmetic (BENCHMARKS.md).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,avx512f,avx512vl,avx512dq,popcnt")]
    unsafe fn sum_avx512(&self) -> ([f64; 2], u64) {
        use std::arch::x86_64::*;
        const C: [f32; 6] = lanes::EXP2_FRACTION;
        let (x, l, w) = self.x;
        let lf = l as f32;
        let offset = _mm512_mul_ps(
            _mm512_setr_ps(
                0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0,
            ),
            _mm512_set1_ps(lf),
        );
        let groups = BLOCK / 2;
        // Group g's lanes: row 2g in the low half, row 2g + 1 in the high.
        let pair =
            |v: [f32; 2]| _mm512_mask_mov_ps(_mm512_set1_ps(v[0]), 0xff00, _mm512_set1_ps(v[1]));
        let dy2: [__m512; 4] =
            std::array::from_fn(|g| pair([self.dy2[2 * g], self.dy2[2 * g + 1]]));
        let qr: [__m512; 4] =
            std::array::from_fn(|g| pair([self.q[2 * g][0], self.q[2 * g + 1][0]]));
        let qi: [__m512; 4] =
            std::array::from_fn(|g| pair([self.q[2 * g][1], self.q[2 * g + 1][1]]));
        let [ax, bx, by] = self.a.map(|v| _mm512_set1_ps(v));
        let r2 = _mm512_set1_ps(self.r2);
        let floor = _mm512_set1_ps(-126.0);
        let [pr_at, pi_at] = self.parts.map(|p| p * BLOCK2);
        // The chord's leaves' data and column factors, whose bounds the
        // unchecked loads below rely on.
        let (first, last) = self.cols;
        let stride = self.tb.stride;
        assert!(W == MAX_LANES && pr_at.max(pi_at) + BLOCK2 <= stride);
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
            let b = _mm256_mul_pd(x3, _mm256_cvtps_pd(_mm_loadu_ps(b.as_ptr())));
            let gaps = _mm256_fmadd_pd(sign, b, shift);
            if _mm256_cmp_pd_mask::<_CMP_LE_OQ>(gaps, grow) != 0xf {
                continue;
            }
            let c0 = bc * BLOCK;
            let n = (w - c0).min(BLOCK);
            // Columns past the heightfield's edge never pass the disc test.
            let half = (1u16 << n) - 1;
            let columns: __mmask16 = half | half << BLOCK;
            let dx = _mm512_add_ps(_mm512_set1_ps(((c0 as f64 + 0.5) * l - x) as f32), offset);
            let dx2 = _mm512_mul_ps(dx, dx);
            let block = blocks[(bc - first) * stride..].as_ptr();
            // SAFETY: `o` is below a part's offset plus 3·W, inside the block.
            let at = |o: usize| unsafe { _mm512_loadu_ps(block.add(o)) };
            let (mut re, mut im) = (_mm512_setzero_ps(), _mm512_setzero_ps());
            for g in 0..groups {
                let d2 = _mm512_add_ps(dx2, dy2[g]);
                let inside = _mm512_mask_cmp_ps_mask::<_CMP_LE_OQ>(columns, d2, r2);
                count += inside.count_ones();
                let o = g * W;
                let ex = _mm512_fmadd_ps(ax, at(o), bx);
                let ey = _mm512_fmadd_ps(ax, at(BLOCK2 + o), by);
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
            // SAFETY: the factors hold BLOCK columns per leaf of the chord.
            let dup = |v: &[f32]| unsafe {
                let v = _mm512_castps256_ps512(_mm256_loadu_ps(v.as_ptr().add(at_col)));
                _mm512_shuffle_f32x4::<0x44>(v, v)
            };
            let (cr, ci) = (dup(cols_re), dup(cols_im));
            acc_re = _mm512_fmadd_ps(cr, re, acc_re);
            acc_re = _mm512_fnmadd_ps(ci, im, acc_re);
            acc_im = _mm512_fmadd_ps(cr, im, acc_im);
            acc_im = _mm512_fmadd_ps(ci, re, acc_im);
        }
        let sum = |v: __m512| {
            let mut lanes = [0f32; 16];
            unsafe { _mm512_storeu_ps(lanes.as_mut_ptr(), v) };
            lanes.iter().map(|&v| v as f64).sum::<f64>()
        };
        ([sum(acc_re), sum(acc_im)], count as u64)
    }
}

/// The leaf blocks with a texel centre within `r` of `p` (in the base tile)
/// whose slope box passes [`direction_meets_box`], with their texel ranges,
/// into `leaves`. The disc spans a few dozen leaves, so they are enumerated
/// row of blocks by row of blocks from the disc's chords rather than found by
/// descending the tree; the root's box is tested first, so that queries far
/// from every slope still end at once. A parent's box holds its children's,
/// so this is the set the descent would find. The chords are widened by a
/// hair: a block with no texel in the disc costs time, not accuracy.
fn leaves_meeting(
    hf: &Heightfield,
    tree: &Hierarchy,
    p: [f64; 2],
    r: f64,
    t: &TermConstants,
    grow: f64,
    leaves: &mut Vec<([usize; 4], [f32; 4])>,
) {
    leaves.clear();
    if !direction_meets_box(t, tree.slope_box(tree.root()), grow) {
        return;
    }
    let (l, w, h) = (hf.texel(), hf.width(), hf.height());
    let r = widened(r, l);
    let span = |a: f64, b: f64, n: usize| texel_span(a, b, n, l);
    let Some((row_lo, row_hi)) = span(p[1] - r, p[1] + r, h) else {
        return;
    };
    for br in row_lo / BLOCK..=row_hi / BLOCK {
        let Some(([r0, r1], (col_lo, col_hi))) = block_row_chord(p, r, br, l, [w, h]) else {
            continue;
        };
        for bc in col_lo / BLOCK..=col_hi / BLOCK {
            let b = tree.leaf_box(bc, br);
            if direction_meets_box(t, b, grow) {
                leaves.push(([bc * BLOCK, ((bc + 1) * BLOCK).min(w), r0, r1], b));
            }
        }
    }
}

/// One group of rows' tabled terms (one wavelength) into the lanes `sum`:
/// `amp = 2^{−(a ξ3 H'x + a ψ̄x)² − (a ξ3 H'y + a ψ̄y)²}` for the texels
/// inside the disc (`dx² + dy² ≤ r²`), counted per lane, times the table's
/// phasor and the rows' factor `q`. `table` holds H'x, H'y and the phasor's
/// real and imaginary parts; `dir` is (a ξ3, a ψ̄x, a ψ̄y).
#[inline(always)]
fn tabled_terms<const W: usize>(
    [sx, sy, pr, pi]: [&[f32; W]; 4],
    (dx2, dy2, r2): (&[f32; W], &[f32; W], f32),
    [qr, qi]: [&[f32; W]; 2],
    [ax, bx, by]: [f32; 3],
    count: &mut [f32; W],
    [re, im]: [&mut [f32; W]; 2],
) {
    for i in 0..W {
        let ex = ax.mul_add(sx[i], bx);
        let ey = ax.mul_add(sy[i], by);
        let inside = if dx2[i] + dy2[i] <= r2 { 1.0 } else { 0.0 };
        count[i] += inside;
        let amp = inside * lanes::exp2(-ex.mul_add(ex, ey * ey));
        add_rotated(&mut re[i], &mut im[i], [qr[i], qi[i]], amp, [pr[i], pi[i]]);
    }
}

/// The disc's radius `r` widened by a hair for finding leaves (see
/// [`leaves_meeting`]).
#[inline(always)]
fn widened(r: f64, l: f64) -> f64 {
    r * (1.0 + 1e-9) + 1e-9 * l
}

/// Block row `br`'s texel rows `r0..r1`, and the texel columns whose centres
/// lie on the chord of the disc (centre `p`, radius `r`) across them at its
/// widest, clipped to the grid; `None` if no column does.
#[inline(always)]
fn block_row_chord(
    p: [f64; 2],
    r: f64,
    br: usize,
    l: f64,
    [w, h]: [usize; 2],
) -> Option<([usize; 2], (usize, usize))> {
    let (r0, r1) = (br * BLOCK, ((br + 1) * BLOCK).min(h));
    let dy = p[1].clamp((r0 as f64 + 0.5) * l, (r1 as f64 - 0.5) * l) - p[1];
    let half = (r * r - dy * dy).max(0.0).sqrt();
    texel_span(p[0] - half, p[0] + half, w, l).map(|cols| ([r0, r1], cols))
}

/// The texel indices whose centres `(i + ½) l` lie in [a, b], clipped to 0..n.
#[inline(always)]
fn texel_span(a: f64, b: f64, n: usize, l: f64) -> Option<(usize, usize)> {
    let lo = (a / l - 0.5).ceil().max(0.0);
    let hi = (b / l - 0.5).floor().min(n as f64 - 1.0);
    (lo <= hi).then_some((lo as usize, hi as usize))
}

/// The sum of `v`'s lanes by halving, which vectorises (an ordered sum is
/// a serial chain of adds).
#[inline(always)]
fn lane_sum<const N: usize>(v: &[f32; N]) -> f32 {
    let mut v = *v;
    let mut n = N;
    while n > 1 {
        n /= 2;
        for i in 0..n {
            v[i] += v[i + n];
        }
    }
    v[0]
}

/// Asks the cache for the heightfield rows a leaf block's texels and their
/// central differences read, ahead of [`leaf`]: a query's rows are a
/// heightfield row apart each, so they miss the cache wherever x_c falls.
#[inline(always)]
fn prefetch_rows(hf: &Heightfield, [c0, c1, r0, r1]: [usize; 4]) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        let (w, h) = (hf.width(), hf.height());
        let base = hf.data().as_ptr();
        let (first, last) = (c0.saturating_sub(1), (c1 + 1).min(w) - 1);
        let (above, below) = (if r0 == 0 { h - 1 } else { r0 - 1 }, r1 % h);
        // A plain function: iterator chains here did not compile to a loop.
        #[inline(always)]
        fn fetch(base: *const f32, at: [usize; 2]) {
            for i in at {
                // SAFETY: SSE is part of every x86_64 target; the address
                // lies in the heightfield, and a prefetch never faults.
                unsafe { _mm_prefetch::<_MM_HINT_T0>(base.wrapping_add(i).cast()) };
            }
        }
        let row = |row: usize| [row * w + first, row * w + last];
        fetch(base, row(above));
        for r in r0..r1 {
            fetch(base, row(r));
        }
        fetch(base, row(below));
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (hf, c0, c1, r0, r1);
}

/// Whether ψ̄ lies within `grow` of `−ξ3·b` (per axis: a conservative box test).
#[inline]
fn direction_meets_box(t: &TermConstants, b: [f32; 4], grow: f64) -> bool {
    // `box_excess(t, b) <= grow`, term by term and without branches: a third
    // of the instructions (no NaN-aware max).
    let [a, b, c, d] = box_gaps(t, b);
    (a <= grow) & (b <= grow) & (c <= grow) & (d <= grow)
}

/// How far ψ̄ lies outside the box `−ξ3·b` along the farther axis (≤ 0
/// inside), for ξ3 > 0: [`direction_meets_box`] with every `grow` at once.
#[inline]
fn box_excess(t: &TermConstants, b: [f32; 4]) -> f64 {
    let [a, b, c, d] = box_gaps(t, b);
    a.max(b).max(c).max(d)
}

/// How far ψ̄ lies outside each of the four sides of the box `−ξ3·b`
/// (`b` = [min H'x, max H'x, min H'y, max H'y]; ≤ 0 on the inner side).
#[inline(always)]
fn box_gaps(t: &TermConstants, b: [f32; 4]) -> [f64; 4] {
    let (x3, p) = (t.xi3, t.psi);
    let b = b.map(|v| x3 * v as f64);
    [-b[1] - p[0], p[0] + b[0], -b[3] - p[1], p[1] + b[2]]
}

/// The per-query constants of the leaf loops in f32.
#[derive(Default)]
struct LeafConstants {
    psi: [f32; 3],
    xi3: f32,
    /// ξ2 = a0 − a1 H'x − a2 H'y: (1, 0, 0), or (ψz, ψx, ψy) for Kirchhoff.
    xi2: [f32; 3],
    k_pos: f32,
    inv_lambda: Vec<f32>,
    dir_factor: Vec<f32>,
    /// Set when the wavenumbers form an arithmetic progression.
    progression: Option<Progression>,
}

/// Wavenumbers `1/λ_j = k_0 + jΔ` (in the order `order`, ascending), as
/// equal wavenumber bins give them. The terms of consecutive wavelengths
/// then follow exact recurrences: the phasor `e^{−i2πp k_j}` gains
/// `S = e^{−i2πpΔ}` a step, and the amplitude `exp(e_pos − c k_j² e)`, with
/// `c = 2π²σ_k²` and `e = |ψ̄ + ξ3H'|²`, gains `ρ_j = exp(−c(k_j² − k_{j−1}²) e)`,
/// where `ρ_{j+1} = ρ_j q`, `q = exp(−2cΔ² e)`. A texel then costs three
/// exponentials, two sine/cosine pairs and a few multiplies a step instead
/// of an exponential and a sine/cosine pair per wavelength.
struct Progression {
    /// Term index of step j.
    order: Vec<usize>,
    /// Δ, 1/µm.
    step: f32,
    /// `c(k_1² − k_0²) = cΔ(2k_0 + Δ)`: the exponent factor of ρ_1.
    first_ratio: f32,
    /// `2cΔ²`: the exponent factor of q.
    ratio_step: f32,
}

impl LeafConstants {
    /// The constants of the query `t`, in place.
    fn set(&mut self, t: &[TermConstants]) {
        let t0 = &t[0];
        self.psi = t0.psi.map(|v| v as f32);
        self.xi3 = t0.xi3 as f32;
        self.xi2 = if t0.model.xi2_varies() {
            [self.psi[2], self.psi[0], self.psi[1]]
        } else {
            [1.0, 0.0, 0.0]
        };
        self.k_pos = t0.inv_two_sigma_c2 as f32;
        self.inv_lambda.clear();
        self.inv_lambda
            .extend(t.iter().map(|tj| tj.inv_lambda as f32));
        self.dir_factor.clear();
        self.dir_factor
            .extend(t.iter().map(|tj| tj.dir_factor as f32));
        let mut order = self.progression.take().map(|p| p.order).unwrap_or_default();
        self.progression = Progression::detect(t, &mut order).then(|| Progression::new(t, order));
    }
}

impl Progression {
    /// Whether `t`'s wavenumbers are at least two and equally spaced to 10⁻⁹
    /// relative; `order` becomes the term indices by ascending wavenumber.
    fn detect(t: &[TermConstants], order: &mut Vec<usize>) -> bool {
        if t.len() < 2 || t.len() > 64 {
            return false;
        }
        order.clear();
        order.extend(0..t.len());
        order.sort_by(|&a, &b| t[a].inv_lambda.total_cmp(&t[b].inv_lambda));
        let k0 = t[order[0]].inv_lambda;
        let step = (t[order[t.len() - 1]].inv_lambda - k0) / (t.len() - 1) as f64;
        step > 0.0
            && order
                .iter()
                .enumerate()
                .all(|(j, &o)| (t[o].inv_lambda - (k0 + j as f64 * step)).abs() <= 1e-9 * k0)
    }

    /// The steps whose terms are active, as bits.
    #[inline(always)]
    fn active_steps(&self, active: impl Fn(usize) -> bool) -> u64 {
        self.order
            .iter()
            .enumerate()
            .fold(0, |bits, (step, &o)| bits | (active(o) as u64) << step)
    }

    /// The recurrences' constants for the progression `order` of `t`.
    fn new(t: &[TermConstants], order: Vec<usize>) -> Self {
        let k0 = t[order[0]].inv_lambda;
        let step = (t[order[t.len() - 1]].inv_lambda - k0) / (t.len() - 1) as f64;
        let c = t[order[0]].dir_factor / (k0 * k0);
        Self {
            order,
            step: step as f32,
            first_ratio: (c * step * (2.0 * k0 + step)) as f32,
            ratio_step: (2.0 * c * step * step) as f32,
        }
    }
}

/// One row of a leaf block as the leaf loops read it: heights, central
/// difference slopes and a validity mask (zero past the heightfield's
/// edge), `BLOCK` lanes.
struct RowInputs {
    h: [f32; BLOCK],
    sx: [f32; BLOCK],
    sy: [f32; BLOCK],
    valid: [f32; BLOCK],
}

impl RowInputs {
    /// Row `row`, columns `c0..c1`, with periodic neighbours.
    #[inline(always)]
    fn read(hf: &Heightfield, row: usize, [c0, c1]: [usize; 2]) -> Self {
        let (w, hh) = (hf.width(), hf.height());
        let data = hf.data();
        let inv_2l = (0.5 / hf.texel()) as f32;
        let up = if row + 1 == hh { 0 } else { row + 1 };
        let down = if row == 0 { hh - 1 } else { row - 1 };
        let (cur, up, down) = (
            &data[row * w..][..w],
            &data[up * w..][..w],
            &data[down * w..][..w],
        );
        let mut x = Self {
            h: [0.0; BLOCK],
            sx: [0.0; BLOCK],
            sy: [0.0; BLOCK],
            valid: [0.0; BLOCK],
        };
        // A full-width block away from the left and right edges needs no wrap-around.
        if c1 - c0 == BLOCK && c0 > 0 && c1 < w {
            #[inline(always)]
            fn row8(v: &[f32], start: usize) -> [f32; BLOCK] {
                v[start..start + BLOCK].try_into().expect("BLOCK wide")
            }
            let (left, right) = (row8(cur, c0 - 1), row8(cur, c0 + 1));
            let (u, d) = (row8(up, c0), row8(down, c0));
            x.h = row8(cur, c0);
            for i in 0..BLOCK {
                x.sx[i] = (right[i] - left[i]) * inv_2l;
                x.sy[i] = (u[i] - d[i]) * inv_2l;
            }
            x.valid = [1.0; BLOCK];
        } else {
            for (i, col) in (c0..c1).enumerate() {
                let right = if col + 1 == w { 0 } else { col + 1 };
                let left = if col == 0 { w - 1 } else { col - 1 };
                x.h[i] = cur[col];
                x.sx[i] = (cur[right] - cur[left]) * inv_2l;
                x.sy[i] = (up[col] - down[col]) * inv_2l;
                x.valid[i] = 1.0;
            }
        }
        x
    }
}

/// The wavelength-independent parts of a row's (or rows') terms, per lane:
/// the exponents of the position weight and of the directional Gaussian
/// (before its per-wavelength factor), the path length and the weight
/// (ξ2 inside the disc, else 0).
struct TermInputs<const W: usize> {
    e_pos: [f32; W],
    e_dir: [f32; W],
    path: [f32; W],
    weight: [f32; W],
}

impl<const W: usize> TermInputs<W> {
    /// The parts of the texels with heights `h`, slopes `sx`, `sy`, mask
    /// `valid` and offsets from x_c `(dx0 + (i % BLOCK) l, dy_i)`; counts
    /// the texels inside the disc into `count`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn new(
        c: &LeafConstants,
        [h, sx, sy, valid, dy]: [&[f32; W]; 5],
        (dx0, lf): (f32, f32),
        r2: f32,
        count: &mut [f32; W],
    ) -> Self {
        let [px, py, _] = c.psi;
        let mut t = Self {
            e_pos: [0.0; W],
            e_dir: [0.0; W],
            path: [0.0; W],
            weight: [0.0; W],
        };
        for i in 0..W {
            let dx = dx0 + (i % BLOCK) as f32 * lf;
            let d2 = dx * dx + dy[i] * dy[i];
            let inside = if d2 <= r2 { valid[i] } else { 0.0 };
            count[i] += inside;
            let ex = px + c.xi3 * sx[i];
            let ey = py + c.xi3 * sy[i];
            t.e_pos[i] = -d2 * c.k_pos;
            t.e_dir[i] = -(ex * ex + ey * ey);
            t.path[i] = -(c.xi3 * h[i] + px * dx + py * dy[i]);
            t.weight[i] = inside * (c.xi2[0] - c.xi2[1] * sx[i] - c.xi2[2] * sy[i]);
        }
        t
    }
}

/// Adds the terms of one leaf block's texels within `r` of `center` to the
/// lane accumulators of each wavelength in `active`; returns how many texels
/// it evaluated. Rows go eight texels at a time: the wavelength-independent
/// parts (position weight, slope offset, path length, ξ2) once, then the
/// exponential and the phasor per wavelength (or, for wavenumbers in
/// progression, by [`steps`]' recurrences), all in fixed-width arrays that
/// the compiler vectorises. Rows whose texels all miss the disc are skipped.
#[inline(always)]
fn leaf(
    hf: &Heightfield,
    [c0, c1, r0, r1]: [usize; 4],
    center: [f64; 2],
    r: f64,
    c: &LeafConstants,
    (active, active_steps): (&[usize], u64),
    lanes: &mut [Lanes],
) -> u64 {
    let l = hf.texel();
    let lf = l as f32;
    let r2 = (r * r) as f32;
    let dx0 = ((c0 as f64 + 0.5) * l - center[0]) as f32;
    let nearest = dx0.max(0.0).min(dx0 + (c1 - c0 - 1) as f32 * lf);
    let mut count = [0f32; BLOCK];
    let mut pairs = RowPairs::<BLOCK>::default();
    for row in r0..r1 {
        let dy = ((row as f64 + 0.5) * l - center[1]) as f32;
        // Skip rows whose nearest texel centre misses the disc.
        if nearest * nearest + dy * dy > r2 {
            continue;
        }
        let x = RowInputs::read(hf, row, [c0, c1]);
        let dy = [dy; BLOCK];
        let inputs = [&x.h, &x.sx, &x.sy, &x.valid, &dy];
        let t = TermInputs::new(c, inputs, (dx0, lf), r2, &mut count);
        if let Some(p) = &c.progression {
            let st = StepStart::from_paths(p, c, &t);
            pairs.push(p, active_steps, st, lanes);
            continue;
        }
        for &j in active {
            let (inv_lambda, dir_factor) = (c.inv_lambda[j], c.dir_factor[j]);
            let [re, im] = &mut lanes[j];
            for i in 0..BLOCK {
                let amp = t.weight[i] * lanes::exp(dir_factor.mul_add(t.e_dir[i], t.e_pos[i]));
                let (s, co) = lanes::sin_cos_turns(t.path[i] * inv_lambda);
                re[i] = amp.mul_add(co, re[i]);
                im[i] = amp.mul_add(s, im[i]);
            }
        }
    }
    if let Some(p) = &c.progression {
        pairs.finish(p, active_steps, lanes);
    }
    lane_sum(&count) as u64
}

/// The lanes of `x` then those of `y`, joined in registers: halves stored
/// apart and loaded whole would stall the store forwarding.
#[inline(always)]
fn join(x: &[f32; BLOCK], y: &[f32; BLOCK]) -> [f32; MAX_LANES] {
    let mut out = [0f32; MAX_LANES];
    out[..BLOCK].copy_from_slice(x);
    out[BLOCK..].copy_from_slice(y);
    out
}

/// [`leaf`] for wavenumbers in progression with rows two at a time, in
/// `2·BLOCK` lanes (AVX-512): the recurrences' chains then fill a register
/// each. Pairs whose rows both miss the disc are skipped.
#[inline(always)]
fn leaf_pairs(
    hf: &Heightfield,
    [c0, c1, r0, r1]: [usize; 4],
    center: [f64; 2],
    r: f64,
    (c, p): (&LeafConstants, &Progression),
    active_steps: u64,
    lanes: &mut [Lanes],
) -> u64 {
    let l = hf.texel();
    let lf = l as f32;
    let r2 = (r * r) as f32;
    let dx0 = ((c0 as f64 + 0.5) * l - center[0]) as f32;
    let nearest = dx0.max(0.0).min(dx0 + (c1 - c0 - 1) as f32 * lf);
    let mut count = [0f32; MAX_LANES];
    let mut pairs = RowPairs::<MAX_LANES>::default();
    for pair in 0..(r1 - r0).div_ceil(2) {
        let first = r0 + 2 * pair;
        let inside = |row: usize, dy: f32| row < r1 && nearest * nearest + dy * dy <= r2;
        let dys = [first, first + 1].map(|row| ((row as f64 + 0.5) * l - center[1]) as f32);
        let (in_a, in_b) = (inside(first, dys[0]), inside(first + 1, dys[1]));
        if !(in_a || in_b) {
            continue;
        }
        // Both rows read, branch-free (the second repeats the first past the
        // block), so that the joins stay in registers; a row past the block
        // or missing the disc gets invalid lanes.
        let second = if first + 1 < r1 { first + 1 } else { first };
        let (mut a, mut b) = (
            RowInputs::read(hf, first, [c0, c1]),
            RowInputs::read(hf, second, [c0, c1]),
        );
        let keep = |inside: bool| if inside { 1.0 } else { 0.0 };
        a.valid = a.valid.map(|v| v * keep(in_a));
        b.valid = b.valid.map(|v| v * keep(in_b));
        let (h, sx, sy, valid) = (
            join(&a.h, &b.h),
            join(&a.sx, &b.sx),
            join(&a.sy, &b.sy),
            join(&a.valid, &b.valid),
        );
        let dy = join(&[dys[0]; BLOCK], &[dys[1]; BLOCK]);
        let inputs = [&h, &sx, &sy, &valid, &dy];
        let t = TermInputs::new(c, inputs, (dx0, lf), r2, &mut count);
        pairs.push(p, active_steps, StepStart::from_paths(p, c, &t), lanes);
    }
    pairs.finish(p, active_steps, lanes);
    lane_sum(&count) as u64
}

/// The state of a group of rows' [`Progression`] at its first step, per
/// lane: the term `z = amp_0 e^{−i2πp k_0}`, the step phasor
/// `s = e^{−i2πpΔ}` and the amplitude ratios `rho = ρ_1` and `q`.
struct StepStart<const W: usize> {
    z: [[f32; W]; 2],
    s: [[f32; W]; 2],
    rho: [f32; W],
    q: [f32; W],
}

impl<const W: usize> StepStart<W> {
    /// The start from the path lengths (in µm, the phase is `−2πp/λ`),
    /// amplitude exponents and weights of a group of rows, by sine/cosine pairs.
    #[inline(always)]
    fn from_paths(pr: &Progression, c: &LeafConstants, t: &TermInputs<W>) -> Self {
        let TermInputs {
            e_pos,
            e_dir,
            path,
            weight,
        } = t;
        let o0 = pr.order[0];
        let (k0, df0) = (c.inv_lambda[o0], c.dir_factor[o0]);
        let mut st = Self {
            z: [[0.0; W]; 2],
            s: [[0.0; W]; 2],
            rho: [0.0; W],
            q: [0.0; W],
        };
        for i in 0..W {
            let amp = weight[i] * lanes::exp(df0.mul_add(e_dir[i], e_pos[i]));
            let (s, co) = lanes::sin_cos_turns(path[i] * k0);
            st.z[0][i] = amp * co;
            st.z[1][i] = amp * s;
            let (s, co) = lanes::sin_cos_turns(path[i] * pr.step);
            st.s[0][i] = co;
            st.s[1][i] = s;
            st.rho[i] = lanes::exp(pr.first_ratio * e_dir[i]);
            st.q[i] = lanes::exp(pr.ratio_step * e_dir[i]);
        }
        st
    }
}

/// The terms of `N` groups of rows for the wavelengths of a [`Progression`]
/// by its recurrences from `st`, summed into the lanes of the steps set in
/// `active_steps` (bit j: step j); steps past the last active one are not
/// computed. Each group's recurrence is a serial chain of complex
/// multiplies, so groups go two at a time: independent chains in flight.
#[inline(always)]
fn steps<const W: usize, const N: usize>(
    p: &Progression,
    active_steps: u64,
    mut st: [StepStart<W>; N],
    lanes: &mut [Lanes],
) {
    if active_steps == 0 {
        return;
    }
    let last = 63 - active_steps.leading_zeros() as usize;
    for (step, &o) in p.order[..=last].iter().enumerate() {
        if step > 0 {
            for group in st.iter_mut() {
                let StepStart {
                    z: [zr, zi],
                    s: [sr, si],
                    rho,
                    q,
                } = group;
                for i in 0..W {
                    let (wr, wi) = (rho[i] * sr[i], rho[i] * si[i]);
                    let r = zr[i].mul_add(wr, -zi[i] * wi);
                    zi[i] = zr[i].mul_add(wi, zi[i] * wr);
                    zr[i] = r;
                    rho[i] *= q[i];
                }
            }
        }
        if active_steps >> step & 1 == 1 {
            let [re, im] = &mut lanes[o];
            for group in &st {
                for i in 0..W {
                    re[i] += group.z[0][i];
                    im[i] += group.z[1][i];
                }
            }
        }
    }
}

/// Groups of rows of a leaf for [`steps`], paired.
struct RowPairs<const W: usize> {
    pending: Option<StepStart<W>>,
}

impl<const W: usize> Default for RowPairs<W> {
    fn default() -> Self {
        Self { pending: None }
    }
}

impl<const W: usize> RowPairs<W> {
    /// Queues a group's start; runs [`steps`] on every second.
    #[inline(always)]
    fn push(&mut self, p: &Progression, active_steps: u64, st: StepStart<W>, lanes: &mut [Lanes]) {
        match self.pending.take() {
            Some(first) => steps(p, active_steps, [first, st], lanes),
            None => self.pending = Some(st),
        }
    }

    /// Runs [`steps`] on a group left over.
    #[inline(always)]
    fn finish(self, p: &Progression, active_steps: u64, lanes: &mut [Lanes]) {
        if let Some(st) = self.pending {
            steps(p, active_steps, [st], lanes);
        }
    }
}

/// Per-texel tables for queries at wavelengths known beforehand, for models
/// whose ξ3 is one constant for every pair of directions (OHS and R-OHS:
/// ξ3 = 2, PHYSICS.md's table). The phase of a term (PHYSICS.md, "Gabor
/// kernels", paper eqs. 7–17), `−2π(ξ3 H_k + ψ̄·d_k)/λ` with `d_k = m_k − x_c`,
/// then factors exactly into
///
/// `e^{−i2πξ3 H_k/λ}` (per texel and λ: this table) ×
/// `e^{−i2πψ̄x dx/λ}` (per column of the disc) × `e^{−i2πψ̄y dy/λ}` (per row),
///
/// so that a kernel costs one exponential and complex multiplies instead of an
/// exponential and a sine/cosine pair. The amplitude stays as the fallback
/// path computes it, `exp(−|d|²/2σ_c² − 2π²σ_k²|ψ̄ + ξ3H'_k|²/λ²)`, in one
/// exponent: splitting `|ψ̄ + ξ3H'|²` into query and texel parts would
/// overflow f32 for steep slopes far from the mirror direction.
pub(crate) struct PhaseTables {
    xi3: f64,
    wavelengths: Vec<f64>,
    /// Leaf blocks per row of blocks.
    blocks_per_row: usize,
    /// f32s a block takes: `BLOCK²` slopes H'x, `BLOCK²` H'y, then per
    /// wavelength `BLOCK²` real and `BLOCK²` imaginary parts of
    /// `e^{−i2πξ3H_k/λ}`, each row-major within the block, zero past the
    /// heightfield's edge. One leaf's data is thus contiguous (and
    /// prefetched): row-major tables cost a cache miss per row and array on a
    /// renderer's scattered queries, and were slower than no tables at all.
    stride: usize,
    data: Vec<f32>,
}

/// Texels of a leaf block.
const BLOCK2: usize = BLOCK * BLOCK;

impl PhaseTables {
    /// Bytes the tables of `hf` take for `n` wavelengths.
    #[must_use]
    pub fn bytes_for(hf: &Heightfield, n: usize) -> usize {
        let (bc, br) = Quadtree::leaf_grid(hf);
        bc * br * BLOCK2 * 4 * (2 + 2 * n)
    }

    /// The tables of `hf` for the model constant `xi3` at `wavelengths`
    /// (positive, finite; duplicates kept once). Slopes are the f32 central
    /// differences the untabled leaf loop and the hierarchy use, so that both
    /// paths prune and weight identically; phasors are computed in f64.
    pub fn build(hf: &Heightfield, xi3: f64, wavelengths: &[f64]) -> Self {
        let (w, h) = (hf.width(), hf.height());
        let data = hf.data();
        let inv_2l = (0.5 / hf.texel()) as f32;
        let mut wl: Vec<f64> = Vec::with_capacity(wavelengths.len());
        for &lambda in wavelengths {
            if !wl.contains(&lambda) {
                wl.push(lambda);
            }
        }
        let (bw, bh) = Quadtree::leaf_grid(hf);
        let stride = BLOCK2 * (2 + 2 * wl.len());
        let ks: Vec<f64> = wl.iter().map(|&lambda| -TAU * xi3 / lambda).collect();
        let mut table = crate::memory::zeroed_in_huge_pages(bw * bh * stride);
        table
            .par_chunks_mut(bw * stride)
            .enumerate()
            .for_each(|(br, out)| {
                for row in br * BLOCK..((br + 1) * BLOCK).min(h) {
                    let up = &data[(if row + 1 == h { 0 } else { row + 1 }) * w..][..w];
                    let down = &data[(if row == 0 { h - 1 } else { row - 1 }) * w..][..w];
                    let cur = &data[row * w..][..w];
                    for c in 0..w {
                        let right = if c + 1 == w { 0 } else { c + 1 };
                        let left = if c == 0 { w - 1 } else { c - 1 };
                        let block = &mut out[c / BLOCK * stride..][..stride];
                        let i = (row % BLOCK) * BLOCK + c % BLOCK;
                        block[i] = (cur[right] - cur[left]) * inv_2l;
                        block[BLOCK2 + i] = (up[c] - down[c]) * inv_2l;
                        for (j, k) in ks.iter().enumerate() {
                            let (sn, cs) = (k * cur[c] as f64).sin_cos();
                            block[(2 + 2 * j) * BLOCK2 + i] = cs as f32;
                            block[(3 + 2 * j) * BLOCK2 + i] = sn as f32;
                        }
                    }
                }
            });
        Self {
            xi3,
            wavelengths: wl,
            blocks_per_row: bw,
            stride,
            data: table,
        }
    }

    /// The data of the row of leaf blocks that holds texel row `r0`.
    #[inline(always)]
    fn block_row(&self, r0: usize) -> &[f32] {
        let n = self.blocks_per_row * self.stride;
        &self.data[(r0 / BLOCK) * n..][..n]
    }

    /// The data of the leaf block whose first texel is (`r0`, `c0`).
    #[inline(always)]
    fn block(&self, c0: usize, r0: usize) -> &[f32] {
        &self.block_row(r0)[c0 / BLOCK * self.stride..][..self.stride]
    }

    /// Asks the cache for a leaf block's slopes and the phasors of the
    /// wavelengths `idx` ahead of their use.
    #[inline(always)]
    fn prefetch(&self, c0: usize, r0: usize, idx: &[usize]) {
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
            let block = self.block(c0, r0);
            let part = |p: usize| &block[p * BLOCK2..][..2 * BLOCK2];
            for p in std::iter::once(0).chain(idx.iter().map(|&k| 2 + 2 * k)) {
                for line in part(p).chunks(16) {
                    // SAFETY: SSE is part of every x86_64 target; a prefetch
                    // never faults, whatever the address.
                    unsafe { _mm_prefetch::<_MM_HINT_T0>(line.as_ptr().cast()) };
                }
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        let _ = (c0, r0, idx);
    }

    /// Bytes held.
    #[must_use]
    pub fn memory_bytes(&self) -> usize {
        self.data.len() * 4
    }

    /// The wavelengths tabled.
    #[must_use]
    pub fn wavelengths(&self) -> &[f64] {
        &self.wavelengths
    }

    /// Whether every term's wavelength is tabled and the query's ξ3 is the
    /// tables'; if so `idx` holds, for each term, its wavelength's table.
    fn lookup(&self, t: &[TermConstants], idx: &mut Vec<usize>) -> bool {
        idx.clear();
        for tj in t {
            match self.wavelengths.iter().position(|&l| l == tj.wavelength) {
                Some(k) if tj.xi3 == self.xi3 => idx.push(k),
                _ => return false,
            }
        }
        true
    }
}

/// The row and column factors of one periodic copy of the disc, per
/// wavelength: `e^{−d²/2σ_c²} e^{−i2πψ̄·d/λ}` with `d = dx` for the columns
/// and `d = dy` for the rows that the leaves meeting the disc cover (whole
/// leaves, one leaf of margin each side, clipped to the tile). Their product
/// is a term's position weight times its phase apart from `ξ3 H_k`. See
/// [`axis_factors`] for how they are computed.
#[derive(Default)]
struct Axes {
    c_base: usize,
    c_len: usize,
    r_base: usize,
    r_len: usize,
    /// `c_len` entries per wavelength (a multiple of BLOCK), real and
    /// imaginary parts apart, in f32 for the lanes.
    col_re: Vec<f32>,
    col_im: Vec<f32>,
    /// `r_len` entries per wavelength, in f32 for the leaf loop.
    row: Vec<[f32; 2]>,
    /// One wavelength's rows, real parts then imaginary, before they are
    /// interleaved into `row`.
    row_parts: Vec<f32>,
}

impl Axes {
    #[inline(always)]
    fn build(&mut self, hf: &Heightfield, local: [f64; 2], r: f64, t: &[TermConstants]) {
        let l = hf.texel();
        let span = |x: f64, n: usize| -> (usize, usize) {
            let lo = ((x - r) / l - 0.5).ceil().clamp(0.0, n as f64) as usize;
            let hi = ((x + r) / l - 0.5).floor().clamp(0.0, n as f64) as usize;
            let base = (lo / BLOCK * BLOCK).saturating_sub(BLOCK);
            let end = ((hi / BLOCK + 2) * BLOCK).min(n.next_multiple_of(BLOCK));
            (base, end.max(base))
        };
        let (c_base, c_end) = span(local[0], hf.width());
        let (r_base, r_end) = span(local[1], hf.height());
        self.c_base = c_base;
        self.c_len = c_end - c_base;
        self.r_base = r_base;
        self.r_len = r_end - r_base;
        let k_pos = t[0].inv_two_sigma_c2;
        let n_cols = t.len() * self.c_len;
        self.col_re.resize(n_cols, 0.0);
        self.col_im.resize(n_cols, 0.0);
        let r_len = self.r_len;
        self.row_parts.resize(2 * r_len, 0.0);
        self.row.resize(t.len() * r_len, [0.0; 2]);
        for (j, tj) in t.iter().enumerate() {
            let k = |axis: usize| -tj.psi[axis] * tj.inv_lambda;
            let cols = j * self.c_len..(j + 1) * self.c_len;
            axis_factors(
                [&mut self.col_re[cols.clone()], &mut self.col_im[cols]],
                (c_base, l, local[0]),
                k_pos,
                k(0),
            );
            let (re, im) = self.row_parts.split_at_mut(r_len);
            axis_factors([re, im], (r_base, l, local[1]), k_pos, k(1));
            for (q, (&a, &b)) in self.row[j * r_len..]
                .iter_mut()
                .zip(re.iter().zip(im.iter()))
            {
                *q = [a, b];
            }
        }
    }

    /// The column phasors of wavelength `j` for columns `c0..c0 + BLOCK`.
    #[inline(always)]
    fn cols(&self, j: usize, c0: usize) -> (&[f32; BLOCK], &[f32; BLOCK]) {
        let (re, im) = self.cols_from(j, c0, BLOCK);
        (
            re.try_into().expect("BLOCK wide"),
            im.try_into().expect("BLOCK wide"),
        )
    }

    /// The column phasors of wavelength `j` for columns `c0..c0 + n`.
    #[inline(always)]
    fn cols_from(&self, j: usize, c0: usize, n: usize) -> (&[f32], &[f32]) {
        let at = j * self.c_len + c0 - self.c_base;
        (&self.col_re[at..at + n], &self.col_im[at..at + n])
    }

    /// The row phasors of wavelength `j` from `r0` on.
    #[inline(always)]
    fn rows(&self, j: usize, r0: usize) -> &[[f32; 2]] {
        &self.row[j * self.r_len + r0 - self.r_base..(j + 1) * self.r_len]
    }
}

/// `e^{−k_pos d²} e^{i2π k_turns d}` at `d = (base + i + ½) l − x` for
/// each entry i of `re` and `im`: one axis of [`Axes`] for one wavelength
/// (`k_turns = −ψ/λ`, `k_pos = 1/2σ_c²`). The offset, the phase in turns
/// reduced to [−½, ½] and the Gaussian's exponent are computed in f64, the
/// lane sine, cosine and exponential in f32 (a few f32 ulp of error), 16
/// entries at a time.
#[inline(always)]
fn axis_factors(
    [re, im]: [&mut [f32]; 2],
    (base, l, x): (usize, f64, f64),
    k_pos: f64,
    k_turns: f64,
) {
    const N: usize = 16;
    let d0 = (base as f64 + 0.5) * l - x;
    for (m, (re, im)) in re.chunks_mut(N).zip(im.chunks_mut(N)).enumerate() {
        let (mut u, mut g) = ([0f32; N], [0f32; N]);
        let first = d0 + (m * N) as f64 * l;
        for i in 0..N {
            let d = (i as f64).mul_add(l, first);
            let t = k_turns * d;
            u[i] = (t - lanes::round_f64(t)) as f32;
            g[i] = (-(d * d * k_pos)) as f32;
        }
        for i in 0..N {
            let (s, c) = lanes::sin_cos_turns(u[i]);
            let e = lanes::exp(g[i]);
            u[i] = e * c;
            g[i] = e * s;
        }
        re.copy_from_slice(&u[..re.len()]);
        im.copy_from_slice(&g[..im.len()]);
    }
}

/// [`leaf`] with the phase from [`PhaseTables`] (OHS, R-OHS; ξ2 = 1): adds
/// to each active wavelength's lanes `Σ_rows q_row · amp_k · P_k`, with
/// `amp_k = exp(−2π²σ_k²|ψ̄ + ξ3H'_k|²/λ²)`, `P_k = e^{−i2πξ3H_k/λ}` from the
/// table and `q_row` the row's factor of [`Axes`]; lane i holds column
/// c0 + i % BLOCK, whose factor the caller multiplies in once per leaf. Same
/// texels and same disc test as [`leaf`], so the same sum to float rounding.
/// Rows go `W / BLOCK` at a time: a block's rows are contiguous in the table.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn leaf_tabled<const W: usize>(
    tb: &PhaseTables,
    idx: &[usize],
    hf: &Heightfield,
    [c0, c1, r0, r1]: [usize; 4],
    center: [f64; 2],
    r: f64,
    c: &LeafConstants,
    active: &[usize],
    lanes: &mut [Lanes],
    axes: &Axes,
) -> u64 {
    let group = W / BLOCK;
    let l = hf.texel();
    let lf = l as f32;
    let r2 = (r * r) as f32;
    let n = c1 - c0;
    let dx0 = ((c0 as f64 + 0.5) * l - center[0]) as f32;
    let [px, py, _] = c.psi;
    // Squared column offsets; columns past the heightfield's edge never pass
    // the disc test.
    let mut dx2 = [f32::INFINITY; W];
    for (i, d) in dx2.iter_mut().enumerate() {
        if i % BLOCK < n {
            let dx = dx0 + (i % BLOCK) as f32 * lf;
            *d = dx * dx;
        }
    }
    let block = tb.block(c0, r0);
    // The table's values for the group of rows from `k` on.
    let rows_of = |part: usize, k: usize| -> &[f32; W] {
        block[part * BLOCK2 + k * BLOCK..][..W]
            .try_into()
            .expect("W wide")
    };
    let nearest = dx0.max(0.0).min(dx0 + (n - 1) as f32 * lf);
    // dy² per lane of the group of rows from `k` on (∞ past the block's last
    // row), if a row's nearest texel centre lies in the disc. Functions, not
    // closures, so that they inherit the caller's target features.
    #[inline(always)]
    fn group_dy2<const W: usize>(
        k: usize,
        [r0, r1]: [usize; 2],
        (l, y): (f64, f64),
        nearest2: f32,
        r2: f32,
    ) -> Option<[f32; W]> {
        let mut dy2 = [f32::INFINITY; W];
        let mut any = false;
        for sub in 0..W / BLOCK {
            if k + sub < r1 - r0 {
                let dy = (((r0 + k + sub) as f64 + 0.5) * l - y) as f32;
                let d = dy * dy;
                any |= nearest2 + d <= r2;
                dy2[sub * BLOCK..][..BLOCK].fill(d);
            }
        }
        any.then_some(dy2)
    }
    // The row factors of the group of rows from `k` on, per lane (zero past
    // the block's last row, where no texel is inside).
    #[inline(always)]
    fn row_factors<const W: usize>(rows: &[[f32; 2]], k: usize) -> ([f32; W], [f32; W]) {
        let (mut qr, mut qi) = ([0f32; W], [0f32; W]);
        for sub in 0..W / BLOCK {
            let [a, b] = rows.get(k + sub).copied().unwrap_or([0.0; 2]);
            qr[sub * BLOCK..][..BLOCK].fill(a);
            qi[sub * BLOCK..][..BLOCK].fill(b);
        }
        (qr, qi)
    }
    let dy2_of = |k: usize| group_dy2::<W>(k, [r0, r1], (l, center[1]), nearest * nearest, r2);
    // Per lane, so that the count is no serial chain through the rows.
    let mut count = [0f32; W];
    if let &[j] = active {
        // One wavelength: one pass, the exponent's factors folded into the
        // slopes' (2^{−|a(ψ̄ + ξ3H')|²} with a² = 2π²σ_k² log₂e/λ²).
        let a = (c.dir_factor[j] * std::f32::consts::LOG2_E).sqrt();
        let (ax, bx, by) = (a * c.xi3, a * px, a * py);
        let (part_re, part_im) = (2 + 2 * idx[j], 3 + 2 * idx[j]);
        let rows = axes.rows(j, r0);
        let (mut re, mut im) = ([0f32; W], [0f32; W]);
        for k in (0..BLOCK / group).map(|g| g * group) {
            let Some(dy2) = dy2_of(k) else { continue };
            let (qr, qi) = row_factors::<W>(rows, k);
            let table = [0, 1, part_re, part_im].map(|part| rows_of(part, k));
            let disc = (&dx2, &dy2, r2);
            tabled_terms(
                table,
                disc,
                [&qr, &qi],
                [ax, bx, by],
                &mut count,
                [&mut re, &mut im],
            );
        }
        lanes[j][0][..W].copy_from_slice(&re);
        lanes[j][1][..W].copy_from_slice(&im);
        return lane_sum(&count) as u64;
    }
    // Several: first the wavelength-independent part of every kept group,
    // then each wavelength over the kept groups with its accumulators in
    // registers.
    let mut kept = [0usize; BLOCK];
    let mut n_kept = 0;
    let (mut e_dir, mut inside) = ([[0f32; W]; BLOCK], [[0f32; W]; BLOCK]);
    for k in (0..BLOCK / group).map(|g| g * group) {
        let Some(dy2) = dy2_of(k) else { continue };
        let (sx, sy) = (rows_of(0, k), rows_of(1, k));
        let (e_dir, inside) = (&mut e_dir[n_kept], &mut inside[n_kept]);
        for i in 0..W {
            inside[i] = if dx2[i] + dy2[i] <= r2 { 1.0 } else { 0.0 };
            count[i] += inside[i];
            let ex = px + c.xi3 * sx[i];
            let ey = py + c.xi3 * sy[i];
            e_dir[i] = -(ex * ex + ey * ey);
        }
        kept[n_kept] = k;
        n_kept += 1;
    }
    for &j in active {
        let dir_factor = c.dir_factor[j];
        let (part_re, part_im) = (2 + 2 * idx[j], 3 + 2 * idx[j]);
        let rows = axes.rows(j, r0);
        let (mut re, mut im) = ([0f32; W], [0f32; W]);
        for m in 0..n_kept {
            let k = kept[m];
            let (qr, qi) = row_factors::<W>(rows, k);
            let (pr, pi) = (rows_of(part_re, k), rows_of(part_im, k));
            let (e_dir, inside) = (&e_dir[m], &inside[m]);
            for i in 0..W {
                let amp = inside[i] * lanes::exp(dir_factor * e_dir[i]);
                add_rotated(&mut re[i], &mut im[i], [qr[i], qi[i]], amp, [pr[i], pi[i]]);
            }
        }
        lanes[j][0][..W].copy_from_slice(&re);
        lanes[j][1][..W].copy_from_slice(&im);
    }
    lane_sum(&count) as u64
}

/// `(re, im) += q · amp · p` for complex `q` and `p` and real `amp`: a
/// term's table phasor times its amplitude, turned by its row's factor.
#[inline(always)]
fn add_rotated(re: &mut f32, im: &mut f32, [qr, qi]: [f32; 2], amp: f32, [pr, pi]: [f32; 2]) {
    let (tr, ti) = (amp * pr, amp * pi);
    *re = qr.mul_add(tr, *re);
    *re = (-qi).mul_add(ti, *re);
    *im = qr.mul_add(ti, *im);
    *im = qi.mul_add(tr, *im);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heightfield::Isotropic;
    use crate::optics::{Direction, Model};
    use crate::wave::{Query, WaveSettings};

    /// The one-row (AVX2) and two-row (AVX-512) leaf loops give the same
    /// sums to float rounding, whatever this CPU dispatches to: one
    /// wavelength with and without tables, several with tables, and
    /// wavenumbers in progression (the recurrences), on a surface whose odd
    /// size leaves partial blocks at the edges, with discs that wrap, and
    /// with the same kernel counts, also where the slope-box test prunes
    /// part of the disc (the AVX-512 block row has its own test).
    #[test]
    fn lane_widths_agree() {
        let hf = Isotropic {
            rms_height: 0.3,
            correlation: 6.0,
        }
        .generate(84, 76, 1.0, 3)
        .unwrap();
        let tree = Hierarchy::build(&hf);
        let settings = WaveSettings {
            model: Model::Rohs,
            coherence: 6.0,
        };
        let (k_lo, k_hi) = (1.0 / 0.8, 1.0 / 0.4);
        let progression: Vec<f64> = (0..8)
            .map(|j| 1.0 / (k_lo + (k_hi - k_lo) * (j as f64 + 0.5) / 8.0))
            .collect();
        let single = [0.5];
        let tabled = PhaseTables::build(&hf, 2.0, &[0.5, 0.6, 0.7]);
        let cases: [(&[f64], Option<&PhaseTables>); 4] = [
            (&single, None),
            (&single, Some(&tabled)),
            (&[0.5, 0.6, 0.7], Some(&tabled)),
            (&progression, None),
        ];
        let mut compared = 0;
        for (k, &(wavelengths, tables)) in cases.iter().enumerate() {
            for (m, center) in [[3.0, 70.0], [40.2, 37.9], [83.0, 1.0]]
                .into_iter()
                .enumerate()
            {
                // Near the mirror direction, then 0.6 from it towards each
                // side of the slope boxes, where their test prunes some of
                // the disc's leaves and keeps others.
                let (ix, iy) = (0.1 * m as f64 - 0.1, 0.2);
                let near = [0.05 * k as f64, -0.03];
                for [fx, fy] in [near, [0.6, 0.0], [-0.6, 0.0], [0.0, 0.6], [0.0, -0.6]] {
                    let (ox, oy) = (fx - ix, fy - iy);
                    let q = |wavelength| Query {
                        center,
                        incident: Direction::from_xy(ix, iy).unwrap(),
                        outgoing: Direction::from_xy(ox, oy).unwrap(),
                        wavelength,
                    };
                    let t: Vec<TermConstants> = wavelengths
                        .iter()
                        .map(|&l| TermConstants::new(&q(l), &settings, hf.texel()))
                        .collect();
                    let (mut narrow, mut wide) = (vec![0.0; t.len()], vec![0.0; t.len()]);
                    let mut s = Scratch::default();
                    let n8 =
                        eval_impl::<BLOCK>(&mut s, &hf, &tree, center, &t, &mut narrow, tables);
                    let n16 =
                        eval_impl::<MAX_LANES>(&mut s, &hf, &tree, center, &t, &mut wide, tables);
                    assert_eq!(n8, n16);
                    assert!(n8 > 100, "case {k}: {n8} kernels");
                    let scale = narrow.iter().cloned().fold(0.0, f64::max);
                    for (a, b) in narrow.iter().zip(&wide) {
                        assert!(
                            (a - b).abs() <= 1e-4 * scale,
                            "case {k}, centre {center:?}: {a} vs {b}"
                        );
                        compared += 1;
                    }
                }
            }
        }
        assert_eq!(compared, 5 * 3 * (1 + 1 + 3 + 8));
    }
}
