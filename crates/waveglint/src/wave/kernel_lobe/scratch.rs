//! The per-thread buffers of a query: the position weights Px and Py and
//! their running sums, kept for the next query of the same x_c, and the
//! column runs and blocks the density sum visits.

use std::cell::RefCell;

use super::position::{axis_weights, running_sums, runs};
use super::{Frame, KernelLobe};
use crate::wave::hierarchy::BLOCK;

/// Per-thread buffers of the position weights, reused from call to call.
#[derive(Default)]
pub(super) struct Scratch {
    pub(super) cols: Vec<f64>,
    pub(super) rows: Vec<f64>,
    /// Their running sums, which [`pick`](super::position::pick) searches.
    pub(super) col_cdf: Vec<f64>,
    pub(super) row_cdf: Vec<f64>,
    /// The (x_c in the tile, σ_p, l) that `cols` and `rows` hold the
    /// weights of, as bits: a path vertex asks for one x_c three times (its
    /// sample, the sample's density, an emitter sample's density).
    filled: Option<[u64; 4]>,
    /// Q's columns in runs within blocks of the tile, for [`KernelLobe::sum`].
    pub(super) col_runs: Vec<ColumnRun>,
    /// The blocks [`KernelLobe::sum`] evaluates.
    pub(super) todo: Vec<Visit>,
}

/// A block of Q that survives pruning.
pub(super) struct Visit {
    /// Index into [`KernelLobe::blocks`].
    pub(super) block: usize,
    /// Index into [`Scratch::col_runs`].
    pub(super) run: usize,
    /// The first of its rows in [`Scratch::rows`], and how many.
    pub(super) rows: [usize; 2],
    /// The block's line of the first of those rows.
    pub(super) line: usize,
}

/// Consecutive columns of Q in one block column of the tile.
pub(super) struct ColumnRun {
    /// The block column.
    pub(super) block: usize,
    /// Px of the block's columns: those of the run, 0 for the others.
    pub(super) px: [f64; BLOCK],
    /// The same in f32, for linear kernels' terms.
    pub(super) px32: [f32; BLOCK],
}

thread_local! {
    pub(super) static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

impl Scratch {
    /// Px and Py of the query (see [`axis_weights`]).
    /// Px and Py depend on nothing else (`first` follows from them), so
    /// they are kept for the next query of the same x_c.
    pub(super) fn fill(&mut self, lobe: &KernelLobe, q: &Frame) {
        let l = lobe.hf.texel();
        let key = [q.local[0], q.local[1], q.sigma_p, l].map(f64::to_bits);
        if self.filled == Some(key) {
            return;
        }
        axis_weights(&mut self.cols, q.local[0], q.first[0], q.sigma_p, l);
        axis_weights(&mut self.rows, q.local[1], q.first[1], q.sigma_p, l);
        running_sums(&mut self.col_cdf, &self.cols);
        running_sums(&mut self.row_cdf, &self.rows);
        self.filled = Some(key);
    }

    /// The column runs of Q, after [`Scratch::fill`].
    pub(super) fn fill_runs(&mut self, lobe: &KernelLobe, q: &Frame) {
        self.col_runs.clear();
        for (j, col, len) in runs(q.first[0], self.cols.len(), lobe.hf.width(), BLOCK) {
            let (block, lane) = (col / BLOCK, col % BLOCK);
            let mut px = [0.0; BLOCK];
            px[lane..lane + len].copy_from_slice(&self.cols[j..j + len]);
            let px32 = px.map(|p| p as f32);
            self.col_runs.push(ColumnRun { block, px, px32 });
        }
    }
}
