//! The position weights `P_k = Px(c) Py(r)`: the Gaussian about x_c
//! integrated over each texel's part of Q (an erf polynomial in vectors),
//! their running sums and the picks that invert them, and the runs in
//! which an axis of Q crosses the tile's blocks.

use std::f64::consts::SQRT_2;

use crate::simd::{self, Kernel, Level, Simd};
use crate::wave::query::CUT_SIGMAS;

/// Px(c) for c = `first`, `first` + 1, … into `out`: the normal density of
/// standard deviation σ_p about x integrated over `[c l, (c + 1) l] ∩
/// [x − 3σ_p, x + 3σ_p]`, a difference of [`erf_within_cut`] at the two
/// ends, normalised to sum to 1.
pub(super) fn axis_weights(out: &mut Vec<f64>, x: f64, first: isize, sigma_p: f64, l: f64) {
    let half = CUT_SIGMAS * sigma_p;
    let (lo, hi) = (x - half, x + half);
    let scale = 1.0 / (SQRT_2 * sigma_p);
    // Texels c = first … first + n − 1 start below hi; n + 1 boundaries.
    let mut n = 0;
    while ((first + n as isize) as f64) * l < hi {
        n += 1;
    }
    out.clear();
    out.extend((0..=n).map(|j| (((first + j as isize) as f64 * l).clamp(lo, hi) - x) * scale));
    simd::dispatch(Simd::Avx512, ErfInPlace(out));
    for j in 0..n {
        out[j] = out[j + 1] - out[j];
    }
    out.truncate(n);
    let norm = 1.0 / out.iter().sum::<f64>();
    for w in out.iter_mut() {
        *w *= norm;
    }
}

/// [`erf_within_cut`] of each value in place, through the SIMD dispatch:
/// the polynomial in vectors, with FMA where the level has it.
pub(super) struct ErfInPlace<'a>(&'a mut [f64]);

impl Kernel for ErfInPlace<'_> {
    type Output = ();
    #[inline(always)]
    fn run(self, _: Level) {
        for t in self.0 {
            *t = erf_within_cut(*t);
        }
    }
}

/// erf(x) for |x| ≤ 3/√2, the cut at 3σ (within 1e-15 there, tested against
/// libm): x·P(x²) with P of degree 18 interpolating erf(√y)/√y at the
/// Chebyshev nodes of y ∈ [0, 9/2]. A polynomial, so the boundaries of a
/// query's texels are evaluated in vectors.
#[inline(always)]
pub(super) fn erf_within_cut(x: f64) -> f64 {
    let y = x * x;
    let mut p = ERF_COEFFICIENTS[18];
    for c in ERF_COEFFICIENTS[..18].iter().rev() {
        p = p * y + c;
    }
    x * p
}

/// The coefficients of [`erf_within_cut`]'s P, ascending.
#[allow(clippy::excessive_precision)]
pub(super) const ERF_COEFFICIENTS: [f64; 19] = [
    std::f64::consts::FRAC_2_SQRT_PI,
    -0.3761263890318374,
    0.1128379167095486,
    -0.026866170645103018,
    0.005223977625283747,
    -0.0008548327018019763,
    0.00012055332857944764,
    -1.4925648373064199e-05,
    1.6462091136526183e-06,
    -1.636564111853983e-07,
    1.4805832854738872e-08,
    -1.2283551581225095e-09,
    9.394790524765668e-11,
    -6.624676407738055e-12,
    4.25545939693629e-13,
    -2.401855206703438e-14,
    1.1040958323888752e-15,
    -3.586154238619412e-17,
    5.99965634540391e-19,
];

/// The index j at which the running sum of the weights first exceeds u ∈
/// [0, 1), from their running sums `cdf` (the last index if rounding leaves
/// the total below u): a binary search.
pub(super) fn pick(cdf: &[f64], u: f64) -> usize {
    cdf.partition_point(|&c| c <= u).min(cdf.len() - 1)
}

/// The running sums of `w` into `out`, added in order.
pub(super) fn running_sums(out: &mut Vec<f64>, w: &[f64]) {
    out.clear();
    let mut acc = 0.0;
    out.extend(w.iter().map(|p| {
        acc += p;
        acc
    }));
}

/// Runs of consecutive texels of one axis of Q that stay in one block of the
/// tile: (index into the weights, texel of the tile where the run starts,
/// length), for the `n` texels from unwrapped index `first` on an axis of
/// `period` texels.
pub(super) fn runs(
    first: isize,
    n: usize,
    period: usize,
    block: usize,
) -> impl Iterator<Item = (usize, usize, usize)> {
    let mut j = 0;
    std::iter::from_fn(move || {
        (j < n).then(|| {
            let t = (first + j as isize).rem_euclid(period as isize) as usize;
            let len = (block - t % block).min(period - t).min(n - j);
            let run = (j, t, len);
            j += len;
            run
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wave::hierarchy::BLOCK;

    #[test]
    fn runs_cover_the_axis_within_blocks() {
        for (first, n, period) in [(-5, 44, 1024), (1020, 44, 1024), (-30, 44, 13), (3, 2, 8)] {
            let mut next = 0;
            for (j, t, len) in runs(first, n, period, BLOCK) {
                assert_eq!(j, next);
                assert!(len > 0);
                assert_eq!(t, (first + j as isize).rem_euclid(period as isize) as usize);
                assert_eq!(t / BLOCK, (t + len - 1) / BLOCK, "run crosses a block");
                assert!(t + len <= period, "run crosses the tile's edge");
                next += len;
            }
            assert_eq!(next, n);
        }
    }

    /// The weights are the normal CDF's differences over the texels: for a
    /// texel wholly inside Q, `(Φ(b) − Φ(a)) / (Φ(3) − Φ(−3))` from erfc.
    #[test]
    fn axis_weights_are_normal_cdf_differences() {
        let (x, sp, l) = (3.3f64, 7.0, 1.0);
        let first = ((x - 3.0 * sp) / l).floor() as isize;
        let mut w = Vec::new();
        axis_weights(&mut w, x, first, sp, l);
        assert_eq!(w.len(), 43);
        let phi = |t: f64| 0.5 * libm::erfc(-t / SQRT_2);
        let total = phi(3.0) - phi(-3.0);
        for (j, p) in w.iter().enumerate().skip(1).take(41) {
            let a = ((first + j as isize) as f64 * l - x) / sp;
            let want = (phi(a + l / sp) - phi(a)) / total;
            assert!((p - want).abs() < 1e-14, "texel {j}: {p} vs {want}");
        }
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!(w.iter().all(|&p| p > 0.0));
    }

    #[test]
    fn erf_within_cut_matches_libm() {
        let top = 3.0 / SQRT_2 * (1.0 + 1e-9);
        let mut worst = 0.0f64;
        for k in -200_000..=200_000 {
            let x = top * k as f64 / 200_000.0;
            worst = worst.max((erf_within_cut(x) - libm::erf(x)).abs());
        }
        assert!(worst < 1.5e-15, "worst absolute error {worst:e}");
    }

    #[test]
    fn pick_inverts_the_cdf() {
        let mut w = Vec::new();
        running_sums(&mut w, &[0.25, 0.5, 0.25]);
        assert_eq!(pick(&w, 0.0), 0);
        assert_eq!(pick(&w, 0.2499), 0);
        assert_eq!(pick(&w, 0.25), 1);
        assert_eq!(pick(&w, 0.7499), 1);
        assert_eq!(pick(&w, 0.9999), 2);
        // A total rounded below u: the last index.
        running_sums(&mut w, &[0.5, 0.4999]);
        assert_eq!(pick(&w, 0.99995), 1);
    }
}
