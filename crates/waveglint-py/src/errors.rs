//! Library errors as Python exceptions: a file that cannot be read or
//! written is an `OSError` (`FileNotFoundError` when it is missing), every
//! other error a `ValueError`, each with the sentence the CLI prints.

use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyValueError};
use pyo3::PyErr;

/// The Python exception for `e`.
pub fn to_py(e: waveglint::Error) -> PyErr {
    match &e {
        waveglint::Error::Io { source, .. } => io(source, e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// The renderer's errors, likewise; its errors of the library as [`to_py`].
pub fn render_to_py(e: waveglint_render::Error) -> PyErr {
    match e {
        waveglint_render::Error::Io { ref source, .. } => io(source, e.to_string()),
        waveglint_render::Error::Physics(lib) => to_py(lib),
        other => PyValueError::new_err(other.to_string()),
    }
}

/// `FileNotFoundError` for a missing file, else `OSError`, with `message`.
fn io(source: &std::io::Error, message: String) -> PyErr {
    if source.kind() == std::io::ErrorKind::NotFound {
        PyFileNotFoundError::new_err(message)
    } else {
        PyOSError::new_err(message)
    }
}

/// A `ValueError` with `message`.
pub fn invalid(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}
