//! BSDFs, named by their scene `type` as in Mitsuba 3.

pub mod conductor;
pub mod diffuse;
pub mod fresnel;
pub mod glint;
pub mod microgeometry;
pub mod roughconductor;
pub mod wave;

pub use conductor::Conductor;
pub use diffuse::Diffuse;
pub use fresnel::{ConductorFresnel, Ior};
pub use glint::Glint;
pub use microgeometry::Microgeometry;
pub use roughconductor::{Distribution, RoughConductor};
pub use wave::Wave;

/// The closed set of BSDFs a scene can use.
#[derive(Clone, Debug, PartialEq)]
pub enum Bsdf {
    Diffuse(Diffuse),
    Conductor(Conductor),
    RoughConductor(RoughConductor),
    Wave(Wave),
    Glint(Glint),
}

/// A BSDF and whether it reflects from both sides (Mitsuba's `twosided`
/// wrapper); BSDFs are one-sided otherwise, black from behind.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub bsdf: Bsdf,
    pub two_sided: bool,
}
