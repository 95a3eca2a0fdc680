//! `recheck_document`: a document is re-derived bit for bit from the spec it carries (every
//! field, check details and certificates included, whether the spec gave coefficients or
//! poles); the digest is verified before anything else; with the digest recomputed, an edit
//! of any field, a duplicate key or an absurd count is named, quickly and without a panic.

use ftofc_design_core::recheck::recheck_document;
use ftofc_design_core::{design_str, DesignReport, Error};
use serde_json::{json, Value};

const COEFFS: &str = r#"
name = "coefficients"
p = 3
m = 1
dt = 1e-4
dt_range = [5e-5, 1e-4]
[observer]
T = 1.7
L = [9.123456789012345, 30.98765432109876, 45.5, 24.000000000000004]
sigma_S = 0.3
[controller]
T = 2.3
a = [2.0000000000000004, 3.1]
k2 = 1.5
theta = 300.0
phi = 0.01
du_max = 1e4
[reference]
rate_bounds = [1.0, 1.0, 1.0, 0.5]
"#;

fn document(spec: &str) -> (DesignReport, String) {
    let report = design_str(spec, "spec.toml").unwrap();
    let json = report.to_json();
    (report, json)
}

/// The document `json` with `edit` applied and its digest recomputed (what a careful forger,
/// or a tool that rewrites the file, does).
fn resealed(json: &str, edit: impl FnOnce(&mut Value)) -> String {
    let mut v: Value = serde_json::from_str(json).unwrap();
    edit(&mut v);
    v["digest"] = Value::String(ftofc_document::digest(&v));
    serde_json::to_string_pretty(&v).unwrap()
}

/// An edit of a document's JSON value.
type Edit = Box<dyn Fn(&mut Value)>;

/// The field of the first disagreement, indices left out (`certificates.sampled.P`).
fn disagreement(text: &str) -> String {
    let r = recheck_document(text, "doc.json").unwrap();
    let field = r.disagreement.expect("a disagreement").field;
    let mut out = String::new();
    let mut depth = 0;
    for c in field.chars() {
        match c {
            '[' => depth += 1,
            ']' => depth -= 1,
            c if depth == 0 => out.push(c),
            _ => {}
        }
    }
    out
}

#[test]
fn documents_are_re_derived_bit_for_bit_from_coefficients_and_from_poles() {
    let poles = COEFFS
        .replace(
            "L = [9.123456789012345, 30.98765432109876, 45.5, 24.000000000000004]",
            "poles = [-1.234567891, -2.345678912, -3.456789123, -4.567891234]",
        )
        .replace("a = [2.0000000000000004, 3.1]", "poles = [-1.1, -2.2]");
    for spec in [COEFFS.to_string(), poles] {
        let (report, json) = document(&spec);
        let r = recheck_document(&json, "doc.json").unwrap();
        assert_eq!(r.disagreement, None);
        let mut derived = r.derived.clone().unwrap();
        derived.digest = None;
        // The whole document, `checks.detail` and the certificates included.
        assert_eq!(derived, report);
        assert_eq!(r.passed(), report.valid);
    }
}

#[test]
fn the_digest_is_verified_before_anything_is_derived() {
    let (_, json) = document(COEFFS);
    // Any edit without a new digest, even one that would break a spec rule.
    let edited = json.replacen("\"T\": 1.7", "\"T\": -1.0", 1);
    let r = recheck_document(&edited, "doc.json").unwrap();
    assert!(r.derived.is_none());
    assert_eq!(r.disagreement.unwrap().field, "digest");
    let mut v: Value = serde_json::from_str(&json).unwrap();
    v.as_object_mut().unwrap().remove("digest");
    assert_eq!(disagreement(&v.to_string()), "digest");
}

#[test]
fn every_edited_field_is_named_with_the_digest_recomputed() {
    let (report, json) = document(COEFFS);
    assert!(report.certificates.as_ref().unwrap().sampled.verified);
    let n = report.observer.l.len();
    let eye: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| f64::from(u8::from(i == j))).collect())
        .collect();
    let cases: Vec<(&str, Edit)> = vec![
        (
            "controller.k2",
            Box::new(|v| v["controller"]["k2"] = json!(3.0)),
        ),
        (
            "certificates.sampled.vertices",
            Box::new(|v| v["certificates"]["sampled"]["vertices"] = json!(3)),
        ),
        (
            "certificates.sampled.pieces",
            Box::new(|v| v["certificates"]["sampled"]["pieces"] = json!(1_000_000_000u64)),
        ),
        (
            "certificates.sampled.pieces",
            Box::new(|v| v["certificates"]["sampled"]["pieces"] = json!(u64::MAX)),
        ),
        (
            "certificates.sampled.P",
            Box::new(move |v| v["certificates"]["sampled"]["P"] = json!(eye.clone())),
        ),
        (
            "certificates.observer.beta_max",
            Box::new(|v| {
                let b = v["certificates"]["observer"]["beta_max"].as_f64().unwrap();
                v["certificates"]["observer"]["beta_max"] = json!(b * 0.5);
            }),
        ),
        (
            "certificates.controller.vacuous",
            Box::new(|v| v["certificates"]["controller"]["vacuous"] = json!(true)),
        ),
        (
            "discretization.max_spectral_radius",
            Box::new(|v| v["discretization"]["max_spectral_radius"] = json!(1.0007)),
        ),
        (
            "checks.detail",
            Box::new(|v| v["checks"][0]["detail"] = json!("edited")),
        ),
        (
            "dt_range",
            Box::new(|v| {
                v.as_object_mut()
                    .unwrap()
                    .remove("dt_range")
                    .map(|_| ())
                    .unwrap()
            }),
        ),
        ("later_field", Box::new(|v| v["later_field"] = json!(1))),
    ];
    for (field, edit) in cases {
        let text = resealed(&json, edit);
        assert_eq!(disagreement(&text), field);
    }
}

#[test]
fn a_spec_edited_in_the_document_is_designed_as_written() {
    let (_, json) = document(COEFFS);
    // The document's spec says k2 = 3 while its controller says 1.5: the re-derivation of
    // the spec disagrees with the document's derived fields (first the checks that use k2).
    let text = resealed(&json, |v| {
        let s = v["spec"].as_str().unwrap().replace("k2 = 1.5", "k2 = 3.0");
        v["spec"] = json!(s);
    });
    assert_eq!(disagreement(&text), "checks.detail");
    let text = resealed(&json, |v| {
        let s = v["spec"].as_str().unwrap().replace("k2 = 1.5", "k2 = 3.0");
        v["spec"] = json!(s);
        let checks = design_str(v["spec"].as_str().unwrap(), "x").unwrap().checks;
        v["checks"] = serde_json::to_value(checks).unwrap();
    });
    assert_eq!(disagreement(&text), "controller.k2");
    // A spec that breaks a rule is an error naming the field (exit 2).
    let text = resealed(&json, |v| {
        let s = v["spec"].as_str().unwrap().replace("T = 1.7", "T = -1.0");
        v["spec"] = json!(s);
    });
    let e = recheck_document(&text, "doc.json").unwrap_err();
    assert!(
        matches!(e, Error::Invalid { ref field, .. } if field == "observer.T"),
        "{e}"
    );
    // A document without its spec cannot be re-derived (exit 2, naming `spec`).
    let text = resealed(&json, |v| {
        v.as_object_mut().unwrap().remove("spec");
    });
    let e = recheck_document(&text, "doc.json").unwrap_err();
    assert!(e.to_string().contains("spec: missing field"), "{e}");
}

#[test]
fn duplicate_keys_and_absurd_sizes_are_refused_before_any_work() {
    let (_, json) = document(COEFFS);
    for (text, key) in [
        (json.replacen("\"p\": 3", "\"p\": 2, \"p\": 3", 1), "p"),
        (
            json.replacen("\"k2\": 1.5", "\"k2\": 1.5, \"k2\": 1.5", 1),
            "controller.k2",
        ),
    ] {
        let e = recheck_document(&text, "doc.json").unwrap_err();
        assert!(
            e.to_string().contains(&format!("{key}: duplicate key")),
            "{e}"
        );
    }
    // A count that is not an integer is a type error naming it.
    let text = resealed(&json, |v| {
        v["certificates"]["sampled"]["pieces"] = json!(1e9)
    });
    let e = recheck_document(&text, "doc.json").unwrap_err();
    assert!(e.to_string().contains("certificates.sampled.pieces"), "{e}");
    let long = format!("{json}{}", " ".repeat(ftofc_document::MAX_DOCUMENT_BYTES));
    let e = recheck_document(&long, "doc.json").unwrap_err();
    assert!(e.to_string().contains("bytes, more than"), "{e}");
}

#[test]
fn the_search_option_is_recorded_and_re_used() {
    let spec = ftofc_design_core::parse_spec(COEFFS, "spec.toml").unwrap();
    let mut opts = ftofc_design_core::DesignOptions::default();
    opts.cert.search = ftofc_design_core::certificate::CertSearch::Sdp;
    let report = ftofc_design_core::design_with(&spec, &opts).unwrap();
    assert_eq!(report.search.as_deref(), Some("sdp"));
    let json = report.to_json();
    let r = recheck_document(&json, "doc.json").unwrap();
    assert_eq!(r.disagreement, None);
    let text = resealed(&json, |v| v["search"] = json!("fastest"));
    let e = recheck_document(&text, "doc.json").unwrap_err();
    assert!(
        matches!(e, Error::Invalid { ref field, .. } if field == "search"),
        "{e}"
    );
}
