//! Specs from Python values: a path, TOML text, or a `dict` with the TOML structure (written
//! as TOML text, so that every spec goes through the one parser and its messages).

use crate::{guard, Failure};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// The spec's TOML text and its origin for `(kind, value)`: `("path", str)` reads the file
/// ([`ftofc_design_core::load_spec_text`]), `("text", str)` is TOML (origin `<string>`),
/// `("dict", dict)` a dict with the TOML structure (origin `<dict>`).
pub(crate) fn spec_text(
    py: Python<'_>,
    kind: &str,
    value: &Bound<'_, PyAny>,
) -> PyResult<(String, String)> {
    match kind {
        "path" => {
            let path: std::path::PathBuf = value.extract()?;
            guard(py, move || {
                let text = ftofc_design_core::load_spec_text(&path)?;
                Ok((text, path.display().to_string()))
            })
        }
        "text" => Ok((value.extract()?, "<string>".to_string())),
        "dict" => {
            let table = to_toml(value, "")
                .map_err(|(field, message)| Failure::Spec(Some(field), message).into_py_err(py))?;
            let text = toml::to_string(&table).map_err(|e| {
                Failure::Spec(None, format!("<dict>: cannot be written as TOML: {e}"))
                    .into_py_err(py)
            })?;
            Ok((text, "<dict>".to_string()))
        }
        other => Err(Failure::argument("spec", format!("unknown kind {other:?}")).into_py_err(py)),
    }
}

/// `parent.key` (or `key` at the top level).
fn join(parent: &str, key: &str) -> String {
    if parent.is_empty() {
        key.to_string()
    } else {
        format!("{parent}.{key}")
    }
}

/// The TOML value of a Python value at the dotted field `at`; `Err((field, message))` for a
/// value TOML cannot hold (`None`, an object) or a dict key that is not a string.
fn to_toml(v: &Bound<'_, PyAny>, at: &str) -> Result<toml::Value, (String, String)> {
    let bad = |what: String| (at.to_string(), format!("<dict>: {at}: {what}"));
    if let Ok(b) = v.downcast::<PyBool>() {
        return Ok(toml::Value::Boolean(b.is_true()));
    }
    if v.is_instance_of::<PyInt>() {
        return v
            .extract::<i64>()
            .map(toml::Value::Integer)
            .map_err(|_| bad("an integer outside the 64-bit range".into()));
    }
    if let Ok(f) = v.downcast::<PyFloat>() {
        return Ok(toml::Value::Float(f.value()));
    }
    if let Ok(s) = v.downcast::<PyString>() {
        return s
            .to_cow()
            .map(|s| toml::Value::String(s.into_owned()))
            .map_err(|e| bad(e.to_string()));
    }
    if let Ok(d) = v.downcast::<PyDict>() {
        let mut table = toml::map::Map::new();
        for (k, item) in d.iter() {
            let key: String = k
                .extract()
                .map_err(|_| bad(format!("the key {k} is not a string")))?;
            let value = to_toml(&item, &join(at, &key))?;
            table.insert(key, value);
        }
        return Ok(toml::Value::Table(table));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (i, item) in v.try_iter().map_err(|e| bad(e.to_string()))?.enumerate() {
            let item = item.map_err(|e| bad(e.to_string()))?;
            items.push(to_toml(&item, &format!("{at}[{i}]"))?);
        }
        return Ok(toml::Value::Array(items));
    }
    // NumPy arrays and scalars (np.int64, np.bool_): their plain Python value.
    if let Ok(plain) = v.call_method0("tolist") {
        if !plain.is(v) {
            return to_toml(&plain, at);
        }
    }
    let type_name = v
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into());
    Err(bad(format!(
        "a value of type {type_name} cannot be written in a spec (use str, int, float, bool, list or dict)"
    )))
}

/// A TOML document as a JSON value (the Python side loads it into a `dict`).
pub(crate) fn toml_to_json(text: &str) -> Result<serde_json::Value, Failure> {
    let value: toml::Value = toml::from_str(text)
        .map_err(|e| Failure::Spec(None, format!("cannot read the spec back: {e}")))?;
    serde_json::to_value(&value).map_err(|e| Failure::Design(e.to_string()))
}

/// `values` as native-endian `f64` bytes (viewed as a NumPy array on the Python side).
pub(crate) fn f64_bytes<'a>(values: impl Iterator<Item = &'a f64>) -> Vec<u8> {
    values.flat_map(|v| v.to_ne_bytes()).collect()
}
