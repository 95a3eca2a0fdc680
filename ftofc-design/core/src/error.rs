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
    /// The exit code the CLI uses for this error (always [`EXIT_BAD_INPUT`]).
    ///
    /// ```
    /// use ftofc_design_core::{error::EXIT_BAD_INPUT, parse_spec};
    ///
    /// let err = parse_spec("not toml [", "bad.toml").unwrap_err();
    /// assert_eq!(err.exit_code(), EXIT_BAD_INPUT);
    /// ```
    pub fn exit_code(&self) -> u8 {
        EXIT_BAD_INPUT
    }
}

/// Longest echo of an input value in a message; longer ones are shortened ([`echo_text`]).
pub const MAX_ECHO: usize = 60;

/// A number as messages echo it: the shortest round-trip decimal when that is short
/// (`0.25`, `-3`), else scientific notation (`1e300`, not 301 digits).
///
/// ```
/// use ftofc_design_core::error::echo_num;
/// assert_eq!(echo_num(0.25), "0.25");
/// assert_eq!(echo_num(1e300), "1e300");
/// assert_eq!(echo_num(1e-12), "1e-12");
/// assert_eq!(echo_num(-1.5e-310), "-1.5e-310");
/// ```
pub fn echo_num(v: f64) -> String {
    let plain = v.to_string();
    let mid = (1e-4..1e15).contains(&v.abs());
    if v == 0.0 || !v.is_finite() || (mid && plain.len() <= 20) {
        plain
    } else {
        format!("{v:e}")
    }
}

/// Text from the input as messages echo it: at most [`MAX_ECHO`] characters, a longer text
/// cut with the count of what was left out.
///
/// ```
/// use ftofc_design_core::error::echo_text;
/// assert_eq!(echo_text("chain"), "chain");
/// let long = "x".repeat(10_000_000);
/// assert!(echo_text(&long).len() < 100 && echo_text(&long).ends_with("(9999940 more bytes)"));
/// ```
pub fn echo_text(s: &str) -> String {
    if s.len() <= MAX_ECHO {
        return s.to_string();
    }
    let mut cut = MAX_ECHO;
    while !s.is_char_boundary(cut) {
        cut -= 1;
    }
    format!("{}... ({} more bytes)", &s[..cut], s.len() - cut)
}

/// Shorthand result type.
pub type Result<T> = std::result::Result<T, Error>;
