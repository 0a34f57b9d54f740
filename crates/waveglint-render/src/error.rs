//! The renderer's error type.

use std::path::PathBuf;

/// Everything that can go wrong while loading or rendering a scene. Each
/// message is one line.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A scene file is wrong at a place: the file, the line and what is wrong
    /// there, naming the element (`<bsdf type="wave">`).
    #[error("{}:{line}: {message}", file.display())]
    Scene {
        file: PathBuf,
        line: u32,
        message: String,
    },
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A mesh file is malformed.
    #[error("{}: {message}", path.display())]
    Mesh { path: PathBuf, message: String },
    /// An error from the physics library (heightfields, BRDFs, images).
    #[error(transparent)]
    Physics(#[from] waveglint::Error),
    /// A caller's define (`-D name=value`) is wrong: it names nothing in the
    /// scene, or its value is bad where the scene uses it.
    #[error("-D {define}: {source}")]
    Define { define: String, source: Box<Error> },
    /// A parameter of the render itself (crop, samples) is out of range.
    #[error("{0}")]
    Invalid(String),
}

/// The renderer's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
