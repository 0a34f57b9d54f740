//! The order in which a batch of point queries is evaluated: along a Hilbert
//! curve over x_c, so that consecutive queries read the same leaves.

use rayon::prelude::*;

use super::hierarchy::BLOCK;
use super::query::Query;

/// The indices of `queries` sorted by the Hilbert index of the leaf block
/// (`BLOCK` texels of side `texel`, periodic over `extent`) holding x_c;
/// queries in one block keep their order. Neighbours on the curve are
/// neighbours on the surface, so a thread taking a run of this order finds
/// most of each query's leaves in cache: a random query reads its disc's
/// tables from L3 (BENCHMARKS.md), a batch in this order from L1 and L2.
pub(crate) fn locality_order(queries: &[Query], extent: [f64; 2], texel: f64) -> Vec<usize> {
    if u32::try_from(queries.len()).is_err() {
        // Indices would not fit beside the key; such a batch keeps its order.
        return (0..queries.len()).collect();
    }
    let cell = BLOCK as f64 * texel;
    let cells = extent.map(|e| (e / cell).ceil().max(1.0) as u64);
    let side = cells[0].max(cells[1]).next_power_of_two().min(1 << 16);
    let cell_of = |x: f64, e: f64, n: u64| {
        // rem_euclid of a finite x is in [0, e]; `min` folds e itself.
        let x = x.rem_euclid(e);
        ((x / cell) as u64).min(n - 1).min(side - 1)
    };
    // Key (≤ 32 bits: side ≤ 2^16) above index: one u64 sorts fastest.
    let mut keyed: Vec<u64> = queries
        .par_iter()
        .enumerate()
        .map(|(i, q)| {
            let c = [0, 1].map(|a| cell_of(q.center[a], extent[a], cells[a]));
            hilbert_index(side, c) << 32 | i as u64
        })
        .collect();
    keyed.par_sort_unstable();
    keyed.into_iter().map(|k| (k as u32) as usize).collect()
}

/// The distance along the Hilbert curve filling a `side`×`side` grid (a power
/// of two) of the cell `[x, y]` (Hamilton's rotate-and-reflect recursion).
fn hilbert_index(side: u64, [mut x, mut y]: [u64; 2]) -> u64 {
    let mut d = 0;
    let mut s = side / 2;
    while s > 0 {
        let rx = u64::from(x & s != 0);
        let ry = u64::from(y & s != 0);
        d += s * s * ((3 * rx) ^ ry);
        // Rotate the quadrant so that the sub-curve starts where it enters.
        if ry == 0 {
            if rx == 1 {
                x = side - 1 - x;
                y = side - 1 - y;
            }
            std::mem::swap(&mut x, &mut y);
        }
        s /= 2;
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Consecutive cells of the curve are edge neighbours, and every cell
    /// appears once: the order is a Hilbert curve, not merely a sort.
    #[test]
    fn hilbert_steps_are_unit_moves_through_every_cell() {
        for side in [1u64, 2, 4, 16, 64] {
            let mut at = vec![None; (side * side) as usize];
            for x in 0..side {
                for y in 0..side {
                    let d = hilbert_index(side, [x, y]) as usize;
                    assert!(at[d].is_none(), "side {side}: index {d} twice");
                    at[d] = Some([x, y]);
                }
            }
            for w in at.windows(2) {
                let ([a, b], [c, e]) = (w[0].unwrap(), w[1].unwrap());
                assert_eq!(a.abs_diff(c) + b.abs_diff(e), 1, "side {side}");
            }
        }
    }
}
