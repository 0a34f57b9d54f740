//! The brute-force evaluator: every kernel in the 3σ_c disc, no directional pruning.

use num_complex::Complex64;

use super::gabor::term;
use super::query::TermConstants;
use crate::heightfield::Heightfield;

/// `f_r ≈ ξ1 |Σ_k T_k|²` over every kernel of [`for_each_in_disc`].
/// Returns f_r and the number of kernels evaluated.
#[must_use]
pub(crate) fn eval(hf: &Heightfield, center: [f64; 2], t: &TermConstants) -> (f64, u64) {
    let mut sum = Complex64::new(0.0, 0.0);
    let mut count = 0;
    for_each_in_disc(hf, center, t.radius, |d, row, col| {
        sum += term(t, d, hf.at(row, col) as f64, hf.slope(row, col));
        count += 1;
    });
    (t.xi1 * t.norm2 * sum.norm_sqr(), count)
}

/// Calls `f(m_k − x_c, row, col)` for every texel whose centre lies within
/// `r` of x_c. Texel indices run unwrapped over the disc and are read modulo
/// the grid, so periodic copies are distinct kernels at their own positions.
pub(crate) fn for_each_in_disc(
    hf: &Heightfield,
    center: [f64; 2],
    r: f64,
    mut f: impl FnMut([f64; 2], isize, isize),
) {
    let l = hf.texel();
    let (c_lo, c_hi) = index_range(center[0], r, l);
    let (r_lo, r_hi) = index_range(center[1], r, l);
    for row in r_lo..=r_hi {
        let dy = (row as f64 + 0.5) * l - center[1];
        for col in c_lo..=c_hi {
            let dx = (col as f64 + 0.5) * l - center[0];
            if dx * dx + dy * dy <= r * r {
                f([dx, dy], row, col);
            }
        }
    }
}

/// The texel indices whose centres `(i + 0.5) l` may lie within `r` of `x`.
fn index_range(x: f64, r: f64, l: f64) -> (isize, isize) {
    (
        ((x - r) / l - 0.5).ceil() as isize,
        ((x + r) / l - 0.5).floor() as isize,
    )
}
