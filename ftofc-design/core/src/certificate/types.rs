//! The certificate result and option types: how a search is configured ([`CertOptions`],
//! [`CertSearch`]) and what it reports ([`ControllerCertificate`], [`ObserverCertificate`],
//! [`SolverOutcome`]).

use serde::Serialize;

/// How a certificate is searched; every certificate is re-verified exactly either way.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CertSearch {
    /// Observer and theta: a Lyapunov-equation candidate first; the Clarabel SDP when it fails
    /// the exact re-check or the floating-point test (which is also how an infeasible problem
    /// gets the solver's status). Controller: the SDP maximizing `alpha` (preconditioned by the
    /// Lyapunov solution), with the verified Lyapunov candidate as a fallback when the SDP's
    /// answer does not verify. The default.
    LyapunovFirst,
    /// The Clarabel SDP only (the observer's `beta*` bisection still uses floating-point
    /// Lyapunov tests; Clarabel and the exact re-check run at its end point).
    Sdp,
}

/// Tuning of the certificate search. The defaults suit well-separated stable poles, p = 1..8.
#[derive(Clone, Debug)]
pub struct CertOptions {
    /// Upper bound `kappa` on the SDP's `P` (`I <= P <= kappa I`, in balanced coordinates
    /// preconditioned by the Lyapunov solution when there is one); fixes the scale, since any
    /// positive multiple of a certificate is one. The `beta*` bisection accepts a Lyapunov
    /// solution `P_b` with `trace(P_b) trace(P_b^{-1}) <= kappa^2` (which implies
    /// `cond(P_b) <= kappa^2`).
    pub p_bound: f64,
    /// Smallest accepted margin `t_min` in balanced coordinates (below it: "no certificate").
    pub margin_min: f64,
    /// Bisection steps for the observer's largest decay rate `beta*` (floating-point tests;
    /// the end point is exactly verified).
    pub bisection_steps: usize,
    /// Lyapunov equation first, or the SDP only.
    pub search: CertSearch,
}

impl Default for CertOptions {
    fn default() -> Self {
        Self {
            p_bound: 1e6,
            margin_min: 1e-6,
            bisection_steps: 12,
            search: CertSearch::LyapunovFirst,
        }
    }
}

/// What the solver said, for the report.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct SolverOutcome {
    /// Clarabel's status (`Solved`, `PrimalInfeasible`, ...), or `not run`.
    pub status: String,
    /// Interior-point iterations.
    pub iterations: u32,
}

/// Result of the controller certificate search (Theorem 1's Lyapunov inequality).
#[derive(Clone, Debug, Serialize)]
pub struct ControllerCertificate {
    /// `P` in the original `omega` coordinates (row by row), `None` when none was found or
    /// when `p = 1`.
    #[serde(rename = "P")]
    pub p: Option<Vec<Vec<f64>>>,
    /// Exactly verified `alpha`: `A_t(rho)^T P + P A_t(rho) + alpha I` is negative definite at
    /// both ends of `[0, rho_max]` (so on all of it). `None` when there is nothing to certify.
    pub alpha: Option<f64>,
    /// True when the exact re-check passed (and for the vacuous `p = 1` case).
    pub verified: bool,
    /// True for `p = 1`: there is no reduced motion and nothing to certify.
    pub vacuous: bool,
    /// How it was found and checked (names the Lyapunov equation or the Clarabel SDP).
    pub method: String,
    /// Clarabel's answer (`not run` when the Lyapunov-equation candidate was verified).
    pub solver: SolverOutcome,
    /// One line for the report.
    pub detail: String,
}

/// Result of the observer certificate search (Remark 4).
#[derive(Clone, Debug, Serialize)]
pub struct ObserverCertificate {
    /// `P` for `A_o` (row by row), `None` when no certificate was found.
    #[serde(rename = "P")]
    pub p: Option<Vec<Vec<f64>>>,
    /// The decay rate certified: a rational upper bound of `beta_o` (so it covers `beta_o`).
    pub beta: f64,
    /// The largest decay rate `beta*` for which a certificate was found and exactly verified
    /// (bisection); `None` when not even `beta = 0` has one. The margin is `beta* - beta_o`.
    pub beta_max: Option<f64>,
    /// Exactly verified `eps` in `A_o^T P + P A_o + 2 beta P <= -eps I`.
    pub eps: Option<f64>,
    /// True when the exact re-check at `beta` passed.
    pub verified: bool,
    /// How it was found and checked (names the Lyapunov equation or the Clarabel SDP).
    pub method: String,
    /// Clarabel's answer at `beta` (`not run` when the Lyapunov-equation candidate was
    /// verified).
    pub solver: SolverOutcome,
    /// One line for the report.
    pub detail: String,
}
