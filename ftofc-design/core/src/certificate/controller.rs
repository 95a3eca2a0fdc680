//! The controller certificate (Theorem 1 / Corollary 1): `P >= I` with
//! `A_t(rho)^T P + P A_t(rho) <= -alpha I` at `rho = 0` and `rho = rho_max`.

use super::sdp;
use super::search::{method_name, search_for, Goal, METHOD_SDP};
use super::types::{CertOptions, ControllerCertificate};
use super::verify::{verify_reported, Ineq};
use crate::eig::{companion_matrix, to_rows, CompanionForm};

/// Searches a controller certificate for the sliding surface `a` (`p - 1` coefficients,
/// `a_1..a_{p-1}`) and the exact `rho_max = e / ((1 + e) T_c)` (1/s). The check is done at
/// `rho = 0` and at a rational upper bound of `rho_max`, which covers `[0, rho_max]`. The
/// Lyapunov-equation candidate is the solution at `rho_max`: with `P > 0` it also holds at
/// `rho = 0` (`A_t(0)^T P + P A_t(0) = -I - 2 rho_max P`). For `p = 2` the problem is `1 x 1`
/// and the candidate is the analytic `P = 1 / (2 (a_1 - rho_max))`, scaled.
///
/// ```
/// use ftofc_design_core::certificate::{controller_certificate, CertOptions};
/// // p = 2, a_1 = 1: A_t(rho) = rho - 1, certified for rho_max = 0.146
/// let c = controller_certificate(&[1.0], 0.146, &CertOptions::default());
/// assert!(c.verified && c.alpha.unwrap() > 0.0);
/// // p = 1: nothing to certify
/// assert!(controller_certificate(&[], 0.1, &CertOptions::default()).vacuous);
/// ```
pub fn controller_certificate(
    a: &[f64],
    rho_max: f64,
    opts: &CertOptions,
) -> ControllerCertificate {
    let d = a.len();
    if d == 0 {
        return ControllerCertificate {
            p: None,
            alpha: None,
            verified: true,
            vacuous: true,
            method: "none needed".into(),
            solver: sdp::not_run(None),
            detail: "p = 1: no reduced sliding motion, Theorem 1's inequality is vacuous".into(),
        };
    }
    if a.iter().any(|x| !x.is_finite()) || !rho_max.is_finite() || rho_max < 0.0 {
        return ControllerCertificate {
            p: None,
            alpha: None,
            verified: false,
            vacuous: false,
            method: METHOD_SDP.into(),
            solver: sdp::not_run(None),
            detail: "controller.a and rho_max must be finite, rho_max >= 0".into(),
        };
    }
    let ineqs = controller_ineqs(a, rho_max);
    let found = search_for(&ineqs, d, opts, Goal::MaxMargin);
    let detail = match (&found.margin, found.claimed) {
        (Some(m), _) => format!(
            "P >= I with A_t(rho)^T P + P A_t(rho) <= -alpha I, alpha = {:.4e}, on rho in [0, {:.6}] (exact check)",
            m,
            rho_max
        ),
        (None, true) => "solver claimed, not verified: the exact re-check failed".into(),
        (None, false) => format!("no certificate: solver status {}", found.solver.status),
    };
    ControllerCertificate {
        p: found
            .p
            .as_ref()
            .filter(|_| found.claimed)
            .map(|p| to_rows(p.as_ref())),
        alpha: found.margin,
        verified: found.margin.is_some(),
        vacuous: false,
        method: method_name(
            found.method,
            "A_t(rho_max)^T P + P A_t(rho_max)",
            opts,
            Goal::MaxMargin,
        ),
        solver: found.solver,
        detail,
    }
}

/// The Theorem 1 inequalities at both ends of the `rho` range:
/// `A_t(rho)^T P + P A_t(rho) = C^T P + P C + 2 rho P`, so `rho` enters as the shift `s = 2 rho`,
/// which the re-check rounds up to a rational (affine in `rho`, so the two ends cover the
/// range).
fn controller_ineqs(a: &[f64], rho_max: f64) -> [Ineq; 2] {
    let c = companion_matrix(a, CompanionForm::LastRow);
    [
        Ineq {
            a: c.clone(),
            s: 0.0,
        },
        Ineq {
            a: c,
            s: 2.0 * rho_max,
        },
    ]
}

/// Re-verifies a controller certificate from its reported numbers alone: exact check that
/// `P - I > 0` and `-(A_t(rho)^T P + P A_t(rho))` is positive definite at `rho = 0` and at a
/// rational upper bound of `rho_max`. Returns the verified `alpha` (`>= 0`), `None` if the
/// check fails or the shapes are wrong.
///
/// ```
/// use ftofc_design_core::certificate::verify_controller;
/// // a_1 = 1: A_t = rho - 1; P = 2 gives -(2 (rho - 1) 2) = 4 (1 - rho) > 0
/// assert!(verify_controller(&[vec![2.0]], &[1.0], 0.5).unwrap() > 1.99);
/// assert!(verify_controller(&[vec![0.5]], &[1.0], 0.5).is_none()); // P >= I fails
/// ```
#[cfg_attr(not(feature = "internals"), allow(dead_code))]
pub fn verify_controller(p: &[Vec<f64>], a: &[f64], rho_max: f64) -> Option<f64> {
    if p.len() != a.len() || a.is_empty() || !rho_max.is_finite() {
        return None;
    }
    verify_reported(p, &controller_ineqs(a, rho_max))
}
