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
    // specs/invalid/documents/ holds the bad design documents (tests/documents.rs).
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(
        files.len() >= 25,
        "expected the invalid-spec corpus, found {}",
        files.len()
    );
    for f in files {
        let src = String::from_utf8_lossy(&std::fs::read(&f).unwrap()).into_owned();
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

/// A folder's `*.toml` entry that cannot be read (dangling link, link loop, FIFO, folder) is an
/// error naming it, not a silent skip: the readable spec beside it would otherwise pass alone.
#[cfg(unix)]
#[test]
fn check_of_a_folder_refuses_unreadable_toml_entries() {
    let spec = std::fs::read_to_string(root().join("specs/example1.toml")).unwrap();
    type Make = fn(&std::path::Path, &str);
    let cases: [(&str, Make, &str); 4] = [
        (
            "dangling.toml",
            |d, n| std::os::unix::fs::symlink("gone.toml", d.join(n)).unwrap(),
            "No such file",
        ),
        (
            "loop.toml",
            |d, n| std::os::unix::fs::symlink(n, d.join(n)).unwrap(),
            "symbolic links",
        ),
        ("fifo.toml", |d, n| mkfifo(&d.join(n)), "not a regular file"),
        (
            "sub.toml",
            |d, n| std::fs::create_dir(d.join(n)).unwrap(),
            "a folder",
        ),
    ];
    for (name, make, why) in cases {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("a.toml"), &spec).unwrap();
        make(dir.path(), name);
        let o = run(&["check", dir.path().to_str().unwrap()]);
        let (out, err) = text(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {out}{err}");
        assert!(err.contains(name) && err.contains(why), "{name}: {err}");
    }
    // Entries of other names are not specs and are still ignored.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("a.toml"), &spec).unwrap();
    std::os::unix::fs::symlink("gone", dir.path().join("notes.txt")).unwrap();
    assert_eq!(
        run(&["check", dir.path().to_str().unwrap()]).status.code(),
        Some(0)
    );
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

/// Creates a FIFO at `path` with the `mkfifo` command (the crate has no unsafe code or libc).
#[cfg(unix)]
fn mkfifo(path: &std::path::Path) {
    let st = std::process::Command::new("mkfifo")
        .arg(path)
        .status()
        .expect("mkfifo runs");
    assert!(st.success(), "mkfifo {}", path.display());
}

#[cfg(unix)]
fn is_fifo(path: &std::path::Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    std::fs::symlink_metadata(path)
        .map(|m| m.file_type().is_fifo())
        .unwrap_or(false)
}

#[cfg(unix)]
#[test]
fn out_through_a_symlink_replaces_the_final_target_and_keeps_the_link() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("target.json");
    std::fs::write(&target, "orig").unwrap();
    // link2.json -> link.json -> target.json (relative links, resolved from the link's folder).
    std::os::unix::fs::symlink("target.json", dir.path().join("link.json")).unwrap();
    std::os::unix::fs::symlink("link.json", dir.path().join("link2.json")).unwrap();
    let link2 = dir.path().join("link2.json");
    let o = run(&[
        "design",
        "specs/example1.toml",
        "--out",
        link2.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{:?}", text(&o));
    for l in ["link.json", "link2.json"] {
        let m = std::fs::symlink_metadata(dir.path().join(l)).unwrap();
        assert!(m.file_type().is_symlink(), "{l} must stay a symlink");
    }
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&target).unwrap()).unwrap();
    assert_eq!(v["valid"], serde_json::json!(true));
    // A dangling link: its target is created.
    std::os::unix::fs::symlink("new.json", dir.path().join("dangling.json")).unwrap();
    let dangling = dir.path().join("dangling.json");
    let o = run(&[
        "design",
        "specs/example1.toml",
        "--out",
        dangling.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{:?}", text(&o));
    assert!(std::fs::symlink_metadata(&dangling)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(std::fs::read_to_string(dir.path().join("new.json"))
        .unwrap()
        .contains("\"valid\": true"));
    // Nothing but the four links/files and the created target; no temporary files.
    let mut names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "dangling.json",
            "link.json",
            "link2.json",
            "new.json",
            "target.json"
        ]
    );
}

#[cfg(unix)]
#[test]
fn out_refuses_a_fifo_a_folder_and_a_link_to_a_fifo() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("ff");
    mkfifo(&fifo);
    std::os::unix::fs::symlink("ff", dir.path().join("to-fifo.json")).unwrap();
    let sub = dir.path().join("sub");
    std::fs::create_dir(&sub).unwrap();
    for (dest, what) in [
        (fifo.clone(), "a FIFO"),
        (dir.path().join("to-fifo.json"), "a FIFO"),
        (sub.clone(), "a folder"),
    ] {
        let d = dest.to_str().unwrap();
        let o = run(&["design", "specs/example1.toml", "--out", d]);
        let (_, err) = text(&o);
        assert_eq!(o.status.code(), Some(2), "{d}: {err}");
        assert!(err.starts_with("error: "), "{err}");
        assert!(err.contains(d), "the message names the path: {err}");
        assert!(
            err.contains("not a regular file") && err.contains(what),
            "{err}"
        );
        assert!(err.contains("--json"), "suggests stdout: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    assert!(is_fifo(&fifo), "the FIFO must not be replaced");
    assert!(sub.is_dir());
    // simulate --csv and sweep --csv refuse it too (exit 2, FIFO intact).
    let f = fifo.to_str().unwrap();
    for args in [
        vec!["simulate", "specs/example1.toml", "--csv", f],
        vec![
            "sweep",
            "specs/example1-sweep.toml",
            "--runs",
            "1",
            "--csv",
            f,
        ],
    ] {
        let o = run(&args);
        let (_, err) = text(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("not a regular file"), "{err}");
    }
    assert!(is_fifo(&fifo));
    let n = std::fs::read_dir(dir.path()).unwrap().count();
    assert_eq!(n, 3, "no temporary files left");
}

/// The paper's printed gains fail a check, which stops design --out / simulate / sweep with
/// exit 1 *after* the design; a bad destination must be refused (exit 2) before that.
#[test]
fn bad_output_destinations_are_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let afile = dir.path().join("afile");
    std::fs::write(&afile, "keep").unwrap();
    let printed = "specs/paper/example1-printed.toml";
    let in_file = afile.join("x.csv");
    for dest in ["/nonexistent-dir/x.csv", in_file.to_str().unwrap()] {
        for args in [
            vec!["design", printed, "--out", dest],
            vec!["simulate", printed, "--csv", dest],
            vec!["sweep", printed, "--runs", "2", "--csv", dest],
        ] {
            let o = run(&args);
            let (out, err) = text(&o);
            assert_eq!(o.status.code(), Some(2), "{args:?}: {out}{err}");
            assert!(err.starts_with("error: "), "{err}");
            assert!(err.contains(dest) && err.contains("cannot write"), "{err}");
            assert!(
                !err.contains("not simulated") && !err.contains("not written"),
                "{err}"
            );
        }
    }
    assert_eq!(std::fs::read_to_string(&afile).unwrap(), "keep");
}

#[test]
fn reproduce_refuses_bad_destinations_before_writing_anything() {
    let dir = tempfile::tempdir().unwrap();
    // --out names an existing regular file.
    let afile = dir.path().join("afile");
    std::fs::write(&afile, "keep").unwrap();
    let o = run(&["reproduce", "--out", afile.to_str().unwrap()]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("not a directory") && err.contains("afile"),
        "{err}"
    );
    assert!(!err.contains("File exists"), "{err}");
    assert_eq!(std::fs::read_to_string(&afile).unwrap(), "keep");
    // A folder under a regular file cannot be created either.
    let under = afile.join("sub");
    let o = run(&["reproduce", "--out", under.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o).1);
    assert!(text(&o).1.contains("not a directory"), "{}", text(&o).1);
    // rp/report.md is a folder: refused, and no figure written.
    let rp = dir.path().join("rp");
    std::fs::create_dir_all(rp.join("report.md")).unwrap();
    let o = run(&["reproduce", "--out", rp.to_str().unwrap()]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("report.md") && err.contains("not a regular file"),
        "{err}"
    );
    let names: Vec<_> = std::fs::read_dir(&rp)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["report.md"], "nothing else written");
    // A figure destination that is a FIFO: refused too.
    #[cfg(unix)]
    {
        let rq = dir.path().join("rq");
        std::fs::create_dir(&rq).unwrap();
        let fig = rq.join("fig03-ex1-control.svg");
        mkfifo(&fig);
        let o = run(&["reproduce", "--out", rq.to_str().unwrap()]);
        let (_, err) = text(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(
            err.contains("fig03-ex1-control.svg") && err.contains("a FIFO"),
            "{err}"
        );
        assert_eq!(std::fs::read_dir(&rq).unwrap().count(), 1);
        assert!(is_fifo(&fig));
    }
}

/// Every subcommand spawned with its stdout pipe closed before it prints: no panic, exit 0.
#[test]
fn closed_stdout_exits_quietly() {
    for args in [
        vec!["design", "specs/example1.toml"],
        vec!["design", "specs/example1.toml", "--json"],
        vec!["check", "specs/example1.toml"],
        vec!["simulate", "specs/example1.toml"],
        vec!["sweep", "specs/example1-sweep.toml", "--runs", "2"],
    ] {
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_ftofc-design"))
            .args(&args)
            .current_dir(root())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("binary runs");
        // Close the read end at once: the design takes far longer than this, so every write
        // the child makes meets a closed pipe (EPIPE).
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(o.status.code(), Some(0), "{args:?}: {err}");
        assert!(!err.contains("cannot write to stdout"), "{args:?}: {err}");
    }
}

/// A writer that fails like a full disk, or like a closed pipe.
struct Failing(std::io::ErrorKind);

impl std::io::Write for Failing {
    fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
        Err(std::io::Error::from(self.0))
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Err(std::io::Error::from(self.0))
    }
}

#[test]
fn a_failing_stdout_gives_exit_2_and_a_closed_one_exit_0() {
    let spec = root().join("specs/example1.toml");
    let spec = spec.to_str().unwrap();
    let args = ["ftofc-design", "design", spec];
    let full = ftofc_design::cli::run_with(args, &mut Failing(std::io::ErrorKind::StorageFull));
    assert_eq!(full, 2);
    let other = ftofc_design::cli::run_with(args, &mut Failing(std::io::ErrorKind::Other));
    assert_eq!(other, 2);
    let pipe = ftofc_design::cli::run_with(args, &mut Failing(std::io::ErrorKind::BrokenPipe));
    assert_eq!(pipe, 0);
    // A working writer gets the report and the design's own exit code.
    let mut buf = Vec::new();
    assert_eq!(ftofc_design::cli::run_with(args, &mut buf), 0);
    assert!(String::from_utf8(buf).unwrap().contains("verdict: VALID"));
}

#[test]
fn sweep_help_uses_the_sweep_spec_and_states_the_exit_codes() {
    let o = run(&["sweep", "--help"]);
    let (out, _) = text(&o);
    assert_eq!(o.status.code(), Some(0));
    assert!(
        out.contains("sweep specs/example1-sweep.toml --runs"),
        "{out}"
    );
    assert!(!out.contains("sweep specs/example1.toml"), "{out}");
    assert!(out.contains("Exits 1 when any run diverged"), "{out}");
}
