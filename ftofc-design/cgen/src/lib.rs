//! `ftofc-design export-c`: the generated observer/controller as C99, one header and one
//! translation unit, bit-identical to the `#[ftofc(p = N, float = F)]` Rust.
//!
//! The C performs the operations of the generated Rust in the same order (the same Horner
//! evaluation of the gain polynomials in `x = 1/mu_1`, the same compensated `mu` recursion,
//! the same law, slew and output limits, the same skip and `try_` semantics; docs/MATH.md
//! sections 4, 5, 13 and 14), on the same constants: [`constants`] reads them from the
//! generated Rust type built from the same `Design`, and [`literal`] prints each exactly (a
//! hexadecimal floating literal). With IEEE arithmetic in the declared type
//! (`FLT_EVAL_METHOD == 0`) and no contraction into fused multiply-adds
//! (`-ffp-contract=off`, no `-ffast-math`), both give the same bits; the generated source
//! refuses to compile where it can tell that they would not.
//!
//! Layering: this crate reads a verified design document ([`ftofc_document::DesignReport`])
//! and the runtime's [`ftofc_runtime::Design`]; it does not design or verify. The CLI
//! verifies first (a spec is designed and checked, a document re-derived) and calls
//! [`export`]; [`emit`] is the unchecked layer below it.

pub mod constants;
mod header;
pub mod literal;
mod source;

use ftofc_document::DesignReport;
use ftofc_runtime::{Design, DesignError};
use std::fmt;

/// The C float type of the exported code (the `float =` of the macro).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CFloat {
    /// `float` (IEEE binary32), for single-precision FPUs.
    F32,
    /// `double` (IEEE binary64).
    F64,
}

impl CFloat {
    /// The C type name.
    pub fn c_type(self) -> &'static str {
        match self {
            CFloat::F32 => "float",
            CFloat::F64 => "double",
        }
    }

    /// The Rust type name (`f32`, `f64`).
    pub fn rust_name(self) -> &'static str {
        match self {
            CFloat::F32 => "f32",
            CFloat::F64 => "f64",
        }
    }
}

/// The two files of an export: `NAME.h` and `NAME.c`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CFiles {
    /// The contents of `NAME.h`.
    pub header: String,
    /// The contents of `NAME.c`.
    pub source: String,
}

/// What the header's comment records about the design: where the guarantee comes from.
#[derive(Clone, Debug, PartialEq)]
pub struct Provenance {
    /// The spec's `name`.
    pub name: String,
    /// The document digest (`sha256:...`).
    pub digest: String,
    /// The names of the checks that passed.
    pub checks: Vec<String>,
    /// The design period `dt` (s).
    pub dt: f64,
    /// The accepted measured periods `[dt_min, dt_max]` (the Euler check and the sampled
    /// certificate ran at both ends).
    pub dt_range: [f64; 2],
    /// The largest step of the sampled observer certificate (`certificates.sampled.dt_max`).
    pub dt_certified: Option<f64>,
    /// The round-off constant `K` of the chosen float (`certificates.sampled.roundoff`).
    pub roundoff: Option<f64>,
}

impl Provenance {
    /// The record of `report` for `float` (`report.digest`, or the digest of its JSON).
    pub fn of(report: &DesignReport, float: CFloat) -> Provenance {
        let digest = report.digest.clone().unwrap_or_else(|| {
            serde_digest(&report.to_json()).unwrap_or_else(|| "(none)".to_string())
        });
        let sampled = report.certificates.as_ref().map(|c| &c.sampled);
        let roundoff = sampled
            .and_then(|s| s.roundoff.as_ref())
            .map(|r| match float {
                CFloat::F32 => r.single,
                CFloat::F64 => r.double,
            });
        Provenance {
            name: report.name.clone(),
            digest,
            checks: report
                .checks
                .iter()
                .filter(|c| c.passed)
                .map(|c| c.name.clone())
                .collect(),
            dt: report.dt,
            dt_range: report.dt_range.unwrap_or([report.dt, report.dt]),
            dt_certified: sampled.and_then(|s| s.dt_max),
            roundoff,
        }
    }
}

/// The top-level `digest` of a JSON document (what `DesignReport::to_json` wrote).
fn serde_digest(json: &str) -> Option<String> {
    let v: serde_json::Value = serde_json::from_str(json).ok()?;
    v.get(ftofc_document::DIGEST_KEY)?
        .as_str()
        .map(str::to_string)
}

/// Why nothing was exported.
#[derive(Clone, Debug, PartialEq)]
pub enum ExportError {
    /// The prefix is not a C identifier the exported names can start with.
    Prefix {
        /// The prefix given.
        prefix: String,
        /// The rule it breaks.
        rule: &'static str,
    },
    /// The design failed a check (exit 1): nothing of it is exported.
    Invalid {
        /// The names of the failed checks.
        failed: Vec<String>,
    },
    /// The runtime refused the document or a value in the float type (as `Design::from_json`
    /// and the generated `from_design` would).
    Design(DesignError),
    /// A value that the C code would hold as an infinity or flush to zero in the float type.
    DoesNotFit {
        /// The document field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The float type.
        float: CFloat,
        /// What happens to it.
        why: &'static str,
    },
}

impl ExportError {
    /// The CLI exit code: 1 for a design that fails a check, 2 for everything else.
    pub fn exit_code(&self) -> u8 {
        match self {
            ExportError::Invalid { .. } => 1,
            _ => 2,
        }
    }
}

impl fmt::Display for ExportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ExportError::Prefix { prefix, rule } => write!(f, "--prefix `{prefix}`: {rule}"),
            ExportError::Invalid { failed } => write!(
                f,
                "the design fails {}: refusing to export it",
                failed.join(", ")
            ),
            ExportError::Design(e) => write!(f, "{e}"),
            ExportError::DoesNotFit {
                field,
                value,
                float,
                why,
            } => write!(
                f,
                "{field} = {value:e} {why} in {} ({}); use --float f64 or change the spec",
                float.c_type(),
                float.rust_name()
            ),
        }
    }
}

impl std::error::Error for ExportError {}

/// C keywords (C99 and C11) and the names a prefix must not be.
const KEYWORDS: &[&str] = &[
    "auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else",
    "enum", "extern", "float", "for", "goto", "if", "inline", "int", "long", "register",
    "restrict", "return", "short", "signed", "sizeof", "static", "struct", "switch", "typedef",
    "union", "unsigned", "void", "volatile", "while", "main",
];

/// The longest prefix accepted (the exported names stay within C99's 63 significant
/// characters of an internal identifier and 31 of an external one with a 30-character
/// suffix such as `_try_step_trajectory_with_period`).
pub const MAX_PREFIX: usize = 24;

/// Checks that `prefix` can start every exported name: a C identifier (`[A-Za-z][A-Za-z0-9_]*`),
/// at most [`MAX_PREFIX`] characters, not a keyword, not reserved (a leading `_`).
///
/// # Errors
/// [`ExportError::Prefix`] naming the rule.
pub fn check_prefix(prefix: &str) -> Result<(), ExportError> {
    let bad = |rule| {
        Err(ExportError::Prefix {
            prefix: prefix.chars().take(40).collect(),
            rule,
        })
    };
    let mut chars = prefix.chars();
    match chars.next() {
        None => return bad("must not be empty"),
        Some(c) if !c.is_ascii_alphabetic() => {
            return bad("must start with an ASCII letter (a leading `_` is reserved in C)")
        }
        Some(_) => {}
    }
    if !chars.all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return bad("must hold only ASCII letters, digits and `_` (a C identifier)");
    }
    if prefix.len() > MAX_PREFIX {
        return bad("must be at most 24 characters");
    }
    if KEYWORDS.contains(&prefix) {
        return bad("must not be a C keyword");
    }
    Ok(())
}

/// Exports a verified design: refuses one that failed a check ([`ExportError::Invalid`]),
/// rebuilds the runtime `Design` from its JSON (`Design::from_json`: digest, lengths,
/// Hurwitz `L` and `a`, gains matching `L`) and emits the C.
///
/// # Errors
/// [`ExportError`]: a bad prefix, a failed check, a document the runtime refuses, a value
/// that does not fit the float type.
pub fn export(report: &DesignReport, float: CFloat, prefix: &str) -> Result<CFiles, ExportError> {
    check_prefix(prefix)?;
    if !report.valid {
        return Err(ExportError::Invalid {
            failed: report.failed().iter().map(|c| c.name.clone()).collect(),
        });
    }
    let design = Design::from_json(&report.to_json()).map_err(ExportError::Design)?;
    emit(&design, &Provenance::of(report, float), float, prefix)
}

/// Exports a design document as written (`ftofc-design design --out`), after the caller
/// verified it (the CLI runs `recheck_document` first): its own numbers, read by
/// `Design::from_json` exactly as a Rust firmware reading the same file would.
///
/// # Errors
/// As [`export`]; a document that does not parse is [`ExportError::Design`].
pub fn export_document(json: &str, float: CFloat, prefix: &str) -> Result<CFiles, ExportError> {
    check_prefix(prefix)?;
    // The runtime's reader first: its errors name the field (and the digest).
    let design = Design::from_json_allow_invalid(json).map_err(ExportError::Design)?;
    let report: DesignReport =
        serde_json::from_str(json).map_err(|_| ExportError::Design(DesignError::Invalid))?;
    if !report.valid || !design.valid() {
        return Err(ExportError::Invalid {
            failed: report.failed().iter().map(|c| c.name.clone()).collect(),
        });
    }
    emit(&design, &Provenance::of(&report, float), float, prefix)
}

/// Emits the C of `design` without checking that it passed its checks (the layer under
/// [`export`]; the tests use it for gains that need not pass).
///
/// # Errors
/// [`ExportError`] for a bad prefix or a value that does not fit the float type.
pub fn emit(
    design: &Design,
    provenance: &Provenance,
    float: CFloat,
    prefix: &str,
) -> Result<CFiles, ExportError> {
    check_prefix(prefix)?;
    let k = constants::constants(design, float).map_err(ExportError::Design)?;
    fits(design, &k, float)?;
    Ok(CFiles {
        header: header::header(&k, provenance, float, prefix),
        source: source::source(&k, float, prefix),
    })
}

/// Refuses a design whose C constants would be an infinity (an output limit, which the Rust
/// converts without a check) or a positive step or growth flushed to zero (which the macro's
/// `spec = "..."` check refuses too).
fn fits(design: &Design, k: &constants::Constants, float: CFloat) -> Result<(), ExportError> {
    let limits = [
        ("controller.u_min", design.u_min(), "u_min"),
        ("controller.u_max", design.u_max(), "u_max"),
    ];
    for (field, given, member) in limits {
        if let Some(value) = given {
            if !k.get(member).is_finite() {
                return Err(ExportError::DoesNotFit {
                    field,
                    value,
                    float,
                    why: "is not a finite number",
                });
            }
        }
    }
    let positive = [
        ("dt", "dt", design.dt()),
        ("dt_range", "dt_min", design.dt_range()[0]),
        (
            "observer.T (as the growth e^(dt/T_o) - 1)",
            "em1_o",
            design.growth_o(),
        ),
        (
            "controller.T (as the growth e^(dt/T_c) - 1)",
            "em1_c",
            design.growth_c(),
        ),
        (
            "controller.du_max",
            "du_max",
            design.du_max().unwrap_or(1.0),
        ),
    ];
    for (field, member, value) in positive {
        if k.get(member) == 0.0 && value != 0.0 && (member != "du_max" || k.slew) {
            return Err(ExportError::DoesNotFit {
                field,
                value,
                float,
                why: "flushes to 0",
            });
        }
    }
    Ok(())
}
