//! Evaluating the patch-NDF `D_P(s) = Σ_k A_k N(s; ŝ_k, Σ_k) / Σ_k A_k` over
//! the elements of the disc `|m_k − x_c| ≤ R` (see `element.rs`): the
//! denominator in closed separable form, the numerator pruned or brute force.
//!
//! Element offsets are always `d = ((i + 0.5) l − x_c.x, (j + 0.5) l − x_c.y)`
//! for the unwrapped texel index (j, i), the same expression in every
//! evaluator, so that all of them agree on which elements lie in the disc;
//! periodic copies of the heightfield are distinct elements at their own positions.

use std::cell::RefCell;

use super::element::{Element, FootprintConstants};
use super::hierarchy::{NormalHierarchy, LEAF};
use super::terms::{exp, Pending, TermConstants};
use crate::disc::{for_each_in_disc, in_disc, index_range, periodic_copies, range_meets_disc};
use crate::heightfield::slopes::{central_f32, inv_2l_f32, wrap_next, wrap_prev};
use crate::heightfield::Heightfield;
use crate::simd::{self, Kernel, Level, Simd};

/// `Σ_k A_k` over the disc, `A_k = exp(−|d_k|²/2(σ_c² + σ_h²))`, in O(R/l):
/// A_k factors into `a(dx) a(dy)`, and the columns of one row inside the disc
/// are a contiguous run, so each row is one difference of prefix sums of a(dx).
/// The exponentials are [`exp`]'s inlined polynomial (2 ulp), a(dx) and
/// a(dy) each in one loop that runs in vectors (through [`simd::dispatch`]).
/// Each row's run is found from the previous row's by stepping its ends with
/// [`in_disc`] (they move a few columns a row), not by a search: a binary
/// search per end, its branches unpredictable, was about a fifth of this
/// function's time (BENCHMARKS.md, "Preparation skipped …").
///
/// The sum depends on the texel size, the footprint and x_c alone (not on
/// the heights, nor on the grid's size: periodic copies are elements at
/// their own places), so each thread keeps its last one: a renderer asks
/// again at the same x_c for each light of a shading point.
#[must_use]
pub(crate) fn weight_sum(hf: &Heightfield, k: &FootprintConstants, center: [f64; 2]) -> f64 {
    thread_local! {
        static AXES: RefCell<WeightAxes> = RefCell::default();
    }
    let key = [
        hf.texel().to_bits(),
        k.radius.to_bits(),
        k.inv_two_var.to_bits(),
        center[0].to_bits(),
        center[1].to_bits(),
    ];
    AXES.with_borrow_mut(|axes| {
        if let Some((last, sum)) = axes.last {
            if last == key {
                return sum;
            }
        }
        let sum = simd::dispatch(
            Simd::Avx512,
            WeightSum {
                hf,
                k,
                center,
                axes,
            },
        );
        axes.last = Some((key, sum));
        sum
    })
}

/// Per-thread buffers of [`weight_sum`]: the columns' offsets dx and their
/// a(dx) (then prefix sums), the rows' offsets dy and their a(dy); and the
/// last sum with what it was computed for.
#[derive(Default)]
struct WeightAxes {
    dx: Vec<f64>,
    prefix: Vec<f64>,
    dy: Vec<f64>,
    row_weight: Vec<f64>,
    last: Option<([u64; 5], f64)>,
}

/// One [`weight_sum`], as it goes to the SIMD dispatch.
struct WeightSum<'a> {
    hf: &'a Heightfield,
    k: &'a FootprintConstants,
    center: [f64; 2],
    axes: &'a mut WeightAxes,
}

impl Kernel for WeightSum<'_> {
    type Output = f64;
    #[inline(always)]
    fn run(self, _: Level) -> f64 {
        let WeightSum {
            hf,
            k,
            center,
            axes,
        } = self;
        let WeightAxes {
            dx: dxs,
            prefix,
            dy: dys,
            row_weight,
            ..
        } = axes;
        let l = hf.texel();
        let r2 = k.radius * k.radius;
        let (c_lo, c_hi) = index_range(center[0], k.radius, l);
        let (r_lo, r_hi) = index_range(center[1], k.radius, l);
        let offsets =
            |lo: isize, hi: isize, x: f64| (lo..=hi).map(move |i| (i as f64 + 0.5) * l - x);
        let weights = |d: &[f64], out: &mut Vec<f64>| {
            out.resize(d.len(), 0.0);
            for (a, &d) in out.iter_mut().zip(d) {
                *a = exp(-d * d * k.inv_two_var);
            }
        };
        dxs.clear();
        dxs.extend(offsets(c_lo, c_hi, center[0]));
        weights(dxs, prefix);
        // In place: prefix[i] = Σ_{i' < i} a(dx_{i'}).
        prefix.push(0.0);
        let mut acc = 0.0;
        for p in prefix.iter_mut() {
            (*p, acc) = (acc, acc + *p);
        }
        dys.clear();
        dys.extend(offsets(r_lo, r_hi, center[1]));
        weights(dys, row_weight);
        // dx increases with the index; |dx| falls until `mid`, then rises, so
        // the columns of a row in the disc are lo..mid and mid..hi.
        let n = dxs.len();
        let mid = dxs.partition_point(|&dx| dx < 0.0);
        let (mut lo, mut hi) = (mid, mid);
        let mut total = 0.0;
        for (&dy, &a) in dys.iter().zip(row_weight.iter()) {
            let inside = |i: usize| in_disc(dxs[i], dy, r2);
            while lo > 0 && inside(lo - 1) {
                lo -= 1;
            }
            while lo < mid && !inside(lo) {
                lo += 1;
            }
            while hi < n && inside(hi) {
                hi += 1;
            }
            while hi > mid && !inside(hi - 1) {
                hi -= 1;
            }
            if hi > lo {
                total += a * (prefix[hi] - prefix[lo]);
            }
        }
        total
    }
}

/// `Σ_k A_k N(s; ŝ_k, Σ_k)` and `Σ_k A_k` over every element in the disc, with
/// the number of elements: the oracle of the pruning.
#[must_use]
pub(crate) fn brute(
    hf: &Heightfield,
    k: &FootprintConstants,
    center: [f64; 2],
    s: [f64; 2],
) -> (f64, f64, u64) {
    let (mut num, mut den, mut count) = (0.0, 0.0, 0);
    for_each_in_disc(hf, center, k.radius, |d, row, col| {
        let e = Element::fit(hf, row, col);
        num += k.term(&e, d, s);
        den += k.weight(d);
        count += 1;
    });
    (num, den, count)
}

/// `Σ_k A_k N(s; ŝ_k, Σ_k)` over the elements that survive pruning, with the
/// number of elements whose term was evaluated. A node is skipped when its
/// texel centres all miss the disc (in each periodic copy of the heightfield
/// that meets it) or when s lies outside its normal box; in a leaf, an element
/// is skipped when it misses the disc or fails [`element_cut`].
///
/// The traversal and the leaves run compiled for the widest SIMD level the
/// CPU has ([`simd::dispatch`]: AVX-512, AVX2 + FMA or the baseline), so
/// that the element test runs on 8-wide f32 vectors and the terms on 8 (or
/// 4) f64 lanes. All give the same results: neither uses fused operations,
/// and the terms kept are evaluated in the same f64 code.
#[must_use]
pub(crate) fn pruned(
    hf: &Heightfield,
    tree: &NormalHierarchy,
    k: &FootprintConstants,
    center: [f64; 2],
    s: [f64; 2],
) -> (f64, u64) {
    let query = Pruned {
        hf,
        tree,
        k,
        center,
        s,
    };
    simd::dispatch(Simd::Avx512, query)
}

/// One query of [`pruned`], as it goes to the SIMD dispatch.
struct Pruned<'a> {
    hf: &'a Heightfield,
    tree: &'a NormalHierarchy,
    k: &'a FootprintConstants,
    center: [f64; 2],
    s: [f64; 2],
}

impl Kernel for Pruned<'_> {
    type Output = (f64, u64);
    #[inline(always)]
    fn run(self, _: Level) -> (f64, u64) {
        let Pruned {
            hf,
            tree,
            k,
            center,
            s,
        } = self;
        pruned_impl(hf, tree, k, center, s, ELEMENT_CUT_SIGMAS)
    }
}

/// [`pruned`] with the element test at `cut_sigmas` (infinite: no element test).
#[inline(always)]
fn pruned_impl(
    hf: &Heightfield,
    tree: &NormalHierarchy,
    k: &FootprintConstants,
    center: [f64; 2],
    s: [f64; 2],
    cut_sigmas: f64,
) -> (f64, u64) {
    let [ex, ey] = hf.extent();
    let l = hf.texel();
    let r = k.radius;
    // The node test works in tile-local coordinates, which round differently
    // from the element offsets: widen it so it never drops an element.
    let r_node = r + 1e-9 * (r + ex + ey + center[0].abs() + center[1].abs());
    let (sx, sy) = (s[0] as f32, s[1] as f32);
    let (w, h) = (hf.width() as i64, hf.height() as i64);
    let cut = ElementCut::new(hf, k, s, cut_sigmas);
    let terms = TermConstants::new(k, l, s);
    let mut pending = Pending::new();
    let mut stack = Vec::with_capacity(64);
    for ([px, py], local) in periodic_copies([ex, ey], center, r) {
        stack.push(tree.root());
        while let Some(n) = stack.pop() {
            let range = NormalHierarchy::texel_range(hf, n);
            let (c0, c1, r0, r1) = range;
            if !range_meets_disc(l, [c0, c1, r0, r1], local, r_node) {
                continue;
            }
            let b = tree.normal_box(n);
            if sx < b[0] || sx > b[1] || sy < b[2] || sy > b[3] {
                continue;
            }
            if n.level == 0 {
                let shift = [px * w, py * h];
                leaf(hf, k, &cut, &terms, &mut pending, range, shift, center);
            } else {
                stack.extend(tree.children(n));
            }
        }
    }
    pending.finish(&terms)
}

/// The relative rounding margin of [`element_cut`]: its f32 quadratic form can
/// be off by a few tens of f32 epsilons (6·10⁻⁸) of `tr(Σ_k)·|e|²` when Σ_k is
/// ill-conditioned (a sharp ridge at σ_r → 0 cancels in the adjugate), so an
/// element is skipped only when it fails the cut by more than 10⁻⁴ of that.
const CUT_MARGIN: f32 = 1e-4;

/// How far from the element's mean ŝ_k, along each axis, s may lie and still
/// pass [`element_cut`]: beyond it the test skips the element whatever the
/// other component. With Σ_k = σ_r² I + τ² J_k J_kᵀ and the test's slack,
/// an element is skipped when `eᵀ M e > cut² det Σ_k`, `M = adj Σ_k − m I`,
/// `m = 2·CUT_MARGIN·tr Σ_k` (twice the test's margin, so that its f32
/// rounding cannot keep what this bound says it skips); for M positive
/// definite the least `eᵀ M e` at a given e_x is `e_x² det M / M_yy`, so the
/// reach along x is `√(cut² det Σ_k M_yy / det M)` (along y alike); it is
/// infinite where M is not (Σ_k conditioned beyond about 1/m). For a
/// well-conditioned Σ_k it is ELEMENT_CUT_SIGMAS·√Σ_k,ii.
pub(super) fn element_cut_reach(e: &Element, k: &FootprintConstants) -> [f64; 2] {
    let ReachForm { a, b, c, det, m } = ReachForm::new(e, k);
    let (mxx, myy) = (c - m, a - m);
    let det_m = mxx * myy - b * b;
    if !(mxx > 0.0 && myy > 0.0 && det_m > 0.0) {
        return [f64::INFINITY; 2];
    }
    let cut2 = ELEMENT_CUT_SIGMAS * ELEMENT_CUT_SIGMAS;
    [
        (cut2 * det * myy / det_m).sqrt(),
        (cut2 * det * mxx / det_m).sqrt(),
    ]
}

/// What [`element_cut_reach`] reads of an element: Σ_k = [[a, b], [b, c]]
/// and det Σ_k ([`FootprintConstants::covariance`]), and the margin m.
struct ReachForm {
    a: f64,
    b: f64,
    c: f64,
    det: f64,
    m: f64,
}

impl ReachForm {
    fn new(e: &Element, k: &FootprintConstants) -> Self {
        let ([a, b, c], det) = k.covariance(e);
        Self {
            a,
            b,
            c,
            det,
            m: 2.0 * f64::from(CUT_MARGIN) * (a + c),
        }
    }
}

/// What [`element_cut`] needs besides the element, in f32.
struct ElementCut {
    s: [f32; 2],
    beta: f32,
    tau2: f32,
    rough2: f32,
    /// The cut squared, ELEMENT_CUT_SIGMAS² (∞: keep every element).
    cut2: f32,
    /// 1/2l, 1/l² and 1/4l²: central differences in f32.
    inv_2l: f32,
    inv_l2: f32,
    inv_4l2: f32,
}

impl ElementCut {
    fn new(hf: &Heightfield, k: &FootprintConstants, s: [f64; 2], cut_sigmas: f64) -> Self {
        let l = hf.texel();
        Self {
            s: [s[0] as f32, s[1] as f32],
            beta: k.beta as f32,
            tau2: k.tau2 as f32,
            rough2: k.rough2 as f32,
            cut2: (cut_sigmas * cut_sigmas) as f32,
            inv_2l: inv_2l_f32(l),
            inv_l2: (1.0 / (l * l)) as f32,
            inv_4l2: (0.25 / (l * l)) as f32,
        }
    }
}

/// The element test of the leaves skips an element when s lies more than
/// this many standard deviations of Σ_k from its mean (Mahalanobis distance),
/// where it adds below `exp(−6²/2) = 1.5·10⁻⁸` of its own peak.
///
/// Six rather than the boxes' [`NORMAL_CUT_SIGMAS`](super::NORMAL_CUT_SIGMAS)
/// = 4: the boxes apply that bound along the widest axis of Σ_k (or this
/// test's own, [`element_cut_reach`], where it is tighter) and after the
/// largest shift β R ‖J_k‖ any offset in the disc can give, so what they
/// skip lies far beyond 4σ in practice; the element test measures the exact
/// distance, and at 4 it would skip elements the boxes keep at a level the
/// tests can see (pruned vs brute force moved by 4·10⁻⁴ relative where D_P is
/// small, against the 10⁻⁶ the tests ask). At 6 the elements skipped add
/// 10⁻⁸ of their peaks, and the test still skips most elements of the leaves
/// the boxes keep when the elements are narrow (Patch scene, scratched:
/// 480 of 2,700 elements a query evaluated, against 285 at 4).
pub(crate) const ELEMENT_CUT_SIGMAS: f64 = 6.0;

/// Whether each element of one leaf row may contribute at s: false when s
/// lies more than [`ELEMENT_CUT_SIGMAS`] standard deviations of Σ_k from the
/// element's mean ŝ_k = s_k − β J_k d (Mahalanobis distance
/// `eᵀ Σ_k⁻¹ e > cut²`, e = s − ŝ_k).
///
/// The boxes of [`NormalHierarchy`] prune by the same kind of bound, per
/// block: they keep `s_k ± (β R ‖J_k,i‖ + 4σ̄_k)` per axis, σ̄_k ≥ √λ_max, so
/// an element they skip is more than 4 standard deviations from ŝ_k at any
/// offset in the disc. Here each element is measured at its own offset and
/// along the direction of s − ŝ_k, which is what makes the test sharp: with
/// σ_r ≈ 0.003 most elements of a kept leaf fail it, and it costs ≈ 50 f32
/// operations on 8 lanes, against a term's two f64 divisions, two square
/// roots and an exp.
///
/// Lane j is the texel whose 3×3 neighbourhood is `line[dr][j + dc]`
/// (heights as [`Element::from_neighbourhood`] takes them) at offset
/// `(dx[j], dy)`. Straight-line f32 arithmetic over the lanes so that it
/// vectorises: differences of neighbours first, so that large height offsets
/// cancel exactly, and the quadratic form compared with `cut²·det Σ_k`
/// rather than divided by it. A NaN anywhere keeps the element, for the exact
/// f64 path to see.
#[inline(always)]
fn element_cut(
    c: &ElementCut,
    line: [&[f32; LEAF + 2]; 3],
    dx: &[f32; LEAF],
    dy: f32,
) -> [bool; LEAF] {
    let mut keep = [true; LEAF];
    let (t, r2) = (c.tau2, c.rough2);
    for j in 0..LEAF {
        let (h00, h01, h02) = (line[0][j], line[0][j + 1], line[0][j + 2]);
        let (h10, h11, h12) = (line[1][j], line[1][j + 1], line[1][j + 2]);
        let (h20, h21, h22) = (line[2][j], line[2][j + 1], line[2][j + 2]);
        let gx = central_f32(h10, h12, c.inv_2l);
        let gy = central_f32(h01, h21, c.inv_2l);
        let hxx = ((h12 - h11) - (h11 - h10)) * c.inv_l2;
        let hyy = ((h21 - h11) - (h11 - h01)) * c.inv_l2;
        let hxy = ((h22 - h20) - (h02 - h00)) * c.inv_4l2;
        let inv_q2 = 1.0 / (1.0 + gx * gx + gy * gy);
        let inv_q = inv_q2.sqrt();
        let p00 = (1.0 - gx * gx * inv_q2) * inv_q;
        let p01 = -gx * gy * inv_q2 * inv_q;
        let p11 = (1.0 - gy * gy * inv_q2) * inv_q;
        let j00 = -(p00 * hxx + p01 * hxy);
        let j01 = -(p00 * hxy + p01 * hyy);
        let j10 = -(p01 * hxx + p11 * hxy);
        let j11 = -(p01 * hxy + p11 * hyy);
        let ex = c.s[0] + gx * inv_q + c.beta * (j00 * dx[j] + j01 * dy);
        let ey = c.s[1] + gy * inv_q + c.beta * (j10 * dx[j] + j11 * dy);
        let jx = j00 * j00 + j01 * j01;
        let jy = j10 * j10 + j11 * j11;
        let a = r2 + t * jx;
        let b = t * (j00 * j10 + j01 * j11);
        let cc = r2 + t * jy;
        // det J = det(∂s/∂g) det(Hess H) = det(Hess H)/q⁴: no cancellation in J.
        let det_j = (hxx * hyy - hxy * hxy) * (inv_q2 * inv_q2);
        let det = r2 * (r2 + t * (jx + jy)) + t * t * det_j * det_j;
        let quad = cc * ex * ex - 2.0 * b * ex * ey + a * ey * ey;
        let slack = CUT_MARGIN * (a + cc) * (ex * ex + ey * ey);
        // Skip only on a definite answer: NaN compares false and keeps the element.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        let kept = !(quad - slack > c.cut2 * det);
        keep[j] = kept;
    }
    keep
}

/// Queues the elements of one leaf block inside the disc that pass
/// [`element_cut`], for the periodic copy whose first texel has unwrapped
/// index `shift` = (col, row). Each row of the block is tested in one pass
/// over its (up to) LEAF lanes in f32; the elements kept are fitted and
/// evaluated in f64 by [`Pending`], in batches.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn leaf<'a>(
    hf: &'a Heightfield,
    k: &FootprintConstants,
    cut: &ElementCut,
    terms: &TermConstants,
    pending: &mut Pending,
    (c0, c1, r0, r1): (usize, usize, usize, usize),
    shift: [i64; 2],
    center: [f64; 2],
) {
    debug_assert!(c1 - c0 <= LEAF && r1 - r0 <= LEAF);
    let l = hf.texel();
    let r2 = k.radius * k.radius;
    let (w, h) = (hf.width(), hf.height());
    let data = hf.data();
    // Columns c0 − 1 ..= c0 + LEAF, wrapped; lanes past c1 read valid columns
    // and are masked out by an infinite offset.
    let cols: [usize; LEAF + 2] = std::array::from_fn(|j| (c0 + j + w - 1) % w);
    let contiguous = c0 >= 1 && c0 + LEAF < w;
    let dxs: [f64; LEAF] = std::array::from_fn(|j| {
        if c0 + j < c1 {
            ((c0 as i64 + j as i64 + shift[0]) as f64 + 0.5) * l - center[0]
        } else {
            f64::INFINITY
        }
    });
    let dxs32: [f32; LEAF] = dxs.map(|dx| if dx.is_finite() { dx as f32 } else { 0.0 });
    // |d|² as `in_disc` sums it, so that the disc holds the same elements as in `brute`.
    let dx2: [f64; LEAF] = dxs.map(|dx| dx * dx);
    for r in r0..r1 {
        let dy = ((r as i64 + shift[1]) as f64 + 0.5) * l - center[1];
        if dy * dy > r2 {
            continue;
        }
        let rows = [
            &data[wrap_prev(r, h) * w..][..w],
            &data[r * w..][..w],
            &data[wrap_next(r, h) * w..][..w],
        ];
        // Interior blocks read the heightfield's rows in place; the others
        // (and blocks at a seam) gather their wrapped columns first. Fixed-
        // length views: static indices below, so the lane loops vectorise.
        let mut line = [[0f32; LEAF + 2]; 3];
        let lines: [&[f32; LEAF + 2]; 3] = if contiguous {
            let view = |row: &'a [f32]| -> &'a [f32; LEAF + 2] {
                row[c0 - 1..c0 + LEAF + 1]
                    .try_into()
                    .expect("LEAF + 2 heights")
            };
            [view(rows[0]), view(rows[1]), view(rows[2])]
        } else {
            for (out, row) in line.iter_mut().zip(&rows) {
                for (v, &i) in out.iter_mut().zip(&cols) {
                    *v = row[i];
                }
            }
            [&line[0], &line[1], &line[2]]
        };
        let keep = element_cut(cut, lines, &dxs32, dy as f32);
        // The lanes kept as a bit mask, visited in order without a branch per lane.
        let dy2 = dy * dy;
        let mut mask = 0u32;
        for j in 0..LEAF {
            mask |= u32::from(keep[j] & (dx2[j] + dy2 <= r2)) << j;
        }
        while mask != 0 {
            let j = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            let n = std::array::from_fn(|dr| std::array::from_fn(|dc| lines[dr][j + dc]));
            pending.push(terms, n, [dxs[j], dy]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The separable denominator equals the direct sum, including footprints
    /// that cover several periodic copies and centres off the base tile.
    #[test]
    fn weight_sum_matches_direct_sum() {
        let hf = Heightfield::from_fn(16, 11, 0.8, |x, y| 0.1 * (x + 2.0 * y).sin()).unwrap();
        let other = Heightfield::flat(13, 11, 0.7).unwrap();
        // Repeated centres, with another footprint, cut or texel between
        // them: each thread's last sum is kept, and must not be served there.
        for (sc, cut, c, hf) in [
            (2.0, 3.0, [3.1, 4.7], &hf),
            (2.0, 3.0, [3.1, 4.7], &hf),
            (3.0, 3.0, [3.1, 4.7], &hf),
            (3.0, 2.0, [3.1, 4.7], &hf),
            (3.0, 2.0, [3.1, 4.7], &other),
            (7.5, 3.0, [0.05, 8.7], &hf),
            (0.1, 3.0, [6.0, 2.0], &hf),
            (11.0, 3.0, [-30.3, 100.9], &hf),
        ] {
            let k = FootprintConstants::new(sc, 0.01, cut, hf.texel());
            let fast = weight_sum(hf, &k, c);
            let (_, slow, count) = brute(hf, &k, c, [0.0, 0.0]);
            assert!(count > 0);
            assert!(
                (fast - slow).abs() <= 1e-12 * slow,
                "σ_c {sc}, centre {c:?}: separable {fast} vs direct {slow} over {count} elements"
            );
        }
    }

    /// [`element_cut_reach`] is a bound of the f32 element test: s just past
    /// it along either axis, whatever the other component, fails
    /// [`element_cut`], on surfaces from smooth to sharply scratched; and it
    /// is tight: 3% inside it, where the test's form is least along the
    /// line, nearly every element is kept.
    #[test]
    fn element_cut_reach_bounds_the_element_test() {
        use crate::geometric::GeometricSettings;
        use crate::heightfield::{Brushed, Isotropic, Scratched};
        let surfaces = [
            Scratched::default().generate(64, 64, 1.0, 3).unwrap(),
            Isotropic::default().generate(64, 64, 1.0, 5).unwrap(),
            Brushed::default().generate(64, 64, 1.0, 7).unwrap(),
        ];
        let (mut tested, mut finite, mut tight) = (0usize, 0usize, 0usize);
        for (hf, sigma_c) in surfaces.iter().zip([10.0, 4.0, 10.0]) {
            let g = GeometricSettings::matching_wave(sigma_c, 0.5);
            let k = FootprintConstants::new(g.footprint, g.roughness, g.cut_sigmas, hf.texel());
            let w = hf.width() as isize;
            for i in 0..w * w {
                let (row, col) = (i / w, i % w);
                let line: [[f32; LEAF + 2]; 3] = std::array::from_fn(|dr| {
                    std::array::from_fn(|dc| hf.at(row + dr as isize - 1, col + dc as isize - 2))
                });
                let e = Element::from_neighbourhood(
                    &std::array::from_fn(|dr| std::array::from_fn(|dc| line[dr][dc + 1])),
                    hf.texel(),
                );
                let reach = element_cut_reach(&e, &k);
                for axis in 0..2 {
                    if !reach[axis].is_finite() {
                        continue;
                    }
                    finite += 1;
                    let kept_at = |t: f64, other: f64| {
                        let mut s = e.normal;
                        s[axis] += t;
                        s[1 - axis] += other;
                        let cut = ElementCut::new(hf, &k, s, ELEMENT_CUT_SIGMAS);
                        element_cut(&cut, [&line[0], &line[1], &line[2]], &[0.0; LEAF], 0.0)[1]
                    };
                    for sign in [-1.0, 1.0] {
                        let t = sign * reach[axis] * (1.0 + 1e-6);
                        for other in [0.0, 0.003, -0.01, 0.05, -0.2, 1.0] {
                            tested += 1;
                            assert!(
                                !kept_at(t, other * reach[axis] / (reach[axis] + 1e-3)),
                                "element ({row}, {col}), axis {axis}: kept at {t} past its reach"
                            );
                        }
                        // The other component where the test's quadratic
                        // form is least.
                        let ReachForm { a, b, c, m, .. } = ReachForm::new(&e, &k);
                        let least = b / if axis == 0 { a - m } else { c - m };
                        tight += usize::from(kept_at(0.97 * t, 0.97 * t * least));
                    }
                }
            }
        }
        eprintln!(
            "{tested} tests past the reach; {} finite reaches, {tight} kept at 97%",
            2 * finite
        );
        assert!(
            finite > 10_000 && tight * 10 > 2 * finite * 9,
            "{finite} {tight}"
        );
    }

    /// The element test is an approximation: it skips elements that add below
    /// `exp(−ELEMENT_CUT_SIGMAS²/2)` of their peak. In the regime it is made
    /// for (narrow elements: the wave-matching roughness λ/(4√2πσ_c) = 0.0028
    /// at σ_c = 10 µm, λ = 0.5 µm), on generated scratched and isotropic
    /// surfaces, over s from the peak of D_P to its far tail, the error it
    /// adds to the node pruning's is measured ≤ 9·10⁻⁹ of the peak of D_P
    /// (bound 2·10⁻⁸) and ≤ 4·10⁻⁶ relative wherever D_P exceeds 10⁻³ of its
    /// peak (bound 2·10⁻⁵); the total against the brute-force oracle
    /// `ndf_brute` stays that of the node pruning, ≤ 4.4·10⁻⁶ of the peak
    /// (bound 2·10⁻⁵), set by the boxes' 4σ bound, hundreds of times the
    /// element test's. And it must skip most of the elements, or it would
    /// not pay.
    #[test]
    fn element_cut_error_against_brute_force() {
        use crate::geometric::{GeometricBrdf, GeometricSettings};
        use crate::heightfield::{Isotropic, Scratched};
        let scratched = Scratched {
            count: 40,
            depth: 0.2,
            width: 1.0,
            length: 60.0,
            noise_rms: 0.05,
            noise_correlation: 5.0,
        }
        .generate(128, 128, 1.0, 3)
        .unwrap();
        let iso = Isotropic {
            rms_height: 0.2,
            correlation: 10.0,
        }
        .generate(128, 128, 1.0, 8)
        .unwrap();
        let settings = GeometricSettings::matching_wave(10.0, 0.5);
        let (mut n_cut, mut n_nodes) = (0u64, 0u64);
        for (name, hf) in [("scratched", &scratched), ("isotropic", &iso)] {
            let b = GeometricBrdf::new(hf, settings).unwrap();
            let k = &b.k;
            for c in [[64.3, 60.9], [3.1, 125.2], [100.0, 20.5]] {
                let den = weight_sum(hf, k, c);
                // (with the element test, nodes only, brute force)
                let mut vals = Vec::new();
                for row in 0..25 {
                    for col in 0..25 {
                        let s = [(col as f64 - 12.0) * 0.006, (row as f64 - 12.0) * 0.006];
                        let (p, np) = pruned(hf, &b.tree, k, c, s);
                        let (q, nq) = pruned_impl(hf, &b.tree, k, c, s, f64::INFINITY);
                        n_cut += np;
                        n_nodes += nq;
                        vals.push((p / den, q / den, b.ndf_brute(c, s)));
                    }
                }
                let peak = vals.iter().map(|v| v.2).fold(0.0, f64::max);
                let max =
                    |f: &dyn Fn(&(f64, f64, f64)) -> f64| vals.iter().map(f).fold(0.0, f64::max);
                let added = max(&|v| (v.0 - v.1).abs()) / peak;
                let rel = max(&|v| {
                    if v.1 > 1e-3 * peak {
                        (v.0 - v.1).abs() / v.1
                    } else {
                        0.0
                    }
                });
                let total = max(&|v| (v.0 - v.2).abs()) / peak;
                let nodes = max(&|v| (v.1 - v.2).abs()) / peak;
                eprintln!(
                    "{name}, centre {c:?}: element test adds {added:.1e} of the peak \
                     ({rel:.1e} relative); against brute force {total:.1e} (nodes only {nodes:.1e})"
                );
                assert!(added <= 2e-8, "{name} {c:?}: added {added:e} of the peak");
                assert!(rel <= 2e-5, "{name} {c:?}: added {rel:e} relative");
                assert!(total <= 2e-5, "{name} {c:?}: {total:e} of the peak");
            }
        }
        eprintln!("elements evaluated: {n_cut} with the element test, {n_nodes} without");
        assert!(n_cut * 3 < n_nodes, "{n_cut} of {n_nodes}");
    }
}
