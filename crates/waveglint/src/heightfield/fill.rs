//! Filling invalid points by Laplace interpolation.

use rayon::prelude::*;

use super::Measurement;
use crate::error::{Error, Result};

/// Unknowns a chunk in parallel sums: fixed chunks keep the sums, and so the
/// result, the same on any number of threads.
const CHUNK: usize = 4096;

impl Measurement {
    /// The measurement with every invalid point filled by Laplace
    /// interpolation: the heights there solve the discrete Laplace equation
    /// `4 z(r,c) = z(r−1,c) + z(r+1,c) + z(r,c−1) + z(r,c+1)` with the valid
    /// points held fixed (the harmonic interpolant, as Gwyddion's Laplace
    /// data correction; Press et al., Numerical Recipes 3rd ed. §3.8). At
    /// the grid's edges a point has only its neighbours inside (zero slope
    /// across the edge), since a measurement does not tile. Solved by
    /// conjugate gradients to a residual of 10⁻¹² of the right-hand side.
    /// A plane, or any harmonic function such as x² − y², is reproduced
    /// exactly inside a hole. Fails if no point is valid.
    pub fn fill(&self) -> Result<Measurement> {
        let (w, h) = (self.width(), self.height());
        let z = self.data();
        let unknown: Vec<usize> = (0..z.len()).filter(|&i| z[i].is_nan()).collect();
        if unknown.is_empty() {
            return Ok(self.clone());
        }
        if unknown.len() == z.len() {
            return Err(Error::invalid(format!(
                "all {} points are invalid; there is nothing to fill from",
                z.len()
            )));
        }
        let mut slot = vec![usize::MAX; z.len()];
        for (k, &i) in unknown.iter().enumerate() {
            slot[i] = k;
        }
        let neighbours = |i: usize| neighbours(i, w, h);
        // A x = b: for each unknown, deg·x − Σ unknown neighbours = Σ known ones.
        let b: Vec<f64> = unknown
            .par_iter()
            .map(|&i| {
                neighbours(i)
                    .filter(|&j| slot[j] == usize::MAX)
                    .map(|j| z[j])
                    .sum()
            })
            .collect();
        let apply = |x: &[f64], out: &mut [f64]| {
            out.par_iter_mut().enumerate().for_each(|(k, o)| {
                let i = unknown[k];
                let mut deg = 0.0;
                let mut sum = 0.0;
                for j in neighbours(i) {
                    deg += 1.0;
                    if slot[j] != usize::MAX {
                        sum += x[slot[j]];
                    }
                }
                *o = deg * x[k] - sum;
            });
        };

        let mut x = initial_guess(self, &unknown);
        let mut r = vec![0.0; x.len()];
        apply(&x, &mut r);
        r.par_iter_mut().zip(&b).for_each(|(r, b)| *r = b - *r);
        let mut p = r.clone();
        let mut ap = vec![0.0; x.len()];
        let mut rr = dot(&r, &r);
        let target = 1e-24 * dot(&b, &b).max(1e-300);
        // CG needs about as many steps as a hole is wide; this bound is far
        // above that and only stops a breakdown from looping.
        for _ in 0..4 * x.len() + 100 {
            if rr <= target {
                break;
            }
            apply(&p, &mut ap);
            let alpha = rr / dot(&p, &ap);
            x.par_iter_mut()
                .zip(r.par_iter_mut())
                .zip(p.par_iter().zip(&ap))
                .for_each(|((x, r), (p, ap))| {
                    *x += alpha * p;
                    *r -= alpha * ap;
                });
            let next = dot(&r, &r);
            let beta = next / rr;
            rr = next;
            p.par_iter_mut()
                .zip(&r)
                .for_each(|(p, r)| *p = r + beta * *p);
        }

        let mut data = z.to_vec();
        for (k, &i) in unknown.iter().enumerate() {
            data[i] = x[k];
        }
        Ok(Measurement::new(w, h, self.spacing(), data)?.with_origin(self.origin()))
    }
}

/// A start for the solver: each invalid point the mean of its neighbours
/// reached before it, growing inwards from the valid points layer by layer.
fn initial_guess(m: &Measurement, unknown: &[usize]) -> Vec<f64> {
    let (w, h) = (m.width(), m.height());
    let mut z = m.data().to_vec();
    let mut left: Vec<usize> = unknown.to_vec();
    while !left.is_empty() {
        let mut next = Vec::new();
        let mut set = Vec::new();
        for &i in &left {
            let (mut sum, mut n) = (0.0, 0.0);
            for j in neighbours(i, w, h) {
                if !z[j].is_nan() {
                    sum += z[j];
                    n += 1.0;
                }
            }
            if n > 0.0 {
                set.push((i, sum / n));
            } else {
                next.push(i);
            }
        }
        for (i, v) in set {
            z[i] = v;
        }
        left = next;
    }
    unknown.iter().map(|&i| z[i]).collect()
}

/// The up to four grid neighbours of point `i` of a `w`×`h` grid.
fn neighbours(i: usize, w: usize, h: usize) -> impl Iterator<Item = usize> {
    let (r, c) = (i / w, i % w);
    [
        (c > 0).then(|| i - 1),
        (c + 1 < w).then(|| i + 1),
        (r > 0).then(|| i - w),
        (r + 1 < h).then(|| i + w),
    ]
    .into_iter()
    .flatten()
}

/// Σ a·b in fixed chunks, summed in order.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let parts: Vec<f64> = a
        .par_chunks(CHUNK)
        .zip(b.par_chunks(CHUNK))
        .map(|(a, b)| a.iter().zip(b).map(|(x, y)| x * y).sum())
        .collect();
    parts.iter().sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A grid of `f` at points (c, r) with the points where `hole` is true
    /// invalid.
    fn with_holes(
        w: usize,
        h: usize,
        f: impl Fn(f64, f64) -> f64,
        hole: impl Fn(usize, usize) -> bool,
    ) -> (Measurement, Vec<f64>) {
        let truth: Vec<f64> = (0..w * h)
            .map(|i| f((i % w) as f64, (i / w) as f64))
            .collect();
        let data = (0..w * h)
            .map(|i| {
                if hole(i / w, i % w) {
                    f64::NAN
                } else {
                    truth[i]
                }
            })
            .collect();
        (Measurement::new(w, h, [1.0, 1.0], data).unwrap(), truth)
    }

    #[test]
    fn harmonic_functions_are_filled_exactly() {
        // x² − y² + 3x − 2y + xy has a zero discrete Laplacian; the holes
        // (a disc, a bar, scattered points) do not touch the edges, where
        // the zero-slope condition would not hold for it.
        let f = |x: f64, y: f64| 0.01 * (x * x - y * y) + 0.3 * x - 0.2 * y + 0.005 * x * y;
        let (m, truth) = with_holes(60, 50, f, |r, c| {
            let (dr, dc) = (r as f64 - 25.0, c as f64 - 20.0);
            dr * dr + dc * dc < 100.0
                || (r == 10 && (35..55).contains(&c))
                || (r * 7 + c * 3) % 31 == 0 && (2..48).contains(&r) && (2..58).contains(&c)
        });
        let n = m.invalid_count();
        assert!(n > 300, "{n} holes");
        let filled = m.fill().unwrap();
        assert_eq!(filled.invalid_count(), 0);
        let worst = filled
            .data()
            .iter()
            .zip(&truth)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-8, "largest error {worst}");
    }

    #[test]
    fn holes_at_the_edge_are_flat_across_it_and_valid_points_stay() {
        // A ramp along x with the first three columns missing: zero slope
        // across the left edge makes them all equal the first valid column.
        let (m, truth) = with_holes(8, 4, |x, _| x, |_, c| c < 3);
        let filled = m.fill().unwrap();
        for r in 0..4 {
            for c in 0..8 {
                let v = filled.data()[r * 8 + c];
                let want = if c < 3 { 3.0 } else { truth[r * 8 + c] };
                assert!((v - want).abs() < 1e-9, "({r},{c}) {v}");
            }
        }
        let all = Measurement::new(2, 2, [1.0, 1.0], vec![f64::NAN; 4]).unwrap();
        assert!(all.fill().unwrap_err().to_string().contains("all 4 points"));
    }
}
