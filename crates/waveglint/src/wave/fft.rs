//! The ground truth (paper §3.2, §6.1; docs/physics.md, "Ground truth by FFT"):
//! the Fourier transform of `w(s − x_c) R(s)` sampled finely on the bicubic
//! surface, independent of the Gabor approximation.

use num_complex::Complex64;
use rayon::prelude::*;
use rustfft::FftPlanner;
use std::f64::consts::{PI, TAU};

use super::query::WaveSettings;
use crate::error::{Error, Result};
use crate::heightfield::{catmull_rom_weights, Heightfield};
use crate::optics::{Direction, Model};

/// Sample spacing of the ground truth in µm (at most; finer for small texels).
const FFT_SPACING: f64 = 0.125;
/// Half-width of the sampled window in units of σ_c.
const WINDOW_SIGMAS: f64 = 4.0;
/// Zero padding: the FFT is this many times longer than the window, so that
/// the transform is sampled finely enough to interpolate.
const PAD: usize = 4;
/// The largest transform side: 16384² complex values are 4 GiB, reached at
/// σ_c ≈ 64 µm on 0.125 µm samples; larger coherence areas are refused.
const MAX_SIDE: usize = 16384;

/// The coherence-weighted surface samples around one query centre:
/// `s_j = x_c + j Δ` for `j ∈ [−m, m]²`.
struct Window {
    spacing: f64,
    m: usize,
    /// `w(s_j − x_c)`, row-major over `(2m+1)²`.
    weight: Vec<f64>,
    /// H at the samples (bicubic).
    height: Vec<f64>,
    /// ∇H at the samples, for Kirchhoff's ξ2.
    gradient: Vec<[f64; 2]>,
}

impl Window {
    /// The sample spacing and half-width m, or an error where the transform
    /// would pass [`MAX_SIDE`].
    fn plan(hf: &Heightfield, sigma_c: f64) -> Result<(f64, usize)> {
        let spacing = FFT_SPACING.min(hf.texel() / 8.0);
        let m = (WINDOW_SIGMAS * sigma_c / spacing).ceil();
        if m.is_nan() || m >= (MAX_SIDE / PAD / 2) as f64 {
            let side = PAD as f64 * (2.0 * m + 1.0);
            return Err(Error::invalid(format!(
                "the FFT ground truth at coherence σ_c = {sigma_c} µm would need a \
                 {side:.0}² transform of {spacing} µm samples, larger than {MAX_SIDE}²; \
                 use a σ_c below {:.0} µm, or another evaluator",
                (MAX_SIDE / PAD / 2) as f64 * spacing / WINDOW_SIGMAS
            )));
        }
        Ok((spacing, m as usize))
    }

    fn new(hf: &Heightfield, center: [f64; 2], sigma_c: f64, need_gradient: bool) -> Result<Self> {
        let (spacing, m) = Self::plan(hf, sigma_c)?;
        let n = 2 * m + 1;
        let norm = 1.0 / (PI.sqrt() * sigma_c);
        let rows: Vec<Vec<(f64, f64, [f64; 2])>> = (0..n)
            .into_par_iter()
            .map(|j| {
                let uy = (j as f64 - m as f64) * spacing;
                (0..n)
                    .map(|i| {
                        let ux = (i as f64 - m as f64) * spacing;
                        let w = norm * (-(ux * ux + uy * uy) / (2.0 * sigma_c * sigma_c)).exp();
                        let (x, y) = (center[0] + ux, center[1] + uy);
                        let (h, g) = if need_gradient {
                            hf.bicubic_with_gradient(x, y)
                        } else {
                            (hf.bicubic(x, y), [0.0; 2])
                        };
                        (w, h, g)
                    })
                    .collect()
            })
            .collect();
        let flat = rows.into_iter().flatten();
        let (mut weight, mut height, mut gradient) = (Vec::new(), Vec::new(), Vec::new());
        for (w, h, g) in flat {
            weight.push(w);
            height.push(h);
            if need_gradient {
                gradient.push(g);
            }
        }
        Ok(Self {
            spacing,
            m,
            weight,
            height,
            gradient,
        })
    }

    fn side(&self) -> usize {
        2 * self.m + 1
    }

    fn offset(&self, i: usize) -> f64 {
        (i as f64 - self.m as f64) * self.spacing
    }
}

/// f_r for each outgoing direction by the ground truth. For models whose R(s)
/// does not depend on the directions (OHS, R-OHS) one zero-padded 2-D FFT
/// serves every direction, read at `ψ̄/λ` by Catmull-Rom interpolation of the
/// complex transform. For GHS, R-GHS and Kirchhoff, R(s) changes with ω_o, so
/// the transform is summed directly for each direction (slow, exact).
pub(crate) fn eval_many(
    hf: &Heightfield,
    settings: &WaveSettings,
    center: [f64; 2],
    incident: Direction,
    wavelength: f64,
    outgoing: &[Direction],
) -> Result<Vec<f64>> {
    let model = settings.model;
    let win = Window::new(hf, center, settings.coherence, model == Model::Kirchhoff)?;
    Ok(if model.depends_on_directions() {
        outgoing
            .par_iter()
            .map(|&wo| direct(&win, model, incident, wo, wavelength))
            .collect()
    } else {
        let xi3 = model.xi3(incident.z, 1.0);
        let spectrum = Spectrum::new(&win, xi3, wavelength);
        outgoing
            .par_iter()
            .map(|wo| {
                let psi = [incident.x + wo.x, incident.y + wo.y];
                let f = spectrum.at([psi[0] / wavelength, psi[1] / wavelength]);
                model.xi1(incident.z, wo.z, wavelength) * f.norm_sqr()
            })
            .collect()
    })
}

/// `Δ² Σ_j w_j ξ2_j exp(−i2π(ξ3 H_j + ψ̄·u_j)/λ)`, squared and times ξ1.
fn direct(win: &Window, model: Model, wi: Direction, wo: Direction, lambda: f64) -> f64 {
    let psi = [wi.x + wo.x, wi.y + wo.y, wi.z + wo.z];
    let xi3 = model.xi3(wi.z, wo.z);
    let n = win.side();
    let mut sum = Complex64::new(0.0, 0.0);
    for j in 0..n {
        let uy = win.offset(j);
        for i in 0..n {
            let k = j * n + i;
            let ux = win.offset(i);
            let xi2 = if model == Model::Kirchhoff {
                model.xi2(psi, win.gradient[k])
            } else {
                1.0
            };
            let cycles = -(xi3 * win.height[k] + psi[0] * ux + psi[1] * uy) / lambda;
            sum += Complex64::from_polar(win.weight[k] * xi2, TAU * cycles);
        }
    }
    let f = sum * win.spacing * win.spacing;
    model.xi1(wi.z, wo.z, lambda) * f.norm_sqr()
}

/// The zero-padded FFT of `w R` for a direction-independent R, centred so that
/// sample offset 0 sits at index 0 (the transform is then smooth to interpolate).
struct Spectrum {
    n: usize,
    /// Frequency step 1/(NΔ) in cycles/µm.
    step: f64,
    scale: f64,
    /// `X[kx][ky]`: column-major after the second pass.
    data: Vec<Complex64>,
}

impl Spectrum {
    fn new(win: &Window, xi3: f64, lambda: f64) -> Self {
        let side = win.side();
        let n = nice_size(PAD * side);
        let m = win.m;
        let mut planner = FftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(n);
        let wrap = |j: usize| (j + n - m) % n;
        // Pass 1: the rows that hold samples, each placed with offset 0 at index 0.
        let rows: Vec<(usize, Vec<Complex64>)> = (0..side)
            .into_par_iter()
            .map(|j| {
                let mut row = vec![Complex64::new(0.0, 0.0); n];
                for i in 0..side {
                    let k = j * side + i;
                    let phase = -TAU * xi3 * win.height[k] / lambda;
                    row[wrap(i)] = Complex64::from_polar(win.weight[k], phase);
                }
                fft.process(&mut row);
                (wrap(j), row)
            })
            .collect();
        // Pass 2: transpose, then transform every column.
        let mut data = vec![Complex64::new(0.0, 0.0); n * n];
        for (y, row) in &rows {
            for (x, v) in row.iter().enumerate() {
                data[x * n + y] = *v;
            }
        }
        drop(rows);
        data.par_chunks_mut(n).for_each(|col| fft.process(col));
        Self {
            n,
            step: 1.0 / (n as f64 * win.spacing),
            scale: win.spacing * win.spacing,
            data,
        }
    }

    /// The continuous transform at frequency `v` (cycles/µm).
    fn at(&self, v: [f64; 2]) -> Complex64 {
        let (kx, ky) = (v[0] / self.step, v[1] / self.step);
        let (x0, y0) = (kx.floor(), ky.floor());
        let (wx, wy) = (catmull_rom_weights(kx - x0), catmull_rom_weights(ky - y0));
        let n = self.n as i64;
        let mut sum = Complex64::new(0.0, 0.0);
        for (a, wxa) in wx.iter().enumerate() {
            let x = (x0 as i64 - 1 + a as i64).rem_euclid(n) as usize;
            let col = &self.data[x * self.n..(x + 1) * self.n];
            for (b, wyb) in wy.iter().enumerate() {
                let y = (y0 as i64 - 1 + b as i64).rem_euclid(n) as usize;
                sum += col[y] * (wxa * wyb);
            }
        }
        sum * self.scale
    }
}

/// The smallest 2^a 3^b 5^c ≥ `n`, a size rustfft transforms quickly.
fn nice_size(n: usize) -> usize {
    (n..)
        .find(|&k| {
            let mut k = k;
            for p in [2, 3, 5] {
                while k % p == 0 {
                    k /= p;
                }
            }
            k == 1
        })
        .expect("a 5-smooth number exists above any n")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The interpolated FFT equals the direct sum it stands for, on a rough
    /// surface at directions between the FFT's grid points.
    #[test]
    fn interpolated_spectrum_matches_direct_sum() {
        let hf = Heightfield::from_fn(64, 64, 1.0, |x, y| {
            0.15 * (0.7 * x).sin() * (0.4 * y + 1.0).cos() + 0.1 * (0.23 * x + 0.61 * y).sin()
        })
        .unwrap();
        let win = Window::new(&hf, [20.3, 40.1], 5.0, false).unwrap();
        let spectrum = Spectrum::new(&win, 2.0, 0.5);
        let wi = Direction::from_xy(0.1, 0.05).unwrap();
        let mut worst = 0.0f64;
        let mut peak = 0.0f64;
        for k in 0..40 {
            let t = k as f64 / 40.0;
            let wo = Direction::from_xy(-0.1 + 0.3 * (t - 0.5), -0.05 + 0.2 * (0.3 - t)).unwrap();
            let psi = [wi.x + wo.x, wi.y + wo.y];
            let a = spectrum.at([psi[0] / 0.5, psi[1] / 0.5]).norm_sqr()
                * Model::Rohs.xi1(wi.z, wo.z, 0.5);
            let b = direct(&win, Model::Rohs, wi, wo, 0.5);
            worst = worst.max((a - b).abs());
            peak = peak.max(b);
        }
        assert!(
            worst <= 1e-3 * peak,
            "worst difference {worst:.3e}, peak {peak:.3e}"
        );
    }

    /// A coherence area whose transform would pass [`MAX_SIDE`] is refused
    /// before anything is allocated (σ_c = 100 µm asked for 10 GB); the
    /// largest one allowed plans a transform within it.
    #[test]
    fn a_transform_past_the_largest_side_is_refused() {
        let hf = Heightfield::from_fn(64, 64, 1.0, |x, _| 0.1 * x.sin()).unwrap();
        let err = Window::plan(&hf, 100.0).unwrap_err().to_string();
        assert!(err.contains("larger than 16384²"), "{err}");
        assert!(Window::plan(&hf, f64::NAN).is_err());
        let (spacing, m) = Window::plan(&hf, 63.9).unwrap();
        assert_eq!(spacing, 0.125);
        assert!(nice_size(PAD * (2 * m + 1)) <= MAX_SIDE);
    }
}
