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
//!   exponent form `<d>[.<ddd>]e<exp>` (`1e-4`, `4.3864e-1`, `2.5e53`) with the digits that
//!   ECMA-262 `Number::toString` chooses (RFC 8785 section 3.2.2.3): the fewest that read back
//!   as the value, of those the closest, and of two equally close the even one
//!   (`-1824.04156494140625` is `-1.8240415649414062e3`). So `6`, `6.0` and `0.6e1` are the
//!   same content;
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
    sha256(canonical(doc).as_bytes())
}

/// `"sha256:<64 lowercase hex digits>"` of `bytes` (the form of [`digest`], also used for a
/// sweep CSV's spec identity).
pub fn sha256(bytes: &[u8]) -> String {
    let hash = Sha256::digest(bytes);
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

/// Integral values below `2^53` as integers, everything else in exponent form with the digits
/// of ECMA-262 `Number::toString` ([`shortest_digits`]).
fn write_number(out: &mut String, x: f64) {
    const EXACT_INT: f64 = 9_007_199_254_740_992.0; // 2^53
    if x.is_finite() && x == (x as i64) as f64 && x.abs() < EXACT_INT {
        let _ = write!(out, "{}", x as i64);
        return;
    }
    let Some((d, q)) = shortest_digits(x.abs()) else {
        // Not finite: a JSON value never holds one (kept total rather than panicking).
        let _ = write!(out, "{x:e}");
        return;
    };
    let all = alloc::format!("{d}");
    let digits = all.trim_end_matches('0');
    if x < 0.0 {
        out.push('-');
    }
    out.push_str(&digits[..1]);
    if digits.len() > 1 {
        out.push('.');
        out.push_str(&digits[1..]);
    }
    // d 10^q with d's first digit before the point.
    let _ = write!(out, "e{}", q + all.len() as i32 - 1);
}

/// `(d, q)` with `d * 10^q` the decimal that ECMA-262 `Number::toString` (and RFC 8785,
/// section 3.2.2.3) chooses for the positive finite `x`: the fewest digits that read back as
/// `x`; of those, the closest to `x`; of two equally close, the one with `d` even. `None` for a
/// non-finite `x`.
///
/// Rust's `{:e}` gives the fewest digits and the closest, but decides an exact tie upwards
/// (`1824.04156494140625`, exactly between `...062` and `...063`, prints `...063`); the tie
/// is detected in exact integer arithmetic and sent to the even neighbour when that reads back
/// as `x` too.
fn shortest_digits(x: f64) -> Option<(u64, i32)> {
    if !x.is_finite() {
        return None;
    }
    let text = alloc::format!("{x:e}");
    let (mantissa, exp) = text.split_once('e')?;
    let digits: alloc::string::String = mantissa.chars().filter(|c| *c != '.').collect();
    let d: u64 = digits.parse().ok()?;
    let q = exp.parse::<i32>().ok()? - (digits.len() as i32 - 1);
    // x between d and a neighbour, exactly halfway: 2x = (2d -+ 1) 10^q.
    let other = [d.wrapping_sub(1), d + 1]
        .into_iter()
        .find(|&n| is_half_way(x, u128::from(d) + u128::from(n), q));
    match other {
        Some(n) if d % 2 == 1 && reads_back(n, q, x) => Some((n, q)),
        _ => Some((d, q)),
    }
}

/// Whether `2 x == t 10^q` exactly, for odd `t` (`x` positive and finite).
fn is_half_way(x: f64, t: u128, q: i32) -> bool {
    // 2x = m 2^v with m odd.
    let bits = x.to_bits();
    let (frac, biased) = (bits & ((1 << 52) - 1), (bits >> 52) as i32);
    let (mut m, mut v) = if biased == 0 {
        (frac, -1074 + 1)
    } else {
        (frac | 1 << 52, biased - 1075 + 1)
    };
    if m == 0 || t % 2 == 0 {
        return false;
    }
    let zeros = m.trailing_zeros();
    m >>= zeros;
    v += zeros as i32;
    // t 10^q = t 5^q 2^q with t and 5 odd: the powers of two must agree, then the odd parts.
    if v != q {
        return false;
    }
    let five = |k: u32| 5u128.checked_pow(k);
    match q {
        0.. => five(q as u32).and_then(|p| p.checked_mul(t)) == Some(u128::from(m)),
        _ => five(q.unsigned_abs()).and_then(|p| p.checked_mul(u128::from(m))) == Some(t),
    }
}

/// Whether the decimal `n * 10^q` reads back as `x`.
fn reads_back(n: u64, q: i32, x: f64) -> bool {
    alloc::format!("{n}e{q}").parse::<f64>() == Ok(x)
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
        let cases: [(f64, &str); 11] = [
            (6.0, "6"),
            (-3.0, "-3"),
            (-0.0, "0"),
            (1e-4, "1e-4"),
            (0.43864, "4.3864e-1"),
            (1e20, "1e20"),
            (9_007_199_254_740_992.0, "9.007199254740992e15"),
            (0.1 + 0.2, "3.0000000000000004e-1"),
            (f64::MIN_POSITIVE, "2.2250738585072014e-308"),
            (5e-324, "5e-324"),
            (f64::MAX, "1.7976931348623157e308"),
        ];
        for (x, want) in cases {
            let mut s = String::new();
            write_number(&mut s, x);
            assert_eq!(s, want, "{x}");
        }
    }

    /// Exact ties: `x` is exactly halfway between two 17-digit decimals that both read back
    /// as `x` (the literals below), and the even one is written (ECMA-262 `Number::toString`),
    /// whichever side it is on.
    #[test]
    fn a_tie_goes_to_the_even_digits() {
        // (the exact decimal of x, x as a dyadic fraction, the two neighbours, what is written)
        let cases: [(&str, f64, [&str; 2], &str); 4] = [
            // 1824 + 681 / 2^14 = 1824.04156494140625 exactly.
            (
                "-1824.04156494140625",
                -(1824.0 + 681.0 / 16384.0),
                ["-1824.0415649414062", "-1824.0415649414063"],
                "-1.8240415649414062e3",
            ),
            // A certificate entry of `design specs/examples/dc-motor.toml --search sdp`:
            // 41059253 / 2^14.
            (
                "-2506.05792236328125",
                -41_059_253.0 / 16384.0,
                ["-2506.0579223632812", "-2506.0579223632813"],
                "-2.5060579223632812e3",
            ),
            // 882 + 2213 / 2^14 = 882.13507080078125: the even neighbour is below.
            (
                "882.13507080078125",
                882.0 + 2213.0 / 16384.0,
                ["882.1350708007812", "882.1350708007813"],
                "8.821350708007812e2",
            ),
            // 95 + 13991 / 2^15 = 95.426971435546875: the even neighbour is above.
            (
                "95.426971435546875",
                95.0 + 13991.0 / 32768.0,
                ["95.42697143554687", "95.42697143554688"],
                "9.542697143554688e1",
            ),
        ];
        for (decimal, exact, pair, want) in cases {
            let x: f64 = decimal.parse().unwrap();
            assert_eq!(x, exact);
            for p in pair {
                assert_eq!(p.parse::<f64>(), Ok(x), "{p} reads back as {x}");
            }
            let mut s = String::new();
            write_number(&mut s, x);
            assert_eq!(s, want);
        }
    }

    /// Over many bit patterns: the text reads back as the value and has as few digits as
    /// Rust's shortest `{:e}` (which differs only on ties).
    #[test]
    fn every_number_reads_back_with_the_fewest_digits() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        for _ in 0..20_000 {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let x = f64::from_bits(state);
            if !x.is_finite() || x.fract() == 0.0 {
                continue;
            }
            let mut s = String::new();
            write_number(&mut s, x);
            assert_eq!(s.parse::<f64>(), Ok(x), "{s}");
            let digits = |t: &str| t.split('e').next().map_or(0, |m| m.trim_matches('-').len());
            assert_eq!(digits(&s), digits(&alloc::format!("{x:e}")), "{x:e}");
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
