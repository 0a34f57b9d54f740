//! BRDF images over the projected hemisphere (paper Figs. 9–11).
//!
//! Column j of an N-pixel lobe is `ω_o.x = cx + ((j + 0.5)·2/N − 1)·h` and row
//! i is `ω_o.y = cy + ((i + 0.5)·2/N − 1)·h`, with window centre (cx, cy) and
//! half-width h; the default window, centre 0 and half-width 1, is the whole
//! unit disc (docs/physics.md, "Lobe images"). Values are f_r in 1/sr, not
//! multiplied by cos θ_o, and 0 outside the unit disc.

use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::image::{write_rgb_exr, write_srgb_png};
use crate::optics::{Direction, SpectralSampling};
use crate::wave::{Optics, WaveBrdf};

/// The pixels of a lobe image: a square window of ω_o.xy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LobeGrid {
    /// N, pixels on a side.
    pub resolution: usize,
    /// The window's centre in ω_o.xy.
    pub center: [f64; 2],
    /// The window's half-width.
    pub half_width: f64,
}

impl Default for LobeGrid {
    /// 128 pixels a side over the whole unit disc (the `lobe` command's).
    fn default() -> Self {
        Self {
            resolution: 128,
            center: [0.0, 0.0],
            half_width: 1.0,
        }
    }
}

impl LobeGrid {
    /// The whole projected hemisphere at `resolution` pixels on a side.
    #[must_use]
    pub fn full(resolution: usize) -> Self {
        Self {
            resolution,
            center: [0.0, 0.0],
            half_width: 1.0,
        }
    }

    /// Checks that the grid has pixels and a positive window.
    pub fn validate(&self) -> Result<()> {
        if self.resolution == 0 || self.resolution > 16384 {
            return Err(Error::invalid(format!(
                "lobe resolution {} is out of range; expected 1 to 16384",
                self.resolution
            )));
        }
        let finite = self.center[0].is_finite() && self.center[1].is_finite();
        if !(finite && self.half_width.is_finite() && self.half_width > 0.0) {
            return Err(Error::invalid(
                "lobe window needs a finite centre and a positive half-width",
            ));
        }
        Ok(())
    }

    /// ω_o.xy at the centre of pixel (row, col).
    #[must_use]
    pub fn xy(&self, row: usize, col: usize) -> [f64; 2] {
        let n = self.resolution as f64;
        let t = |k: usize| (k as f64 + 0.5) * 2.0 / n - 1.0;
        [
            self.center[0] + t(col) * self.half_width,
            self.center[1] + t(row) * self.half_width,
        ]
    }

    /// ω_o.x of each column and ω_o.y of each row.
    #[must_use]
    pub fn axes(&self) -> [Vec<f64>; 2] {
        let n = self.resolution;
        [
            (0..n).map(|c| self.xy(0, c)[0]).collect(),
            (0..n).map(|r| self.xy(r, 0)[1]).collect(),
        ]
    }

    /// The pixels (row·N + col) inside the unit disc, and their directions ω_o.
    #[must_use]
    pub fn disc_pixels(&self) -> (Vec<usize>, Vec<Direction>) {
        let n = self.resolution;
        (0..n * n)
            .filter_map(|p| {
                let [x, y] = self.xy(p / n, p % n);
                Direction::in_disc(x, y).map(|d| (p, d))
            })
            .unzip()
    }

    /// The projected solid angle of one pixel, `(2h/N)²`.
    #[must_use]
    pub fn pixel_area(&self) -> f64 {
        let s = 2.0 * self.half_width / self.resolution as f64;
        s * s
    }
}

/// A lobe image: f_r at K wavelengths per pixel, `values[(row·N + col)·K + k]`
/// (K = 1 for a single wavelength; no wavelengths for a wavelength-independent
/// BRDF such as geometric optics, one value a pixel), and for spectral lobes
/// the linear sRGB of each pixel.
#[derive(Clone, Debug)]
pub struct Lobe {
    pub grid: LobeGrid,
    pub wavelengths: Vec<f64>,
    pub values: Vec<f64>,
    pub rgb: Option<Vec<[f64; 3]>>,
}

/// A wave-optics lobe to compute, with the `lobe` command's defaults; made
/// by [`Lobe::of`], computed by [`LobeBuilder::compute`]:
///
/// ```no_run
/// # use waveglint::{heightfield::Isotropic, lobe::Lobe, optics::Direction, wave::{WaveBrdf, WaveSettings}};
/// let hf = Isotropic::default().tile(Default::default())?;
/// let brdf = WaveBrdf::new(&hf, WaveSettings::default())?;
/// let lobe = Lobe::of(&brdf, Direction::from_xy(0.2, 0.1)?)
///     .resolution(256)
///     .window([-0.2, -0.1], 0.3)
///     .compute()?;
/// # Ok::<(), waveglint::Error>(())
/// ```
///
/// | setting      | default |
/// |--------------|---------|
/// | `center`     | x_c at the middle of the heightfield |
/// | `wavelength` | 0.5 µm (or `spectral`: K wavelengths at once) |
/// | `optics`     | [`Optics::Grid`] where the model and kernel allow it, else [`Optics::Wave`] |
/// | `resolution`, `window` | 128 pixels over the whole disc ([`LobeGrid::default`]) |
/// | `progress`   | none; called with the pixels finished since its last call |
pub struct LobeBuilder<'b, 'h, 'p> {
    brdf: &'b WaveBrdf<'h>,
    incident: Direction,
    center: Option<[f64; 2]>,
    wavelength: f64,
    spectral: Option<SpectralSampling>,
    optics: Option<Optics>,
    grid: LobeGrid,
    progress: &'p (dyn Fn(u64) + Sync),
}

impl<'b, 'h, 'p> LobeBuilder<'b, 'h, 'p> {
    /// The centre x_c of the coherence area in µm.
    #[must_use]
    pub fn center(mut self, center: [f64; 2]) -> Self {
        self.center = Some(center);
        self
    }

    /// One wavelength λ in µm.
    #[must_use]
    pub fn wavelength(mut self, wavelength: f64) -> Self {
        self.wavelength = wavelength;
        self.spectral = None;
        self
    }

    /// K wavelengths from one traversal, and the lobe's linear sRGB.
    #[must_use]
    pub fn spectral(mut self, sampling: SpectralSampling) -> Self {
        self.spectral = Some(sampling);
        self
    }

    /// The evaluator.
    #[must_use]
    pub fn optics(mut self, optics: Optics) -> Self {
        self.optics = Some(optics);
        self
    }

    /// N, pixels on a side.
    #[must_use]
    pub fn resolution(mut self, resolution: usize) -> Self {
        self.grid.resolution = resolution;
        self
    }

    /// Only the square of ω_o.xy centred at `center` with half-width `half_width`.
    #[must_use]
    pub fn window(mut self, center: [f64; 2], half_width: f64) -> Self {
        self.grid.center = center;
        self.grid.half_width = half_width;
        self
    }

    /// Called from worker threads with the pixels finished since its last call.
    #[must_use]
    pub fn progress(mut self, progress: &'p (dyn Fn(u64) + Sync)) -> Self {
        self.progress = progress;
        self
    }

    /// The lobe ([`Lobe::compute`] or [`Lobe::compute_spectral`]).
    pub fn compute(self) -> Result<Lobe> {
        let center = self.center.unwrap_or(self.brdf.heightfield().middle());
        let optics = self.optics.unwrap_or(self.brdf.settings().lobe_optics());
        let (brdf, wi, grid, progress) = (self.brdf, self.incident, self.grid, self.progress);
        match &self.spectral {
            Some(s) => Lobe::compute_spectral(brdf, optics, center, wi, s, grid, progress),
            None => Lobe::compute(brdf, optics, center, wi, self.wavelength, grid, progress),
        }
    }
}

/// Rows of a grid lobe evaluated together ([`Lobe::compute`] with
/// [`Optics::Grid`]).
pub const GRID_BAND: usize = 1024;

impl Lobe {
    /// The lobe of `brdf` for incident direction `incident`, to be set up and
    /// computed ([`LobeBuilder`]; every setting has the `lobe` command's
    /// default).
    #[must_use]
    pub fn of<'b, 'h>(brdf: &'b WaveBrdf<'h>, incident: Direction) -> LobeBuilder<'b, 'h, 'static> {
        LobeBuilder {
            brdf,
            incident,
            center: None,
            wavelength: 0.5,
            spectral: None,
            optics: None,
            grid: LobeGrid::default(),
            progress: &|_| {},
        }
    }

    /// A lobe from any BRDF: `eval(ω_o)` gives f_r at each of `wavelengths`.
    /// Pixels are evaluated in parallel; `progress` is called with the number
    /// of pixels finished since its last call.
    pub fn from_evaluator(
        grid: LobeGrid,
        wavelengths: Vec<f64>,
        progress: &(dyn Fn(u64) + Sync),
        eval: impl Fn(Direction) -> Result<Vec<f64>> + Sync,
    ) -> Result<Self> {
        grid.validate()?;
        let (pixels, dirs) = grid.disc_pixels();
        let done = AtomicU64::new(0);
        let batch = grid.resolution as u64;
        let v: Vec<Vec<f64>> = dirs
            .par_iter()
            .map(|&wo| {
                let v = eval(wo)?;
                if done.fetch_add(1, Ordering::Relaxed) % batch == batch - 1 {
                    progress(batch);
                }
                Ok(v)
            })
            .collect::<Result<_>>()?;
        Ok(Self::scatter(grid, wavelengths, &pixels, |i, k| v[i][k]))
    }

    /// f_r at each of `wavelengths` by [`WaveBrdf::eval_grid`], in bands of
    /// [`GRID_BAND`] rows so that `progress` moves on large lobes (each band
    /// repeats only the column factors, O(1/band) of the work).
    fn from_grids(
        brdf: &WaveBrdf,
        center: [f64; 2],
        incident: Direction,
        wavelengths: &[f64],
        grid: LobeGrid,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Self> {
        grid.validate()?;
        let [xs, ys] = grid.axes();
        let k = wavelengths.len();
        let rows = ys.len();
        let bands: Vec<(usize, std::ops::Range<usize>)> = (0..k)
            .flat_map(|j| {
                (0..rows)
                    .step_by(GRID_BAND)
                    .map(move |r| (j, r..(r + GRID_BAND).min(rows)))
            })
            .collect();
        // Wavelengths and bands side by side: each grid alone leaves cores
        // idle between its phases.
        let per_band: Vec<Vec<f64>> = bands
            .par_iter()
            .map(|(j, rows)| {
                let v = brdf.eval_grid(center, incident, wavelengths[*j], &xs, &ys[rows.clone()]);
                progress((xs.len() * rows.len()) as u64);
                v
            })
            .collect::<Result<_>>()?;
        let mut values = vec![0.0; xs.len() * ys.len() * k];
        for ((j, rows), v) in bands.iter().zip(&per_band) {
            let first = rows.start * xs.len();
            for (p, &f) in v.iter().enumerate() {
                values[(first + p) * k + j] = f;
            }
        }
        Ok(Self {
            grid,
            wavelengths: wavelengths.to_vec(),
            values,
            rgb: None,
        })
    }

    /// Places per-direction values at their pixels, zero outside the disc.
    fn scatter(
        grid: LobeGrid,
        wavelengths: Vec<f64>,
        pixels: &[usize],
        v: impl Fn(usize, usize) -> f64,
    ) -> Self {
        let k = wavelengths.len();
        let n = grid.resolution;
        let mut values = vec![0.0; n * n * k];
        for (i, &p) in pixels.iter().enumerate() {
            for j in 0..k {
                values[p * k + j] = v(i, j);
            }
        }
        Self {
            grid,
            wavelengths,
            values,
            rgb: None,
        }
    }

    /// f_r of a wave-optics evaluator over `grid` at one wavelength, for fixed
    /// x_c and ω_i. [`Optics::Grid`] sums all pixels at once
    /// ([`WaveBrdf::eval_grid`]; OHS and R-OHS only), the FFT evaluator
    /// transforms the surface once for all pixels, the Gabor evaluators
    /// ([`Optics::Wave`], pruned, and [`Optics::Brute`]) query pixel by pixel.
    pub fn compute(
        brdf: &WaveBrdf,
        optics: Optics,
        center: [f64; 2],
        incident: Direction,
        wavelength: f64,
        grid: LobeGrid,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Self> {
        match optics {
            Optics::Fft => {
                grid.validate()?;
                let (pixels, dirs) = grid.disc_pixels();
                let v = brdf.eval_many(optics, center, incident, wavelength, &dirs)?;
                progress((grid.resolution * grid.resolution) as u64);
                Ok(Self::scatter(grid, vec![wavelength], &pixels, |i, _| v[i]))
            }
            Optics::Grid => Self::from_grids(brdf, center, incident, &[wavelength], grid, progress),
            Optics::Wave | Optics::Brute => {
                Self::from_evaluator(grid, vec![wavelength], progress, |wo| {
                    brdf.eval_many(optics, center, incident, wavelength, &[wo])
                })
            }
        }
    }

    /// A spectral lobe: f_r at each wavelength of `sampling` and the pixels'
    /// linear sRGB (paper §5). [`Optics::Grid`] sums one grid per wavelength,
    /// the FFT evaluator transforms once per wavelength, the Gabor
    /// evaluators query pixel by pixel, [`Optics::Wave`] pruning once for
    /// all wavelengths.
    pub fn compute_spectral(
        brdf: &WaveBrdf,
        optics: Optics,
        center: [f64; 2],
        incident: Direction,
        sampling: &SpectralSampling,
        grid: LobeGrid,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Self> {
        let lambdas = sampling.wavelengths().to_vec();
        let lobe = match optics {
            Optics::Fft => {
                grid.validate()?;
                let (pixels, dirs) = grid.disc_pixels();
                let per_lambda: Vec<Vec<f64>> = lambdas
                    .iter()
                    .map(|&l| brdf.eval_many(optics, center, incident, l, &dirs))
                    .collect::<Result<_>>()?;
                progress((grid.resolution * grid.resolution) as u64);
                Self::scatter(grid, lambdas, &pixels, |i, k| per_lambda[k][i])
            }
            Optics::Grid => Self::from_grids(brdf, center, incident, &lambdas, grid, progress)?,
            Optics::Wave | Optics::Brute => {
                Self::from_evaluator(grid, lambdas.clone(), progress, |wo| {
                    brdf.eval_spectral(optics, center, incident, wo, &lambdas)
                })?
            }
        };
        Ok(lobe.with_rgb(sampling))
    }

    /// Adds each pixel's linear sRGB from its K values (K must be the
    /// sampling's bin count).
    #[must_use]
    pub fn with_rgb(mut self, sampling: &SpectralSampling) -> Self {
        let k = self.channels();
        self.rgb = Some(self.values.chunks(k).map(|v| sampling.to_rgb(v)).collect());
        self
    }

    /// A lobe of one wavelength-independent value a pixel.
    #[must_use]
    pub fn independent_of_wavelength(grid: LobeGrid, values: Vec<f64>) -> Self {
        Self {
            grid,
            wavelengths: Vec::new(),
            values,
            rgb: None,
        }
    }

    /// The number of values per pixel.
    #[must_use]
    pub fn channels(&self) -> usize {
        self.wavelengths.len().max(1)
    }

    /// f_r at the first wavelength, one value a pixel.
    #[must_use]
    pub fn first_channel(&self) -> Vec<f64> {
        self.values
            .iter()
            .step_by(self.channels())
            .cloned()
            .collect()
    }

    /// `∫ f_r cos θ_o dω_o` over the window at the first wavelength: the sum
    /// of f_r times each pixel's projected solid angle.
    #[must_use]
    pub fn albedo(&self) -> f64 {
        self.first_channel().iter().sum::<f64>() * self.grid.pixel_area()
    }

    /// The same integral of each linear sRGB channel of a spectral lobe.
    #[must_use]
    pub fn albedo_rgb(&self) -> Option<[f64; 3]> {
        let a = self.grid.pixel_area();
        self.rgb.as_ref().map(|rgb| {
            rgb.iter().fold([0.0; 3], |s, p| {
                [s[0] + p[0] * a, s[1] + p[1] * a, s[2] + p[2] * a]
            })
        })
    }

    /// Pixels as linear RGB: the sRGB of a spectral lobe, else R = G = B = f_r.
    fn linear_rgb(&self) -> Vec<[f64; 3]> {
        match &self.rgb {
            Some(rgb) => rgb.clone(),
            None => self.first_channel().into_iter().map(|v| [v; 3]).collect(),
        }
    }

    /// Writes the lobe as a float32 RGB EXR, atomically: R = G = B = f_r for
    /// one wavelength, linear sRGB for a spectral lobe.
    pub fn write_exr(&self, path: &Path) -> Result<()> {
        let n = self.grid.resolution;
        let rgb: Vec<[f32; 3]> = self
            .linear_rgb()
            .iter()
            .map(|p| p.map(|c| c as f32))
            .collect();
        write_rgb_exr(path, n, n, &rgb)
    }

    /// Writes a viewable sRGB PNG of the lobe times `exposure`. Without one,
    /// the exposure maps the 99th percentile of the visible pixels (those above
    /// 10⁻⁴ of the peak, by their largest channel) to white, so that a narrow
    /// bright lobe and a wide dim one both show. Returns the exposure used.
    pub fn write_png(&self, path: &Path, exposure: Option<f64>) -> Result<f64> {
        let n = self.grid.resolution;
        let rgb = self.linear_rgb();
        let exposure = exposure.unwrap_or_else(|| auto_exposure(&rgb));
        let px: Vec<[f32; 3]> = rgb
            .iter()
            .map(|p| p.map(|c| (c * exposure) as f32))
            .collect();
        write_srgb_png(path, n, n, &px)?;
        Ok(exposure)
    }
}

/// 1 over the 99th percentile of the visible pixels' largest channel.
fn auto_exposure(rgb: &[[f64; 3]]) -> f64 {
    let level: Vec<f64> = rgb.iter().map(|p| p[0].max(p[1]).max(p[2])).collect();
    let peak = level.iter().cloned().fold(0.0, f64::max);
    let mut visible: Vec<f64> = level.into_iter().filter(|&v| v > 1e-4 * peak).collect();
    if visible.is_empty() {
        return 1.0;
    }
    let k = ((visible.len() - 1) as f64 * 0.99) as usize;
    1.0 / *visible.select_nth_unstable_by(k, f64::total_cmp).1
}

/// The relative L2 difference `‖a − b‖₂ / ‖b‖₂` of two images.
#[must_use]
pub fn relative_l2(a: &[f64], b: &[f64]) -> f64 {
    let num: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    let den: f64 = b.iter().map(|y| y * y).sum();
    (num / den).sqrt()
}
