//! `ftofc-design reproduce` regenerates the committed `docs/reproduction/` byte for byte.

mod common;
use common::root;
use std::process::Command;

#[test]
fn reproduce_regenerates_the_committed_report() {
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_ftofc-design"))
        .args(["reproduce", "--out"])
        .arg(dir.path())
        .current_dir(root())
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let committed = root().join("docs/reproduction");
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut want: Vec<String> = std::fs::read_dir(&committed)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    want.sort();
    assert_eq!(names, want, "same set of files");
    assert!(
        names.iter().any(|n| n == "report.md")
            && names.iter().filter(|n| n.ends_with(".svg")).count() >= 11
    );
    for n in &names {
        let a = std::fs::read(dir.path().join(n)).unwrap();
        let b = std::fs::read(committed.join(n)).unwrap();
        assert!(a == b, "{n} differs from docs/reproduction/{n}: rerun `ftofc-design reproduce --out docs/reproduction`");
    }
    let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    // The paper's printed values sit beside ours.
    for v in ["1.3230e7", "2.7190e7", "9.5610e7", "3.8300e6"] {
        assert!(md.contains(v), "paper value {v} missing");
    }
    assert!(md.contains("not reproduced"));
}

#[test]
fn reproduce_reports_an_unwritable_destination() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("plain-file");
    std::fs::write(&file, "x").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_ftofc-design"))
        .args(["reproduce", "--out"])
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("plain-file"));
}
