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

    /// The dotted spec field the error names, if any: [`Error::Invalid`]'s field, or the field
    /// an [`Error::Parse`] message starts with (`observer.T: invalid type ...`; a syntax error
    /// or a missing top-level key names none).
    ///
    /// ```
    /// use ftofc_design_core::parse_spec;
    ///
    /// let bad_type = parse_spec("p = 2\n[observer]\nT = \"five\"", "s.toml").unwrap_err();
    /// assert_eq!(bad_type.field(), Some("observer.T"));
    /// assert_eq!(parse_spec("not toml [", "s.toml").unwrap_err().field(), None);
    /// ```
    pub fn field(&self) -> Option<&str> {
        match self {
            Error::Invalid { field, .. } => Some(field),
            Error::Parse { message, .. } => {
                let (head, _) = message.split_once(": ")?;
                let dotted = |c: char| c.is_ascii_alphanumeric() || "_.[]".contains(c);
                (!head.is_empty() && head.chars().all(dotted)).then_some(head)
            }
            _ => None,
        }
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
    echo_text_max(s, MAX_ECHO)
}

/// A name from the input (a spec's or a document's `name`) as reports and messages print it:
/// at most [`MAX_ECHO`] bytes of it, cut as [`echo_text`] cuts, with every control character (a
/// terminal escape `ESC [ 3 1 m`, a bell, a carriage return, a newline) and every
/// bidirectional-override character written as its escape `\u{1b}`, so that printing a name
/// cannot drive the terminal or reorder the line.
///
/// ```
/// use ftofc_design_core::error::echo_name;
/// assert_eq!(echo_name("example1"), "example1");
/// assert_eq!(echo_name("a\u{1b}[31mred\u{7}"), "a\\u{1b}[31mred\\u{7}");
/// let long = "n".repeat(1_000_000);
/// assert_eq!(echo_name(&long), format!("{}... (999940 more bytes)", "n".repeat(60)));
/// ```
pub fn echo_name(s: &str) -> String {
    let (kept, more) = cut(s, MAX_ECHO);
    let mut out = escape_controls(kept, &[]);
    if more > 0 {
        out.push_str(&format!("... ({more} more bytes)"));
    }
    out
}

/// `s` with each control or bidirectional-override character except those in `keep` written
/// as `\u{..}` (its code point in hex).
fn escape_controls(s: &str, keep: &[char]) -> String {
    let unsafe_char = |c: char| {
        (c.is_control() || matches!(c, '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}'))
            && !keep.contains(&c)
    };
    if !s.contains(unsafe_char) {
        return s.to_string();
    }
    let mut out = String::with_capacity(s.len() + 16);
    for c in s.chars() {
        if unsafe_char(c) {
            out.push_str(&format!("\\u{{{:x}}}", u32::from(c)));
        } else {
            out.push(c);
        }
    }
    out
}

/// `text` with every echo in it shortened: a run of digits longer than 24 characters (a
/// `1e300` printed in full) becomes its scientific form, a `backquoted` or "quoted" segment
/// longer than [`MAX_ECHO`] is cut ([`echo_text`]), and so is every line longer than
/// `16 * MAX_ECHO` (a 10 MB line of the input); control characters other than tabs and the
/// line breaks are escaped as in [`echo_name`]. Applied to every message that echoes input.
///
/// ```
/// use ftofc_design_core::error::shorten_echoes;
/// let long = format!("got {}", 1e300);
/// assert_eq!(shorten_echoes(&long), "got 1e300");
/// let name = format!("unknown model `{}`; known: chain", "m".repeat(1000));
/// assert!(shorten_echoes(&name).len() < 120 && shorten_echoes(&name).ends_with("known: chain"));
/// ```
pub fn shorten_echoes(text: &str) -> String {
    text.split('\n')
        .map(|line| escape_controls(&shorten_line(line), &['\t']))
        .collect::<Vec<_>>()
        .join("\n")
}

/// [`shorten_echoes`] for one line.
fn shorten_line(line: &str) -> String {
    let mut out = String::with_capacity(line.len().min(8 * MAX_ECHO));
    let mut rest = line;
    while let Some(c) = rest.chars().next() {
        let len = match c {
            '`' | '"' => rest[1..].find(c).map(|e| e + 2),
            '0'..='9' | '-' | '.' => Some(
                rest.find(|ch: char| !(ch.is_ascii_digit() || ch == '.' || ch == '-'))
                    .unwrap_or(rest.len()),
            ),
            _ => None,
        };
        let Some(len) = len.filter(|&l| l > 1) else {
            out.push(c);
            rest = &rest[c.len_utf8()..];
            continue;
        };
        let (seg, tail) = rest.split_at(len);
        if c == '`' || c == '"' {
            if seg.len() > MAX_ECHO + 2 {
                out.push(c);
                out.push_str(&echo_text(&seg[1..seg.len() - 1]));
                out.push(c);
            } else {
                out.push_str(seg);
            }
        } else {
            match seg.parse::<f64>() {
                Ok(v) if seg.len() > 24 => out.push_str(&format!("{v:e}")),
                _ => out.push_str(seg),
            }
        }
        rest = tail;
    }
    if out.len() > 16 * MAX_ECHO {
        echo_text_max(&out, 16 * MAX_ECHO)
    } else {
        out
    }
}

/// [`echo_text`] with the limit `max`.
fn echo_text_max(s: &str, max: usize) -> String {
    match cut(s, max) {
        (kept, 0) => kept.to_string(),
        (kept, more) => format!("{kept}... ({more} more bytes)"),
    }
}

/// The longest head of `s` of at most `max` bytes that ends on a character boundary, and the
/// number of bytes left out.
fn cut(s: &str, max: usize) -> (&str, usize) {
    if s.len() <= max {
        return (s, 0);
    }
    let mut end = max;
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    (&s[..end], s.len() - end)
}

/// Shorthand result type.
pub type Result<T> = std::result::Result<T, Error>;
