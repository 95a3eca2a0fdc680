//! The hint of a failing sampled observer certificate names a pole scale (`s = j/64` for
//! `k <= 5`, bracketed by the frozen radius above) whose
//! design passes the certificate while `(j + 1)/64` does not (each decided by a fresh design,
//! independent of the hint's own search).

use ftofc_design_core::{design_str, DesignReport};

const SPEC: &str = include_str!("../../../specs/invalid/check-euler.toml");

fn sampled(report: &DesignReport) -> &ftofc_design_core::Check {
    report
        .checks
        .iter()
        .find(|c| c.name == "sampled observer certificate")
        .unwrap()
}

fn with_bandwidth(bw: f64) -> DesignReport {
    let text = SPEC.replace("bandwidth = 2500.0", &format!("bandwidth = {bw:?}"));
    design_str(&text, "s.toml").unwrap()
}

#[test]
fn the_hinted_pole_scale_is_the_largest_on_the_grid_that_passes() {
    let report = design_str(SPEC, "check-euler.toml").unwrap();
    let check = sampled(&report);
    assert!(!check.passed);
    let hint = check.hint.as_deref().unwrap();
    let j: i64 = hint
        .split("s = ")
        .nth(1)
        .and_then(|t| t.split('/').next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("no scale in {hint}"));
    assert!((1..64).contains(&j), "{hint}");
    // Bandwidth 2500 at dt = 1e-3: the frozen Euler matrix needs 2500 s dt < 2, so s < 0.8.
    assert!((j as f64) / 64.0 < 0.8, "{hint}");
    assert!(sampled(&with_bandwidth(2500.0 * j as f64 / 64.0)).passed);
    assert!(!sampled(&with_bandwidth(2500.0 * (j + 1) as f64 / 64.0)).passed);
}

/// `k = p + m + 1 = 7`: bandwidth 250 at dt = 8e-3 (frozen radius 1.73).
const SPEC_K7: &str = "name = \"k7\"\np = 4\nm = 2\ndt = 8e-3\n[observer]\nT = 1.0\nbandwidth = 250.0\n[controller]\nT = 2.0\nbandwidth = 2.0\nk2 = 1.5\ntheta = 1.0\nphi = 1.0\n";

/// Above `k = 5` the scale is bracketed by the frozen radius and at most 3 certificate searches:
/// the hinted scale passes by a fresh design, one clearly above it (the frozen-time bound) fails.
#[test]
fn above_order_5_the_hinted_pole_scale_passes() {
    let report = design_str(SPEC_K7, "k7.toml").unwrap();
    let check = sampled(&report);
    assert!(!check.passed);
    let hint = check.hint.as_deref().unwrap();
    let number = |key: &str| -> f64 {
        let rest = hint
            .split(key)
            .nth(1)
            .unwrap_or_else(|| panic!("{key} in {hint}"));
        let end = rest
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap();
        rest[..end].parse().unwrap()
    };
    let s = number("scaled by s = ");
    let bound = number("bound s < ");
    assert!(s < bound && bound < 1.0, "{hint}");
    let at = |s: f64| {
        let text = SPEC_K7.replace("bandwidth = 250.0", &format!("bandwidth = {:?}", 250.0 * s));
        sampled(&design_str(&text, "k7s.toml").unwrap()).passed
    };
    assert!(at(s), "{hint}");
    assert!(!at(bound + 0.01), "{hint}");
}
