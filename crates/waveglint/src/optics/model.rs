//! The five scalar diffraction models (docs/physics.md, "The five models"; paper Fig. 6).

use std::fmt;
use std::str::FromStr;

use crate::error::{Error, Result};

/// A scalar diffraction model: the coefficients ξ1, ξ2, ξ3 of paper eq. 4,
/// `f_r = (ξ1 / A_c) |∫ w(s − x_c) ξ2 e^{−i2π ξ3 H(s)/λ} e^{−i2π ψ̄·s/λ} ds|²`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Model {
    /// Original Harvey–Shack: ξ1 = c_o/(λ² c_i), ξ2 = 1, ξ3 = 2. Not reciprocal.
    Ohs,
    /// Generalised Harvey–Shack: ξ1 = c_o/(λ² c_i), ξ2 = 1, ξ3 = c_i + c_o. Not reciprocal.
    Ghs,
    /// Reciprocal OHS, the paper's default: ξ1 = (c_i + c_o)²/(4λ² c_i c_o), ξ2 = 1, ξ3 = 2.
    Rohs,
    /// Reciprocal GHS: ξ1 = (c_i + c_o)²/(4λ² c_i c_o), ξ2 = 1, ξ3 = c_i + c_o.
    Rghs,
    /// Kirchhoff: ξ1 = 1/(4λ² c_i c_o), ξ2 = ψ·m/m.z per kernel, ξ3 = c_i + c_o.
    Kirchhoff,
}

impl Model {
    /// Every model, in the order of the paper's table.
    pub const ALL: [Model; 5] = [
        Model::Ohs,
        Model::Ghs,
        Model::Rohs,
        Model::Rghs,
        Model::Kirchhoff,
    ];

    /// ξ1 for cosines `ci`, `co` and wavelength `lambda` (µm); units 1/µm².
    #[must_use]
    pub fn xi1(self, ci: f64, co: f64, lambda: f64) -> f64 {
        let l2 = lambda * lambda;
        match self {
            Model::Ohs | Model::Ghs => co / (l2 * ci),
            Model::Rohs | Model::Rghs => (ci + co) * (ci + co) / (4.0 * l2 * ci * co),
            Model::Kirchhoff => 1.0 / (4.0 * l2 * ci * co),
        }
    }

    /// ξ3, the factor of the height in the phase.
    #[must_use]
    pub fn xi3(self, ci: f64, co: f64) -> f64 {
        match self {
            Model::Ohs | Model::Rohs => 2.0,
            Model::Ghs | Model::Rghs | Model::Kirchhoff => ci + co,
        }
    }

    /// ξ2 of a kernel with slope `slope` = (H'x, H'y) for ψ = ω_i + ω_o:
    /// 1, or for Kirchhoff ψ·m/m.z = ψ_z − ψ̄·H' with m ∝ (−H'x, −H'y, 1).
    #[inline]
    #[must_use]
    pub fn xi2(self, psi: [f64; 3], slope: [f64; 2]) -> f64 {
        match self {
            Model::Kirchhoff => psi[2] - psi[0] * slope[0] - psi[1] * slope[1],
            _ => 1.0,
        }
    }

    /// Whether ξ2 varies from kernel to kernel (only Kirchhoff's does).
    #[must_use]
    pub fn xi2_varies(self) -> bool {
        self == Model::Kirchhoff
    }

    /// Whether ξ3 depends on the directions (and ξ2 on the surface), so that
    /// the reflection function R(s) differs from one outgoing direction to the next.
    #[must_use]
    pub fn depends_on_directions(self) -> bool {
        matches!(self, Model::Ghs | Model::Rghs | Model::Kirchhoff)
    }

    /// Whether `f_r(ω_i, ω_o) = f_r(ω_o, ω_i)`.
    #[must_use]
    pub fn is_reciprocal(self) -> bool {
        !matches!(self, Model::Ohs | Model::Ghs)
    }

    /// The name used on the command line and in scene files.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Model::Ohs => "ohs",
            Model::Ghs => "ghs",
            Model::Rohs => "rohs",
            Model::Rghs => "rghs",
            Model::Kirchhoff => "kirchhoff",
        }
    }
}

impl fmt::Display for Model {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Model {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Model::ALL
            .into_iter()
            .find(|m| m.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| {
                Error::invalid(format!(
                    "unknown model '{s}'; expected one of ohs, ghs, rohs, rghs, kirchhoff"
                ))
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At the mirror configuration of a flat surface, ∫ f_r cosθ_o dω_o = ξ1 ξ2² λ²
    /// (docs/physics.md, "Energy"), which is 1 for every model.
    #[test]
    fn flat_energy_factor_is_one_at_mirror() {
        for m in Model::ALL {
            for c in [1.0, 0.8, 0.3] {
                let lambda = 0.55;
                let xi2 = m.xi2([0.0, 0.0, 2.0 * c], [0.0, 0.0]);
                let e = m.xi1(c, c, lambda) * xi2 * xi2 * lambda * lambda;
                assert!((e - 1.0).abs() < 1e-12, "{m}: c = {c}: {e}");
            }
        }
    }

    #[test]
    fn parses_names() {
        for m in Model::ALL {
            assert_eq!(m.name().parse::<Model>().unwrap(), m);
        }
        assert!("he".parse::<Model>().is_err());
    }
}
