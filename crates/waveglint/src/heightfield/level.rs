//! Levelling: subtracting a least-squares polynomial (ISO 25178-2's F-operator
//! "form removal" by a plane or a polynomial).

use rayon::prelude::*;

use super::Measurement;
use crate::error::{Error, Result};

/// Highest polynomial order [`Measurement::level`] fits.
pub const MAX_LEVEL_ORDER: usize = 10;

impl Measurement {
    /// The measurement less the polynomial of total degree ≤ `order` in x
    /// and y (0: the mean, 1: a plane, 2: a bow ...) that fits its valid
    /// points best in least squares. Invalid points stay invalid. The fit
    /// uses products of Legendre polynomials `P_i(u) P_j(v)`, i + j ≤ order,
    /// with u, v the column and row mapped onto [−1, 1], so that the normal
    /// equations stay well conditioned up to [`MAX_LEVEL_ORDER`]. Fails on an
    /// order above that or with too few valid points to fix the polynomial.
    pub fn level(&self, order: usize) -> Result<Measurement> {
        if order > MAX_LEVEL_ORDER {
            return Err(Error::invalid(format!(
                "levelling order {order} is out of range; expected 0 to {MAX_LEVEL_ORDER}"
            )));
        }
        let (w, h) = (self.width(), self.height());
        let n = order + 1;
        // A single row or column cannot fix a power of y or x: leave it out.
        let terms: Vec<(usize, usize)> = (0..n.min(w))
            .flat_map(|i| (0..(n - i).min(h)).map(move |j| (i, j)))
            .collect();
        let m = terms.len();
        let pu: Vec<[f64; MAX_LEVEL_ORDER + 1]> = (0..w).map(|c| legendre(unit(c, w))).collect();
        let data = self.data();

        // Per row, Σ P_i(u)P_k(u) and Σ P_i(u) z over its valid points; the
        // row's P_j(v) then spread them into the normal equations. Rows are
        // summed in order, so the fit does not depend on the thread count.
        let rows: Vec<(Vec<f64>, Vec<f64>)> = (0..h)
            .into_par_iter()
            .map(|r| {
                let mut s = vec![0.0; n * n];
                let mut t = vec![0.0; n];
                for (c, &z) in data[r * w..(r + 1) * w].iter().enumerate() {
                    if z.is_nan() {
                        continue;
                    }
                    let p = &pu[c];
                    for i in 0..n {
                        t[i] += p[i] * z;
                        for k in 0..n {
                            s[i * n + k] += p[i] * p[k];
                        }
                    }
                }
                (s, t)
            })
            .collect();
        let mut gram = vec![0.0; m * m];
        let mut rhs = vec![0.0; m];
        for (r, (s, t)) in rows.iter().enumerate() {
            let pv = legendre(unit(r, h));
            for (a, &(i, j)) in terms.iter().enumerate() {
                rhs[a] += t[i] * pv[j];
                for (b, &(k, l)) in terms.iter().enumerate() {
                    gram[a * m + b] += s[i * n + k] * pv[j] * pv[l];
                }
            }
        }
        let coef = cholesky_solve(&mut gram, rhs, m).ok_or_else(|| {
            Error::invalid(format!(
                "too few valid points, or all on one line, to fit a polynomial of order {order}"
            ))
        })?;

        let mut out = data.to_vec();
        out.par_chunks_mut(w).enumerate().for_each(|(r, row)| {
            let pv = legendre(unit(r, h));
            for (c, z) in row.iter_mut().enumerate() {
                let p = &pu[c];
                let fit: f64 = terms
                    .iter()
                    .zip(&coef)
                    .map(|(&(i, j), a)| a * p[i] * pv[j])
                    .sum();
                *z -= fit;
            }
        });
        Ok(Measurement::new(w, h, self.spacing(), out)?.with_origin(self.origin()))
    }
}

/// Index `k` of `n` mapped onto [−1, 1] (0 when n = 1).
fn unit(k: usize, n: usize) -> f64 {
    if n > 1 {
        2.0 * k as f64 / (n - 1) as f64 - 1.0
    } else {
        0.0
    }
}

/// P_0(x) … P_10(x) by Bonnet's recursion (k+1) P_{k+1} = (2k+1) x P_k − k P_{k−1}.
fn legendre(x: f64) -> [f64; MAX_LEVEL_ORDER + 1] {
    let mut p = [0.0; MAX_LEVEL_ORDER + 1];
    p[0] = 1.0;
    p[1] = x;
    for k in 1..MAX_LEVEL_ORDER {
        let kf = k as f64;
        p[k + 1] = ((2.0 * kf + 1.0) * x * p[k] - kf * p[k - 1]) / (kf + 1.0);
    }
    p
}

/// Solves `a x = b` for a symmetric positive definite `m`×`m` matrix by
/// Cholesky factorisation in place; `None` if a pivot is not clearly
/// positive (the fit is underdetermined).
fn cholesky_solve(a: &mut [f64], mut b: Vec<f64>, m: usize) -> Option<Vec<f64>> {
    let scale = (0..m).map(|i| a[i * m + i]).fold(0.0, f64::max);
    for j in 0..m {
        let mut d = a[j * m + j];
        for k in 0..j {
            d -= a[j * m + k] * a[j * m + k];
        }
        if d.is_nan() || d <= 1e-12 * scale {
            return None;
        }
        let d = d.sqrt();
        a[j * m + j] = d;
        for i in j + 1..m {
            let mut v = a[i * m + j];
            for k in 0..j {
                v -= a[i * m + k] * a[j * m + k];
            }
            a[i * m + j] = v / d;
        }
    }
    for i in 0..m {
        for k in 0..i {
            b[i] -= a[i * m + k] * b[k];
        }
        b[i] /= a[i * m + i];
    }
    for i in (0..m).rev() {
        for k in i + 1..m {
            b[i] -= a[k * m + i] * b[k];
        }
        b[i] /= a[i * m + i];
    }
    Some(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 40 x 30 grid of `f(c, r)` with every 7th point invalid.
    fn sample(f: impl Fn(f64, f64) -> f64) -> Measurement {
        let data = (0..1200)
            .map(|i| {
                if i % 7 == 3 {
                    f64::NAN
                } else {
                    f((i % 40) as f64, (i / 40) as f64)
                }
            })
            .collect();
        Measurement::new(40, 30, [0.5, 0.7], data).unwrap()
    }

    #[test]
    fn a_polynomial_of_the_order_levels_to_zero() {
        let bow = |x: f64, y: f64| {
            3.0 + 0.2 * x - 0.1 * y + 0.004 * x * x - 0.003 * x * y + 0.002 * y * y
        };
        let m = sample(bow);
        let out = m.level(2).unwrap();
        assert_eq!(out.invalid_count(), m.invalid_count());
        let worst = out
            .data()
            .iter()
            .filter(|z| !z.is_nan())
            .fold(0.0f64, |a, z| a.max(z.abs()));
        assert!(worst < 1e-10, "residual {worst}");
        // A plane leaves the bow.
        let rest = m.level(1).unwrap();
        assert!(rest.data().iter().any(|z| z.abs() > 0.1));
    }

    #[test]
    fn residual_is_orthogonal_to_every_fitted_monomial() {
        // The normal equations say: Σ residual · x^a y^b = 0 for a + b ≤ order.
        let rough = |x: f64, y: f64| (1.3 * x).sin() * (0.7 * y).cos() + 0.05 * x + 0.01 * x * y;
        let m = sample(rough);
        for order in [0, 1, 3] {
            let out = m.level(order).unwrap();
            for a in 0..=order {
                for b in 0..=order - a {
                    let (mut s, mut norm) = (0.0, 0.0);
                    for (i, z) in out.data().iter().enumerate() {
                        if z.is_nan() {
                            continue;
                        }
                        let mono = ((i % 40) as f64 / 39.0).powi(a as i32)
                            * ((i / 40) as f64 / 29.0).powi(b as i32);
                        s += z * mono;
                        norm += z.abs() * mono;
                    }
                    assert!(s.abs() < 1e-10 * norm, "order {order}, x^{a} y^{b}: {s}");
                }
            }
        }
        assert!(m.level(11).is_err());
        let one_row = Measurement::new(5, 1, [1.0, 1.0], vec![1.0, 2.0, 0.0, 4.0, 5.0]).unwrap();
        assert!(one_row.level(1).is_ok());
        let two = Measurement::new(2, 2, [1.0, 1.0], vec![1.0, f64::NAN, f64::NAN, 2.0]).unwrap();
        assert!(two.level(2).unwrap_err().to_string().contains("too few"));
    }
}
