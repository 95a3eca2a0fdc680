//! `check FILE.json`: a document written by `design --out` passes; the bad documents of
//! specs/invalid/documents/ fail with the field named and the exit code of the contract.

mod common;
use common::{root, run, text};

/// Each bad document, its exit code and what its line must say.
const BAD: [(&str, i32, &str); 4] = [
    // L = (1, 1, 6) (unstable) with the digest recomputed: the re-derived design fails.
    (
        "tampered-L",
        1,
        "disagrees with its re-derivation at valid: the document has true, re-derived false",
    ),
    // g_2's constant 37.88 (docs/MATH.md section 4, Example 1) changed to 37.9.
    (
        "tampered-gain-polynomial",
        1,
        "at observer.gain_polynomials[1][0]: the document has 37.9, re-derived 37.88",
    ),
    // `name` edited, digest left as written.
    ("wrong-digest", 1, "at digest: the document has \"sha256:"),
    // Two entries of L for p = 2: a bad input.
    (
        "wrong-L-length",
        2,
        "observer.L: needs 3 values for p = 2, got 2",
    ),
];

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
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("p.json");
    std::fs::write(&f, v.to_string()).unwrap();
    let o = run(&["check", f.to_str().unwrap()]);
    let (out, _) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    // The first field in schema order that the failed re-check changes.
    assert!(
        out.contains("at valid: the document has true, re-derived false"),
        "{out}"
    );
    assert!(out.contains("Remark 4 certificate"), "{out}");
}
