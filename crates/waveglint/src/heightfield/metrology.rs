//! ISO 25178-2 areal surface texture parameters of a measurement
//! (docs/measured-surfaces.md, "Areal parameters").
//!
//! Clause numbers are those of ISO 25178-2:2021. The parameters are taken
//! of the heights as given, about their mean: ISO evaluates them on the
//! scale-limited surface, so level (and filter) first. Slopes here are the
//! standard's, by forward differences over the grid, not the periodic
//! central differences that the BRDF and [`super::HeightfieldStats`] use: a
//! measurement does not wrap, and the two differ on fine texture.

use std::fmt;

use num_complex::Complex32;
use rayon::prelude::*;
use rustfft::FftDirection;

use super::generate::fft_2d;
use super::Measurement;
use crate::error::{Error, Result};

/// The threshold s of the autocorrelation function for Sal and Str:
/// ISO 25178-3's default, 0.2.
pub const ACF_THRESHOLD: f64 = 0.2;
/// Directions the autocorrelation's decay is measured along, over half a
/// turn (it is point-symmetric).
const RAYS: usize = 720;

/// ISO 25178-2 areal parameters. Heights in µm, Sdr in percent.
#[derive(Clone, Debug, PartialEq)]
pub struct ArealParameters {
    /// Arithmetic mean height, `Sa = mean |z|` (4.2.8).
    pub sa: f64,
    /// Root mean square height, `Sq = √(mean z²)` (4.2.2).
    pub sq: f64,
    /// Skewness, `Ssk = mean z³ / Sq³` (4.2.3).
    pub ssk: f64,
    /// Kurtosis, `Sku = mean z⁴ / Sq⁴` (4.2.4).
    pub sku: f64,
    /// Maximum peak height, `Sp = max z` (4.2.5).
    pub sp: f64,
    /// Maximum pit height, `Sv = |min z|` (4.2.6).
    pub sv: f64,
    /// Maximum height, `Sz = Sp + Sv` (4.2.7).
    pub sz: f64,
    /// Root mean square gradient, `Sdq = √(mean (∂z/∂x)² + mean (∂z/∂y)²)`
    /// (4.4.2), each mean over the forward differences along its axis.
    pub sdq: f64,
    /// Developed interfacial area ratio (4.4.3),
    /// `Sdr = (A_surface / A_projected − 1) · 100 %`: each grid cell's area
    /// the mean of its two triangulations, over the (W−1)(H−1) cells'
    /// projected area.
    pub sdr: f64,
    /// Autocorrelation length (4.3.2): the shortest lag at which the
    /// normalised autocorrelation function falls to s = 0.2, in µm; `None`
    /// if it stays above s within the map.
    pub sal: Option<f64>,
    /// Texture aspect ratio (4.3.3): Sal over the longest such lag in any
    /// direction; `None` if in some direction the autocorrelation stays
    /// above s within the map (Str is then not determined by it).
    pub str: Option<f64>,
}

/// The most points [`Measurement::areal_parameters`] takes: the zero-padded
/// autocorrelation of 8192² points is 16384² complex values, 2 GiB.
const MAX_POINTS: usize = 8192 * 8192;

impl Measurement {
    /// The ISO 25178-2 areal parameters of the heights about their mean.
    ///
    /// Sal and Str use the unbiased linear autocorrelation function
    /// `f(τ) = Σ z(x) z(x+τ) / (number of overlapping points)`, computed by
    /// a zero-padded FFT and normalised to 1 at τ = 0; along each of 720
    /// directions the first lag where it falls to s is found by bilinear
    /// interpolation. Fails while any point is invalid (fill first), on a
    /// flat map, or past 8192² points.
    pub fn areal_parameters(&self) -> Result<ArealParameters> {
        let n = self.invalid_count();
        if n > 0 {
            return Err(Error::invalid(format!(
                "{n} points are invalid; fill them before taking the ISO 25178 parameters"
            )));
        }
        let (w, h) = (self.width(), self.height());
        if w * h > MAX_POINTS {
            return Err(Error::invalid(format!(
                "a {w}x{h} map is too large for its autocorrelation (Sal, Str); \
                 at most {MAX_POINTS} points (8192²), crop it first"
            )));
        }
        let [dx, dy] = self.spacing();
        let z = self.data();
        let count = z.len() as f64;
        let mean = rows_sum(z, w, |_, row| row.iter().sum()) / count;
        let moment =
            |k: i32| rows_sum(z, w, |_, row| row.iter().map(|v| (v - mean).powi(k)).sum()) / count;
        let sq = moment(2).sqrt();
        if sq.is_nan() || sq <= 0.0 {
            return Err(Error::invalid(
                "the map is flat: the ISO 25178 parameters are undefined".to_string(),
            ));
        }
        let sa = rows_sum(z, w, |_, row| row.iter().map(|v| (v - mean).abs()).sum()) / count;
        let (lo, hi) = z
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let (sp, sv) = (hi - mean, (lo - mean).abs());

        // Forward differences along x (W−1 per row) and y (H−1 per column).
        let gx = if w > 1 {
            rows_sum(z, w, |_, row| {
                row.windows(2).map(|p| ((p[1] - p[0]) / dx).powi(2)).sum()
            }) / ((w - 1) * h) as f64
        } else {
            0.0
        };
        let gy = if h > 1 {
            rows_sum(&z[..(h - 1) * w], w, |r, row| {
                let next = &z[(r + 1) * w..][..w];
                row.iter()
                    .zip(next)
                    .map(|(a, b)| ((b - a) / dy).powi(2))
                    .sum()
            }) / ((h - 1) * w) as f64
        } else {
            0.0
        };

        // Each cell ABCD: ¼ Σ over its four corners of |e_x × e_y|, the two
        // triangulations (along AC and along BD) averaged.
        let sdr = if w > 1 && h > 1 {
            let area = rows_sum(&z[..(h - 1) * w], w, |r, row| {
                let next = &z[(r + 1) * w..][..w];
                let mut s = 0.0;
                for c in 0..w - 1 {
                    let (a, b, cc, d) = (row[c], row[c + 1], next[c + 1], next[c]);
                    let corner = |ex: f64, ey: f64| {
                        ((dy * ex).powi(2) + (dx * ey).powi(2) + (dx * dy).powi(2)).sqrt()
                    };
                    s += 0.25
                        * (corner(b - a, d - a)
                            + corner(b - a, cc - b)
                            + corner(cc - d, cc - b)
                            + corner(cc - d, d - a));
                }
                s
            });
            (area / ((w - 1) as f64 * dx * (h - 1) as f64 * dy) - 1.0) * 100.0
        } else {
            0.0
        };

        let (sal, str) = autocorrelation_lengths(z, w, h, [dx, dy], mean);
        Ok(ArealParameters {
            sa,
            sq,
            ssk: moment(3) / sq.powi(3),
            sku: moment(4) / sq.powi(4),
            sp,
            sv,
            sz: sp + sv,
            sdq: (gx + gy).sqrt(),
            sdr,
            sal,
            str,
        })
    }
}

/// Σ over rows of `f(row index, row)`, rows in parallel, summed in order.
fn rows_sum(z: &[f64], w: usize, f: impl Fn(usize, &[f64]) -> f64 + Sync) -> f64 {
    let parts: Vec<f64> = z
        .par_chunks(w)
        .enumerate()
        .map(|(r, row)| f(r, row))
        .collect();
    parts.iter().sum()
}

/// (Sal, Str) from the unbiased linear autocorrelation of `z − mean`.
fn autocorrelation_lengths(
    z: &[f64],
    w: usize,
    h: usize,
    [dx, dy]: [f64; 2],
    mean: f64,
) -> (Option<f64>, Option<f64>) {
    // Zero-padded to 2W × 2H, |FFT|², inverse: the linear correlation at
    // lags |τx| < W, |τy| < H, lag (kx, ky) at index (ky mod 2H, kx mod 2W).
    let (pw, ph) = (2 * w, 2 * h);
    let mut buf = vec![Complex32::default(); pw * ph];
    for r in 0..h {
        for c in 0..w {
            buf[r * pw + c].re = (z[r * w + c] - mean) as f32;
        }
    }
    fft_2d(&mut buf, pw, ph, FftDirection::Forward);
    buf.par_iter_mut()
        .for_each(|v| *v = Complex32::new(v.norm_sqr(), 0.0));
    fft_2d(&mut buf, pw, ph, FftDirection::Inverse);
    let zero = f64::from(buf[0].re) / (w * h) as f64;
    // f at integer lag (kx, ky), normalised; None outside the lags that overlap.
    let acf = |kx: isize, ky: isize| -> Option<f64> {
        let (ax, ay) = (kx.unsigned_abs(), ky.unsigned_abs());
        if ax >= w || ay >= h {
            return None;
        }
        let i = ky.rem_euclid(ph as isize) as usize * pw + kx.rem_euclid(pw as isize) as usize;
        Some(f64::from(buf[i].re) / ((w - ax) * (h - ay)) as f64 / zero)
    };
    // Bilinear in lag space at (u, v) points.
    let at = |u: f64, v: f64| -> Option<f64> {
        let (u0, v0) = (u.floor(), v.floor());
        let (fu, fv) = (u - u0, v - v0);
        let (i, j) = (u0 as isize, v0 as isize);
        Some(
            (1.0 - fv) * ((1.0 - fu) * acf(i, j)? + fu * acf(i + 1, j)?)
                + fv * ((1.0 - fu) * acf(i, j + 1)? + fu * acf(i + 1, j + 1)?),
        )
    };
    let decay: Vec<Option<f64>> = (0..RAYS)
        .into_par_iter()
        .map(|k| {
            let (s, c) = (std::f64::consts::PI * k as f64 / RAYS as f64).sin_cos();
            // A quarter lag a step along the axis the ray crosses faster, so
            // that a ray ends within 4·max(W, H) steps however uneven the
            // spacings are.
            let step = 0.25 / (c.abs() / dx).max(s.abs() / dy);
            let mut prev = (0.0, 1.0);
            for i in 1.. {
                let t = i as f64 * step;
                let f = at(t * c / dx, t * s / dy)?;
                if f <= ACF_THRESHOLD {
                    let (t0, f0) = prev;
                    return Some(t0 + (t - t0) * (f0 - ACF_THRESHOLD) / (f0 - f));
                }
                prev = (t, f);
            }
            None
        })
        .collect();
    let sal = decay.iter().flatten().copied().reduce(f64::min);
    let longest = decay.iter().copied().collect::<Option<Vec<f64>>>();
    let str = match (sal, longest) {
        (Some(sal), Some(all)) => all.into_iter().reduce(f64::max).map(|m| sal / m),
        _ => None,
    };
    (sal, str)
}

impl fmt::Display for ArealParameters {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let opt = |v: Option<f64>, unit: &str| {
            v.map_or(
                "undefined (no decay to 0.2 within the map)".to_string(),
                |v| format!("{v:.6}{unit}"),
            )
        };
        writeln!(
            f,
            "ISO 25178-2 areal parameters (about the mean height; level first):"
        )?;
        writeln!(f, "Sa          {:.6} µm   arithmetic mean height", self.sa)?;
        writeln!(f, "Sq          {:.6} µm   root mean square height", self.sq)?;
        writeln!(f, "Ssk         {:.6}      skewness", self.ssk)?;
        writeln!(f, "Sku         {:.6}      kurtosis", self.sku)?;
        writeln!(f, "Sp          {:.6} µm   maximum peak height", self.sp)?;
        writeln!(f, "Sv          {:.6} µm   maximum pit height", self.sv)?;
        writeln!(f, "Sz          {:.6} µm   maximum height", self.sz)?;
        writeln!(
            f,
            "Sdq         {:.6}      root mean square gradient (forward differences)",
            self.sdq
        )?;
        writeln!(
            f,
            "Sdr         {:.6} %    developed interfacial area ratio",
            self.sdr
        )?;
        writeln!(
            f,
            "Sal         {}   autocorrelation length (s = 0.2)",
            opt(self.sal, " µm")
        )?;
        write!(
            f,
            "Str         {}   texture aspect ratio (s = 0.2)",
            opt(self.str, "")
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn tilted_plane_has_the_closed_form_slope_and_area() {
        // z = a x + b y: every forward difference is a, b; every cell is a
        // flat parallelogram of area √(1 + a² + b²) times its projection.
        let (a, b) = (0.3, -0.4);
        let m = Measurement::from_fn(20, 15, [0.5, 0.8], |x, y| a * x + b * y).unwrap();
        let p = m.areal_parameters().unwrap();
        assert!((p.sdq - (a * a + b * b).sqrt()).abs() < 1e-12, "{}", p.sdq);
        let sdr = ((1.0 + a * a + b * b).sqrt() - 1.0) * 100.0;
        assert!((p.sdr - sdr).abs() < 1e-10, "{} vs {sdr}", p.sdr);
        assert!(
            p.ssk.abs() < 1e-9,
            "a plane's heights are symmetric: {}",
            p.ssk
        );
        assert!((p.sz - (p.sp + p.sv)).abs() < 1e-15);
    }

    #[test]
    fn sinusoid_heights_match_their_moments() {
        // z = A sin(2πx/P) over whole periods of 16 samples: Sq = A/√2,
        // Ssk = 0, Sku = 3/2, Sp = Sv = A (a sample at the crest).
        let amp = 0.25;
        let m = Measurement::from_fn(64, 8, [1.0, 1.0], |x, _| amp * (2.0 * PI * x / 16.0).sin())
            .unwrap();
        let p = m.areal_parameters().unwrap();
        let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol;
        assert!(close(p.sq, amp / 2f64.sqrt(), 1e-12), "{}", p.sq);
        // Sampled: mean over k of |sin(πk/8)| = cot(π/16)/8, 1.3% below 2/π.
        assert!(
            close(p.sa, amp / (PI / 16.0).tan() / 8.0, 1e-12),
            "{}",
            p.sa
        );
        assert!(
            close(p.ssk, 0.0, 1e-9) && close(p.sku, 1.5, 1e-9),
            "{} {}",
            p.ssk,
            p.sku
        );
        assert!(close(p.sp, amp, 1e-12) && close(p.sv, amp, 1e-12));
    }

    #[test]
    fn autocorrelation_length_of_a_sinusoid_and_an_anisotropic_cosine() {
        // z = cos(2πx/P) + (tiny y ripple): f(τx, 0) = cos(2πτx/P), which
        // falls to 0.2 at τ = P·acos(0.2)/(2π); along y it never decays.
        let period = 20.0;
        let m = Measurement::from_fn(200, 60, [1.0, 1.0], |x, y| {
            (2.0 * PI * x / period).cos() + 1e-3 * (y * 0.37).sin()
        })
        .unwrap();
        let p = m.areal_parameters().unwrap();
        let want = period * 0.2f64.acos() / (2.0 * PI);
        let sal = p.sal.unwrap();
        assert!((sal - want).abs() < 0.02 * want, "Sal {sal} vs {want}");
        assert_eq!(p.str, None, "no decay along y: Str is undetermined");
        // Isotropic cos(x)cos(y) products decay along both axes; Str ≤ 1.
        let m = Measurement::from_fn(120, 120, [1.0, 1.0], |x, y| {
            (2.0 * PI * x / 30.0).cos() * (2.0 * PI * y / 30.0).cos()
        })
        .unwrap();
        let p = m.areal_parameters().unwrap();
        let s = p.str.unwrap();
        assert!(s > 0.0 && s <= 1.0, "Str {s}");
        let flat = Measurement::from_fn(3, 3, [1.0, 1.0], |_, _| 2.0).unwrap();
        assert!(flat.areal_parameters().is_err());
        // The same cosine along y, on points 1e6 times farther apart along x
        // (each ray stepped by the finer spacing ran 10⁹ steps).
        let m = Measurement::from_fn(60, 200, [1e6, 1.0], |x, y| {
            (2.0 * PI * y / period).cos() + 1e-3 * (x * 0.37e-6).sin()
        })
        .unwrap();
        let sal = m.areal_parameters().unwrap().sal.unwrap();
        assert!((sal - want).abs() < 0.02 * want, "Sal {sal} vs {want}");
        // Past 8192² points the padded transform (8 GB at 16384²) is refused.
        let big = Measurement::new(8193, 8192, [1.0; 2], vec![0.0; 8193 * 8192]).unwrap();
        let err = big.areal_parameters().unwrap_err().to_string();
        assert!(err.contains("too large for its autocorrelation"), "{err}");
    }
}
