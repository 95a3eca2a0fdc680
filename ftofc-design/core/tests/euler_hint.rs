//! The hint of a failing frozen-time Euler check names the largest 3-digit observer bandwidth at
//! this `dt` and the largest 3-digit `dt` for these gains at which every frozen matrix
//! contracts: fresh designs from the modified spec pass the check there and fail one unit in the
//! last digit above (independent of the hint's own bisection).

use ftofc_design_core::{design_str_with, Check, DesignOptions, DesignReport};

const SPEC: &str = include_str!("../../../specs/invalid/check-euler.toml");

fn euler(report: &DesignReport) -> &Check {
    report
        .checks
        .iter()
        .find(|c| c.name == "Euler discretization")
        .unwrap()
}

fn passes(text: &str) -> bool {
    euler(&design_str_with(text, "e.toml", &DesignOptions::checks_only()).unwrap()).passed
}

#[path = "support/text.rs"]
mod text;
use text::after;

#[test]
fn the_hinted_bandwidth_and_dt_pass_and_one_digit_more_fails() {
    let report = design_str_with(SPEC, "check-euler.toml", &DesignOptions::checks_only()).unwrap();
    let check = euler(&report);
    assert!(!check.passed);
    let hint = check.hint.as_deref().unwrap();
    assert!(hint.starts_with("frozen-time, information"), "{hint}");
    let bw = after(hint, "observer.bandwidth = ");
    // All poles at -bw: the saturated frozen matrix has the eigenvalue 1 - dt bw (4-fold), so
    // at dt = 1e-3 every bw < 2000 is needed; 1990 is the largest 3-digit value below it.
    assert_eq!(bw, 1990.0, "{hint}");
    let with_bw = |b: &str| SPEC.replace("bandwidth = 2500.0", &format!("bandwidth = {b}"));
    assert!(passes(&with_bw("1990.0")));
    assert!(!passes(&with_bw("2000.0")));
    let dt = after(hint, "dt <= ");
    // At most 2/2500 = 8e-4 (the saturated matrix), and within 1 % of it.
    assert!(dt < 8e-4 && dt > 7.9e-4, "{hint}");
    let with_dt = |h: f64| SPEC.replace("dt = 1e-3", &format!("dt = {h:e}"));
    assert!(passes(&with_dt(dt)));
    assert!(!passes(&with_dt(dt + 1e-6)), "{hint}");
}

#[test]
fn a_passing_euler_check_has_no_hint() {
    let text = SPEC.replace("bandwidth = 2500.0", "bandwidth = 100.0");
    let report = design_str_with(&text, "ok.toml", &DesignOptions::checks_only()).unwrap();
    assert!(euler(&report).passed && euler(&report).hint.is_none());
}
