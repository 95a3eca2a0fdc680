//! `sweep --shard K/M` and `merge`: the shards' CSV files, merged in any order, are
//! byte-identical to the unsharded sweep's CSV (whatever each shard's thread count), the merge's
//! summary equals the unsharded sweep's, and incomplete or inconsistent parts are refused.

mod common;
use common::{run, text};

const SPEC: &str = "specs/example1-sweep.toml";

/// The summary lines of a sweep or merge output (from the `N runs, ...` line, without `wrote`).
fn summary(stdout: &str) -> Vec<String> {
    stdout
        .lines()
        .skip_while(|l| !l.ends_with("diverged"))
        .filter(|l| !l.starts_with("wrote"))
        .map(String::from)
        .collect()
}

/// `sweep SPEC --runs 11 --seed 5` with `extra` arguments, which must succeed.
fn sweep11(extra: &[&str]) -> std::process::Output {
    let mut args = vec!["sweep", SPEC, "--runs", "11", "--seed", "5"];
    args.extend_from_slice(extra);
    let o = run(&args);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    o
}

#[test]
fn merged_shards_equal_the_unsharded_sweep_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let all = p("all.csv");
    let o = sweep11(&["--threads", "2", "--csv", &all]);
    let whole = summary(&text(&o).0);
    // 4 shards of 11 runs (3 + 2 + 3 + 3), each with its own thread count.
    let mut parts = Vec::new();
    for (k, threads) in [(1, "1"), (2, "2"), (3, "1"), (4, "2")] {
        let part = p(&format!("part{k}.csv"));
        let shard = format!("{k}/4");
        sweep11(&["--shard", &shard, "--threads", threads, "--csv", &part]);
        parts.push(part);
    }
    let rows = |f: &str| std::fs::read_to_string(f).unwrap().lines().count() - 1;
    assert_eq!(
        parts.iter().map(|f| rows(f)).collect::<Vec<_>>(),
        [2, 3, 3, 3]
    );
    let merged = p("merged.csv");
    // Any order of the parts.
    let mut args = vec!["merge", &parts[2], &parts[0], &parts[3], &parts[1]];
    args.extend(["--out", &merged]);
    let o = run(&args);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    assert_eq!(
        std::fs::read(&all).unwrap(),
        std::fs::read(&merged).unwrap()
    );
    assert_eq!(summary(&text(&o).0), whole);
    assert_eq!(whole[0], "11 runs, 0 diverged");

    // A missing shard and a shard given twice are refused (exit 2), naming the run.
    let o = run(&["merge", &parts[0], &parts[2], &parts[3], "--out", &merged]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("run 2 is missing"), "{}", text(&o).1);
    let o = run(&["merge", &parts[0], &parts[0], "--out", &merged]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o).1.contains("in more than one file"),
        "{}",
        text(&o).1
    );
    // Parts of sweeps with different headers (another plant order) are refused.
    let other = p("other.csv");
    std::fs::write(&other, "run,x0_1,uncertainty\n2,0.5,\n").unwrap();
    let o = run(&["merge", &parts[0], &other, "--out", &merged]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("header differs"), "{}", text(&o).1);
}

#[test]
fn a_bad_shard_is_refused_naming_the_flag() {
    for bad in ["0/3", "4/3", "2", "a/b"] {
        let o = run(&["sweep", SPEC, "--runs", "3", "--shard", bad]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert!(text(&o).1.contains("--shard"), "{}", text(&o).1);
    }
}
