//! Making a measurement tile: mirrored tiling or a blend window
//! (docs/measured-surfaces.md, "Periodizing", measures what each does to a
//! lobe at the seam).

use super::Measurement;
use crate::error::{Error, Result};

/// How [`Measurement::periodize`] makes a map tile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Periodize {
    /// The map beside its mirror images in x, in y and in both: 2W × 2H
    /// points whose heights are continuous across every seam (slopes flip
    /// sign there).
    Mirror,
    /// The last `width` µm along each axis cross-faded into the first: the
    /// result is `width` shorter along each axis, and its heights and slopes
    /// are continuous across the wrap-around.
    Blend {
        /// Width of the blend window in µm.
        width: f64,
    },
}

impl Measurement {
    /// A periodic version of the measurement, to be tiled (see
    /// [`Periodize`]).
    ///
    /// The blend takes, over the first `b = round(width/d)` points of each
    /// axis, `m + (t·(z(c) − m) + (1−t)·(z(c + N − b) − m)) / √(t² + (1−t)²)`
    /// with `t = ½ − ½ cos(π (c + ½)/b)` rising from 0 to 1 and m the mean
    /// height, and keeps points b … N − b − 1 as they are: point N − b − 1
    /// is followed, on wrapping, by (nearly) point N − b, its neighbour in
    /// the map. Dividing by √(t² + (1−t)²) keeps the rms height of two
    /// uncorrelated signals, which a plain cross-fade would lower by up to
    /// √2 in the middle of the window (a smoother, brighter band there).
    /// Fails while any point is invalid (fill first), and on a window not
    /// shorter than the map.
    pub fn periodize(&self, how: Periodize) -> Result<Measurement> {
        let n = self.invalid_count();
        if n > 0 {
            return Err(Error::invalid(format!(
                "{n} points are invalid; fill them before periodizing"
            )));
        }
        let (w, h) = (self.width(), self.height());
        let z = self.data();
        let (data, nw, nh) = match how {
            Periodize::Mirror => {
                let max = super::io::MAX_TEXELS;
                if 4 * w * h > max {
                    return Err(Error::invalid(format!(
                        "mirroring a {w}x{h} map makes {}x{} points, more than the {max} \
                         a map may have",
                        2 * w,
                        2 * h
                    )));
                }
                let mirror = |k: usize, n: usize| if k < n { k } else { 2 * n - 1 - k };
                let mut data = Vec::with_capacity(4 * w * h);
                for r in 0..2 * h {
                    let row = &z[mirror(r, h) * w..][..w];
                    data.extend((0..2 * w).map(|c| row[mirror(c, w)]));
                }
                (data, 2 * w, 2 * h)
            }
            Periodize::Blend { width } => {
                let [dx, dy] = self.spacing();
                let points = |d: f64, n: usize, axis: &str| -> Result<usize> {
                    let b = (width / d).round();
                    if width.is_finite() && b >= 1.0 && b < n as f64 {
                        Ok(b as usize)
                    } else {
                        Err(Error::invalid(format!(
                            "a blend window of {width} µm is {b} points along {axis}; expected \
                             1 to {} (the map is {n} points of {d} µm)",
                            n.saturating_sub(1)
                        )))
                    }
                };
                let (bx, by) = (points(dx, w, "x")?, points(dy, h, "y")?);
                let mean = z.iter().sum::<f64>() / z.len() as f64;
                let (nw, nh) = (w - bx, h - by);
                // Along x within each row, then along y within each column.
                let mut rows = Vec::with_capacity(nw * h);
                for r in 0..h {
                    let row = &z[r * w..][..w];
                    rows.extend((0..nw).map(|c| blend(|k| row[k], c, w, bx, mean)));
                }
                let mut data = vec![0.0; nw * nh];
                for c in 0..nw {
                    for r in 0..nh {
                        data[r * nw + c] = blend(|k| rows[k * nw + c], r, h, by, mean);
                    }
                }
                (data, nw, nh)
            }
        };
        Ok(Measurement::new(nw, nh, self.spacing(), data)?.with_origin(self.origin()))
    }
}

/// Point `k` of the blended line of `n` samples `s` with a window of `b`.
fn blend(s: impl Fn(usize) -> f64, k: usize, n: usize, b: usize, mean: f64) -> f64 {
    if k >= b {
        return s(k);
    }
    let t = 0.5 - 0.5 * (std::f64::consts::PI * (k as f64 + 0.5) / b as f64).cos();
    let u = 1.0 - t;
    mean + (t * (s(k) - mean) + u * (s(k + n - b) - mean)) / (t * t + u * u).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heightfield::Isotropic;

    /// A non-tiling map: a rough field cut from a larger one, plus a ramp.
    fn map() -> Measurement {
        let hf = Isotropic {
            rms_height: 0.2,
            correlation: 4.0,
        }
        .generate(256, 256, 1.0, 5)
        .unwrap();
        Measurement::from_heightfield(&hf)
            .crop(10, 20, 200, 150)
            .unwrap()
    }

    /// rms of z(c+1) − z(c) over the wrap-around (c = N−1) and inside, along x.
    fn wrap_and_inside(m: &Measurement) -> (f64, f64) {
        let (w, h) = (m.width(), m.height());
        let z = m.data();
        let (mut wrap, mut inside) = (0.0, 0.0);
        for r in 0..h {
            wrap += (z[r * w] - z[r * w + w - 1]).powi(2);
            for c in 0..w - 1 {
                inside += (z[r * w + c + 1] - z[r * w + c]).powi(2);
            }
        }
        (
            (wrap / h as f64).sqrt(),
            (inside / (h * (w - 1)) as f64).sqrt(),
        )
    }

    #[test]
    fn mirror_is_continuous_across_every_seam() {
        let m = map();
        let p = m.periodize(Periodize::Mirror).unwrap();
        assert_eq!((p.width(), p.height()), (400, 300));
        let z = p.data();
        for r in 0..300 {
            assert_eq!(z[r * 400 + 199], z[r * 400 + 200]);
            assert_eq!(z[r * 400 + 399], z[r * 400]);
        }
        for c in 0..400 {
            assert_eq!(z[149 * 400 + c], z[150 * 400 + c]);
            assert_eq!(z[299 * 400 + c], z[c]);
        }
        assert_eq!(z[5 * 400 + 7], m.data()[5 * 200 + 7]);
    }

    /// A mirror past the size limit is refused before it is built (a
    /// 12000² map grew to 24000², 4.6 GB).
    #[test]
    fn a_mirror_past_the_size_limit_is_refused() {
        let big = Measurement::new(8193, 8192, [1.0; 2], vec![0.0; 8193 * 8192]).unwrap();
        let err = big.periodize(Periodize::Mirror).unwrap_err().to_string();
        assert!(err.contains("makes 16386x16384 points"), "{err}");
    }

    #[test]
    fn blend_closes_the_seam_and_keeps_the_rms_height() {
        let m = map();
        let (raw_wrap, raw_inside) = wrap_and_inside(&m);
        assert!(raw_wrap > 3.0 * raw_inside, "{raw_wrap} vs {raw_inside}");
        let p = m.periodize(Periodize::Blend { width: 40.0 }).unwrap();
        assert_eq!((p.width(), p.height()), (160, 110));
        let (wrap, inside) = wrap_and_inside(&p);
        assert!(wrap < 1.3 * inside, "wrap {wrap} vs inside {inside}");
        // rms height of the blended columns against the kept ones.
        let rms = |cols: std::ops::Range<usize>| {
            let (mut s, mut n) = (0.0, 0.0);
            for r in 0..p.height() {
                for c in cols.clone() {
                    s += p.data()[r * 160 + c].powi(2);
                    n += 1.0;
                }
            }
            (s / n).sqrt()
        };
        let (window, kept) = (rms(10..30), rms(40..160));
        assert!((window / kept - 1.0).abs() < 0.15, "{window} vs {kept}");
        let e = m.periodize(Periodize::Blend { width: 500.0 }).unwrap_err();
        assert!(e.to_string().contains("blend window"), "{e}");
    }
}
