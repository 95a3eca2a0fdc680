//! The Lyapunov certificates part of the document (present when certificates were searched).

use alloc::string::String;
use alloc::vec::Vec;
use serde::{Deserialize, Serialize};

/// What the solver said, for the report.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[serde(default)]
pub struct SolverOutcome {
    /// Clarabel's status (`Solved`, `PrimalInfeasible`, ...), or `not run`.
    pub status: String,
    /// Interior-point iterations.
    pub iterations: u32,
}

/// Result of the controller certificate search (Theorem 1's Lyapunov inequality).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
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
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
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

/// Result of the `theta` bound (an invariant-ellipsoid certificate, see the core's
/// `certificate::theta_bound`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ThetaBound {
    /// Exactly verified bound on `|E(t)|` (same units as `theta`), `None` without `sigma_S`
    /// or without a verified certificate.
    pub bound: Option<f64>,
    /// The bound per unit `sigma_S`: `sqrt(gamma)` (verified when `verified`).
    pub bound_per_sigma: Option<f64>,
    /// The `observer.sigma_S` used, if any.
    #[serde(rename = "sigma_S")]
    pub sigma_s: Option<f64>,
    /// The line-search value of `lambda` (1/s).
    pub lambda: Option<f64>,
    /// True when the ellipsoid certificate passed the exact re-check.
    pub verified: bool,
    /// `Some(theta > bound)` when `sigma_S` is given and the bound is verified.
    pub passes: Option<bool>,
    /// How the ellipsoid was found (Lyapunov equation or Clarabel SDP) and checked.
    pub method: String,
    /// Clarabel's answer at the chosen `lambda` (`not run` when the Lyapunov-equation
    /// ellipsoid was verified).
    pub solver: SolverOutcome,
    /// One line for the report.
    pub detail: String,
    /// The bounds for the sampled loop from the sampled observer certificate's ISS ball
    /// (docs/MATH.md section 12); absent in documents written before it existed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sampled: Option<SampledTheta>,
}

/// The sampled theta bound: from the sampled observer certificate's `P`, `r` (the saturated
/// phase's for a two-phase certificate) and the per-step increments
/// `|Delta_{k+1} - Delta_k| <= h (sigma_S + rate_bounds[p])`, bounds on `limsup` of the
/// estimation-error terms that drive the sampled sliding loop, computed in exact rational
/// arithmetic and rounded up (docs/MATH.md section 12, "The sampled theta bound").
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SampledTheta {
    /// Bound on `limsup |E_k|`, the term that moves the true sliding variable `sigma`, over
    /// the whole `rho_c` range (`None` without `sigma_S` or a verified certificate).
    #[serde(rename = "bound_E")]
    pub bound_e: Option<f64>,
    /// Bound on `limsup |Ehat_k|`, the output-injection term that moves the switching
    /// variable `sigmah` (with `g = L`).
    #[serde(rename = "bound_Ehat")]
    pub bound_ehat: Option<f64>,
    /// Bound on `limsup |sigma_k - sigmah_k|` (0 for `p = 1`, where `sigmah = y = sigma`).
    pub eta: Option<f64>,
    /// The time (s) from which the bounds' constants apply: `T_o` (the saturated gains `L`;
    /// the first sample at or after it), 0 for the fixed profile; `None` when not applicable.
    /// From there the excess over each bound decays geometrically, by `r` per step.
    pub after: Option<f64>,
    /// True when computed from a verified sampled certificate in exact arithmetic.
    pub verified: bool,
    /// One line for the report.
    pub detail: String,
}

/// The Lyapunov certificates (Lyapunov equation or Clarabel SDP, re-verified exactly; each
/// certificate's `method` says which).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CertificatesReport {
    /// Theorem 1 / Corollary 1 certificate for `A_t(rho)`.
    pub controller: ControllerCertificate,
    /// Remark 4 certificate for `A_o` and the largest certified decay rate.
    pub observer: ObserverCertificate,
    /// Invariant-ellipsoid bound behind `theta`.
    pub theta: ThetaBound,
    /// Sampled-data (explicit Euler) observer certificate over the whole gain schedule.
    pub sampled: SampledCertificate,
}

/// Result of the sampled observer certificate: one `P >= I` and `r < 1` with
/// `A_d^T P A_d <= r^2 P` for every `A_d = I + dt (A - g c^T)` whose gains `g` lie in a
/// polytope that provably contains the whole schedule (the Bernstein hull of the gain
/// polynomials on `[x_sat, 1]`, and `g = L`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SampledCertificate {
    /// `P` in the observer's error coordinates (row by row), `None` when none was verified.
    #[serde(rename = "P")]
    pub p: Option<Vec<Vec<f64>>>,
    /// Exactly verified contraction factor per step in the `P`-norm (`r < 1`).
    pub r: Option<f64>,
    /// The step the certificate is for (s).
    pub dt: f64,
    /// A step up to which a certificate was found and exactly verified there (from the
    /// generalized eigenvalues of a fixed `P`, shrunk and re-checked: a lower bound on the
    /// largest certifiable step, docs/MATH.md section 12); `None` when none was.
    pub dt_max: Option<f64>,
    /// Subintervals of `[x_sat, 1]` of the Bernstein enclosure.
    pub pieces: usize,
    /// Polytope vertices (gain vectors) the inequality was verified on.
    pub vertices: usize,
    /// True when the exact re-check at `dt` passed with `r < 1`.
    pub verified: bool,
    /// The saturated phase of a two-phase certificate (docs/MATH.md section 12), present when
    /// no common `P` was found for the gain curve and `L` together: then `P`, `r` are for the
    /// gain curve only, this phase for `g = L`, with the one-time factor at saturation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub saturated: Option<SaturatedPhase>,
    /// The a-priori round-off bound of the generated observer derived from `P` and `r`
    /// (docs/MATH.md section 12); absent when the certificate is not verified.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roundoff: Option<Roundoff>,
    /// How it was found and checked.
    pub method: String,
    /// Clarabel's answer for the reported `P`.
    pub solver: SolverOutcome,
    /// One line for the report.
    pub detail: String,
}

/// The saturated phase of a two-phase sampled certificate: `P_sat >= I` and `r_sat < 1` with
/// `A_L^T P_sat A_L <= r_sat^2 P_sat` for `A_L = I + dt (A - L c^T)`, and `P_sat <= kappa P`
/// (the gain curve's `P`), all exactly verified: `V = e^T P e` contracts by `r^2` per step on
/// the curve, `e^T P_sat e <= kappa e^T P e` at the switch, then contracts by `r_sat^2`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SaturatedPhase {
    /// `P_sat` in the observer's error coordinates (row by row).
    #[serde(rename = "P")]
    pub p: Vec<Vec<f64>>,
    /// Exactly verified contraction factor per step in the `P_sat`-norm (`< 1`).
    pub r: f64,
    /// `kappa` with `P_sat <= kappa P` exactly: `V` grows by at most this factor, once.
    pub jump: f64,
}

/// How far the generated observer's state can drift from the same recursion in exact
/// arithmetic, per unit of the run's magnitude `S = max_k max(|xih_k|_inf, |y_k|, |b0 u_k|)`:
/// `|xih_float - xih_exact|_inf <= K S` (a derived a-priori bound, not an exact re-check;
/// docs/MATH.md section 12 states the assumptions).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Roundoff {
    /// `K` for the generated `float = f32` code (unit round-off `2^-24`).
    #[serde(rename = "f32")]
    pub single: f64,
    /// `K` for the generated `f64` code (unit round-off `2^-53`).
    #[serde(rename = "f64")]
    pub double: f64,
    /// One line for the report: the formula and its assumptions.
    pub detail: String,
}
