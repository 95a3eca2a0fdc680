//! `check FILE.json`: a document written by `design --out` passes; the bad documents of
//! specs/invalid/documents/ fail with the field named and the exit code of the contract.

mod common;
use common::{root, run, text};
use serde_json::json;

/// Each bad document, its exit code and what its line must say.
const BAD: [(&str, i32, &str); 6] = [
    // L = (1, 1, 6) (unstable) with the digest recomputed: the spec designs L = (9, 26, 24).
    (
        "tampered-L",
        1,
        "disagrees with its re-derivation at observer.L[0]: the document has 1.0, re-derived 9.0",
    ),
    // g_2's constant 37.88 (docs/MATH.md section 4, Example 1) changed to 37.9.
    (
        "tampered-gain-polynomial",
        1,
        "at observer.gain_polynomials[1][0]: the document has 37.9, re-derived 37.88",
    ),
    // `name` edited, digest left as written.
    ("wrong-digest", 1, "at digest: the document has \"sha256:"),
    // Two entries of L for p = 2 (digest recomputed).
    (
        "wrong-L-length",
        1,
        "at observer.L: the document has [9.0,26.0], re-derived [9.0,26.0,24.0]",
    ),
    // The stored spec breaks a rule (digest recomputed): a bad input, exit 2.
    (
        "spec-rule-broken",
        2,
        "spec: observer.T: must be > 0, got -5",
    ),
    // `controller.k2` twice: refused before anything is read.
    ("duplicate-key", 2, "controller.k2: duplicate key"),
];

/// The bad document `name` built from the current design of specs/example1.toml: its edit,
/// then the digest recomputed (but for `wrong-digest`), pretty-printed as `design` writes.
fn bad_document(name: &str) -> String {
    let o = run(&["design", "specs/example1.toml", "--json"]);
    assert_eq!(o.status.code(), Some(0));
    let mut v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    match name {
        "tampered-L" => v["observer"]["L"] = json!([1.0, 1.0, 6.0]),
        "tampered-gain-polynomial" => v["observer"]["gain_polynomials"][1][0] = json!(37.9),
        "wrong-digest" => v["name"] = json!("example1-renamed"),
        "wrong-L-length" => v["observer"]["L"] = json!([9.0, 26.0]),
        "spec-rule-broken" => {
            let spec = v["spec"]
                .as_str()
                .unwrap()
                .replacen("T = 5.0", "T = -5.0", 1);
            v["spec"] = json!(spec);
        }
        "duplicate-key" => {}
        other => panic!("{other}: no edit for it"),
    }
    if name != "wrong-digest" {
        v["digest"] = json!(ftofc_document::digest(&v));
    }
    let text = serde_json::to_string_pretty(&v).unwrap() + "\n";
    if name == "duplicate-key" {
        return text.replacen("\"k2\": 2.0", "\"k2\": 2.0,\n    \"k2\": 3.0", 1);
    }
    text
}

/// The committed bad documents are the ones [`bad_document`] builds today (so they follow the
/// design); `FTOFC_REGENERATE=1` writes them.
#[test]
fn the_bad_documents_are_current() {
    let regenerate = std::env::var_os("FTOFC_REGENERATE").is_some();
    for (name, _, _) in BAD {
        let path = root().join(format!("specs/invalid/documents/{name}.json"));
        let want = bad_document(name);
        if regenerate {
            std::fs::write(&path, &want).unwrap();
        }
        let have = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            have == want,
            "{}: not the current bad document; run FTOFC_REGENERATE=1 cargo test -p ftofc-design --test documents",
            path.display()
        );
    }
}

/// Every valid spec under `specs/` (recursively, not `specs/invalid/`): `design --out` writes a
/// document that `check` accepts with the exit code of the design (the round trip of every
/// spec key: tests/tests/test_json.rs asserts that these specs set every key).
#[test]
fn every_example_spec_round_trips_through_design_and_check() {
    fn walk(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() && path.file_name().is_some_and(|n| n != "invalid") {
                walk(&path, out);
            } else if path.extension().is_some_and(|x| x == "toml") {
                out.push(path);
            }
        }
    }
    let mut specs = Vec::new();
    walk(&root().join("specs"), &mut specs);
    specs.sort();
    let dir = tempfile::tempdir().unwrap();
    let doc = dir.path().join("d.json");
    let doc = doc.to_str().unwrap();
    for spec in &specs {
        let spec = spec.to_str().unwrap();
        let d = run(&["design", spec, "--out", doc, "--allow-invalid"]);
        let c = run(&["check", doc]);
        let (out, err) = text(&c);
        assert_eq!(c.status.code(), d.status.code(), "{spec}: check {out}{err}");
        assert!(
            out.starts_with("ok      ") || d.status.code() == Some(1),
            "{spec}: {out}"
        );
    }
}

#[test]
fn a_written_document_passes_and_each_bad_one_fails_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let doc = dir.path().join("gains.json");
    let path = doc.to_str().unwrap();
    let o = run(&["design", "specs/example1.toml", "--out", path]);
    assert_eq!(o.status.code(), Some(0));
    let o = run(&["check", path]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(0), "{out}{err}");
    assert!(
        out.starts_with(&format!("ok      {path}: example1 (13 checks pass")),
        "{out}"
    );
    let mut listed = 0;
    for entry in std::fs::read_dir(root().join("specs/invalid/documents")).unwrap() {
        let name = entry.unwrap().path();
        let stem = name.file_stem().unwrap().to_str().unwrap().to_string();
        let (_, code, want) = BAD
            .iter()
            .find(|(n, _, _)| *n == stem)
            .unwrap_or_else(|| panic!("{stem}: add it to BAD"));
        let rel = format!("specs/invalid/documents/{stem}.json");
        let o = run(&["check", &rel]);
        let (out, err) = text(&o);
        assert_eq!(o.status.code(), Some(*code), "{rel}: {out}{err}");
        assert!(out.contains(want), "{rel}: expected {want:?} in\n{out}");
        listed += 1;
    }
    assert_eq!(listed, BAD.len());
}

#[test]
fn a_folder_contributes_its_documents_and_the_worst_code_wins() {
    let dir = tempfile::tempdir().unwrap();
    for (name, bad) in [("a.json", None), ("b.json", Some("wrong-digest"))] {
        let dest = dir.path().join(name);
        match bad {
            None => {
                let o = run(&[
                    "design",
                    "specs/example2.toml",
                    "--out",
                    dest.to_str().unwrap(),
                ]);
                assert_eq!(o.status.code(), Some(0));
            }
            Some(b) => {
                let src = root().join(format!("specs/invalid/documents/{b}.json"));
                std::fs::copy(src, &dest).unwrap();
            }
        }
    }
    std::fs::copy(
        root().join("specs/example3.toml"),
        dir.path().join("c.toml"),
    )
    .unwrap();
    let o = run(&["check", dir.path().to_str().unwrap()]);
    let (out, _) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    let lines: Vec<&str> = out.lines().collect();
    assert!(
        lines[0].starts_with("ok      ") && lines[0].contains("a.json"),
        "{out}"
    );
    assert!(
        lines[1].starts_with("INVALID ") && lines[1].contains("b.json"),
        "{out}"
    );
    assert!(
        lines[2].starts_with("ok      ") && lines[2].contains("c.toml"),
        "{out}"
    );
}

#[test]
fn an_edited_certificate_p_fails_its_exact_re_verification() {
    let o = run(&["design", "specs/example1.toml", "--json"]);
    let mut v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // P = 0.5 I is below I: not a certificate (the exact check refuses P - I).
    let n = v["certificates"]["observer"]["P"].as_array().unwrap().len();
    let half: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| if i == j { 0.5 } else { 0.0 }).collect())
        .collect();
    v["certificates"]["observer"]["P"] = serde_json::json!(half);
    v["digest"] = serde_json::json!(ftofc_document::digest(&v));
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("p.json");
    std::fs::write(&f, v.to_string()).unwrap();
    let o = run(&["check", f.to_str().unwrap()]);
    let (out, _) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    // The re-derivation finds (and exactly verifies) its own P: the document's is named.
    assert!(out.contains("at certificates.observer.P[0][0]"), "{out}");
}
