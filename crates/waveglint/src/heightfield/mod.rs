//! Heightfields: periodic grids of heights in µm (docs/physics.md, "Units
//! and axes").

pub(crate) mod curvature;
mod fill;
mod fill_multigrid;
mod generate;
mod io;
mod level;
mod measured_like;
mod measurement;
mod metrology;
mod named;
mod periodize;
mod preview;
mod resample;
mod shared;
pub(crate) mod slopes;
mod stats;

pub use generate::{Brushed, Isotropic, Scratched, Tile, MAX_SIDE};
pub use io::HeightfieldFormat;
pub use level::MAX_LEVEL_ORDER;
pub use measured_like::{MeasuredLike, MAX_HOLES};
pub use measurement::Measurement;
pub use metrology::{ArealParameters, ACF_THRESHOLD};
pub use named::{generate_named, generator_parameters, GENERATORS};
pub use periodize::Periodize;
pub(crate) use preview::viridis;
pub use preview::write_preview_png;
pub use shared::HeightfieldRef;
pub use stats::HeightfieldStats;

use crate::error::{Error, Result, Shown};

/// The texel sizes (and a measurement's point spacings) accepted, in µm:
/// from 1 pm to 1 m. Beyond them the optics' products of lengths overflow
/// or underflow, and no surface of interest lies there.
pub const TEXEL_RANGE: std::ops::RangeInclusive<f64> = 1e-6..=1e6;

/// `Ok` if the length `value` (µm), named `what` in the error ("texel
/// size", "point spacing"), is within [`TEXEL_RANGE`].
pub(crate) fn check_texel(what: &str, value: f64) -> Result<()> {
    if TEXEL_RANGE.contains(&value) {
        Ok(())
    } else {
        Err(Error::invalid(format!(
            "{what} {} µm is not within {:e} to {:e} µm",
            Shown(value),
            TEXEL_RANGE.start(),
            TEXEL_RANGE.end()
        )))
    }
}

/// The largest height magnitude accepted, in µm (1 m, as the largest
/// texel). Heights of ±3·10³⁸ (float32's limit) passed the finiteness check
/// and turned the statistics and the BRDF into inf and NaN.
pub const MAX_HEIGHT: f64 = 1e6;

/// `Ok` if every height of a row-major grid `width` wide is finite and
/// within ±[`MAX_HEIGHT`]; else the first that is not, by row and column.
fn check_heights(width: usize, data: &[f32]) -> Result<()> {
    match data.iter().position(|h| !(h.is_finite() && f64::from(h.abs()) <= MAX_HEIGHT)) {
        None => Ok(()),
        Some(i) => Err(Error::invalid(format!(
            "height at row {}, column {} is {:e} µm; heights must be finite and within ±{MAX_HEIGHT:e} µm",
            i / width,
            i % width,
            data[i]
        ))),
    }
}

/// A periodic grid of heights `H[row][col]` in µm with square texels of side
/// `texel` µm. Texel (r, c) has its centre at `((c + 0.5) l, (r + 0.5) l)`;
/// x runs along columns, y along rows, and the grid tiles the plane.
#[derive(Clone, Debug, PartialEq)]
pub struct Heightfield {
    width: usize,
    height: usize,
    texel: f64,
    data: Vec<f32>,
}

impl Heightfield {
    /// A heightfield of `width` columns by `height` rows from row-major heights
    /// in µm. Fails on an empty grid, a length mismatch, a height that is not
    /// finite or past ±[`MAX_HEIGHT`], or a texel size outside [`TEXEL_RANGE`].
    pub fn new(width: usize, height: usize, texel: f64, data: Vec<f32>) -> Result<Self> {
        if width == 0 || height == 0 {
            return Err(Error::invalid(format!(
                "heightfield size {width}x{height} is empty; expected at least 1x1"
            )));
        }
        if data.len() != width * height {
            return Err(Error::invalid(format!(
                "heightfield of {width}x{height} needs {} heights, got {}",
                width * height,
                data.len()
            )));
        }
        check_texel("texel size", texel)?;
        check_heights(width, &data)?;
        Ok(Self {
            width,
            height,
            texel,
            data,
        })
    }

    /// A heightfield of zeros.
    pub fn flat(width: usize, height: usize, texel: f64) -> Result<Self> {
        Self::new(width, height, texel, vec![0.0; width * height])
    }

    /// A heightfield whose height at texel centre (x, y) µm is `f(x, y)`.
    pub fn from_fn(
        width: usize,
        height: usize,
        texel: f64,
        f: impl Fn(f64, f64) -> f64,
    ) -> Result<Self> {
        let mut data = Vec::with_capacity(width * height);
        for r in 0..height {
            for c in 0..width {
                data.push(f((c as f64 + 0.5) * texel, (r as f64 + 0.5) * texel) as f32);
            }
        }
        Self::new(width, height, texel, data)
    }

    /// Number of columns (along x).
    #[must_use]
    pub fn width(&self) -> usize {
        self.width
    }
    /// Number of rows (along y).
    #[must_use]
    pub fn height(&self) -> usize {
        self.height
    }
    /// Texel side length l in µm.
    #[must_use]
    pub fn texel(&self) -> f64 {
        self.texel
    }
    /// The same heights with another texel size.
    pub fn with_texel(mut self, texel: f64) -> Result<Self> {
        check_texel("texel size", texel)?;
        self.texel = texel;
        Ok(self)
    }
    /// Heights multiplied by `scale`.
    pub fn scaled(mut self, scale: f64) -> Result<Self> {
        if !scale.is_finite() {
            return Err(Error::invalid(format!(
                "vertical scale {scale} is not a finite number"
            )));
        }
        for h in &mut self.data {
            *h = (*h as f64 * scale) as f32;
        }
        check_heights(self.width, &self.data)?;
        Ok(self)
    }
    /// Physical extent (width·l, height·l) in µm: the period of the tiling.
    #[must_use]
    pub fn extent(&self) -> [f64; 2] {
        [
            self.width as f64 * self.texel,
            self.height as f64 * self.texel,
        ]
    }
    /// The middle of the tile, (width·l/2, height·l/2) in µm: where a
    /// coherence area sits when no x_c is given.
    #[must_use]
    pub fn middle(&self) -> [f64; 2] {
        let [ex, ey] = self.extent();
        [0.5 * ex, 0.5 * ey]
    }
    /// Row-major heights in µm.
    #[must_use]
    pub fn data(&self) -> &[f32] {
        &self.data
    }
    /// The centre (x, y) µm of the lowest texel: on the deepest scratch or pit.
    #[must_use]
    pub fn lowest_point(&self) -> [f64; 2] {
        let k = self
            .data
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .map_or(0, |(k, _)| k);
        [
            ((k % self.width) as f64 + 0.5) * self.texel,
            ((k / self.width) as f64 + 0.5) * self.texel,
        ]
    }

    /// Height of texel (r, c), both taken modulo the grid (periodic).
    #[inline]
    #[must_use]
    pub fn at(&self, r: isize, c: isize) -> f32 {
        let r = r.rem_euclid(self.height as isize) as usize;
        let c = c.rem_euclid(self.width as isize) as usize;
        self.data[r * self.width + c]
    }
    /// Height at an arbitrary point (x, y) µm by periodic Catmull-Rom bicubic
    /// interpolation between texel centres. It passes through every texel's
    /// height and its derivative there is the central-difference slope.
    #[must_use]
    pub fn bicubic(&self, x: f64, y: f64) -> f64 {
        let u = x / self.texel - 0.5;
        let v = y / self.texel - 0.5;
        let c0 = u.floor();
        let r0 = v.floor();
        let wu = catmull_rom_weights(u - c0);
        let wv = catmull_rom_weights(v - r0);
        let (c0, r0) = (c0 as isize, r0 as isize);
        let mut sum = 0.0;
        for (j, wy) in wv.iter().enumerate() {
            let mut row = 0.0;
            for (i, wx) in wu.iter().enumerate() {
                row += wx * self.at(r0 - 1 + j as isize, c0 - 1 + i as isize) as f64;
            }
            sum += wy * row;
        }
        sum
    }

    /// The bicubic interpolant resampled at n×n sub-texels per texel: a grid of
    /// `n·width × n·height` texels of side `l/n` covering the same period
    /// (paper Fig. 7, finer Gabor kernels). `n = 1` returns a copy. Refused
    /// before allocating when the result would exceed the 2²⁸ texels a
    /// heightfield file may hold.
    pub fn subdivided(&self, n: usize) -> Result<Self> {
        if n == 0 || n > 16 {
            return Err(Error::invalid(format!(
                "subdivision {n} is out of range; expected 1 to 16 kernels per texel side"
            )));
        }
        let (w, h) = (self.width * n, self.height * n);
        if w.checked_mul(h).is_none_or(|t| t > io::MAX_TEXELS) {
            return Err(Error::invalid(format!(
                "{n}×{n} kernels a texel of a {}×{} heightfield would be {w}×{h} kernels; at most {} are supported",
                self.width,
                self.height,
                io::MAX_TEXELS
            )));
        }
        if n == 1 {
            return Ok(self.clone());
        }
        use rayon::prelude::*;
        let step = self.texel / n as f64;
        let mut data = vec![0f32; w * h];
        data.par_chunks_mut(w).enumerate().for_each(|(r, row)| {
            let y = (r as f64 + 0.5) * step;
            for (c, v) in row.iter_mut().enumerate() {
                *v = self.bicubic((c as f64 + 0.5) * step, y) as f32;
            }
        });
        Self::new(w, h, step, data)
    }

    /// Height and gradient (∂H/∂x, ∂H/∂y) of the same bicubic interpolant at (x, y) µm.
    #[must_use]
    pub fn bicubic_with_gradient(&self, x: f64, y: f64) -> (f64, [f64; 2]) {
        let u = x / self.texel - 0.5;
        let v = y / self.texel - 0.5;
        let (c0, r0) = (u.floor(), v.floor());
        let (wu, du) = (catmull_rom_weights(u - c0), catmull_rom_derivatives(u - c0));
        let (wv, dv) = (catmull_rom_weights(v - r0), catmull_rom_derivatives(v - r0));
        let (c0, r0) = (c0 as isize, r0 as isize);
        let (mut h, mut hx, mut hy) = (0.0, 0.0, 0.0);
        for j in 0..4 {
            let (mut row, mut drow) = (0.0, 0.0);
            for i in 0..4 {
                let s = self.at(r0 - 1 + j as isize, c0 - 1 + i as isize) as f64;
                row += wu[i] * s;
                drow += du[i] * s;
            }
            h += wv[j] * row;
            hx += wv[j] * drow;
            hy += dv[j] * row;
        }
        (h, [hx / self.texel, hy / self.texel])
    }
}

/// Derivatives with respect to `t` of [`catmull_rom_weights`].
fn catmull_rom_derivatives(t: f64) -> [f64; 4] {
    let t2 = t * t;
    [
        0.5 * (-3.0 * t2 + 4.0 * t - 1.0),
        0.5 * (9.0 * t2 - 10.0 * t),
        0.5 * (-9.0 * t2 + 8.0 * t + 1.0),
        0.5 * (3.0 * t2 - 2.0 * t),
    ]
}

/// Catmull-Rom weights of the four samples at offsets −1, 0, 1, 2 for a point
/// at fraction `t` ∈ [0, 1) between samples 0 and 1.
pub(crate) fn catmull_rom_weights(t: f64) -> [f64; 4] {
    let t2 = t * t;
    let t3 = t2 * t;
    [
        0.5 * (-t3 + 2.0 * t2 - t),
        0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
        0.5 * (-3.0 * t3 + 4.0 * t2 + t),
        0.5 * (t3 - t2),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bicubic_interpolates_and_has_central_difference_slope() {
        let hf =
            Heightfield::from_fn(13, 7, 0.5, |x, y| (x * 0.9).sin() + (y * 1.3).cos()).unwrap();
        for r in 0..7 {
            for c in 0..13 {
                let (x, y) = ((c as f64 + 0.5) * 0.5, (r as f64 + 0.5) * 0.5);
                let h = hf.bicubic(x, y);
                assert!((h - hf.at(r, c) as f64).abs() < 1e-6, "node ({r},{c}): {h}");
                let e = 1e-5;
                let dx = (hf.bicubic(x + e, y) - hf.bicubic(x - e, y)) / (2.0 * e);
                let s = hf.slope(r, c);
                assert!(
                    (dx - s[0]).abs() < 1e-4,
                    "slope x at ({r},{c}): {dx} vs {}",
                    s[0]
                );
                let (h2, g) = hf.bicubic_with_gradient(x + 0.1, y + 0.2);
                let gx = (hf.bicubic(x + 0.1 + e, y + 0.2) - hf.bicubic(x + 0.1 - e, y + 0.2))
                    / (2.0 * e);
                let gy = (hf.bicubic(x + 0.1, y + 0.2 + e) - hf.bicubic(x + 0.1, y + 0.2 - e))
                    / (2.0 * e);
                assert!((h2 - hf.bicubic(x + 0.1, y + 0.2)).abs() < 1e-12);
                assert!(
                    (g[0] - gx).abs() < 1e-5 && (g[1] - gy).abs() < 1e-5,
                    "{g:?} vs ({gx},{gy})"
                );
            }
        }
    }

    #[test]
    fn rejects_nan_and_bad_sizes() {
        assert!(Heightfield::new(2, 2, 1.0, vec![0.0, f32::NAN, 0.0, 0.0]).is_err());
        assert!(Heightfield::new(0, 2, 1.0, vec![]).is_err());
        assert!(Heightfield::new(2, 2, 0.0, vec![0.0; 4]).is_err());
        assert!(Heightfield::new(2, 2, 1.0, vec![0.0; 3]).is_err());
        // Texels of 1e±300 µm made the geometric evaluator overflow.
        for texel in [1e-300, 1e300, 0.999e-6, 1.001e6] {
            assert!(Heightfield::new(2, 2, texel, vec![0.0; 4]).is_err());
            let flat = Heightfield::flat(2, 2, 1.0).unwrap();
            assert!(flat.with_texel(texel).is_err());
        }
        for texel in [1e-6, 1e6] {
            assert!(Heightfield::new(2, 2, texel, vec![0.0; 4]).is_ok());
        }
    }

    /// Heights of float32's ±3·10³⁸ made `eval` print NaN; past ±1 m they
    /// are refused, naming the texel, also when a vertical scale puts them
    /// there.
    #[test]
    fn rejects_heights_past_a_metre() {
        let at = |h: f32| {
            let mut data = vec![0.0; 6];
            data[4] = h;
            Heightfield::new(3, 2, 1.0, data)
        };
        for h in [3e38, -3e38, 1.01e6, f32::INFINITY] {
            let e = at(h).unwrap_err().to_string();
            assert!(
                e.contains("row 1, column 1") && e.contains("within ±1e6 µm"),
                "{e}"
            );
        }
        assert!(at(-1e6).is_ok() && at(1e6).is_ok());
        let e = at(2.0).unwrap().scaled(1e6).unwrap_err().to_string();
        assert!(e.contains("2e6 µm"), "{e}");
    }
}
