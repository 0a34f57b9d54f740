//! Reconstruction filters (`<rfilter>` inside `<film>`), in Mitsuba 3's
//! conventions, applied by filter importance sampling.
//!
//! | type       | parameter | default | f(x), separable: f(x, y) = f(x) f(y)           |
//! |------------|-----------|---------|------------------------------------------------|
//! | `box`      | —         | —       | 1 on the pixel (radius 0.5)                    |
//! | `tent`     | radius    | 1       | max(0, 1 − \|x\|/radius)                        |
//! | `gaussian` | stddev    | 0.5     | max(0, g(x) − g(4σ)), g(x) = exp(−x²/2σ²), radius 4σ |
//!
//! A film without `<rfilter>` uses `gaussian`, Mitsuba's default.
//!
//! Mitsuba splats each sample, drawn uniformly over the film, into every
//! pixel within the filter's radius and divides each pixel by the sum of its
//! weights, so a pixel centred at c estimates `∫_D f(x − c) L(x) dx /
//! ∫_D f(x − c) dx` over the film D. Here each pixel estimates the same from
//! its own samples (pbrt-v4's approach), so that pixels stay independent:
//! each coordinate of a sample's sub-pixel offset u ∈ [0, 1) is warped to
//! x − c with density p = f / ∫f (`tent` by its inverse CDF in closed
//! form; `gaussian` by a tabulated inverse CDF, refined by Newton's method
//! on its closed-form CDF, erf), and the sample carries the weight
//! `f(x − c) / (p(x − c) ∫_D f) = ∫f / ∫_D f` — 1 away from the film's
//! edges, 0 where x falls outside the film. So a constant image stays
//! exactly constant, and the weights add no noise. The warp is monotone,
//! so a stratified u stays stratified.

use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// Bins of the tabulated distribution of a `gaussian` filter.
const GAUSSIAN_BINS: usize = 1024;

/// A reconstruction filter, by its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Filter {
    /// 1 over the pixel: each pixel averages the samples within it.
    Box,
    /// `max(0, 1 − |x| / radius)`.
    Tent { radius: f64 },
    /// A Gaussian of standard deviation `stddev` cut at 4 `stddev`, less its
    /// value there.
    Gaussian { stddev: f64 },
}

impl Default for Filter {
    /// Mitsuba's default: `gaussian` with `stddev` 0.5.
    fn default() -> Self {
        Filter::Gaussian { stddev: 0.5 }
    }
}

impl Filter {
    /// The half-width of the filter's support, in pixels.
    #[must_use]
    pub fn radius(&self) -> f64 {
        match *self {
            Filter::Box => 0.5,
            Filter::Tent { radius } => radius,
            Filter::Gaussian { stddev } => 4.0 * stddev,
        }
    }

    /// f(x), x the offset from a pixel's centre in pixels (one axis).
    #[must_use]
    pub fn eval(&self, x: f64) -> f64 {
        match *self {
            Filter::Box => {
                if x.abs() <= 0.5 {
                    1.0
                } else {
                    0.0
                }
            }
            Filter::Tent { radius } => (1.0 - x.abs() / radius).max(0.0),
            Filter::Gaussian { stddev } => {
                let g = |x: f64| (-x * x / (2.0 * stddev * stddev)).exp();
                (g(x) - g(4.0 * stddev)).max(0.0)
            }
        }
    }

    /// `∫_{−radius}^{a} f(x) dx`, in closed form.
    #[must_use]
    pub fn cdf(&self, a: f64) -> f64 {
        let r = self.radius();
        let a = a.clamp(-r, r);
        match *self {
            Filter::Box => a + 0.5,
            Filter::Tent { radius } => {
                // Triangle of area `radius`; the part left of a.
                let t = 1.0 - a.abs() / radius;
                let tail = 0.5 * radius * t * t;
                if a <= 0.0 {
                    tail
                } else {
                    radius - tail
                }
            }
            Filter::Gaussian { stddev } => {
                // ∫ g = σ √(π/2) erf(x / (σ√2)); the bias g(4σ) = e⁻⁸.
                let erf = |x: f64| libm::erf(x * FRAC_1_SQRT_2 / stddev);
                stddev * (PI / 2.0).sqrt() * (erf(a) + erf(r)) - (-8.0f64).exp() * (a + r)
            }
        }
    }

    /// `∫ f` over the whole support.
    #[must_use]
    pub fn integral(&self) -> f64 {
        self.cdf(self.radius())
    }

    /// The filter ready to warp sample offsets.
    #[must_use]
    pub fn sampler(&self) -> FilterSampler {
        let table = match *self {
            Filter::Gaussian { .. } => {
                let r = self.radius();
                let total = self.integral();
                let width = 2.0 * r / GAUSSIAN_BINS as f64;
                // The exact mass of each bin, so the table's density is
                // f's bin average: close to f, and positive wherever f is.
                let cdf: Vec<f64> = (0..=GAUSSIAN_BINS)
                    .map(|i| self.cdf(-r + width * i as f64) / total)
                    .collect();
                Some(Table { cdf, width })
            }
            _ => None,
        };
        FilterSampler {
            filter: *self,
            total: self.integral(),
            table,
        }
    }
}

/// A piecewise-constant density over the filter's support: the normalised
/// CDF at the `GAUSSIAN_BINS + 1` bin edges, and the bins' width.
#[derive(Clone, Debug, PartialEq)]
struct Table {
    cdf: Vec<f64>,
    width: f64,
}

/// A [`Filter`] with what warping needs: its integral and, for `gaussian`,
/// the tabulated distribution.
#[derive(Clone, Debug, PartialEq)]
pub struct FilterSampler {
    filter: Filter,
    total: f64,
    table: Option<Table>,
}

impl FilterSampler {
    /// The x in [lo, hi] (one bin of the table, holding the answer) where
    /// the filter's normalised CDF reaches u, from `x` (the table's linear
    /// guess) by Newton's method on the closed-form CDF, kept in the bin by
    /// bisection: the draw then has density f/∫f exactly, so a sample's
    /// weight is ∫f/∫_D f — 1 inside the film — and adds no noise.
    fn invert(&self, u: f64, mut lo: f64, mut hi: f64, mut x: f64) -> f64 {
        let target = u * self.total;
        for _ in 0..40 {
            let g = self.filter.cdf(x) - target;
            if g.abs() <= 1e-15 * self.total {
                break;
            }
            if g > 0.0 {
                hi = x;
            } else {
                lo = x;
            }
            let f = self.filter.eval(x);
            let newton = x - g / f;
            x = if f > 0.0 && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if hi - lo <= 1e-15 * (1.0 + x.abs()) {
                break;
            }
        }
        x
    }

    /// The film position, along one axis in pixels, of the sample with
    /// sub-pixel offset `u` ∈ [0, 1) of pixel `index` on a film `size` pixels
    /// long, and its weight `f / (p ∫_D f)`: 0 outside the film, and 1 for
    /// `box` and for `tent` away from the film's edges.
    #[must_use]
    pub fn sample(&self, u: f64, index: u32, size: u32) -> (f64, f64) {
        let centre = f64::from(index) + 0.5;
        let (x, f_over_p) = match (&self.filter, &self.table) {
            // The position as before filters existed, to the bit.
            (Filter::Box, _) => return (f64::from(index) + u, 1.0),
            (Filter::Tent { radius }, _) => {
                let x = if u < 0.5 {
                    radius * ((2.0 * u).sqrt() - 1.0)
                } else {
                    radius * (1.0 - (2.0 * (1.0 - u)).sqrt())
                };
                (x, self.total)
            }
            (Filter::Gaussian { .. }, Some(t)) => {
                let n = t.cdf.len() - 1;
                let bin = (t.cdf.partition_point(|&c| c <= u).max(1) - 1).min(n - 1);
                let mass = t.cdf[bin + 1] - t.cdf[bin];
                let within = if mass > 0.0 {
                    ((u - t.cdf[bin]) / mass).clamp(0.0, 1.0)
                } else {
                    0.5
                };
                let lo = -self.filter.radius() + t.width * bin as f64;
                let x = self.invert(u, lo, lo + t.width, lo + t.width * within);
                (x, self.total)
            }
            (Filter::Gaussian { .. }, None) => unreachable!("a gaussian sampler has a table"),
        };
        let position = centre + x;
        let end = f64::from(size);
        if !(0.0..end).contains(&position) {
            return (position, 0.0);
        }
        let r = self.filter.radius();
        let inside = if centre - r < 0.0 || centre + r > end {
            self.filter.cdf(end - centre) - self.filter.cdf(-centre)
        } else {
            self.total
        };
        (position, f_over_p / inside)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫f by the midpoint rule on a fine grid, against the closed forms:
    /// the tent's area is its radius; the truncated Gaussian's is
    /// σ√(2π) erf(2√2) − 8σ e⁻⁸.
    #[test]
    fn integrals_match_quadrature_and_closed_forms() {
        for f in [
            Filter::Box,
            Filter::Tent { radius: 1.0 },
            Filter::Tent { radius: 1.7 },
            Filter::Gaussian { stddev: 0.5 },
            Filter::Gaussian { stddev: 0.3 },
        ] {
            let r = f.radius();
            let n = 200_000;
            let h = 2.0 * r / f64::from(n);
            let quad: f64 = (0..n)
                .map(|i| f.eval(-r + h * (f64::from(i) + 0.5)) * h)
                .sum();
            assert!(
                (quad - f.integral()).abs() < 1e-8,
                "{f:?}: {quad} vs {}",
                f.integral()
            );
            // The CDF at the centre is half the mass, by symmetry.
            assert!((f.cdf(0.0) - 0.5 * f.integral()).abs() < 1e-12, "{f:?}");
        }
        assert!((Filter::Tent { radius: 1.0 }.integral() - 1.0).abs() < 1e-15);
        let s: f64 = 0.5;
        let want = s * (2.0 * PI).sqrt() * 0.999_936_657_516_333_8 - 8.0 * s * (-8.0f64).exp();
        let got = Filter::Gaussian { stddev: 0.5 }.integral();
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
    }

    /// u on a grid of `n` midpoints: deterministic and uniform.
    fn grid(n: u32) -> impl Iterator<Item = f64> {
        (0..n).map(move |i| (f64::from(i) + 0.5) / f64::from(n))
    }

    /// Pearson's statistic of the weighted histogram of warped offsets of
    /// an interior pixel against each bin's exact share `∫_bin f / ∫ f`,
    /// and the number of bins.
    fn weighted_histogram_chi2(f: Filter, weighted: bool) -> (f64, usize) {
        let s = f.sampler();
        let r = f.radius();
        let bins = 40;
        let n = 400_000;
        let mut observed = vec![0.0; bins];
        for u in grid(n) {
            // Pixel 50 of 100: the filter lies inside the film.
            let (pos, w) = s.sample(u, 50, 100);
            let x = pos - 50.5;
            let b = (((x + r) / (2.0 * r)) * bins as f64) as usize;
            observed[b.min(bins - 1)] += if weighted { w } else { 1.0 };
        }
        let mut stat = 0.0;
        for (b, o) in observed.iter().enumerate() {
            let lo = -r + 2.0 * r * b as f64 / bins as f64;
            let hi = lo + 2.0 * r / bins as f64;
            let expected = f64::from(n) * (f.cdf(hi) - f.cdf(lo)) / f.integral();
            stat += (o - expected).powi(2) / expected.max(1e-9);
        }
        (stat, bins)
    }

    /// The warps draw exactly f/∫f (weights 1 inside the film), and the
    /// weighted draws too. A uniform offset (the box's) is far from the
    /// tent's shape, so the test can fail.
    #[test]
    fn warped_offsets_follow_the_filter() {
        let bound = |dof: usize| dof as f64 + 6.0 * (2.0 * dof as f64).sqrt();
        for f in [
            Filter::Tent { radius: 1.0 },
            Filter::Tent { radius: 2.5 },
            Filter::Gaussian { stddev: 0.5 },
            Filter::Gaussian { stddev: 1.3 },
        ] {
            for weighted in [false, true] {
                let (stat, bins) = weighted_histogram_chi2(f, weighted);
                eprintln!("{f:?} weighted {weighted}: χ² = {stat:.3} over {bins} bins");
                assert!(stat < bound(bins - 1), "{f:?}: χ² = {stat}");
            }
            // Interior weights are exactly 1.
            let s = f.sampler();
            assert!(
                grid(1000).all(|u| (s.sample(u, 50, 100).1 - 1.0).abs() < 1e-12),
                "{f:?}"
            );
        }
        // The uniform offsets of a box filter against the tent's shape.
        let tent = Filter::Tent { radius: 0.5 };
        let mut stat = 0.0;
        let bins = 10;
        let n = 100_000;
        let mut observed = vec![0.0; bins];
        for u in grid(n) {
            let (pos, _) = Filter::Box.sampler().sample(u, 50, 100);
            observed[(((pos - 50.0) * bins as f64) as usize).min(bins - 1)] += 1.0;
        }
        for (b, o) in observed.iter().enumerate() {
            let lo = -0.5 + b as f64 / bins as f64;
            let e = f64::from(n) * (tent.cdf(lo + 0.1) - tent.cdf(lo)) / tent.integral();
            stat += (o - e).powi(2) / e;
        }
        assert!(stat > 10.0 * bound(bins - 1), "χ² = {stat}");
    }

    /// Each pixel's weights average to 1 over its offsets — the estimate is
    /// a weighted mean of the filter over the film — including the pixels
    /// at the film's edges, whose filter the film truncates (as Mitsuba's
    /// normalisation by the summed weights does).
    #[test]
    fn weights_average_to_one_at_the_edges_too() {
        for f in [
            Filter::Box,
            Filter::Tent { radius: 1.0 },
            Filter::Tent { radius: 3.0 },
            Filter::Gaussian { stddev: 0.5 },
        ] {
            let s = f.sampler();
            for (index, size) in [(0, 1), (0, 7), (1, 7), (6, 7), (3, 7)] {
                let n = 200_000;
                let mean: f64 =
                    grid(n).map(|u| s.sample(u, index, size).1).sum::<f64>() / f64::from(n);
                assert!(
                    (mean - 1.0).abs() < 2e-3,
                    "{f:?} pixel {index} of {size}: {mean}"
                );
                for u in grid(1000) {
                    let (pos, w) = s.sample(u, index, size);
                    assert!(w == 0.0 || (0.0..f64::from(size)).contains(&pos));
                }
            }
        }
    }

    /// The warp is monotone in u, so stratified offsets stay stratified.
    #[test]
    fn warps_are_monotone() {
        for f in [
            Filter::Box,
            Filter::Tent { radius: 1.5 },
            Filter::Gaussian { stddev: 0.5 },
        ] {
            let s = f.sampler();
            let xs: Vec<f64> = grid(10_000).map(|u| s.sample(u, 50, 100).0).collect();
            assert!(xs.windows(2).all(|w| w[0] <= w[1]), "{f:?}");
            let r = f.radius();
            assert!(xs[0] >= 50.5 - r && xs[xs.len() - 1] <= 50.5 + r, "{f:?}");
        }
    }
}
