//! The hints of failing Remark 4 / Theorem 1 certificates and of a non-Hurwitz `L` name values
//! that pass by fresh designs of the modified spec.

use ftofc_design_core::{design_str, Check, DesignReport};

fn check<'a>(r: &'a DesignReport, name: &str) -> &'a Check {
    r.checks.iter().find(|c| c.name == name).unwrap()
}

#[path = "support/text.rs"]
mod text;
use text::after;

#[test]
fn remark4_certificate_hint_values_verify() {
    let spec = include_str!("../../../specs/invalid/check-remark4.toml");
    let r = design_str(spec, "r.toml").unwrap();
    let c = check(&r, "Remark 4 certificate");
    assert!(!c.passed);
    let h = c.hint.as_deref().unwrap();
    let bw = after(h, "observer.bandwidth = ");
    // Remark 4 itself needs bw > 3 e/((1+e) 5) = 0.4386.
    assert!(bw > 0.4386, "{h}");
    let t = after(h, "observer.T = ");
    let fresh = |text: String| {
        check(
            &design_str(&text, "f.toml").unwrap(),
            "Remark 4 certificate",
        )
        .passed
    };
    assert!(fresh(
        spec.replace("bandwidth = 0.4", &format!("bandwidth = {bw}"))
    ));
    assert!(fresh(
        spec.replace("T = 5.0\nbandwidth", &format!("T = {t}\nbandwidth"))
    ));
}

#[test]
fn theorem1_certificate_hint_values_verify() {
    let spec = include_str!("../../../specs/invalid/check-corollary1.toml");
    let r = design_str(spec, "c.toml").unwrap();
    let c = check(&r, "Theorem 1 certificate");
    assert!(!c.passed);
    let h = c.hint.as_deref().unwrap();
    let t = after(h, "controller.T = ");
    // Corollary 1 needs T_c > e/((1+e) 0.12) = 6.09.
    assert!(t > 6.09, "{h}");
    let text = spec.replace("T = 5.0\na = [0.12]", &format!("T = {t}\na = [0.12]"));
    let r = design_str(&text, "f.toml").unwrap();
    assert!(check(&r, "Theorem 1 certificate").passed, "{h}");
}

#[test]
fn non_hurwitz_l_hint_bandwidth_passes() {
    let spec = include_str!("../../../specs/invalid/check-unstable-L.toml");
    let r = design_str(spec, "u.toml").unwrap();
    let h = check(&r, "A_o Hurwitz").hint.clone().unwrap();
    let w = after(&h, "observer.bandwidth = ");
    // |L_3|^(1/3) = 2^(1/3) = 1.2599: 1.26 keeps L_3, and exceeds the Remark 4 bound 0.4386.
    assert_eq!(w, 1.26, "{h}");
    let text = spec.replace("L = [1.0, 1.0, 2.0]", &format!("bandwidth = {w}"));
    let r = design_str(&text, "f.toml").unwrap();
    assert!(check(&r, "A_o Hurwitz").passed && check(&r, "Remark 4").passed);
}
