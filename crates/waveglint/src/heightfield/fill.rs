//! Filling invalid points by Laplace interpolation.

use rayon::prelude::*;

use super::fill_multigrid::Multigrid;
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
    /// conjugate gradients to a residual of 10⁻¹² of the right-hand side,
    /// preconditioned with a multigrid V-cycle (`fill_multigrid.rs`) where
    /// a hole is more than 8 points deep (`PLAIN_DEPTH`).
    /// A plane, or any harmonic function such as x² − y², is reproduced
    /// exactly inside a hole. Fails if no point is valid.
    pub fn fill(&self) -> Result<Measurement> {
        self.fill_with(None).map(|(m, _)| m)
    }

    /// [`Measurement::fill`] by `solver` (by the holes' depth if `None`),
    /// with the number of iterations.
    pub(crate) fn fill_with(&self, solver: Option<Solver>) -> Result<(Measurement, usize)> {
        let (w, h) = (self.width(), self.height());
        let z = self.data();
        let unknown: Vec<usize> = (0..z.len()).filter(|&i| z[i].is_nan()).collect();
        if unknown.is_empty() {
            return Ok((self.clone(), 0));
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
        let a = Laplacian {
            width: w,
            height: h,
            unknown: &unknown,
            slot: &slot,
        };
        // A x = b: for each unknown, deg·x − Σ unknown neighbours = Σ known ones.
        let b: Vec<f64> = unknown
            .par_iter()
            .map(|&i| {
                neighbours(i, w, h)
                    .filter(|&j| slot[j] == usize::MAX)
                    .map(|j| z[j])
                    .sum()
            })
            .collect();
        let (mut x, depth) = initial_guess(self, &unknown);
        let solver = solver.unwrap_or(match depth > PLAIN_DEPTH {
            true => Solver::Multigrid,
            false => Solver::Plain,
        });
        let multigrid = (solver == Solver::Multigrid).then(|| Multigrid::new(&a));
        // z = M⁻¹ r, and r·z; plain CG's z is r itself, so it keeps no copy.
        let mut z_ = vec![0.0; if multigrid.is_some() { x.len() } else { 0 }];
        let precondition = |r: &[f64], z: &mut [f64], rr: f64| match &multigrid {
            Some(mg) => {
                mg.precondition(&a, r, z);
                dot(r, z)
            }
            None => rr,
        };

        let mut r = vec![0.0; x.len()];
        a.apply(&x, &mut r);
        r.par_iter_mut().zip(&b).for_each(|(r, b)| *r = b - *r);
        let mut rr = dot(&r, &r);
        let mut rz = precondition(&r, &mut z_, rr);
        let mut p = if multigrid.is_some() {
            z_.clone()
        } else {
            r.clone()
        };
        let mut ap = vec![0.0; x.len()];
        let target = 1e-24 * dot(&b, &b).max(1e-300);
        let mut steps = 0;
        // Plain CG needs about as many steps as a hole is wide; this bound is
        // far above that and only stops a breakdown from looping.
        while steps < 4 * x.len() + 100 && rr > target {
            steps += 1;
            a.apply(&p, &mut ap);
            let alpha = rz / dot(&p, &ap);
            x.par_iter_mut()
                .zip(r.par_iter_mut())
                .zip(p.par_iter().zip(&ap))
                .for_each(|((x, r), (p, ap))| {
                    *x += alpha * p;
                    *r -= alpha * ap;
                });
            rr = dot(&r, &r);
            let next = precondition(&r, &mut z_, rr);
            let beta = next / rz;
            rz = next;
            let z = if multigrid.is_some() { &z_ } else { &r };
            p.par_iter_mut()
                .zip(z)
                .for_each(|(p, z)| *p = z + beta * *p);
        }

        let mut data = z.to_vec();
        for (k, &i) in unknown.iter().enumerate() {
            data[i] = x[k];
        }
        let filled = Measurement::new(w, h, self.spacing(), data)?.with_origin(self.origin());
        Ok((filled, steps))
    }
}

/// The deepest holes (points from the nearest valid one) that plain
/// conjugate gradients fill faster than the preconditioned ones, which take
/// fewer but costlier steps. Measured on 1024² maps with 11% of the points
/// in discs: 6 deep, 0.22 s plain against 0.29 s preconditioned (96 and 24
/// steps); 11 deep, 0.42 against 0.37 s; 65 deep, 1.21 against 0.34 s.
const PLAIN_DEPTH: usize = 8;

/// How [`Measurement::fill_with`] solves its system.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Solver {
    /// Conjugate gradients alone: the oracle.
    Plain,
    /// Conjugate gradients preconditioned by a multigrid V-cycle.
    Multigrid,
}

/// The system's matrix A on the invalid points (the unknowns): row k is
/// `deg·x_k − Σ x_j` over the unknown grid neighbours j of unknown k, deg
/// its number of grid neighbours (the valid ones are on the right-hand side).
pub(super) struct Laplacian<'a> {
    pub width: usize,
    pub height: usize,
    /// The unknowns' point indices, increasing.
    pub unknown: &'a [usize],
    /// Each point's unknown index, `usize::MAX` where it is valid.
    pub slot: &'a [usize],
}

impl Laplacian<'_> {
    /// Unknown k's number of grid neighbours: A's diagonal.
    pub fn degree(&self, k: usize) -> f64 {
        neighbours(self.unknown[k], self.width, self.height).count() as f64
    }

    /// The unknown indices of unknown k's neighbours to the right and below
    /// (each edge of A once).
    pub fn forward(&self, k: usize) -> [Option<usize>; 2] {
        let i = self.unknown[k];
        let (r, c) = (i / self.width, i % self.width);
        let at = |j: usize| Some(self.slot[j]).filter(|&s| s != usize::MAX);
        [
            (c + 1 < self.width).then(|| at(i + 1)).flatten(),
            (r + 1 < self.height).then(|| at(i + self.width)).flatten(),
        ]
    }

    /// Whether unknown k has an unknown neighbour (a row of A off its
    /// diagonal).
    pub fn linked(&self, k: usize) -> bool {
        neighbours(self.unknown[k], self.width, self.height).any(|j| self.slot[j] != usize::MAX)
    }

    /// `out = A x`.
    pub fn apply(&self, x: &[f64], out: &mut [f64]) {
        out.par_iter_mut().enumerate().for_each(|(k, o)| {
            let i = self.unknown[k];
            let mut deg = 0.0;
            let mut sum = 0.0;
            for j in neighbours(i, self.width, self.height) {
                deg += 1.0;
                if self.slot[j] != usize::MAX {
                    sum += x[self.slot[j]];
                }
            }
            *o = deg * x[k] - sum;
        });
    }
}

/// A start for the solver: each invalid point the mean of its neighbours
/// reached before it, growing inwards from the valid points layer by layer;
/// and the number of layers, the holes' depth.
fn initial_guess(m: &Measurement, unknown: &[usize]) -> (Vec<f64>, usize) {
    let (w, h) = (m.width(), m.height());
    let mut z = m.data().to_vec();
    // Each layer is the unknowns next to the layer before (the first: next
    // to a valid point), so every point is visited once, not once a layer.
    let mut queued = vec![false; z.len()];
    let mut layer: Vec<usize> = unknown
        .iter()
        .copied()
        .filter(|&i| neighbours(i, w, h).any(|j| !z[j].is_nan()))
        .collect();
    for &i in &layer {
        queued[i] = true;
    }
    let mut depth = 0;
    while !layer.is_empty() {
        depth += 1;
        let means: Vec<f64> = layer
            .iter()
            .map(|&i| {
                let (mut sum, mut n) = (0.0, 0.0);
                for j in neighbours(i, w, h) {
                    if !z[j].is_nan() {
                        sum += z[j];
                        n += 1.0;
                    }
                }
                sum / n
            })
            .collect();
        for (&i, v) in layer.iter().zip(means) {
            z[i] = v;
        }
        let mut next = Vec::new();
        for &i in &layer {
            for j in neighbours(i, w, h) {
                if z[j].is_nan() && !queued[j] {
                    queued[j] = true;
                    next.push(j);
                }
            }
        }
        layer = next;
    }
    (unknown.iter().map(|&i| z[i]).collect(), depth)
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

    /// The multigrid-preconditioned solver against plain conjugate
    /// gradients (the oracle) on a rough map with holes of every kind, and
    /// on a nearly empty one, where plain CG needs many times the steps
    /// (measured 21 against 96, and 36 against 708).
    #[test]
    fn multigrid_agrees_with_plain_conjugate_gradients() {
        let rough = |x: f64, y: f64| (0.37 * x).sin() * (0.21 * y).cos() + 0.01 * x * y;
        let cases = [
            with_holes(97, 61, rough, |r, c| {
                let (dr, dc) = (r as f64 - 30.0, c as f64 - 40.0);
                dr * dr + dc * dc < 150.0 || c < 3 || (r * 13 + c * 7) % 17 == 0
            }),
            with_holes(128, 128, rough, |r, c| (r * 31 + c * 17) % 997 != 0),
        ];
        for (i, (m, _)) in cases.iter().enumerate() {
            let (plain, plain_steps) = m.fill_with(Some(Solver::Plain)).unwrap();
            let (fast, fast_steps) = m.fill_with(Some(Solver::Multigrid)).unwrap();
            let scale = plain.data().iter().fold(0.0, |m: f64, v| m.max(v.abs()));
            let worst = plain
                .data()
                .iter()
                .zip(fast.data())
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(
                worst < 1e-10 * scale,
                "case {i}: largest difference {worst} of {scale}"
            );
            assert!(
                fast_steps * 3 < plain_steps,
                "case {i}: {fast_steps} steps against plain CG's {plain_steps}"
            );
            // Both holes are deeper than PLAIN_DEPTH: `fill` preconditions.
            assert_eq!(m.fill_with(None).unwrap().1, fast_steps, "case {i}");
        }
    }

    /// Shallow holes (bars 4 points wide, so 2 deep) are filled by plain
    /// CG, the faster there; the preconditioned solver takes other steps
    /// on them, so the test tells the two apart.
    #[test]
    fn shallow_holes_are_filled_by_plain_conjugate_gradients() {
        let (m, _) = with_holes(64, 48, |x, y| x * y, |r, c| r % 12 < 4 && c % 16 > 2);
        let plain = m.fill_with(Some(Solver::Plain)).unwrap();
        let preconditioned = m.fill_with(Some(Solver::Multigrid)).unwrap();
        assert_ne!(plain.1, preconditioned.1);
        assert_eq!(m.fill_with(None).unwrap(), plain);
    }

    /// The start's layers: each point is the mean of its neighbours set
    /// before it, and the depth is the farthest point's grid distance from
    /// the valid ones. Two valid points on a 7×5 grid, at (0, 0) = 1 and
    /// (6, 0) = 3: the middle column, 3 from both, is the first point that
    /// averages the two sides (each neighbour set in layer 2, from one side).
    #[test]
    fn the_start_grows_in_layers_from_the_valid_points() {
        let (m, _) = with_holes(
            7,
            5,
            |x, _| if x == 0.0 { 1.0 } else { 3.0 },
            |r, c| !(r == 0 && (c == 0 || c == 6)),
        );
        let unknown: Vec<usize> = (0..35).filter(|&i| m.data()[i].is_nan()).collect();
        let (guess, depth) = initial_guess(&m, &unknown);
        // (3, 4) is 3 + 4 from either valid point.
        assert_eq!(depth, 7);
        let at = |c: usize, r: usize| guess[unknown.iter().position(|&i| i == r * 7 + c).unwrap()];
        assert_eq!((at(1, 0), at(2, 0), at(0, 4)), (1.0, 1.0, 1.0));
        assert_eq!((at(5, 0), at(4, 0), at(6, 4)), (3.0, 3.0, 3.0));
        assert_eq!(at(3, 0), 2.0);
        assert_eq!(at(3, 4), 2.0);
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
