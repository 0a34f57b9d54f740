//! Integrators, named by their scene `type` as in Mitsuba 3: [`Direct`]
//! (`direct`) and [`Path`] (`path`), and the paper's split of a frame into
//! three components (§5, "Practical rendering pipeline"):
//!
//! 1. **point_direct**: direct light from point-like emitters (point, spot,
//!    directional: every delta emitter), with the full BRDF of `wave` and
//!    `glint` surfaces, on the render's direct samples (`--spp`, the paper's
//!    regular sub-pixel grid of 4–25 samples);
//! 2. **point_indirect**: light from those emitters after at least one
//!    bounce;
//! 3. **other_light**: all other light (environment, area emitters), direct
//!    and indirect, including emitters seen directly.
//!
//! Components 2 and 3 come from their own samples (`--spp-indirect`, 256–1024
//! in the paper) and see `wave` and `glint` surfaces through the Gaussian
//! lobe of their kernels ([`Lobe::Kernels`](crate::bsdf::Lobe)), which is
//! also what paths sample there. The frame is their sum; each is an EXR layer
//! of its own. Every technique pair that can meet (BSDF sampling and emitter
//! sampling of a non-delta emitter) is combined by multiple importance
//! sampling with the power heuristic, as Mitsuba does.

mod direct;
mod path;
pub(crate) mod point;

pub use direct::Direct;
pub use path::Path;

use crate::error::{Error, Result};
use crate::spectrum::Wavelengths;

/// How `wave` surfaces are evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SurfaceOptics {
    /// Wave optics, as the scene says.
    #[default]
    Wave,
    /// Geometric optics on the same heightfields: every `wave` BSDF renders
    /// as a `glint` with the same surface, σ_c and metal (the paper's bottom
    /// row of Fig. 12).
    Geometric,
}

/// The closed set of integrators a scene can name, with their parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Integrator {
    Direct(Direct),
    Path(Path),
}

impl Default for Integrator {
    /// Mitsuba's default: `path` with its defaults.
    fn default() -> Self {
        Integrator::Path(Path::default())
    }
}

impl Integrator {
    /// Whether the integrator computes component 1 at all (a path of
    /// `max_depth` 0 or 1 ends before any bounce).
    #[must_use]
    pub fn has_point_direct(&self) -> bool {
        match self {
            Integrator::Direct(_) => true,
            Integrator::Path(p) => p.max_depth < 0 || p.max_depth >= 2,
        }
    }

    /// Whether the integrator computes components 2 and 3 in a scene with
    /// delta emitters (`delta`) and others (`other`): they need a non-delta
    /// emitter, or a delta one and a path that bounces. Only they sample
    /// BSDFs or ask `wave` and `glint` for their kernel lobes.
    #[must_use]
    pub fn lights_beyond_point_direct(&self, delta: bool, other: bool) -> bool {
        other || (matches!(self, Integrator::Path(_)) && delta)
    }
}

/// Which of the paper's components a render computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Passes {
    /// All three (the frame).
    #[default]
    All,
    /// Component 1 only, from the direct samples (Table 1's "Direct").
    Direct,
    /// Components 2 and 3 only, from the indirect samples (Table 1's
    /// "Indirect + env.").
    Indirect,
}

impl std::str::FromStr for SurfaceOptics {
    type Err = Error;
    /// `wave` or `geometric`, as the command line's `--optics`.
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "wave" => Ok(SurfaceOptics::Wave),
            "geometric" => Ok(SurfaceOptics::Geometric),
            _ => Err(Error::Invalid(format!(
                "'{s}' is not one of wave, geometric"
            ))),
        }
    }
}

impl std::str::FromStr for Passes {
    type Err = Error;
    /// `all`, `direct` or `indirect`, as the command line's `--passes`.
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "all" => Ok(Passes::All),
            "direct" => Ok(Passes::Direct),
            "indirect" => Ok(Passes::Indirect),
            _ => Err(Error::Invalid(format!(
                "'{s}' is not one of all, direct, indirect"
            ))),
        }
    }
}

/// What a render computes besides the scene.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct RenderSettings {
    pub wavelengths: Wavelengths,
    pub optics: SurfaceOptics,
    /// Direct samples per pixel (component 1) instead of the scene's
    /// sampler's.
    pub sample_count: Option<u32>,
    /// Samples per pixel of components 2 and 3; by default the direct count.
    pub indirect_sample_count: Option<u32>,
    /// The seed of every random number.
    pub seed: u64,
    /// The components to compute; the others are black.
    pub passes: Passes,
}

/// The names of the components' EXR layers, in the paper's order.
pub const COMPONENT_NAMES: [&str; 3] = ["point_direct", "point_indirect", "other_light"];

/// The power heuristic (β = 2) weight of a technique of density `a` against
/// one of density `b` (Veach 1997), 0 where it is not finite.
#[must_use]
pub fn power_heuristic(a: f64, b: f64) -> f64 {
    let (a2, b2) = (a * a, b * b);
    let w = a2 / (a2 + b2);
    if w.is_finite() {
        w
    } else {
        0.0
    }
}
