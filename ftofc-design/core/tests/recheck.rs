//! `recheck_document`: a document designed from coefficients is re-derived bit for bit (every
//! field, check details included); one from poles agrees within the documented tolerances; an
//! edited certificate `P` or input is caught.

use ftofc_design_core::recheck::{recheck_document, TOLERANCES};
use ftofc_design_core::{design_str, DesignReport};

const COEFFS: &str = r#"
name = "coefficients"
p = 3
m = 1
dt = 1e-4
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
"#;

fn document(spec: &str) -> (DesignReport, String) {
    let report = design_str(spec, "spec.toml").unwrap();
    let json = report.to_json();
    (report, json)
}

#[test]
fn a_coefficient_document_is_re_derived_bit_for_bit() {
    let (report, json) = document(COEFFS);
    let r = recheck_document(&json, "doc.json").unwrap();
    assert_eq!(r.disagreement, None);
    let mut derived = r.derived.clone();
    derived.digest = None;
    // The whole document, `checks.detail` and the certificates included.
    assert_eq!(derived, report);
    assert_eq!(r.passed(), report.valid);
}

#[test]
fn a_pole_document_agrees_within_the_tolerances() {
    let spec = COEFFS
        .replace(
            "L = [9.123456789012345, 30.98765432109876, 45.5, 24.000000000000004]",
            "poles = [-1.234567891, -2.345678912, -3.456789123, -4.567891234]",
        )
        .replace("a = [2.0000000000000004, 3.1]", "poles = [-1.1, -2.2]");
    let (report, json) = document(&spec);
    let r = recheck_document(&json, "doc.json").unwrap();
    assert_eq!(r.disagreement, None, "{:?}", r.disagreement);
    // The floats that enter the pipeline are the document's own, exactly.
    assert_eq!(r.derived.observer.l, report.observer.l);
    assert_eq!(r.derived.observer.eigenvalues, report.observer.eigenvalues);
    let tol = TOLERANCES[0].1;
    for (a, b) in r
        .derived
        .observer
        .gain_polynomials
        .iter()
        .flatten()
        .zip(report.observer.gain_polynomials.iter().flatten())
    {
        assert!((a - b).abs() <= tol * a.abs().max(b.abs()), "{a} vs {b}");
    }
}

#[test]
fn an_edited_controller_p_or_input_is_named() {
    let (_, json) = document(COEFFS);
    let mut v: serde_json::Value = serde_json::from_str(&json).unwrap();
    // Doubling P keeps P >= I but changes the verified margin alpha (it scales with P).
    let p = v["certificates"]["controller"]["P"].clone();
    let doubled: Vec<Vec<f64>> = p
        .as_array()
        .unwrap()
        .iter()
        .map(|row| {
            row.as_array()
                .unwrap()
                .iter()
                .map(|x| 2.0 * x.as_f64().unwrap())
                .collect()
        })
        .collect();
    v["certificates"]["controller"]["P"] = serde_json::json!(doubled);
    let d = recheck_document(&v.to_string(), "doc.json")
        .unwrap()
        .disagreement
        .unwrap();
    assert_eq!(d.field, "certificates.controller.alpha", "{d}");
    // An input out of a spec rule is an error naming the field (exit 2).
    let mut v: serde_json::Value = serde_json::from_str(&json).unwrap();
    v["observer"]["T"] = serde_json::json!(-1.0);
    let e = recheck_document(&v.to_string(), "doc.json").unwrap_err();
    assert!(e.to_string().contains("observer.T"), "{e}");
}

#[test]
fn an_edited_sampled_p_fails_the_exact_re_check() {
    let (report, json) = document(COEFFS);
    assert!(report.certificates.as_ref().unwrap().sampled.verified);
    let mut v: serde_json::Value = serde_json::from_str(&json).unwrap();
    // P = I: the symmetric part of A - g c^T has a zero diagonal entry (row 2) beside a
    // non-zero off-diagonal one, so it is indefinite and ||I + dt F||_2 > 1 > r for small dt.
    let n = report.observer.l.len();
    let eye: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| f64::from(u8::from(i == j))).collect())
        .collect();
    v["certificates"]["sampled"]["P"] = serde_json::json!(eye);
    let d = recheck_document(&v.to_string(), "doc.json")
        .unwrap()
        .disagreement
        .unwrap();
    // The checks come first in the document: the sampled certificate's check is the first
    // field that disagrees.
    let i = report
        .checks
        .iter()
        .position(|c| c.name == "sampled observer certificate")
        .unwrap();
    assert_eq!(d.field, format!("checks[{i}].passed"), "{d}");
}
