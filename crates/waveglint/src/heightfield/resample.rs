//! Resampling a measurement onto square texels by bicubic interpolation.

use rayon::prelude::*;

use super::io::MAX_TEXELS;
use super::{catmull_rom_weights, Measurement};
use crate::error::{Error, Result};

impl Measurement {
    /// The measurement resampled onto a square grid of `texel` µm by the
    /// Catmull-Rom bicubic that [`super::Heightfield::bicubic`] uses, but
    /// not periodic: past the edges the samples are extended linearly
    /// (z₋₁ = 2z₀ − z₁), so that the interpolant reproduces any quadratic
    /// inside and any plane up to the edges. The new grid starts at the same
    /// first point and has as many points as fit within the old one's span:
    /// `⌊(n−1)·d/texel⌋ + 1` along each axis. Fails while any point is
    /// invalid (fill first), or if the new grid would be absurdly large.
    pub fn resample(&self, texel: f64) -> Result<Measurement> {
        super::check_texel("texel size", texel)?;
        let n = self.invalid_count();
        if n > 0 {
            return Err(Error::invalid(format!(
                "{n} points are invalid; fill them before resampling"
            )));
        }
        let (w, h) = (self.width(), self.height());
        let [dx, dy] = self.spacing();
        // Counts in f64 first: a tiny texel must fail here, not overflow.
        let count = |len: usize, d: f64| ((len - 1) as f64 * d / texel + 1e-9).floor() + 1.0;
        let (cw, ch) = (count(w, dx), count(h, dy));
        if cw * ch > MAX_TEXELS as f64 {
            return Err(Error::invalid(format!(
                "resampling to {texel} µm texels would make {cw} x {ch} points; at most \
                 {MAX_TEXELS} are supported"
            )));
        }
        let (nw, nh) = (cw as usize, ch as usize);

        // Along x for every row, then along y for every new column.
        let step_x = texel / dx;
        let mut rows = vec![0.0; nw * h];
        rows.par_chunks_mut(nw)
            .zip(self.data().par_chunks(w))
            .for_each(|(out, src)| {
                for (j, o) in out.iter_mut().enumerate() {
                    *o = interpolate(|k| src[k], w, j as f64 * step_x);
                }
            });
        let step_y = texel / dy;
        let mut data = vec![0.0; nw * nh];
        data.par_chunks_mut(nw).enumerate().for_each(|(j, out)| {
            let v = j as f64 * step_y;
            for (c, o) in out.iter_mut().enumerate() {
                *o = interpolate(|k| rows[k * nw + c], h, v);
            }
        });
        Ok(Measurement::new(nw, nh, [texel; 2], data)?.with_origin(self.origin()))
    }
}

/// The Catmull-Rom interpolant of samples `s(0) … s(n−1)` at position `u`
/// ∈ [0, n−1], the samples extended linearly past both ends.
fn interpolate(s: impl Fn(usize) -> f64, n: usize, u: f64) -> f64 {
    if n == 1 {
        return s(0);
    }
    let k = (u.floor() as usize).min(n - 2);
    let weights = catmull_rom_weights(u - k as f64);
    let at = |i: isize| -> f64 {
        if i < 0 {
            2.0 * s(0) - s(1)
        } else if i as usize >= n {
            2.0 * s(n - 1) - s(n - 2)
        } else {
            s(i as usize)
        }
    };
    (0..4)
        .map(|i| weights[i] * at(k as isize - 1 + i as isize))
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadratics_inside_and_planes_to_the_edges_are_exact() {
        let quad =
            |x: f64, y: f64| 0.3 + 0.1 * x - 0.2 * y + 0.02 * x * x - 0.03 * x * y + 0.01 * y * y;
        let m = Measurement::from_fn(30, 20, [0.5, 0.8], quad)
            .unwrap()
            .with_origin([7.0, 1.0]);
        let r = m.resample(0.3).unwrap();
        assert_eq!((r.width(), r.height()), (49, 51)); // ⌊29·0.5/0.3⌋+1, ⌊19·0.8/0.3⌋+1
        assert_eq!((r.spacing(), r.origin()), ([0.3, 0.3], [7.0, 1.0]));
        for (i, z) in r.data().iter().enumerate() {
            let (c, row) = (i % 49, i / 49);
            let (x, y) = (c as f64 * 0.3, row as f64 * 0.3);
            // One source interval from each edge the linear extension holds.
            let inside = (0.5..=28.0 * 0.5).contains(&x) && (0.8..=18.0 * 0.8).contains(&y);
            if inside {
                assert!(
                    (z - quad(x, y)).abs() < 1e-12,
                    "({x},{y}): {z} vs {}",
                    quad(x, y)
                );
            }
        }
        let plane = |x: f64, y: f64| 1.0 + 0.4 * x - 0.7 * y;
        let r = Measurement::from_fn(9, 7, [1.0, 0.6], plane)
            .unwrap()
            .resample(0.45)
            .unwrap();
        for (i, z) in r.data().iter().enumerate() {
            let (x, y) = ((i % r.width()) as f64 * 0.45, (i / r.width()) as f64 * 0.45);
            assert!((z - plane(x, y)).abs() < 1e-12, "({x},{y})");
        }
    }

    #[test]
    fn same_texel_is_the_identity_and_bad_input_fails() {
        let m = Measurement::from_fn(11, 6, [0.25, 0.25], |x, y| (3.0 * x).sin() + y * y).unwrap();
        let r = m.resample(0.25).unwrap();
        assert_eq!((r.width(), r.height()), (11, 6));
        for (a, b) in r.data().iter().zip(m.data()) {
            assert!((a - b).abs() < 1e-12);
        }
        assert!(m
            .resample(1e-5)
            .unwrap_err()
            .to_string()
            .contains("at most"));
        assert!(m
            .resample(1e-9)
            .unwrap_err()
            .to_string()
            .contains("not within 1e-6 to 1e6 µm"));
        assert!(m.resample(0.0).is_err());
        let holes = Measurement::new(2, 1, [1.0, 1.0], vec![f64::NAN, 1.0]).unwrap();
        assert!(holes
            .resample(0.5)
            .unwrap_err()
            .to_string()
            .contains("fill"));
    }
}
