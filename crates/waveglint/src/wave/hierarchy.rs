//! The pruning hierarchy of the Gabor kernels (paper §5): a quadtree of
//! slope boxes over the periodic heightfield, with position boxes implied by
//! each node's place.

use rayon::prelude::*;

use crate::heightfield::slopes::RowStencil;
use crate::heightfield::Heightfield;
use crate::quadtree::{union, Box4, Node, Quadtree, EMPTY, LEAF};

/// Side of the leaf blocks, in texels.
pub const BLOCK: usize = LEAF;

/// A box of slopes `[min H'x, max H'x, min H'y, max H'y]`.
pub(crate) type SlopeBox = Box4;

/// The quadtree of slope boxes: 16 bytes a node, nothing per texel.
#[derive(Clone, Debug)]
pub struct Hierarchy {
    tree: Quadtree,
}

impl Hierarchy {
    /// Builds the tree for `hf`, with slopes by periodic central differences.
    #[must_use]
    pub fn build(hf: &Heightfield) -> Self {
        let (cols, rows) = Quadtree::leaf_grid(hf);
        let mut boxes = vec![EMPTY; cols * rows];
        boxes
            .par_chunks_mut(cols)
            .enumerate()
            .for_each(|(br, out)| leaf_boxes(hf, br, out));
        Self {
            tree: Quadtree::from_leaves(cols, rows, boxes),
        }
    }

    /// The root node.
    pub(crate) fn root(&self) -> Node {
        self.tree.root()
    }

    /// A node's slope box.
    #[inline]
    pub(crate) fn slope_box(&self, n: Node) -> SlopeBox {
        self.tree.node_box(n)
    }

    /// The box of leaf block (`col`, `row`).
    #[inline]
    pub(crate) fn leaf_box(&self, col: usize, row: usize) -> SlopeBox {
        self.tree.node_box(Node { level: 0, col, row })
    }

    /// Number of levels, leaves included.
    #[cfg(test)]
    fn depth(&self) -> usize {
        self.tree.depth()
    }
}

/// The slope boxes of the leaf blocks in block row `br`, from the f32
/// slopes the leaf loops evaluate (`heightfield/slopes.rs`).
fn leaf_boxes(hf: &Heightfield, br: usize, out: &mut [SlopeBox]) {
    let (w, h) = (hf.width(), hf.height());
    for r in br * BLOCK..((br + 1) * BLOCK).min(h) {
        let stencil = RowStencil::new(hf, r);
        for (bc, b) in out.iter_mut().enumerate() {
            for c in bc * BLOCK..((bc + 1) * BLOCK).min(w) {
                let [sx, sy] = stencil.slope(c);
                *b = union(*b, [sx, sx, sy, sy]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every texel's slope, as the leaf loops compute it, lies inside the box of
    /// every node above it.
    #[test]
    fn boxes_are_conservative_on_odd_sizes() {
        let hf =
            Heightfield::from_fn(37, 21, 0.7, |x, y| (0.3 * x).sin() * (0.2 * y).cos()).unwrap();
        let h = Hierarchy::build(&hf);
        assert_eq!(h.tree.level_size(0), (5, 3));
        for r in 0..21 {
            for c in 0..37 {
                // The f32 central differences, written out here, not read
                // from the stencil the boxes are built with.
                let inv_2l = (0.5 / hf.texel()) as f32;
                let sx = (hf.at(r, c + 1) - hf.at(r, c - 1)) * inv_2l;
                let sy = (hf.at(r + 1, c) - hf.at(r - 1, c)) * inv_2l;
                for lv in 0..h.depth() {
                    let side = BLOCK << lv;
                    let b = h.tree.level_box(lv, r as usize / side, c as usize / side);
                    assert!(
                        b[0] <= sx && sx <= b[1] && b[2] <= sy && sy <= b[3],
                        "texel ({r},{c}) slope ({sx},{sy}) outside level {lv} box {b:?}"
                    );
                }
            }
        }
        assert_eq!(h.tree.level_size(h.depth() - 1), (1, 1));
    }
}
