//! The `ftofc-design tune` engine: a derivative-free global search (a Latin hypercube, then
//! [`cmaes`], separable CMA-ES with restarts, on log-scaled variables) over the values the spec's `[tune]` table varies, each
//! candidate being the input file with the values written in ([`edit`]), designed with every
//! check (certificates included, exactly re-verified) and, if valid, simulated as `simulate`
//! runs it (macro-generated code, the spec's plant, disturbance and noise).
//!
//! Objective: `sum_j weight_j * index_j` over `J_x`, `J_u`, `J_e`. With `tune.runs = 1` the
//! indices are the nominal run's (what `simulate BEST.toml` prints); with `runs = R > 1` they
//! are the mean over the sweep runs `0..R` of `--seed S` (what `sweep BEST.toml --runs R --seed S`
//! computes). Candidates are drawn in order from one seeded stream and evaluated in parallel
//! (rayon) but combined in order, so the result depends on the seed alone (not the threads).

mod cmaes;
mod edit;
mod pareto;

pub use pareto::{candidates_csv, front, pareto_csv, pareto_svg};

use crate::rng::{splitmix64_at, SplitMix64};
use crate::scenario::{Overrides, Scenario};
use crate::sweep::draw;
use ftofc_design_core::spec::tune::{TuneSpec, TuneVar};
use ftofc_design_core::{parse_spec, Error, Spec};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

/// The largest grid `TuneOptions::grid` evaluates.
pub const MAX_GRID: usize = 1_000_000;

/// Options of one tuning run.
#[derive(Clone, Debug)]
pub struct TuneOptions {
    /// Candidate evaluations in all (the start included), >= 1.
    pub budget: usize,
    /// Seed of the search (and of the sweep draws when `tune.runs > 1`).
    pub seed: u64,
    /// Worker threads (`None`: rayon's default).
    pub threads: Option<usize>,
    /// `Some(k)`: instead of the optimiser, evaluate the full grid of `k` log-spaced values per
    /// variable (`k^n` candidates after the start; `budget` is ignored) — the baseline the
    /// optimiser is measured against.
    pub grid: Option<usize>,
}

impl TuneOptions {
    /// The number of candidates a run with `n` varied variables evaluates.
    pub fn evaluations(&self, n: usize) -> usize {
        match self.grid {
            Some(k) => k
                .checked_pow(n as u32)
                .and_then(|g| g.checked_add(1))
                .unwrap_or(usize::MAX),
            None => self.budget.max(1),
        }
    }
}

/// The indices and objective of an accepted candidate.
#[derive(Clone, Debug, PartialEq)]
pub struct Score {
    /// `J_x`, `J_u`, `J_e` (means over the runs).
    pub indices: [f64; 3],
    /// `sum weight * index`.
    pub objective: f64,
}

/// One evaluated candidate.
#[derive(Clone, Debug)]
pub struct Candidate {
    /// Evaluation number (0: the spec's own values, clamped into the ranges).
    pub index: usize,
    /// Values of the varied variables, in `[tune].vary` order.
    pub values: Vec<f64>,
    /// `Ok`: every check passed and no run diverged; `Err`: why it was rejected (the failed
    /// check names, `diverged`, or `spec: FIELD` for a value the spec rules refuse).
    pub outcome: Result<Score, Vec<String>>,
    /// The candidate spec's text.
    pub text: String,
}

/// The result: every candidate in evaluation order, the start and the best.
#[derive(Clone, Debug)]
pub struct TuneResult {
    /// The varied variables.
    pub vars: Vec<TuneVar>,
    /// Every candidate, in evaluation order (those evaluated before a stop, see
    /// [`tune_until`]).
    pub candidates: Vec<Candidate>,
    /// Position in `candidates` of the best accepted candidate, if any.
    pub best: Option<usize>,
}

impl TuneResult {
    /// `(reason, count)` of the rejections, most frequent first (ties by name).
    pub fn rejections(&self) -> Vec<(String, usize)> {
        let mut m = std::collections::BTreeMap::<String, usize>::new();
        for c in &self.candidates {
            if let Err(reasons) = &c.outcome {
                for r in reasons {
                    *m.entry(r.clone()).or_default() += 1;
                }
            }
        }
        let mut v: Vec<_> = m.into_iter().collect();
        v.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
        v
    }
}

/// The tuning problem: the input text and its `[tune]` table.
struct Problem<'a> {
    template: edit::Template,
    origin: &'a str,
    tune: &'a TuneSpec,
    seed: u64,
}

impl Problem<'_> {
    /// Values of the unit-box point `z` (log scale), rounded to 6 significant digits.
    fn values(&self, z: &[f64]) -> Vec<f64> {
        self.tune
            .vary
            .iter()
            .zip(z)
            .map(|(v, &z)| edit::round6(v.lo * (v.hi / v.lo).powf(z)).clamp(v.lo, v.hi))
            .collect()
    }

    fn evaluate(&self, index: usize, values: Vec<f64>) -> Result<Candidate, Error> {
        let text = self.template.with(&self.tune.vary, &values);
        let outcome = match parse_spec(&text, self.origin) {
            Ok(spec) => self.score(&spec)?,
            Err(Error::Invalid { field, .. }) => Err(vec![format!("spec: {field}")]),
            Err(e) => return Err(e),
        };
        Ok(Candidate {
            index,
            values,
            outcome,
            text,
        })
    }

    /// Designs `spec` (every check) and simulates it; `Ok(Err(reasons))` for a rejection.
    fn score(&self, spec: &Spec) -> Result<Result<Score, Vec<String>>, Error> {
        let report = match ftofc_design_core::design(spec) {
            Ok(r) => r,
            Err(Error::Invalid { field, .. }) => return Ok(Err(vec![format!("spec: {field}")])),
            Err(Error::Numeric { .. }) => return Ok(Err(vec!["design: numeric failure".into()])),
            Err(e) => return Err(e),
        };
        if !report.valid {
            return Ok(Err(report
                .failed()
                .iter()
                .map(|c| c.name.clone())
                .collect()));
        }
        let runs = self.tune.runs;
        let mut sum = [0.0; 3];
        for i in 0..runs {
            let ov = if runs == 1 {
                Overrides::default()
            } else {
                draw(spec, self.seed, i)?
            };
            let mut sc = Scenario::with_report(spec, report.clone(), &ov)?;
            sc.config.record_every = usize::MAX;
            match sc.run(&spec.origin) {
                Ok(r) => {
                    for (s, v) in sum
                        .iter_mut()
                        .zip([r.metrics.j_x, r.metrics.j_u, r.metrics.j_e])
                    {
                        *s += v;
                    }
                }
                Err(Error::Numeric { .. }) => return Ok(Err(vec!["diverged".into()])),
                Err(e) => return Err(e),
            }
        }
        let indices = sum.map(|s| s / runs as f64);
        let objective = indices
            .iter()
            .zip(self.tune.weights)
            .map(|(j, w)| j * w)
            .sum();
        Ok(Ok(Score { indices, objective }))
    }

    /// The spec's own values as a unit-box point (clamped into the ranges).
    fn start(&self, spec: &Spec) -> Vec<f64> {
        use ftofc_design_core::spec::tune::TuneParam as P;
        use ftofc_design_core::spec::GainSource;
        let bw = |g: &GainSource| match g {
            GainSource::Bandwidth(b) => Some(b.value),
            _ => None,
        };
        self.tune
            .vary
            .iter()
            .map(|v| {
                let c = &spec.controller;
                let x = match v.param {
                    P::ObserverBandwidth => bw(&spec.observer.gains),
                    P::ControllerBandwidth => bw(&c.gains),
                    P::ObserverT => Some(spec.observer.t.value),
                    P::ControllerT => Some(c.t.value),
                    P::Theta => Some(c.theta.value),
                    P::K2 => Some(c.k2.value),
                    P::Phi => Some(c.phi.value),
                };
                // A value given otherwise (poles, coefficients) starts mid-range (log scale).
                // A single-point range (lo = hi) has no log scale: 0.
                let z = x.map_or(0.5, |x| (x / v.lo).ln() / (v.hi / v.lo).ln());
                if z.is_nan() {
                    0.0
                } else {
                    z.clamp(0.0, 1.0)
                }
            })
            .collect()
    }
}

/// Tunes the spec `text` (from `origin`), which must have a `[tune]` table; `progress` is
/// called once per evaluated candidate, from the worker threads.
pub fn tune(
    text: &str,
    origin: &str,
    opts: &TuneOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<TuneResult, Error> {
    tune_until(text, origin, opts, progress, &AtomicBool::new(false))
}

/// As [`tune`], stopping early once `cancel` is set (checked before each candidate, so a
/// candidate in progress finishes): the result then holds the candidates evaluated (fewer than
/// [`TuneOptions::evaluations`], in evaluation order; not a prefix, the workers split each
/// batch) and the best of those.
pub fn tune_until(
    text: &str,
    origin: &str,
    opts: &TuneOptions,
    progress: &(dyn Fn() + Sync),
    cancel: &AtomicBool,
) -> Result<TuneResult, Error> {
    let spec = parse_spec(text, origin)?;
    let Some(tune) = &spec.tune else {
        return Err(Error::Invalid {
            origin: origin.to_string(),
            field: "tune".into(),
            rule: "tuning needs a [tune] table (vary = { NAME = [lo, hi], ... }, weights, runs)"
                .into(),
        });
    };
    let problem = Problem {
        template: edit::Template::new(text, origin)?,
        origin,
        tune,
        seed: opts.seed,
    };
    let run = Run { progress, cancel };
    let work = || match opts.grid {
        Some(k) => grid(&problem, &spec, k, &run),
        None => search(&problem, &spec, opts.budget.max(1), opts.seed, &run),
    };
    let candidates = match opts.threads {
        None => work(),
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .map_err(|e| Error::Numeric {
                origin: origin.to_string(),
                what: format!("cannot start {t} worker threads: {e}"),
            })?
            .install(work),
    }?;
    let best = candidates
        .iter()
        .enumerate()
        .filter_map(|(i, c)| c.outcome.as_ref().ok().map(|s| (i, s.objective)))
        .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
        .map(|(i, _)| i);
    Ok(TuneResult {
        vars: tune.vary.clone(),
        candidates,
        best,
    })
}

/// What a search reports to and reads from its caller.
struct Run<'a> {
    /// Called once per evaluated candidate.
    progress: &'a (dyn Fn() + Sync),
    /// Set: evaluate no further candidate.
    cancel: &'a AtomicBool,
}

impl Run<'_> {
    fn stopped(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

/// Evaluates `zs` in parallel as candidates `first..`, in order (those evaluated before a stop
/// only).
fn batch(
    problem: &Problem,
    zs: &[Vec<f64>],
    first: usize,
    run: &Run,
) -> Result<Vec<Candidate>, Error> {
    let done: Vec<Option<Candidate>> = zs
        .par_iter()
        .enumerate()
        .map(|(k, z)| {
            if run.stopped() {
                return Ok(None);
            }
            let c = problem.evaluate(first + k, problem.values(z))?;
            (run.progress)();
            Ok(Some(c))
        })
        .collect::<Result<_, Error>>()?;
    Ok(done.into_iter().flatten().collect())
}

/// The grid baseline: the start, then every point of the `k`-per-variable log grid.
fn grid(problem: &Problem, spec: &Spec, k: usize, run: &Run) -> Result<Vec<Candidate>, Error> {
    let n = problem.tune.vary.len();
    let k = k.max(2);
    let total = k.checked_pow(n as u32).unwrap_or(usize::MAX);
    if total > MAX_GRID {
        return Err(Error::Invalid {
            origin: problem.origin.to_string(),
            field: "--grid".into(),
            rule: format!("{k}^{n} points exceed the limit of {MAX_GRID} evaluations"),
        });
    }
    let zs: Vec<Vec<f64>> = (0..total)
        .map(|mut j| {
            (0..n)
                .map(|_| {
                    let z = (j % k) as f64 / (k - 1) as f64;
                    j /= k;
                    z
                })
                .collect()
        })
        .collect();
    let mut all = batch(problem, &[problem.start(spec)], 0, run)?;
    all.extend(batch(problem, &zs, 1, run)?);
    Ok(all)
}

/// A Latin hypercube of `count` points in `[0, 1]^n` (each variable's range cut into `count`
/// strata, one point in each, the strata of the variables paired at random).
fn latin_hypercube(count: usize, n: usize, rng: &mut SplitMix64) -> Vec<Vec<f64>> {
    let mut cols: Vec<Vec<f64>> = (0..n)
        .map(|_| {
            let mut perm: Vec<usize> = (0..count).collect();
            for i in (1..count).rev() {
                perm.swap(i, (rng.next_u64() % (i as u64 + 1)) as usize);
            }
            perm.into_iter()
                .map(|j| (j as f64 + rng.uniform(0.0, 1.0)) / count as f64)
                .collect()
        })
        .collect();
    (0..count)
        .map(|i| cols.iter_mut().map(|c| c[i]).collect())
        .collect()
}

/// The objective of `c`, `None` when rejected.
fn objective(c: &Candidate) -> Option<f64> {
    c.outcome.as_ref().ok().map(|s| s.objective)
}

/// The search: the start and a Latin hypercube over the whole box (a fifth of the budget), then
/// CMA-ES from the best point so far, restarted there with a doubled population (IPOP) when its
/// step size has collapsed or it stopped improving, until the budget is spent.
fn search(
    problem: &Problem,
    spec: &Spec,
    budget: usize,
    seed: u64,
    run: &Run,
) -> Result<Vec<Candidate>, Error> {
    let n = problem.tune.vary.len();
    let mut rng = SplitMix64::new(seed ^ 0x5eed_1a75);
    let mut zs = vec![problem.start(spec)];
    zs.extend(latin_hypercube(
        (budget / 10).saturating_sub(1),
        n,
        &mut rng,
    ));
    let mut all = batch(problem, &zs, 0, run)?;
    let mut lambda = cmaes::SepCmaEs::default_lambda(n).max(6);
    let mut restart = 0u64;
    // After a stop `all` and `zs` no longer pair up: return what was evaluated.
    while all.len() < budget && !run.stopped() {
        let best = (0..all.len())
            .filter_map(|i| objective(&all[i]).map(|f| (i, f)))
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
            .map(|(i, _)| i);
        let center = zs[best.unwrap_or(0)].clone();
        let mut es = cmaes::SepCmaEs::new(center, 0.3, lambda, splitmix64_at(seed, restart));
        let (mut best_f, mut stale) = (f64::INFINITY, 0);
        while all.len() < budget && es.sigma() > 1e-3 && stale < 10 {
            let count = lambda.min(budget - all.len());
            let gen = es.ask(count);
            let done = batch(problem, &gen, all.len(), run)?;
            if run.stopped() {
                all.extend(done);
                return Ok(all);
            }
            let f: Vec<Option<f64>> = done.iter().map(objective).collect();
            let gen_best = f.iter().flatten().fold(f64::INFINITY, |a, &b| a.min(b));
            if gen_best < best_f * (1.0 - 1e-9) {
                (best_f, stale) = (gen_best, 0);
            } else {
                stale += 1;
            }
            es.tell(&gen, &f);
            zs.extend(gen);
            all.extend(done);
        }
        lambda *= 2;
        restart += 1;
    }
    Ok(all)
}
