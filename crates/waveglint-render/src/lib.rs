//! # waveglint-render
//!
//! Renders scenes whose surfaces carry wave-optics microgeometry (paper §5,
//! §6.2): Mitsuba-3-style XML scenes ([`scene`]), analytic shapes and meshes
//! in a BVH ([`shape`], [`mesh`], [`accel`]), BSDFs with eval, sample and
//! pdf ([`bsdf`]), emitters ([`emitter`]), the `direct` and `path`
//! integrators with the paper's three components ([`integrator`]), spectra
//! along every path ([`spectrum`]), and on `wave` surfaces one
//! coherence-area query of the Gabor-kernel BRDF per camera sample for
//! direct point light, the Gaussian lobe of its kernels for the rest
//! ([`bsdf::wave`]). See docs/rendering.md.

pub mod accel;
pub mod animation;
pub mod bsdf;
pub mod camera;
pub mod distribution;
pub mod emitter;
pub mod error;
pub mod film;
pub mod filter;
pub mod frame;
pub mod integrator;
pub mod mesh;
pub mod parts;
pub mod prepared;
pub mod ray;
pub mod render;
pub mod sampler;
pub mod scene;
pub mod shape;
pub mod spectrum;
pub mod texture;
pub mod warp;

pub use error::{Error, Result};
pub use film::{Crop, Image, Layer};
pub use integrator::{Integrator, Passes, RenderSettings, SurfaceOptics, COMPONENT_NAMES};
pub use ray::Ray;
pub use render::{render, render_counted, render_prepared, RenderStats};
pub use scene::Scene;
pub use spectrum::{SampledSpectrum, Wavelengths};
