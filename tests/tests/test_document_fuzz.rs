//! A bounded mutation fuzz of design documents through both readers, `check FILE.json`'s
//! `recheck_document` and the runtime's `Design::from_json`: real documents (three specs, three
//! profiles of `p`), each mutated at random (a number, a string, a boolean or a count replaced,
//! a key dropped, duplicated or added, the text cut, the `spec` text edited), with the digest
//! recomputed for most mutations so that they reach the re-derivation. Every case must return
//! (no panic) and keep the contract:
//!
//! - a mutated document that `recheck_document` accepts is exactly the document `design`
//!   writes for the spec it carries (a no-op, or an edit of a spec input that no derived field
//!   depends on);
//! - `Design::from_json` either refuses it or reads the document's own numbers, and never
//!   accepts a text that `recheck_document` refuses for a duplicate key or its length.
//!
//! The mutations are drawn from a fixed seed (a failure reproduces); `FTOFC_FUZZ_CASES` sets
//! how many per document (default 120).

use ftofc_design_core::design_str;
use ftofc_design_core::recheck::recheck_document;
use ftofc_document::digest;
use ftofc_runtime::Design;
use serde_json::{json, Value};

const SPECS: [&str; 3] = [
    r#"
name = "fuzz-p1"
p = 1
dt = 1e-3
[observer]
T = 1.0
bandwidth = 4.0
sigma_S = 0.5
[controller]
T = 1.0
a = []
k2 = 1.0
theta = 5.0
"#,
    r#"
name = "fuzz-p2"
p = 2
dt = 1e-4
dt_range = [5e-5, 1e-4]
[observer]
T = 5.0
poles = [-2.0, -3.0, -4.0]
sigma_S = 0.7072
[controller]
T = 5.0
a = [1.0]
k2 = 2.0
theta = 25.0
phi = 0.01
u_min = -50.0
u_max = 50.0
du_max = 1e4
[reference]
rate_bounds = [1.0, 1.0, 0.5]
"#,
    r#"
name = "fuzz-p3"
p = 3
m = 1
dt = 1e-4
[observer]
T = 1.7
bandwidth = 6.0
profile = "unbounded"
[controller]
T = 2.3
bandwidth = 2.0
k2 = 1.5
theta = 30.0
phi = 0.01
profile = "fixed"
"#,
];

/// xorshift64*: a small deterministic generator (the cases are the same on every run).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Every path to a leaf (or to any object key) of `v`, as JSON pointers.
fn pointers(v: &Value, at: String, out: &mut Vec<String>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let p = format!("{at}/{k}");
                out.push(p.clone());
                pointers(x, p, out);
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                pointers(x, format!("{at}/{i}"), out);
            }
        }
        _ => {}
    }
}

/// A replacement for a leaf: numbers of every awkward size, strings with control characters
/// or of 100 kB, booleans flipped, structures where numbers were.
fn replacement(rng: &mut Rng, old: &Value) -> Value {
    let numbers = [
        json!(0),
        json!(-1),
        json!(1e300),
        json!(-1e-300),
        json!(5e-324),
        json!(u64::MAX),
        json!(1_000_000_000u64),
        json!(1e9),
        json!(0.5),
        json!(1.0007),
    ];
    match (old, rng.below(4)) {
        (Value::Bool(b), _) => json!(!b),
        (Value::String(_), 0) => json!("\u{1b}[31mred\u{7}"),
        (Value::String(_), 1) => json!("x".repeat(100_000)),
        (_, 3) => json!([[1.0, 2.0], {"a": null}]),
        _ => numbers[rng.below(numbers.len())].clone(),
    }
}

/// One mutated text of `doc` (possibly a no-op, which may pass the re-check).
fn mutate(rng: &mut Rng, doc: &Value, text: &str) -> String {
    let mut v = doc.clone();
    let mut paths = Vec::new();
    pointers(&v, String::new(), &mut paths);
    let path = paths[rng.below(paths.len())].clone();
    match rng.below(8) {
        // The text cut somewhere.
        0 => return text[..rng.below(text.len())].to_string(),
        // A key repeated with another value, in the text (a JSON value cannot hold it).
        1 => {
            let key = path.rsplit('/').next().unwrap_or_default();
            let pat = format!("\"{key}\": ");
            if let Some(at) = text.find(&pat) {
                let mut out = text.to_string();
                out.insert_str(at, &format!("\"{key}\": 0, "));
                return out;
            }
        }
        // A key removed.
        2 => {
            let (parent, key) = path.rsplit_once('/').unwrap();
            if let Some(Value::Object(m)) = v.pointer_mut(parent) {
                m.remove(key);
            }
        }
        // A key no version writes.
        3 => v["from_the_future"] = json!({"x": 1}),
        // The spec text edited: a number in it changed.
        4 => {
            let s = v["spec"].as_str().unwrap_or_default().to_string();
            let digits: Vec<usize> = s
                .char_indices()
                .filter(|(_, c)| c.is_ascii_digit())
                .map(|(i, _)| i)
                .collect();
            if !digits.is_empty() {
                let at = digits[rng.below(digits.len())];
                let d = char::from(b'0' + (rng.below(10) as u8));
                let mut t = s.clone();
                t.replace_range(at..at + 1, &d.to_string());
                v["spec"] = json!(t);
            }
        }
        // A leaf replaced.
        _ => {
            if let Some(x) = v.pointer_mut(&path) {
                *x = replacement(rng, x);
            }
        }
    }
    // Most mutations are resealed, so that they reach the re-derivation; some are not, so
    // the digest check is exercised too.
    if rng.below(5) != 0 {
        v["digest"] = Value::String(digest(&v));
    }
    serde_json::to_string_pretty(&v).unwrap()
}

/// The JSON pointer of the first place where `b` differs from `a`, with both values.
fn first_change(a: &Value, b: &Value, at: String) -> Option<(String, String, String)> {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            x.keys()
                .chain(y.keys())
                .find_map(|k| match (x.get(k), y.get(k)) {
                    (Some(p), Some(q)) => first_change(p, q, format!("{at}/{k}")),
                    (p, q) => Some((format!("{at}/{k}"), format!("{p:?}"), format!("{q:?}"))),
                })
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .find_map(|(i, (p, q))| first_change(p, q, format!("{at}/{i}"))),
        _ if a == b => None,
        _ => Some((at, a.to_string(), b.to_string())),
    }
}

#[test]
fn mutated_documents_keep_both_readers_contracts() {
    let cases: usize = std::env::var("FTOFC_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(120);
    let mut rng = Rng(0x5eed_f70f_c0de_0001);
    let (mut refused, mut errors, mut passed) = (0, 0, 0);
    for spec in SPECS {
        let report = design_str(spec, "fuzz.toml").unwrap();
        assert!(report.valid, "{spec}");
        let text = report.to_json();
        let doc: Value = serde_json::from_str(&text).unwrap();
        let unchanged = recheck_document(&text, "fuzz.json").unwrap();
        assert!(unchanged.passed(), "{:?}", unchanged.disagreement);
        for _ in 0..cases {
            let mutated = mutate(&mut rng, &doc, &text);
            let checked = recheck_document(&mutated, "fuzz.json");
            let loaded = Design::from_json(&mutated);
            match &checked {
                Ok(r) if r.passed() => {
                    // A document that passes is exactly what `design` writes for the spec it
                    // carries (an edit of an input no derived field depends on, such as
                    // `reference.rate_bounds[0]`, is such a document).
                    let v: Value = serde_json::from_str(&mutated).unwrap();
                    let again = design_str(v["spec"].as_str().unwrap(), "fuzz.toml").unwrap();
                    let again: Value = serde_json::from_str(&again.to_json()).unwrap();
                    assert!(
                        v == again,
                        "a document that is not the design of its spec passed the re-check at {:?}",
                        first_change(&again, &v, String::new())
                    );
                    assert!(loaded.is_ok(), "{loaded:?}");
                    passed += 1;
                }
                Ok(_) => refused += 1,
                Err(e) => {
                    assert_eq!(e.exit_code(), 2, "{e}");
                    let msg = e.to_string();
                    if msg.contains("duplicate key") || msg.contains("malformed JSON") {
                        assert!(
                            loaded.is_err(),
                            "from_json accepted what check refused: {msg}"
                        );
                    }
                    errors += 1;
                }
            }
        }
    }
    eprintln!("{refused} refused, {errors} errors, {passed} passed");
    // Each outcome occurs, so the mutations reach every stage.
    assert!(
        refused > 0 && errors > 0,
        "{refused} refused, {errors} errors, {passed} passed"
    );
}
