//! The observer certificate (Remark 4): `P >= I` with `A_o^T P + P A_o + 2 beta P <= -eps I` at
//! `beta = beta_o`, and the largest `beta*` for which such a certificate is found.

use super::balance;
use super::exact::upper_f64;
use super::sdp;
use super::search::{decay_feasible, method_name, search, Goal, METHOD_SDP};
use super::types::{CertOptions, ObserverCertificate};
use super::verify::{verify_reported, Ineq};
use crate::eig::{companion_matrix, to_rows, CompanionForm};
use faer::Mat;

/// `A_o = [-L | I_p ; 0]` (first column `-L`, ones on the super-diagonal).
pub(crate) fn observer_companion(l: &[f64]) -> Mat<f64> {
    companion_matrix(l, CompanionForm::FirstColumn)
}

/// Upper end for the observer's decay-rate bisection: `-max Re eig(A_o)` (floating point).
pub(crate) fn decay_upper(a: &Mat<f64>) -> f64 {
    match a.eigenvalues() {
        Ok(ev) => -ev.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max),
        Err(_) => f64::NAN,
    }
}

/// Searches an observer certificate (Remark 4) for gains `L` (`p + 1` values) at decay rate
/// `beta_o` (1/s, the exact `(p + m + 1) e / ((1 + e) T_o)`), and bisects for the largest
/// certified `beta*`: the bisection steers by floating-point Lyapunov tests (a certificate
/// exists for `beta` iff `A_o + beta I` is Hurwitz; the test also bounds the condition of
/// `P_b` by `kappa`), and only its end point is searched as configured and verified exactly
/// (stepping back towards the last verified rate if that fails).
///
/// ```
/// use ftofc_design_core::certificate::{observer_certificate, CertOptions};
/// // poles -1, -2, -3: L = (6, 11, 6), certified for beta_o = 0.4 and beta* close to 1
/// let o = observer_certificate(&[6.0, 11.0, 6.0], 0.4, &CertOptions::default());
/// assert!(o.verified);
/// let bmax = o.beta_max.unwrap();
/// assert!(bmax > 0.9 && bmax < 1.0);
/// ```
pub fn observer_certificate(l: &[f64], beta_o: f64, opts: &CertOptions) -> ObserverCertificate {
    let n = l.len();
    let steps = opts.bisection_steps;
    let bisect = format!(
        "beta* by {steps}-step bisection on floating-point Lyapunov tests, exactly verified at its end"
    );
    if n == 0 || l.iter().any(|x| !x.is_finite()) || !beta_o.is_finite() || beta_o < 0.0 {
        return ObserverCertificate {
            p: None,
            beta: beta_o,
            beta_max: None,
            eps: None,
            verified: false,
            method: format!("{METHOD_SDP}; {bisect}"),
            solver: sdp::not_run(None),
            detail: "observer.L must be non-empty and finite, beta_o finite and >= 0".into(),
        };
    }
    let a = observer_companion(l);
    let beta_up = upper_f64(beta_o).unwrap_or(beta_o);
    let at = |beta: f64| search_at(&a, beta, opts);
    let found = at(beta_up);
    let k = balance::balance(&a);
    let ab = balance::apply(&a, &k);
    // The SDP (preconditioned by the Lyapunov solution) bounds the whitened P by kappa; the
    // Lyapunov candidate itself only needs to be accurate enough in floating point for the
    // exact re-check: kappa^2 bounds its condition.
    let cond_max = opts.p_bound * opts.p_bound;
    let feasible = |beta: f64| decay_feasible(&ab, beta, cond_max);
    let hi0 = decay_upper(&a);
    let lo0 = if found.margin.is_some() {
        Some(beta_up)
    } else if feasible(0.0) {
        Some(0.0)
    } else {
        None
    };
    let mut beta_max = None;
    if let Some(l0) = lo0 {
        let (mut lo, mut hi) = (l0, hi0);
        if hi.is_finite() && hi > lo {
            for _ in 0..steps {
                let mid = 0.5 * (lo + hi);
                if feasible(mid) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
        }
        // exact (and, with CertSearch::Sdp, Clarabel) only at the end point
        let mut cand = lo;
        for _ in 0..4 {
            if cand > l0 && at(cand).margin.is_some() {
                beta_max = Some(cand);
                break;
            }
            cand = l0 + 0.5 * (cand - l0);
        }
        if beta_max.is_none() && (found.margin.is_some() || at(l0).margin.is_some()) {
            beta_max = Some(l0);
        }
    }
    let detail = match (&found.margin, found.claimed) {
        (Some(m), _) => format!(
            "P >= I with A_o^T P + P A_o + 2 beta_o P <= -eps I, eps = {:.4e} (exact check); beta* >= {:.4} vs beta_o = {:.4}",
            m,
            beta_max.unwrap_or(0.0),
            beta_o
        ),
        (None, true) => "solver claimed, not verified: the exact re-check failed".into(),
        (None, false) => format!(
            "no certificate with I <= P <= {:e} I (balanced coordinates) at beta_o = {beta_o:.4}: solver status {}",
            opts.p_bound, found.solver.status
        ),
    };
    ObserverCertificate {
        p: found
            .p
            .as_ref()
            .filter(|_| found.claimed)
            .map(|p| to_rows(p.as_ref())),
        beta: beta_up,
        beta_max,
        eps: found.margin,
        verified: found.margin.is_some(),
        method: format!(
            "{}; {bisect}",
            method_name(
                found.method,
                "(A_o + beta_o I)^T P + P (A_o + beta_o I)",
                opts,
                Goal::Feasible,
            )
        ),
        solver: found.solver,
        detail,
    }
}

/// Re-verifies an observer certificate: exact check that `P - I > 0` and
/// `-(A_o^T P + P A_o + 2 beta P)` is positive definite (`beta` rounded up). Returns the
/// verified `eps`.
#[cfg_attr(not(feature = "internals"), allow(dead_code))]
pub fn verify_observer(p: &[Vec<f64>], l: &[f64], beta: f64) -> Option<f64> {
    if p.len() != l.len() || l.is_empty() || !beta.is_finite() {
        return None;
    }
    verify_reported(
        p,
        &[Ineq {
            a: observer_companion(l),
            s: 2.0 * beta,
        }],
    )
}

/// The search of [`observer_certificate`] at one decay rate `beta`.
fn search_at(a: &Mat<f64>, beta: f64, opts: &CertOptions) -> super::search::Found {
    search(
        &[Ineq {
            a: a.clone(),
            s: 2.0 * beta,
        }],
        a.nrows(),
        opts,
    )
}
