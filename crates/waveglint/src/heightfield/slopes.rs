//! The slope H' of a texel: the periodic central difference
//! `H'x = (H[r][c+1] − H[r][c−1]) / 2l`, `H'y = (H[r+1][c] − H[r−1][c]) / 2l`,
//! indices modulo the grid (docs/physics.md, "Slopes"). Every evaluator and
//! hierarchy takes its slopes from here.
//!
//! Two roundings, each written once: in f32 ([`central_f32`]), which the
//! wave evaluator's leaves, its phase tables and its slope boxes share, so
//! that a box holds exactly the slopes its leaves evaluate (the pruning is
//! conservative only then), and the geometric evaluator's element test; and
//! in f64 of the f32 heights ([`central_f64`], [`Heightfield::slope`]), for
//! the references and the geometric elements.

use super::Heightfield;

/// `(right − left) · inv_2l` in f32: one axis of the slope from the two
/// neighbours' heights and `inv_2l` = 1/2l rounded to f32 ([`inv_2l_f32`]).
#[inline(always)]
#[must_use]
pub(crate) fn central_f32(left: f32, right: f32, inv_2l: f32) -> f32 {
    (right - left) * inv_2l
}

/// `(right − left) · inv_2l` in f64 (of f32 heights), `inv_2l` = 1/2l.
#[inline(always)]
#[must_use]
pub(crate) fn central_f64(left: f64, right: f64, inv_2l: f64) -> f64 {
    (right - left) * inv_2l
}

/// 1/2l for texel side `l` µm, as [`central_f32`] takes it.
#[inline(always)]
#[must_use]
pub(crate) fn inv_2l_f32(l: f64) -> f32 {
    (0.5 / l) as f32
}

/// The index before `i` on a periodic axis of `n`.
#[inline(always)]
#[must_use]
pub(crate) fn wrap_prev(i: usize, n: usize) -> usize {
    if i == 0 {
        n - 1
    } else {
        i - 1
    }
}

/// The index after `i` on a periodic axis of `n`.
#[inline(always)]
#[must_use]
pub(crate) fn wrap_next(i: usize, n: usize) -> usize {
    if i + 1 == n {
        0
    } else {
        i + 1
    }
}

/// Row r of a heightfield with the rows below (r − 1) and above (r + 1) it,
/// periodic: all the f32 stencil reads for the texels of row r.
#[derive(Clone, Copy)]
pub(crate) struct RowStencil<'a> {
    pub below: &'a [f32],
    pub row: &'a [f32],
    pub above: &'a [f32],
    pub inv_2l: f32,
}

impl<'a> RowStencil<'a> {
    /// Row `r` of `hf` (`r` < height) and its neighbours.
    #[inline(always)]
    pub(crate) fn new(hf: &'a Heightfield, r: usize) -> Self {
        let (w, h) = (hf.width(), hf.height());
        let data = hf.data();
        Self {
            below: &data[wrap_prev(r, h) * w..][..w],
            row: &data[r * w..][..w],
            above: &data[wrap_next(r, h) * w..][..w],
            inv_2l: inv_2l_f32(hf.texel()),
        }
    }

    /// The f32 slope (H'x, H'y) of column `c` (< width).
    #[inline(always)]
    pub(crate) fn slope(&self, c: usize) -> [f32; 2] {
        let w = self.row.len();
        let (left, right) = (self.row[wrap_prev(c, w)], self.row[wrap_next(c, w)]);
        [
            central_f32(left, right, self.inv_2l),
            central_f32(self.below[c], self.above[c], self.inv_2l),
        ]
    }

    /// [`Heightfield::slope`] of column `c` (< width), bit for bit, read
    /// from the rows' slices without a modulo per height.
    #[inline(always)]
    pub(crate) fn slope_f64(&self, c: usize, texel: f64) -> [f64; 2] {
        let w = self.row.len();
        let at = |v: &[f32], c: usize| f64::from(v[c]);
        let inv_2l = 0.5 / texel;
        [
            central_f64(
                at(self.row, wrap_prev(c, w)),
                at(self.row, wrap_next(c, w)),
                inv_2l,
            ),
            central_f64(at(self.below, c), at(self.above, c), inv_2l),
        ]
    }

    /// Heights and f32 slopes of the `N` columns from `c0`, none of which
    /// wraps (`c0 ≥ 1`, `c0 + N < width`): [`StencilRows::interior`] of this
    /// row alone.
    #[inline(always)]
    pub(crate) fn interior<const N: usize>(&self, c0: usize) -> [[f32; N]; 3] {
        StencilRows([*self]).interior(c0)
    }
}

/// Which of a stencil's three rows a read takes.
#[derive(Clone, Copy)]
pub(crate) enum StencilRow {
    Below,
    Centre,
    Above,
}

/// The stencils of `P` rows read as one of `N` lanes, `N / P` columns from
/// each row in turn: one row, or the two rows that the wave leaves take at
/// once (`wave/pruned/leaf.rs`), whose lanes then come straight from the
/// heightfield rather than from two rows' results joined.
pub(crate) struct StencilRows<'a, const P: usize>(pub [RowStencil<'a>; P]);

impl<const P: usize> StencilRows<'_, P> {
    /// `N` lanes of row `which` from column `start` of each stencil in turn.
    #[inline(always)]
    pub(crate) fn lanes<const N: usize>(&self, which: StencilRow, start: usize) -> [f32; N] {
        let n = N / P;
        let mut out = [0.0; N];
        for (p, s) in self.0.iter().enumerate() {
            let row = match which {
                StencilRow::Below => s.below,
                StencilRow::Centre => s.row,
                StencilRow::Above => s.above,
            };
            out[p * n..(p + 1) * n].copy_from_slice(&row[start..start + n]);
        }
        out
    }

    /// Heights and f32 slopes of the `N / P` columns from `c0` of each row,
    /// none of which wraps (`c0 ≥ 1`, `c0 + N / P < width`): the same values
    /// as [`RowStencil::slope`] column by column, read without the
    /// per-column wrap.
    #[inline(always)]
    pub(crate) fn interior<const N: usize>(&self, c0: usize) -> [[f32; N]; 3] {
        use StencilRow::{Above, Below, Centre};
        let inv_2l = self.0[0].inv_2l;
        let (left, right) = (
            self.lanes::<N>(Centre, c0 - 1),
            self.lanes::<N>(Centre, c0 + 1),
        );
        let (below, above) = (self.lanes::<N>(Below, c0), self.lanes::<N>(Above, c0));
        let mut out = [self.lanes(Centre, c0), [0.0; N], [0.0; N]];
        for i in 0..N {
            out[1][i] = central_f32(left[i], right[i], inv_2l);
            out[2][i] = central_f32(below[i], above[i], inv_2l);
        }
        out
    }
}

impl Heightfield {
    /// Slope (H'x, H'y) of texel (r, c), both taken modulo the grid, by
    /// periodic central differences in f64.
    #[inline]
    #[must_use]
    pub fn slope(&self, r: isize, c: isize) -> [f64; 2] {
        let inv_2l = 0.5 / self.texel();
        let at = |r, c| self.at(r, c) as f64;
        [
            central_f64(at(r, c - 1), at(r, c + 1), inv_2l),
            central_f64(at(r - 1, c), at(r + 1, c), inv_2l),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The f32 stencil's interior read equals its column-by-column read, and
    /// both are the f64 slope rounded to f32 up to f32 rounding, on an odd
    /// grid, edges included; its f64 read is the f64 slope exactly.
    #[test]
    fn stencil_reads_agree() {
        let hf =
            Heightfield::from_fn(13, 7, 0.7, |x, y| (0.3 * x).sin() * (0.2 * y).cos()).unwrap();
        for r in 0..7 {
            let s = RowStencil::new(&hf, r);
            for c in 0..13 {
                let f32s = s.slope(c);
                let f64s = hf.slope(r as isize, c as isize);
                assert_eq!(s.slope_f64(c, hf.texel()), f64s, "({r},{c})");
                for a in 0..2 {
                    assert!(
                        (f32s[a] as f64 - f64s[a]).abs() <= 1e-6,
                        "({r},{c}) axis {a}"
                    );
                }
            }
            let next = RowStencil::new(&hf, (r + 1) % 7);
            for c0 in 1..13 - 4 {
                let [h, sx, sy] = s.interior::<4>(c0);
                for i in 0..4 {
                    assert_eq!(h[i], hf.at(r as isize, (c0 + i) as isize));
                    assert_eq!([sx[i], sy[i]], s.slope(c0 + i));
                }
                // Two rows in eight lanes: this row's four, then the next's.
                let [h, sx, sy] = StencilRows([s, next]).interior::<8>(c0);
                for i in 0..8 {
                    let (row, col) = (r as isize + (i / 4) as isize, c0 + i % 4);
                    let stencil = if i < 4 { &s } else { &next };
                    assert_eq!(h[i], hf.at(row, col as isize));
                    assert_eq!([sx[i], sy[i]], stencil.slope(col));
                }
            }
        }
    }
}
