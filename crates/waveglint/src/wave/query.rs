//! The query every evaluator answers: one coherence area, two directions, one wavelength.

use std::f64::consts::PI;

use super::kernel::GaborKernel;
use super::Optics;
use crate::error::{Error, Result};
use crate::optics::{Direction, Model};

/// Gaussians are cut at this many standard deviations, in position (the
/// coherence kernel, unless [`WaveSettings::position_cut`] says otherwise)
/// and in direction (each Gabor kernel's transform), as in the paper (§5).
pub const CUT_SIGMAS: f64 = 3.0;

/// The range [`WaveSettings::position_cut`] may take, in σ_c.
pub const POSITION_CUTS: std::ops::RangeInclusive<f64> = 2.0..=6.0;

/// What the BRDF of one coherence area depends on besides the query itself.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaveSettings {
    /// The diffraction model.
    pub model: Model,
    /// σ_c, the standard deviation of the Gaussian coherence kernel, in µm.
    pub coherence: f64,
    /// The expansion of the height each Gabor kernel keeps.
    pub kernel: GaborKernel,
    /// Kernels farther than this many σ_c from x_c are left out: the paper's
    /// [`CUT_SIGMAS`] = 3, which costs about e^{−c²/2} = 1.1% relative L2
    /// against the uncut sum (docs/physics.md, "Accuracy"); a larger cut for
    /// a tighter `--accuracy` (`wave::accuracy`).
    pub position_cut: f64,
}

impl Default for WaveSettings {
    fn default() -> Self {
        Self {
            model: Model::Rohs,
            coherence: 10.0,
            kernel: GaborKernel::default(),
            position_cut: CUT_SIGMAS,
        }
    }
}

impl WaveSettings {
    /// Whether a whole lobe can be one matrix product (`Optics::Grid`): the
    /// model's reflection function R(s) is the same for every pair of
    /// directions (OHS, R-OHS) and the kernels are linear (a curvature
    /// kernel's Hessian couples ψ̄x and ψ̄y, so its term does not factor
    /// into a row and a column part).
    #[must_use]
    pub fn evaluates_grids(&self) -> bool {
        !self.model.depends_on_directions() && self.kernel == GaborKernel::Linear
    }

    /// The evaluator of a whole lobe when none is asked for: the grid
    /// product where it applies (the brute-force terms, every pixel at
    /// once), else the pruned Gabor evaluator.
    #[must_use]
    pub fn lobe_optics(&self) -> Optics {
        if self.evaluates_grids() {
            Optics::Grid
        } else {
            Optics::Wave
        }
    }

    /// Checks that σ_c is a positive number and the position cut lies in
    /// [`POSITION_CUTS`].
    pub fn validate(&self) -> Result<()> {
        if !(self.coherence.is_finite() && self.coherence > 0.0) {
            return Err(Error::invalid(format!(
                "coherence σ_c = {} µm is not a positive number",
                self.coherence
            )));
        }
        if !POSITION_CUTS.contains(&self.position_cut) {
            return Err(Error::invalid(format!(
                "position cut {} σ_c is not within {} to {} σ_c",
                self.position_cut,
                POSITION_CUTS.start(),
                POSITION_CUTS.end()
            )));
        }
        Ok(())
    }
}

/// `Ok` if the wavelength λ (µm) is a positive number.
pub fn check_wavelength(wavelength: f64) -> Result<()> {
    if wavelength.is_finite() && wavelength > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(format!(
            "wavelength {wavelength} µm is not a positive number"
        )))
    }
}

/// One BRDF query: the centre x_c of the coherence kernel (µm), the incident
/// direction ω_i (towards the light), the outgoing direction ω_o (towards the
/// viewer) and the wavelength λ (µm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Query {
    pub center: [f64; 2],
    pub incident: Direction,
    pub outgoing: Direction,
    pub wavelength: f64,
}

impl Query {
    /// Checks that the centre is finite and the wavelength a positive number.
    pub fn validate(&self) -> Result<()> {
        check_wavelength(self.wavelength)?;
        if !(self.center[0].is_finite() && self.center[1].is_finite()) {
            return Err(Error::invalid("the query centre must be finite"));
        }
        Ok(())
    }

    /// ψ = ω_i + ω_o.
    #[must_use]
    pub fn psi(&self) -> [f64; 3] {
        [
            self.incident.x + self.outgoing.x,
            self.incident.y + self.outgoing.y,
            self.incident.z + self.outgoing.z,
        ]
    }
}

/// σ_k, the standard deviation of a Gabor kernel on texels of side `texel`
/// µm: l/2 (docs/physics.md, "The Gabor term").
#[inline]
#[must_use]
pub(crate) fn kernel_sigma(texel: f64) -> f64 {
    0.5 * texel
}

/// The per-query constants of the Gabor term (docs/physics.md, "The Gabor
/// term"),
/// `T_k = w_k l² ξ2 exp(−2π²σ_k²|ψ̄ + ξ3 H'_k|²/λ²) exp(−i2π(ξ3 H_k + ψ̄·(m_k − x_c))/λ)`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TermConstants {
    pub model: Model,
    pub psi: [f64; 3],
    pub xi1: f64,
    pub xi3: f64,
    /// λ, in µm: the key of the per-texel phase tables.
    pub wavelength: f64,
    pub inv_lambda: f64,
    /// 1 / (2σ_c²), the coherence kernel's exponent factor.
    pub inv_two_sigma_c2: f64,
    /// 2π²σ_k²/λ², the directional exponent factor.
    pub dir_factor: f64,
    /// (l² / (√π σ_c))², the squared normalisation taken out of the sum.
    pub norm2: f64,
    /// The radius of the position cut, `position_cut`·σ_c.
    pub radius: f64,
    /// `CUT_SIGMAS·λ/(2πσ_k)`: how far the directional cut reaches beyond a
    /// slope box (docs/physics.md, "Pruning").
    pub grow: f64,
    /// With curvature kernels, `τ = σ_k² (2π/λ) ξ3`, the weight of the
    /// Hessian in `σ_k² A_k = I + iτH''_k` (docs/physics.md, "Curvature
    /// kernels"); `None` for linear kernels.
    pub tau: Option<f64>,
}

impl TermConstants {
    /// How far the directional cut reaches beyond a slope box whose kernels'
    /// Hessians have spectral radius at most `rho` (docs/physics.md,
    /// "Curvature kernels"): curvature widens a kernel's window, as a curved
    /// mirror spreads light, to `grow·√(1 + τ²ρ²)`; `grow` for linear
    /// kernels.
    #[inline]
    #[must_use]
    pub fn grow_with(&self, rho: f32) -> f64 {
        match self.tau {
            None => self.grow,
            Some(tau) => {
                let tr = tau * rho as f64;
                self.grow * (1.0 + tr * tr).sqrt()
            }
        }
    }

    /// The constants of query `q` on texels of side `texel` µm.
    pub fn new(q: &Query, settings: &WaveSettings, texel: f64) -> Self {
        let (ci, co) = (q.incident.z, q.outgoing.z);
        let sigma_k = kernel_sigma(texel);
        let sc = settings.coherence;
        let lambda = q.wavelength;
        let inv_lambda = 1.0 / lambda;
        let norm = texel * texel / (PI.sqrt() * sc);
        let xi3 = settings.model.xi3(ci, co);
        Self {
            model: settings.model,
            psi: q.psi(),
            xi1: settings.model.xi1(ci, co, lambda),
            xi3,
            wavelength: lambda,
            inv_lambda,
            inv_two_sigma_c2: 0.5 / (sc * sc),
            dir_factor: 2.0 * PI * PI * sigma_k * sigma_k / (lambda * lambda),
            norm2: norm * norm,
            radius: settings.position_cut * sc,
            grow: CUT_SIGMAS / (2.0 * PI * sigma_k * inv_lambda),
            tau: match settings.kernel {
                GaborKernel::Linear => None,
                GaborKernel::Curvature => Some(sigma_k * sigma_k * 2.0 * PI * inv_lambda * xi3),
            },
        }
    }
}
