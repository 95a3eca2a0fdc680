//! `ftofc-design sweep`: determinism for a seed (independent of threads), draws inside the
//! `[sweep]` ranges, percentiles against the CSV, and `[sweep]` validation errors.

mod common;
use common::{run, sweep_table};
use std::path::{Path, PathBuf};

const SPEC: &str = "name = \"sw\"\np = 2\ndt = 1e-3\n[observer]\nT = 1.0\nbandwidth = 3.0\n[controller]\nT = 1.0\na = [1.0]\n\
k2 = 1.0\ntheta = 0.5\nphi = 0.2\n[plant]\nmodel = \"chain\"\nx0 = [1.0, -1.0]\nt_final = 0.2\ndisturbance = \"example1\"\n\
noise = { kind = \"band_limited_white\", power = 1e-8, sample_time = 1e-2, seed = 3 }\n";

fn spec(dir: &Path, sweep: &str) -> PathBuf {
    let p = dir.join("s.toml");
    std::fs::write(&p, format!("{SPEC}{sweep}")).unwrap();
    p
}

fn rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let s = std::fs::read_to_string(path).unwrap();
    let mut l = sweep_table(&s).lines();
    let h = l.next().unwrap().split(',').map(String::from).collect();
    (
        h,
        l.map(|r| r.split(',').map(String::from).collect())
            .collect(),
    )
}

#[test]
fn sweep_is_deterministic_across_threads_and_draws_inside_the_ranges() {
    let dir = tempfile::tempdir().unwrap();
    let s = spec(
        dir.path(),
        "[sweep]\nx0_spread = [0.5, 0.0]\ngain_range = [0.8, 1.2]\n",
    );
    let a = dir.path().join("a.csv");
    let b = dir.path().join("b.csv");
    let c = dir.path().join("c.csv");
    let sp = s.to_str().unwrap();
    // 24 runs of the spec with `seed`, written to `csv`; `threads` when given.
    let sweep = |seed: &str, threads: Option<&str>, csv: &std::path::Path| {
        let mut args = vec!["sweep", sp, "--runs", "24", "--seed", seed];
        if let Some(t) = threads {
            args.extend(["--threads", t]);
        }
        args.extend(["--csv", csv.to_str().unwrap()]);
        run(&args)
    };
    let oa = sweep("7", Some("1"), &a);
    assert_eq!(
        oa.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&oa.stderr)
    );
    let ob = sweep("7", Some("2"), &b);
    assert_eq!(ob.status.code(), Some(0));
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let summary = |o: &[u8]| {
        String::from_utf8_lossy(o)
            .lines()
            .filter(|l| !l.starts_with("wrote"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(summary(&oa.stdout), summary(&ob.stdout));
    sweep("8", None, &c);
    assert_ne!(std::fs::read(&a).unwrap(), std::fs::read(&c).unwrap());
    let (h, r) = rows(&a);
    assert_eq!(
        &h[..5],
        &["run", "x0_1", "x0_2", "uncertainty", "noise_seed"]
    );
    assert_eq!(r.len(), 24);
    let ix = |name: &str| h.iter().position(|x| x == name).unwrap();
    let mut seeds = std::collections::BTreeSet::new();
    for row in &r {
        let x1: f64 = row[1].parse().unwrap();
        let x2: f64 = row[2].parse().unwrap();
        let g: f64 = row[3].parse().unwrap();
        assert!((0.5..=1.5).contains(&x1), "{x1}");
        assert_eq!(x2, -1.0);
        assert!((0.8..=1.2).contains(&g));
        seeds.insert(row[4].clone());
    }
    assert_eq!(seeds.len(), 24, "a fresh noise seed per run");
    // The printed median of J_x is the nearest-rank median of the CSV column.
    let mut jx: Vec<f64> = r
        .iter()
        .map(|row| row[ix("J_x")].parse().unwrap())
        .collect();
    jx.sort_by(f64::total_cmp);
    let out = String::from_utf8(oa.stdout).unwrap();
    let line = out.lines().find(|l| l.starts_with("J_x ")).unwrap();
    let vals: Vec<f64> = line
        .split_whitespace()
        .skip(1)
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(vals.len(), 5);
    assert!(
        (vals[2] - jx[11]).abs() <= 1e-5 * jx[11].abs(),
        "{line} vs {}",
        jx[11]
    );
    assert!(
        (vals[0] - jx[0]).abs() <= 1e-5 * jx[0].abs()
            && (vals[4] - jx[23]).abs() <= 1e-5 * jx[23].abs()
    );
    assert!(out.contains("24 runs, 0 diverged"), "{out}");
}

#[test]
fn sweep_table_errors_name_the_field() {
    let dir = tempfile::tempdir().unwrap();
    for (sweep, field) in [
        ("[sweep]\nx0_spread = [0.5]\n", "sweep.x0_spread"),
        ("[sweep]\nx0_spread = [0.5, -1.0]\n", "sweep.x0_spread[1]"),
        ("[sweep]\ngain_range = [1.2, 0.8]\n", "sweep.gain_range"),
        ("[sweep]\ngain_range = [0.0, 1.0]\n", "sweep.gain_range"),
        ("[sweep]\nspread = 1\n", "spread"),
    ] {
        let s = spec(dir.path(), sweep);
        let csv = dir.path().join("x.csv");
        let o = run(&[
            "sweep",
            s.to_str().unwrap(),
            "--runs",
            "2",
            "--csv",
            csv.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{sweep}: {err}");
        assert!(err.contains(field), "{sweep}: expected {field} in {err}");
        assert!(!csv.exists());
    }
    let o = run(&["sweep", "specs/example1.toml", "--runs", "0"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn a_sweep_with_diverged_runs_exits_1_and_still_writes_its_result() {
    let dir = tempfile::tempdir().unwrap();
    // True input gain b = b0 * U(1e5, 1e12): the per-step loop gain dt * b * k2 >= 1e-3 * 1e5 = 100
    // lies far outside explicit Euler's stability region (|1 - dt b k| < 1), so every run diverges.
    let s = spec(dir.path(), "[sweep]\ngain_range = [1e5, 1e12]\n");
    let csv = dir.path().join("d.csv");
    let o = run(&[
        "sweep",
        s.to_str().unwrap(),
        "--runs",
        "6",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let out = String::from_utf8_lossy(&o.stdout);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{out}{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(out.contains("6 runs, 6 diverged"), "{out}");
    assert!(err.contains("6 of 6 runs diverged"), "{err}");
    let (h, r) = rows(&csv);
    let d = h.iter().position(|x| x == "diverged").unwrap();
    assert_eq!(r.len(), 6);
    assert!(r.iter().all(|row| row[d] == "true"), "{r:?}");
}

#[test]
fn a_sweep_where_nothing_varies_says_all_runs_are_identical() {
    let dir = tempfile::tempdir().unwrap();
    // SPEC without its noise line and without [sweep]; then with a [sweep] table of zero width.
    let quiet = SPEC.replace(
        "noise = { kind = \"band_limited_white\", power = 1e-8, sample_time = 1e-2, seed = 3 }\n",
        "",
    );
    assert_ne!(quiet, SPEC);
    for extra in [
        "",
        "[sweep]\nx0_spread = [0.0, 0.0]\ngain_range = [1.1, 1.1]\n",
    ] {
        let s = dir.path().join("q.toml");
        std::fs::write(&s, format!("{quiet}{extra}")).unwrap();
        let csv = dir.path().join("q.csv");
        let o = run(&[
            "sweep",
            s.to_str().unwrap(),
            "--runs",
            "3",
            "--csv",
            csv.to_str().unwrap(),
        ]);
        let out = String::from_utf8_lossy(&o.stdout);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "{extra}: {out}{err}");
        assert!(out.contains("all runs are identical"), "{extra}: {out}");
        assert!(!out.contains("noise seeds"), "there is no noise: {out}");
        assert!(err.contains("all 3 runs are identical"), "{extra}: {err}");
        // The runs are indeed identical: rows equal but for the run index.
        let (_, r) = rows(&csv);
        assert_eq!(r.len(), 3);
        assert!(r.iter().all(|row| row[1..] == r[0][1..]), "{r:?}");
    }
    // With noise (SPEC as is), the noise seeds vary and nothing claims the runs are identical.
    let s = spec(dir.path(), "");
    let o = run(&["sweep", s.to_str().unwrap(), "--runs", "2"]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{out}");
    assert!(
        out.contains("noise seeds") && !out.contains("identical"),
        "{out}"
    );
}

/// `--threads` above the documented limit is refused before any work (it used to spawn them).
#[test]
fn sweep_refuses_more_threads_than_the_limit() {
    for (threads, code) in [("100000", 2), ("1025", 2)] {
        let o = common::run(&[
            "sweep",
            "specs/example1-sweep.toml",
            "--runs",
            "2",
            "--threads",
            threads,
        ]);
        let (_, err) = common::text(&o);
        assert_eq!(o.status.code(), Some(code), "{err}");
        assert!(err.contains("--threads") && err.contains("1024"), "{err}");
    }
}

#[test]
fn runs_above_the_limit_are_refused_naming_the_flag() {
    let o = run(&["sweep", "specs/example1-sweep.toml", "--runs", "10000001"]);
    let (out, err) = common::text(&o);
    assert_eq!(o.status.code(), Some(2), "{out}{err}");
    assert!(err.contains("--runs: at most 10000000"), "{err}");
    assert!(out.is_empty(), "{out}");
}

/// Ctrl-C (SIGINT) stops a long sweep whose stderr is not a terminal: it has printed progress
/// lines, then prints the summary of the completed runs, writes their CSV and exits 130.
#[cfg(unix)]
#[test]
fn sigint_stops_a_long_sweep_with_a_partial_summary_and_csv() {
    use std::io::{BufRead, BufReader};
    use std::process::{Command, Stdio};
    use std::sync::mpsc;
    use std::time::Duration;
    let dir = tempfile::tempdir().unwrap();
    let s = spec(dir.path(), "[sweep]\nx0_spread = [0.5, 0.5]\n");
    let csv = dir.path().join("part.csv");
    let mut child = Command::new(env!("CARGO_BIN_EXE_ftofc-design"))
        .args([
            "sweep",
            s.to_str().unwrap(),
            "--runs",
            "10000000",
            "--threads",
            "2",
        ])
        .arg("--csv")
        .arg(&csv)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let pid = child.id().to_string();
    let stderr = child.stderr.take().unwrap();
    let (tx, rx) = mpsc::channel();
    let reader = std::thread::spawn(move || {
        let mut all = String::new();
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            if line.starts_with("sweep: ") {
                let _ = tx.send(());
            }
            all.push_str(&line);
            all.push('\n');
        }
        all
    });
    // Generous watchdog (not a speed assertion): the first progress line comes after ~5 s.
    let started = rx.recv_timeout(Duration::from_secs(300));
    if started.is_err() {
        let _ = child.kill();
        panic!("no progress line on a non-terminal stderr within 300 s");
    }
    let kill = Command::new("kill").args(["-INT", &pid]).status().unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    let err = reader.join().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(130), "{stdout}{err}");
    let line = stdout
        .lines()
        .find(|l| l.starts_with("interrupted (Ctrl-C): "))
        .unwrap_or_else(|| panic!("no partial-summary line in\n{stdout}"));
    let done: usize = line["interrupted (Ctrl-C): ".len()..]
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(line.contains("of 10000000 runs completed"), "{line}");
    assert!(done > 0 && done < 10_000_000, "{line}");
    assert!(
        stdout.contains(&format!("{done} runs, 0 diverged")),
        "{stdout}"
    );
    assert!(stdout.contains("J_x"), "{stdout}");
    assert!(err.contains("sweep interrupted after"), "{err}");
    let (_, rows) = rows(&csv);
    assert_eq!(rows.len(), done);
}
