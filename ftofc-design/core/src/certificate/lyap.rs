//! Controller (Theorem 1 / Corollary 1) and observer (Remark 4) Lyapunov certificates.
//!
//! Both are the same semidefinite program, solved in balanced coordinates
//! ([`super::balance`]): maximize `t` subject to `I <= P_b <= kappa I` and
//! `-(A_i^T P_b + P_b A_i + s_i P_b) - t I >= 0` for each matrix `A_i` (controller: the two ends
//! of `A_t(rho)`, `s = 0`; observer: `A_o`, `s = 2 beta`), with `t >= t_min` so that a problem
//! without a certificate is reported by Clarabel as infeasible. The answer is mapped back to
//! the original coordinates, scaled by a power of two so that `P >= I`, and re-verified exactly
//! ([`super::exact`]); the reported margin (`alpha`, `eps`) is the one the exact check proved.

use super::balance;
use super::exact::{rational, rational_upper, RatMat};
use super::sdp::{self, Block, LmiProblem};
use clarabel::solver::SolverStatus;
use num_rational::BigRational;
use serde::Serialize;

/// Tuning of the certificate search. The defaults suit well-separated stable poles, p = 1..8.
#[derive(Clone, Debug)]
pub struct CertOptions {
    /// Upper bound `kappa` on the balanced `P_b` (`I <= P_b <= kappa I`); fixes the scale,
    /// since any positive multiple of a certificate is one.
    pub p_bound: f64,
    /// Smallest accepted margin `t_min` in balanced coordinates (below it: "no certificate").
    pub margin_min: f64,
    /// Bisection steps for the observer's largest decay rate `beta*`.
    pub bisection_steps: usize,
}

impl Default for CertOptions {
    fn default() -> Self {
        Self {
            p_bound: 1e6,
            margin_min: 1e-6,
            bisection_steps: 6,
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
    /// How it was found and checked.
    pub method: String,
    /// Clarabel's answer.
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
    /// How it was found and checked.
    pub method: String,
    /// Clarabel's answer at `beta`.
    pub solver: SolverOutcome,
    /// One line for the report.
    pub detail: String,
}

/// `C_a`: ones on the super-diagonal, last row `(-a_1, ..., -a_{p-1})`; row-major, order
/// `a.len()`.
pub fn companion_controller(a: &[f64]) -> Vec<f64> {
    let d = a.len();
    let mut m = vec![0.0; d * d];
    for i in 0..d.saturating_sub(1) {
        m[i * d + i + 1] = 1.0;
    }
    for (j, aj) in a.iter().enumerate() {
        m[(d - 1) * d + j] = -aj;
    }
    m
}

/// `A_o = [-L | I_p ; 0]`: first column `-L`, ones on the super-diagonal; row-major, order
/// `l.len()`.
pub fn companion_observer(l: &[f64]) -> Vec<f64> {
    let n = l.len();
    let mut m = vec![0.0; n * n];
    for (i, li) in l.iter().enumerate() {
        m[i * n] = -li;
        if i + 1 < n {
            m[i * n + i + 1] = 1.0;
        }
    }
    m
}

/// One LMI `-(A^T P + P A + s P) - t I >= 0`, with `A` exact and `s` a rational upper bound
/// (applied to `P >= I`, a larger `s` only makes the inequality stronger).
pub(crate) struct Ineq {
    pub a: Vec<f64>,
    pub s: f64,
}

/// The outcome of one search.
pub(crate) struct Found {
    pub p: Option<RatMat>,
    pub margin: Option<BigRational>,
    pub claimed: bool,
    pub solver: SolverOutcome,
}

fn status_name(s: SolverStatus) -> String {
    format!("{s:?}")
}

fn mat_mul(a: &[f64], b: &[f64], n: usize) -> Vec<f64> {
    let mut c = vec![0.0; n * n];
    for i in 0..n {
        for k in 0..n {
            for j in 0..n {
                c[i * n + j] += a[i * n + k] * b[k * n + j];
            }
        }
    }
    c
}

fn transpose(a: &[f64], n: usize) -> Vec<f64> {
    (0..n * n).map(|k| a[(k % n) * n + k / n]).collect()
}

/// `-(A^T E + E A + s E)` for a basis matrix `E`.
fn lyap_term(a: &[f64], at: &[f64], e: &[f64], s: f64, n: usize) -> Vec<f64> {
    let x = mat_mul(at, e, n);
    let y = mat_mul(e, a, n);
    (0..n * n).map(|k| -(x[k] + y[k] + s * e[k])).collect()
}

fn identity(n: usize, scale: f64) -> Vec<f64> {
    let mut m = vec![0.0; n * n];
    for i in 0..n {
        m[i * n + i] = scale;
    }
    m
}

/// Smallest eigenvalue of a symmetric row-major matrix (floating point, for choosing what to
/// try verifying; never a decision by itself).
pub(crate) fn min_eig(m: &[f64], n: usize) -> f64 {
    let mat = faer::Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (m[i * n + j] + m[j * n + i]));
    match mat.self_adjoint_eigenvalues(faer::Side::Lower) {
        Ok(v) => v.first().copied().unwrap_or(f64::NAN),
        Err(_) => f64::NAN,
    }
}

/// Exact check of `P - I > 0` and `-(A_i^T P + P A_i + s_i P) - t I > 0` for each inequality,
/// returning the largest `t >= 0` among a few candidates that passes for all, or `None`.
pub(crate) fn verify(p: &RatMat, ineqs: &[Ineq]) -> Option<BigRational> {
    let n = p.n;
    if !p
        .add_scaled(&rational(-1.0)?, &RatMat::identity(n))
        .is_positive_definite()
    {
        return None;
    }
    let id = RatMat::identity(n);
    let mut best: Option<BigRational> = None;
    for q in ineqs {
        let a = RatMat::from_f64(&q.a, n)?;
        let s = rational_upper(q.s)?;
        let m = a
            .transpose()
            .mul(p)
            .add_scaled(&BigRational::from_integer(1.into()), &p.mul(&a));
        let m = m.add_scaled(&s, p).neg();
        let lam = min_eig(&m.to_f64(), n);
        let mut cands: Vec<f64> = if lam.is_finite() && lam > 0.0 {
            [1.0 - 1e-9, 1.0 - 1e-6, 1.0 - 1e-3, 0.5, 0.1, 1e-3]
                .iter()
                .map(|f| lam * f)
                .collect()
        } else {
            Vec::new()
        };
        cands.push(0.0);
        let mut ok = None;
        for t in cands {
            let tr = rational(t)?;
            let shifted = m.add_scaled(&(-tr.clone()), &id);
            if shifted.is_positive_definite() {
                ok = Some(tr);
                break;
            }
        }
        let t = ok?;
        best = Some(match best {
            Some(b) if b < t => b,
            _ => t,
        });
    }
    best
}

/// Solves the SDP of the module doc for the given inequalities (common order `n`), maps the
/// answer back and verifies it exactly.
pub(crate) fn search(ineqs: &[Ineq], n: usize, opts: &CertOptions) -> Found {
    // Balance on the first matrix; the others differ from it by multiples of I, which commute
    // with D (controller), or are the same matrix (observer).
    let k = balance::balance(&ineqs[0].a, n);
    let ns = sdp::sym_count(n);
    let tvar = ns;
    let basis: Vec<(usize, Vec<f64>)> = (0..n)
        .flat_map(|j| (0..=j).map(move |i| (i, j)))
        .map(|(i, j)| (sdp::sym_index(i, j), sdp::sym_basis(i, j, n)))
        .collect();
    let mut blocks = vec![
        Block {
            dim: n,
            f0: identity(n, -1.0),
            terms: basis.clone(),
        },
        Block {
            dim: n,
            f0: identity(n, opts.p_bound),
            terms: basis
                .iter()
                .map(|(v, e)| (*v, e.iter().map(|x| -x).collect()))
                .collect(),
        },
    ];
    for q in ineqs {
        let ab = balance::apply(&q.a, n, &k);
        let abt = transpose(&ab, n);
        let mut terms: Vec<(usize, Vec<f64>)> = basis
            .iter()
            .map(|(v, e)| (*v, lyap_term(&ab, &abt, e, q.s, n)))
            .collect();
        terms.push((tvar, identity(n, -1.0)));
        blocks.push(Block {
            dim: n,
            f0: vec![0.0; n * n],
            terms,
        });
    }
    let mut c = vec![0.0; ns + 1];
    c[tvar] = -1.0;
    let prob = LmiProblem {
        nvar: ns + 1,
        c,
        blocks,
        scalars: vec![(-opts.margin_min, vec![(tvar, 1.0)])],
    };
    let r = sdp::solve(&prob);
    let solver = SolverOutcome {
        status: status_name(r.status),
        iterations: r.iterations,
    };
    let claimed = matches!(r.status, SolverStatus::Solved | SolverStatus::AlmostSolved);
    if !claimed || r.x.iter().any(|x| !x.is_finite()) {
        return Found {
            p: None,
            margin: None,
            claimed: false,
            solver,
        };
    }
    let pb = sdp::sym_value(&r.x, n);
    let mut p = balance::unmap(&pb, n, &k);
    // Scale by a power of two so that P >= I with some room (exact in floating point).
    let lam = min_eig(&p, n);
    if lam.is_finite() && lam > 0.0 {
        let e = (1.0 / lam).log2().ceil() as i32 + 1;
        let f = 2f64.powi(e.clamp(-1000, 1000));
        p.iter_mut().for_each(|x| *x *= f);
    }
    for _ in 0..4 {
        let Some(pr) = RatMat::from_f64(&p, n) else {
            break;
        };
        if let Some(m) = verify(&pr, ineqs) {
            return Found {
                p: Some(pr),
                margin: Some(m),
                claimed: true,
                solver,
            };
        }
        // P - I may have failed only because the float eigenvalue was off: double and retry.
        p.iter_mut().for_each(|x| *x *= 2.0);
    }
    Found {
        p: RatMat::from_f64(&p, n),
        margin: None,
        claimed: true,
        solver,
    }
}

fn rows(p: &RatMat) -> Vec<Vec<f64>> {
    let v = p.to_f64();
    v.chunks(p.n).map(|r| r.to_vec()).collect()
}

fn to_f64(x: &BigRational) -> f64 {
    super::exact::ratio_to_f64(x)
}

const METHOD: &str = "Clarabel SDP in balanced coordinates (D = diag of powers of 2), mapped \
back exactly, re-verified by exact rational LDL^T";

/// Searches a controller certificate for the sliding surface `a` (`p - 1` coefficients,
/// `a_1..a_{p-1}`) and the exact `rho_max = e / ((1 + e) T_c)` (1/s). The check is done at
/// `rho = 0` and at a rational upper bound of `rho_max`, which covers `[0, rho_max]`.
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
            solver: SolverOutcome {
                status: "not run".into(),
                iterations: 0,
            },
            detail: "p = 1: no reduced sliding motion, Theorem 1's inequality is vacuous".into(),
        };
    }
    if a.iter().any(|x| !x.is_finite()) || !rho_max.is_finite() || rho_max < 0.0 {
        return ControllerCertificate {
            p: None,
            alpha: None,
            verified: false,
            vacuous: false,
            method: METHOD.into(),
            solver: SolverOutcome {
                status: "not run".into(),
                iterations: 0,
            },
            detail: "controller.a and rho_max must be finite, rho_max >= 0".into(),
        };
    }
    let ineqs = controller_ineqs(a, rho_max);
    let found = search(&ineqs, d, opts);
    let detail = match (&found.margin, found.claimed) {
        (Some(m), _) => format!(
            "P >= I with A_t(rho)^T P + P A_t(rho) <= -alpha I, alpha = {:.4e}, on rho in [0, {:.6}] (exact check)",
            to_f64(m),
            rho_max
        ),
        (None, true) => "solver claimed, not verified: the exact re-check failed".into(),
        (None, false) => format!("no certificate: solver status {}", found.solver.status),
    };
    ControllerCertificate {
        p: found.p.as_ref().filter(|_| found.claimed).map(rows),
        alpha: found.margin.as_ref().map(to_f64),
        verified: found.margin.is_some(),
        vacuous: false,
        method: METHOD.into(),
        solver: found.solver,
        detail,
    }
}

/// Upper end for the observer's decay-rate bisection: `-max Re eig(A_o)` (floating point).
fn decay_upper(a: &[f64], n: usize) -> f64 {
    let m = faer::Mat::<f64>::from_fn(n, n, |i, j| a[i * n + j]);
    match m.eigenvalues() {
        Ok(ev) => -ev.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max),
        Err(_) => f64::NAN,
    }
}

/// Searches an observer certificate (Remark 4) for gains `L` (`p + 1` values) at decay rate
/// `beta_o` (1/s, the exact `(p + m + 1) e / ((1 + e) T_o)`), and bisects for the largest
/// certified `beta*`.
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
    let method = format!("{METHOD}; beta* by {}-step bisection", opts.bisection_steps);
    if n == 0 || l.iter().any(|x| !x.is_finite()) || !beta_o.is_finite() || beta_o < 0.0 {
        return ObserverCertificate {
            p: None,
            beta: beta_o,
            beta_max: None,
            eps: None,
            verified: false,
            method,
            solver: SolverOutcome {
                status: "not run".into(),
                iterations: 0,
            },
            detail: "observer.L must be non-empty and finite, beta_o finite and >= 0".into(),
        };
    }
    let a = companion_observer(l);
    let beta_up = rational_upper(beta_o).map(|r| to_f64(&r)).unwrap_or(beta_o);
    let at = |beta: f64| {
        search(
            &[Ineq {
                a: a.clone(),
                s: 2.0 * beta,
            }],
            n,
            opts,
        )
    };
    let found = at(beta_up);
    // Bisection for beta*: lo always has a verified certificate (or is None).
    let hi0 = decay_upper(&a, n);
    let mut lo: Option<f64> = if found.margin.is_some() {
        Some(beta_up)
    } else if at(0.0).margin.is_some() {
        Some(0.0)
    } else {
        None
    };
    if let Some(l0) = lo {
        if hi0.is_finite() && hi0 > l0 {
            let (mut l, mut h) = (l0, hi0);
            for _ in 0..opts.bisection_steps {
                let mid = 0.5 * (l + h);
                if at(mid).margin.is_some() {
                    l = mid;
                } else {
                    h = mid;
                }
            }
            lo = Some(l);
        }
    }
    let detail = match (&found.margin, found.claimed) {
        (Some(m), _) => format!(
            "P >= I with A_o^T P + P A_o + 2 beta_o P <= -eps I, eps = {:.4e} (exact check); beta* >= {:.4} vs beta_o = {:.4}",
            to_f64(m),
            lo.unwrap_or(0.0),
            beta_o
        ),
        (None, true) => "solver claimed, not verified: the exact re-check failed".into(),
        (None, false) => format!(
            "no certificate with I <= P <= {:e} I (balanced coordinates) at beta_o = {beta_o:.4}: solver status {}",
            opts.p_bound, found.solver.status
        ),
    };
    ObserverCertificate {
        p: found.p.as_ref().filter(|_| found.claimed).map(rows),
        beta: beta_up,
        beta_max: lo,
        eps: found.margin.as_ref().map(to_f64),
        verified: found.margin.is_some(),
        method,
        solver: found.solver,
        detail,
    }
}

fn flat(p: &[Vec<f64>]) -> Option<(Vec<f64>, usize)> {
    let n = p.len();
    p.iter().all(|r| r.len() == n).then(|| (p.concat(), n))
}

/// The Theorem 1 inequalities at both ends of the `rho` range:
/// `A_t(rho)^T P + P A_t(rho) = C^T P + P C + 2 rho P`, so `rho` enters as the shift `s = 2 rho`,
/// which `verify` rounds up to a rational (affine in `rho`, so the two ends cover the range).
fn controller_ineqs(a: &[f64], rho_max: f64) -> [Ineq; 2] {
    let c = companion_controller(a);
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
pub fn verify_controller(p: &[Vec<f64>], a: &[f64], rho_max: f64) -> Option<f64> {
    let (pf, n) = flat(p)?;
    if n != a.len() || n == 0 {
        return None;
    }
    let pr = RatMat::from_f64(&pf, n)?;
    let ineqs = controller_ineqs(a, rho_max);
    verify(&pr, &ineqs).map(|m| to_f64(&m))
}

/// Re-verifies an observer certificate: exact check that `P - I > 0` and
/// `-(A_o^T P + P A_o + 2 beta P)` is positive definite (`beta` rounded up). Returns the
/// verified `eps`.
pub fn verify_observer(p: &[Vec<f64>], l: &[f64], beta: f64) -> Option<f64> {
    let (pf, n) = flat(p)?;
    if n != l.len() || n == 0 {
        return None;
    }
    let pr = RatMat::from_f64(&pf, n)?;
    let ineqs = [Ineq {
        a: companion_observer(l),
        s: 2.0 * beta,
    }];
    verify(&pr, &ineqs).map(|m| to_f64(&m))
}
