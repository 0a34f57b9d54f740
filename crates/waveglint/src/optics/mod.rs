//! Optics shared by every evaluator: directions, the diffraction models, spectral
//! sampling, and the Fresnel reflectance of metals.

mod direction;
mod fresnel;
mod metal;
mod model;
mod spectrum;
mod table;

pub use direction::Direction;
pub use fresnel::conductor_reflectance;
pub use metal::Metal;
pub use model::Model;
pub use spectrum::{BinSpacing, SpectralSampling};
