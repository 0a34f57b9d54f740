//! How a command fails: one line on stderr and an exit code (README,
//! "Errors"): 2 for a bad flag or value, 1 for everything else.

use std::fmt::Display;

/// A command's failure.
#[derive(Debug)]
pub enum Failure {
    /// A flag or its value is wrong (exit code 2), also where that shows only
    /// once the scene is read: a crop past the frame, a bad `-D`.
    Usage(String),
    /// Anything else: a missing or broken file, a failed write (exit code 1).
    Failed(String),
}

impl Failure {
    /// A usage error naming the flag.
    pub fn usage(message: impl Display) -> Self {
        Failure::Usage(message.to_string())
    }

    /// The exit code.
    pub fn code(&self) -> u8 {
        match self {
            Failure::Usage(_) => 2,
            Failure::Failed(_) => 1,
        }
    }

    /// The message, one line.
    pub fn message(&self) -> &str {
        match self {
            Failure::Usage(m) | Failure::Failed(m) => m,
        }
    }
}

impl From<waveglint_render::Error> for Failure {
    fn from(e: waveglint_render::Error) -> Self {
        match e {
            waveglint_render::Error::Define { .. } => Failure::Usage(e.to_string()),
            e => Failure::Failed(e.to_string()),
        }
    }
}

impl From<waveglint::Error> for Failure {
    fn from(e: waveglint::Error) -> Self {
        Failure::Failed(e.to_string())
    }
}

impl From<Box<dyn std::error::Error>> for Failure {
    fn from(e: Box<dyn std::error::Error>) -> Self {
        Failure::Failed(e.to_string())
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.message())
    }
}

impl std::error::Error for Failure {}
