//! `sweep --shard K/M` and `merge`: the shards' CSV files, merged in any order, are
//! byte-identical to the unsharded sweep's CSV (whatever each shard's thread count), the merge's
//! summary equals the unsharded sweep's, and files that are not the shards of one sweep (other
//! seed, other spec, a shard missing or cut, a row no sweep writes) are refused with exit 2
//! naming the file and the problem.

mod common;
use common::{root, run, text};
use std::process::Command;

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

/// `sweep SPEC --runs RUNS --seed SEED` with `extra` arguments, which must succeed.
fn sweep(spec: &str, runs: &str, seed: &str, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["sweep", spec, "--runs", runs, "--seed", seed];
    args.extend_from_slice(extra);
    let o = run(&args);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    o
}

/// `sweep SPEC --runs 11 --seed 5` with `extra` arguments.
fn sweep11(extra: &[&str]) -> std::process::Output {
    sweep(SPEC, "11", "5", extra)
}

/// `merge PARTS --out OUT`, which must be refused with exit 2 and a message containing every
/// one of `want`.
fn refused(parts: &[&str], out: &str, want: &[&str]) {
    let mut args = vec!["merge"];
    args.extend_from_slice(parts);
    args.extend(["--out", out]);
    let o = run(&args);
    let (stdout, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{parts:?}: {stdout}{err}");
    for w in want {
        assert!(err.contains(w), "{parts:?}: expected {w:?} in\n{err}");
    }
    assert!(!std::path::Path::new(out).exists(), "nothing written");
}

/// SHA-256 of a file by `sha256sum` (coreutils), independent of the code under test.
fn sha256sum(path: &str) -> String {
    let o = Command::new("sha256sum")
        .arg(root().join(path))
        .output()
        .expect("sha256sum runs");
    String::from_utf8(o.stdout).unwrap()[..64].to_string()
}

#[test]
fn merged_shards_equal_the_unsharded_sweep_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let all = p("all.csv");
    let o = sweep11(&["--threads", "2", "--csv", &all]);
    let whole = summary(&text(&o).0);
    let first = |f: &str| {
        std::fs::read_to_string(f)
            .unwrap()
            .lines()
            .next()
            .map(String::from)
    };
    let id = |k: usize, m: usize| {
        format!(
            "# ftofc-sweep format=1 spec=sha256:{} seed=5 runs=11 shard={k}/{m}",
            sha256sum(SPEC)
        )
    };
    assert_eq!(first(&all), Some(id(1, 1)));
    // 4 shards of 11 runs (2 + 3 + 3 + 3), each with its own thread count.
    let mut parts = Vec::new();
    for (k, threads) in [(1, "1"), (2, "2"), (3, "1"), (4, "2")] {
        let part = p(&format!("part{k}.csv"));
        let shard = format!("{k}/4");
        sweep11(&["--shard", &shard, "--threads", threads, "--csv", &part]);
        assert_eq!(first(&part), Some(id(k, 4)));
        parts.push(part);
    }
    let rows = |f: &str| std::fs::read_to_string(f).unwrap().lines().count() - 2;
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
    // The unsharded CSV is a one-shard sweep: merged alone, it is itself.
    let again = p("again.csv");
    let o = run(&["merge", &all, "--out", &again]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    assert_eq!(std::fs::read(&all).unwrap(), std::fs::read(&again).unwrap());

    let out = p("refused.csv");
    let name = |i: usize| parts[i].as_str();
    // The last shard missing; a shard given twice.
    refused(
        &[name(0), name(1), name(2)],
        &out,
        &["merge: shard 4/4 (runs 8..11 of 11) is missing"],
    );
    refused(
        &[name(0), name(1), name(0), name(2), name(3)],
        &out,
        &[name(0), "shard 1/4 is given twice"],
    );
    // The last row cut: whole (the shard lacks run 10), or inside the row.
    let text_of = |i: usize| std::fs::read_to_string(&parts[i]).unwrap();
    let last = text_of(3);
    let cut = p("cut.csv");
    let without_last = &last[..last[..last.len() - 1].rfind('\n').unwrap() + 1];
    std::fs::write(&cut, without_last).unwrap();
    let three = [name(0), name(1), name(2), cut.as_str()];
    refused(
        &three,
        &out,
        &[
            &cut,
            "run 10 is missing: shard 4/4 of 11 runs holds runs 8..11, the file has 2",
        ],
    );
    std::fs::write(&cut, &last[..last.len() - 5]).unwrap();
    refused(&three, &out, &[&cut, "no line end: the file was cut short"]);
    // J_x = NaN in a run that says it did not diverge.
    let table: Vec<&str> = last.lines().collect();
    let j_x = table[1].split(',').position(|c| c == "J_x").unwrap();
    let mut row: Vec<&str> = table[2].split(',').collect();
    assert_eq!(row[j_x - 1], "false");
    row[j_x] = "NaN";
    let nan_row = row.join(",");
    let nan = format!(
        "{}\n{}\n{nan_row}\n{}\n",
        table[0],
        table[1],
        table[3..].join("\n")
    );
    std::fs::write(&cut, nan).unwrap();
    refused(
        &three,
        &out,
        &[
            &cut,
            "line 3 (run 8): J_x: NaN is not finite in a run that did not diverge",
        ],
    );
    // A CSV without the identity line (an earlier version's) is not one this merge can check.
    let old = p("old.csv");
    std::fs::write(&old, last.split_once('\n').unwrap().1).unwrap();
    refused(
        &[name(0), &old],
        &out,
        &[&old, "line 1: not a sweep CSV of format 1"],
    );
    // An unreadable part is named as what it is.
    refused(
        &[name(0), &p("absent.csv")],
        &out,
        &["absent.csv: cannot read shard CSV"],
    );
}

#[test]
fn shards_of_other_sweeps_are_refused_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let shard = |spec: &str, runs: &str, seed: &str, k_m: &str, file: &str| {
        let f = p(file);
        sweep(spec, runs, seed, &["--shard", k_m, "--csv", &f]);
        f
    };
    let first = shard(SPEC, "6", "5", "1/2", "first.csv");
    let out = p("out.csv");
    let spec_text = std::fs::read_to_string(root().join(SPEC)).unwrap();
    // The same spec edited: renamed, or with another gain_range.
    let edits = [
        (
            "renamed.toml",
            "name = \"example1-sweep\"",
            "name = \"renamed\"",
        ),
        (
            "gains.toml",
            "gain_range = [0.8, 1.2]",
            "gain_range = [0.8, 1.3]",
        ),
    ];
    for (file, from, to) in edits {
        assert!(spec_text.contains(from), "{SPEC} has {from}");
        let edited = p(file);
        std::fs::write(&edited, spec_text.replace(from, to)).unwrap();
        let second = shard(&edited, "6", "5", "2/2", &format!("{file}.csv"));
        refused(
            &[&first, &second],
            &out,
            &[
                &second,
                "its spec is sha256:",
                "the files are not shards of one sweep",
            ],
        );
    }
    // Another seed, another run count, another shard count.
    let seed = shard(SPEC, "6", "7", "2/2", "seed.csv");
    refused(
        &[&first, &seed],
        &out,
        &[&seed, "its seed is 7, ", "'s is 5"],
    );
    let runs = shard(SPEC, "7", "5", "2/2", "runs.csv");
    refused(&[&first, &runs], &out, &[&runs, "its runs is 7, "]);
    let count = shard(SPEC, "6", "5", "2/3", "count.csv");
    refused(&[&first, &count], &out, &[&count, "its shard is 2/3, "]);
}

#[test]
fn a_bad_shard_is_refused_naming_the_flag() {
    for bad in ["0/3", "4/3", "2", "a/b"] {
        let o = run(&["sweep", SPEC, "--runs", "3", "--shard", bad]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert!(text(&o).1.contains("--shard"), "{}", text(&o).1);
    }
}
