//! # waveglint
//!
//! Wave-optics reflection from micron-scale surface detail: the system of
//! Yan, Hašan, Walter, Marschner and Ramamoorthi, "Rendering Specular
//! Microgeometry with Wave Optics", ACM TOG 37(4), SIGGRAPH 2018.
//!
//! - [`heightfield`]: periodic grids of heights in µm: load, generate, preview.
//! - [`optics`]: the five diffraction models and directions.
//! - [`wave`]: the BRDF of one coherence area, by Gabor kernels with pruning,
//!   by brute force, for whole lobes as one matrix product, and by FFT (the
//!   ground truth).
//! - [`lobe`]: images of the BRDF over the projected hemisphere.
//! - [`geometric`]: the geometric-optics comparison (Yan et al. 2016).
//! - [`simd`]: the vector instruction set the hot loops run with.
//!
//! The conventions and formulas are in `docs/physics.md`, the layout and
//! each fast path's oracle in `docs/architecture.md`.
//!
//! # Example
//!
//! The BRDF of one coherence area of a generated surface, by the pruned Gabor
//! evaluator and by brute force:
//!
//! ```
//! use waveglint::heightfield::Isotropic;
//! use waveglint::optics::Direction;
//! use waveglint::wave::{Optics, Query, WaveBrdf, WaveSettings};
//!
//! let hf = Isotropic::default().generate(128, 128, 1.0, 7)?; // 128² texels of 1 µm
//! let brdf = WaveBrdf::new(&hf, WaveSettings::default())?; // R-OHS, σ_c = 10 µm
//! let q = Query {
//!     center: [64.0, 64.0],                      // x_c in µm
//!     incident: Direction::from_xy(0.2, 0.1)?,   // ω_i, towards the light
//!     outgoing: Direction::from_xy(-0.2, -0.1)?, // ω_o, the mirror direction
//!     wavelength: 0.5,                           // λ in µm
//! };
//! let fast = brdf.eval(Optics::Wave, &q)?;
//! let slow = brdf.eval(Optics::Brute, &q)?;
//! assert!((fast - slow).abs() <= 2e-3 * slow);
//! # Ok::<(), waveglint::Error>(())
//! ```
//!
//! Many point queries at once go faster through
//! [`WaveBrdf::eval_batch`](wave::WaveBrdf::eval_batch), which evaluates them
//! in an order that shares cache; whole lobes through [`lobe`] (fastest by
//! [`Optics::Grid`](wave::Optics::Grid) where the model allows); a fixed
//! wavelength's queries faster with the phase tables of
//! [`WaveBrdf::with_wavelengths`](wave::WaveBrdf::with_wavelengths).

pub mod atomic;
mod disc;
pub mod error;
pub mod geometric;
pub mod heightfield;
pub mod image;
pub mod lobe;
pub mod memory;
pub mod optics;
mod quadtree;
pub mod simd;
pub mod wave;

pub use error::{Error, Result};
pub use heightfield::Heightfield;
