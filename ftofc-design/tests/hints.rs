//! Every failing check of every `specs/invalid/check-*.toml` prints a `hint:` line right after
//! its own line (issue 15 item 2).

mod common;

use common::{root, run, text};

/// The names after `failed ` in the summary line of a `check` report.
fn failed_names(out: &str) -> Vec<String> {
    let line = out
        .lines()
        .find(|l| l.contains(": failed "))
        .unwrap_or_else(|| panic!("no failed summary in {out}"));
    let list = &line[line.find(": failed ").unwrap() + ": failed ".len()..];
    list.split(", ").map(str::to_string).collect()
}

#[test]
fn every_failing_check_of_the_invalid_check_specs_has_a_hint() {
    let mut specs: Vec<String> = std::fs::read_dir(root().join("specs/invalid"))
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.starts_with("check-") && n.ends_with(".toml"))
        .collect();
    specs.sort();
    assert!(specs.len() >= 6, "{specs:?}");
    for spec in specs {
        let path = format!("specs/invalid/{spec}");
        let (out, err) = text(&run(&["check", &path]));
        let lines: Vec<&str> = out.lines().chain(err.lines()).map(str::trim).collect();
        let names = failed_names(&out);
        assert!(!names.is_empty(), "{spec}: {out}");
        for name in names {
            let at = lines
                .iter()
                .position(|l| l.starts_with(&format!("{name}: ")))
                .unwrap_or_else(|| panic!("{spec}: no line of {name} in {out}"));
            let next = lines.get(at + 1).copied().unwrap_or("");
            assert!(
                next.starts_with("hint: "),
                "{spec}: {name} has no hint: {out}"
            );
        }
    }
}
