//! `[tune]`: what `ftofc-design tune` varies and minimises (the table's raw mirror, its
//! validated form and the rules between them).
//!
//! ```toml
//! [tune]
//! vary = { observer_bandwidth = [0.5, 80.0], theta = [0.5, 30.0] }  # log-scaled ranges
//! weights = { J_x = 1.0, J_u = 0.0001 }   # objective = sum of weight * index (J_x, J_u, J_e)
//! runs = 1                                 # Monte Carlo draws per candidate (default 1)
//! ```

use super::types::MAX_GAIN;
use super::validate::Ctx;
use crate::error::{echo_num, Error, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Largest `tune.runs`.
pub const MAX_TUNE_RUNS: i64 = 10_000;

/// A spec value `tune` may vary: the vocabulary of `tune.vary`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum TuneParam {
    /// `observer.bandwidth` (replaces `observer.L` / `observer.poles`).
    ObserverBandwidth,
    /// `controller.bandwidth` (replaces `controller.a` / `controller.poles`).
    ControllerBandwidth,
    /// `observer.T`.
    ObserverT,
    /// `controller.T`.
    ControllerT,
    /// `controller.theta`.
    Theta,
    /// `controller.k2`.
    K2,
    /// `controller.phi`.
    Phi,
}

impl TuneParam {
    /// Every variable, in the order candidates list them.
    pub const ALL: [TuneParam; 7] = [
        TuneParam::ObserverBandwidth,
        TuneParam::ControllerBandwidth,
        TuneParam::ObserverT,
        TuneParam::ControllerT,
        TuneParam::Theta,
        TuneParam::K2,
        TuneParam::Phi,
    ];

    /// `(name in tune.vary, spec table, key in it, keys the value replaces)`.
    fn row(
        self,
    ) -> (
        &'static str,
        &'static str,
        &'static str,
        &'static [&'static str],
    ) {
        match self {
            TuneParam::ObserverBandwidth => (
                "observer_bandwidth",
                "observer",
                "bandwidth",
                &["L", "poles"],
            ),
            TuneParam::ControllerBandwidth => (
                "controller_bandwidth",
                "controller",
                "bandwidth",
                &["a", "poles"],
            ),
            TuneParam::ObserverT => ("observer_T", "observer", "T", &[]),
            TuneParam::ControllerT => ("controller_T", "controller", "T", &[]),
            TuneParam::Theta => ("theta", "controller", "theta", &[]),
            TuneParam::K2 => ("k2", "controller", "k2", &[]),
            TuneParam::Phi => ("phi", "controller", "phi", &[]),
        }
    }

    /// The name in `tune.vary`.
    pub fn name(self) -> &'static str {
        self.row().0
    }

    /// The spec table and key the value is written to.
    pub fn key(self) -> (&'static str, &'static str) {
        let (_, table, key, _) = self.row();
        (table, key)
    }

    /// Keys of the same table that the value replaces (removed when it is written).
    pub fn replaces(self) -> &'static [&'static str] {
        self.row().3
    }

    /// Checks `v` against every rule of the spec field the variable sets, in a spec sampled with
    /// `dt` (and `dt_range`'s upper end `dt_max`): the same rules as the table's validation,
    /// so that a range end no candidate could take is refused before the search. `Err` names
    /// the spec field.
    fn check(self, cx: &Ctx, v: f64, (dt, dt_max): (f64, Option<f64>)) -> Result<()> {
        let (table, key) = self.key();
        let field = format!("{table}.{key}");
        match self {
            TuneParam::ObserverBandwidth | TuneParam::ControllerBandwidth => {
                cx.bandwidth(&field, v).map(drop)
            }
            TuneParam::ObserverT | TuneParam::ControllerT => {
                super::validate::time_constant_for(cx, &field, v, dt, dt_max)
            }
            TuneParam::Theta | TuneParam::K2 => cx.gain(&field, v).map(drop),
            TuneParam::Phi => cx.phi(&field, v).map(drop),
        }
    }

    /// The variable called `name` in `tune.vary`, if any.
    pub fn from_name(name: &str) -> Option<TuneParam> {
        TuneParam::ALL.into_iter().find(|p| p.name() == name)
    }
}

/// One varied value and its range (`0 < lo <= hi`; searched on a log scale).
#[derive(Clone, Debug, PartialEq)]
pub struct TuneVar {
    /// What is varied.
    pub param: TuneParam,
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

/// The validated `[tune]` table.
#[derive(Clone, Debug, PartialEq)]
pub struct TuneSpec {
    /// Varied values, in [`TuneParam::ALL`] order.
    pub vary: Vec<TuneVar>,
    /// Weights of `J_x`, `J_u`, `J_e` in the objective.
    pub weights: [f64; 3],
    /// Monte Carlo draws per candidate (1: the nominal `simulate` run).
    pub runs: usize,
}

/// The names of the indices the weights apply to, in [`TuneSpec::weights`] order.
pub const TUNE_INDICES: [&str; 3] = ["J_x", "J_u", "J_e"];

/// `[tune]` as written.
#[derive(Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawTune {
    vary: BTreeMap<String, Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    weights: Option<BTreeMap<String, f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    runs: Option<i64>,
}

/// Validates `[tune]`; `has_plant` says whether the spec has the `[plant]` it simulates,
/// `periods` are its `dt` and `dt_range`'s upper end (the rules of a varied `T`).
pub(super) fn validate(
    cx: &Ctx,
    raw: RawTune,
    has_plant: bool,
    periods: (f64, Option<f64>),
) -> Result<TuneSpec> {
    if !has_plant {
        return cx.err("tune", "needs a [plant] table to simulate the candidates");
    }
    if raw.vary.is_empty() {
        return cx.err("tune.vary", "must name at least one variable to vary");
    }
    let known = || TuneParam::ALL.map(TuneParam::name).join(", ");
    let mut vary = Vec::new();
    for (name, range) in &raw.vary {
        let field = format!("tune.vary.{name}");
        let Some(param) = TuneParam::from_name(name) else {
            return cx.err(field, format!("unknown variable; known: {}", known()));
        };
        match range[..] {
            [lo, hi] if lo > 0.0 && lo <= hi && hi <= MAX_GAIN => {
                for (end, v) in [("lo", lo), ("hi", hi)] {
                    match param.check(cx, v, periods) {
                        Ok(()) => {}
                        Err(Error::Invalid { field: of, rule, .. }) => {
                            let rule = format!("{end} = {} breaks the rule of {of}: {rule}", echo_num(v));
                            return cx.err(field, rule);
                        }
                        Err(e) => return Err(e),
                    }
                }
                vary.push(TuneVar { param, lo, hi })
            }
            _ => {
                return cx.err(
                    field,
                    format!("must be [lo, hi] with 0 < lo <= hi <= {MAX_GAIN:e} (a log-scaled range), got {range:?}"),
                )
            }
        }
    }
    vary.sort_by_key(|v| v.param);
    let mut weights = [0.0; 3];
    match raw.weights {
        None => weights[0] = 1.0,
        Some(w) => {
            for (name, value) in w {
                let field = format!("tune.weights.{name}");
                let Some(i) = TUNE_INDICES.iter().position(|n| *n == name) else {
                    return cx.err(
                        field,
                        format!("unknown index; known: {}", TUNE_INDICES.join(", ")),
                    );
                };
                weights[i] = cx.non_negative(&field, value, MAX_GAIN)?.value;
            }
            if weights.iter().all(|&w| w == 0.0) {
                return cx.err("tune.weights", "at least one weight must be > 0");
            }
        }
    }
    let runs = raw.runs.unwrap_or(1);
    if !(1..=MAX_TUNE_RUNS).contains(&runs) {
        return cx.err(
            "tune.runs",
            format!("must be an integer in 1..={MAX_TUNE_RUNS}, got {runs}"),
        );
    }
    Ok(TuneSpec {
        vary,
        weights,
        runs: runs as usize,
    })
}
