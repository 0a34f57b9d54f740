//! `conductor`: a smooth metal, a perfect mirror scaled by Fresnel.
//!
//! | parameter            | type             | default | meaning                                           |
//! |----------------------|------------------|---------|---------------------------------------------------|
//! | material             | string           | none    | Al, Ag, Au, Cu, Fe (published tables) or none (F = 1) |
//! | eta, k               | float, spectrum  | —       | complex IOR η + iκ instead of `material`          |
//! | specular_reflectance | rgb, float       | 1       | a factor on F                                     |
//!
//! Its BRDF is a Dirac delta, so point lights, which are deltas too, never
//! reach the camera through it: it reflects nothing in a direct-light render.

use crate::bsdf::fresnel::ConductorFresnel;

/// A smooth conductor.
#[derive(Clone, Debug, PartialEq)]
pub struct Conductor {
    pub fresnel: ConductorFresnel,
}
