//! End-to-end tests of the `ftofc-design` binary: exit codes, messages, JSON and atomic output.

mod common;
use common::{root, run, text};
use std::path::PathBuf;

#[test]
fn no_arguments_designs_the_embedded_example() {
    let o = run(&[]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(0), "{out}{err}");
    assert!(out.contains("verdict: VALID"), "{out}");
    assert!(out.contains("Remark 4 bound"));
    assert!(out.contains("eig(A_o)"));
}

#[test]
fn check_of_all_example_specs_passes() {
    let o = run(&["check", "specs"]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(0), "{out}{err}");
    assert!(out.contains("ok      specs/example1.toml"), "{out}");
}

#[test]
fn printed_paper_gains_fail_remark4() {
    let o = run(&["check", "specs/paper/example1-printed.toml"]);
    let (out, _) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(out.contains("INVALID") && out.contains("Remark 4"), "{out}");
    // The text report says plainly which checks fail.
    let o = run(&["design", "specs/paper/example1-printed.toml"]);
    let (out, _) = text(&o);
    assert_eq!(o.status.code(), Some(1));
    assert!(out.contains("[FAIL] Remark 4"), "{out}");
    // Both the exact bound check and its certificate fail; nothing else does.
    assert!(out.contains("verdict: INVALID - 2 of"), "{out}");
    assert!(out.contains("[FAIL] Remark 4 certificate"), "{out}");
    assert_eq!(out.matches("[FAIL]").count(), 2, "{out}");
}

/// Every file in specs/invalid/ starts with `# expect: exit N, "reason"`.
#[test]
fn every_invalid_spec_fails_with_its_stated_reason() {
    let dir = root().join("specs/invalid");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(
        files.len() >= 25,
        "expected the invalid-spec corpus, found {}",
        files.len()
    );
    for f in files {
        let src = std::fs::read_to_string(&f).unwrap();
        let first = src.lines().next().unwrap();
        let rest = first
            .strip_prefix("# expect: exit ")
            .unwrap_or_else(|| panic!("{}: no expect line", f.display()));
        let (code, reason) = rest.split_once(", ").unwrap();
        let reason = reason.trim().trim_matches('"');
        let code: i32 = code.parse().unwrap();
        let rel = f
            .strip_prefix(root())
            .unwrap()
            .to_str()
            .unwrap()
            .to_string();
        let o = run(&["design", &rel]);
        let (out, err) = text(&o);
        assert_eq!(o.status.code(), Some(code), "{rel}: {out}{err}");
        assert!(
            !err.contains("panicked") && !out.contains("panicked"),
            "{rel}: {err}"
        );
        let all = format!("{out}{err}");
        assert!(all.contains(reason), "{rel}: expected {reason:?} in\n{all}");
        if code == 2 {
            assert!(err.starts_with("error: "), "{rel}: {err}");
        }
        // `check` gives the same exit code.
        assert_eq!(
            run(&["check", &rel]).status.code(),
            Some(code),
            "{rel} via check"
        );
    }
}

#[test]
fn check_mixes_exit_codes_by_severity() {
    let o = run(&[
        "check",
        "specs/example1.toml",
        "specs/invalid/check-remark4.toml",
        "specs/invalid/p-zero.toml",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let (out, _) = text(&o);
    assert_eq!(
        out.lines().filter(|l| !l.starts_with("          ")).count(),
        3,
        "{out}"
    );
    assert_eq!(run(&["check", "no/such/file.toml"]).status.code(), Some(2));
}

#[test]
fn json_document_has_the_documented_fields() {
    let o = run(&["design", "specs/example1.toml", "--json"]);
    assert_eq!(o.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in [
        "name",
        "p",
        "m",
        "dt",
        "valid",
        "checks",
        "observer",
        "controller",
        "discretization",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let obs = &v["observer"];
    for key in [
        "T",
        "w",
        "L",
        "eigenvalues",
        "beta_printed",
        "beta_exact",
        "remark4_printed",
        "remark4_exact",
        "gain_polynomials",
    ] {
        assert!(obs.get(key).is_some(), "missing observer.{key}");
    }
    for key in [
        "T",
        "w",
        "a",
        "k2",
        "theta",
        "phi",
        "rho_max_printed",
        "rho_max_exact",
        "corollary1",
    ] {
        assert!(
            v["controller"].get(key).is_some(),
            "missing controller.{key}"
        );
    }
    for key in ["method", "dt", "max_spectral_radius", "stable"] {
        assert!(
            v["discretization"].get(key).is_some(),
            "missing discretization.{key}"
        );
    }
    // poles -2, -3, -4 -> s^3 + 9 s^2 + 26 s + 24.
    assert_eq!(obs["L"], serde_json::json!([9.0, 26.0, 24.0]));
    // Euler radius after saturation: 1 + dt * (-2) = 0.9998 (slowest pole).
    let r = v["discretization"]["max_spectral_radius"].as_f64().unwrap();
    assert!((r - 0.9998).abs() < 1e-12, "{r}");
    // A failing spec still prints JSON to stdout, with exit 1.
    let o = run(&["design", "specs/paper/example1-printed.toml", "--json"]);
    assert_eq!(o.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["valid"], serde_json::json!(false));
    assert_eq!(v["observer"]["remark4_exact"], serde_json::json!(false));
}

#[test]
fn out_is_atomic_and_refuses_invalid_gain_sets() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("gains.json");
    let o = run(&[
        "design",
        "specs/example1.toml",
        "--out",
        good.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{:?}", text(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&good).unwrap()).unwrap();
    assert_eq!(v["valid"], serde_json::json!(true));

    let bad = dir.path().join("bad.json");
    let o = run(&[
        "design",
        "specs/paper/example1-printed.toml",
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(!bad.exists(), "an invalid gain set must not be written");
    assert!(text(&o).1.contains("--allow-invalid"));

    let o = run(&[
        "design",
        "specs/paper/example1-printed.toml",
        "--out",
        bad.to_str().unwrap(),
        "--allow-invalid",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(bad.exists());

    // A spec that cannot be parsed leaves nothing behind either.
    let none = dir.path().join("none.json");
    let o = run(&[
        "design",
        "specs/invalid/p-zero.toml",
        "--out",
        none.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!none.exists());
    // No temporary files remain.
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(leftovers.len(), 2, "{leftovers:?}");
    // Unwritable destination: clear error, exit 2.
    let o = run(&[
        "design",
        "specs/example1.toml",
        "--out",
        "/nonexistent-dir/gains.json",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("cannot write"));
}

#[test]
fn help_shows_an_example_and_bad_arguments_exit_2() {
    let o = run(&["--help"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(text(&o)
        .0
        .contains("ftofc-design design specs/example1.toml"));
    let o = run(&["design", "--help"]);
    assert!(text(&o).0.contains("Exit codes"));
    assert_eq!(run(&["frobnicate"]).status.code(), Some(2));
    assert_eq!(run(&["design"]).status.code(), Some(2));
}

#[test]
fn search_flag_selects_the_certificate_search() {
    let method = |search: &str, cert: &str| -> String {
        let o = run(&[
            "design",
            "specs/example1.toml",
            "--json",
            "--search",
            search,
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let c = &v["certificates"][cert];
        assert_eq!(
            c["verified"],
            serde_json::json!(true),
            "{search} {cert}: {c}"
        );
        c["method"].as_str().unwrap().to_string()
    };
    assert!(method("lyapunov", "observer").starts_with("Lyapunov equation"));
    assert!(method("sdp", "observer").starts_with("Clarabel SDP"));
    // The controller's alpha is maximized by the SDP in both searches.
    for search in ["lyapunov", "sdp"] {
        assert!(method(search, "controller").starts_with("Clarabel SDP"));
    }
    let o = run(&["check", "specs/example1.toml", "--search", "simplex"]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--search") && err.contains("lyapunov"),
        "{err}"
    );
}
