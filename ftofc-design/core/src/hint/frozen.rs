//! The hint of the frozen-time Euler check (information): the largest observer pole scale (or
//! bandwidth) at this `dt`, and the largest `dt` for these gains, at which every frozen matrix
//! `I + dt (A - g(t) c^T)` has spectral radius below 1. Each is found by bisection on the
//! frozen-radius computation (34 small eigenvalue problems per period, cheap), rounded down to
//! three significant digits and decided again by the check's own computation.

use super::{boundary_below, last_passing, Observer};
use crate::discretize::check_euler_range;
use crate::rational::{from_decimal_f64, Q};

/// Whether every frozen matrix of the schedule `coeffs` (saturated gains `l`) has spectral
/// radius below 1 at each of `periods` (what the Euler discretization check decides).
fn contracts(coeffs: &[Vec<f64>], l: &[f64], t_o: f64, periods: &[f64]) -> bool {
    check_euler_range(coeffs, l, t_o, periods).is_ok_and(|d| d.stable())
}

impl Observer<'_> {
    /// Whether every frozen matrix with every observer pole times `s` contracts at `periods`.
    pub(super) fn frozen_contracts(&self, s: &Q, periods: &[f64]) -> bool {
        let g = self.scaled(s);
        contracts(&g.coeffs, &g.values, self.t_o_value, periods)
    }

    /// The largest pole scale `s < 1` (bisection) at which every frozen matrix contracts at
    /// `periods`; `None` when no `s` down to `2^-64` does. No sampled certificate exists above
    /// it (a contraction in a norm bounds the spectral radius of every vertex matrix).
    pub(super) fn frozen_scale_bound(&self, periods: &[f64]) -> Option<f64> {
        boundary_below(1.0, |s| {
            from_decimal_f64(s).is_some_and(|q| self.frozen_contracts(&q, periods))
        })
    }
}

/// The hint of a failing Euler discretization check (frozen-time, information): the largest
/// 3-digit bandwidth (or pole scale) at the spec's periods and the largest 3-digit `dt` (the
/// longest period, for a `dt_range`) for these gains at which every frozen matrix contracts.
pub(crate) fn euler_hint(
    obs: &Observer<'_>,
    l: &[f64],
    coeffs: &[Vec<f64>],
    periods: &[f64],
) -> String {
    let scale = obs
        .frozen_scale_bound(periods)
        .and_then(|est| obs.largest_scale(est, |s| obs.frozen_contracts(s, periods)))
        .map(|(_, change)| format!("{change} at this dt"));
    let longest = periods.iter().copied().fold(0.0, f64::max);
    let at = |h: f64| contracts(coeffs, l, obs.t_o_value, &[h]);
    let what = if periods.len() > 1 {
        "the longest period (dt_range's upper end)"
    } else {
        "dt"
    };
    let dt = boundary_below(longest, at)
        .and_then(|est| last_passing(est, at))
        .map(|h| format!("{what} <= {h:e} for these gains"));
    let change = match (scale, dt) {
        (Some(a), Some(b)) => format!("{a}, or {b}"),
        (Some(a), None) | (None, Some(a)) => a,
        (None, None) => {
            return "frozen-time, information: no observer pole scale and no dt down to 2^-64 times the present one makes every frozen matrix contract (a frozen A - g(t) c^T is not Hurwitz): change the observer polynomial or T".into();
        }
    };
    format!("frozen-time, information (the sampled observer certificate decides): every frozen matrix has spectral radius < 1 with {change}")
}
