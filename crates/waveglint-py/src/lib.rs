//! The native part of the Python package `waveglint` (`waveglint._waveglint`):
//! thin classes over the library, called by the Python layer in
//! `python/waveglint/`, which checks and broadcasts the arrays. Every
//! library error becomes a Python exception with the library's sentence
//! (`errors.rs`); long work runs with the GIL released.

mod arrays;
mod brdf;
mod errors;
mod heightfield;
mod render;
mod spectrum;

use pyo3::prelude::*;

/// Huge pages behind the large tables renders read at random, as in the
/// `waveglint` program (BENCHMARKS.md, "Table 1 on the AVX2 host, and huge
/// pages …").
#[global_allocator]
static ALLOC: waveglint::memory::HugePageAlloc = waveglint::memory::HugePageAlloc;

#[pymodule]
fn _waveglint(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<heightfield::PyHeightfield>()?;
    m.add_class::<brdf::PyWaveBrdf>()?;
    m.add_class::<brdf::PyGeometricBrdf>()?;
    m.add_class::<render::PyScene>()?;
    m.add_function(wrap_pyfunction!(render::assemble, m)?)?;
    m.add_function(wrap_pyfunction!(render::check_outputs, m)?)?;
    m.add_function(wrap_pyfunction!(render::animation_defines, m)?)?;
    m.add_function(wrap_pyfunction!(render::check_settings, m)?)?;
    m.add_function(wrap_pyfunction!(heightfield::generator_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(spectrum::spectral_wavelengths, m)?)?;
    m.add_function(wrap_pyfunction!(spectrum::spectrum_to_rgb, m)?)?;
    m.add_function(wrap_pyfunction!(spectrum::conductor_ior, m)?)?;
    m.add("GENERATORS", waveglint::heightfield::GENERATORS.to_vec())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
