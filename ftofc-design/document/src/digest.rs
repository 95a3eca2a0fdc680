//! The content digest of a design document (`"digest": "sha256:<hex>"`, `docs/DESIGN-JSON.md`):
//! SHA-256 over the document's canonical form, the one definition that the writer (the design
//! core, through [`crate::DesignReport::to_json`]) and the readers (`ftofc_runtime::Design::from_json`,
//! `ftofc-design check FILE.json`) share.
//!
//! The canonical form is computed from the JSON value, not from the typed struct, so it covers
//! every key of the document, also keys a reader does not know (a later version's fields):
//!
//! - the top-level key `digest` is left out (everything else is kept, nested keys named
//!   `digest` too);
//! - no whitespace; objects as `{"key":value,...}` with the keys sorted by their UTF-8 bytes,
//!   arrays as `[v,...]` in their order, `null`, `true`, `false`;
//! - every number is taken as the `f64` it denotes: an integral value of magnitude below `2^53`
//!   is written as a decimal integer (`6`, `-3`, `0` also for `-0.0`), any other value in
//!   exponent form with the shortest digits that round-trip, `<d>[.<ddd>]e<exp>` (`1e-4`,
//!   `4.3864e-1`, `2.5e53`), as Rust's `{:e}` writes it. So `6`, `6.0` and `0.6e1` are the same
//!   content;
//! - strings in double quotes, with `"` and `\` escaped as `\"` and `\\`, the control characters
//!   U+0000..U+001F as `\b`, `\f`, `\n`, `\r`, `\t` or `\u00xx` (lowercase hex), everything else
//!   as its UTF-8 bytes.
//!
//! ```
//! use ftofc_document::{canonical, digest};
//! let v: serde_json::Value = serde_json::from_str(
//!     r#"{"p": 2, "dt": 1.0e-4, "name": "a\tb", "digest": "sha256:00", "x": [6.0, -0.0, 0.5]}"#,
//! ).unwrap();
//! assert_eq!(canonical(&v), r#"{"dt":1e-4,"name":"a\tb","p":2,"x":[6,0,5e-1]}"#);
//! assert!(digest(&v).starts_with("sha256:") && digest(&v).len() == 7 + 64);
//! ```

use alloc::string::String;
use core::fmt::Write;
use serde_json::Value;
use sha2::{Digest, Sha256};

/// The top-level key that holds the digest (left out of the canonical form).
pub const DIGEST_KEY: &str = "digest";

/// The prefix of the digest's text: the hash function.
const PREFIX: &str = "sha256:";

/// The canonical form of `doc` (module docs): what [`digest`] hashes.
pub fn canonical(doc: &Value) -> String {
    let mut out = String::new();
    write_value(&mut out, doc, true);
    out
}

/// `"sha256:<64 lowercase hex digits>"`: SHA-256 of [`canonical`]`(doc)`.
pub fn digest(doc: &Value) -> String {
    let hash = Sha256::digest(canonical(doc).as_bytes());
    let mut out = String::with_capacity(PREFIX.len() + 64);
    out.push_str(PREFIX);
    for b in hash {
        // Writing to a String cannot fail.
        let _ = write!(out, "{b:02x}");
    }
    out
}

fn write_value(out: &mut String, v: &Value, top: bool) {
    match v {
        Value::Null => out.push_str("null"),
        Value::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
        Value::Number(n) => write_number(out, n.as_f64().unwrap_or(f64::NAN)),
        Value::String(s) => write_string(out, s),
        Value::Array(items) => {
            out.push('[');
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_value(out, item, false);
            }
            out.push(']');
        }
        Value::Object(map) => {
            // Sorted here, whatever order the map keeps (serde_json's `preserve_order`).
            let mut keys: alloc::vec::Vec<&String> = map
                .keys()
                .filter(|k| !(top && k.as_str() == DIGEST_KEY))
                .collect();
            keys.sort();
            out.push('{');
            for (i, k) in keys.into_iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_string(out, k);
                out.push(':');
                write_value(out, &map[k.as_str()], false);
            }
            out.push('}');
        }
    }
}

/// Integral values below `2^53` as integers, everything else in shortest exponent form.
fn write_number(out: &mut String, x: f64) {
    const EXACT_INT: f64 = 9_007_199_254_740_992.0; // 2^53
    if x.is_finite() && x == (x as i64) as f64 && x.abs() < EXACT_INT {
        let _ = write!(out, "{}", x as i64);
    } else {
        let _ = write!(out, "{x:e}");
    }
}

fn write_string(out: &mut String, s: &str) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\u{8}' => out.push_str("\\b"),
            '\u{c}' => out.push_str("\\f"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn numbers_are_their_f64_value() {
        let cases: [(f64, &str); 9] = [
            (6.0, "6"),
            (-3.0, "-3"),
            (-0.0, "0"),
            (1e-4, "1e-4"),
            (0.43864, "4.3864e-1"),
            (1e20, "1e20"),
            (9_007_199_254_740_992.0, "9.007199254740992e15"),
            (0.1 + 0.2, "3.0000000000000004e-1"),
            (f64::MIN_POSITIVE, "2.2250738585072014e-308"),
        ];
        for (x, want) in cases {
            let mut s = String::new();
            write_number(&mut s, x);
            assert_eq!(s, want, "{x}");
        }
    }

    #[test]
    fn only_the_top_level_digest_is_left_out() {
        let v = json!({"digest": "x", "b": {"digest": 1}, "a": "\u{1}\"\\é"});
        assert_eq!(
            canonical(&v),
            "{\"a\":\"\\u0001\\\"\\\\é\",\"b\":{\"digest\":1}}"
        );
    }

    #[test]
    fn sha256_of_the_canonical_bytes() {
        // SHA-256("{}") from FIPS 180-4 arithmetic (sha256sum of the 2 bytes `{}`).
        assert_eq!(
            digest(&json!({"digest": "anything"})),
            "sha256:44136fa355b3678a1146ad16f7e8649e94fb4fc21fe77e8310c060f61caaff8a"
        );
    }
}
