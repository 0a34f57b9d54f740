//! Piecewise-constant distributions for importance sampling: discrete (a
//! mesh's triangles by area) and over the unit square (an environment map's
//! cells by luminance × sin θ), each with its density beside the draw.

use waveglint::memory::prefetch_line;

/// A discrete distribution over `weights.len()` items, ∝ the weights, drawn
/// in constant time by Walker's alias method (Vose's construction): a draw
/// reads two entries wherever it lands, which matters for the large
/// distributions of environment maps, whose binary searches missed cache.
#[derive(Clone, Debug, PartialEq)]
pub struct Distribution1D {
    /// For each slot: the probability of keeping it, its alias, and the
    /// item's own probability.
    slots: Vec<Slot>,
    /// Σ w.
    total: f64,
}

/// 12 bytes, so that an environment map's table of cells stays small in
/// cache; f32 keeps probabilities to 1e-7 relative.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Slot {
    keep: f32,
    alias: u32,
    pmf: f32,
}

impl Distribution1D {
    /// The distribution ∝ `weights` (each finite and ≥ 0); None when they sum
    /// to 0, are not all finite and non-negative, or are more than 2³².
    #[must_use]
    pub fn new(weights: &[f64]) -> Option<Self> {
        let n = weights.len();
        if n == 0
            || u32::try_from(n).is_err()
            || !weights.iter().all(|w| w.is_finite() && *w >= 0.0)
        {
            return None;
        }
        let total: f64 = weights.iter().sum();
        if !(total > 0.0 && total.is_finite()) {
            return None;
        }
        // Vose's construction in f64, stored in f32.
        let mut keep: Vec<f64> = weights.iter().map(|&w| w / total * n as f64).collect();
        let mut alias: Vec<u32> = (0..n as u32).collect();
        let (mut small, mut large): (Vec<usize>, Vec<usize>) = (0..n).partition(|&i| keep[i] < 1.0);
        while let (Some(&s), Some(&l)) = (small.last(), large.last()) {
            small.pop();
            alias[s] = l as u32;
            keep[l] -= 1.0 - keep[s];
            if keep[l] < 1.0 {
                large.pop();
                small.push(l);
            }
        }
        // What rounding leaves in either list is kept with certainty.
        for i in small.into_iter().chain(large) {
            keep[i] = 1.0;
        }
        let slots = (0..n)
            .map(|i| Slot {
                keep: keep[i] as f32,
                alias: alias[i],
                pmf: (weights[i] / total) as f32,
            })
            .collect();
        Some(Self { slots, total })
    }

    /// The number of items.
    #[must_use]
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// Whether there is no item (never, once built).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// The sum of the weights.
    #[must_use]
    pub fn total(&self) -> f64 {
        self.total
    }

    /// The probability of item `i`.
    #[must_use]
    pub fn pmf(&self, i: usize) -> f64 {
        f64::from(self.slots[i].pmf)
    }

    /// The slot that `u` ∈ [0, 1) lands in, and where in it (in [0, 1]).
    fn slot(&self, u: f64) -> (usize, f64) {
        let n = self.slots.len();
        let x = u.clamp(0.0, 1.0) * n as f64;
        let slot = (x as usize).min(n - 1);
        (slot, (x - slot as f64).clamp(0.0, 1.0))
    }

    /// Asks the cache for the slot that [`Distribution1D::sample`] of `u` reads first.
    pub fn prefetch(&self, u: f64) {
        let (slot, _) = self.slot(u);
        prefetch_line(std::ptr::from_ref(&self.slots[slot]).cast());
    }

    /// The item that `u` ∈ [0, 1) selects, its probability, and a second
    /// uniform number in [0, 1) made from what is left of `u` (so that one
    /// number serves twice). Items of probability 0 are never selected.
    #[must_use]
    pub fn sample(&self, u: f64) -> (usize, f64, f64) {
        let (slot, f) = self.slot(u);
        let s = self.slots[slot];
        let keep = f64::from(s.keep);
        let (i, rest) = if f < keep {
            (slot, f / keep)
        } else {
            (s.alias as usize, (f - keep) / (1.0 - keep))
        };
        (i, self.pmf(i), rest.clamp(0.0, 1.0 - f64::EPSILON / 2.0))
    }
}

/// A piecewise-constant density over [0, 1]² on a grid of `width × height`
/// cells, ∝ the cells' weights: a cell drawn from a [`Distribution1D`] over
/// all of them, then a point uniform in it.
#[derive(Clone, Debug, PartialEq)]
pub struct Distribution2D {
    width: usize,
    height: usize,
    cells: Distribution1D,
}

impl Distribution2D {
    /// The density ∝ `weights` (row-major, `width × height`, finite, ≥ 0);
    /// None when they sum to 0.
    #[must_use]
    pub fn new(weights: &[f64], width: usize, height: usize) -> Option<Self> {
        if width == 0 || height == 0 || weights.len() != width * height {
            return None;
        }
        Some(Self {
            width,
            height,
            cells: Distribution1D::new(weights)?,
        })
    }

    /// A point of [0, 1)² and its density there (per unit area of the square).
    #[must_use]
    pub fn sample(&self, u: [f64; 2]) -> ([f64; 2], f64) {
        let (cell, p, rest) = self.cells.sample(u[0]);
        let (col, row) = (cell % self.width, cell / self.width);
        let point = [
            (col as f64 + rest) / self.width as f64,
            (row as f64 + u[1]) / self.height as f64,
        ];
        (point, p * (self.width * self.height) as f64)
    }

    /// Asks the cache for what [`Distribution2D::sample`] of `u` reads first.
    pub fn prefetch(&self, u: [f64; 2]) {
        self.cells.prefetch(u[0]);
    }

    /// The density at a point of [0, 1]² (per unit area of the square).
    #[must_use]
    pub fn pdf(&self, point: [f64; 2]) -> f64 {
        let col = ((point[0] * self.width as f64) as usize).min(self.width - 1);
        let row = ((point[1] * self.height as f64) as usize).min(self.height - 1);
        self.cells.pmf(row * self.width + col) * (self.width * self.height) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn discrete_draws_follow_the_weights() {
        let d = Distribution1D::new(&[1.0, 0.0, 3.0]).unwrap();
        assert_eq!(d.pmf(1), 0.0);
        let n = 40_000;
        let mut counts = [0usize; 3];
        let mut rest_mean = [0.0; 3];
        for i in 0..n {
            let (k, p, rest) = d.sample((i as f64 + 0.5) / n as f64);
            assert_eq!(p, d.pmf(k));
            assert!((0.0..1.0).contains(&rest));
            counts[k] += 1;
            rest_mean[k] += rest;
        }
        assert_eq!(counts, [10_000, 0, 30_000]);
        // The leftover number is uniform within each item.
        for k in [0, 2] {
            let m = rest_mean[k] / counts[k] as f64;
            assert!((m - 0.5).abs() < 0.01, "{k}: {m}");
        }
        assert!(Distribution1D::new(&[0.0, 0.0]).is_none());
        assert!(Distribution1D::new(&[1.0, f64::NAN]).is_none());
    }

    /// The 2-D density integrates to 1 and its draws land where it says.
    #[test]
    fn square_density_matches_its_draws() {
        let w = [0.0, 1.0, 2.0, 0.0, 0.0, 0.0, 4.0, 1.0, 0.5];
        let d = Distribution2D::new(&w, 3, 3).unwrap();
        let integral: f64 = (0..3)
            .flat_map(|r| (0..3).map(move |c| [(c as f64 + 0.5) / 3.0, (r as f64 + 0.5) / 3.0]))
            .map(|p| d.pdf(p) / 9.0)
            .sum();
        // Probabilities are stored in f32.
        assert!((integral - 1.0).abs() < 1e-6, "{integral}");
        for i in 0..50 {
            for j in 0..50 {
                let (p, pdf) = d.sample([(i as f64 + 0.5) / 50.0, (j as f64 + 0.5) / 50.0]);
                assert!(pdf > 0.0 && (pdf - d.pdf(p)).abs() < 1e-9 * pdf, "{p:?}");
            }
        }
    }
}
