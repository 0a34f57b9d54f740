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

    /// A library error of a command whose every input is a flag (or a
    /// flag read against a file, such as a crop past its edge): a value out
    /// of range is the flag's (exit code 2), a file's failure is not.
    pub fn of_flags(e: waveglint::Error) -> Self {
        match e {
            waveglint::Error::Invalid(m) => Failure::Usage(m),
            e => Failure::Failed(e.to_string()),
        }
    }

    /// [`Failure::of_flags`] for a command's boxed error.
    pub fn of_flags_boxed(e: Box<dyn std::error::Error>) -> Self {
        match e.downcast::<waveglint::Error>() {
            Ok(e) => Self::of_flags(*e),
            Err(e) => Failure::Failed(e.to_string()),
        }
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
