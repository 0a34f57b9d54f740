//! How far a Gabor sum lies from the FFT ground truth, predicted from the
//! surface, and the subdivision and position cut that keep it under a
//! target (`--subdivide auto --accuracy`; docs/physics.md, "Accuracy").
//!
//! Three errors add in quadrature, each relative L2 over a lobe:
//! - the **expansion** a kernel leaves out: the quadratic term for linear
//!   kernels, `A_LINEAR · kξ3‖H″‖σ_k²`, or the cubic one for curvature
//!   kernels, `A_CURVATURE · kξ3‖H‴‖σ_k³` (k = 2π/λ at the shortest
//!   wavelength, ξ3 = 2 its largest value, σ_k = l/2N, ‖·‖ the rms norms of
//!   [`Heightfield::curvature_rms`]);
//! - the coherence weight held at its value at the kernel's centre across
//!   the kernel, `B_WEIGHT · (σ_k/σ_c)²`;
//! - the **position cut** at c·σ_c: what it leaves out of the squared
//!   coherence Gaussian, `C_CUT · e^{−c²/2}` (1.1% at the paper's c = 3).
//!
//! The constants are fitted to measured errors (isotropic surfaces of
//! correlation 3–24 µm and rms slope 0.02–0.15, σ_c = 5–20 µm, λ = 0.36 and
//! 0.5 µm, N = 1–3, 48² lobes at two incidences) and rounded up, so that the
//! prediction bounds the measurement; `tests/accuracy.rs` checks that the
//! plan meets its target on other surfaces.

use std::f64::consts::PI;

use super::kernel::GaborKernel;
use super::query::{kernel_sigma, WaveSettings, CUT_SIGMAS, POSITION_CUTS};
use crate::error::{Error, Result};
use crate::heightfield::Heightfield;

/// The expansion error of linear kernels per unit of `kξ3‖H″‖σ_k²`
/// (measured 0.32–0.67).
const A_LINEAR: f64 = 0.75;
/// The expansion error of curvature kernels per unit of `kξ3‖H‴‖σ_k³`
/// (measured 0.07–0.13).
const A_CURVATURE: f64 = 0.16;
/// The held coherence weight's error per unit of `(σ_k/σ_c)²` (measured
/// 1.2–1.45).
const B_WEIGHT: f64 = 1.6;
/// The position cut's error per unit of `e^{−c²/2}` (measured 0.5–1.1).
const C_CUT: f64 = 1.2;
/// The targets [`plan`] takes (relative L2). Below 0.5% the prediction no
/// longer bounds the measurement: rough surfaces measure 0.2–0.4% where
/// 0.1–0.16% is predicted, near the ground truth's own sampling.
pub const TARGETS: std::ops::RangeInclusive<f64> = 0.005..=0.5;
/// The most kernels a texel side [`plan`] considers.
pub const MAX_SUBDIVISION: usize = 16;

/// The predicted relative L2 error against the FFT ground truth and its parts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prediction {
    /// All three in quadrature.
    pub total: f64,
    /// The kernels' expansion and held weight.
    pub kernels: f64,
    /// The position cut.
    pub cut: f64,
}

/// `percent`, an accuracy as the CLI and scenes give it, as a target of
/// [`plan`] (a fraction): an error unless within [`TARGETS`].
pub fn target_from_percent(percent: f64) -> Result<f64> {
    let target = percent / 100.0;
    if TARGETS.contains(&target) {
        Ok(target)
    } else {
        Err(out_of_range(percent))
    }
}

/// The error for an accuracy of `percent` outside [`TARGETS`].
fn out_of_range(percent: f64) -> Error {
    Error::invalid(format!(
        "{percent}% is not an accuracy from {}% to {}%",
        100.0 * TARGETS.start(),
        100.0 * TARGETS.end()
    ))
}

/// What [`plan`] chose: n×n kernels a texel and the position cut, with the
/// error it predicts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plan {
    pub subdivide: usize,
    /// In σ_c; to be set as [`WaveSettings::position_cut`].
    pub position_cut: f64,
    /// The shortest wavelength (µm) it was planned for.
    pub lambda_min: f64,
    pub predicted: Prediction,
}

/// The surface's part of the prediction: `(‖H″‖, ‖H‴‖)` of
/// [`Heightfield::curvature_rms`] and the texel side l.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Roughness {
    pub hessian: f64,
    pub third: f64,
    pub texel: f64,
}

impl Roughness {
    /// Measures `hf` (one pass over its texels).
    #[must_use]
    pub fn of(hf: &Heightfield) -> Self {
        let (hessian, third) = hf.curvature_rms();
        Self {
            hessian,
            third,
            texel: hf.texel(),
        }
    }

    /// The predicted error of n×n kernels a texel with `settings` (its kernel,
    /// σ_c and position cut) at wavelengths down to `lambda_min` µm.
    #[must_use]
    pub fn predict(&self, settings: &WaveSettings, n: usize, lambda_min: f64) -> Prediction {
        let sigma_k = kernel_sigma(self.texel / n as f64);
        let k_xi3 = 2.0 * PI / lambda_min * 2.0;
        let expansion = match settings.kernel {
            GaborKernel::Linear => A_LINEAR * k_xi3 * self.hessian * sigma_k * sigma_k,
            GaborKernel::Curvature => A_CURVATURE * k_xi3 * self.third * sigma_k.powi(3),
        };
        let weight = B_WEIGHT * (sigma_k / settings.coherence).powi(2);
        let kernels = expansion.hypot(weight);
        let cut = cut_error(settings.position_cut);
        Prediction {
            total: kernels.hypot(cut),
            kernels,
            cut,
        }
    }
}

/// The position cut's predicted error at c·σ_c.
#[must_use]
pub fn cut_error(c: f64) -> f64 {
    C_CUT * (-0.5 * c * c).exp()
}

/// The smallest subdivision n ≤ [`MAX_SUBDIVISION`] whose kernels are
/// predicted within `target` (relative L2) at wavelengths down to
/// `lambda_min` µm, and the position cut that leaves the rest of the
/// target to the cut: the paper's 3σ_c where that is enough, otherwise the
/// smallest cut (to 0.05 σ_c) that is. `settings.position_cut` is ignored.
pub fn plan(
    roughness: &Roughness,
    settings: &WaveSettings,
    lambda_min: f64,
    target: f64,
) -> Result<Plan> {
    if !TARGETS.contains(&target) {
        return Err(out_of_range(100.0 * target));
    }
    if !(lambda_min.is_finite() && lambda_min > 0.0) {
        return Err(Error::invalid(format!(
            "shortest wavelength {lambda_min} µm is not a positive number"
        )));
    }
    let floor = cut_error(*POSITION_CUTS.end());
    for n in 1..=MAX_SUBDIVISION {
        let kernels = roughness.predict(settings, n, lambda_min).kernels;
        let room = (target * target - kernels * kernels).max(0.0).sqrt();
        if room <= floor {
            continue;
        }
        // e^{−c²/2}·C_CUT = room, rounded up to 0.05 σ_c; never below the paper's cut.
        let c = (2.0 * (C_CUT / room).ln()).max(0.0).sqrt();
        let position_cut = ((c * 20.0).ceil() / 20.0).clamp(CUT_SIGMAS, *POSITION_CUTS.end());
        let chosen = WaveSettings {
            position_cut,
            ..*settings
        };
        return Ok(Plan {
            subdivide: n,
            position_cut,
            lambda_min,
            predicted: roughness.predict(&chosen, n, lambda_min),
        });
    }
    let best = roughness
        .predict(settings, MAX_SUBDIVISION, lambda_min)
        .kernels;
    let hint = match settings.kernel {
        GaborKernel::Linear => "; curvature kernels need fewer",
        GaborKernel::Curvature => "",
    };
    Err(Error::invalid(format!(
        "no subdivision up to {MAX_SUBDIVISION}×{MAX_SUBDIVISION} kernels a texel reaches {}%: {MAX_SUBDIVISION}×{MAX_SUBDIVISION} {} kernels are predicted {:.2}% from the ground truth{hint}",
        100.0 * target,
        settings.kernel,
        100.0 * best
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rough() -> Roughness {
        Roughness {
            hessian: 0.04,
            third: 0.013,
            texel: 1.0,
        }
    }

    /// The paper's cut costs 1.1–1.3%; the plan keeps it where the target
    /// allows and widens it otherwise, and the prediction it reports is
    /// within the target.
    #[test]
    fn plans_meet_their_targets() {
        assert!((cut_error(3.0) - 0.0133).abs() < 1e-3);
        let linear = WaveSettings::default();
        let p = plan(&rough(), &linear, 0.5, 0.06).unwrap();
        assert_eq!((p.subdivide, p.position_cut), (2, 3.0), "{p:?}");
        let p = plan(&rough(), &linear, 0.5, 0.01).unwrap();
        assert!(p.subdivide > 2 && p.position_cut > 3.0, "{p:?}");
        assert!(p.predicted.total <= 0.01, "{p:?}");
        // One fewer kernel a side would not do.
        let fewer = rough().predict(&linear, p.subdivide - 1, 0.5).kernels;
        assert!(fewer >= 0.01 || cut_error(6.0).hypot(fewer) > 0.01);
        let curvature = WaveSettings {
            kernel: GaborKernel::Curvature,
            ..linear
        };
        let p = plan(&rough(), &curvature, 0.5, 0.01).unwrap();
        assert!(p.subdivide <= 2 && p.predicted.total <= 0.01, "{p:?}");
        // Out of reach, and nonsense.
        let smooth = Roughness {
            hessian: 0.4,
            ..rough()
        };
        assert!(plan(&smooth, &linear, 0.5, 0.005).is_err());
        assert!(plan(&rough(), &linear, 0.5, 1e-3).is_err());
        assert!(plan(&rough(), &linear, 0.5, 0.0).is_err());
        assert!(plan(&rough(), &linear, 0.5, f64::NAN).is_err());
    }
}
