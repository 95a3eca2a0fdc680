//! The hint of a failing sampled observer certificate (docs/MATH.md section 12): the certified
//! step `dt_max` for these gains, and the largest observer pole scale whose certificate verifies
//! at this `dt`.

use super::{decimal, down3, Observer};
use crate::certificate::{sampled_certificate, CertOptions};
use crate::rational::{from_decimal_f64, q_frac, Q};

/// Observer orders `k = p + m + 1` up to which [`sampled_hint`] bisects the pole scale with the
/// certificate itself (each try is one sampled-certificate search: about 2 ms at `k = 3`, over a
/// second at `k = 9`); above it the frozen-radius bound brackets the scale and at most
/// [`BRACKETED_TRIES`] certificate searches decide.
pub(crate) const SAMPLED_SCALE_MAX_ORDER: usize = 5;

/// The fractions of the frozen-time bound on the scale tried with the certificate for
/// `k > SAMPLED_SCALE_MAX_ORDER`, largest first (each rounded down to 3 digits).
const BRACKETED_TRIES: [f64; 3] = [0.9, 0.6, 0.3];

/// The hint of a failing sampled observer certificate: the largest step with a certificate
/// for these gains (`dt_max`), and the largest observer pole scale `s` (every pole times `s`,
/// `L_i -> s^i L_i`, the schedule re-derived) whose certificate verifies at this `dt`. For
/// `k <= SAMPLED_SCALE_MAX_ORDER`: `s = j/64`, bisection over `j` in `1..64`, each value decided
/// by the exactly re-checked certificate. Above, when some step has a certificate: the
/// frozen-time bound `s_f` (bisection on the frozen radius; no certificate exists above it) and
/// the certificate at the 3-digit values below `s_f` times [`BRACKETED_TRIES`], the first that
/// verifies reported (no search when no step has one: the schedule is the obstacle).
pub(crate) fn sampled_hint(obs: &Observer<'_>, dt: f64, dt_max: Option<f64>) -> String {
    let step = match dt_max {
        Some(h) => format!("dt <= {h:.4e} has a certificate with these gains"),
        None => "no step has a certificate with these gains".into(),
    };
    let certified = |s: &Q| {
        let g = obs.scaled(s);
        sampled_certificate(&g.coeffs, &g.values, dt, &CertOptions::default()).verified
    };
    if obs.k > SAMPLED_SCALE_MAX_ORDER {
        if dt_max.is_none() {
            // The schedule, not the step, is what has no common P: the certificate searches
            // (seconds each at this order) are not spent on pole scales.
            return format!("{step}: the gain schedule over [0, T_o] has no common P at any step; change the observer polynomial or T (pole scales are searched at k = {} only when some step has a certificate)", obs.k);
        }
        return format!("{step}; {}", bracketed(obs, dt, certified));
    }
    if !certified(&q_frac(1, 64)) {
        return format!("{step}; no observer pole scale s >= 1/64 has one at dt = {dt:e} either: change the observer polynomial or T");
    }
    let (mut lo, mut hi) = (1i64, 64i64);
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if certified(&q_frac(mid, 64)) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    format!(
        "{step}; at dt = {dt:e}, observer poles scaled by s = {lo}/64 = {:.4} (bandwidth times s) have one (then re-check Remark 4, which needs fast enough poles)",
        lo as f64 / 64.0
    )
}

/// The pole-scale part of the hint for `k > SAMPLED_SCALE_MAX_ORDER`: at most
/// [`BRACKETED_TRIES`] certificate searches below the frozen-time bound.
fn bracketed(obs: &Observer<'_>, dt: f64, certified: impl Fn(&Q) -> bool) -> String {
    let Some(bound) = obs.frozen_scale_bound(&[dt]) else {
        return format!("no observer pole scale makes every frozen matrix contract at dt = {dt:e}, so none has a certificate: change the observer polynomial or T");
    };
    let mut tried = Vec::new();
    for f in BRACKETED_TRIES {
        let (m, e) = down3(bound * f);
        let s = decimal(m, e);
        if tried.last() == Some(&s) {
            continue;
        }
        tried.push(s);
        if from_decimal_f64(s).is_some_and(|q| certified(&q)) {
            return format!(
                "at dt = {dt:e}, observer poles scaled by s = {s} (bandwidth times s) have one (frozen-time bound s < {bound:.4}; then re-check Remark 4, which needs fast enough poles)"
            );
        }
    }
    let tried: Vec<String> = tried.iter().map(|s| s.to_string()).collect();
    format!(
        "at dt = {dt:e}, none of the observer pole scales s = {} tried below the frozen-time bound s < {bound:.4} has one: change the observer polynomial or T",
        tried.join(", ")
    )
}
