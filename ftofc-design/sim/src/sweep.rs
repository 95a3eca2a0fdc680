//! The sweep engine (`ftofc-design sweep`): Monte Carlo runs of the generated closed loop around a spec's `[plant]`,
//! drawing initial states, model uncertainty and noise seeds from the `[sweep]` ranges, in
//! parallel (rayon), summarised by percentiles.
//!
//! Run `i` draws from its own stream `SplitMix64(splitmix64_at(seed, i))`, so results do not
//! depend on the thread count or scheduling.

use crate::rng::{splitmix64_at, SplitMix64};
use crate::scenario::{plant_table, Overrides, Scenario};
use crate::shard::SweepId;
use crate::Metrics;
use ftofc_design_core::{Error, Spec};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::sync::atomic::{AtomicBool, Ordering};

/// The largest number of runs a sweep accepts (`sweep --runs`): each run's result (about 200
/// bytes) is kept for the percentiles and the CSV, so 10^7 runs need about 2 GB.
pub const MAX_RUNS: usize = 10_000_000;

/// The largest number of worker threads accepted (`sweep --threads`, `tune --threads`): more
/// threads than this only cost memory and start-up (each run is CPU-bound), and a typo such as
/// `--threads 100000` would spawn that many.
pub const MAX_THREADS: usize = 1024;

/// Options of one sweep.
#[derive(Clone, Debug)]
pub struct SweepOptions {
    /// Number of runs (>= 1).
    pub runs: usize,
    /// Master seed.
    pub seed: u64,
    /// Worker threads (`None`: rayon's default).
    pub threads: Option<usize>,
    /// Run gains that fail a design check (the caller's gate; the engine runs what it gets).
    pub allow_invalid: bool,
}

/// One run's draw and result.
#[derive(Clone, Debug, PartialEq)]
pub struct RunResult {
    /// Run index.
    pub index: usize,
    /// Initial plant state used.
    pub x0: Vec<f64>,
    /// Uncertainty draw (chain: gain factor; manipulator: r), if randomised.
    pub uncertainty: Option<f64>,
    /// Noise seed, if the plant has noise.
    pub noise_seed: Option<u64>,
    /// Metrics of the run; `None` if it diverged.
    pub metrics: Option<Metrics>,
    /// `(min h_k, max h_k)` of the run's sample periods, with `[sweep] dt_jitter` (`None`
    /// without, or when the run diverged).
    pub periods: Option<(f64, f64)>,
}

/// The draws of run `index` (pure function of the spec, the master seed and the index).
pub fn draw(spec: &Spec, seed: u64, index: usize) -> Result<Overrides, Error> {
    let pl = plant_table(spec)?;
    let mut rng = SplitMix64::new(splitmix64_at(seed, index as u64));
    let mut ov = Overrides::default();
    if let Some(sw) = &spec.sweep {
        ov.x0 = Some(
            pl.x0
                .iter()
                .zip(&sw.x0_spread)
                .map(|(&x, &s)| {
                    if s > 0.0 {
                        rng.uniform(x - s, x + s)
                    } else {
                        x
                    }
                })
                .collect(),
        );
        ov.uncertainty = sw
            .gain_range
            .map(|(lo, hi)| if hi > lo { rng.uniform(lo, hi) } else { lo });
    }
    if pl.noise.is_some() {
        ov.noise_seed = Some(rng.next_u64());
    }
    // Drawn last, so the other draws are those of a sweep without jitter.
    if let Some((lo, hi)) = spec.sweep.as_ref().and_then(|sw| sw.dt_jitter) {
        ov.jitter = Some(crate::PeriodJitter {
            lo,
            hi,
            seed: rng.next_u64(),
        });
    }
    Ok(ov)
}

/// Runs the sweep (no output); results in run order. `progress` is called once after each
/// finished run, from the worker threads (the CLI advances its progress bar there; pass
/// `&|| {}` for none).
pub fn run_sweep(
    spec: &Spec,
    opts: &SweepOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<RunResult>, Error> {
    run_sweep_range(spec, opts, 0..opts.runs, progress, &AtomicBool::new(false))
}

/// As [`run_sweep`], for the runs `range` of the sweep only (a shard, see
/// [`crate::shard::shard_range`]): each run is the one the full sweep computes, since its draws
/// depend on the master seed and its index alone. Stops early once `cancel` is set (checked
/// before each run, so a run in progress finishes): the result then holds the runs that
/// completed, in run order (fewer than `range.len()`; not a prefix, the workers split the range).
pub fn run_sweep_range(
    spec: &Spec,
    opts: &SweepOptions,
    range: std::ops::Range<usize>,
    progress: &(dyn Fn() + Sync),
    cancel: &AtomicBool,
) -> Result<Vec<RunResult>, Error> {
    let base = Scenario::new(spec, &Overrides::default())?;
    let mut base = base;
    base.config.record_every = usize::MAX;
    let work = || -> Result<Vec<RunResult>, Error> {
        let done: Vec<Option<RunResult>> = range
            .clone()
            .into_par_iter()
            .map(|i| {
                if cancel.load(Ordering::Relaxed) {
                    return Ok(None);
                }
                let r = one_run(spec, &base, opts.seed, i)?;
                progress();
                Ok(Some(r))
            })
            .collect::<Result<_, Error>>()?;
        Ok(done.into_iter().flatten().collect())
    };
    match opts.threads {
        None => work(),
        Some(t) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .map_err(|e| Error::Numeric {
                    origin: spec.origin.clone(),
                    what: format!("cannot start {t} worker threads: {e}"),
                })?;
            pool.install(work)
        }
    }
}

/// Run `i` of a sweep around `base` (its design report reused).
fn one_run(spec: &Spec, base: &Scenario, seed: u64, i: usize) -> Result<RunResult, Error> {
    let ov = draw(spec, seed, i)?;
    let mut sc = Scenario::with_report(spec, base.report.clone(), &ov)?;
    sc.config.record_every = usize::MAX;
    let (metrics, periods) = match sc.run(&spec.origin) {
        Ok(r) => (Some(r.metrics), r.periods),
        Err(Error::Diverged { .. } | Error::Numeric { .. }) => (None, None),
        Err(e) => return Err(e),
    };
    Ok(RunResult {
        index: i,
        x0: sc.x0.clone(),
        uncertainty: ov.uncertainty,
        noise_seed: ov.noise_seed,
        metrics,
        periods,
    })
}

/// Nearest-rank percentile `q` in [0, 1] of sorted `v` (non-empty).
pub fn percentile(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    let rank = ((q * n as f64).ceil() as usize).clamp(1, n);
    sorted[rank - 1]
}

/// The percentiles of one index over the converged runs of a sweep.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct IndexPercentiles {
    /// The index's name as the summary table prints it (`J_x`, ..., `convergence t [s]`).
    pub name: &'static str,
    /// min, p5, p50, p95, max ([`percentile`]); `None` when no converged run has a value
    /// (an observer convergence time never reached).
    pub percentiles: Option<[f64; 5]>,
    /// Converged runs without a value (convergence time not reached).
    pub missing: usize,
}

/// What the summary table of a sweep says, as data ([`summary`] prints it).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SweepSummary {
    /// Runs in all.
    pub runs: usize,
    /// Runs that diverged.
    pub diverged: usize,
    /// `(min h_k, max h_k)` over the converged runs with `[sweep] dt_jitter`.
    pub periods: Option<(f64, f64)>,
    /// One entry per index (`J_x`, `J_u`, `J_e`, `sum_x`, `sum_u`, `sum_e`, `peak |u|`,
    /// `convergence t [s]`); empty when every run diverged.
    pub indices: Vec<IndexPercentiles>,
}

/// The percentiles `summary` prints: min, p5, p50, p95, max.
pub const SUMMARY_QUANTILES: [f64; 5] = [0.0, 0.05, 0.5, 0.95, 1.0];

/// The summary of `results` as data: min, p5, p50, p95, max of each index.
pub fn summary_data(results: &[RunResult]) -> SweepSummary {
    let ok: Vec<&Metrics> = results.iter().filter_map(|r| r.metrics.as_ref()).collect();
    let periods = results
        .iter()
        .filter_map(|r| r.periods)
        .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)));
    type Get = fn(&Metrics) -> Option<f64>;
    let rows: [(&str, Get); 8] = [
        ("J_x", |m| Some(m.j_x)),
        ("J_u", |m| Some(m.j_u)),
        ("J_e", |m| Some(m.j_e)),
        ("sum_x", |m| Some(m.sum_x)),
        ("sum_u", |m| Some(m.sum_u)),
        ("sum_e", |m| Some(m.sum_e)),
        ("peak |u|", |m| Some(m.peak_u)),
        ("convergence t [s]", |m| m.convergence_time),
    ];
    let indices = if ok.is_empty() {
        Vec::new()
    } else {
        rows.iter()
            .map(|&(name, get)| {
                let mut v: Vec<f64> = ok.iter().filter_map(|m| get(m)).collect();
                v.sort_by(f64::total_cmp);
                IndexPercentiles {
                    name,
                    percentiles: (!v.is_empty())
                        .then(|| SUMMARY_QUANTILES.map(|q| percentile(&v, q))),
                    missing: ok.len() - v.len(),
                }
            })
            .collect()
    };
    SweepSummary {
        runs: results.len(),
        diverged: results.len() - ok.len(),
        periods,
        indices,
    }
}

/// The summary table: min, p5, p50, p95, max of each index ([`summary_data`]).
pub fn summary(results: &[RunResult]) -> String {
    let s = summary_data(results);
    let mut out = String::new();
    let _ = writeln!(out, "{} runs, {} diverged", s.runs, s.diverged);
    if let Some((lo, hi)) = s.periods {
        let _ = writeln!(
            out,
            "sample periods h_k (dt_jitter) in [{lo:.6e}, {hi:.6e}] s over the converged runs"
        );
    }
    if s.indices.is_empty() {
        return out;
    }
    let _ = writeln!(
        out,
        "{:<18} {:>12} {:>12} {:>12} {:>12} {:>12}",
        "index", "min", "p5", "p50", "p95", "max"
    );
    for row in &s.indices {
        let name = row.name;
        let Some(values) = row.percentiles else {
            let _ = writeln!(out, "{name:<18} never reached");
            continue;
        };
        let _ = write!(out, "{name:<18}");
        for v in values {
            let _ = write!(out, " {v:>12.5e}");
        }
        if row.missing > 0 {
            let _ = write!(out, "   ({} runs never converged)", row.missing);
        }
        out.push('\n');
    }
    out
}

/// The CSV columns of a jittered sweep's `(min h_k, max h_k)`, after `noise_seed`.
pub(crate) const PERIOD_COLUMNS: &str = ",h_min,h_max";

/// The column names of a sweep CSV (its second line, no line end): `jittered` adds
/// [`PERIOD_COLUMNS`] after `noise_seed`.
pub fn columns(nx: usize, jittered: bool) -> String {
    let mut s = String::from("run");
    for i in 1..=nx {
        let _ = write!(s, ",x0_{i}");
    }
    s.push_str(",uncertainty,noise_seed");
    if jittered {
        s.push_str(PERIOD_COLUMNS);
    }
    s.push_str(",diverged,J_x,J_u,J_e,sum_x,sum_u,sum_e,peak_u,convergence_time");
    s
}

/// CSV, one row per run, after the identity line of `id` ([`crate::shard::SweepId`], which
/// `merge` checks) and the column names ([`columns`]); `jittered` (the spec declares
/// `[sweep] dt_jitter`) adds the columns `h_min,h_max` (the run's shortest and longest sample
/// period; empty if it diverged).
pub fn to_csv(results: &[RunResult], nx: usize, jittered: bool, id: &SweepId) -> String {
    let mut s = format!("{}\n{}\n", id.line(), columns(nx, jittered));
    for r in results {
        let _ = write!(s, "{}", r.index);
        for v in &r.x0 {
            let _ = write!(s, ",{v}");
        }
        let opt = |v: Option<String>| v.unwrap_or_default();
        let _ = write!(
            s,
            ",{},{}",
            opt(r.uncertainty.map(|v| v.to_string())),
            opt(r.noise_seed.map(|v| v.to_string()))
        );
        if jittered {
            let (lo, hi) = r.periods.unzip();
            let _ = write!(
                s,
                ",{},{}",
                opt(lo.map(|v| v.to_string())),
                opt(hi.map(|v| v.to_string()))
            );
        }
        match &r.metrics {
            Some(m) => {
                let _ = writeln!(
                    s,
                    ",false,{},{},{},{},{},{},{},{}",
                    m.j_x,
                    m.j_u,
                    m.j_e,
                    m.sum_x,
                    m.sum_u,
                    m.sum_e,
                    m.peak_u,
                    opt(m.convergence_time.map(|t| t.to_string()))
                );
            }
            None => s.push_str(",true,,,,,,,,\n"),
        }
    }
    s
}

/// What varies between the runs of a sweep of `spec`, or `None` when nothing does (no `[sweep]`
/// range is wider than a point and the plant has no noise): then every run is identical.
pub fn varied(spec: &Spec) -> Option<String> {
    let noise = spec.plant.as_ref().is_some_and(|p| p.noise.is_some());
    let mut parts = Vec::new();
    let mut varies = noise;
    if let Some(sw) = &spec.sweep {
        if sw.x0_spread.iter().any(|&s| s > 0.0) {
            parts.push(format!("x0 spread {:?}", sw.x0_spread));
            varies = true;
        }
        match sw.gain_range {
            Some((lo, hi)) if hi > lo => {
                parts.push(format!("uncertainty range [{lo}, {hi}]"));
                varies = true;
            }
            Some((lo, _)) => parts.push(format!("fixed uncertainty {lo}")),
            None => {}
        }
        if let Some((lo, hi)) = sw.dt_jitter {
            parts.push(format!("sample periods U[{lo:.4e}, {hi:.4e}]"));
            varies = true;
        }
    }
    if !varies {
        return None;
    }
    if noise {
        parts.push("noise seeds".into());
    }
    Some(parts.join(", "))
}
