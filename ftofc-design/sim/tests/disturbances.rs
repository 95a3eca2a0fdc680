//! Disturbance kinds `constant`, `step`, `ramp` and lists (their sum) in the closed loop: the
//! ESO's last estimate `xih_{p+1}` converges to the disturbance (on the chain with `b = b0`,
//! `Delta = d`), and the spec's errors name the field.

use ftofc_design_core::parse_spec;
use ftofc_sim::scenario::{Overrides, Scenario};
use ftofc_sim::DisturbanceSpec;

fn spec(disturbance: &str) -> String {
    format!(
        "name = \"d\"\np = 2\ndt = 1e-3\n[observer]\nT = 0.5\nbandwidth = 20.0\n\
         [controller]\nT = 0.5\nbandwidth = 4.0\nk2 = 2.0\ntheta = 0.5\nphi = 0.05\n\
         [plant]\nmodel = \"chain\"\nx0 = [0.5, 0.0]\nt_final = 4.0\ndisturbance = {disturbance}\n"
    )
}

/// `(t, xih_3)` of every sample.
fn estimate(disturbance: &str) -> Vec<(f64, f64)> {
    let s = parse_spec(&spec(disturbance), "d.toml").unwrap();
    let sc = Scenario::new(&s, &Overrides::default()).unwrap();
    assert!(sc.report.valid, "{:?}", sc.report.failed());
    let r = sc.run("d.toml").unwrap();
    let (t, xh3) = (
        r.trajectory.column_index("t").unwrap(),
        r.trajectory.column_index("xh3").unwrap(),
    );
    r.trajectory.rows().map(|row| (row[t], row[xh3])).collect()
}

#[test]
fn the_eso_estimate_converges_to_a_constant_disturbance() {
    let est = estimate("{ kind = \"constant\", value = 0.7 }");
    for &(t, v) in est.iter().filter(|(t, _)| *t >= 2.0) {
        assert!((v - 0.7).abs() < 1e-3, "t = {t}: {v}");
    }
}

#[test]
fn a_step_is_zero_before_and_its_value_after() {
    let est = estimate("{ kind = \"step\", value = -1.5, at = 2.0 }");
    for &(t, v) in &est {
        if (1.0..2.0).contains(&t) {
            assert!(v.abs() < 1e-3, "t = {t}: {v}");
        }
        if t >= 3.5 {
            assert!((v + 1.5).abs() < 1e-3, "t = {t}: {v}");
        }
    }
}

#[test]
fn a_list_is_the_sum_and_a_ramp_is_tracked() {
    // 0.3 + 0.2 (t - 1) from t = 1 on. For t >= T_o the observer error obeys
    // e' = A_o e + b S with S = d' = 0.2, so it settles at e = -A_o^{-1} b S, whose last entry
    // is S L_2 / L_3: with all poles at -20, L = (60, 1200, 8000), a lag of 0.03.
    let est = estimate(
        "[{ kind = \"constant\", value = 0.3 }, { kind = \"ramp\", slope = 0.2, at = 1.0 }]",
    );
    let lag = 0.2 * 1200.0 / 8000.0;
    for &(t, v) in est.iter().filter(|(t, _)| *t >= 2.5) {
        let d = 0.3 + 0.2 * (t - 1.0);
        assert!((v - (d - lag)).abs() < 1e-3, "t = {t}: {v} vs {d} - {lag}");
    }
}

#[test]
fn parsing_builds_the_sum_and_errors_name_the_field() {
    let s = parse_spec(
        &spec("[\"example1\", { kind = \"step\", value = 2.0, at = 0.5 }]"),
        "d.toml",
    )
    .unwrap();
    assert_eq!(
        s.plant.unwrap().disturbance,
        DisturbanceSpec::Sum(vec![
            DisturbanceSpec::Example1,
            DisturbanceSpec::Step {
                value: 2.0,
                at: 0.5
            }
        ])
    );
    for (d, field) in [
        (
            "{ kind = \"step\", value = 1.0 }",
            "plant.disturbance.at: is required",
        ),
        (
            "{ kind = \"ramp\", slope = 1.0, at = -1.0 }",
            "plant.disturbance.at: must be >= 0",
        ),
        ("[1.0]", "plant.disturbance[0]: must be a name or a table"),
        (
            "[[\"none\"]]",
            "plant.disturbance[0]: must be a name or a table, not a nested array",
        ),
        (
            "[{ kind = \"constant\" }]",
            "plant.disturbance[0].value: is required",
        ),
        (
            "{ kind = \"constant\", value = 1.0, at = 2.0 }",
            "plant.disturbance: unknown key `at`",
        ),
        (
            "{ kind = \"square\" }",
            "plant.disturbance.kind: unknown kind `square`",
        ),
    ] {
        let err = parse_spec(&spec(d), "d.toml").unwrap_err().to_string();
        assert!(err.contains(field), "{d}: {err}");
    }
}
