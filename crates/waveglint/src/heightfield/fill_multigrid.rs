//! The preconditioner of [`Measurement::fill`](super::Measurement::fill)'s
//! conjugate gradients: one V-cycle of aggregation multigrid. Plain
//! conjugate gradients need about as many steps as a hole is wide (2 min 48 s
//! for a 1024² map with 100 valid points); the V-cycle removes the smooth
//! part of the error on coarser grids, where it is not smooth. Its oracle is
//! the same solver without it (`Solver::Plain`, fill.rs's tests).
//!
//! Each coarse level groups the cells of the level below in 2×2 blocks
//! (aggregates) and keeps only the blocks that hold an unknown with an
//! unknown neighbour, so a map with few or scattered invalid points has
//! small levels. Its matrix is the Galerkin product `Pᵀ A P` with P the
//! piecewise-constant prolongation: again a
//! weighted 5-point operator, `d_I x_I − Σ w_IJ x_J`. Smoothing is one
//! damped Jacobi sweep before and one after the coarse correction, so the
//! cycle is a fixed symmetric operator, as conjugate gradients need.

use rayon::prelude::*;

use super::fill::Laplacian;

/// Jacobi's damping: 2/3, the usual choice for 5-point operators.
const OMEGA: f64 = 2.0 / 3.0;

/// The coarse correction's factor. Piecewise-constant prolongation
/// undershoots smooth errors, so aggregation multigrid commonly
/// over-corrects; measured on nearly empty maps, 1.5 took
/// 36 steps where 1 took 56 (128², 16 valid points) and halved the time of
/// a 1024² fill with 100 (7.5 to 3.7 s); 1.8 was no better.
const OVER_CORRECTION: f64 = 1.5;

/// No neighbour.
const NONE: u32 = u32::MAX;

/// The fine level's diagonal and the coarse levels, finest first.
pub(super) struct Multigrid {
    diag: Vec<f64>,
    levels: Vec<Level>,
}

/// One coarse level: its cells (the 2×2 blocks of the level below that
/// hold a cell with a neighbour), their diagonal and their weighted
/// neighbours.
struct Level {
    /// Each cell of the level below: the cell of this level it belongs to.
    parent: Vec<u32>,
    /// The diagonal d_I.
    diag: Vec<f64>,
    /// Neighbours left, right, up, down (cell indices, or [`NONE`]).
    near: Vec<[u32; 4]>,
    /// Their weights w_IJ.
    weight: Vec<[f64; 4]>,
}

impl Level {
    /// Groups `cells` (grid row and column, in any order; diagonal `diag`;
    /// right and down neighbours with their weights in `forward`) in 2×2
    /// blocks. Cells with no neighbour at all (`linked` false) are left out:
    /// their rows are diagonal, and the smoothing alone serves them (for
    /// scattered dropouts most cells are such, and kept they would make
    /// every level as large as the first).
    fn coarsen(
        cells: &[(usize, usize)],
        diag: impl Fn(usize) -> f64,
        forward: impl Fn(usize) -> [(u32, f64); 2],
        linked: impl Fn(usize) -> bool + Sync,
    ) -> (Level, Vec<(usize, usize)>) {
        let mut blocks: Vec<(usize, usize)> = (0..cells.len())
            .filter(|&k| linked(k))
            .map(|k| (cells[k].0 / 2, cells[k].1 / 2))
            .collect();
        blocks.sort_unstable();
        blocks.dedup();
        let parent: Vec<u32> = (0..cells.len())
            .into_par_iter()
            .map(|k| match linked(k) {
                true => {
                    let (r, c) = cells[k];
                    blocks
                        .binary_search(&(r / 2, c / 2))
                        .expect("a linked cell has a block") as u32
                }
                false => NONE,
            })
            .collect();
        let n = blocks.len();
        let mut level = Level {
            parent,
            diag: vec![0.0; n],
            near: vec![[NONE; 4]; n],
            weight: vec![[0.0; 4]; n],
        };
        for (k, &(r, c)) in cells.iter().enumerate() {
            if level.parent[k] == NONE {
                continue;
            }
            let i = level.parent[k] as usize;
            level.diag[i] += diag(k);
            for (j, w) in forward(k) {
                if j == NONE {
                    continue;
                }
                let pj = level.parent[j as usize] as usize;
                if pj == i {
                    // An edge inside the block: A_ij + A_ji = −2w on d_I.
                    level.diag[i] -= 2.0 * w;
                    continue;
                }
                // A forward edge crosses to the block right of or below.
                let (rj, cj) = cells[j as usize];
                let (side, back) = if rj / 2 == r / 2 && cj / 2 > c / 2 {
                    (1, 0)
                } else {
                    (3, 2)
                };
                level.near[i][side] = pj as u32;
                level.weight[i][side] += w;
                level.near[pj][back] = i as u32;
                level.weight[pj][back] += w;
            }
        }
        (level, blocks)
    }

    fn len(&self) -> usize {
        self.diag.len()
    }

    /// `out = A x` at this level.
    fn apply(&self, x: &[f64], out: &mut [f64]) {
        out.par_iter_mut().enumerate().for_each(|(i, o)| {
            let mut v = self.diag[i] * x[i];
            for (&j, &w) in self.near[i].iter().zip(&self.weight[i]) {
                if j != NONE {
                    v -= w * x[j as usize];
                }
            }
            *o = v;
        });
    }
}

impl Multigrid {
    /// The levels of `a`, down to a single cell.
    pub fn new(a: &Laplacian<'_>) -> Self {
        let cells: Vec<(usize, usize)> = a
            .unknown
            .iter()
            .map(|&i| (i / a.width, i % a.width))
            .collect();
        let forward = |k: usize| {
            a.forward(k)
                .map(|j| j.map_or((NONE, 0.0), |j| (j as u32, 1.0)))
        };
        let (mut level, mut blocks) =
            Level::coarsen(&cells, |k| a.degree(k), forward, |k| a.linked(k));
        let mut levels = Vec::new();
        while level.len() > 1 {
            let next = {
                let l = &level;
                Level::coarsen(
                    &blocks,
                    |i| l.diag[i],
                    |i| {
                        [
                            (l.near[i][1], l.weight[i][1]),
                            (l.near[i][3], l.weight[i][3]),
                        ]
                    },
                    |i| l.near[i].iter().any(|&j| j != NONE),
                )
            };
            levels.push(level);
            (level, blocks) = next;
        }
        levels.push(level);
        let diag = (0..cells.len())
            .into_par_iter()
            .map(|k| a.degree(k))
            .collect();
        Multigrid { diag, levels }
    }

    /// `out = M⁻¹ r`: one V-cycle on A x = r from x = 0.
    pub fn precondition(&self, a: &Laplacian<'_>, r: &[f64], out: &mut [f64]) {
        cycle(
            r,
            out,
            &self.diag,
            |x, y| a.apply(x, y),
            &self.levels[0],
            |rc| self.coarse(0, rc),
        );
    }

    /// The V-cycle's correction at coarse level `l` for right-hand side `b`.
    fn coarse(&self, l: usize, b: &[f64]) -> Vec<f64> {
        let level = &self.levels[l];
        let mut x = vec![0.0; b.len()];
        match self.levels.get(l + 1) {
            // One cell: solved exactly.
            None => {
                for (x, (b, d)) in x.iter_mut().zip(b.iter().zip(&level.diag)) {
                    *x = b / d;
                }
            }
            Some(next) => cycle(
                b,
                &mut x,
                &level.diag,
                |x, y| level.apply(x, y),
                next,
                |rc| self.coarse(l + 1, rc),
            ),
        }
        x
    }
}

/// One V-cycle on `A x = b` from x = 0 at a level with diagonal `diag`:
/// a damped Jacobi sweep, the correction from the `coarse` level (the
/// residual summed into each cell's parent, solved by `solve_coarse`, added
/// back to each child times [`OVER_CORRECTION`]), and another sweep.
fn cycle(
    b: &[f64],
    x: &mut [f64],
    diag: &[f64],
    apply: impl Fn(&[f64], &mut [f64]),
    coarse: &Level,
    solve_coarse: impl Fn(&[f64]) -> Vec<f64>,
) {
    let parent = &coarse.parent;
    x.par_iter_mut()
        .zip(b.par_iter().zip(diag))
        .for_each(|(x, (b, d))| *x = OMEGA * b / d);
    let mut ax = vec![0.0; b.len()];
    apply(x, &mut ax);
    let mut rc = vec![0.0; coarse.len()];
    for (k, &p) in parent.iter().enumerate() {
        if p != NONE {
            rc[p as usize] += b[k] - ax[k];
        }
    }
    let xc = solve_coarse(&rc);
    x.par_iter_mut().zip(parent).for_each(|(x, &p)| {
        if p != NONE {
            *x += OVER_CORRECTION * xc[p as usize];
        }
    });
    apply(x, &mut ax);
    x.par_iter_mut()
        .zip(b.par_iter().zip(&ax))
        .zip(diag)
        .for_each(|((x, (b, ax)), d)| *x += OMEGA * (b - ax) / d);
}
