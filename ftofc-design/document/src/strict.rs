//! Reading a document's JSON text strictly: a key that appears twice in one object is refused
//! (plain `serde_json` keeps the last value, so `"valid": false, "valid": true` would read as
//! valid), and the text must not exceed [`MAX_DOCUMENT_BYTES`]. Both readers, the design core's
//! `check FILE.json` and the runtime's `Design::from_json`, read through [`read_value`].
//!
//! ```
//! use ftofc_document::{read_value, JsonError};
//! assert!(read_value(r#"{"p": 1, "observer": {"T": 1.0}}"#).is_ok());
//! match read_value(r#"{"p": 1, "observer": {"T": 1.0, "T": 2.0}}"#) {
//!     Err(JsonError::Duplicate { key, .. }) => assert_eq!(key, "observer.T"),
//!     other => panic!("{other:?}"),
//! }
//! ```

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use core::fmt;
use serde::de::{DeserializeSeed, Error as _, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Number, Value};

/// The largest document text read, in bytes. A document holds at most a few `9 x 9` matrices
/// and the spec; the largest `ftofc-design design` writes (`p = 8`, two-phase certificate) is
/// under 64 KiB, so 4 MiB leaves room for any spec the spec's own limits admit and still
/// bounds the parse.
pub const MAX_DOCUMENT_BYTES: usize = 4 << 20;

/// Why a document's text is not a JSON value the readers accept.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum JsonError {
    /// Longer than [`MAX_DOCUMENT_BYTES`].
    TooLarge {
        /// Its length in bytes.
        bytes: usize,
    },
    /// Not well-formed JSON.
    Syntax {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message (with its position).
        message: String,
    },
    /// A key appears twice in one object.
    Duplicate {
        /// Its dotted path, array indices left out (`observer.k2`, `checks.name`).
        key: String,
        /// 1-based line of the second occurrence's value.
        line: usize,
        /// 1-based column there.
        column: usize,
    },
}

impl fmt::Display for JsonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            JsonError::TooLarge { bytes } => write!(
                f,
                "document: {bytes} bytes, more than the {MAX_DOCUMENT_BYTES} a design document may have"
            ),
            JsonError::Syntax { message, .. } => write!(f, "malformed JSON: {message}"),
            JsonError::Duplicate { key, line, column } => write!(
                f,
                "{key}: duplicate key (line {line}, column {column}); each key may appear once in an object"
            ),
        }
    }
}

/// The marker that tells a duplicate-key error from a syntax error in `serde_json`'s message.
const DUPLICATE: &str = "\u{0}duplicate key ";

/// Parses `text` into a JSON value, refusing duplicate keys and texts longer than
/// [`MAX_DOCUMENT_BYTES`] (module docs). Nesting is bounded by `serde_json`'s recursion limit.
///
/// # Errors
/// [`JsonError`] says which rule failed and where.
pub fn read_value(text: &str) -> Result<Value, JsonError> {
    if text.len() > MAX_DOCUMENT_BYTES {
        return Err(JsonError::TooLarge { bytes: text.len() });
    }
    let mut de = serde_json::Deserializer::from_str(text);
    let value = Strict { path: "" }
        .deserialize(&mut de)
        .and_then(|v| de.end().map(|()| v))
        .map_err(|e| {
            let (line, column) = (e.line(), e.column());
            let message = e.to_string();
            match message.strip_prefix(DUPLICATE) {
                Some(rest) => JsonError::Duplicate {
                    key: rest.split('\u{0}').next().unwrap_or_default().to_string(),
                    line,
                    column,
                },
                None => JsonError::Syntax {
                    line,
                    column,
                    message,
                },
            }
        })?;
    Ok(value)
}

/// Builds a [`Value`] like `serde_json`'s own, but refuses a repeated key; `path` is the
/// dotted path of the value being read.
struct Strict<'p> {
    path: &'p str,
}

impl<'de> DeserializeSeed<'de> for Strict<'_> {
    type Value = Value;
    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Strict<'_> {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }
    fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
        Ok(Value::Number(v.into()))
    }
    fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
        Ok(Value::Number(v.into()))
    }
    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Value, E> {
        Number::from_f64(v)
            .map(Value::Number)
            .ok_or_else(|| E::custom("a number that is not finite"))
    }
    fn visit_str<E>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_string()))
    }
    fn visit_string<E>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }
    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_none<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut items = Vec::new();
        while let Some(v) = seq.next_element_seed(Strict { path: self.path })? {
            items.push(v);
        }
        Ok(Value::Array(items))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut out = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            let path = if self.path.is_empty() {
                key.clone()
            } else {
                format!("{}.{key}", self.path)
            };
            if out.contains_key(&key) {
                return Err(A::Error::custom(format!("{DUPLICATE}{path}\u{0}")));
            }
            let v = map.next_value_seed(Strict { path: &path })?;
            out.insert(key, v);
        }
        Ok(Value::Object(out))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicates_are_refused_at_every_depth() {
        for (text, key) in [
            (r#"{"valid": false, "valid": true}"#, "valid"),
            (r#"{"controller": {"k2": 1, "k2": 2}}"#, "controller.k2"),
            (r#"{"observer": {}, "observer": {}}"#, "observer"),
            (
                r#"{"checks": [{"name": "a"}, {"name": "b", "name": "c"}]}"#,
                "checks.name",
            ),
        ] {
            match read_value(text) {
                Err(JsonError::Duplicate { key: k, .. }) => assert_eq!(k, key, "{text}"),
                other => panic!("{text}: {other:?}"),
            }
        }
    }

    #[test]
    fn values_agree_with_serde_json() {
        let text =
            r#"{"a": [1, -2, 3.5e-7, 18446744073709551615, null, true, "x\n"], "b": {"c": {}}}"#;
        let plain: Value = serde_json::from_str(text).unwrap();
        assert_eq!(read_value(text).unwrap(), plain);
    }

    #[test]
    fn syntax_and_size() {
        assert!(matches!(
            read_value("{\"a\": 1,}"),
            Err(JsonError::Syntax { line: 1, .. })
        ));
        assert!(matches!(read_value("{} {}"), Err(JsonError::Syntax { .. })));
        let big = " ".repeat(MAX_DOCUMENT_BYTES + 1);
        assert_eq!(
            read_value(&big),
            Err(JsonError::TooLarge {
                bytes: MAX_DOCUMENT_BYTES + 1
            })
        );
    }
}
