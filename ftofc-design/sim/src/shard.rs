//! Sweeps past one machine: the runs of shard `K/M` (`sweep --shard K/M`) and the merge of the
//! shards' CSV files back into the unsharded sweep's CSV (`ftofc-design merge`).
//!
//! Run `i` draws from `(seed, i)` alone ([`crate::sweep::draw`]), so shard `K` of `M` computes
//! exactly the rows `i` in [`shard_range`] of the unsharded sweep, whatever the thread count.
//! Every sweep CSV starts with its identity line ([`SweepId`]: format, spec digest, seed, runs,
//! `K/M`); the merge refuses files whose identities disagree, a shard given twice or missing,
//! and a file that does not hold exactly its shard's runs, then writes the identity of the
//! unsharded sweep (`shard=1/1`) and the rows in run order: byte-identical to `sweep --csv` of
//! all `N` runs (docs/SWEEPS.md).

use crate::sweep::RunResult;
use crate::Metrics;
use ftofc_design_core::error::echo_text;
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

/// The format of the sweep CSV that this version writes and reads ([`SweepId`]).
pub const FORMAT: u32 = 1;

/// How the identity line of a sweep CSV starts.
const TAG: &str = "# ftofc-sweep";

/// What makes a sweep CSV's rows the rows of one sweep: the first line of every sweep CSV,
///
/// ```text
/// # ftofc-sweep format=1 spec=sha256:<64 hex digits> seed=5 runs=11 shard=2/4
/// ```
///
/// `spec` is the SHA-256 of the spec file's bytes as read (any edit, also of a comment, is
/// another spec), `runs` the sweep's `N` (not the file's row count), `shard` `K/M` (`1/1`
/// unsharded and for a merge).
///
/// ```
/// use ftofc_sim::shard::SweepId;
/// let id = SweepId::new(b"name = \"x\"\n", 5, 11, (2, 4));
/// assert!(id.line().starts_with("# ftofc-sweep format=1 spec=sha256:"));
/// assert!(id.line().ends_with(" seed=5 runs=11 shard=2/4"));
/// assert_eq!(SweepId::parse(&id.line()), Ok(id));
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SweepId {
    /// `sha256:<hex>` of the spec file's bytes.
    pub spec: String,
    /// Master seed.
    pub seed: u64,
    /// Runs of the whole sweep.
    pub runs: usize,
    /// `(K, M)`: shard `K` of `M`.
    pub shard: (usize, usize),
}

impl SweepId {
    /// The identity of shard `shard` of the sweep of `runs` runs with `seed` of the spec whose
    /// file holds `spec_bytes`.
    pub fn new(spec_bytes: &[u8], seed: u64, runs: usize, shard: (usize, usize)) -> Self {
        SweepId {
            spec: ftofc_document::sha256(spec_bytes),
            seed,
            runs,
            shard,
        }
    }

    /// The identity line (no line end).
    pub fn line(&self) -> String {
        let (k, m) = self.shard;
        format!(
            "{TAG} format={FORMAT} spec={} seed={} runs={} shard={k}/{m}",
            self.spec, self.seed, self.runs
        )
    }

    /// Reads an identity line; `Err` says what is wrong with it.
    pub fn parse(line: &str) -> Result<Self, String> {
        let not_one = || {
            format!(
                "not a sweep CSV of format {FORMAT}: the first line must be the identity \
                 `{TAG} format={FORMAT} spec=sha256:... seed=S runs=N shard=K/M` that \
                 `sweep --csv` writes, got {:?}",
                echo_text(line)
            )
        };
        let rest = line
            .strip_prefix(TAG)
            .and_then(|r| r.strip_prefix(' '))
            .ok_or_else(not_one)?;
        let mut fields = rest.split(' ');
        let mut next = |key: &str| {
            fields
                .next()
                .and_then(|f| f.strip_prefix(key)?.strip_prefix('='))
                .ok_or_else(not_one)
        };
        let format = next("format")?;
        if format != FORMAT.to_string() {
            return Err(format!(
                "sweep CSV format {:?}; this version reads format {FORMAT} (merge the files \
                 with the version that wrote them, or rerun the shards)",
                echo_text(format)
            ));
        }
        let spec = next("spec")?;
        let hex = spec.strip_prefix("sha256:").unwrap_or_default();
        if hex.len() != 64
            || !hex
                .bytes()
                .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
        {
            return Err(format!(
                "spec must be sha256: and 64 lowercase hex digits, got {:?}",
                echo_text(spec)
            ));
        }
        // Digits only, as `sweep` writes them (`parse` alone would take `+5`).
        let whole = |key: &str, v: &str| {
            Some(v)
                .filter(|v| v.bytes().all(|b| b.is_ascii_digit()))
                .and_then(|v| v.parse::<u64>().ok())
                .ok_or_else(|| format!("{key} must be a whole number, got {:?}", echo_text(v)))
        };
        let seed = whole("seed", next("seed")?)?;
        let runs = whole("runs", next("runs")?)?;
        let runs = usize::try_from(runs)
            .ok()
            .filter(|&r| r >= 1)
            .ok_or_else(|| format!("runs must be >= 1 (and fit this machine), got {runs}"))?;
        let shard = parse_shard(next("shard")?).map_err(|e| format!("shard: {e}"))?;
        if fields.next().is_some() {
            return Err(not_one());
        }
        Ok(SweepId {
            spec: spec.to_string(),
            seed,
            runs,
            shard,
        })
    }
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

/// One shard's CSV, read and checked on its own.
struct Part<'a> {
    /// File name, for messages.
    name: &'a str,
    /// Its identity line.
    id: SweepId,
    /// Its column names.
    columns: &'a str,
    /// `(run, row, line number)`, in run order: exactly the runs of its shard.
    rows: Vec<(usize, &'a str, usize)>,
}

/// An [`Error::Parse`] naming `name`.
fn bad(name: &str, message: String) -> Error {
    Error::Parse {
        origin: name.to_string(),
        message,
    }
}

/// Reads one shard file: its identity, its columns, and its rows, which must be exactly the
/// runs of its shard, each once.
fn read_part<'a>(name: &'a str, text: &'a str) -> Result<Part<'a>, Error> {
    if text.is_empty() {
        return Err(bad(name, "empty: not a sweep CSV".into()));
    }
    if !text.ends_with('\n') {
        return Err(bad(
            name,
            "the last line has no line end: the file was cut short".into(),
        ));
    }
    let mut lines = text.lines();
    let id = SweepId::parse(lines.next().unwrap_or_default())
        .map_err(|m| bad(name, format!("line 1: {m}")))?;
    let columns = lines
        .next()
        .filter(|c| c.starts_with("run,"))
        .ok_or_else(|| {
            bad(
                name,
                "line 2: the column names `run,x0_1,...` are missing".into(),
            )
        })?;
    let mut rows = Vec::new();
    for (n, line) in lines.enumerate() {
        // As `sweep` writes it (`parse` alone would take `+3` and `03`).
        let cell = line.split(',').next().unwrap_or_default();
        let run = cell
            .parse::<usize>()
            .ok()
            .filter(|r| r.to_string() == cell)
            .ok_or_else(|| {
                bad(
                    name,
                    format!("line {}: no run index: {:?}", n + 3, echo_text(cell)),
                )
            })?;
        rows.push((run, line, n + 3));
    }
    rows.sort_by_key(|r| r.0);
    let (k, m) = id.shard;
    let want = shard_range(id.runs, k, m);
    let holds = format!(
        "shard {k}/{m} of {} runs holds runs {}..{}",
        id.runs, want.start, want.end
    );
    for (i, &(run, _, line)) in rows.iter().enumerate() {
        if !want.contains(&run) {
            return Err(bad(
                name,
                format!("line {line}: run {run} is not in its shard: {holds}"),
            ));
        }
        if i > 0 && rows[i - 1].0 == run {
            let other = rows[i - 1].2;
            return Err(bad(
                name,
                format!("run {run} is there twice (lines {other} and {line})"),
            ));
        }
    }
    if rows.len() < want.len() {
        let missing = (want.start..)
            .zip(&rows)
            .find(|(i, r)| *i != r.0)
            .map_or(want.start + rows.len(), |(i, _)| i);
        return Err(bad(
            name,
            format!(
                "run {missing} is missing: {holds}, the file has {} of them (cut short, or \
                 written by an interrupted sweep)",
                rows.len()
            ),
        ));
    }
    Ok(Part {
        name,
        id,
        columns,
        rows,
    })
}

/// `Err` naming `part` when it is not a shard of the same sweep as `first`.
fn same_sweep(first: &Part, part: &Part) -> Result<(), Error> {
    let (a, b) = (&first.id, &part.id);
    let differs = |what: &str, mine: String, theirs: String| {
        Err(bad(
            part.name,
            format!(
                "its {what} is {mine}, {}'s is {theirs}: the files are not shards of one sweep",
                first.name
            ),
        ))
    };
    let shard = |id: &SweepId| format!("{}/{}", id.shard.0, id.shard.1);
    if a.spec != b.spec {
        return differs("spec", b.spec.clone(), a.spec.clone());
    }
    if a.seed != b.seed {
        return differs("seed", b.seed.to_string(), a.seed.to_string());
    }
    if a.runs != b.runs {
        return differs("runs", b.runs.to_string(), a.runs.to_string());
    }
    if a.shard.1 != b.shard.1 {
        return differs("shard", shard(b), shard(a));
    }
    if a.shard.0 == b.shard.0 {
        return Err(bad(
            part.name,
            format!("shard {} is given twice (also {})", shard(b), first.name),
        ));
    }
    if first.columns != part.columns {
        let mine: Vec<&str> = part.columns.split(',').collect();
        let theirs: Vec<&str> = first.columns.split(',').collect();
        // Found: the texts differ, so a column does (or one list is longer).
        let i = (0..).find(|&i| mine.get(i) != theirs.get(i)).unwrap_or(0);
        let cell = |c: Option<&&str>| c.map_or("none".into(), |c| format!("{:?}", echo_text(c)));
        return differs(
            &format!("column {}", i + 1),
            cell(mine.get(i)),
            cell(theirs.get(i)),
        );
    }
    Ok(())
}

/// Merges the CSV files `parts` (`(name, contents)`, any order) written by the shards of one
/// sweep. Refused (an [`Error::Parse`] naming the file and the problem): a file that is not a
/// sweep CSV of [`FORMAT`], identities or columns that differ from the first file's, a shard
/// given twice or missing, a file that does not hold exactly its shard's runs (a row cut or
/// missing, a run twice or out of the shard), and a row that `sweep` cannot have written
/// (a non-finite value, indices in a diverged run, a wrong column count).
pub fn merge(parts: &[(String, String)]) -> Result<Merged, Error> {
    let mut read: Vec<Part> = Vec::with_capacity(parts.len());
    for (name, text) in parts {
        let part = read_part(name, text)?;
        for earlier in &read {
            same_sweep(earlier, &part)?;
        }
        read.push(part);
    }
    // Each of the (distinct) files holds its shard whole, so the sweep is whole iff all M
    // shards are there; the first absent K is among the first `files + 1`.
    read.sort_by_key(|p| p.id.shard.0);
    let Some(first) = read.first() else {
        return Err(bad("merge", "no CSV files given".into()));
    };
    let (runs, m) = (first.id.runs, first.id.shard.1);
    let absent = (read.iter().zip(1..))
        .find(|(p, k)| p.id.shard.0 != *k)
        .map(|(_, k)| k)
        .or_else(|| (read.len() < m).then_some(read.len() + 1));
    if let Some(k) = absent {
        let r = shard_range(runs, k, m);
        return Err(bad(
            "merge",
            format!(
                "shard {k}/{m} (runs {}..{} of {runs}) is missing: no file given holds it",
                r.start, r.end
            ),
        ));
    }
    let columns = first.columns;
    let layout = Layout::of(columns).ok_or_else(|| {
        bad(
            first.name,
            format!(
                "line 2: not the columns of a sweep CSV: {:?}",
                echo_text(columns)
            ),
        )
    })?;
    let id = SweepId {
        shard: (1, 1),
        ..first.id.clone()
    };
    let mut csv = format!("{}\n{columns}\n", id.line());
    let mut results = Vec::with_capacity(read.iter().map(|p| p.rows.len()).sum());
    for part in &read {
        for &(run, line, n) in &part.rows {
            let r = layout
                .parse_row(run, line)
                .map_err(|m| bad(part.name, format!("line {n} (run {run}): {m}")))?;
            results.push(r);
            csv.push_str(line);
            csv.push('\n');
        }
    }
    Ok(Merged { csv, runs: results })
}

/// The columns of a sweep CSV: how many `x0_i`, whether the periods are there.
struct Layout {
    /// State dimension.
    nx: usize,
    /// `h_min,h_max` present (`[sweep] dt_jitter`).
    jittered: bool,
    /// The column names.
    names: Vec<String>,
}

impl Layout {
    /// The layout whose column names [`crate::sweep::columns`] writes as `header`, if any.
    fn of(header: &str) -> Option<Layout> {
        let nx = header.split(',').filter(|c| c.starts_with("x0_")).count();
        let jittered = header.contains(crate::sweep::PERIOD_COLUMNS);
        (crate::sweep::columns(nx, jittered) == header).then(|| Layout {
            nx,
            jittered,
            names: header.split(',').map(String::from).collect(),
        })
    }

    /// Row `run` of [`crate::sweep::to_csv`] back to a [`RunResult`]; `Err` for a row that
    /// `sweep` cannot have written, naming the column.
    fn parse_row(&self, run: usize, line: &str) -> Result<RunResult, String> {
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != self.names.len() {
            return Err(format!(
                "{} columns, expected {}",
                cells.len(),
                self.names.len()
            ));
        }
        let at = |name: &str| self.names.iter().position(|n| n == name).unwrap_or(0);
        let diverged = match cells[at("diverged")] {
            "true" => true,
            "false" => false,
            s => {
                return Err(format!(
                    "diverged must be true or false, got {:?}",
                    echo_text(s)
                ))
            }
        };
        // A finite number, or `None` for an empty cell.
        let opt = |i: usize| -> Result<Option<f64>, String> {
            let c = cells[i];
            if c.is_empty() {
                return Ok(None);
            }
            let v: f64 = c
                .parse()
                .map_err(|_| format!("{}: not a number: {:?}", self.names[i], echo_text(c)))?;
            if !v.is_finite() {
                let why = if diverged {
                    ""
                } else {
                    " in a run that did not diverge (diverged = false)"
                };
                return Err(format!("{}: {c} is not finite{why}", self.names[i]));
            }
            Ok(Some(v))
        };
        let num = |i: usize| opt(i)?.ok_or_else(|| format!("{}: empty", self.names[i]));
        let first_metric = at("J_x");
        let metrics = if diverged {
            if let Some(i) = (first_metric..cells.len()).find(|&i| !cells[i].is_empty()) {
                return Err(format!(
                    "{} is set in a diverged run (diverged = true)",
                    self.names[i]
                ));
            }
            None
        } else {
            let m = |k: usize| num(first_metric + k);
            Some(Metrics {
                j_x: m(0)?,
                j_u: m(1)?,
                j_e: m(2)?,
                sum_x: m(3)?,
                sum_u: m(4)?,
                sum_e: m(5)?,
                peak_u: m(6)?,
                convergence_time: opt(first_metric + 7)?,
                tol: 0.0,
                samples: 0,
            })
        };
        let periods = if self.jittered {
            let (lo, hi) = (opt(at("h_min"))?, opt(at("h_max"))?);
            if diverged && (lo.is_some() || hi.is_some()) {
                return Err("h_min, h_max are set in a diverged run (diverged = true)".into());
            }
            lo.zip(hi)
        } else {
            None
        };
        let seed = cells[at("noise_seed")];
        let noise_seed = match seed {
            "" => None,
            s => Some(
                s.parse()
                    .map_err(|_| format!("noise_seed: not a whole number: {:?}", echo_text(s)))?,
            ),
        };
        Ok(RunResult {
            index: run,
            x0: (1..=self.nx).map(num).collect::<Result<_, _>>()?,
            uncertainty: opt(at("uncertainty"))?,
            noise_seed,
            metrics,
            periods,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::to_csv;

    /// Run `i` of a made-up sweep (run 4 diverged), with `tol` and `samples` 0 as a merge
    /// reads them back.
    fn result(i: usize) -> RunResult {
        let x = i as f64;
        RunResult {
            index: i,
            x0: vec![0.5 + x, -1.25],
            uncertainty: Some(1.0 + x / 64.0),
            noise_seed: Some(1000 + i as u64),
            metrics: (i != 4).then(|| Metrics {
                j_x: 1.5 * x,
                j_u: 2.0,
                j_e: 0.25,
                sum_x: x,
                sum_u: 3.0,
                sum_e: 4.0,
                peak_u: 5.0,
                convergence_time: (i % 3 != 0).then_some(0.125),
                tol: 0.0,
                samples: 0,
            }),
            periods: None,
        }
    }

    /// The CSV of shard `k/m` of a 9-run sweep with seed 5 of the spec `b"spec"`.
    fn part(k: usize, m: usize) -> (String, String) {
        let id = SweepId::new(b"spec", 5, 9, (k, m));
        let runs: Vec<RunResult> = shard_range(9, k, m).map(result).collect();
        (format!("part{k}.csv"), to_csv(&runs, 2, false, &id))
    }

    /// The message of merging `parts`, which must be refused.
    fn refusal(parts: &[(String, String)]) -> String {
        merge(parts).unwrap_err().to_string()
    }

    #[test]
    fn merged_parts_are_the_unsharded_csv_and_its_runs() {
        let whole = to_csv(
            &(0..9).map(result).collect::<Vec<_>>(),
            2,
            false,
            &SweepId::new(b"spec", 5, 9, (1, 1)),
        );
        let m = merge(&[part(3, 3), part(1, 3), part(2, 3)]).unwrap();
        assert_eq!(m.csv, whole);
        assert_eq!(m.runs, (0..9).map(result).collect::<Vec<_>>());
        // Empty shards (more shards than runs) are shards too.
        let many: Vec<_> = (1..=12).map(|k| part(k, 12)).collect();
        assert_eq!(merge(&many).unwrap().csv, whole);
        assert!(refusal(&many[1..]).contains("shard 1/12 (runs 0..0 of 9) is missing"));
    }

    #[test]
    fn a_part_must_hold_exactly_its_shards_runs() {
        let (name, text) = part(2, 3);
        // Runs 3, 4, 5; each edit below is something `sweep` cannot have written.
        let edited = |from: &str, to: &str| {
            assert!(text.contains(from), "{from}");
            let mut parts = vec![part(1, 3), (name.clone(), text.replacen(from, to, 1))];
            parts.push(part(3, 3));
            refusal(&parts)
        };
        let row3 = text.lines().nth(2).unwrap();
        let moved = row3.replacen('3', "7", 1);
        assert!(edited(row3, &moved).contains("part2.csv: line 3: run 7 is not in its shard"));
        let twice = text.lines().nth(3).unwrap().replacen('4', "3", 1);
        assert!(edited(text.lines().nth(3).unwrap(), &twice)
            .contains("part2.csv: run 3 is there twice (lines 3 and 4)"));
        // Run 4 diverged: its indices are empty, and must be.
        assert!(
            edited(",true,,", ",true,1,").contains("line 4 (run 4): J_x is set in a diverged run")
        );
        assert!(edited(",false,4.5,", ",false,inf,")
            .contains("line 3 (run 3): J_x: inf is not finite in a run that did not diverge"));
        assert!(edited(",false,4.5,", ",false,,").contains("J_x: empty"));
        assert!(edited(",false,4.5,", ",maybe,4.5,").contains("diverged must be true or false"));
        assert!(edited(",1003,", ",1003,1,").contains("15 columns, expected 14"));
        assert!(edited(",1003,", ",-3,").contains("noise_seed: not a whole number"));
        assert!(edited("\n3,", "\n03,").contains("line 3: no run index: \"03\""));
        let e = edited("run,x0_1,", "run,x0_0,");
        assert!(
            e.contains("its column 2 is \"x0_0\", part1.csv's is \"x0_1\""),
            "{e}"
        );
    }

    #[test]
    fn the_identity_line_is_read_strictly() {
        let id = SweepId::new(b"spec", u64::MAX, 9, (2, 3));
        assert_eq!(SweepId::parse(&id.line()), Ok(id.clone()));
        let line = id.line();
        let bad = |from: &str, to: &str| SweepId::parse(&line.replacen(from, to, 1)).unwrap_err();
        assert!(bad("format=1", "format=2").contains("format \"2\"; this version reads format 1"));
        assert!(bad("spec=sha256:", "spec=sha1:").contains("spec must be sha256:"));
        assert!(bad("runs=9", "runs=0").contains("runs must be >= 1"));
        assert!(bad("seed=", "seed=-").contains("seed must be a whole number"));
        assert!(bad("seed=", "seed=+").contains("seed must be a whole number"));
        assert!(bad("sweep ", "sweepx ").contains("not a sweep CSV of format 1"));
        assert!(bad("shard=2/3", "shard=4/3").contains("shard: expected K/M"));
        assert!(bad("shard=2/3", "shard=2/3 more=1").contains("not a sweep CSV of format 1"));
        assert!(bad(" seed", "  seed").contains("not a sweep CSV of format 1"));
        assert!(SweepId::parse("run,x0_1")
            .unwrap_err()
            .contains("not a sweep CSV"));
        // The spec digest is SHA-256 of the bytes: "abc" from FIPS 180-4, appendix B.1.
        assert_eq!(
            SweepId::new(b"abc", 0, 1, (1, 1)).spec,
            "sha256:ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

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
