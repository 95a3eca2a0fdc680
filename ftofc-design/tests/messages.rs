//! What the CLI echoes back: a spec's `name` with its control characters escaped and cut to the
//! documented 60 bytes (the design document keeps it as written), count options whose messages
//! name the real range, and `tune` ranges checked against the rules of the fields they set.

mod common;
use common::{root, run, text};
use std::path::Path;

/// `specs/example1-sweep.toml` (it has a `[plant]`) with `name` set to the TOML string `toml`.
fn with_name(dir: &Path, toml: &str) -> String {
    let src = std::fs::read_to_string(root().join("specs/example1-sweep.toml")).unwrap();
    let line = src.lines().find(|l| l.starts_with("name = ")).unwrap();
    let path = dir.join("named.toml");
    std::fs::write(&path, src.replacen(line, &format!("name = {toml}"), 1)).unwrap();
    path.to_str().unwrap().to_string()
}

/// The commands that print a spec's name, each with its exit code (0).
fn printing_commands(spec: &str) -> Vec<Vec<&str>> {
    vec![
        vec!["check", spec],
        vec!["design", spec],
        vec!["simulate", spec],
        vec!["sweep", spec, "--runs", "1"],
    ]
}

#[test]
fn control_characters_of_a_name_are_escaped() {
    let dir = tempfile::tempdir().unwrap();
    // ESC [ 3 1 m (red), BEL, RIGHT-TO-LEFT OVERRIDE, CR, written as TOML escapes.
    let spec = with_name(dir.path(), r#""a\u001b[31mred\u0007\u202e\rz""#);
    let raw = "a\u{1b}[31mred\u{7}\u{202e}\rz";
    let escaped = r"a\u{1b}[31mred\u{7}\u{202e}\u{d}z";
    for args in printing_commands(&spec) {
        let o = run(&args);
        let (out, err) = text(&o);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {out}{err}");
        assert!(out.contains(escaped), "{args:?}: {out}");
        for bad in ['\u{1b}', '\u{7}', '\u{202e}', '\r'] {
            assert!(
                !out.contains(bad) && !err.contains(bad),
                "{args:?}: {bad:?}"
            );
        }
    }
    // The document is data, not an echo: it keeps the name as written.
    let o = run(&["design", &spec, "--json"]);
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(doc["name"], serde_json::json!(raw));
}

#[test]
fn a_long_name_is_cut_to_60_bytes_with_the_count_left_out() {
    let dir = tempfile::tempdir().unwrap();
    let spec = with_name(dir.path(), &format!("\"{}\"", "n".repeat(1_000_000)));
    let shown = format!("{}... (999940 more bytes)", "n".repeat(60));
    for args in printing_commands(&spec) {
        let o = run(&args);
        let (out, err) = text(&o);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {err}");
        assert!(out.contains(&shown), "{args:?}");
        assert!(
            !out.contains(&"n".repeat(61)),
            "{args:?}: the name is echoed whole"
        );
        assert!(out.len() < 20_000, "{args:?}: {} bytes", out.len());
    }
}

#[test]
fn count_options_name_their_real_range() {
    let sweep = ["sweep", "specs/example1-sweep.toml", "--runs"];
    let tune = ["tune", "specs/tune/noisy-p2.toml", "--budget", "2"];
    let cases: [(Vec<&str>, &str); 5] = [
        ([&sweep[..], &["2", "--threads", "0"]].concat(), "1..=1024"),
        (
            [&sweep[..], &["2", "--threads", "1025"]].concat(),
            "1..=1024",
        ),
        (
            [&tune[..], &["--out", "x.toml", "--threads", "0"]].concat(),
            "1..=1024",
        ),
        ([&sweep[..], &["0"]].concat(), "at least 1"),
        (
            vec!["simulate", "specs/example1-sweep.toml", "--every", "0"],
            "at least 1",
        ),
    ];
    for (args, want) in cases {
        let o = run(&args);
        let (out, err) = text(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {out}{err}");
        assert!(err.contains(want), "{args:?}: expected {want:?} in {err}");
        assert!(!err.contains(&u64::MAX.to_string()), "{args:?}: {err}");
    }
    assert!(!root().join("x.toml").exists());
}

/// A `tune.vary` end that breaks its field's rule is a spec error (exit 2 naming both fields)
/// before the search, not a search where every candidate is rejected (exit 1).
#[test]
fn tune_refuses_a_range_end_its_field_does_not_accept() {
    let dir = tempfile::tempdir().unwrap();
    let best = dir.path().join("best.toml");
    let o = run(&[
        "tune",
        "specs/invalid/tune-vary-phi-below-min.toml",
        "--budget",
        "4",
        "--out",
        best.to_str().unwrap(),
    ]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{out}{err}");
    assert!(
        err.contains("tune.vary.phi") && err.contains("controller.phi") && err.contains("1e-12"),
        "{err}"
    );
    assert!(!err.contains("no candidate") && !best.exists(), "{err}");
    // The same range starting at the smallest phi the controller accepts is searched.
    let src = std::fs::read_to_string(root().join("specs/invalid/tune-vary-phi-below-min.toml"))
        .unwrap()
        .replace("[1e-13, 1e-12]", "[1e-12, 0.1]");
    let ok = dir.path().join("ok.toml");
    std::fs::write(&ok, src).unwrap();
    let o = run(&[
        "tune",
        ok.to_str().unwrap(),
        "--budget",
        "2",
        "--out",
        best.to_str().unwrap(),
    ]);
    assert_ne!(o.status.code(), Some(2), "{:?}", text(&o));
}
