//! Reading the Python layer's arrays: C-contiguous float64 arrays, their
//! shapes and values checked here (the Python layer only broadcasts them),
//! so that any caller gets an exception, never a crash.

use numpy::{PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::PyResult;
use waveglint::optics::Direction;

use crate::errors::{invalid, to_py};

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

/// Directions from the rows of an (N, 2) array of projections (x, y)
/// inside the unit disc ([`Direction::from_xy`]) or an (N, 3) array of
/// vectors with z > 0, normalised.
pub fn directions(a: &PyReadonlyArray2<'_, f64>, what: &str) -> PyResult<Vec<Direction>> {
    let width = a.shape()[1];
    if width != 2 && width != 3 {
        return Err(invalid(format!(
            "{what} must have shape (N, 2) or (N, 3), not ({}, {width})",
            a.shape()[0]
        )));
    }
    rows(a, width, what)?
        .chunks_exact(width)
        .map(|d| {
            if !d.iter().all(|v| v.is_finite()) {
                return Err(invalid(format!("{what} must be finite, not {d:?}")));
            }
            if let [x, y] = *d {
                return Direction::from_xy(x, y).map_err(to_py);
            }
            let (x, y, z) = (d[0], d[1], d[2]);
            let norm = (x * x + y * y + z * z).sqrt();
            if z > 0.0 {
                Ok(Direction {
                    x: x / norm,
                    y: y / norm,
                    z: z / norm,
                })
            } else {
                Err(invalid(format!(
                    "{what} ({x}, {y}, {z}) does not point above the surface (z > 0)"
                )))
            }
        })
        .collect()
}

/// Points (x, y) of an (N, 2) slice.
pub fn points(v: &[f64]) -> Vec<[f64; 2]> {
    v.chunks_exact(2).map(|p| [p[0], p[1]]).collect()
}
