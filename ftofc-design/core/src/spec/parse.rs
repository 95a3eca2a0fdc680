//! TOML text to the raw mirror, with serde's errors turned into messages that name the dotted
//! field first and keep the parser's line excerpt.

use super::raw::RawSpec;
use crate::error::{Error, Result};

/// Deserializes `text` into the raw mirror; an error is an [`Error::Parse`] from `origin`.
pub(super) fn raw_spec(text: &str, origin: &str) -> Result<RawSpec> {
    deserialize(text).map_err(|(field, e)| parse_error(origin, field, &e))
}

/// The message of a serde error at `field` (`None`: the top level, or a syntax error).
fn parse_error(origin: &str, field: Option<String>, e: &toml::de::Error) -> Error {
    let full = e.to_string();
    let message = match field {
        // A missing field of the top level, or a syntax error: no field to name.
        None => full.trim_end().replace('\n', "\n  "),
        Some(field) => {
            // The excerpt ("TOML parse error at line .., column ..", the line, a caret)
            // without the message it ends with, which now leads, after the field.
            let excerpt = full.trim_end();
            let excerpt = excerpt
                .strip_suffix(e.message().trim_end())
                .unwrap_or(excerpt)
                .trim_end();
            if excerpt.is_empty() {
                format!("{field}: {}", e.message().trim_end())
            } else {
                format!(
                    "{field}: {}\n  {}",
                    e.message().trim_end(),
                    excerpt.replace('\n', "\n  ")
                )
            }
        }
    };
    Error::Parse {
        origin: origin.to_string(),
        message,
    }
}

/// Deserializes `text`, returning on error the dotted path of the field where it happened
/// (`None` at the top level) with the parser's error.
fn deserialize<T: serde::de::DeserializeOwned>(
    text: &str,
) -> std::result::Result<T, (Option<String>, toml::de::Error)> {
    let de = toml::Deserializer::new(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = dotted(e.path());
        (path, e.into_inner())
    })
}

/// `observer.poles[1].re` for a serde path; `None` for the empty (top-level) path.
fn dotted(path: &serde_path_to_error::Path) -> Option<String> {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for seg in path.iter() {
        match seg {
            Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            Segment::Map { key } | Segment::Enum { variant: key } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(key);
            }
            Segment::Unknown => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push('?');
            }
        }
    }
    (!out.is_empty()).then_some(out)
}
