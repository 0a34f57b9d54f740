//! Piecewise-constant distributions for importance sampling: discrete (a
//! mesh's triangles by area) and over the unit square (an environment map's
//! cells by luminance × sin θ), each with its density beside the draw.

/// A discrete distribution over `weights.len()` items, ∝ the weights.
#[derive(Clone, Debug, PartialEq)]
pub struct Distribution1D {
    /// cdf[i] = Σ_{j<i} w_j / Σ w, with cdf[n] = 1.
    cdf: Vec<f64>,
    /// Σ w.
    total: f64,
}

impl Distribution1D {
    /// The distribution ∝ `weights` (each finite and ≥ 0); None when they sum
    /// to 0 or are not all finite and non-negative.
    #[must_use]
    pub fn new(weights: &[f64]) -> Option<Self> {
        if weights.is_empty() || !weights.iter().all(|w| w.is_finite() && *w >= 0.0) {
            return None;
        }
        let mut cdf = Vec::with_capacity(weights.len() + 1);
        let mut sum = 0.0;
        cdf.push(0.0);
        for &w in weights {
            sum += w;
            cdf.push(sum);
        }
        if !(sum > 0.0 && sum.is_finite()) {
            return None;
        }
        for c in &mut cdf {
            *c /= sum;
        }
        *cdf.last_mut().expect("n + 1 entries") = 1.0;
        Some(Self { cdf, total: sum })
    }

    /// The number of items.
    #[must_use]
    pub fn len(&self) -> usize {
        self.cdf.len() - 1
    }

    /// Whether there is no item (never, once built).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The sum of the weights.
    #[must_use]
    pub fn total(&self) -> f64 {
        self.total
    }

    /// The probability of item `i`.
    #[must_use]
    pub fn pmf(&self, i: usize) -> f64 {
        self.cdf[i + 1] - self.cdf[i]
    }

    /// The item that `u` ∈ [0, 1) selects, its probability, and `u`
    /// re-stretched to [0, 1) within the item (so that one number serves
    /// twice). Items of probability 0 are never selected.
    #[must_use]
    pub fn sample(&self, u: f64) -> (usize, f64, f64) {
        // The last i with cdf[i] ≤ u, among items of non-zero probability.
        let n = self.len();
        let mut i = self.cdf.partition_point(|&c| c <= u).saturating_sub(1).min(n - 1);
        while self.pmf(i) == 0.0 && i > 0 {
            i -= 1;
        }
        while self.pmf(i) == 0.0 {
            i += 1;
        }
        let p = self.pmf(i);
        let rest = ((u - self.cdf[i]) / p).clamp(0.0, 1.0 - f64::EPSILON / 2.0);
        (i, p, rest)
    }
}

/// A piecewise-constant density over [0, 1]² on a grid of `width × height`
/// cells, ∝ the cells' weights: a marginal over rows, a conditional within
/// each row.
#[derive(Clone, Debug, PartialEq)]
pub struct Distribution2D {
    width: usize,
    height: usize,
    rows: Vec<Distribution1D>,
    /// Rows of zero weight have no conditional; their index in `rows` is None.
    row_of: Vec<Option<usize>>,
    marginal: Distribution1D,
}

impl Distribution2D {
    /// The density ∝ `weights` (row-major, `width × height`, finite, ≥ 0);
    /// None when they sum to 0.
    #[must_use]
    pub fn new(weights: &[f64], width: usize, height: usize) -> Option<Self> {
        if width == 0 || height == 0 || weights.len() != width * height {
            return None;
        }
        let mut rows = Vec::new();
        let mut row_of = Vec::with_capacity(height);
        let mut sums = Vec::with_capacity(height);
        for r in weights.chunks(width) {
            match Distribution1D::new(r) {
                Some(d) => {
                    sums.push(d.total());
                    row_of.push(Some(rows.len()));
                    rows.push(d);
                }
                None => {
                    if !r.iter().all(|w| w.is_finite() && *w >= 0.0) {
                        return None;
                    }
                    sums.push(0.0);
                    row_of.push(None);
                }
            }
        }
        Some(Self {
            width,
            height,
            rows,
            row_of,
            marginal: Distribution1D::new(&sums)?,
        })
    }

    /// A point of [0, 1)² and its density there (per unit area of the square).
    #[must_use]
    pub fn sample(&self, u: [f64; 2]) -> ([f64; 2], f64) {
        let (row, p_row, v) = self.marginal.sample(u[1]);
        let conditional = &self.rows[self.row_of[row].expect("a selected row has weight")];
        let (col, p_col, w) = conditional.sample(u[0]);
        let point = [
            (col as f64 + w) / self.width as f64,
            (row as f64 + v) / self.height as f64,
        ];
        (point, p_row * p_col * (self.width * self.height) as f64)
    }

    /// The density at a point of [0, 1]² (per unit area of the square).
    #[must_use]
    pub fn pdf(&self, point: [f64; 2]) -> f64 {
        let col = ((point[0] * self.width as f64) as usize).min(self.width - 1);
        let row = ((point[1] * self.height as f64) as usize).min(self.height - 1);
        match self.row_of[row] {
            Some(r) => {
                self.marginal.pmf(row) * self.rows[r].pmf(col) * (self.width * self.height) as f64
            }
            None => 0.0,
        }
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
        for i in 0..n {
            let (k, p, rest) = d.sample((i as f64 + 0.5) / n as f64);
            assert_eq!(p, d.pmf(k));
            assert!((0.0..1.0).contains(&rest));
            counts[k] += 1;
        }
        assert_eq!(counts, [10_000, 0, 30_000]);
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
        assert!((integral - 1.0).abs() < 1e-12);
        for i in 0..50 {
            for j in 0..50 {
                let (p, pdf) = d.sample([(i as f64 + 0.5) / 50.0, (j as f64 + 0.5) / 50.0]);
                assert!(pdf > 0.0 && (pdf - d.pdf(p)).abs() < 1e-9 * pdf, "{p:?}");
            }
        }
    }
}
