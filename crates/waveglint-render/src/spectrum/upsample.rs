//! RGB colours to smooth spectra: the sigmoid-of-a-quadratic model of Jakob
//! and Hanika, "A Low-Dimensional Function Space for Efficient Spectral
//! Upsampling", Computer Graphics Forum 38(2), 2019 — the model Mitsuba 3 uses.
//!
//! A reflectance spectrum is `s(λ) = S(c₀t² + c₁t + c₂)` with
//! `S(x) = ½ + x / (2√(1 + x²))` (smooth, bounded in (0, 1)) and `t` the
//! wavelength mapped onto [−1, 1] over 0.36–0.83 µm. The three coefficients
//! are fitted by Levenberg–Marquardt so that the spectrum's colour, by the
//! render's own conversion ([`SpectralSampling::to_rgb`]), is the given RGB:
//! a spectral render of an RGB scene therefore returns its RGB colours
//! exactly under white light, whatever the number of bins (for colours the
//! bins can reach; the most saturated ones at 8 bins are fitted as closely
//! as the model allows). A single-wavelength render evaluates the spectrum
//! fitted against 64 fine bins at its wavelength.
//!
//! Greys are constant spectra, exactly. An illuminant (emitter radiance or
//! intensity, which may exceed 1) is `m · s(λ)` with `s` fitted to
//! `rgb / m`, `m = 2 max(rgb)`, as Mitsuba does: the fit then stays well
//! inside the model's range.

use glam::DVec3;
use waveglint::optics::{BinSpacing, SpectralSampling};

use super::{SampledSpectrum, Wavelengths};

/// Bins of the fine conversion a single-wavelength render fits against.
const FINE_BINS: usize = 64;
/// Centre and half-width (µm) of the range mapped onto t ∈ [−1, 1].
const T_CENTRE: f64 = 0.595;
const T_HALF: f64 = 0.235;
/// The largest colour residual the fit stops at.
const TOLERANCE: f64 = 1e-10;
const MAX_ITERATIONS: usize = 100;

/// Upsamples the RGB colours of a scene to spectra at a render's wavelengths.
#[derive(Clone, Debug)]
pub struct Upsampler {
    /// The conversion fitted against: each bin's linear sRGB weight ...
    weights: Vec<[f64; 3]>,
    /// ... at these normalised wavelengths t.
    fit_t: Vec<f64>,
    /// Where the fitted spectrum is evaluated (the render's wavelengths), as t.
    eval_t: Vec<f64>,
}

impl Upsampler {
    /// An upsampler for the render's `wavelengths`.
    #[must_use]
    pub fn new(wavelengths: &Wavelengths) -> Self {
        let to_t = |l: &f64| (l - T_CENTRE) / T_HALF;
        let eval_t = wavelengths.values().iter().map(to_t).collect();
        let (weights, fit_t) = match wavelengths {
            Wavelengths::Spectral(s) => {
                (s.rgb_weights(), s.wavelengths().iter().map(to_t).collect())
            }
            Wavelengths::Single(_) => {
                let fine = SpectralSampling::with_spacing(FINE_BINS, BinSpacing::Wavenumber)
                    .expect("64 bins are valid");
                (
                    fine.rgb_weights(),
                    fine.wavelengths().iter().map(to_t).collect(),
                )
            }
        };
        Self {
            weights,
            fit_t,
            eval_t,
        }
    }

    /// The number of wavelengths it evaluates at (the render's).
    #[must_use]
    pub fn len(&self) -> usize {
        self.eval_t.len()
    }

    /// Whether it evaluates at no wavelength (never, for a valid render).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.eval_t.is_empty()
    }

    /// The spectrum of a reflectance (components in [0, 1]; larger ones are
    /// treated as an illuminant's, [`Upsampler::illuminant`]).
    #[must_use]
    pub fn reflectance(&self, rgb: DVec3) -> SampledSpectrum {
        if rgb.max_element() > 1.0 {
            return self.illuminant(rgb);
        }
        self.eval(rgb, 1.0)
    }

    /// The spectrum of an emitter's colour (components ≥ 0, any size).
    #[must_use]
    pub fn illuminant(&self, rgb: DVec3) -> SampledSpectrum {
        let m = 2.0 * rgb.max_element();
        if m <= 0.0 {
            return SampledSpectrum::zero(self.eval_t.len());
        }
        self.eval(rgb / m, m)
    }

    /// `scale · s(λ)` at the render's wavelengths, s fitted to `rgb`.
    fn eval(&self, rgb: DVec3, scale: f64) -> SampledSpectrum {
        let n = self.eval_t.len();
        if rgb.x == rgb.y && rgb.y == rgb.z {
            return SampledSpectrum::splat(n, rgb.x * scale);
        }
        let c = self.fit(rgb);
        SampledSpectrum::from_fn(n, |i| scale * sigmoid(poly(c, self.eval_t[i])))
    }

    /// The coefficients (c₀, c₁, c₂) whose spectrum has colour `rgb`, by
    /// Levenberg–Marquardt from the constant ½ (c = 0).
    #[must_use]
    pub fn fit(&self, rgb: DVec3) -> [f64; 3] {
        let target = rgb.to_array();
        let residual = |c: [f64; 3]| -> [f64; 3] {
            let mut r = target.map(|v| -v);
            for (w, &t) in self.weights.iter().zip(&self.fit_t) {
                let s = sigmoid(poly(c, t));
                for j in 0..3 {
                    r[j] += w[j] * s;
                }
            }
            r
        };
        let norm2 = |r: [f64; 3]| r.iter().map(|v| v * v).sum::<f64>();
        let mut c = [0.0; 3];
        let mut r = residual(c);
        let mut damping = 1e-3;
        for _ in 0..MAX_ITERATIONS {
            if r.iter().all(|v| v.abs() < TOLERANCE) {
                break;
            }
            // J[j][p] = ∂rgb_j/∂c_p = Σ_k w_kj S'(x_k) t_k^(2−p).
            let mut jac = [[0.0; 3]; 3];
            for (w, &t) in self.weights.iter().zip(&self.fit_t) {
                let x = poly(c, t);
                let ds = 0.5 / (1.0 + x * x).powf(1.5);
                let basis = [t * t, t, 1.0];
                for j in 0..3 {
                    for p in 0..3 {
                        jac[j][p] += w[j] * ds * basis[p];
                    }
                }
            }
            // (JᵀJ + μ diag(JᵀJ)) δ = −Jᵀ r
            let mut a = [[0.0; 3]; 3];
            let mut g = [0.0; 3];
            for p in 0..3 {
                for q in 0..3 {
                    a[p][q] = (0..3).map(|j| jac[j][p] * jac[j][q]).sum();
                }
                g[p] = -(0..3).map(|j| jac[j][p] * r[j]).sum::<f64>();
            }
            for (p, row) in a.iter_mut().enumerate() {
                row[p] += damping * row[p] + 1e-15;
            }
            let Some(step) = solve3(a, g) else { break };
            let next = [c[0] + step[0], c[1] + step[1], c[2] + step[2]];
            let r_next = residual(next);
            if norm2(r_next) < norm2(r) {
                (c, r) = (next, r_next);
                damping *= 0.3;
            } else {
                damping *= 10.0;
                if damping > 1e12 {
                    break;
                }
            }
        }
        c
    }
}

fn poly(c: [f64; 3], t: f64) -> f64 {
    (c[0] * t + c[1]) * t + c[2]
}

/// S(x) = ½ + x / (2√(1 + x²)).
fn sigmoid(x: f64) -> f64 {
    if x.is_infinite() {
        return if x > 0.0 { 1.0 } else { 0.0 };
    }
    0.5 + x / (2.0 * (1.0 + x * x).sqrt())
}

/// Solves the 3×3 system `a x = b` by Gaussian elimination with partial
/// pivoting; None when singular.
fn solve3(mut a: [[f64; 3]; 3], mut b: [f64; 3]) -> Option<[f64; 3]> {
    for col in 0..3 {
        let pivot = (col..3).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[pivot][col].abs() < 1e-300 {
            return None;
        }
        a.swap(col, pivot);
        b.swap(col, pivot);
        let pivot_row = a[col];
        for row in col + 1..3 {
            let f = a[row][col] / pivot_row[col];
            for (x, p) in a[row][col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= f * p;
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; 3];
    for row in (0..3).rev() {
        let s: f64 = (row + 1..3).map(|k| a[row][k] * x[k]).sum();
        x[row] = (b[row] - s) / a[row][row];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spectral(bins: usize) -> Wavelengths {
        Wavelengths::Spectral(SpectralSampling::with_spacing(bins, BinSpacing::Wavenumber).unwrap())
    }

    /// The render's own conversion returns the colour that was upsampled, for
    /// reflectances the model reaches at 8 and 16 bins.
    #[test]
    fn colours_round_trip_through_the_render_conversion() {
        for wl in [spectral(8), spectral(16)] {
            let up = Upsampler::new(&wl);
            for rgb in [
                DVec3::new(0.8, 0.2, 0.1),
                DVec3::new(0.1, 0.8, 0.2),
                DVec3::new(0.1, 0.2, 0.9),
                DVec3::new(0.9, 0.9, 0.1),
                DVec3::new(0.25, 0.25, 0.5),
                DVec3::new(0.6, 0.5, 0.4),
            ] {
                let s = up.reflectance(rgb);
                let back = wl.rgb(&s);
                assert!((back - rgb).abs().max_element() < 1e-6, "{rgb} → {back}");
                assert!(
                    s.as_slice().iter().all(|&v| (0.0..=1.0).contains(&v)),
                    "{s:?}"
                );
            }
            // An illuminant brighter than 1 keeps its colour and scale.
            let light = DVec3::new(3.0, 2.0, 0.5);
            assert!((wl.rgb(&up.illuminant(light)) - light).abs().max_element() < 1e-5);
        }
    }

    /// Greys are exactly constant; a single-wavelength render evaluates one
    /// smooth spectrum, which is larger in the red for a red colour.
    #[test]
    fn greys_are_flat_and_single_wavelengths_follow_the_spectrum() {
        let up = Upsampler::new(&spectral(8));
        assert_eq!(up.reflectance(DVec3::splat(0.3)).as_slice(), &[0.3f32; 8]);
        let red = DVec3::new(0.8, 0.2, 0.1);
        let at = |l: f64| {
            Upsampler::new(&Wavelengths::Single(l))
                .reflectance(red)
                .get(0)
        };
        assert!(
            at(0.65) > 0.7 && at(0.45) < 0.2,
            "{} {}",
            at(0.65),
            at(0.45)
        );
        // The fine fit's colour is the target too.
        let fine = SpectralSampling::with_spacing(FINE_BINS, BinSpacing::Wavenumber).unwrap();
        let c = Upsampler::new(&Wavelengths::Single(0.5)).fit(red);
        let values: Vec<f64> = fine
            .wavelengths()
            .iter()
            .map(|l| sigmoid(poly(c, (l - T_CENTRE) / T_HALF)))
            .collect();
        assert!(
            (DVec3::from(fine.to_rgb(&values)) - red)
                .abs()
                .max_element()
                < 1e-8
        );
    }
}
