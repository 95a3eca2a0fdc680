//! Reading the design document (`docs/DESIGN-JSON.md`) that `ftofc-design design --json` writes,
//! through its serde types ([`ftofc_document::DesignReport`], the same types the design tool
//! writes).
//!
//! Unknown keys are ignored so later versions of the design tool can add fields.

use crate::{consistency, Design, DesignError, DesignParts};
use ftofc_document::{
    digest, field, read_value, DesignReport, JsonError, Kind, DIGEST_KEY, MAX_DOCUMENT_BYTES,
};
use serde_json::Value;
use serde_path_to_error::{Path, Segment};

/// Where the document as a whole is meant (it is not a JSON object).
const DOCUMENT: &str = "design document";

/// The name of the missing field in serde's "missing field `x`" message.
fn missing_name(message: &str) -> Option<&str> {
    let rest = message.strip_prefix("missing field `")?;
    rest.split('`').next()
}

/// Turns a deserialization error at `path` into the [`DesignError`] naming the field: its
/// dotted path as spelled in `docs/DESIGN-JSON.md`, the row for an array of arrays (entry `i`
/// of `observer.gain_polynomials`), and what the field holds.
fn field_error(path: &Path, error: &serde_json::Error) -> DesignError {
    let mut keys = String::new();
    let mut row = None;
    for segment in path.iter() {
        match segment {
            Segment::Map { key } => {
                if !keys.is_empty() {
                    keys.push('.');
                }
                keys.push_str(key);
            }
            Segment::Seq { index } => {
                row.get_or_insert(*index);
            }
            Segment::Enum { .. } | Segment::Unknown => {}
        }
    }
    let message = error.to_string();
    if let Some(name) = missing_name(&message) {
        let full = if keys.is_empty() {
            name.to_string()
        } else {
            format!("{keys}.{name}")
        };
        let field = field(&full).map_or(DOCUMENT, |(f, _)| f);
        return DesignError::Missing { field };
    }
    match field(&keys) {
        Some((field, kind)) => {
            let index = if kind == Kind::Rows { row } else { None };
            DesignError::Type {
                field,
                index,
                expected: kind.expected(index.is_some()),
            }
        }
        None => DesignError::Type {
            field: DOCUMENT,
            index: None,
            expected: Kind::Object.expected(false),
        },
    }
}

/// Parses the text (syntax errors), then reads the typed document from the value (field
/// errors); the value is kept for the digest, which covers every key, known or not.
/// The runtime's copy of a document profile (exhaustive: a new variant fails to compile here).
fn profile(p: ftofc_document::Profile) -> crate::Profile {
    match p {
        ftofc_document::Profile::Saturated => crate::Profile::Saturated,
        ftofc_document::Profile::Unbounded => crate::Profile::Unbounded,
        ftofc_document::Profile::Fixed => crate::Profile::Fixed,
    }
}

fn read(json: &str) -> Result<(DesignReport, Value), DesignError> {
    let value = read_value(json).map_err(|e| match e {
        JsonError::TooLarge { bytes } => DesignError::TooLarge {
            bytes,
            limit: MAX_DOCUMENT_BYTES,
        },
        JsonError::Syntax { line, column, .. } => DesignError::Syntax { line, column },
        JsonError::Duplicate { key, line, column } => DesignError::Duplicate {
            field: field(&key).map_or(DOCUMENT, |(f, _)| f),
            line,
            column,
        },
    })?;
    let doc: DesignReport =
        serde_path_to_error::deserialize(&value).map_err(|e| field_error(e.path(), e.inner()))?;
    Ok((doc, value))
}

/// The document's `digest` against the one computed from its content.
fn check_digest(doc: &DesignReport, value: &Value) -> Result<(), DesignError> {
    match &doc.digest {
        None => Err(DesignError::Missing { field: DIGEST_KEY }),
        Some(d) if *d == digest(value) => Ok(()),
        Some(_) => Err(DesignError::Digest),
    }
}

/// The `f64` re-checks of [`crate::consistency`]: `A_o` and `C_a` Hurwitz, gain polynomials
/// consistent with `L`. Lengths are checked before.
fn check_stability(doc: &DesignReport) -> Result<(), DesignError> {
    let (o, c) = (&doc.observer, &doc.controller);
    consistency::routh(&o.l).map_err(|row| DesignError::NotHurwitz {
        field: "observer.L",
        matrix: "A_o",
        row,
    })?;
    let rev: Vec<f64> = c.a.iter().rev().copied().collect();
    consistency::routh(&rev).map_err(|row| DesignError::NotHurwitz {
        field: "controller.a",
        matrix: "C_a",
        row,
    })?;
    let k = doc.p.saturating_add(doc.m).saturating_add(1);
    consistency::gains_match_l(k, o.t, &o.l, &o.gain_polynomials)
}

impl Design {
    /// Parses the JSON document written by `ftofc-design design --json`, verifies its
    /// `digest`, validates it as [`Design::from_parts`] does, refuses `"valid": false`, and
    /// re-checks in `f64` what is cheap without the design library: `A_o` and `C_a` Hurwitz (a
    /// Routh test) and the gain polynomials consistent with `L` (docs/MATH.md section 4, at
    /// `n + 1` points of `[x_sat, 1]`). What only `ftofc-design check FILE.json` proves (the
    /// exact decisions, the certificates, the discretization): see the README.
    ///
    /// Units: seconds for `dt`, `observer.T`, `controller.T`. Optional fields: `controller.phi`
    /// (default 0, i.e. `sgn`), `controller.b0` (default 1), `controller.u_min`/`u_max`
    /// (`null` or absent: no limit). Unknown keys are ignored by the reader (and covered by
    /// the digest).
    ///
    /// # Errors
    /// [`DesignError::Syntax`] for malformed JSON, [`DesignError::Missing`] /
    /// [`DesignError::Type`] for absent or mistyped fields (`digest` is required),
    /// [`DesignError::Digest`] when the digest does not match the content (docs/DESIGN-JSON.md),
    /// then every rule of [`Design::from_parts`], then [`DesignError::NotHurwitz`] and
    /// [`DesignError::Inconsistent`].
    ///
    /// ```
    /// use ftofc_runtime::{Design, DesignError};
    /// let json = r#"{"p": 1, "m": 0, "dt": 0.001, "valid": true,
    ///   "observer": {"T": 1.0, "w": 1.0, "L": [3.0, 2.0],
    ///                "gain_polynomials": [[7.0, -2.0], [12.0, -8.0, 1.5]]},
    ///   "controller": {"T": 1.0, "w": 1.0, "a": [], "k2": 1.0, "theta": 0.5},
    ///   "digest": "sha256:64f0b6b303248aa7794af48a7d57344b7efdcd9ad42947a87dd15cc7440423b5"}"#;
    /// let d = Design::from_json(json)?;
    /// assert_eq!((d.p(), d.b0(), d.u_max()), (1, 1.0, None));
    /// let edited = json.replace("0.001", "0.002");
    /// assert_eq!(Design::from_json(&edited), Err(DesignError::Digest));
    /// # Ok::<(), DesignError>(())
    /// ```
    pub fn from_json(json: &str) -> Result<Design, DesignError> {
        Self::parse_json(json, false)
    }

    /// As [`Design::from_json`] but accepts a document with `"valid": false`: the explicit
    /// opt-in for running gains that fail the design checks. The digest and every rule of
    /// [`Design::from_parts_allow_invalid`] still hold; the `f64` re-checks of the design's
    /// verdicts (Routh, gain polynomials) are skipped with them.
    ///
    /// # Errors
    /// As [`Design::from_json`], except [`DesignError::Invalid`], [`DesignError::NotHurwitz`]
    /// and [`DesignError::Inconsistent`].
    pub fn from_json_allow_invalid(json: &str) -> Result<Design, DesignError> {
        Self::parse_json(json, true)
    }

    fn parse_json(json: &str, allow_invalid: bool) -> Result<Design, DesignError> {
        let (doc, value) = read(json)?;
        if doc.p == 0 {
            return Err(DesignError::Range {
                field: "p",
                rule: "must be in 1..=8",
                value: 0.0,
            });
        }
        let (o, c) = (&doc.observer, &doc.controller);
        let rows: Vec<&[f64]> = o.gain_polynomials.iter().map(Vec::as_slice).collect();
        let parts = DesignParts {
            p: doc.p,
            m: doc.m,
            dt: doc.dt,
            t_o: o.t,
            w_o: o.w,
            l: &o.l,
            gain_polynomials: &rows,
            t_c: c.t,
            w_c: c.w,
            a: &c.a,
            k2: c.k2,
            theta: c.theta,
            phi: c.phi,
            b0: c.b0,
            u_min: c.u_min,
            u_max: c.u_max,
            dt_range: doc.dt_range,
            du_max: c.du_max,
            valid: doc.valid,
            observer_profile: profile(o.profile),
            controller_profile: profile(c.profile),
        };
        check_digest(&doc, &value)?;
        if allow_invalid {
            Design::from_parts_allow_invalid(parts)
        } else {
            let design = Design::from_parts(parts)?;
            check_stability(&doc)?;
            Ok(design)
        }
    }
}
