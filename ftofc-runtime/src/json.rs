//! Reading the design document (`docs/DESIGN-JSON.md`) that `ftofc-design design --json` writes.
//!
//! Unknown keys are ignored so later versions of the design tool can add fields.

use crate::{Design, DesignError, DesignParts, MAX_COEFFS, MAX_N, MAX_P};
use serde_json::Value;

fn get<'v>(v: &'v Value, key: &str, field: &'static str) -> Result<&'v Value, DesignError> {
    v.get(key).ok_or(DesignError::Missing { field })
}

fn num(v: &Value, key: &str, field: &'static str) -> Result<f64, DesignError> {
    get(v, key, field)?.as_f64().ok_or(DesignError::Type {
        field,
        index: None,
        expected: "a number",
    })
}

fn num_or(v: &Value, key: &str, field: &'static str, default: f64) -> Result<f64, DesignError> {
    match v.get(key) {
        None | Some(Value::Null) => Ok(default),
        Some(_) => num(v, key, field),
    }
}

fn opt_num(v: &Value, key: &str, field: &'static str) -> Result<Option<f64>, DesignError> {
    match v.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(_) => num(v, key, field).map(Some),
    }
}

fn uint(v: &Value, key: &str, field: &'static str) -> Result<usize, DesignError> {
    get(v, key, field)?
        .as_u64()
        .and_then(|x| usize::try_from(x).ok())
        .ok_or(DesignError::Type {
            field,
            index: None,
            expected: "a non-negative integer",
        })
}

/// Reads an array of numbers into `out`, returning its length (a longer array is reported
/// with its true length so the length error is exact).
fn array(
    v: &Value,
    field: &'static str,
    index: Option<usize>,
    out: &mut [f64],
) -> Result<usize, DesignError> {
    let arr = v.as_array().ok_or(DesignError::Type {
        field,
        index,
        expected: "an array of numbers",
    })?;
    if arr.len() > out.len() {
        return Err(DesignError::Length {
            field,
            index,
            expected: out.len(),
            found: arr.len(),
        });
    }
    for (slot, x) in out.iter_mut().zip(arr) {
        *slot = x.as_f64().ok_or(DesignError::Type {
            field,
            index,
            expected: "an array of numbers",
        })?;
    }
    Ok(arr.len())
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
        let doc: Value = serde_json::from_str(json).map_err(|e| DesignError::Syntax {
            line: e.line(),
            column: e.column(),
        })?;
        let p = uint(&doc, "p", "p")?;
        let m = uint(&doc, "m", "m")?;
        let dt = num(&doc, "dt", "dt")?;
        let valid = get(&doc, "valid", "valid")?
            .as_bool()
            .ok_or(DesignError::Type {
                field: "valid",
                index: None,
                expected: "true or false",
            })?;
        let obs = get(&doc, "observer", "observer")?;
        let ctl = get(&doc, "controller", "controller")?;

        let mut l = [0.0; MAX_N];
        let nl = array(get(obs, "L", "observer.L")?, "observer.L", None, &mut l)?;
        let polys_v = get(obs, "gain_polynomials", "observer.gain_polynomials")?
            .as_array()
            .ok_or(DesignError::Type {
                field: "observer.gain_polynomials",
                index: None,
                expected: "an array of arrays of numbers",
            })?;
        if polys_v.len() > MAX_N {
            return Err(DesignError::Length {
                field: "observer.gain_polynomials",
                index: None,
                expected: p + 1,
                found: polys_v.len(),
            });
        }
        let mut poly = [[0.0; MAX_COEFFS]; MAX_N];
        let mut lens = [0usize; MAX_N];
        for (i, (pv, (row, len))) in polys_v
            .iter()
            .zip(poly.iter_mut().zip(lens.iter_mut()))
            .enumerate()
        {
            *len = array(pv, "observer.gain_polynomials", Some(i), row)?;
        }
        let mut a = [0.0; MAX_P - 1];
        let na = array(get(ctl, "a", "controller.a")?, "controller.a", None, &mut a)?;

        let mut rows: [&[f64]; MAX_N] = [&[]; MAX_N];
        for ((slot, row), len) in rows.iter_mut().zip(poly.iter()).zip(lens.iter()) {
            *slot = row.get(..*len).unwrap_or(&[]);
        }
        let parts = DesignParts {
            p,
            m,
            dt,
            t_o: num(obs, "T", "observer.T")?,
            w_o: num_or(obs, "w", "observer.w", 1.0)?,
            l: l.get(..nl).unwrap_or(&[]),
            gain_polynomials: rows.get(..polys_v.len()).unwrap_or(&[]),
            t_c: num(ctl, "T", "controller.T")?,
            w_c: num_or(ctl, "w", "controller.w", 1.0)?,
            a: a.get(..na).unwrap_or(&[]),
            k2: num(ctl, "k2", "controller.k2")?,
            theta: num(ctl, "theta", "controller.theta")?,
            phi: num_or(ctl, "phi", "controller.phi", 0.0)?,
            b0: num_or(ctl, "b0", "controller.b0", 1.0)?,
            u_min: opt_num(ctl, "u_min", "controller.u_min")?,
            u_max: opt_num(ctl, "u_max", "controller.u_max")?,
            valid,
        };
        if p == 0 {
            return Err(DesignError::Range {
                field: "p",
                rule: "must be in 1..=8",
                value: 0.0,
            });
        }
        if allow_invalid {
            Design::from_parts_allow_invalid(parts)
        } else {
            Design::from_parts(parts)
        }
    }
}
