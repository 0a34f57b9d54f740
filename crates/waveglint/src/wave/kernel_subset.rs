//! A few kernels of the Gaussian-only lobe, drawn by their weights: an
//! unbiased estimate of [`KernelLobe`](super::KernelLobe) that costs as
//! many terms as it has kernels (docs/kernel-lobe.md, "Drawn kernels").
//! Oracle: the lobe's own [`KernelLobe::density`](super::KernelLobe::density),
//! which is its expectation (`tests/kernel_lobe.rs`).
//!
//! The paper samples indirect light by picking one kernel of the coherence
//! area by its weight and then its Gaussian (§5, "Importance sampling").
//! [`KernelSubset`] keeps `m` such picks, so that the same mixture is both
//! sampled and evaluated at a path vertex:
//!
//! `p̂(ψ̄) = (1/m) Σ_{i<m} T_{k_i}(ψ̄ + ξ3 H'_{k_i})`,
//!
//! the kernels `k_i` drawn from `P_k` by the points of a shifted rank-1
//! lattice (`(i/m + u₀, i φ + u₁) mod 1`, φ the golden ratio's fractional
//! part), each of which alone is uniform, so that `E[p̂] = Σ_k P_k T_k = p`
//! exactly, with the stratification of the lattice.

use std::f64::consts::TAU;

use super::kernel_lobe::above;
use super::query::CUT_SIGMAS;
use crate::optics::Direction;

/// The most kernels a [`KernelSubset`] holds.
pub const MAX_DRAWN: usize = 16;

/// One drawn kernel: its Gaussian in ψ̄.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Drawn {
    /// The mean, `−ξ3 H'_k`.
    pub mean: [f64; 2],
    /// `Σ_k⁻¹` as `[xx, yy, xy]`.
    pub inv: [f64; 3],
    /// The Cholesky factor `L` of `Σ_k = L Lᵀ` as `[l11, l21, l22]`.
    pub chol: [f64; 3],
    /// `1/(2π √det Σ_k (1 − e^{−9/2}))`, T's normalisation.
    pub norm: f64,
}

impl Drawn {
    /// The kernel of mean `mean` and covariance `[xx, yy, xy]`.
    pub fn new(mean: [f64; 2], [xx, yy, xy]: [f64; 3], disc_mass: f64) -> Self {
        let det = xx * yy - xy * xy;
        let l11 = xx.sqrt();
        let l21 = xy / l11;
        Self {
            mean,
            inv: [yy / det, xx / det, -xy / det],
            chol: [l11, l21, (yy - l21 * l21).sqrt()],
            norm: 1.0 / (TAU * det.sqrt() * disc_mass),
        }
    }

    /// `T(ψ̄ − mean)`, 0 outside the ellipse `dᵀΣ⁻¹d ≤ 9` (3σ).
    fn term(&self, psi: [f64; 2]) -> f64 {
        let (dx, dy) = (psi[0] - self.mean[0], psi[1] - self.mean[1]);
        let [a, b, c] = self.inv;
        let q = a * dx * dx + b * dy * dy + 2.0 * c * dx * dy;
        if q <= CUT_SIGMAS * CUT_SIGMAS {
            self.norm * (-0.5 * q).exp()
        } else {
            0.0
        }
    }
}

/// `m` kernels of a [`KernelLobe`](super::KernelLobe) at one x_c, ω_i and
/// λ, drawn by their weights ([`KernelLobe::draw`](super::KernelLobe::draw)):
/// a mixture that is sampled and evaluated like the lobe, whose expectation
/// over the draw is the lobe.
#[derive(Clone, Debug)]
pub struct KernelSubset {
    pub(super) incident: Direction,
    pub(super) kernels: [Drawn; MAX_DRAWN],
    pub(super) len: usize,
    /// `1 − e^{−9/2}`.
    pub(super) disc_mass: f64,
}

impl KernelSubset {
    /// How many kernels it holds.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether it holds none (never, for a subset that
    /// [`KernelLobe::draw`](super::KernelLobe::draw) made).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// `p̂(ψ̄) = (1/m) Σ_i T_{k_i}(ψ̄ + ξ3 H'_{k_i})` for ψ̄ = xy of ω_i + ω_o,
    /// per unit ψ̄ area: the subset's BRDF in 1/sr, as
    /// [`KernelLobe::density`](super::KernelLobe::density) is the lobe's.
    /// 0 for an ω_o not a finite direction above the surface.
    #[must_use]
    pub fn density(&self, outgoing: Direction) -> f64 {
        if !above(outgoing) {
            return 0.0;
        }
        let psi = [self.incident.x + outgoing.x, self.incident.y + outgoing.y];
        let sum: f64 = self.kernels[..self.len].iter().map(|k| k.term(psi)).sum();
        sum / self.len as f64
    }

    /// ω_o drawn from the subset: `u[0]` picks one of its kernels, `u[1]` the
    /// radius `|z| = √(−2 ln(1 − u₁(1 − e^{−9/2})))` (the truncated Rayleigh
    /// CDF inverted) and `u[2]` the angle `2π u₂` of `z`, and `ψ̄ = mean + L z`
    /// ([`KernelLobe::sample`](super::KernelLobe::sample) is this for one
    /// kernel). Its density is [`KernelSubset::density`] per unit projected
    /// solid angle. `None` below the horizon or for a `u` outside [0, 1).
    #[must_use]
    pub fn sample(&self, u: [f64; 3]) -> Option<Direction> {
        if !u.iter().all(|v| (0.0..1.0).contains(v)) {
            return None;
        }
        let k = &self.kernels[((u[0] * self.len as f64) as usize).min(self.len - 1)];
        let radius = (-2.0 * (-u[1] * self.disc_mass).ln_1p()).sqrt();
        let (sin, cos) = (TAU * u[2]).sin_cos();
        let (zx, zy) = (radius * cos, radius * sin);
        let [l11, l21, l22] = k.chol;
        let psi = [k.mean[0] + l11 * zx, k.mean[1] + l21 * zx + l22 * zy];
        Direction::in_disc(psi[0] - self.incident.x, psi[1] - self.incident.y)
    }
}

/// The `i`-th of `m` points of the lattice shifted by `u`.
pub(super) fn lattice_point(i: usize, m: usize, u: [f64; 2]) -> [f64; 2] {
    const PHI: f64 = 0.618_033_988_749_894_9;
    let frac = |x: f64| x - x.floor();
    [
        frac(u[0] + i as f64 / m as f64),
        frac(u[1] + i as f64 * PHI),
    ]
}
