//! Curvature kernels' part of the lobe: each kernel's covariance Σ_k and
//! the Hessians by blocks of the tile, with a bound on each block's
//! spectral radii for the box test (docs/kernel-lobe.md).

use rayon::prelude::*;

use crate::heightfield::curvature::spectral_radius;
use crate::heightfield::Heightfield;
use crate::wave::hierarchy::BLOCK;

/// `Σ_k = s_d² I + c H''²` as `[Σxx, Σyy, Σxy]`, for `c = ½σ_k²ξ3²` and
/// `h` = `[H''xx, H''yy, H''xy]`.
#[inline(always)]
pub(super) fn covariance(s2: f64, c: f64, h: [f32; 3]) -> [f64; 3] {
    let [xx, yy, xy] = h.map(f64::from);
    [
        s2 + c * (xx * xx + xy * xy),
        s2 + c * (yy * yy + xy * xy),
        c * xy * (xx + yy),
    ]
}

/// The Hessians of curvature kernels, by the blocks of [`KernelLobe::blocks`](super::KernelLobe::blocks).
pub(super) struct Curvature {
    pub(super) blocks: Vec<HessianBlock>,
    /// Per block, a bound on the square of its Hessians' spectral radii.
    pub(super) rho2: Vec<f64>,
}

impl Curvature {
    pub(super) fn new(hf: &Heightfield, blocks_across: usize) -> Self {
        let (w, h) = (hf.width(), hf.height());
        let mut blocks = vec![HessianBlock::default(); blocks_across * h.div_ceil(BLOCK)];
        let rho2 = blocks
            .par_iter_mut()
            .enumerate()
            .map(|(b, block)| {
                let (r0, c0) = ((b / blocks_across) * BLOCK, (b % blocks_across) * BLOCK);
                let mut rho: f64 = 0.0;
                for r in r0..(r0 + BLOCK).min(h) {
                    for c in c0..(c0 + BLOCK).min(w) {
                        let m = hf.hessian(r as isize, c as isize).map(|v| v as f32);
                        let (i, j) = (r - r0, c - c0);
                        (block.xx[i][j], block.yy[i][j], block.xy[i][j]) = (m[0], m[1], m[2]);
                        rho = rho.max(f64::from(spectral_radius(m)));
                    }
                }
                // Above the f32 rounding of the radius and of the terms' Σ.
                rho * rho * (1.0 + 1e-5)
            })
            .collect();
        Self { blocks, rho2 }
    }
}

/// The Hessians of an 8×8 block of the tile (0 past the tile's edges).
#[derive(Clone, Copy, Default)]
#[repr(C, align(64))]
pub(super) struct HessianBlock {
    pub(super) xx: [[f32; BLOCK]; BLOCK],
    pub(super) yy: [[f32; BLOCK]; BLOCK],
    pub(super) xy: [[f32; BLOCK]; BLOCK],
}

impl HessianBlock {
    pub(super) fn at(&self, i: usize, j: usize) -> [f32; 3] {
        [self.xx[i][j], self.yy[i][j], self.xy[i][j]]
    }
}
