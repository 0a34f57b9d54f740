//! Which leaf blocks a query evaluates: those with a texel centre in its
//! disc whose slope box passes the directional test (paper §5;
//! docs/physics.md, "Pruning"). Oracle: brute force over the whole disc
//! (`tests/pruning.rs`).
//!
//! The disc spans a few dozen leaves, so they are enumerated block row by
//! block row from the disc's chords rather than found by descending the
//! tree; the root's box is tested first, so that queries far from every
//! slope end at once. A parent's box holds its children's, so this is the
//! set the descent would find. The chords are widened by a hair
//! ([`widened`]).

use crate::disc::{block_row_chord, texel_span, widened};
use crate::heightfield::Heightfield;
use crate::wave::hierarchy::{Hierarchy, BLOCK};
use crate::wave::query::TermConstants;
use crate::wave::slope_box::direction_meets_box;

/// One block row a disc crosses: its index, texel rows `r0..r1` and the
/// leaf-block columns of its chord, first and last.
#[derive(Clone, Copy, Debug)]
pub(super) struct BlockRowSpan {
    pub br: usize,
    pub rows: [usize; 2],
    pub cols: (usize, usize),
}

/// Calls `f` for each block row the disc of `t` (radius `t.radius`, centre
/// `p` in the base tile) crosses, unless the root's slope box fails the
/// directional test with `grow`.
#[inline(always)]
pub(super) fn for_each_block_row(
    hf: &Heightfield,
    tree: &Hierarchy,
    p: [f64; 2],
    t: &TermConstants,
    grow: f64,
    mut f: impl FnMut(BlockRowSpan),
) {
    if !direction_meets_box(t, tree.slope_box(tree.root()), grow) {
        return;
    }
    let (l, w, h) = (hf.texel(), hf.width(), hf.height());
    let r = widened(t.radius, l);
    let Some((row_lo, row_hi)) = texel_span(p[1] - r, p[1] + r, h, l) else {
        return;
    };
    for br in row_lo / BLOCK..=row_hi / BLOCK {
        if let Some((rows, (col_lo, col_hi))) = block_row_chord(p, r, br, l, [w, h]) {
            let cols = (col_lo / BLOCK, col_hi / BLOCK);
            f(BlockRowSpan { br, rows, cols });
        }
    }
}

/// The leaf blocks of the disc around `p` whose slope box passes
/// [`direction_meets_box`] with `grow`, with their texel ranges
/// `[c0, c1, r0, r1]` and boxes, into `leaves`.
pub(super) fn leaves_meeting(
    hf: &Heightfield,
    tree: &Hierarchy,
    p: [f64; 2],
    t: &TermConstants,
    grow: f64,
    leaves: &mut Vec<([usize; 4], [f32; 4])>,
) {
    leaves.clear();
    let w = hf.width();
    for_each_block_row(hf, tree, p, t, grow, |s| {
        let [r0, r1] = s.rows;
        for bc in s.cols.0..=s.cols.1 {
            let b = tree.leaf_box(bc, s.br);
            if direction_meets_box(t, b, grow) {
                leaves.push(([bc * BLOCK, ((bc + 1) * BLOCK).min(w), r0, r1], b));
            }
        }
    });
}
