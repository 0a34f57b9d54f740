//! The pruning hierarchy of the Gabor kernels (paper §5): a quadtree of
//! slope boxes over the periodic heightfield, with position boxes implied by
//! each node's place; for curvature kernels, also each leaf block's bound
//! on its Hessians (docs/physics.md, "Curvature kernels").

use rayon::prelude::*;

use super::kernel::GaborKernel;
use crate::heightfield::curvature::spectral_radius;
use crate::heightfield::slopes::RowStencil;
use crate::heightfield::Heightfield;
use crate::quadtree::{union, Box4, Node, Quadtree, EMPTY, LEAF};

/// Side of the leaf blocks, in texels.
pub const BLOCK: usize = LEAF;

/// A box of slopes `[min H'x, max H'x, min H'y, max H'y]`.
pub(crate) type SlopeBox = Box4;

/// The quadtree of slope boxes: 16 bytes a node, nothing per texel; with
/// curvature kernels 4 bytes more a leaf block.
#[derive(Clone, Debug)]
pub struct Hierarchy {
    tree: Quadtree,
    curvature: Option<CurvatureBounds>,
}

/// The largest spectral radius ρ of the Hessians of each leaf block, row
/// major, and of all: the widening of a curvature kernel's directional
/// window is bounded by it ([`TermConstants::grow_with`]).
///
/// [`TermConstants::grow_with`]: super::query::TermConstants::grow_with
#[derive(Clone, Debug)]
struct CurvatureBounds {
    cols: usize,
    leaf: Vec<f32>,
    max: f32,
}

impl Hierarchy {
    /// Builds the tree for `hf` and linear kernels, with slopes by periodic
    /// central differences.
    #[must_use]
    pub fn build(hf: &Heightfield) -> Self {
        Self::build_for(hf, GaborKernel::Linear)
    }

    /// Builds the tree for `hf` and `kernel`: for curvature kernels with the
    /// Hessians' bounds too.
    #[must_use]
    pub fn build_for(hf: &Heightfield, kernel: GaborKernel) -> Self {
        let (cols, rows) = Quadtree::leaf_grid(hf);
        let mut boxes = vec![EMPTY; cols * rows];
        boxes
            .par_chunks_mut(cols)
            .enumerate()
            .for_each(|(br, out)| leaf_boxes(hf, br, out));
        let curvature = (kernel == GaborKernel::Curvature).then(|| {
            let mut leaf = vec![0f32; cols * rows];
            leaf.par_chunks_mut(cols)
                .enumerate()
                .for_each(|(br, out)| leaf_curvatures(hf, br, out));
            let max = leaf.iter().copied().fold(0.0, f32::max);
            CurvatureBounds { cols, leaf, max }
        });
        Self {
            tree: Quadtree::from_leaves(cols, rows, boxes),
            curvature,
        }
    }

    /// The bound ρ on the Hessians' spectral radius of leaf block (`col`,
    /// `row`), or of every block for `None`; 0 for linear kernels.
    #[inline]
    pub(crate) fn curvature_bound(&self, leaf: Option<(usize, usize)>) -> f32 {
        match (&self.curvature, leaf) {
            (None, _) => 0.0,
            (Some(c), None) => c.max,
            (Some(c), Some((col, row))) => c.leaf[row * c.cols + col],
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

/// The Hessians' bounds of the leaf blocks in block row `br`, from the f32
/// Hessians the leaf loops evaluate (`heightfield/curvature.rs`), raised by
/// 1e-5 relative against the rounding of the spectral radius.
fn leaf_curvatures(hf: &Heightfield, br: usize, out: &mut [f32]) {
    let (w, h) = (hf.width(), hf.height());
    for r in br * BLOCK..((br + 1) * BLOCK).min(h) {
        let stencil = RowStencil::new(hf, r);
        for (bc, rho) in out.iter_mut().enumerate() {
            for c in bc * BLOCK..((bc + 1) * BLOCK).min(w) {
                *rho = rho.max(spectral_radius(stencil.hessian(c)) * (1.0 + 1e-5));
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
        let hf = crate::quadtree::odd_heightfield();
        let h = Hierarchy::build(&hf);
        h.tree.assert_bounds_inside(&hf, |r, c| {
            // The f32 central differences, written out here, not read from
            // the stencil the boxes are built with.
            let inv_2l = (0.5 / hf.texel()) as f32;
            let sx = f64::from((hf.at(r, c + 1) - hf.at(r, c - 1)) * inv_2l);
            let sy = f64::from((hf.at(r + 1, c) - hf.at(r - 1, c)) * inv_2l);
            [sx, sx, sy, sy]
        });
    }
}
