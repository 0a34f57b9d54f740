//! Reading the Python layer's arrays: C-contiguous float64 arrays of the
//! shapes it promises, checked again here so that a direct caller of the
//! native module gets an exception, never a crash.

use numpy::{PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::PyResult;
use waveglint::optics::Direction;

use crate::errors::invalid;

/// The rows of an (N, `width`) array as a slice of N·`width` values.
pub fn rows<'a>(a: &'a PyReadonlyArray2<'_, f64>, width: usize, what: &str) -> PyResult<&'a [f64]> {
    let shape = a.shape();
    if shape[1] != width {
        return Err(invalid(format!(
            "{what} must have shape (N, {width}), not ({}, {})",
            shape[0], shape[1]
        )));
    }
    a.as_slice()
        .map_err(|_| invalid(format!("{what} must be C-contiguous")))
}

/// A 1-D array as a slice.
pub fn values<'a>(a: &'a PyReadonlyArray1<'_, f64>, what: &str) -> PyResult<&'a [f64]> {
    a.as_slice()
        .map_err(|_| invalid(format!("{what} must be C-contiguous")))
}

/// Unit vectors (x, y, z) with z > 0 as directions.
pub fn directions(v: &[f64], what: &str) -> PyResult<Vec<Direction>> {
    v.chunks_exact(3)
        .map(|d| {
            let (x, y, z) = (d[0], d[1], d[2]);
            let norm = (x * x + y * y + z * z).sqrt();
            if !(x.is_finite() && y.is_finite() && z.is_finite()) {
                Err(invalid(format!(
                    "{what} must be finite, not ({x}, {y}, {z})"
                )))
            } else if (norm - 1.0).abs() > 1e-6 || z <= 0.0 {
                Err(invalid(format!(
                    "{what} ({x}, {y}, {z}) is not a unit vector above the surface (z > 0)"
                )))
            } else {
                Ok(Direction { x, y, z })
            }
        })
        .collect()
}

/// Points (x, y) of an (N, 2) slice.
pub fn points(v: &[f64]) -> Vec<[f64; 2]> {
    v.chunks_exact(2).map(|p| [p[0], p[1]]).collect()
}
