//! Spec rules: each bad value is refused with a message naming the dotted field and the rule.

use ftofc_design_core::{parse_spec, Error};

const BASE: &str = "name = \"t\"\np = 2\ndt = 1e-4\n[observer]\nT = 5.0\nL = [9.0, 26.0, 24.0]\n[controller]\nT = 5.0\na = [1.0]\nk2 = 2.0\ntheta = 25.0\n";

/// `BASE` with extra `[controller]` lines and an optional `[plant]` body.
fn spec(controller: &str, plant: Option<&str>) -> String {
    let mut s = format!("{BASE}{controller}\n");
    if let Some(pl) = plant {
        s.push_str("[plant]\nmodel = \"chain\"\nx0 = [1.0, -1.0]\n");
        s.push_str(pl);
        s.push('\n');
    }
    s
}

fn plant(body: &str) -> String {
    spec("", Some(body))
}

/// The (field, rule) of an `Error::Invalid`, panicking on anything else.
fn invalid(text: &str) -> (String, String) {
    match parse_spec(text, "t.toml") {
        Err(Error::Invalid { field, rule, .. }) => (field, rule),
        Err(other) => panic!("expected Error::Invalid, got {other}"),
        Ok(_) => panic!("accepted:\n{text}"),
    }
}

fn assert_invalid(text: &str, field: &str, rule: &str) {
    let (f, r) = invalid(text);
    assert_eq!(f, field, "rule: {r}");
    assert!(r.contains(rule), "{field}: expected {rule:?} in {r:?}");
}

#[test]
fn the_base_specs_are_accepted() {
    parse_spec(&spec("", None), "t").unwrap();
    parse_spec(&plant("t_final = 10.0"), "t").unwrap();
}

#[test]
fn phi_is_zero_or_at_least_1e_minus_12() {
    for ok in ["0.0", "1e-12", "0.05", "1e12"] {
        parse_spec(&spec(&format!("phi = {ok}"), None), "t")
            .unwrap_or_else(|e| panic!("phi = {ok}: {e}"));
    }
    for bad in ["1e-40", "1e-39", "1e-320", "9.99e-13"] {
        assert_invalid(
            &spec(&format!("phi = {bad}"), None),
            "controller.phi",
            "must be 0 (sgn) or >= 1e-12 (the controller computes 1/phi",
        );
    }
    assert_invalid(&spec("phi = -0.1", None), "controller.phi", "must be >= 0");
}

#[test]
fn plant_b0_must_be_non_zero() {
    for bad in ["0.0", "-0.0"] {
        assert_invalid(
            &plant(&format!("t_final = 10.0\nb0 = {bad}")),
            "plant.b0",
            "the true input gain must be non-zero",
        );
    }
    assert_invalid(
        &plant("t_final = 10.0\nb0 = nan"),
        "plant.b0",
        "must be a finite number",
    );
    parse_spec(&plant("t_final = 10.0\nb0 = -2.0"), "t").unwrap();
}

#[test]
fn noise_and_disturbance_tables_need_a_kind() {
    assert_invalid(
        &plant("t_final = 10.0\nnoise = { power = 1e-6, sample_time = 1e-3 }"),
        "plant.noise.kind",
        "is required in a noise table; known kinds: band_limited_white",
    );
    assert_invalid(
        &plant("t_final = 10.0\nnoise = { kind = 3, power = 1e-6, sample_time = 1e-3 }"),
        "plant.noise.kind",
        "must be a string, got integer; known kinds: band_limited_white",
    );
    assert_invalid(
        &plant("t_final = 10.0\nnoise = { kind = \"pink\", power = 1e-6, sample_time = 1e-3 }"),
        "plant.noise.kind",
        "unknown kind `pink`; known: band_limited_white",
    );
    assert_invalid(
        &plant("t_final = 10.0\ndisturbance = { amplitude = 1.0, frequency = 2.0 }"),
        "plant.disturbance.kind",
        "is required in a table disturbance; known kinds: sine",
    );
    assert_invalid(
        &plant("t_final = 10.0\ndisturbance = { kind = true, amplitude = 1.0, frequency = 2.0 }"),
        "plant.disturbance.kind",
        "must be a string, got boolean; known kinds: sine",
    );
}

#[test]
fn t_final_gives_at_least_one_and_at_most_2_pow_32_steps() {
    // dt = 1e-4: 0.4 steps rounds to 0, 0.5 to 1 (round half away from zero).
    for bad in ["1e-5", "4e-5"] {
        assert_invalid(
            &plant(&format!("t_final = {bad}")),
            "plant.t_final",
            "t_final / dt must round to a step count in 1..=2^32",
        );
    }
    parse_spec(&plant("t_final = 5e-5"), "t").unwrap();
    parse_spec(&plant("t_final = 1e-4"), "t").unwrap();
    // 1e6 s / 1e-4 s = 1e10 steps > 2^32.
    assert_invalid(
        &plant("t_final = 1e6"),
        "plant.t_final",
        "t_final / dt must round to a step count in 1..=2^32",
    );
    parse_spec(&plant("t_final = 4e5"), "t").unwrap();
}

#[test]
fn noise_sample_time_is_at_least_dt() {
    for bad in ["1e-300", "5e-5", "9.9e-5"] {
        assert_invalid(
            &plant(&format!(
                "t_final = 10.0\nnoise = {{ kind = \"band_limited_white\", power = 1e-6, sample_time = {bad} }}"
            )),
            "plant.noise.sample_time",
            "must be >= dt = 0.0001 (each noise sample is held for at least one simulation step)",
        );
    }
    for ok in ["1e-4", "1e-3"] {
        parse_spec(
            &plant(&format!(
                "t_final = 10.0\nnoise = {{ kind = \"band_limited_white\", power = 1e-6, sample_time = {ok} }}"
            )),
            "t",
        )
        .unwrap();
    }
}

fn parse_error(text: &str) -> String {
    match parse_spec(text, "t.toml") {
        Err(e @ Error::Parse { .. }) => e.to_string(),
        Err(other) => panic!("expected Error::Parse, got {other}"),
        Ok(_) => panic!("accepted:\n{text}"),
    }
}

#[test]
fn type_errors_name_the_dotted_field_and_keep_the_excerpt() {
    let text = BASE.replace("[observer]\nT = 5.0", "[observer]\nT = \"five\"");
    let msg = parse_error(&text);
    assert!(
        msg.starts_with("t.toml: observer.T: invalid type: string \"five\", expected f64\n"),
        "{msg}"
    );
    assert!(
        msg.contains("line 5, column 5") && msg.contains("T = \"five\""),
        "{msg}"
    );
    let msg = parse_error(&BASE.replace("a = [1.0]", "a = [\"x\"]"));
    assert!(
        msg.contains("controller.a[0]: invalid type: string \"x\""),
        "{msg}"
    );
    let msg = parse_error(&plant("t_final = \"long\""));
    assert!(msg.contains("plant.t_final: invalid type: string"), "{msg}");
    let msg = parse_error(&BASE.replace("k2 = 2.0", "k2 = 2.0\nkk = 1"));
    assert!(msg.contains("controller.kk: unknown field `kk`"), "{msg}");
    let msg = parse_error(&BASE.replace("T = 5.0\nL", "L"));
    assert!(msg.contains("observer: missing field `T`"), "{msg}");
    // Top level: no field to name, the parser's message as before.
    let msg = parse_error(&BASE.replace("dt = 1e-4\n", ""));
    assert!(msg.contains("missing field `dt`"), "{msg}");
}
