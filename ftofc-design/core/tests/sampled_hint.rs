//! The hint of a failing sampled observer certificate names a pole scale `s = j/64` whose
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
