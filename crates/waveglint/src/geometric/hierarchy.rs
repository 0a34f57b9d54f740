//! The pruning hierarchy of the elements: a quadtree over the periodic
//! heightfield whose nodes store a box of the projected normals s their
//! elements can reach within any footprint; positions are implied by the node's
//! place, as in the wave evaluator's tree (paper §5).

use rayon::prelude::*;

use super::element::{Element, FootprintConstants, NORMAL_CUT_SIGMAS};
use super::ndf::element_cut_reach;
use crate::heightfield::slopes::{wrap_next, wrap_prev, RowStencil};
use crate::heightfield::Heightfield;
pub use crate::quadtree::LEAF;
use crate::quadtree::{Box4, Node, Quadtree};

/// A box of projected normals `[min s.x, max s.x, min s.y, max s.y]`.
pub(crate) type NormalBox = Box4;

/// The quadtree of normal boxes: 16 bytes a node, nothing per texel.
#[derive(Clone, Debug)]
pub struct NormalHierarchy {
    tree: Quadtree,
}

impl NormalHierarchy {
    /// Builds the tree. An element at offset `d = m_k − x_c`, `|d| ≤ R`, has its
    /// mean normal at `s_k − β J_k d`, whose component i lies within
    /// `β R ‖row i of J_k‖` of s_k (Cauchy–Schwarz). Its density is below
    /// `exp(−NORMAL_CUT_SIGMAS²/2)` of its peak beyond `NORMAL_CUT_SIGMAS·σ̄_k`
    /// of that mean along any axis, σ̄_k = √(σ_r² + τ²‖J_k‖²_F); and beyond
    /// [`element_cut_reach`] along axis i it fails the leaves' element test,
    /// which would skip it anyway. A leaf's box is the union of its elements'
    /// `s_k ± (β R ‖J_k,i‖ + the smaller of the two)`, rounded outwards to
    /// f32; a parent's is the union of its children's. The second bound is
    /// about ELEMENT_CUT_SIGMAS marginal standard deviations √Σ_k,ii: the
    /// tight one across a brushed surface's grooves, where J_k is nearly all
    /// along one axis and σ̄_k, set by it, is wide along the other.
    #[must_use]
    pub(crate) fn build(hf: &Heightfield, k: &FootprintConstants) -> Self {
        let (cols, rows) = Quadtree::leaf_grid(hf);
        let mut boxes = vec![[0f32; 4]; cols * rows];
        boxes
            .par_chunks_mut(cols)
            .enumerate()
            .for_each(|(br, out)| {
                for (bc, b) in out.iter_mut().enumerate() {
                    *b = leaf_box(hf, k, br, bc);
                }
            });
        Self {
            tree: Quadtree::from_leaves(cols, rows, boxes),
        }
    }

    /// The root node.
    pub(crate) fn root(&self) -> Node {
        self.tree.root()
    }

    /// A node's normal box.
    #[inline]
    pub(crate) fn normal_box(&self, n: Node) -> NormalBox {
        self.tree.node_box(n)
    }

    /// The children of a node above level 0 (up to four).
    #[inline]
    pub(crate) fn children(&self, n: Node) -> impl Iterator<Item = Node> + '_ {
        self.tree.children(n)
    }

    /// The texel columns `c0..c1` and rows `r0..r1` a node covers.
    #[inline]
    pub(crate) fn texel_range(hf: &Heightfield, n: Node) -> (usize, usize, usize, usize) {
        let [c0, c1, r0, r1] = Quadtree::texel_range(hf, n);
        (c0, c1, r0, r1)
    }

    /// Bytes used by the boxes.
    #[must_use]
    pub fn memory_bytes(&self) -> usize {
        self.tree.memory_bytes()
    }

    /// Number of levels, leaves included.
    #[must_use]
    pub fn depth(&self) -> usize {
        self.tree.depth()
    }
}

/// The f32 at or below `v`.
fn round_down(v: f64) -> f32 {
    let f = v as f32;
    if f as f64 > v {
        f - f.abs().max(f32::MIN_POSITIVE) * f32::EPSILON
    } else {
        f
    }
}

/// The f32 at or above `v`.
fn round_up(v: f64) -> f32 {
    -round_down(-v)
}

/// The reach of one element: `[lo x, hi x, lo y, hi y]` in f64.
fn element_reach(e: &Element, k: &FootprintConstants) -> [f64; 4] {
    let j = &e.jacobian;
    let wide = NORMAL_CUT_SIGMAS * k.sigma_bound(e);
    let axes = element_cut_reach(e, k);
    let reach = |i: usize| {
        let shift = k.beta * k.radius * (j[i][0] * j[i][0] + j[i][1] * j[i][1]).sqrt();
        shift + wide.min(axes[i])
    };
    let (gx, gy) = (reach(0), reach(1));
    [
        e.normal[0] - gx,
        e.normal[0] + gx,
        e.normal[1] - gy,
        e.normal[1] + gy,
    ]
}

/// The normal box of leaf block (br, bc).
fn leaf_box(hf: &Heightfield, k: &FootprintConstants, br: usize, bc: usize) -> NormalBox {
    let mut b = [
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    let r_end = ((br + 1) * LEAF).min(hf.height());
    let c_end = ((bc + 1) * LEAF).min(hf.width());
    let (w, l) = (hf.width(), hf.texel());
    for r in br * LEAF..r_end {
        // The heights `Element::fit` reads, from the rows' slices: no
        // modulo per height.
        let s = RowStencil::new(hf, r);
        for c in bc * LEAF..c_end {
            let (cl, cr) = (wrap_prev(c, w), wrap_next(c, w));
            let at = |line: &[f32]| [line[cl], line[c], line[cr]];
            let n = [at(s.below), at(s.row), at(s.above)];
            let e = element_reach(&Element::from_neighbourhood(&n, l), k);
            b = [
                b[0].min(e[0]),
                b[1].max(e[1]),
                b[2].min(e[2]),
                b[3].max(e[3]),
            ];
        }
    }
    [
        round_down(b[0]),
        round_up(b[1]),
        round_down(b[2]),
        round_up(b[3]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every element's reach lies inside the box of every node above it, on a
    /// grid whose sides are not multiples of the leaf.
    #[test]
    fn boxes_are_conservative_on_odd_sizes() {
        let hf = crate::quadtree::odd_heightfield();
        let k = FootprintConstants::new(4.0, 0.01, 3.0, hf.texel());
        let h = NormalHierarchy::build(&hf, &k);
        h.tree
            .assert_bounds_inside(&hf, |r, c| element_reach(&Element::fit(&hf, r, c), &k));
    }

    /// Why boxes of normals cannot prune Patch's queries much
    /// (BENCHMARKS.md, "Geometric optics against wave optics per query"):
    /// on its isotropic surface (h = 0.25 µm, ℓ = 10 µm) at the renderer's
    /// settings for λ = 0.4 µm, one element's own reach spans about a
    /// standard deviation of all the normals. So even a box per element,
    /// the tightest any hierarchy of boxes can get, holds an s at the
    /// distribution's peak for about 30% of the elements (29% measured);
    /// 8×8 leaves hold it in nearly all (95%). Only the exact test (`ndf.rs`, `element_cut`)
    /// prunes, and it visits every element of the footprint.
    #[test]
    fn element_reach_spans_the_normals_on_patch() {
        use crate::geometric::GeometricSettings;
        use crate::heightfield::{Isotropic, Tile};
        let hf = Isotropic::default().tile(Tile::square(256)).unwrap();
        let g = GeometricSettings::matching_wave(10.0, 0.4);
        let k = FootprintConstants::new(g.footprint, g.roughness, g.cut_sigmas, hf.texel());
        let n = hf.width();
        let reach: Vec<[f64; 4]> = (0..n * n)
            .map(|i| element_reach(&Element::fit(&hf, (i / n) as isize, (i % n) as isize), &k))
            .collect();
        let holds = |b: &[f64; 4]| b[0] <= 0.0 && 0.0 <= b[1] && b[2] <= 0.0 && 0.0 <= b[3];
        let own = reach.iter().filter(|b| holds(b)).count() as f64 / reach.len() as f64;
        let tree = NormalHierarchy::build(&hf, &k);
        let (cols, rows) = Quadtree::leaf_grid(&hf);
        let leaves = (0..rows)
            .flat_map(|r| (0..cols).map(move |c| (c, r)))
            .filter(|&(col, row)| {
                let b = tree.normal_box(Node { level: 0, col, row });
                holds(&b.map(f64::from))
            })
            .count() as f64
            / (cols * rows) as f64;
        eprintln!(
            "s = 0: own reach holds it for {own:.3} of the elements, 8×8 leaf boxes {leaves:.3}"
        );
        assert!((0.25..0.5).contains(&own), "{own}");
        assert!(leaves > 0.9, "{leaves}");
    }

    #[test]
    fn rounding_is_outwards() {
        for v in [0.1, -0.1, 1e-30, -1e-30, 0.0, 3.3, -7.77e-5] {
            assert!(round_down(v) as f64 <= v && round_up(v) as f64 >= v, "{v}");
        }
    }
}
