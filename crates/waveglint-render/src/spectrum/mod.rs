//! Spectra along a path (pbrt-v4's SampledWavelengths / SampledSpectrum).
//!
//! A render evaluates every surface at the same fixed wavelengths
//! ([`Wavelengths`]): the K bins of a spectral render, or the one wavelength
//! of a single-wavelength render. A path carries its throughput as one value
//! per wavelength ([`SampledSpectrum`]) and becomes a colour once per camera
//! sample ([`Wavelengths::to_rgb`]). RGB reflectances and emitter colours of a
//! scene are turned into smooth spectra at those wavelengths by
//! [`upsample::Upsampler`] (Jakob and Hanika 2019).
//!
//! Every path carries all K bins rather than a hero wavelength: the wave BRDF
//! evaluates all K in one traversal of its hierarchy (pruned with the longest
//! wavelength, paper §5), so K bins cost far less than K paths, and the
//! colour has no wavelength-sampling noise. See docs/rendering.md.

mod sampled;
pub mod upsample;
mod wavelengths;

pub use sampled::{SampledSpectrum, MAX_WAVELENGTHS};
pub use upsample::Upsampler;
pub use wavelengths::Wavelengths;
