//! The quadtree both pruning hierarchies share (paper §5): levels of
//! four-float boxes over the periodic heightfield's leaf blocks, position
//! boxes implied by a node's place. What the boxes bound (slopes for the wave
//! kernels, reachable normals for the geometric elements) is the caller's.

use crate::heightfield::Heightfield;

/// Side of the leaf blocks, in texels: leaves are evaluated in one tight loop
/// rather than recursing to single texels (docs/architecture.md, "The
/// query's path").
pub const LEAF: usize = 8;

/// A box `[min x, max x, min y, max y]`.
pub(crate) type Box4 = [f32; 4];

/// The empty box, the identity of [`union`].
pub(crate) const EMPTY: Box4 = [
    f32::INFINITY,
    f32::NEG_INFINITY,
    f32::INFINITY,
    f32::NEG_INFINITY,
];

/// The smallest box holding both.
#[inline]
#[must_use]
pub(crate) fn union(a: Box4, b: Box4) -> Box4 {
    [
        a[0].min(b[0]),
        a[1].max(b[1]),
        a[2].min(b[2]),
        a[3].max(b[3]),
    ]
}

/// One level: a `cols × rows` grid of nodes, each covering `LEAF·2^level`
/// texels on a side (clipped at the heightfield's edge).
#[derive(Clone, Debug)]
struct Level {
    cols: usize,
    rows: usize,
    boxes: Vec<Box4>,
}

/// Level 0 holds one box per leaf block; the last level is a single root.
#[derive(Clone, Debug)]
pub(crate) struct Quadtree {
    levels: Vec<Level>,
}

/// A node: its level and its column and row within that level.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Node {
    pub level: usize,
    pub col: usize,
    pub row: usize,
}

impl Quadtree {
    /// Leaf blocks of `hf`: (columns, rows).
    #[must_use]
    pub fn leaf_grid(hf: &Heightfield) -> (usize, usize) {
        (hf.width().div_ceil(LEAF), hf.height().div_ceil(LEAF))
    }

    /// The tree above `leaves` (row-major, `cols × rows`): each parent's box
    /// is the union of its children's.
    #[must_use]
    pub fn from_leaves(cols: usize, rows: usize, leaves: Vec<Box4>) -> Self {
        let mut levels = vec![Level {
            cols,
            rows,
            boxes: leaves,
        }];
        while levels.last().is_some_and(|l| l.cols > 1 || l.rows > 1) {
            let child = levels.last().expect("non-empty");
            levels.push(coarsen(child));
        }
        Self { levels }
    }

    /// The root node.
    #[must_use]
    pub fn root(&self) -> Node {
        Node {
            level: self.levels.len() - 1,
            col: 0,
            row: 0,
        }
    }

    /// A node's box.
    #[inline]
    #[must_use]
    pub fn node_box(&self, n: Node) -> Box4 {
        let l = &self.levels[n.level];
        l.boxes[n.row * l.cols + n.col]
    }

    /// The box of leaf (row, col) of level `level`, for tests.
    #[cfg(test)]
    pub fn level_box(&self, level: usize, row: usize, col: usize) -> Box4 {
        let l = &self.levels[level];
        l.boxes[row * l.cols + col]
    }

    /// The children of a node above level 0 (up to four).
    #[inline]
    pub fn children(&self, n: Node) -> impl Iterator<Item = Node> + '_ {
        let below = &self.levels[n.level - 1];
        let (c0, r0) = (2 * n.col, 2 * n.row);
        (0..4).filter_map(move |k| {
            let (col, row) = (c0 + (k & 1), r0 + (k >> 1));
            (col < below.cols && row < below.rows).then_some(Node {
                level: n.level - 1,
                col,
                row,
            })
        })
    }

    /// The texel columns `c0..c1` and rows `r0..r1` a node covers.
    #[inline]
    #[must_use]
    pub fn texel_range(hf: &Heightfield, n: Node) -> [usize; 4] {
        let side = LEAF << n.level;
        [
            n.col * side,
            ((n.col + 1) * side).min(hf.width()),
            n.row * side,
            ((n.row + 1) * side).min(hf.height()),
        ]
    }

    /// Bytes used by the boxes.
    #[must_use]
    pub fn memory_bytes(&self) -> usize {
        self.levels
            .iter()
            .map(|l| l.boxes.len() * std::mem::size_of::<Box4>())
            .sum()
    }

    /// Number of levels, leaves included.
    #[must_use]
    pub fn depth(&self) -> usize {
        self.levels.len()
    }

    /// Grid size (columns, rows) of a level, for tests.
    #[cfg(test)]
    pub fn level_size(&self, level: usize) -> (usize, usize) {
        (self.levels[level].cols, self.levels[level].rows)
    }

    /// Asserts, for tests, that the tree covers `hf`'s leaf blocks and that
    /// the box `bound(r, c)` of every texel (`[min x, max x, min y, max y]`,
    /// in f64) lies inside the box of every node above the texel, up to a
    /// root of one node: the bound that makes a hierarchy's pruning
    /// conservative.
    #[cfg(test)]
    pub fn assert_bounds_inside(&self, hf: &Heightfield, bound: impl Fn(isize, isize) -> [f64; 4]) {
        assert_eq!(self.level_size(0), Self::leaf_grid(hf));
        for r in 0..hf.height() {
            for c in 0..hf.width() {
                let e = bound(r as isize, c as isize);
                for lv in 0..self.depth() {
                    let side = LEAF << lv;
                    let b = self.level_box(lv, r / side, c / side).map(f64::from);
                    assert!(
                        b[0] <= e[0] && e[1] <= b[1] && b[2] <= e[2] && e[3] <= b[3],
                        "texel ({r},{c}) bound {e:?} outside level {lv} box {b:?}"
                    );
                }
            }
        }
        assert_eq!(self.level_size(self.depth() - 1), (1, 1));
    }
}

/// For the hierarchies' tests: a smooth 37 × 21 heightfield of 0.7 µm
/// texels, whose sides are not multiples of the leaf (5 × 3 leaf blocks,
/// the last column and row of them partial).
#[cfg(test)]
pub(crate) fn odd_heightfield() -> Heightfield {
    Heightfield::from_fn(37, 21, 0.7, |x, y| (0.3 * x).sin() * (0.2 * y).cos()).unwrap()
}

/// The parent level of `child`.
fn coarsen(child: &Level) -> Level {
    let cols = child.cols.div_ceil(2);
    let rows = child.rows.div_ceil(2);
    let mut boxes = Vec::with_capacity(cols * rows);
    for r in 0..rows {
        for c in 0..cols {
            let mut b = EMPTY;
            for (cc, rr) in [
                (2 * c, 2 * r),
                (2 * c + 1, 2 * r),
                (2 * c, 2 * r + 1),
                (2 * c + 1, 2 * r + 1),
            ] {
                if cc < child.cols && rr < child.rows {
                    b = union(b, child.boxes[rr * child.cols + cc]);
                }
            }
            boxes.push(b);
        }
    }
    Level { cols, rows, boxes }
}
