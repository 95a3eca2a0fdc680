//! Ctrl-C (SIGINT) in `simulate` and `tune`: a partial summary of what was done, exit 130, and
//! no temporary file left behind, also when the signal lands during an output write. Each test
//! waits for a line that shows the work has started (no fixed sleeps; the watchdogs are
//! generous limits, not speed assertions).
#![cfg(unix)]

mod common;
use common::root;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Generous limit for a started line (the first progress line comes after ~5 s).
const WATCHDOG: Duration = Duration::from_secs(300);

/// A p = 2 chain spec with a boundary layer and the plant table `plant`.
fn spec(dir: &Path, plant: &str, extra: &str) -> PathBuf {
    let text = format!(
        "name = \"long\"\np = 2\ndt = 1e-4\n[observer]\nT = 2.0\nbandwidth = 3.0\n\
         [controller]\nT = 1.0\nbandwidth = 1.0\nk2 = 1.0\ntheta = 0.5\nphi = 0.2\n\
         [plant]\nmodel = \"chain\"\nx0 = [1.0, -1.0]\n{plant}\n{extra}"
    );
    let p = dir.join("long.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn spawn(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_ftofc-design"))
        .args(args)
        .current_dir(root())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

fn sigint(child: &Child) {
    let pid = child.id().to_string();
    let kill = Command::new("kill").args(["-INT", &pid]).status().unwrap();
    assert!(kill.success());
}

/// Sends SIGINT to `child` once a stderr line starts with `started`; returns its output (with
/// the whole stderr).
fn interrupt_after_line(mut child: Child, started: &'static str) -> (Output, String) {
    let stderr = child.stderr.take().unwrap();
    let (tx, rx) = mpsc::channel();
    let reader = std::thread::spawn(move || {
        let mut all = String::new();
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            if line.starts_with(started) {
                let _ = tx.send(());
            }
            all.push_str(&line);
            all.push('\n');
        }
        all
    });
    if rx.recv_timeout(WATCHDOG).is_err() {
        let _ = child.kill();
        panic!("no `{started}` line on stderr within {WATCHDOG:?}");
    }
    sigint(&child);
    let out = child.wait_with_output().unwrap();
    (out, reader.join().unwrap())
}

/// Hidden temporary files (`.NAME.PID.N.tmp`) in `dir`.
fn temp_files(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.') && n.ends_with(".tmp"))
        .collect()
}

/// The number after `prefix` in the line starting with it.
fn count_after(text: &str, prefix: &str) -> usize {
    let line = text
        .lines()
        .find(|l| l.starts_with(prefix))
        .unwrap_or_else(|| panic!("no `{prefix}` line in\n{text}"));
    line[prefix.len()..]
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

/// A long run (10^9 samples) stopped by Ctrl-C after its first progress line: the lines of the
/// samples simulated, their CSV (one row per 10^5 samples from t = 0), exit 130.
#[test]
fn sigint_stops_simulate_with_the_lines_of_the_samples_so_far() {
    let dir = tempfile::tempdir().unwrap();
    let s = spec(dir.path(), "t_final = 1e5", "");
    let csv = dir.path().join("part.csv");
    let child = spawn(&[
        "simulate",
        s.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
        "--every",
        "100000",
    ]);
    let (out, err) = interrupt_after_line(child, "simulate: ");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(130), "{stdout}{err}");
    let done = count_after(&stdout, "interrupted (Ctrl-C): ");
    assert!(
        stdout.contains(&format!("{done} of 1000000000 samples simulated")),
        "{stdout}"
    );
    assert!(done > 0 && done < 1_000_000_000, "{stdout}");
    // The header counts the same samples; J_x and the others cover them.
    assert!(stdout.contains(&format!(", {done} samples\n")), "{stdout}");
    assert!(stdout.contains("J_x = "), "{stdout}");
    // Stopped long before the last 10 %: no band, no final error.
    assert!(stdout.contains("band of sigma: measured n/a"), "{stdout}");
    assert!(stdout.contains("final error: n/a"), "{stdout}");
    assert!(err.contains("simulate interrupted after"), "{err}");
    let rows = std::fs::read_to_string(&csv).unwrap().lines().count() - 1;
    assert_eq!(rows, done.div_ceil(100_000), "{stdout}");
    assert!(temp_files(dir.path()).is_empty());
}

/// Ctrl-C while a large CSV is being written (its temporary file exists): the temporary file
/// is removed, the destination is not written, exit 130.
#[test]
fn sigint_during_the_csv_write_leaves_no_temporary_file() {
    let dir = tempfile::tempdir().unwrap();
    // 400 000 rows of 11 values: about 80 MB of CSV, streamed into the temporary file.
    let s = spec(dir.path(), "t_final = 40.0", "");
    let csv = dir.path().join("big.csv");
    let mut child = spawn(&[
        "simulate",
        s.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let start = Instant::now();
    while temp_files(dir.path()).is_empty() {
        if let Some(status) = child.try_wait().unwrap() {
            panic!("exited ({status}) before a temporary file was seen");
        }
        if start.elapsed() > WATCHDOG {
            let _ = child.kill();
            panic!("no temporary file within {WATCHDOG:?}");
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    sigint(&child);
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(
        temp_files(dir.path()).is_empty(),
        "{:?}",
        temp_files(dir.path())
    );
    assert!(!csv.exists());
    assert!(
        err.contains(&format!(
            "interrupted (Ctrl-C) while writing {}: not written",
            csv.display()
        )),
        "{err}"
    );
}

/// `tune` stopped by Ctrl-C after its first progress line: the summary of the candidates
/// evaluated, their CSV and the best of them written, exit 130.
#[test]
fn sigint_stops_tune_with_the_summary_of_the_candidates_so_far() {
    let dir = tempfile::tempdir().unwrap();
    let tune = "[tune]\nvary = { theta = [0.3, 3.0], k2 = [0.5, 5.0] }\nweights = { J_x = 1.0 }\n";
    let s = spec(dir.path(), "t_final = 2.0", tune);
    let (best, csv) = (dir.path().join("best.toml"), dir.path().join("all.csv"));
    let child = spawn(&[
        "tune",
        s.to_str().unwrap(),
        "--budget",
        "1000000",
        "--threads",
        "1",
        "--out",
        best.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let (out, err) = interrupt_after_line(child, "tune: ");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(130), "{stdout}{err}");
    let done = count_after(&stdout, "interrupted (Ctrl-C): ");
    assert!(
        stdout.contains(&format!("{done} of 1000000 candidates evaluated")),
        "{stdout}"
    );
    assert!(done > 0 && done < 1_000_000, "{stdout}");
    assert!(
        stdout.contains(&format!(", {done} candidates, ")),
        "{stdout}"
    );
    assert!(err.contains("tune interrupted after"), "{err}");
    let rows = std::fs::read_to_string(&csv).unwrap().lines().count() - 1;
    assert_eq!(rows, done);
    assert!(
        best.exists() == stdout.contains("best (candidate "),
        "{stdout}"
    );
    assert!(temp_files(dir.path()).is_empty());
}
