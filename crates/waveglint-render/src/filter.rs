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
//! its own samples (pbrt-v4's filter importance sampling), so that pixels
//! stay independent: each coordinate of a sample's sub-pixel offset
//! u ∈ [0, 1) is warped to an offset x − c drawn with density
//! `p = f / ∫_D f` over the part of the support on the film — `tent` by
//! its inverse CDF in closed form, `gaussian` by a tabulated inverse CDF
//! refined by Newton's method on its closed-form CDF (erf). A sample's
//! weight `f / (p ∫_D f)` is then exactly 1: a pixel is the plain mean of
//! its samples, unbiased for the estimate above, a constant image stays
//! exactly constant and the weights add no noise. The warp is monotone, so
//! a stratified u stays stratified.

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
    /// The offset x ∈ [−radius, radius] where the filter's normalised CDF
    /// reaches v ∈ [0, 1].
    fn inverse_cdf(&self, v: f64) -> f64 {
        match (&self.filter, &self.table) {
            (Filter::Box, _) => v - 0.5,
            (Filter::Tent { radius }, _) => {
                if v < 0.5 {
                    radius * ((2.0 * v).sqrt() - 1.0)
                } else {
                    radius * (1.0 - (2.0 * (1.0 - v)).sqrt())
                }
            }
            (Filter::Gaussian { .. }, Some(t)) => {
                let n = t.cdf.len() - 1;
                let bin = (t.cdf.partition_point(|&c| c <= v).max(1) - 1).min(n - 1);
                let mass = t.cdf[bin + 1] - t.cdf[bin];
                let within = if mass > 0.0 {
                    ((v - t.cdf[bin]) / mass).clamp(0.0, 1.0)
                } else {
                    0.5
                };
                let lo = -self.filter.radius() + t.width * bin as f64;
                self.refine(v, lo, lo + t.width, lo + t.width * within)
            }
            (Filter::Gaussian { .. }, None) => unreachable!("a gaussian sampler has a table"),
        }
    }

    /// The x in [lo, hi] (the table's bin that holds it) where the
    /// normalised CDF reaches v, from the table's linear guess `x`, by
    /// Newton's method on the closed-form CDF kept in the bin by bisection.
    fn refine(&self, v: f64, mut lo: f64, mut hi: f64, mut x: f64) -> f64 {
        let target = v * self.total;
        for _ in 0..60 {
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
    /// long: drawn with density ∝ f(x − c) over the film (c the pixel's
    /// centre), so that the sample's weight is 1.
    #[must_use]
    pub fn sample(&self, u: f64, index: u32, size: u32) -> f64 {
        if self.filter == Filter::Box {
            // The position as before filters existed, to the bit.
            return f64::from(index) + u;
        }
        let centre = f64::from(index) + 0.5;
        let r = self.filter.radius();
        // The part of the support that lies on the film.
        let (lo, hi) = ((-centre).max(-r), (f64::from(size) - centre).min(r));
        let v = if lo > -r || hi < r {
            let (a, b) = (self.filter.cdf(lo), self.filter.cdf(hi));
            (a + u * (b - a)) / self.total
        } else {
            u
        };
        centre + self.inverse_cdf(v).clamp(lo, hi)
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

    /// Pearson's statistic of the histogram of the positions `sample` draws
    /// for pixel `index` of a film `size` long (40 bins over the part of
    /// its support on the film) against each bin's exact share of
    /// `against`'s mass there, by its closed-form CDF.
    fn chi2(sample: &FilterSampler, against: Filter, index: u32, size: u32) -> f64 {
        let c = f64::from(index) + 0.5;
        let r = sample.filter.radius();
        let (lo, hi) = ((-c).max(-r), (f64::from(size) - c).min(r));
        let bins = 40;
        let n = 400_000;
        let mut observed = vec![0.0; bins];
        for u in grid(n) {
            let x = sample.sample(u, index, size) - c;
            assert!((lo..=hi).contains(&x), "{x} outside [{lo}, {hi}]");
            let b = ((x - lo) / (hi - lo) * bins as f64) as usize;
            observed[b.min(bins - 1)] += 1.0;
        }
        let mass = against.cdf(hi) - against.cdf(lo);
        let mut stat = 0.0;
        for (b, o) in observed.iter().enumerate() {
            let a = lo + (hi - lo) * b as f64 / bins as f64;
            let e =
                f64::from(n) * (against.cdf(a + (hi - lo) / bins as f64) - against.cdf(a)) / mass;
            stat += (o - e).powi(2) / e.max(1e-9);
        }
        stat
    }

    /// The warped positions follow f over the film, for pixels inside it
    /// and at its edges (where the film truncates the filter, as Mitsuba's
    /// normalisation by the summed weights does), so each sample's weight
    /// is 1. 39 degrees of freedom: χ² < 39 + 6√78 ≈ 92. A filter of the
    /// wrong width, or the box's uniform offsets, are far off, so the test
    /// can fail.
    #[test]
    fn warped_positions_follow_the_filter_over_the_film() {
        let bound = 39.0 + 6.0 * 78f64.sqrt();
        for f in [
            Filter::Tent { radius: 1.0 },
            Filter::Tent { radius: 2.5 },
            Filter::Gaussian { stddev: 0.5 },
            Filter::Gaussian { stddev: 1.3 },
        ] {
            for (index, size) in [(50, 100), (0, 7), (1, 7), (6, 7), (0, 1)] {
                let stat = chi2(&f.sampler(), f, index, size);
                eprintln!("{f:?}, pixel {index} of {size}: χ² = {stat:.4}");
                assert!(stat < bound, "{f:?} pixel {index} of {size}: χ² = {stat}");
            }
        }
        let wrong = chi2(
            &Filter::Gaussian { stddev: 0.5 }.sampler(),
            Filter::Gaussian { stddev: 0.45 },
            50,
            100,
        );
        let uniform = chi2(
            &Filter::Box.sampler(),
            Filter::Tent { radius: 0.5 },
            50,
            100,
        );
        eprintln!("σ 0.5 against σ 0.45: χ² = {wrong:.0}; box against tent: χ² = {uniform:.0}");
        assert!(wrong > 10.0 * bound && uniform > 10.0 * bound);
    }

    /// The warp is monotone in u, so stratified offsets stay stratified,
    /// and it spans the support.
    #[test]
    fn warps_are_monotone() {
        for f in [
            Filter::Box,
            Filter::Tent { radius: 1.5 },
            Filter::Gaussian { stddev: 0.5 },
        ] {
            let s = f.sampler();
            let xs: Vec<f64> = grid(10_000).map(|u| s.sample(u, 50, 100)).collect();
            assert!(xs.windows(2).all(|w| w[0] <= w[1]), "{f:?}");
            let r = f.radius();
            assert!(xs[0] >= 50.5 - r && xs[xs.len() - 1] <= 50.5 + r, "{f:?}");
            assert!(
                xs[0] < 50.5 - 0.9 * r && xs[xs.len() - 1] > 50.5 + 0.9 * r,
                "{f:?}"
            );
        }
    }
}
