//! `[sweep] dt_jitter` through the CLI: shards merged are byte-identical to the unsharded
//! jittered sweep, a zero jitter is the fixed-period sweep byte for byte (below the CSV's
//! identity line, which names the spec's digest), and a declared jitter
//! adds the `h_min,h_max` columns with the run's periods inside the declared range.

mod common;
use common::{run, sweep_table, text};

const SPEC: &str =
    "name = \"jit\"\np = 2\ndt = 1e-3\ndt_range = [5e-4, 2e-3]\n[observer]\nT = 1.0\n\
bandwidth = 3.0\n[controller]\nT = 1.0\na = [1.0]\nk2 = 1.0\ntheta = 0.5\nphi = 0.2\n[plant]\n\
model = \"chain\"\nx0 = [1.0, -1.0]\nt_final = 0.5\ndisturbance = \"example1\"\n\
noise = { kind = \"band_limited_white\", power = 1e-8, sample_time = 1e-2, seed = 3 }\n\
[sweep]\nx0_spread = [0.5, 0.5]\n";

/// Runs `sweep` of `spec` with `extra` args, writing `csv`; returns (stdout without the
/// `wrote` line, CSV text).
fn sweep(spec: &str, extra: &[&str], csv: &str) -> (String, String) {
    let mut args = vec!["sweep", spec, "--seed", "9"];
    args.extend(extra);
    args.extend(["--csv", csv]);
    let o = run(&args);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    let out = text(&o)
        .0
        .lines()
        .filter(|l| !l.starts_with("wrote"))
        .collect::<Vec<_>>()
        .join("\n");
    (out, std::fs::read_to_string(csv).unwrap())
}

#[test]
fn jittered_shards_merge_byte_identical_to_the_unsharded_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let spec = p("s.toml");
    std::fs::write(&spec, format!("{SPEC}dt_jitter = 0.4\n")).unwrap();
    let (whole_out, whole) = sweep(&spec, &["--runs", "7", "--threads", "2"], &p("all.csv"));
    let mut parts = Vec::new();
    for (k, threads) in [(1, "1"), (2, "2"), (3, "1")] {
        let part = p(&format!("part{k}.csv"));
        let shard = format!("{k}/3");
        sweep(
            &spec,
            &["--runs", "7", "--shard", &shard, "--threads", threads],
            &part,
        );
        parts.push(part);
    }
    let merged = p("merged.csv");
    let o = run(&["merge", &parts[2], &parts[0], &parts[1], "--out", &merged]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    assert_eq!(std::fs::read_to_string(&merged).unwrap(), whole);
    // The merge's summary (parsed back from the CSV) reports the same periods line.
    let line = |s: &str| {
        s.lines()
            .find(|l| l.starts_with("sample periods"))
            .map(String::from)
    };
    assert!(line(&whole_out).is_some(), "{whole_out}");
    assert_eq!(line(&text(&o).0), line(&whole_out));

    // The period columns: each run's extremes inside [0.6 dt, 1.4 dt], and spread over it.
    let mut lines = sweep_table(&whole).lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (lo, hi) = (col("h_min"), col("h_max"));
    assert_eq!(hi, lo + 1);
    assert_eq!(header[lo - 1], "noise_seed");
    for row in lines {
        let c: Vec<f64> = row
            .split(',')
            .map(|v| v.parse().unwrap_or(f64::NAN))
            .collect();
        assert!(c[lo] >= 0.6e-3 && c[lo] < 0.62e-3, "{row}");
        assert!(c[hi] < 1.4e-3 && c[hi] > 1.38e-3, "{row}");
    }
}

#[test]
fn zero_jitter_is_the_fixed_period_sweep_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let spec = p("s.toml");
    // The same file path for both, so the echoed path does not differ.
    std::fs::write(&spec, SPEC).unwrap();
    let fixed = sweep(&spec, &["--runs", "5"], &p("a.csv"));
    for zero in [
        "dt_jitter = 0",
        "dt_jitter = { kind = \"uniform\", range = [1e-3, 1e-3] }",
    ] {
        std::fs::write(&spec, format!("{SPEC}{zero}\n")).unwrap();
        // Byte for byte below the identity line, whose spec digest differs (the spec text does).
        let (out, csv) = sweep(&spec, &["--runs", "5"], &p("b.csv"));
        assert_eq!(out, fixed.0, "{zero}");
        assert_eq!(sweep_table(&csv), sweep_table(&fixed.1), "{zero}");
    }
    // A real jitter changes the runs (same x0 draws, other indices).
    std::fs::write(&spec, format!("{SPEC}dt_jitter = 0.1\n")).unwrap();
    let (_, jittered) = sweep(&spec, &["--runs", "5"], &p("c.csv"));
    let x0 = |csv: &str| -> Vec<String> {
        sweep_table(csv)
            .lines()
            .skip(1)
            .map(|l| l.split(',').take(3).collect::<Vec<_>>().join(","))
            .collect()
    };
    assert_eq!(x0(&jittered), x0(&fixed.1));
    assert_ne!(jittered, fixed.1);
}
