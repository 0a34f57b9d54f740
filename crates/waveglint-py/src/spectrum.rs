//! Spectra: the library's wavelength bins, their colour, and the metals'
//! complex index of refraction.

use numpy::{Complex64, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use waveglint::optics::{BinSpacing, Metal, SpectralSampling};

use crate::arrays::{rows, values};
use crate::errors::{invalid, to_py};

/// The K sample wavelengths (µm) of `bins` bins over 0.36–0.83 µm, equal in
/// 1/λ ("wavenumber", the default, as `render` and `lobe(spectral=…)` take
/// them) or in λ ("wavelength", the paper's).
#[pyfunction]
#[pyo3(signature = (bins=SpectralSampling::DEFAULT_BINS, spacing="wavenumber"))]
pub fn spectral_wavelengths(bins: usize, spacing: &str) -> PyResult<Vec<f64>> {
    let spacing: BinSpacing = spacing.parse().map_err(to_py)?;
    Ok(SpectralSampling::with_spacing(bins, spacing)
        .map_err(to_py)?
        .wavelengths()
        .to_vec())
}

/// The bins whose sample wavelengths are `wavelengths`.
fn sampling_of(wavelengths: &[f64]) -> PyResult<SpectralSampling> {
    let k = wavelengths.len();
    for spacing in [BinSpacing::Wavelength, BinSpacing::Wavenumber] {
        if let Ok(s) = SpectralSampling::with_spacing(k, spacing) {
            let same = s
                .wavelengths()
                .iter()
                .zip(wavelengths)
                .all(|(a, b)| (a - b).abs() <= 1e-9);
            if same {
                return Ok(s);
            }
        }
    }
    Err(invalid(format!(
        "the {k} wavelengths are not the samples of {k} bins over 0.36–0.83 µm; \
         take them from spectral_wavelengths({k}) (or its spacing=\"wavelength\")"
    )))
}

/// Linear sRGB (N, 3) of spectra (N, K) sampled at the K `wavelengths` of
/// `spectral_wavelengths(K, …)`, each value constant over its bin.
#[pyfunction]
pub fn spectrum_to_rgb<'py>(
    py: Python<'py>,
    spectra: PyReadonlyArray2<'py, f64>,
    wavelengths: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let lambdas = values(&wavelengths, "wavelengths")?;
    let sampling = sampling_of(lambdas)?;
    let v = rows(&spectra, lambdas.len(), "spectra")?;
    let rgb: Vec<f64> = v
        .chunks_exact(lambdas.len())
        .flat_map(|s| sampling.to_rgb(s))
        .collect();
    let n = rgb.len() / 3;
    PyArray1::from_vec(py, rgb).reshape([n, 3])
}

/// The complex index of refraction η + ik of `material` (Al, Ag, Au, Cu,
/// Fe) at `wavelengths` (µm).
#[pyfunction]
pub fn conductor_ior<'py>(
    py: Python<'py>,
    material: &str,
    wavelengths: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
    let metal: Metal = material.parse().map_err(to_py)?;
    let lambdas = values(&wavelengths, "wavelengths")?;
    let (lo, hi) = metal.range_um();
    if let Some(l) = lambdas.iter().find(|l| !(lo..=hi).contains(*l)) {
        return Err(invalid(format!(
            "wavelength {l} µm is outside the {} table's {lo}–{hi} µm",
            metal.symbol()
        )));
    }
    let ior = lambdas.iter().map(|&l| metal.ior(l)).collect();
    Ok(PyArray1::from_vec(py, ior))
}
