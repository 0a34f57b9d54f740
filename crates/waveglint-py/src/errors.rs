//! Library errors as Python exceptions: a file that cannot be read or
//! written is an `OSError` (`FileNotFoundError` when it is missing), every
//! other error a `ValueError`, each with the sentence the CLI prints.

use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyValueError};
use pyo3::PyErr;

/// The Python exception for `e`.
pub fn to_py(e: waveglint::Error) -> PyErr {
    match &e {
        waveglint::Error::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(e.to_string())
        }
        waveglint::Error::Io { .. } => PyOSError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// A `ValueError` with `message`.
pub fn invalid(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}
