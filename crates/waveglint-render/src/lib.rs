//! # waveglint-render
//!
//! Renders scenes whose surfaces carry wave-optics microgeometry (paper §5,
//! §6.2): Mitsuba-3-style XML scenes ([`scene`]), analytic shapes and meshes
//! in a BVH ([`shape`], [`mesh`], [`accel`]), point lights with shadow rays
//! ([`integrator`]), and on `wave` surfaces one coherence-area query of the
//! Gabor-kernel BRDF per camera sample ([`bsdf::wave`]).

pub mod accel;
pub mod bsdf;
pub mod camera;
pub mod emitter;
pub mod error;
pub mod film;
pub mod frame;
pub mod integrator;
pub mod mesh;
pub mod ray;
pub mod render;
pub mod sampler;
pub mod scene;
pub mod shape;
pub mod spectrum_mode;

pub use error::{Error, Result};
pub use film::{Crop, Image};
pub use integrator::{RenderSettings, SurfaceOptics};
pub use ray::Ray;
pub use render::render;
pub use scene::Scene;
pub use spectrum_mode::Wavelengths;
