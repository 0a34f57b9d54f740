//! The geometry of a query's disc `|m_k − x_c| ≤ r` on the periodic texel
//! grid, shared by every evaluator of both optics, fast and reference, so
//! that all of them agree on which texels lie in it (docs/physics.md,
//! "The coherence disc"). Texel (row, col) has its centre at
//! `m = ((col + ½) l, (row + ½) l)`; the grid tiles the plane, and each
//! periodic copy holds distinct kernels at their own positions.

use crate::error::{Error, Result, Shown};
use crate::heightfield::Heightfield;
use crate::quadtree::LEAF;

/// The most kernels (or geometric elements) a query's region may span
/// across: a larger σ_c is refused rather than summed for minutes a query
/// or allocated for on every call.
pub const MAX_KERNELS_PER_SIDE: usize = 4096;

/// `Ok` unless `across` elements of `l` µm span a query's region past
/// [`MAX_KERNELS_PER_SIDE`] (or `across` is NaN). `size` names the length
/// that sets the region ("coherence σ_c"), of `value` µm; `elements` and
/// `region` name what is counted and where ("kernels", "its disc").
pub(crate) fn check_across(
    across: f64,
    [size, elements, region]: [&str; 3],
    value: f64,
    l: f64,
) -> Result<()> {
    if across <= MAX_KERNELS_PER_SIDE as f64 {
        return Ok(());
    }
    Err(Error::invalid(format!(
        "{size} = {} µm spans {} {elements} of {} µm across {region}; at most {MAX_KERNELS_PER_SIDE} are supported",
        Shown(value),
        Shown(across.round()),
        Shown(l)
    )))
}

/// Whether offset (dx, dy) lies in the disc of squared radius `r2`: the one
/// test every evaluator makes, in this order of operations.
#[inline(always)]
#[must_use]
pub(crate) fn in_disc(dx: f64, dy: f64, r2: f64) -> bool {
    dx * dx + dy * dy <= r2
}

/// The first and last texel indices, unwrapped and unclipped, whose centres
/// `(i + ½) l` lie in [a, b] (none when last < first).
#[inline(always)]
#[must_use]
pub(crate) fn centre_span(a: f64, b: f64, l: f64) -> [f64; 2] {
    [(a / l - 0.5).ceil(), (b / l - 0.5).floor()]
}

/// The unwrapped texel indices whose centres may lie within `r` of `x`
/// (first, last; empty when last < first).
#[inline]
#[must_use]
pub(crate) fn index_range(x: f64, r: f64, l: f64) -> (isize, isize) {
    let [lo, hi] = centre_span(x - r, x + r, l);
    (lo as isize, hi as isize)
}

/// The texel indices whose centres lie in [a, b], clipped to 0..n (first,
/// last), or `None` if there are none.
#[inline(always)]
#[must_use]
pub(crate) fn texel_span(a: f64, b: f64, n: usize, l: f64) -> Option<(usize, usize)> {
    let [lo, hi] = centre_span(a, b, l);
    let (lo, hi) = (lo.max(0.0), hi.min(n as f64 - 1.0));
    (lo <= hi).then_some((lo as usize, hi as usize))
}

/// The disc's radius `r` widened by a hair for finding whole blocks of
/// texels: a block with no texel in the disc costs time, a block missed by
/// rounding would cost accuracy.
#[inline(always)]
#[must_use]
pub(crate) fn widened(r: f64, l: f64) -> f64 {
    r * (1.0 + 1e-9) + 1e-9 * l
}

/// Block row `br`'s texel rows `r0..r1`, and the texel columns whose centres
/// lie on the chord of the disc (centre `p`, radius `r`) across them at its
/// widest, clipped to the grid (`[w, h]` texels); `None` if no column does.
#[inline(always)]
#[must_use]
pub(crate) fn block_row_chord(
    p: [f64; 2],
    r: f64,
    br: usize,
    l: f64,
    [w, h]: [usize; 2],
) -> Option<([usize; 2], (usize, usize))> {
    let (r0, r1) = (br * LEAF, ((br + 1) * LEAF).min(h));
    let dy = p[1].clamp((r0 as f64 + 0.5) * l, (r1 as f64 - 0.5) * l) - p[1];
    let half = (r * r - dy * dy).max(0.0).sqrt();
    texel_span(p[0] - half, p[0] + half, w, l).map(|cols| ([r0, r1], cols))
}

/// Calls `f(m_k − x_c, row, col)` for every texel whose centre lies within
/// `r` of x_c, rows outer, columns inner. Texel indices run unwrapped over
/// the disc (read them modulo the grid), so periodic copies are distinct
/// kernels at their own positions.
#[inline]
pub(crate) fn for_each_in_disc(
    hf: &Heightfield,
    center: [f64; 2],
    r: f64,
    mut f: impl FnMut([f64; 2], isize, isize),
) {
    let l = hf.texel();
    let (c_lo, c_hi) = index_range(center[0], r, l);
    let (r_lo, r_hi) = index_range(center[1], r, l);
    for row in r_lo..=r_hi {
        let dy = (row as f64 + 0.5) * l - center[1];
        for col in c_lo..=c_hi {
            let dx = (col as f64 + 0.5) * l - center[0];
            if in_disc(dx, dy, r * r) {
                f([dx, dy], row, col);
            }
        }
    }
}

/// Whether any texel centre of `[c0, c1, r0, r1]` (texel side `l`) can lie
/// within `r` of `p`.
#[inline]
#[must_use]
pub(crate) fn range_meets_disc(l: f64, [c0, c1, r0, r1]: [usize; 4], p: [f64; 2], r: f64) -> bool {
    let lo = [(c0 as f64 + 0.5) * l, (r0 as f64 + 0.5) * l];
    let hi = [(c1 as f64 - 0.5) * l, (r1 as f64 - 0.5) * l];
    let dx = (lo[0] - p[0]).max(p[0] - hi[0]).max(0.0);
    let dy = (lo[1] - p[1]).max(p[1] - hi[1]).max(0.0);
    dx * dx + dy * dy <= r * r
}

/// The periodic copies of a tile of size `extent` µm that the disc of radius
/// `r` around `center` meets: for each, its index (px, py) and the centre
/// moved into the base tile, `center − (px, py)·extent`.
pub(crate) fn periodic_copies(
    extent: [f64; 2],
    center: [f64; 2],
    r: f64,
) -> impl Iterator<Item = ([i64; 2], [f64; 2])> {
    let span = move |a: usize| {
        ((center[a] - r) / extent[a]).floor() as i64..=((center[a] + r) / extent[a]).floor() as i64
    };
    span(1).flat_map(move |py| {
        span(0).map(move |px| {
            (
                [px, py],
                [
                    center[0] - px as f64 * extent[0],
                    center[1] - py as f64 * extent[1],
                ],
            )
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The clipped span, the unwrapped range and the disc walk agree on
    /// which texels a disc holds, across the tile's edges too.
    #[test]
    fn spans_and_disc_walk_agree() {
        let hf = Heightfield::flat(20, 12, 0.7).unwrap();
        for (center, r) in [([5.1, 4.3], 2.2), ([0.1, 8.0], 3.0), ([13.9, -1.0], 1.4)] {
            let mut walked = 0;
            for_each_in_disc(&hf, center, r, |d, row, col| {
                assert!(in_disc(d[0], d[1], r * r));
                let (lo, hi) = index_range(center[0], r, 0.7);
                assert!((lo..=hi).contains(&col), "{col} outside {lo}..={hi}");
                let _ = row;
                walked += 1;
            });
            let (lo, hi) = index_range(center[0], r, 0.7);
            let clipped = texel_span(center[0] - r, center[0] + r, 20, 0.7);
            let expect = (lo.max(0) as usize, hi.min(19) as usize);
            assert_eq!(clipped, (expect.0 <= expect.1).then_some(expect));
            assert!(walked > 0);
        }
        assert_eq!(texel_span(-3.0, -2.0, 20, 0.7), None);
    }
}
