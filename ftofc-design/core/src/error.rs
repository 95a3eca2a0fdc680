//! Errors of the design core, each naming the spec field and the rule it breaks.

use std::path::PathBuf;

/// Process exit code for "a spec could not be read, parsed or validated".
pub const EXIT_BAD_INPUT: u8 = 2;
/// Process exit code for "a gain set failed a check".
pub const EXIT_CHECK_FAILED: u8 = 1;

/// Everything that can stop a design before any check runs.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The spec file could not be read.
    #[error("{path}: cannot read spec: {source}")]
    Read {
        /// File that was read.
        path: PathBuf,
        /// Underlying I/O error.
        source: std::io::Error,
    },
    /// The TOML is malformed, a key is unknown or missing, or a value has the wrong type.
    #[error("{origin}: {message}")]
    Parse {
        /// File name or `<string>`.
        origin: String,
        /// The parser's message (with line and column).
        message: String,
    },
    /// A value breaks a rule of the spec format.
    #[error("{origin}: {field}: {rule}")]
    Invalid {
        /// File name or `<string>`.
        origin: String,
        /// Dotted field path, e.g. `observer.poles[1]`.
        field: String,
        /// The rule that is broken, with the offending value.
        rule: String,
    },
    /// A numerical step failed (for example an eigen-solver that did not converge).
    #[error("{origin}: {what}")]
    Numeric {
        /// File name or `<string>`.
        origin: String,
        /// What failed.
        what: String,
    },
    /// A simulation diverged: a value became non-finite or the plant state left the divergence
    /// bound (exit [`EXIT_CHECK_FAILED`], like a failed check).
    #[error("{origin}: {what}")]
    Diverged {
        /// File name or `<string>`.
        origin: String,
        /// What diverged, where and when.
        what: String,
    },
    /// Writing an output failed.
    #[error("{path}: cannot write: {source}")]
    Write {
        /// Destination.
        path: PathBuf,
        /// Underlying I/O error.
        source: std::io::Error,
    },
}

impl Error {
    /// The exit code the CLI uses for this error: [`EXIT_CHECK_FAILED`] for a diverged run,
    /// [`EXIT_BAD_INPUT`] for everything else.
    ///
    /// ```
    /// use ftofc_design_core::{error::EXIT_BAD_INPUT, parse_spec};
    ///
    /// let err = parse_spec("not toml [", "bad.toml").unwrap_err();
    /// assert_eq!(err.exit_code(), EXIT_BAD_INPUT);
    /// ```
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Diverged { .. } => EXIT_CHECK_FAILED,
            _ => EXIT_BAD_INPUT,
        }
    }
}

/// Shorthand result type.
pub type Result<T> = std::result::Result<T, Error>;
