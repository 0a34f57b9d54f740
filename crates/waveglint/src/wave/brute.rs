//! The brute-force evaluator: every kernel in the 3σ_c disc, no directional
//! pruning, in plain f64: the oracle of the pruned evaluator.

use num_complex::Complex64;

use super::gabor::term;
use super::query::TermConstants;
use crate::disc::for_each_in_disc;
use crate::heightfield::Heightfield;

/// `f_r ≈ ξ1 |Σ_k T_k|²` over every kernel of the disc
/// ([`for_each_in_disc`]). Returns f_r and the number of kernels evaluated.
#[must_use]
pub(crate) fn eval(hf: &Heightfield, center: [f64; 2], t: &TermConstants) -> (f64, u64) {
    let mut sum = Complex64::new(0.0, 0.0);
    let mut count = 0;
    for_each_in_disc(hf, center, t.radius, |d, row, col| {
        let hessian = match t.tau {
            Some(_) => hf.hessian(row, col),
            None => [0.0; 3],
        };
        sum += term(t, d, hf.at(row, col) as f64, hf.slope(row, col), hessian);
        count += 1;
    });
    (t.xi1 * t.norm2 * sum.norm_sqr(), count)
}
