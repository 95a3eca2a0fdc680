//! Sweeps past one machine: the runs of shard `K/M` (`sweep --shard K/M`) and the merge of the
//! shards' CSV files back into the unsharded sweep's CSV (`ftofc-design merge`).
//!
//! Run `i` draws from `(seed, i)` alone ([`crate::sweep::draw`]), so shard `K` of `M` computes
//! exactly the rows `i` in [`shard_range`] of the unsharded sweep, whatever the thread count;
//! the merge puts the rows back in run order and checks that every run of `0..N` is there once,
//! which makes its output byte-identical to `sweep --csv` of all `N` runs.

use crate::sweep::RunResult;
use crate::Metrics;
use ftofc_design_core::Error;
use std::ops::Range;

/// Parses `K/M` (1 <= K <= M): shard `K` of `M`. `Err` is the rule broken, for a message
/// naming the flag.
pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let rule = || format!("expected K/M with whole numbers 1 <= K <= M, got {s:?}");
    let (k, m) = s.split_once('/').ok_or_else(rule)?;
    let k: usize = k.trim().parse().map_err(|_| rule())?;
    let m: usize = m.trim().parse().map_err(|_| rule())?;
    if k == 0 || k > m {
        return Err(rule());
    }
    Ok((k, m))
}

/// The runs of shard `k` (1-based) of `m` among `runs`: the contiguous block
/// `(k-1) runs / m .. k runs / m`; the blocks of `k = 1..=m` partition `0..runs` in order
/// (a shard may be empty when `m > runs`).
pub fn shard_range(runs: usize, k: usize, m: usize) -> Range<usize> {
    let at = |j: usize| (j as u128 * runs as u128 / m.max(1) as u128) as usize;
    at(k.saturating_sub(1))..at(k.min(m))
}

/// The merged sweep: the CSV text and the runs parsed back from it (for the summary).
#[derive(Debug)]
pub struct Merged {
    /// The CSV, byte-identical to the unsharded sweep's.
    pub csv: String,
    /// The runs in run order (metrics as in the CSV; `tol` and `samples` are not in the CSV
    /// and are 0).
    pub runs: Vec<RunResult>,
}

/// Merges the CSV files `parts` (`(name, contents)`, any order) written by the shards of one
/// sweep. Refused (an [`Error::Parse`] naming the file): a file that is not a sweep CSV, a
/// header that differs from the first file's, a run present twice, or a run missing from
/// `0..N` (`N` = the number of rows).
pub fn merge(parts: &[(String, String)]) -> Result<Merged, Error> {
    let bad = |name: &str, message: String| Error::Parse {
        origin: name.to_string(),
        message,
    };
    let mut header: Option<(&str, &str)> = None;
    let mut rows: Vec<(usize, &str, &str)> = Vec::new();
    for (name, text) in parts {
        let mut lines = text.lines();
        let h = lines
            .next()
            .filter(|h| h.starts_with("run,"))
            .ok_or_else(|| {
                bad(
                    name,
                    "not a sweep CSV: the first line must be the header `run,x0_1,...`".into(),
                )
            })?;
        match header {
            None => header = Some((name, h)),
            Some((first, h0)) if h0 != h => {
                return Err(bad(
                    name,
                    format!(
                        "its header differs from {first}'s: the files come from different sweeps"
                    ),
                ))
            }
            Some(_) => {}
        }
        for (n, line) in lines.enumerate() {
            let run = line
                .split(',')
                .next()
                .and_then(|r| r.parse::<usize>().ok())
                .ok_or_else(|| bad(name, format!("line {}: no run index", n + 2)))?;
            rows.push((run, line, name));
        }
    }
    let Some((_, h)) = header else {
        return Err(bad("merge", "no CSV files given".into()));
    };
    let nx = h.split(',').filter(|c| c.starts_with("x0_")).count();
    let jittered = h.contains(crate::sweep::PERIOD_COLUMNS);
    rows.sort_by_key(|r| r.0);
    let mut csv = format!("{h}\n");
    let mut runs = Vec::with_capacity(rows.len());
    for (i, &(run, line, name)) in rows.iter().enumerate() {
        if run != i {
            let what = if run < i {
                format!("run {run} is in more than one file (again in {name})")
            } else {
                format!(
                    "run {i} is missing (the files hold runs up to {}: a shard is missing)",
                    rows[rows.len() - 1].0
                )
            };
            return Err(bad("merge", what));
        }
        runs.push(parse_row(line, nx, jittered).map_err(|m| bad(name, format!("run {run}: {m}")))?);
        csv.push_str(line);
        csv.push('\n');
    }
    Ok(Merged { csv, runs })
}

/// One row of [`crate::sweep::to_csv`] back to a [`RunResult`].
fn parse_row(line: &str, nx: usize, jittered: bool) -> Result<RunResult, String> {
    let mut cells: Vec<&str> = line.split(',').collect();
    let width = nx + 12 + 2 * usize::from(jittered);
    if cells.len() != width {
        return Err(format!("{} columns, expected {width}", cells.len()));
    }
    let num = |c: &str| c.parse::<f64>().map_err(|_| format!("not a number: {c:?}"));
    let opt = |c: &str| (!c.is_empty()).then(|| num(c)).transpose();
    // `h_min,h_max` (after `noise_seed`), taken out so the rest is the unjittered layout.
    let periods = if jittered {
        let hs: Vec<&str> = cells.drain(nx + 3..nx + 5).collect();
        opt(hs[0])?.zip(opt(hs[1])?)
    } else {
        None
    };
    let index = cells[0].parse().map_err(|_| "bad run index".to_string())?;
    let x0 = cells[1..=nx]
        .iter()
        .map(|c| num(c))
        .collect::<Result<_, _>>()?;
    let r = &cells[nx + 1..];
    let noise_seed = match r[1] {
        "" => None,
        s => Some(s.parse().map_err(|_| format!("bad noise seed {s:?}"))?),
    };
    let metrics = match r[2] {
        "true" => None,
        "false" => Some(Metrics {
            j_x: num(r[3])?,
            j_u: num(r[4])?,
            j_e: num(r[5])?,
            sum_x: num(r[6])?,
            sum_u: num(r[7])?,
            sum_e: num(r[8])?,
            peak_u: num(r[9])?,
            convergence_time: opt(r[10])?,
            tol: 0.0,
            samples: 0,
        }),
        s => return Err(format!("diverged must be true or false, got {s:?}")),
    };
    Ok(RunResult {
        index,
        x0,
        uncertainty: opt(r[0])?,
        noise_seed,
        metrics,
        periods,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_runs_in_order() {
        for runs in [0, 1, 5, 24, 1001] {
            for m in 1..=7 {
                let mut next = 0;
                for k in 1..=m {
                    let r = shard_range(runs, k, m);
                    assert_eq!(r.start, next);
                    next = r.end;
                }
                assert_eq!(next, runs);
            }
        }
        assert_eq!(parse_shard("2/3"), Ok((2, 3)));
        assert!(parse_shard("0/3").is_err());
        assert!(parse_shard("4/3").is_err());
        assert!(parse_shard("3").is_err());
    }
}
