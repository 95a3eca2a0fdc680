//! Why a design was refused: a `Copy` error that names the offending field, without allocation.

use core::fmt;

/// A design document or parameter set that the generated code refuses.
///
/// Every variant names the field (as spelled in the JSON contract, `docs/DESIGN-JSON.md`) and
/// the rule it broke, so the message alone says what to fix.
///
/// ```
/// use ftofc_runtime::DesignError;
/// let e = DesignError::WrongP { expected: 2, found: 3 };
/// assert_eq!(e.to_string(), "p: this controller was generated for p = 2, the design has p = 3");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum DesignError {
    /// The controller type was generated for relative degree `expected`, the design has `found`.
    WrongP {
        /// `p` of the generated type.
        expected: usize,
        /// `p` of the design.
        found: usize,
    },
    /// An array has the wrong number of entries.
    Length {
        /// Field name, for example `observer.L`.
        field: &'static str,
        /// Entry of an array of arrays (for `observer.gain_polynomials[i]`), if any.
        index: Option<usize>,
        /// Required number of entries.
        expected: usize,
        /// Number of entries found.
        found: usize,
    },
    /// A number is NaN or infinite (or does not fit the generated float type).
    NonFinite {
        /// Field name.
        field: &'static str,
        /// Entry inside the field, if it is an array.
        index: Option<usize>,
    },
    /// A number breaks a range rule (for example `dt` must be `> 0`).
    Range {
        /// Field name.
        field: &'static str,
        /// The rule, for example `"must be > 0"`.
        rule: &'static str,
        /// The refused value.
        value: f64,
    },
    /// The design document says `"valid": false` and the caller did not opt in.
    Invalid,
    /// The document is not well-formed JSON (feature `std`).
    Syntax {
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
    },
    /// A required field is missing (feature `std`).
    Missing {
        /// Field name.
        field: &'static str,
    },
    /// The document's `digest` does not match its content (feature `std`): it was changed
    /// after it was written (`docs/DESIGN-JSON.md`, "digest").
    Digest,
    /// A matrix of the document is not Hurwitz by the `f64` Routh test (feature `std`).
    NotHurwitz {
        /// The field it is built from: `observer.L` (`A_o`) or `controller.a` (`C_a`).
        field: &'static str,
        /// The matrix, `A_o` or `C_a`.
        matrix: &'static str,
        /// The 1-based row of the Routh array whose first entry is not `> 0`.
        row: usize,
    },
    /// The gain polynomials do not match `observer.L` (feature `std`): the identity
    /// `N(x) g(x) = W(x) + L` of docs/MATH.md section 4 fails in `f64`.
    Inconsistent {
        /// Field name (`observer.gain_polynomials`).
        field: &'static str,
        /// The row `i` (`g_{i+1}`) whose identity fails first.
        index: usize,
        /// The point `x = 1/mu_1` where it fails.
        x: f64,
    },
    /// A key appears twice in one object (feature `std`): plain JSON readers keep the last
    /// value, so the document would not say one thing.
    Duplicate {
        /// Field name (dotted, as in `docs/DESIGN-JSON.md`), or `"design document"` for a key
        /// the schema does not have.
        field: &'static str,
        /// 1-based line of the second occurrence.
        line: usize,
        /// 1-based column there.
        column: usize,
    },
    /// The document is longer than `ftofc_document::MAX_DOCUMENT_BYTES` (feature `std`).
    TooLarge {
        /// Its length in bytes.
        bytes: usize,
        /// The largest length read.
        limit: usize,
    },
    /// A field has the wrong JSON type (feature `std`).
    Type {
        /// Field name.
        field: &'static str,
        /// Entry inside the field, if it is an array.
        index: Option<usize>,
        /// What was expected, for example `"a number"`.
        expected: &'static str,
    },
}

struct Idx(Option<usize>);

impl fmt::Display for Idx {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(i) => write!(f, "[{i}]"),
            None => Ok(()),
        }
    }
}

impl fmt::Display for DesignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            DesignError::WrongP { expected, found } => write!(
                f,
                "p: this controller was generated for p = {expected}, the design has p = {found}"
            ),
            DesignError::Length {
                field,
                index,
                expected,
                found,
            } => write!(
                f,
                "{field}{}: expected {expected} entries, found {found}",
                Idx(index)
            ),
            DesignError::NonFinite { field, index } => write!(
                f,
                "{field}{}: must be a finite number (of the generated float type)",
                Idx(index)
            ),
            DesignError::Range { field, rule, value } => {
                write!(f, "{field}: {rule} (got {value})")
            }
            DesignError::Invalid => f.write_str(
                "valid: the design failed its checks (\"valid\": false); \
                 use the `_allow_invalid` constructor to accept it anyway",
            ),
            DesignError::Syntax { line, column } => {
                write!(
                    f,
                    "design JSON is malformed at line {line}, column {column}"
                )
            }
            DesignError::Missing { field } => write!(f, "{field}: required field is missing"),
            DesignError::Digest => f.write_str(
                "digest: does not match the document's content (SHA-256 of its canonical form, \
                 docs/DESIGN-JSON.md): it was changed after it was written; design it again",
            ),
            DesignError::NotHurwitz { field, matrix, row } => write!(
                f,
                "{field}: {matrix} is not Hurwitz (f64 Routh test: row {row} of the Routh array has a first entry <= 0)"
            ),
            DesignError::Inconsistent { field, index, x } => write!(
                f,
                "{field}[{index}]: does not match observer.L (N(x) g(x) = W(x) + L, docs/MATH.md section 4, fails at x = {x:.5})"
            ),
            DesignError::Type {
                field,
                index,
                expected,
            } => write!(f, "{field}{}: expected {expected}", Idx(index)),
            DesignError::Duplicate {
                field,
                line,
                column,
            } => write!(
                f,
                "{field}: duplicate key at line {line}, column {column}; each key may appear once in an object"
            ),
            DesignError::TooLarge { bytes, limit } => write!(
                f,
                "design document: {bytes} bytes, more than the {limit} bytes a design document may have"
            ),
        }
    }
}

impl core::error::Error for DesignError {}
