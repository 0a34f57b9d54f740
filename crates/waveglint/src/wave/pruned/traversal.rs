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

/// The block rows the disc of `t` (radius `t.radius`, centre `p` in the
/// base tile) crosses, none if the root's slope box fails the directional
/// test with `grow`. An iterator rather than a callback: the hot loops that
/// consume it must not sit in a closure, whose body is compiled without the
/// SIMD level's features (`simd/mod.rs`).
#[inline(always)]
pub(super) fn block_rows(
    hf: &Heightfield,
    tree: &Hierarchy,
    p: [f64; 2],
    t: &TermConstants,
    grow: f64,
) -> BlockRows {
    let (l, w, h) = (hf.texel(), hf.width(), hf.height());
    let r = widened(t.radius, l);
    let span = direction_meets_box(t, tree.slope_box(tree.root()), grow)
        .then(|| texel_span(p[1] - r, p[1] + r, h, l))
        .flatten();
    let (next, last) = match span {
        Some((row_lo, row_hi)) => (row_lo / BLOCK, row_hi / BLOCK),
        None => (1, 0),
    };
    BlockRows {
        p,
        r,
        l,
        size: [w, h],
        next,
        last,
    }
}

/// The iterator of [`block_rows`]: block rows `next..=last`, those whose
/// chord holds a texel centre.
pub(super) struct BlockRows {
    p: [f64; 2],
    r: f64,
    l: f64,
    size: [usize; 2],
    next: usize,
    last: usize,
}

impl Iterator for BlockRows {
    type Item = BlockRowSpan;

    #[inline(always)]
    fn next(&mut self) -> Option<BlockRowSpan> {
        while self.next <= self.last {
            let br = self.next;
            self.next += 1;
            if let Some((rows, (col_lo, col_hi))) =
                block_row_chord(self.p, self.r, br, self.l, self.size)
            {
                let cols = (col_lo / BLOCK, col_hi / BLOCK);
                return Some(BlockRowSpan { br, rows, cols });
            }
        }
        None
    }
}

/// A leaf block that survives: texel range `[c0, c1, r0, r1]`, slope box
/// and curvature bound ([`Hierarchy::curvature_bound`]).
pub(super) type Leaf = ([usize; 4], [f32; 4], f32);

/// The leaf blocks of the disc around `p` whose slope box passes
/// [`direction_meets_box`] with the term `t` of the widest window, into
/// `leaves`.
pub(super) fn leaves_meeting(
    hf: &Heightfield,
    tree: &Hierarchy,
    p: [f64; 2],
    t: &TermConstants,
    leaves: &mut Vec<Leaf>,
) {
    leaves.clear();
    let w = hf.width();
    let root_grow = t.grow_with(tree.curvature_bound(None));
    for s in block_rows(hf, tree, p, t, root_grow) {
        let [r0, r1] = s.rows;
        for bc in s.cols.0..=s.cols.1 {
            let b = tree.leaf_box(bc, s.br);
            let rho = tree.curvature_bound(Some((bc, s.br)));
            if direction_meets_box(t, b, t.grow_with(rho)) {
                leaves.push(([bc * BLOCK, ((bc + 1) * BLOCK).min(w), r0, r1], b, rho));
            }
        }
    }
}
