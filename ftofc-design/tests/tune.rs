//! `ftofc-design tune`: deterministic for a seed whatever the thread count, BEST.toml is the
//! input with the winning values written in and `simulate`/`check` of it reproduce the printed
//! indices, the objective is the weighted sum of the indices, rejections agree with `check`,
//! and a spec without `[tune]` is refused naming the table.

mod common;
use common::{root, run, sweep_table, text};
use std::path::Path;

const SPEC: &str = "specs/tune/noisy-p2.toml";

fn tune(
    spec: &str,
    dir: &Path,
    tag: &str,
    threads: &str,
) -> (std::process::Output, String, String) {
    let best = dir.join(format!("best-{tag}.toml"));
    let csv = dir.join(format!("all-{tag}.csv"));
    let o = run(&[
        "tune",
        spec,
        "--budget",
        "20",
        "--seed",
        "4",
        "--threads",
        threads,
        "--out",
        best.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let read = |p: &Path| std::fs::read_to_string(p).unwrap_or_default();
    (o, read(&best), read(&csv))
}

/// The lines `  J_x = ...` etc. that follow `marker` in `out`.
fn indices_after(out: &str, marker: &str) -> Vec<String> {
    out.lines()
        .skip_while(|l| !l.starts_with(marker))
        .skip(1)
        .take(3)
        .map(|l| l.trim().to_string())
        .collect()
}

#[test]
fn tune_is_deterministic_and_best_toml_reproduces_the_reported_indices() {
    let dir = tempfile::tempdir().unwrap();
    let (o1, best1, csv1) = tune(SPEC, dir.path(), "1", "1");
    assert_eq!(o1.status.code(), Some(0), "{}", text(&o1).1);
    let (o2, best2, csv2) = tune(SPEC, dir.path(), "2", "2");
    assert_eq!(o2.status.code(), Some(0));
    assert_eq!(best1, best2);
    assert_eq!(csv1, csv2);
    let out = text(&o1).0;
    let printed = indices_after(&out, "best (candidate");
    assert!(printed[0].starts_with("J_x = "), "{out}");

    // BEST.toml: the input with only the varied keys changed ([plant], noise, [tune] kept).
    let input = std::fs::read_to_string(root().join(SPEC)).unwrap();
    let (a, b): (toml::Table, toml::Table) = (input.parse().unwrap(), best1.parse().unwrap());
    for key in ["plant", "tune", "name", "dt", "p"] {
        assert_eq!(a[key], b[key], "{key}");
    }
    assert_eq!(a["controller"]["k2"], b["controller"]["k2"]);
    let best = dir.path().join("best-1.toml");
    let sim = run(&["simulate", best.to_str().unwrap()]);
    assert_eq!(sim.status.code(), Some(0), "{}", text(&sim).1);
    let sim_out = text(&sim).0;
    let simulated: Vec<String> = sim_out
        .lines()
        .filter(|l| l.starts_with("J_"))
        .map(|l| l.split("   (").next().unwrap().to_string())
        .collect();
    assert_eq!(simulated, printed, "{sim_out}");
    assert_eq!(
        run(&["check", best.to_str().unwrap()]).status.code(),
        Some(0)
    );

    // The CSV: objective = J_x + 1e-4 J_u (the spec's weights), the best row is the minimum.
    let rows: Vec<Vec<String>> = csv1
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), 20);
    let mut min = f64::INFINITY;
    for r in rows.iter().filter(|r| r[5] == "true") {
        let f = |i: usize| r[i].parse::<f64>().unwrap();
        let want = f(6) + 1e-4 * f(7);
        assert!((f(9) - want).abs() <= 1e-12 * want, "{r:?}");
        min = min.min(f(9));
    }
    assert!(out.contains(&format!("objective {min:.6e}")), "{out}");
}

#[test]
fn rejections_agree_with_check_and_no_passing_candidate_is_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    // An observer bandwidth this low fails Remark 4 for every candidate.
    let input = std::fs::read_to_string(root().join(SPEC)).unwrap().replace(
        "vary = { observer_bandwidth = [0.5, 80.0], controller_bandwidth = [0.2, 10.0], observer_T = [0.3, 5.0], theta = [0.5, 30.0] }",
        "vary = { observer_bandwidth = [0.3, 0.5] }",
    );
    assert!(input.contains("[0.3, 0.5]"));
    let spec = dir.path().join("low.toml");
    std::fs::write(&spec, &input).unwrap();
    let (o, best, csv) = tune(spec.to_str().unwrap(), dir.path(), "low", "2");
    assert_eq!(o.status.code(), Some(1), "{}", text(&o).1);
    assert!(best.is_empty());
    assert!(text(&o).0.contains("   20  Remark 4\n"), "{}", text(&o).0);
    // `check` of a rejected candidate (its values written in) fails the same check.
    let row: Vec<&str> = csv.lines().nth(3).unwrap().split(',').collect();
    let cand = input.replace("bandwidth = 2.0", &format!("bandwidth = {}", row[1]));
    std::fs::write(&spec, cand).unwrap();
    let c = run(&["check", spec.to_str().unwrap()]);
    assert_eq!(c.status.code(), Some(1));
    assert!(text(&c).0.contains("Remark 4"), "{}", text(&c).0);
    assert!(row[7].contains("Remark 4"), "{row:?}");
}

#[test]
fn a_spec_without_tune_is_exit_2_naming_the_table() {
    let dir = tempfile::tempdir().unwrap();
    let best = dir.path().join("b.toml");
    let o = run(&[
        "tune",
        "specs/example1.toml",
        "--budget",
        "5",
        "--out",
        best.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o).1.contains("tune: tuning needs a [tune] table"),
        "{}",
        text(&o).1
    );
    assert!(!best.exists());
}

/// With `tune.runs = R`, the indices are the means over the sweep runs `0..R` of `--seed S`:
/// `sweep BEST.toml --runs R --seed S --csv` gives them back.
#[test]
fn runs_above_one_average_the_sweep_runs_of_the_seed() {
    let dir = tempfile::tempdir().unwrap();
    let input = std::fs::read_to_string(root().join(SPEC))
        .unwrap()
        .replace("runs = 1 ", "runs = 3 ")
        .replace(
            "\n[tune]\n",
            "\n[sweep]\nx0_spread = [0.5, 0.5]\n\n[tune]\n",
        );
    assert!(input.contains("runs = 3"));
    let spec = dir.path().join("mc.toml");
    std::fs::write(&spec, &input).unwrap();
    let (o, _, csv) = tune(spec.to_str().unwrap(), dir.path(), "mc", "2");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    let best_line = text(&o).0;
    let idx: usize = best_line
        .split("best (candidate ")
        .nth(1)
        .and_then(|s| s.split(')').next())
        .unwrap()
        .parse()
        .unwrap();
    let row: Vec<&str> = csv.lines().nth(idx + 1).unwrap().split(',').collect();
    let best = dir.path().join("best-mc.toml");
    let sweep_csv = dir.path().join("sweep.csv");
    let s = run(&[
        "sweep",
        best.to_str().unwrap(),
        "--runs",
        "3",
        "--seed",
        "4",
        "--csv",
        sweep_csv.to_str().unwrap(),
    ]);
    assert_eq!(s.status.code(), Some(0), "{}", text(&s).1);
    let sw = std::fs::read_to_string(&sweep_csv).unwrap();
    let table = sweep_table(&sw);
    let header: Vec<&str> = table.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let mean = |name: &str| {
        let j = col(name);
        table
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(j).unwrap().parse::<f64>().unwrap())
            .sum::<f64>()
            / 3.0
    };
    // candidate,4 values,accepted,J_x,J_u,J_e,...
    assert_eq!(row[5], "true");
    assert_eq!(row[6].parse::<f64>().unwrap(), mean("J_x"));
    assert_eq!(row[7].parse::<f64>().unwrap(), mean("J_u"));
}
