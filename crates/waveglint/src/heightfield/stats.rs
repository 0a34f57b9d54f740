//! Summary statistics of a heightfield: heights and slopes.

use std::fmt;

use rayon::prelude::*;

use super::Heightfield;

/// Height and slope statistics of a heightfield. Heights are in µm; slopes
/// are dimensionless (µm per µm), taken by periodic central differences as
/// everywhere else in the library (docs/physics.md, "Units and axes").
#[derive(Clone, Debug)]
pub struct HeightfieldStats {
    /// Number of columns (along x).
    pub width: usize,
    /// Number of rows (along y).
    pub height: usize,
    /// Texel side length in µm.
    pub texel: f64,
    /// Lowest height in µm.
    pub min: f64,
    /// Highest height in µm.
    pub max: f64,
    /// Mean height in µm.
    pub mean: f64,
    /// Root-mean-square height about the mean, in µm.
    pub rms_height: f64,
    /// Root-mean-square slope along x and along y: `sqrt(mean(H'x²))`,
    /// `sqrt(mean(H'y²))`.
    pub rms_slope: [f64; 2],
    /// Root-mean-square gradient magnitude, `sqrt(mean(|∇H|²))`.
    pub rms_gradient: f64,
    /// Largest gradient magnitude `|∇H|` over all texels.
    pub max_slope: f64,
}

/// Per-row sums, combined in a fixed order so that the result does not depend
/// on how rayon splits the work.
#[derive(Clone, Copy)]
struct RowSums {
    min: f64,
    max: f64,
    sum: f64,
    sum_sx2: f64,
    sum_sy2: f64,
    max_grad2: f64,
}

impl Heightfield {
    /// Computes the height and slope statistics of the whole grid.
    #[must_use]
    pub fn stats(&self) -> HeightfieldStats {
        let (w, h) = (self.width, self.height);
        let data = &self.data;
        let inv = 0.5 / self.texel;
        let rows: Vec<RowSums> = (0..h)
            .into_par_iter()
            .map(|r| {
                let row = &data[r * w..(r + 1) * w];
                let up = &data[((r + h - 1) % h) * w..][..w];
                let down = &data[((r + 1) % h) * w..][..w];
                let mut s = RowSums {
                    min: f64::INFINITY,
                    max: f64::NEG_INFINITY,
                    sum: 0.0,
                    sum_sx2: 0.0,
                    sum_sy2: 0.0,
                    max_grad2: 0.0,
                };
                for c in 0..w {
                    let v = f64::from(row[c]);
                    s.min = s.min.min(v);
                    s.max = s.max.max(v);
                    s.sum += v;
                    let left = f64::from(row[(c + w - 1) % w]);
                    let right = f64::from(row[(c + 1) % w]);
                    let sx = (right - left) * inv;
                    let sy = (f64::from(down[c]) - f64::from(up[c])) * inv;
                    s.sum_sx2 += sx * sx;
                    s.sum_sy2 += sy * sy;
                    s.max_grad2 = s.max_grad2.max(sx * sx + sy * sy);
                }
                s
            })
            .collect();

        let n = (w * h) as f64;
        let mut min = f64::INFINITY;
        let mut max = f64::NEG_INFINITY;
        let (mut sum, mut sum_sx2, mut sum_sy2, mut max_grad2) = (0.0, 0.0, 0.0, 0.0);
        for s in &rows {
            min = min.min(s.min);
            max = max.max(s.max);
            sum += s.sum;
            sum_sx2 += s.sum_sx2;
            sum_sy2 += s.sum_sy2;
            max_grad2 = f64::max(max_grad2, s.max_grad2);
        }
        let mean = sum / n;

        // A second pass about the mean: exact where sum-of-squares would cancel.
        let sum_d2: f64 = data
            .par_chunks(w)
            .map(|row| {
                row.iter()
                    .map(|&v| (f64::from(v) - mean).powi(2))
                    .sum::<f64>()
            })
            .collect::<Vec<f64>>()
            .iter()
            .sum();

        let rms_slope = [(sum_sx2 / n).sqrt(), (sum_sy2 / n).sqrt()];
        HeightfieldStats {
            width: w,
            height: h,
            texel: self.texel,
            min,
            max,
            mean,
            rms_height: (sum_d2 / n).sqrt(),
            rms_slope,
            rms_gradient: ((sum_sx2 + sum_sy2) / n).sqrt(),
            max_slope: max_grad2.sqrt(),
        }
    }
}

impl fmt::Display for HeightfieldStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "size        {} x {} texels of {} µm ({} x {} µm)",
            self.width,
            self.height,
            self.texel,
            self.width as f64 * self.texel,
            self.height as f64 * self.texel
        )?;
        writeln!(
            f,
            "height      min {:.6} µm, max {:.6} µm, mean {:.6} µm",
            self.min, self.max, self.mean
        )?;
        writeln!(f, "rms height  {:.6} µm", self.rms_height)?;
        writeln!(
            f,
            "rms slope   x {:.6}, y {:.6}, gradient {:.6}",
            self.rms_slope[0], self.rms_slope[1], self.rms_gradient
        )?;
        write!(f, "max slope   {:.6}", self.max_slope)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1e-12)
    }

    /// H = a sin(2πx/Px) + b cos(2πy/Py) sampled at texel centres, with the
    /// periods whole numbers of texels. With x = (c + ½)l and Px = 16 l:
    /// - heights: mean 0, rms sqrt(a²/2 + b²/2) (the cross term averages out);
    ///   max over c of sin(2π(c+½)/16) is sin(7π/16), max over r of
    ///   cos(2π(r+½)/8) is cos(π/8);
    /// - central difference along x: a sin(2π/Px·l)/l · cos(2π(c+½)/16), so
    ///   rms a sin(π/8)/(l√2) and max a sin(π/8) cos(π/16)/l; along y with
    ///   Py = 8 l: b sin(π/4)/l · sin(2π(r+½)/8), rms b sin(π/4)/(l√2), max
    ///   b sin(π/4) cos(π/8)/l.
    #[test]
    fn sinusoid_statistics_match_hand_derivation() {
        let (a, b, l) = (0.3, 0.2, 0.5);
        let (px, py) = (16.0 * l, 8.0 * l);
        let hf = Heightfield::from_fn(32, 24, l, |x, y| {
            a * (2.0 * PI * x / px).sin() + b * (2.0 * PI * y / py).cos()
        })
        .unwrap();
        let s = hf.stats();
        assert_eq!((s.width, s.height, s.texel), (32, 24, l));
        assert!(s.mean.abs() < 1e-7, "mean {}", s.mean);
        let rms = (a * a / 2.0 + b * b / 2.0).sqrt();
        assert!(
            close(s.rms_height, rms, 1e-6),
            "rms {} vs {rms}",
            s.rms_height
        );
        let max = a * (7.0 * PI / 16.0).sin() + b * (PI / 8.0).cos();
        assert!(close(s.max, max, 1e-6), "max {} vs {max}", s.max);
        assert!(close(s.min, -max, 1e-6), "min {} vs {}", s.min, -max);

        let sx = a * (PI / 8.0).sin() / (l * 2f64.sqrt());
        let sy = b * (PI / 4.0).sin() / (l * 2f64.sqrt());
        assert!(
            close(s.rms_slope[0], sx, 1e-5),
            "{} vs {sx}",
            s.rms_slope[0]
        );
        assert!(
            close(s.rms_slope[1], sy, 1e-5),
            "{} vs {sy}",
            s.rms_slope[1]
        );
        let g = (sx * sx + sy * sy).sqrt();
        assert!(close(s.rms_gradient, g, 1e-5), "{} vs {g}", s.rms_gradient);
        let mx = a * (PI / 8.0).sin() * (PI / 16.0).cos() / l;
        let my = b * (PI / 4.0).sin() * (PI / 8.0).cos() / l;
        let m = (mx * mx + my * my).sqrt();
        assert!(close(s.max_slope, m, 1e-5), "{} vs {m}", s.max_slope);
    }

    #[test]
    fn flat_field_has_zero_spread_and_display_names_units() {
        let hf = Heightfield::new(3, 2, 1.0, vec![0.25; 6]).unwrap();
        let s = hf.stats();
        assert_eq!((s.min, s.max, s.mean), (0.25, 0.25, 0.25));
        assert_eq!(s.rms_height, 0.0);
        assert_eq!(s.rms_slope, [0.0, 0.0]);
        assert_eq!(s.max_slope, 0.0);
        let text = s.to_string();
        assert!(text.contains("3 x 2 texels"), "{text}");
        assert!(text.contains("µm"), "{text}");
        assert_eq!(text.lines().count(), 5, "{text}");
    }
}
