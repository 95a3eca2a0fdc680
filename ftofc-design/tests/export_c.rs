//! `export-c`: what it writes for a passing spec and for its design document, and that a
//! failing design, a document edited after the fact or a bad prefix writes nothing.
//! (The C's bit-identity with the generated Rust: `ftofc-design/cgen/tests/c_matches_rust.rs`.)

mod common;

use common::{root, run, text};

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("ftofc-export-c-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn a_spec_and_its_document_export_the_same_files() {
    let dir = tmp("spec");
    let out = dir.to_str().unwrap();
    let o = run(&[
        "export-c",
        "specs/example1.toml",
        "--prefix",
        "ctl",
        "--float",
        "f32",
        "--out",
        out,
    ]);
    assert_eq!(o.status.code(), Some(0), "{:?}", text(&o));
    let header = std::fs::read_to_string(dir.join("ctl.h")).unwrap();
    let source = std::fs::read_to_string(dir.join("ctl.c")).unwrap();
    // The document's digest, as `design --json` writes it.
    let json = run(&["design", "specs/example1.toml", "--json"]);
    let (doc, _) = text(&json);
    let v: serde_json::Value = serde_json::from_str(&doc).unwrap();
    let digest = v["digest"].as_str().unwrap();
    assert!(header.contains(digest), "{header}");
    assert!(header.contains("-ffp-contract=off") && header.contains("#define ctl_P 2"));
    let checks = v["checks"].as_array().unwrap().len();
    assert!(
        header.contains(&format!("Checks passed ({checks}):")),
        "{header}"
    );
    let k = v["certificates"]["sampled"]["roundoff"]["f32"]
        .as_f64()
        .unwrap();
    assert!(header.contains(&format!("K = {k:e}")), "{header}");
    assert!(source.contains("float ctl_step(ctl_t *c, float y)"));
    // The document exports the same two files, byte for byte.
    let doc_path = dir.join("gains.json");
    std::fs::write(&doc_path, &doc).unwrap();
    let dir2 = tmp("doc");
    let o = run(&[
        "export-c",
        doc_path.to_str().unwrap(),
        "--prefix",
        "ctl",
        "--float",
        "f32",
        "--out",
        dir2.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{:?}", text(&o));
    assert_eq!(std::fs::read_to_string(dir2.join("ctl.h")).unwrap(), header);
    assert_eq!(std::fs::read_to_string(dir2.join("ctl.c")).unwrap(), source);
    // An edited document is refused (exit 1), nothing written.
    let edited = doc.replacen("\"k2\": 2.0", "\"k2\": 3.0", 1);
    assert_ne!(edited, doc);
    std::fs::write(&doc_path, edited).unwrap();
    let dir3 = tmp("edited");
    let o = run(&[
        "export-c",
        doc_path.to_str().unwrap(),
        "--prefix",
        "ctl",
        "--float",
        "f64",
        "--out",
        dir3.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{:?}", text(&o));
    assert!(!dir3.exists());
    for d in [dir, dir2] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn a_failing_design_or_a_bad_prefix_writes_nothing() {
    let dir = tmp("fail");
    let out = dir.to_str().unwrap();
    let printed = root().join("specs/paper/example1-printed.toml");
    let o = run(&[
        "export-c",
        printed.to_str().unwrap(),
        "--prefix",
        "ctl",
        "--float",
        "f64",
        "--out",
        out,
    ]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("Remark 4") && err.contains("not exported"),
        "{err}"
    );
    assert!(!dir.exists());
    for (prefix, rule) in [
        ("2ctl", "must start with"),
        ("ct-l", "C identifier"),
        ("int", "keyword"),
    ] {
        let o = run(&[
            "export-c",
            "specs/example1.toml",
            "--prefix",
            prefix,
            "--float",
            "f64",
            "--out",
            out,
        ]);
        let (_, err) = text(&o);
        assert_eq!(o.status.code(), Some(2), "{prefix}: {err}");
        assert!(
            err.contains("--prefix") && err.contains(rule),
            "{prefix}: {err}"
        );
        assert!(!dir.exists());
    }
}
