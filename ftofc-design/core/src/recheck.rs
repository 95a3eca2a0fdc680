//! Re-verification of a design document (`ftofc-design check FILE.json`).
//!
//! In this order, each step bounded before the next one starts:
//!
//! 1. The text is read strictly ([`ftofc_document::read_value`]): at most
//!    [`ftofc_document::MAX_DOCUMENT_BYTES`], well-formed, no key twice in one object (an
//!    error naming the key, exit 2).
//! 2. The `digest` is verified before anything is computed from the content: a document
//!    whose digest is absent or does not match is refused (exit 1) whatever else it says.
//! 3. The typed fields are read (a missing or mistyped field is an error naming it, exit 2).
//! 4. The document's `spec` (the canonical TOML of the spec it was designed from) is parsed
//!    and validated like any spec, so every limit of the spec format bounds the work; then it
//!    is designed again by the same pipeline ([`crate::design_with`]), with the certificates
//!    if the document has them and with the document's `search`.
//! 5. Every field of the re-derived document is compared with the document's, exactly (the
//!    pipeline is deterministic and every number is written in shortest round-trip form, so
//!    an untouched document agrees bit for bit), the digest of the re-derived document last.
//!    A key the re-derivation does not produce (an edit, a later version's field) is a
//!    disagreement too. The certificates are thereby exactly re-verified: the re-derivation
//!    verifies the certificates it finds exactly, and they equal the document's.
//!
//! No field is taken on trust and none is compared loosely: nothing in a document can change
//! what `check` reports without changing a compared field.

use crate::certificate::CertSearch;
use crate::design::{design_with, DesignOptions};
use crate::error::{shorten_echoes, Error, Result};
use crate::spec::parse_spec;
use ftofc_document::{digest, read_value, DesignReport, JsonError, DIGEST_KEY, FIELDS};
use serde_json::Value;

pub use ftofc_document::MAX_DOCUMENT_BYTES;

/// A field whose re-derived value is not the document's.
#[derive(Clone, Debug, PartialEq)]
pub struct Disagreement {
    /// Dotted path with indices, e.g. `observer.gain_polynomials[1][2]` (as in
    /// `ftofc_document::FIELDS`).
    pub field: String,
    /// The document's value (JSON, shortened).
    pub document: String,
    /// The re-derived value (JSON, shortened).
    pub derived: String,
}

impl std::fmt::Display for Disagreement {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: the document has {}, re-derived {}",
            self.field, self.document, self.derived
        )
    }
}

/// The outcome of [`recheck_document`].
#[derive(Clone, Debug)]
pub struct Recheck {
    /// The document's `name` as written (shorten and escape it before echoing it).
    pub name: String,
    /// The re-derived document (its `digest` computed over its own content); `None` when the
    /// document's digest did not verify and nothing was derived.
    pub derived: Option<DesignReport>,
    /// The first field (schema order, `digest` last) that disagrees, if any.
    pub disagreement: Option<Disagreement>,
}

impl Recheck {
    /// True when every field agrees and every check passes.
    pub fn passed(&self) -> bool {
        self.disagreement.is_none() && self.derived.as_ref().is_some_and(|d| d.valid)
    }
}

/// Re-derives the design document `text` (module docs); `origin` names it in errors.
///
/// # Errors
/// [`Error::Parse`] for text that is too long, malformed JSON, a duplicate key, or a missing
/// or mistyped field (`spec` included); [`Error::Invalid`] for a `spec` or `search` that
/// breaks a rule (the field named); [`Error::Numeric`] when a numerical step fails: the
/// exit-2 errors of a spec.
///
/// ```
/// use ftofc_design_core::{design_str, recheck::recheck_document, EXAMPLE1_SPEC};
/// let json = design_str(EXAMPLE1_SPEC, "example1.toml")?.to_json();
/// assert!(recheck_document(&json, "gains.json")?.passed());
/// // An edit without a new digest is refused before anything is designed.
/// let edited = json.replacen("\"k2\": 2.0", "\"k2\": 3.0", 1);
/// let r = recheck_document(&edited, "gains.json")?;
/// assert!(r.derived.is_none() && r.disagreement.unwrap().field == "digest");
/// # Ok::<(), ftofc_design_core::Error>(())
/// ```
pub fn recheck_document(text: &str, origin: &str) -> Result<Recheck> {
    let parse = |message: String| Error::Parse {
        origin: origin.to_string(),
        message: shorten_echoes(&message),
    };
    let value = read_value(text).map_err(|e| match e {
        JsonError::Syntax { message, .. } => parse(format!("malformed JSON: {message}")),
        e => parse(e.to_string()),
    })?;
    let name = value
        .get("name")
        .and_then(Value::as_str)
        .unwrap_or_default()
        .to_string();
    let stored = value.get(DIGEST_KEY);
    let computed = digest(&value);
    if stored.and_then(Value::as_str) != Some(computed.as_str()) {
        let document = stored.map_or("(absent)".into(), shorten);
        return Ok(Recheck {
            name,
            derived: None,
            disagreement: Some(Disagreement {
                field: DIGEST_KEY.into(),
                document,
                derived: format!("\"{computed}\" (over the document's content)"),
            }),
        });
    }
    let doc: DesignReport = serde_path_to_error::deserialize(&value).map_err(|e| {
        let path = e.path().to_string();
        let field = if path == "." { "document".into() } else { path };
        parse(format!("{field}: {}", e.inner()))
    })?;
    let Some(spec_text) = &doc.spec else {
        return Err(parse(
            "spec: missing field `spec` (the spec the document was designed from; a document written before ftofc stored it cannot be re-derived: design it again)".into(),
        ));
    };
    let spec = parse_spec(spec_text, &format!("{origin}: spec"))?;
    let mut opts = DesignOptions {
        certificates: doc.certificates.is_some(),
        ..DesignOptions::default()
    };
    if let Some(name) = &doc.search {
        opts.cert.search = CertSearch::from_name(name).ok_or_else(|| Error::Invalid {
            origin: origin.to_string(),
            field: "search".into(),
            rule: shorten_echoes(&format!(
                "must be \"sdp\" (absent: the default search), got {name:?}"
            )),
        })?;
    }
    let mut derived = design_with(&spec, &opts)?;
    let mut derived_value = to_value(&derived, origin)?;
    let own = digest(&derived_value);
    derived.digest = Some(own.clone());
    if let Value::Object(map) = &mut derived_value {
        map.insert(DIGEST_KEY.into(), Value::String(own));
    }
    let disagreement = first_difference(&value, &derived_value);
    Ok(Recheck {
        name,
        derived: Some(derived),
        disagreement,
    })
}

fn to_value(doc: &DesignReport, origin: &str) -> Result<Value> {
    serde_json::to_value(doc).map_err(|e| Error::Numeric {
        origin: origin.to_string(),
        what: format!("cannot serialize the document: {e}"),
    })
}

/// The first field where `derived` differs from `doc`, in schema order (the order of
/// `ftofc_document::FIELDS`; keys it does not list after, alphabetically).
fn first_difference(doc: &Value, derived: &Value) -> Option<Disagreement> {
    let mut path = String::new();
    diff(doc, derived, &mut path, "")
}

/// The position of a dotted path (indices left out) in `FIELDS`; keys it does not list after
/// them, and the top-level `digest`, which covers all of them, last of all.
fn rank(schema_path: &str) -> usize {
    if schema_path == DIGEST_KEY {
        return usize::MAX;
    }
    FIELDS
        .iter()
        .position(|(p, _)| *p == schema_path)
        .unwrap_or(FIELDS.len())
}

fn diff(a: &Value, b: &Value, path: &mut String, schema: &str) -> Option<Disagreement> {
    let differ = |path: &str| {
        let (document, derived) = shorten_pair(a, b);
        Some(Disagreement {
            field: path.to_string(),
            document,
            derived,
        })
    };
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort_by_key(|k| (rank(&join(schema, k)), k.as_str()));
            keys.dedup();
            for k in keys {
                let sub = join(schema, k);
                let len = path.len();
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(k);
                let (va, vb) = (x.get(k.as_str()), y.get(k.as_str()));
                let found = match (va, vb) {
                    (Some(va), Some(vb)) => diff(va, vb, path, &sub),
                    _ => Some(Disagreement {
                        field: path.clone(),
                        document: va.map_or("(absent)".into(), shorten),
                        derived: vb.map_or("(absent)".into(), shorten),
                    }),
                };
                path.truncate(len);
                if found.is_some() {
                    return found;
                }
            }
            None
        }
        (Value::Array(x), Value::Array(y)) => {
            if x.len() != y.len() {
                return differ(path);
            }
            for (i, (va, vb)) in x.iter().zip(y).enumerate() {
                let len = path.len();
                path.push_str(&format!("[{i}]"));
                let found = diff(va, vb, path, schema);
                path.truncate(len);
                if found.is_some() {
                    return found;
                }
            }
            None
        }
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64(), y.as_f64());
            match (x, y) {
                (Some(x), Some(y)) if x == y => None,
                _ => differ(path),
            }
        }
        _ if a == b => None,
        _ => differ(path),
    }
}

fn join(schema: &str, key: &str) -> String {
    if schema.is_empty() {
        key.to_string()
    } else {
        format!("{schema}.{key}")
    }
}

/// A value as JSON, at most 80 characters (longer ones end in `...`).
fn shorten(v: &Value) -> String {
    clip(&v.to_string(), 0)
}

/// Two values as JSON, each clipped to 80 characters from a little before where they first
/// differ (so the difference shows).
fn shorten_pair(a: &Value, b: &Value) -> (String, String) {
    let (x, y) = (a.to_string(), b.to_string());
    let same = x
        .char_indices()
        .zip(y.chars())
        .find(|((_, c), d)| c != d)
        .map_or(x.len().min(y.len()), |((i, _), _)| i);
    let from = x[..same].char_indices().rev().nth(20).map_or(0, |(i, _)| i);
    (clip(&x, from), clip(&y, from))
}

/// `s` from byte `from` (a char boundary of both texts' common prefix), at most 80 characters.
fn clip(s: &str, from: usize) -> String {
    let head = if from > 0 { "..." } else { "" };
    let rest = &s[from..];
    match rest.char_indices().nth(80) {
        Some((i, _)) => format!("{head}{}...", &rest[..i]),
        None => format!("{head}{rest}"),
    }
}
