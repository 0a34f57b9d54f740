//! Which expansion of the height each Gabor kernel keeps inside its texel
//! (docs/physics.md, "The Gabor term" and "Curvature kernels").

use std::fmt;
use std::str::FromStr;

use crate::error::{Error, Result};

/// The order of the height's Taylor expansion around a kernel's centre
/// m_k, `H(s) ≈ H_k + H'_k·u (+ ½ uᵀ H''_k u)`, `u = s − m_k`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum GaborKernel {
    /// First order, as the paper (eqs. 7–17) and the authors' code: each
    /// kernel a tilted plane.
    #[default]
    Linear,
    /// Second order: each kernel also keeps its texel's Hessian, which still
    /// integrates in closed form (a Gaussian times a quadratic phase is a
    /// complex Gaussian): more accurate at the same kernel count.
    Curvature,
}

impl GaborKernel {
    /// Both kernels.
    pub const ALL: [GaborKernel; 2] = [GaborKernel::Linear, GaborKernel::Curvature];

    /// The name used on the command line and in scene files.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            GaborKernel::Linear => "linear",
            GaborKernel::Curvature => "curvature",
        }
    }
}

impl fmt::Display for GaborKernel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for GaborKernel {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        GaborKernel::ALL
            .into_iter()
            .find(|k| k.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| {
                Error::invalid(format!(
                    "unknown kernel '{s}'; expected one of linear, curvature"
                ))
            })
    }
}
