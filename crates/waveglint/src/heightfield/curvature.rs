//! The Hessian H'' of a texel, by periodic second differences
//! (docs/physics.md, "Curvature kernels"):
//! `H''xx = (H[r][c+1] − 2H[r][c] + H[r][c−1]) / l²`,
//! `H''yy = (H[r+1][c] − 2H[r][c] + H[r−1][c]) / l²`,
//! `H''xy = (H[r+1][c+1] − H[r+1][c−1] − H[r−1][c+1] + H[r−1][c−1]) / 4l²`,
//! indices modulo the grid: the curvature Gabor kernels' second-order term.
//!
//! As with the slopes (`slopes.rs`), two roundings: f32 from the row
//! stencil, which the wave evaluator's leaves and the hierarchy's curvature
//! bounds share (so that a bound holds exactly the Hessians its leaves
//! evaluate), and f64 of the f32 heights ([`Heightfield::hessian`]) for the
//! brute-force oracle.

use super::slopes::{wrap_next, wrap_prev, RowStencil, StencilRow, StencilRows};
use super::Heightfield;

/// A symmetric 2×2 Hessian `[H''xx, H''yy, H''xy]`, in 1/µm.
pub(crate) type Hessian<T> = [T; 3];

impl RowStencil<'_> {
    /// The f32 Hessian of column `c` (< width).
    #[inline(always)]
    pub(crate) fn hessian(&self, c: usize) -> Hessian<f32> {
        let w = self.row.len();
        let (cl, cr) = (wrap_prev(c, w), wrap_next(c, w));
        let inv_l2 = 4.0 * self.inv_2l * self.inv_2l;
        let centre = 2.0 * self.row[c];
        [
            (self.row[cr] - centre + self.row[cl]) * inv_l2,
            (self.above[c] - centre + self.below[c]) * inv_l2,
            ((self.above[cr] - self.above[cl]) - (self.below[cr] - self.below[cl]))
                * (0.25 * inv_l2),
        ]
    }

    /// The f32 Hessians of the `N` columns from `c0`, none of which wraps
    /// (`c0 ≥ 1`, `c0 + N < width`): [`StencilRows::interior_hessian`] of
    /// this row alone.
    #[inline(always)]
    pub(crate) fn interior_hessian<const N: usize>(&self, c0: usize) -> [[f32; N]; 3] {
        StencilRows([*self]).interior_hessian(c0)
    }
}

impl<const P: usize> StencilRows<'_, P> {
    /// The f32 Hessians of the `N / P` columns from `c0` of each row, none
    /// of which wraps (`c0 ≥ 1`, `c0 + N / P < width`): [`RowStencil::hessian`]
    /// column by column, read without the per-column wrap.
    #[inline(always)]
    pub(crate) fn interior_hessian<const N: usize>(&self, c0: usize) -> [[f32; N]; 3] {
        use StencilRow::{Above, Below, Centre};
        let inv_2l = self.0[0].inv_2l;
        let inv_l2 = 4.0 * inv_2l * inv_2l;
        let at = |which, start| self.lanes::<N>(which, start);
        let (left, mid, right) = (at(Centre, c0 - 1), at(Centre, c0), at(Centre, c0 + 1));
        let (below, above) = (at(Below, c0), at(Above, c0));
        let (bl, br) = (at(Below, c0 - 1), at(Below, c0 + 1));
        let (al, ar) = (at(Above, c0 - 1), at(Above, c0 + 1));
        let mut out = [[0.0; N]; 3];
        for i in 0..N {
            let centre = 2.0 * mid[i];
            out[0][i] = (right[i] - centre + left[i]) * inv_l2;
            out[1][i] = (above[i] - centre + below[i]) * inv_l2;
            out[2][i] = ((ar[i] - al[i]) - (br[i] - bl[i])) * (0.25 * inv_l2);
        }
        out
    }
}

/// The spectral radius `max |μ|` of the Hessian `m` (its eigenvalues μ):
/// `|tr|/2 + √(((m_xx − m_yy)/2)² + m_xy²)`.
#[inline(always)]
#[must_use]
pub(crate) fn spectral_radius(m: Hessian<f32>) -> f32 {
    let half_diff = 0.5 * (m[0] - m[1]);
    0.5 * (m[0] + m[1]).abs() + (half_diff * half_diff + m[2] * m[2]).sqrt()
}

impl Heightfield {
    /// The Hessian `[H''xx, H''yy, H''xy]` of texel (r, c), both taken
    /// modulo the grid, by periodic second differences in f64.
    #[must_use]
    pub fn hessian(&self, r: isize, c: isize) -> [f64; 3] {
        let at = |dr: isize, dc: isize| self.at(r + dr, c + dc) as f64;
        let inv_l2 = 1.0 / (self.texel() * self.texel());
        let centre = 2.0 * at(0, 0);
        [
            (at(0, 1) - centre + at(0, -1)) * inv_l2,
            (at(1, 0) - centre + at(-1, 0)) * inv_l2,
            (at(1, 1) - at(1, -1) - at(-1, 1) + at(-1, -1)) * 0.25 * inv_l2,
        ]
    }

    /// The rms over the texels of the Frobenius norms of the Hessian and of
    /// the third-derivative tensor, `(‖H″‖, ‖H‴‖)` in 1/µm and 1/µm²: what
    /// a Gabor kernel's expansion leaves out (`wave::accuracy`). The third
    /// derivatives are central differences of the second ones (`∂x H″xx`,
    /// `∂y H″xx`, `∂x H″yy`, `∂y H″yy`); the norm counts each mixed one three
    /// times, as the symmetric tensor holds it.
    #[must_use]
    pub fn curvature_rms(&self) -> (f64, f64) {
        use rayon::prelude::*;
        let (w, h) = (self.width() as isize, self.height() as isize);
        let inv_2l = 0.5 / self.texel();
        let (s2, s3) = (0..h)
            .into_par_iter()
            .map(|r| {
                let (mut s2, mut s3) = (0.0, 0.0);
                for c in 0..w {
                    let [xx, yy, xy] = self.hessian(r, c);
                    s2 += xx * xx + yy * yy + 2.0 * xy * xy;
                    let (e, west) = (self.hessian(r, c + 1), self.hessian(r, c - 1));
                    let (n, s) = (self.hessian(r + 1, c), self.hessian(r - 1, c));
                    let xxx = (e[0] - west[0]) * inv_2l;
                    let xxy = (n[0] - s[0]) * inv_2l;
                    let xyy = (e[1] - west[1]) * inv_2l;
                    let yyy = (n[1] - s[1]) * inv_2l;
                    s3 += xxx * xxx + yyy * yyy + 3.0 * (xxy * xxy + xyy * xyy);
                }
                (s2, s3)
            })
            .reduce(|| (0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
        let n = (w * h) as f64;
        ((s2 / n).sqrt(), (s3 / n).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a quadratic surface `a x² + b y² + c x y` second differences are
    /// exact: the f64 Hessian is (2a, 2b, c) away from the wrap, and the f32
    /// stencil's column and interior reads agree with it to f32 rounding.
    #[test]
    fn second_differences_of_a_quadratic_are_exact() {
        let (a, b, c) = (0.013, -0.021, 0.007);
        let hf =
            Heightfield::from_fn(17, 11, 0.7, |x, y| a * x * x + b * y * y + c * x * y).unwrap();
        for r in 1..10 {
            let s = RowStencil::new(&hf, r);
            for col in 1..16 {
                let h = hf.hessian(r as isize, col as isize);
                let expected = [2.0 * a, 2.0 * b, c];
                for k in 0..3 {
                    assert!((h[k] - expected[k]).abs() < 2e-4, "({r},{col}) {h:?}");
                    assert!((s.hessian(col)[k] as f64 - h[k]).abs() < 2e-4);
                }
            }
            let next = RowStencil::new(&hf, r + 1);
            for c0 in 1..16 - 4 {
                let m = s.interior_hessian::<4>(c0);
                for (i, col) in (c0..c0 + 4).enumerate() {
                    assert_eq!(m.map(|v| v[i]), s.hessian(col));
                }
                // Two rows in eight lanes: this row's four, then the next's.
                let m = StencilRows([s, next]).interior_hessian::<8>(c0);
                for i in 0..8 {
                    let stencil = if i < 4 { &s } else { &next };
                    assert_eq!(m.map(|v| v[i]), stencil.hessian(c0 + i % 4));
                }
            }
        }
    }

    /// On a smooth surface (a cubic times a wide Gaussian, so the wrap adds
    /// nothing) the rms norms match the derivatives of the function itself,
    /// taken by differences at a tenth of a texel.
    #[test]
    fn curvature_rms_follows_the_surface_derivatives() {
        let f = |x: f64, y: f64| {
            let (u, v) = (x - 64.0, y - 64.0);
            (-(u * u + v * v) / 200.0).exp() * (1e-4 * u * u * u - 2e-4 * u * u * v)
        };
        let hf = Heightfield::from_fn(128, 128, 1.0, f).unwrap();
        let (h2, h3) = hf.curvature_rms();
        let e = 0.1;
        let second = |x: f64, y: f64| {
            let g = |dx: f64, dy: f64| f(x + dx, y + dy);
            [
                (g(e, 0.0) - 2.0 * g(0.0, 0.0) + g(-e, 0.0)) / (e * e),
                (g(0.0, e) - 2.0 * g(0.0, 0.0) + g(0.0, -e)) / (e * e),
                (g(e, e) - g(e, -e) - g(-e, e) + g(-e, -e)) / (4.0 * e * e),
            ]
        };
        let (mut s2, mut s3) = (0.0, 0.0);
        for r in 0..128 {
            for c in 0..128 {
                let (x, y) = (c as f64 + 0.5, r as f64 + 0.5);
                let m = second(x, y);
                s2 += m[0] * m[0] + m[1] * m[1] + 2.0 * m[2] * m[2];
                let (px, mx) = (second(x + e, y), second(x - e, y));
                let (py, my) = (second(x, y + e), second(x, y - e));
                let d = |a: f64, b: f64| (a - b) / (2.0 * e);
                let (xxx, xxy) = (d(px[0], mx[0]), d(py[0], my[0]));
                let (xyy, yyy) = (d(px[1], mx[1]), d(py[1], my[1]));
                s3 += xxx * xxx + yyy * yyy + 3.0 * (xxy * xxy + xyy * xyy);
            }
        }
        let n = 128.0 * 128.0;
        let (e2, e3) = ((s2 / n).sqrt(), (s3 / n).sqrt());
        // Texel differences of a smooth surface: close, not exact.
        assert!((h2 / e2 - 1.0).abs() < 0.02, "{h2} vs {e2}");
        assert!((h3 / e3 - 1.0).abs() < 0.04, "{h3} vs {e3}");
    }

    /// The spectral radius is the larger eigenvalue magnitude, checked on a
    /// rotated diagonal matrix diag(0.3, −0.5).
    #[test]
    fn spectral_radius_of_a_rotated_diagonal() {
        let (ct, st) = (0.6f32, 0.8f32);
        let (l1, l2) = (0.3f32, -0.5f32);
        let m = [
            l1 * ct * ct + l2 * st * st,
            l1 * st * st + l2 * ct * ct,
            (l1 - l2) * ct * st,
        ];
        assert!((spectral_radius(m) - 0.5).abs() < 1e-6);
    }
}
