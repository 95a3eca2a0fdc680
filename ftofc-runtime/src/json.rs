//! Reading the design document (`docs/DESIGN-JSON.md`) that `ftofc-design design --json` writes,
//! through its serde types ([`ftofc_document::DesignReport`], the same types the design tool
//! writes).
//!
//! Unknown keys are ignored so later versions of the design tool can add fields.

use crate::{Design, DesignError, DesignParts};
use ftofc_document::{field, DesignReport, Kind};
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

fn read(json: &str) -> Result<DesignReport, DesignError> {
    let de = &mut serde_json::Deserializer::from_str(json);
    let doc: DesignReport = serde_path_to_error::deserialize(de).map_err(|e| {
        let inner = e.inner();
        if inner.is_data() {
            field_error(e.path(), inner)
        } else {
            DesignError::Syntax {
                line: inner.line(),
                column: inner.column(),
            }
        }
    })?;
    Ok(doc)
}

impl Design {
    /// Parses the JSON document written by `ftofc-design design --json` and validates it as
    /// [`Design::from_parts`] does; refuses `"valid": false`.
    ///
    /// Units: seconds for `dt`, `observer.T`, `controller.T`. Optional fields: `controller.phi`
    /// (default 0, i.e. `sgn`), `controller.b0` (default 1), `controller.u_min`/`u_max`
    /// (`null` or absent: no limit). Unknown keys are ignored.
    ///
    /// # Errors
    /// [`DesignError::Syntax`] for malformed JSON, [`DesignError::Missing`] /
    /// [`DesignError::Type`] for absent or mistyped fields, then every rule of
    /// [`Design::from_parts`].
    ///
    /// ```
    /// use ftofc_runtime::{Design, DesignError};
    /// let json = r#"{"p": 1, "m": 0, "dt": 0.001, "valid": true,
    ///   "observer": {"T": 1.0, "w": 1.0, "L": [3.0, 2.0],
    ///                "gain_polynomials": [[7.0, -2.0], [2.0, 1.0, 0.5]]},
    ///   "controller": {"T": 1.0, "w": 1.0, "a": [], "k2": 1.0, "theta": 0.5}}"#;
    /// let d = Design::from_json(json)?;
    /// assert_eq!((d.p(), d.b0(), d.u_max()), (1, 1.0, None));
    /// let bad = json.replace("0.001", "-0.001");
    /// assert_eq!(Design::from_json(&bad).unwrap_err().to_string(), "dt: must be > 0 (got -0.001)");
    /// # Ok::<(), DesignError>(())
    /// ```
    pub fn from_json(json: &str) -> Result<Design, DesignError> {
        Self::parse_json(json, false)
    }

    /// As [`Design::from_json`] but accepts a document with `"valid": false`: the explicit
    /// opt-in for running gains that fail the design checks.
    ///
    /// # Errors
    /// As [`Design::from_json`], except [`DesignError::Invalid`].
    pub fn from_json_allow_invalid(json: &str) -> Result<Design, DesignError> {
        Self::parse_json(json, true)
    }

    fn parse_json(json: &str, allow_invalid: bool) -> Result<Design, DesignError> {
        let doc = read(json)?;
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
        };
        if allow_invalid {
            Design::from_parts_allow_invalid(parts)
        } else {
            Design::from_parts(parts)
        }
    }
}
