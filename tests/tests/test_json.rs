//! `Design::from_json`: the document of docs/DESIGN-JSON.md, and errors naming the field.

use ftofc_document::digest;
use ftofc_runtime::{ftofc, Design, DesignError};
use serde_json::{json, Value};

#[ftofc(p = 2)]
struct Loop;

/// `v` with its `digest` recomputed (what the design tool writes).
fn sealed(mut v: Value) -> Value {
    v["digest"] = digest(&v).into();
    v
}

/// The document of docs/DESIGN-JSON.md with `L = (6, 11, 6)`, `T_o = 5`, `k = 3`; its gain
/// polynomials from docs/MATH.md section 4's recursion, by hand in exact fractions:
/// `g_1 = 7.8 - 0.9 x`, `g_2 = 19.28 - 4.86 x + 0.36 x^2`,
/// `g_3 = 14.976 - 6.264 x + 1.008 x^2 - 0.06 x^3`.
fn doc() -> Value {
    sealed(raw_doc())
}

fn raw_doc() -> Value {
    json!({
        "name": "example1", "p": 2, "m": 0, "dt": 1e-4, "valid": true,
        "checks": [ { "name": "A_o Hurwitz", "passed": true, "detail": "..." } ],
        "observer": {
            "T": 5.0, "w": 1.0, "L": [6.0, 11.0, 6.0],
            "eigenvalues": [[-1.0, 0.0], [-2.0, 0.0], [-3.0, 0.0]],
            "beta_printed": 0.3, "beta_exact": 0.43864,
            "gain_polynomials": [[7.8, -0.9], [19.28, -4.86, 0.36], [14.976, -6.264, 1.008, -0.06]],
            "future_field": {"ignored": true}
        },
        "controller": {
            "T": 5.0, "w": 1.0, "a": [1.0], "k2": 2.0, "theta": 25.0, "phi": 0.0,
            "b0": 1.0, "u_min": null, "u_max": null
        },
        "discretization": { "method": "euler", "dt": 1e-4, "max_spectral_radius": 0.9999, "stable": true }
    })
}

/// The error of the document `v` with its digest recomputed.
fn err(v: &Value) -> String {
    Design::from_json(&sealed(v.clone()).to_string())
        .unwrap_err()
        .to_string()
}

#[test]
fn reads_the_contract_document() {
    let d = Design::from_json(&doc().to_string()).unwrap();
    assert_eq!(
        (d.p(), d.m(), d.dt(), d.t_o(), d.t_c()),
        (2, 0, 1e-4, 5.0, 5.0)
    );
    assert_eq!(d.l(), &[6.0, 11.0, 6.0]);
    assert_eq!(d.gain_polynomial(2), &[14.976, -6.264, 1.008, -0.06]);
    assert_eq!(
        (d.a(), d.k2(), d.theta(), d.b0(), d.u_min()),
        (&[1.0][..], 2.0, 25.0, 1.0, None)
    );
    // e^{dt/T} - 1 and the saturation sample, computed independently.
    assert!((d.growth_o() - (1e-4f64 / 5.0).exp_m1()).abs() < 1e-20);
    let k = d.observer_steps();
    assert!(k as f64 * 1e-4 >= 5.0 && (k - 1) as f64 * 1e-4 < 5.0);
    let mut c = Loop::new(&d).unwrap();
    // First sample by hand: x = 1: g = (6.9, 14.78, 9.66); rho_c = 1/(2 T_c) = 0.1;
    // u = -(0.1 + 2)(0 + 1 * 0.5) - 0 - 0 - 25 = -26.05.
    assert!((c.step(0.5) + 26.05).abs() < 1e-12);
    let xh = c.estimates();
    let want = [
        1e-4 * 6.9 * 0.5,
        1e-4 * (-26.05 + 14.78 * 0.5),
        1e-4 * 9.66 * 0.5,
    ];
    for (g, w) in xh.iter().zip(want) {
        assert!((g - w).abs() < 1e-15, "{xh:?} vs {want:?}");
    }
}

#[test]
fn limits_and_b0_are_read() {
    let mut v = doc();
    v["controller"]["b0"] = json!(2.0);
    v["controller"]["u_min"] = json!(-1.0);
    v["controller"]["u_max"] = json!(3.0);
    let d = Design::from_json(&sealed(v).to_string()).unwrap();
    assert_eq!((d.b0(), d.u_min(), d.u_max()), (2.0, Some(-1.0), Some(3.0)));
    let mut c = Loop::new(&d).unwrap();
    // v = -26.05 as above; u = v / b0 = -13.025 clamped to -1; observer sees b0 u = -2.
    assert_eq!(c.step(0.5), -1.0);
    assert!((c.estimates()[1] - 1e-4 * (-2.0 + 14.78 * 0.5)).abs() < 1e-15);
}

#[test]
fn errors_name_the_field() {
    let mut v = doc();
    v["valid"] = json!(false);
    assert!(err(&v).starts_with("valid:"));
    assert!(Design::from_json_allow_invalid(&sealed(v).to_string()).is_ok());

    let cases: Vec<(&str, Value, &str)> = vec![
        ("/p", json!(3), "observer.L: expected 4 entries, found 3"),
        ("/p", json!(-1), "p: expected a non-negative integer"),
        ("/dt", json!(0.0), "dt: must be > 0 (got 0)"),
        ("/dt", json!("fast"), "dt: expected a number"),
        (
            "/observer/L",
            json!([1.0, 2.0]),
            "observer.L: expected 3 entries, found 2",
        ),
        (
            "/observer/gain_polynomials/1",
            json!([1.0, 2.0]),
            "observer.gain_polynomials[1]: expected 3 entries, found 2",
        ),
        (
            "/controller/theta",
            json!(-1.0),
            "controller.theta: must be >= 0 (got -1)",
        ),
        (
            "/controller/a",
            json!([1.0, 2.0]),
            "controller.a: expected 1 entries, found 2",
        ),
        (
            "/controller/T",
            json!(null),
            "controller.T: expected a number",
        ),
    ];
    for (ptr, val, want) in cases {
        let mut v = doc();
        *v.pointer_mut(ptr).unwrap() = val;
        assert_eq!(err(&v), want, "{ptr}");
    }
    let mut v = doc();
    v["observer"].as_object_mut().unwrap().remove("L");
    assert_eq!(err(&v), "observer.L: required field is missing");
    assert_eq!(
        Design::from_json("{\"p\": 2,").unwrap_err(),
        DesignError::Syntax { line: 1, column: 8 }
    );
}

#[test]
fn the_digest_is_required_and_must_match() {
    let mut v = doc();
    v.as_object_mut().unwrap().remove("digest");
    assert_eq!(
        Design::from_json(&v.to_string()).unwrap_err().to_string(),
        "digest: required field is missing"
    );
    // Any edit of the content, also of a key the reader does not know, breaks it.
    for (ptr, val) in [
        ("/dt", json!(2e-4)),
        ("/observer/future_field/ignored", json!(false)),
        ("/checks/0/detail", json!("edited")),
    ] {
        let mut v = doc();
        *v.pointer_mut(ptr).unwrap() = val;
        assert_eq!(
            Design::from_json(&v.to_string()),
            Err(DesignError::Digest),
            "{ptr}"
        );
        assert!(Design::from_json_allow_invalid(&v.to_string()).is_err());
    }
    // Re-spelling a number (6.0 as 6) and reformatting keep the content.
    let mut v = doc();
    v["observer"]["L"][0] = json!(6);
    assert!(Design::from_json(&serde_json::to_string_pretty(&v).unwrap()).is_ok());
    assert!(DesignError::Digest
        .to_string()
        .starts_with("digest: does not match"));
}

#[test]
fn an_unstable_l_is_refused_with_or_without_a_recomputed_digest() {
    // L = (1, 1, 6): s^3 + s^2 + s + 6 has roots 1 +- 1.73i (right half-plane); Routh row 2
    // is 1 - 6/1 = -5.
    let mut v = doc();
    v["observer"]["L"] = json!([1.0, 1.0, 6.0]);
    assert_eq!(Design::from_json(&v.to_string()), Err(DesignError::Digest));
    assert_eq!(
        Design::from_json(&sealed(v.clone()).to_string()),
        Err(DesignError::NotHurwitz {
            field: "observer.L",
            matrix: "A_o",
            row: 2
        })
    );
    assert_eq!(
        err(&v),
        "observer.L: A_o is not Hurwitz (f64 Routh test: row 2 of the Routh array has a first entry <= 0)"
    );
    // The explicit opt-in for gains that fail the checks still loads it.
    assert!(Design::from_json_allow_invalid(&sealed(v).to_string()).is_ok());
    // C_a = [-a_1] for p = 2: a_1 = -1 is unstable.
    let mut v = doc();
    v["controller"]["a"] = json!([-1.0]);
    assert_eq!(
        err(&v),
        "controller.a: C_a is not Hurwitz (f64 Routh test: row 1 of the Routh array has a first entry <= 0)"
    );
}

#[test]
fn gain_polynomials_must_match_l() {
    // A stable L that the polynomials were not derived from: g_1 = L_1 + (k/T_o)(2 - x) fails
    // first.
    let mut v = doc();
    v["observer"]["L"] = json!([6.5, 11.0, 6.0]);
    assert!(err(&v).starts_with("observer.gain_polynomials[0]: does not match observer.L"));
    // One coefficient changed in its 7th significant digit.
    let mut v = doc();
    v["observer"]["gain_polynomials"][2][3] = json!(-0.0600001);
    let e = Design::from_json(&sealed(v).to_string()).unwrap_err();
    assert!(
        matches!(
            e,
            DesignError::Inconsistent {
                field: "observer.gain_polynomials",
                index: 2,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn the_bad_documents_of_specs_invalid_documents_are_refused() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../specs/invalid/documents");
    let read = |name: &str| std::fs::read_to_string(dir.join(name)).unwrap();
    let cases = [
        (
            "tampered-L.json",
            DesignError::NotHurwitz {
                field: "observer.L",
                matrix: "A_o",
                row: 2,
            },
        ),
        ("wrong-digest.json", DesignError::Digest),
        (
            "wrong-L-length.json",
            DesignError::Length {
                field: "observer.L",
                index: None,
                expected: 3,
                found: 2,
            },
        ),
    ];
    for (name, want) in cases {
        assert_eq!(Design::from_json(&read(name)), Err(want), "{name}");
    }
    let e = Design::from_json(&read("tampered-gain-polynomial.json")).unwrap_err();
    assert!(
        matches!(e, DesignError::Inconsistent { index: 1, .. }),
        "{e}"
    );
}

/// Every valid spec under `specs/` (not `specs/invalid/`), recursively, sorted.
fn example_specs() -> Vec<std::path::PathBuf> {
    fn walk(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                if path.file_name().is_some_and(|n| n != "invalid") {
                    walk(&path, out);
                }
            } else if path.extension().is_some_and(|x| x == "toml") {
                out.push(path);
            }
        }
    }
    let mut out = Vec::new();
    walk(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../specs"),
        &mut out,
    );
    out.sort();
    out
}

/// The dotted keys a spec's TOML text sets (tables left out).
fn keys_set(text: &str) -> Vec<String> {
    let table: toml::Table = text.parse().unwrap();
    let mut out = Vec::new();
    for (k, v) in &table {
        match v.as_table() {
            Some(t) => out.extend(t.keys().map(|k2| format!("{k}.{k2}"))),
            None => out.push(k.clone()),
        }
    }
    out
}

/// The round trip over every key of the spec format, by construction: the key list is the
/// spec definition's own (`spec::keys`), so a key added to the format fails this test until an
/// example spec under `specs/` sets it. Each example spec goes spec -> design -> document ->
/// `recheck_document` (no disagreement) and `Design::from_json`, and its canonical text parses
/// back to the same spec.
#[test]
fn every_spec_key_round_trips_through_the_document() {
    use ftofc_design_core::{design_file, parse_spec, recheck::recheck_document};
    let specs = example_specs();
    let texts: Vec<String> = specs
        .iter()
        .map(|p| std::fs::read_to_string(p).unwrap())
        .collect();
    let set: Vec<Vec<String>> = texts.iter().map(|t| keys_set(t)).collect();
    for key in ftofc_design_core::spec::keys() {
        assert!(
            set.iter().any(|s| s.contains(&key)),
            "no example spec under specs/ sets `{key}`: add one that does"
        );
    }
    for (path, text) in specs.iter().zip(&texts) {
        let shown = path.display().to_string();
        let report = design_file(path).unwrap();
        let spec = parse_spec(text, &shown).unwrap();
        let again = parse_spec(&spec.canonical, &shown).unwrap();
        assert_eq!(again, spec, "{shown}: the canonical text is another spec");
        let json = report.to_json();
        let r = recheck_document(&json, &shown).unwrap();
        assert_eq!(r.disagreement, None, "{shown}");
        assert_eq!(r.passed(), report.valid, "{shown}");
        let loaded = if report.valid {
            Design::from_json(&json)
        } else {
            Design::from_json_allow_invalid(&json)
        };
        let design = loaded.unwrap_or_else(|e| panic!("{shown}: {e}"));
        assert_eq!((design.p(), design.dt()), (report.p, report.dt), "{shown}");
        let range = report.dt_range.unwrap_or([report.dt, report.dt]);
        assert_eq!(design.dt_range(), range, "{shown}");
        assert_eq!(design.du_max(), report.controller.du_max, "{shown}");
    }
}

#[test]
fn duplicate_keys_are_refused_naming_the_field() {
    let text = doc()
        .to_string()
        .replacen("\"valid\":true", "\"valid\":false,\"valid\":true", 1);
    match Design::from_json(&text) {
        Err(DesignError::Duplicate { field, .. }) => assert_eq!(field, "valid"),
        other => panic!("{other:?}"),
    }
    let text = doc()
        .to_string()
        .replacen("\"k2\":2.0", "\"k2\":2.0,\"k2\":3.0", 1);
    match Design::from_json(&text) {
        Err(DesignError::Duplicate { field, .. }) => assert_eq!(field, "controller.k2"),
        other => panic!("{other:?}"),
    }
}
