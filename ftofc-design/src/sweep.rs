//! `ftofc-design sweep`: Monte Carlo runs of the generated closed loop around a spec's `[plant]`,
//! drawing initial states, model uncertainty and noise seeds from the `[sweep]` ranges, in
//! parallel (rayon), summarised by percentiles.
//!
//! Run `i` draws from its own stream `SplitMix64(splitmix64_at(seed, i))`, so results do not
//! depend on the thread count or scheduling.

use crate::output::write_atomic;
use crate::simulate::{plant_table, Overrides, Scenario};
use ftofc_design_core::error::EXIT_BAD_INPUT;
use ftofc_design_core::{Error, Spec};
use ftofc_runtime::sim::rng::{splitmix64_at, SplitMix64};
use ftofc_runtime::sim::Metrics;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::Path;

/// Options of one sweep.
#[derive(Clone, Debug)]
pub struct SweepOptions {
    /// Number of runs (>= 1).
    pub runs: usize,
    /// Master seed.
    pub seed: u64,
    /// Worker threads (`None`: rayon's default).
    pub threads: Option<usize>,
    /// Run gains that fail a design check.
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
    Ok(ov)
}

/// Runs the sweep (no output); results in run order.
pub fn run_sweep(
    spec: &Spec,
    opts: &SweepOptions,
    progress: &indicatif::ProgressBar,
) -> Result<Vec<RunResult>, Error> {
    let base = Scenario::new(spec, &Overrides::default())?;
    let mut base = base;
    base.config.record_every = usize::MAX;
    let work = || -> Result<Vec<RunResult>, Error> {
        (0..opts.runs)
            .into_par_iter()
            .map(|i| {
                let ov = draw(spec, opts.seed, i)?;
                let sc = Scenario::with_report(spec, base.report.clone(), &ov)?;
                let mut sc = sc;
                sc.config.record_every = usize::MAX;
                let metrics = match sc.run(&spec.origin) {
                    Ok(r) => Some(r.metrics),
                    Err(Error::Numeric { .. }) => None,
                    Err(e) => return Err(e),
                };
                progress.inc(1);
                Ok(RunResult {
                    index: i,
                    x0: sc.x0.clone(),
                    uncertainty: ov.uncertainty,
                    noise_seed: ov.noise_seed,
                    metrics,
                })
            })
            .collect()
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

/// Nearest-rank percentile `q` in [0, 1] of sorted `v` (non-empty).
pub fn percentile(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    let rank = ((q * n as f64).ceil() as usize).clamp(1, n);
    sorted[rank - 1]
}

/// The summary table: min, p5, p50, p95, max of each index.
pub fn summary(results: &[RunResult]) -> String {
    let ok: Vec<&Metrics> = results.iter().filter_map(|r| r.metrics.as_ref()).collect();
    let mut out = String::new();
    let diverged = results.len() - ok.len();
    let _ = writeln!(out, "{} runs, {} diverged", results.len(), diverged);
    if ok.is_empty() {
        return out;
    }
    let _ = writeln!(
        out,
        "{:<18} {:>12} {:>12} {:>12} {:>12} {:>12}",
        "index", "min", "p5", "p50", "p95", "max"
    );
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
    for (name, get) in rows {
        let mut v: Vec<f64> = ok.iter().filter_map(|m| get(m)).collect();
        if v.is_empty() {
            let _ = writeln!(out, "{name:<18} never reached");
            continue;
        }
        v.sort_by(f64::total_cmp);
        let _ = write!(out, "{name:<18}");
        for q in [0.0, 0.05, 0.5, 0.95, 1.0] {
            let _ = write!(out, " {:>12.5e}", percentile(&v, q));
        }
        if v.len() < ok.len() {
            let _ = write!(out, "   ({} runs never converged)", ok.len() - v.len());
        }
        out.push('\n');
    }
    out
}

/// CSV, one row per run.
pub fn to_csv(results: &[RunResult], nx: usize) -> String {
    let mut s = String::from("run");
    for i in 1..=nx {
        let _ = write!(s, ",x0_{i}");
    }
    s.push_str(
        ",uncertainty,noise_seed,diverged,J_x,J_u,J_e,sum_x,sum_u,sum_e,peak_u,convergence_time\n",
    );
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

/// The `sweep` subcommand; returns the exit code.
pub fn cmd_sweep(spec_path: &Path, opts: &SweepOptions, csv: Option<&Path>) -> u8 {
    let fail = |e: &Error| {
        eprintln!("error: {e}");
        e.exit_code()
    };
    let spec = match ftofc_design_core::load_spec(spec_path) {
        Ok(s) => s,
        Err(e) => return fail(&e),
    };
    let nx = match plant_table(&spec) {
        Ok(p) => p.x0.len(),
        Err(e) => return fail(&e),
    };
    if opts.threads == Some(0) || opts.runs == 0 {
        eprintln!("error: --runs and --threads must be >= 1");
        return EXIT_BAD_INPUT;
    }
    let report = match ftofc_design_core::design(&spec) {
        Ok(r) => r,
        Err(e) => return fail(&e),
    };
    if let Err(code) = crate::cli::gate_invalid(&report, &spec.origin, opts.allow_invalid) {
        return code;
    }
    let bar = if std::io::stderr().is_terminal() {
        let b = indicatif::ProgressBar::new(opts.runs as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} runs {elapsed_precise} eta {eta}",
        ) {
            b.set_style(style);
        }
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let results = match run_sweep(&spec, opts, &bar) {
        Ok(r) => r,
        Err(e) => {
            bar.abandon();
            return fail(&e);
        }
    };
    bar.finish_and_clear();
    let randomised = match &spec.sweep {
        Some(sw) => format!(
            "x0 spread {:?}, uncertainty range {:?}",
            sw.x0_spread, sw.gain_range
        ),
        None => "no [sweep] table: only noise seeds vary".into(),
    };
    println!(
        "sweep of {} ({}): seed {}, {randomised}",
        spec.name, spec.origin, opts.seed
    );
    print!("{}", summary(&results));
    if let Some(path) = csv {
        if let Err(e) = write_atomic(path, to_csv(&results, nx).as_bytes()) {
            return fail(&e);
        }
        println!("wrote {}", path.display());
    }
    0
}
