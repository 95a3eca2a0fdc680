//! Outputs never clobber: for every command, an output path that is one of the command's inputs
//! or another of its outputs (the same file after symbolic links and `..`, also when it does not
//! exist yet, or a hard link to it) is refused with exit 2 naming both options, before any work:
//! the input stays byte-identical and no output appears.

mod common;
use common::{root, run, text};
use std::path::{Path, PathBuf};

/// A scratch folder holding copies of the specs the cases read.
struct Scratch {
    dir: tempfile::TempDir,
}

impl Scratch {
    fn new() -> Scratch {
        let dir = tempfile::tempdir().unwrap();
        for (name, from) in [
            ("design.toml", "specs/example1.toml"),
            ("plant.toml", "specs/example1-sweep.toml"),
            ("tune.toml", "specs/tune/noisy-p2.toml"),
        ] {
            std::fs::copy(root().join(from), dir.path().join(name)).unwrap();
        }
        Scratch { dir }
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    /// The folder's entries, sorted (to show that nothing was added).
    fn entries(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(self.dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Runs `args`; asserts exit 2 with a message naming `options` (both sides of the clash), that
/// every file of the scratch folder is byte-identical afterwards and that none was added.
fn refused(sc: &Scratch, args: &[&str], options: [&str; 2]) {
    let before: Vec<(String, Vec<u8>)> = sc
        .entries()
        .into_iter()
        .map(|n| {
            let bytes = std::fs::read(sc.path(&n)).unwrap_or_default();
            (n, bytes)
        })
        .collect();
    let o = run(args);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {out}{err}");
    assert!(err.contains("is the same file as"), "{args:?}: {err}");
    for opt in options {
        assert!(err.contains(opt), "{args:?}: expected {opt:?} in {err}");
    }
    assert!(out.is_empty(), "{args:?}: refused before any work: {out}");
    let names: Vec<&String> = before.iter().map(|(n, _)| n).collect();
    assert_eq!(
        sc.entries().iter().collect::<Vec<_>>(),
        names,
        "{args:?}: a file appeared"
    );
    for (n, bytes) in &before {
        let now = std::fs::read(sc.path(n)).unwrap_or_default();
        assert!(now == *bytes, "{args:?}: {n} changed");
    }
}

#[test]
fn design_simulate_and_sweep_refuse_writing_over_the_spec() {
    let sc = Scratch::new();
    let spec = sc.path("design.toml");
    refused(
        &sc,
        &["design", s(&spec), "--out", s(&spec)],
        ["--out", "SPEC"],
    );
    refused(
        &sc,
        &["design", s(&spec), "--json", "--out", s(&spec)],
        ["--out", "SPEC"],
    );
    let plant = sc.path("plant.toml");
    refused(
        &sc,
        &["simulate", s(&plant), "--csv", s(&plant)],
        ["--csv", "SPEC"],
    );
    refused(
        &sc,
        &["sweep", s(&plant), "--runs", "2", "--csv", s(&plant)],
        ["--csv", "SPEC"],
    );
}

/// The same file reached another way: `..`, a relative path from elsewhere, a symbolic link
/// (either side), a hard link.
#[cfg(unix)]
#[test]
fn the_same_file_is_recognised_through_dots_links_and_hard_links() {
    let sc = Scratch::new();
    let spec = sc.path("design.toml");
    std::fs::create_dir(sc.path("sub")).unwrap();
    std::os::unix::fs::symlink("design.toml", sc.path("soft.toml")).unwrap();
    std::fs::hard_link(&spec, sc.path("hard.toml")).unwrap();
    let dotted = sc.path("sub/../design.toml");
    refused(
        &sc,
        &["design", s(&spec), "--out", s(&dotted)],
        ["--out", "SPEC"],
    );
    let soft = sc.path("soft.toml");
    refused(
        &sc,
        &["design", s(&soft), "--out", s(&spec)],
        ["--out", "SPEC"],
    );
    refused(
        &sc,
        &["design", s(&spec), "--out", s(&soft)],
        ["--out", "SPEC"],
    );
    let hard = sc.path("hard.toml");
    refused(
        &sc,
        &["design", s(&hard), "--out", s(&spec)],
        ["--out", "SPEC"],
    );
    // Relative to the working directory against an absolute path.
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_ftofc-design"))
        .args(["design", "design.toml", "--out", s(&spec)])
        .current_dir(sc.dir.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{:?}", text(&o));
    let original = std::fs::read(root().join("specs/example1.toml")).unwrap();
    assert_eq!(std::fs::read(&spec).unwrap(), original);
}

/// `tune SPEC --budget 2` followed by `extra`.
fn tune_args<'a>(spec: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    [&["tune", spec, "--budget", "2"][..], extra].concat()
}

#[test]
fn tune_refuses_two_outputs_on_one_file_and_a_pareto_csv_over_its_svg() {
    let sc = Scratch::new();
    let spec = sc.path("tune.toml");
    let (spec, f) = (s(&spec), sc.path("f.toml"));
    let f = s(&f);
    refused(
        &sc,
        &tune_args(spec, &["--out", f, "--csv", f]),
        ["--out", "--csv"],
    );
    refused(&sc, &tune_args(spec, &["--out", spec]), ["--out", "SPEC"]);
    // The Pareto CSV is written beside the SVG with extension .csv: for X.csv, the same file.
    let x = sc.path("x.csv");
    refused(
        &sc,
        &tune_args(spec, &["--out", f, "--pareto", s(&x)]),
        ["--pareto", "the CSV beside --pareto"],
    );
    let (csv, svg) = (sc.path("all.csv"), sc.path("all.svg"));
    refused(
        &sc,
        &tune_args(spec, &["--out", f, "--csv", s(&csv), "--pareto", s(&svg)]),
        ["--csv", "the CSV beside --pareto"],
    );
}

/// Two outputs that do not exist yet, whose folders are one folder reached two ways.
#[cfg(unix)]
#[test]
fn outputs_that_do_not_exist_yet_are_compared_through_their_folders() {
    let sc = Scratch::new();
    std::fs::create_dir(sc.path("d1")).unwrap();
    std::os::unix::fs::symlink("d1", sc.path("d2")).unwrap();
    let spec = sc.path("tune.toml");
    let (a, b) = (sc.path("d1/best.toml"), sc.path("d2/best.toml"));
    refused(
        &sc,
        &[
            "tune",
            s(&spec),
            "--budget",
            "2",
            "--out",
            s(&a),
            "--csv",
            s(&b),
        ],
        ["--out", "--csv"],
    );
    assert!(std::fs::read_dir(sc.path("d1")).unwrap().next().is_none());
}

#[test]
fn merge_refuses_writing_over_a_part() {
    let sc = Scratch::new();
    let part = sc.path("part1.csv");
    std::fs::write(&part, "not looked at: refused before reading\n").unwrap();
    refused(
        &sc,
        &[
            "merge",
            s(&part),
            s(&sc.path("part2.csv")),
            "--out",
            s(&part),
        ],
        ["--out", "PARTS"],
    );
}

/// `reproduce` reads nothing, but two of its files may be one (a link inside the folder).
#[cfg(unix)]
#[test]
fn reproduce_refuses_two_of_its_files_on_one() {
    use ftofc_sim::reproduce::OUTPUTS;
    let sc = Scratch::new();
    let dir = sc.path("repro");
    std::fs::create_dir(&dir).unwrap();
    let (first, last) = (OUTPUTS[0], OUTPUTS[OUTPUTS.len() - 1]);
    std::os::unix::fs::symlink(first, dir.join(last)).unwrap();
    refused(&sc, &["reproduce", "--out", s(&dir)], [first, last]);
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "only the link");
}

/// A dangling link as the output folder is named as one (creating the folder would say only
/// "File exists"), and left as it is.
#[cfg(unix)]
#[test]
fn reproduce_onto_a_dangling_link_says_what_it_is() {
    let sc = Scratch::new();
    let link = sc.path("out");
    std::os::unix::fs::symlink("gone", &link).unwrap();
    let o = run(&["reproduce", "--out", s(&link)]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{out}{err}");
    assert!(
        err.contains("dangling symbolic link") && err.contains("gone"),
        "{err}"
    );
    assert!(!err.contains("File exists"), "{err}");
    assert!(out.is_empty() && !sc.path("gone").exists());
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
}
