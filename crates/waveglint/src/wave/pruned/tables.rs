//! Per-texel phase tables for a wavelength known beforehand (a renderer's),
//! for the models whose ξ3 is one constant for every pair of directions
//! (OHS and R-OHS: ξ3 = 2; docs/physics.md, "Phase tables"). Oracle: the
//! untabled leaves (`leaf.rs`), `tests/fast_path.rs`.

use std::f64::consts::TAU;

use rayon::prelude::*;

use crate::heightfield::slopes::RowStencil;
use crate::heightfield::Heightfield;
use crate::quadtree::Quadtree;
use crate::wave::hierarchy::BLOCK;
use crate::wave::query::TermConstants;

/// Texels of a leaf block.
pub(super) const BLOCK2: usize = BLOCK * BLOCK;

/// The phase of a term, `−2π(ξ3 H_k + ψ̄·d_k)/λ` with `d_k = m_k − x_c`,
/// factors exactly into
///
/// `e^{−i2πξ3 H_k/λ}` (per texel: this table) ×
/// `e^{−i2πψ̄x dx/λ}` (per column of the disc) × `e^{−i2πψ̄y dy/λ}` (per row),
///
/// so that a kernel costs one exponential and complex multiplies instead of
/// an exponential and a sine/cosine pair. The amplitude stays as the
/// untabled path computes it, `exp(−|d|²/2σ_c² − 2π²σ_k²|ψ̄ + ξ3H'_k|²/λ²)`,
/// in one exponent: splitting `|ψ̄ + ξ3H'|²` into query and texel parts
/// would overflow f32 for steep slopes far from the mirror direction.
pub(crate) struct PhaseTables {
    xi3: f64,
    wavelength: f64,
    /// Leaf blocks per row of blocks.
    blocks_per_row: usize,
    /// f32s a block takes: `BLOCK²` slopes H'x, `BLOCK²` H'y, then `BLOCK²`
    /// real and `BLOCK²` imaginary parts of `e^{−i2πξ3H_k/λ}`, each
    /// row-major within the block, zero past the heightfield's edge. One
    /// leaf's data is thus contiguous: row-major tables cost a cache miss
    /// per row and array on a renderer's scattered queries, and were slower
    /// than no tables at all.
    pub(super) stride: usize,
    data: Vec<f32>,
}

/// The parts of a block, `BLOCK2` f32s each: slopes H'x and H'y, then the
/// phasor's real and imaginary parts.
pub(super) const PARTS: usize = 4;
pub(super) const SLOPE_X: usize = 0;
pub(super) const SLOPE_Y: usize = 1;
pub(super) const PHASOR_RE: usize = 2;
pub(super) const PHASOR_IM: usize = 3;

impl PhaseTables {
    /// Bytes the tables of `hf` take.
    #[must_use]
    pub fn bytes_for(hf: &Heightfield) -> usize {
        let (bc, br) = Quadtree::leaf_grid(hf);
        bc * br * BLOCK2 * 4 * PARTS
    }

    /// The tables of `hf` for the model constant `xi3` at `wavelength`
    /// (positive, finite). Slopes are the f32 central differences the
    /// untabled leaf loop and the hierarchy use (`heightfield/slopes.rs`),
    /// so that both paths prune and weight identically; phasors are
    /// computed in f64.
    pub fn build(hf: &Heightfield, xi3: f64, wavelength: f64) -> Self {
        let (w, h) = (hf.width(), hf.height());
        let (bw, bh) = Quadtree::leaf_grid(hf);
        let stride = BLOCK2 * PARTS;
        let k = -TAU * xi3 / wavelength;
        let mut table = crate::memory::zeroed_in_huge_pages(bw * bh * stride);
        table
            .par_chunks_mut(bw * stride)
            .enumerate()
            .for_each(|(br, out)| {
                for row in br * BLOCK..((br + 1) * BLOCK).min(h) {
                    let s = RowStencil::new(hf, row);
                    for c in 0..w {
                        let block = &mut out[c / BLOCK * stride..][..stride];
                        let i = (row % BLOCK) * BLOCK + c % BLOCK;
                        let at = |part: usize| part * BLOCK2 + i;
                        [block[at(SLOPE_X)], block[at(SLOPE_Y)]] = s.slope(c);
                        let (sn, cs) = (k * s.row[c] as f64).sin_cos();
                        block[at(PHASOR_RE)] = cs as f32;
                        block[at(PHASOR_IM)] = sn as f32;
                    }
                }
            });
        Self {
            xi3,
            wavelength,
            blocks_per_row: bw,
            stride,
            data: table,
        }
    }

    /// The data of the row of leaf blocks that holds texel row `r0`.
    #[inline(always)]
    pub(super) fn block_row(&self, r0: usize) -> &[f32] {
        let n = self.blocks_per_row * self.stride;
        &self.data[(r0 / BLOCK) * n..][..n]
    }

    /// The data of the leaf block whose first texel is (`r0`, `c0`).
    #[inline(always)]
    pub(super) fn block(&self, c0: usize, r0: usize) -> &[f32] {
        &self.block_row(r0)[c0 / BLOCK * self.stride..][..self.stride]
    }

    /// Bytes held.
    #[must_use]
    pub fn memory_bytes(&self) -> usize {
        self.data.len() * 4
    }

    /// Whether these tables serve the query `t`: one wavelength, this one
    /// (compared exactly), and this ξ3.
    #[must_use]
    pub(super) fn serve(&self, t: &[TermConstants]) -> bool {
        matches!(t, [t0] if t0.wavelength == self.wavelength && t0.xi3 == self.xi3)
    }
}
