//! Controller (Theorem 1 / Corollary 1) and observer (Remark 4) Lyapunov certificates.
//!
//! Every inequality here has the form `-(A_i^T P + P A_i + s_i P) - t I > 0` with `P > I`
//! (controller: the two ends of `A_t(rho)`, `s = 0` and `s = 2 rho_max`, one matrix `A`;
//! observer: `A_o`, `s = 2 beta`). All work is done in balanced coordinates
//! ([`super::balance`], `A_b = D^{-1} A D`, `P_b = D P D`, `D` a diagonal of powers of two), in
//! which the inequalities are exactly congruent to the original ones.
//!
//! Search ([`CertSearch`]):
//! - Lyapunov-equation candidate (default first try): for a common `A` with largest shift
//!   `s_max`, `(A_b + s_max/2 I)^T P_b + P_b (A_b + s_max/2 I) = -I` ([`super::lyapeq`]). Since
//!   `P_b > 0`, the smaller shifts then hold with room to spare; such a `P` exists exactly when
//!   `A + s_max/2 I` is Hurwitz, which is also when any certificate exists.
//! - Clarabel SDP (for the controller, whose margin is maximized; otherwise when the candidate
//!   fails, or always with [`CertSearch::Sdp`]): maximize `t`
//!   subject to `I <= P_b <= kappa I` and the inequalities, with `t >= t_min` so that a problem
//!   without a certificate is reported by Clarabel as infeasible.
//!
//! Either answer is rounded to a dyadic grid (few significant bits, so the exact arithmetic is
//! small), scaled by a power of two so that `P >= I` with room, and re-verified exactly
//! ([`super::dyadic`]); the reported margin (`alpha`, `eps`) is the one the exact check proved,
//! and the reported `P` is exactly the matrix that was checked.

use super::balance;
use super::dyadic::{ceil_bits, truncate_bits, DyadicMat};
use super::exact::{ratio_to_f64, rational_upper};
use super::lyapeq;
use super::sdp::{self, Block, LmiProblem};
use clarabel::solver::SolverStatus;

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

pub use ftofc_document::{ControllerCertificate, ObserverCertificate, SolverOutcome};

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

/// Which search produced a certificate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Method {
    Lyapunov,
    Sdp,
}

/// The outcome of one search.
pub(crate) struct Found {
    /// `P` in original coordinates: exactly the verified matrix when `margin` is `Some`.
    pub p: Option<Vec<f64>>,
    pub margin: Option<f64>,
    pub claimed: bool,
    pub solver: SolverOutcome,
    pub method: Method,
}

fn status_name(s: SolverStatus) -> String {
    format!("{s:?}")
}

/// `-(A^T E + E A + s E)` for a basis matrix `E` (`E = e_i e_j^T + e_j e_i^T`), sparse form.
fn lyap_term(a: &[f64], at: &[f64], e: &[f64], s: f64, n: usize) -> Vec<f64> {
    let mut out = vec![0.0; n * n];
    for r in 0..n {
        for c in 0..n {
            let ev = e[r * n + c];
            if ev == 0.0 {
                continue;
            }
            // (A^T E)_{r', c} += at[r', r] E_{r c}; (E A)_{r, c'} += E_{r c} a[c, c']
            for t in 0..n {
                out[t * n + c] -= at[t * n + r] * ev;
                out[r * n + t] -= ev * a[c * n + t];
            }
            out[r * n + c] -= s * ev;
        }
    }
    out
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

/// Largest eigenvalue of a symmetric row-major matrix (floating point).
fn max_eig(m: &[f64], n: usize) -> f64 {
    let mat = faer::Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (m[i * n + j] + m[j * n + i]));
    match mat.self_adjoint_eigenvalues(faer::Side::Lower) {
        Ok(v) => v.last().copied().unwrap_or(f64::NAN),
        Err(_) => f64::NAN,
    }
}

/// A rational (dyadic) upper bound of a shift `s`: `s` itself when it is exactly 0, else
/// [`rational_upper`] rounded up to 24 significant bits (small integers for the exact check).
pub(crate) fn shift_upper(s: f64) -> f64 {
    if s == 0.0 {
        return 0.0;
    }
    let u = rational_upper(s)
        .map(|r| ratio_to_f64(&r))
        .unwrap_or(f64::NAN);
    // ratio_to_f64 of a dyadic f64 is exact; ceil keeps it >= s
    ceil_bits(u, 24)
}

/// Rounds a symmetric matrix to the grid `2^(E - bits)`, `2^E` about its largest entry
/// (`bits >= 53`: unchanged). Exact operations only (power-of-two scaling and `round`).
pub(crate) fn round_grid(m: &[f64], n: usize, bits: i32) -> Vec<f64> {
    let big = m.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    if bits >= 53 || !(big.is_finite() && big > 0.0) {
        return m.to_vec();
    }
    let e = big.log2().ceil() as i32 - bits;
    let unit = 2f64.powi(e);
    let mut out = vec![0.0; n * n];
    for i in 0..n {
        for j in i..n {
            let v = (0.5 * (m[i * n + j] + m[j * n + i]) / unit).round() * unit;
            out[i * n + j] = v;
            out[j * n + i] = v;
        }
    }
    out
}

/// The inequalities in balanced coordinates, exact, ready for the re-check.
pub(crate) struct Balanced {
    pub n: usize,
    /// `D = diag(2^k_i)`.
    pub k: Vec<i32>,
    /// `D^2`, exact.
    d2: DyadicMat,
    /// `(A_b, A_b exact, s rounded up)` per inequality.
    ab: Vec<(Vec<f64>, DyadicMat, f64)>,
}

impl Balanced {
    /// Balances on the first matrix (the others are the same matrix or differ by multiples of
    /// `I`, which commute with `D`). `None` for non-finite data.
    pub(crate) fn new(ineqs: &[Ineq], n: usize) -> Option<Self> {
        let k = balance::balance(&ineqs[0].a, n);
        Self::with_scaling(ineqs, n, k)
    }

    fn with_scaling(ineqs: &[Ineq], n: usize, k: Vec<i32>) -> Option<Self> {
        let d2: Vec<f64> = k.iter().map(|&ki| 2f64.powi(2 * ki)).collect();
        let d2 = DyadicMat::diag(&d2)?;
        let mut ab = Vec::with_capacity(ineqs.len());
        for q in ineqs {
            let b = balance::apply(&q.a, n, &k);
            let bx = DyadicMat::from_f64(&b, n)?;
            let s = shift_upper(q.s);
            if !s.is_finite() {
                return None;
            }
            ab.push((b, bx, s));
        }
        Some(Self { n, k, d2, ab })
    }

    /// `P = D^{-1} P_b D^{-1}` (exact).
    pub(crate) fn unmap(&self, pb: &[f64]) -> Vec<f64> {
        balance::unmap(pb, self.n, &self.k)
    }

    /// `P_b = D P D` (exact).
    fn map(&self, p: &[f64]) -> Vec<f64> {
        let neg: Vec<i32> = self.k.iter().map(|x| -x).collect();
        balance::unmap(p, self.n, &neg)
    }
}

/// Why an exact re-check failed.
#[derive(Debug, PartialEq)]
pub(crate) enum Reject {
    /// `P - I` is not positive definite.
    BelowIdentity,
    /// One of the inequalities fails (or the data is not finite).
    Inequality,
}

/// Exact check, in balanced coordinates, of `P - I > 0` (`P_b - D^2 > 0`) and of
/// `-(A_i^T P + P A_i + s_i P) - t I > 0` (`M_b - t D^2 > 0`, `M_b` the balanced left-hand
/// side) for each inequality, returning the largest `t >= 0` among a few candidates that passes
/// for all.
pub(crate) fn verify_balanced(pb: &[f64], bal: &Balanced) -> Result<f64, Reject> {
    let n = bal.n;
    let pd = DyadicMat::from_f64(pb, n).ok_or(Reject::Inequality)?;
    let above = pd.add_scaled(-1.0, &bal.d2).ok_or(Reject::Inequality)?;
    if !above.is_positive_definite() {
        return Err(Reject::BelowIdentity);
    }
    let mut best = f64::INFINITY;
    for (_, abx, s) in &bal.ab {
        let y = pd.mul(abx);
        let m = y
            .transpose()
            .add_scaled(1.0, &y)
            .and_then(|m| m.add_scaled(*s, &pd))
            .and_then(|m| m.scale(-1.0))
            .ok_or(Reject::Inequality)?;
        // float margin in original coordinates: D^{-1} M_b D^{-1}
        let mo = bal.unmap(&m.to_f64());
        let lam = min_eig(&mo, n);
        let mut cands: Vec<f64> = if lam.is_finite() && lam > 0.0 {
            [1.0 - 1e-9, 1.0 - 1e-6, 1.0 - 1e-3, 0.5, 0.1, 1e-3]
                .iter()
                .map(|f| truncate_bits(lam * f, 24))
                .collect()
        } else {
            Vec::new()
        };
        cands.push(0.0);
        let mut ok = None;
        for t in cands {
            let shifted = m.add_scaled(-t, &bal.d2).ok_or(Reject::Inequality)?;
            if shifted.is_positive_definite() {
                ok = Some(t);
                break;
            }
        }
        let t = ok.ok_or(Reject::Inequality)?;
        best = best.min(t);
    }
    Ok(best)
}

/// `lambda_min(P)` for `P = D^{-1} P_b D^{-1}`, as `1 / lambda_max(D P_b^{-1} D)` (accurate
/// even when `P` is badly scaled).
fn min_eig_original(pb: &[f64], bal: &Balanced) -> f64 {
    let n = bal.n;
    let Some(l) = lyapeq::cholesky(pb, n) else {
        return f64::NAN;
    };
    let inv = lyapeq::spd_inverse(&l, n);
    let neg: Vec<i32> = bal.k.iter().map(|x| -x).collect();
    let pinv = balance::unmap(&inv, n, &neg);
    1.0 / max_eig(&pinv, n)
}

/// Rounds a floating-point `P_b` (coarse grid first, finer when the exact check fails),
/// scales it by a power of two so that `P >= I` with room, and verifies it exactly. Returns
/// `(P_b, margin)` of the first that passes, or the last tried `P_b` and the failure.
pub(crate) fn finish(pb: &[f64], bal: &Balanced) -> (Vec<f64>, Result<f64, Reject>) {
    let n = bal.n;
    let mut last = (pb.to_vec(), Err(Reject::Inequality));
    for bits in [26, 40, 53] {
        let mut q = round_grid(pb, n, bits);
        let lam = min_eig_original(&q, bal);
        if lam.is_finite() && lam > 0.0 {
            let e = (2.0 / lam).log2().ceil() as i32;
            let f = 2f64.powi(e.clamp(-1000, 1000));
            q.iter_mut().for_each(|x| *x *= f);
        }
        let mut res = Err(Reject::Inequality);
        for _ in 0..3 {
            res = verify_balanced(&q, bal);
            match res {
                Ok(_) => return (q, res),
                // P - I failed only because the float eigenvalue was off: double and retry
                Err(Reject::BelowIdentity) => q.iter_mut().for_each(|x| *x *= 2.0),
                Err(Reject::Inequality) => break,
            }
        }
        last = (q, res);
    }
    last
}

/// The Lyapunov-equation candidate `P_b` (module doc), `None` when the inequalities do not
/// share one matrix or the floating-point solution is not positive definite.
fn lyapunov_candidate(bal: &Balanced) -> Option<Vec<f64>> {
    let n = bal.n;
    let first = &bal.ab.first()?.0;
    if bal.ab.iter().any(|(b, _, _)| b != first) {
        return None;
    }
    let smax = bal.ab.iter().map(|x| x.2).fold(f64::NEG_INFINITY, f64::max);
    lyap_shifted(first, n, 0.5 * smax).map(|(p, _)| p)
}

/// `P_b` with `(A_b + h I)^T P_b + P_b (A_b + h I) = -I`, and its Cholesky factor, when it is
/// numerically positive definite.
fn lyap_shifted(ab: &[f64], n: usize, h: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    let mut f = lyapeq::transpose(ab, n);
    for i in 0..n {
        f[i * n + i] += h;
    }
    let p = lyapeq::lyap(&f, &identity(n, -1.0), n)?;
    let l = lyapeq::cholesky(&p, n)?;
    Some((p, l))
}

/// Floating-point feasibility test of decay rate `beta` for balanced `A_b` (used only to
/// steer the `beta*` bisection): the Lyapunov solution for `A_b + beta I` is positive
/// definite with `trace(P_b) trace(P_b^{-1}) <= kappa`.
fn decay_feasible(ab: &[f64], n: usize, beta: f64, kappa: f64) -> bool {
    match lyap_shifted(ab, n, beta) {
        Some((p, l)) => lyapeq::cond_bound(&p, &l, n) <= kappa,
        None => false,
    }
}

/// Clarabel's answer for the SDP of the module doc, as `P_b`. When the Lyapunov-equation
/// candidate `P_l = L L^T` exists, the SDP is posed in the coordinates where it is the
/// identity (`A_w = L^T A_b L^{-T}`, `P_b = L P_w L^T`): a congruence, so the same problem,
/// but well scaled for the interior-point method (the answer is re-verified exactly against
/// `A_b` anyway, so the floating-point transformation needs no exactness).
/// `lyap` is [`lyapunov_candidate`]`(bal)`, computed once by the caller.
fn sdp_candidate(
    bal: &Balanced,
    lyap: Option<&[f64]>,
    opts: &CertOptions,
) -> (Option<Vec<f64>>, SolverOutcome) {
    let n = bal.n;
    let pre = lyap.and_then(|p| lyapeq::cholesky(p, n));
    let mats: Vec<(Vec<f64>, f64)> = bal
        .ab
        .iter()
        .map(|(ab, _, s)| match &pre {
            Some(l) => {
                let lt = lyapeq::transpose(l, n);
                let lit = lyapeq::transpose(&lyapeq::lower_inverse(l, n), n);
                (lyapeq::matmul(&lyapeq::matmul(&lt, ab, n), &lit, n), *s)
            }
            None => (ab.clone(), *s),
        })
        .collect();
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
    for (ab, s) in &mats {
        let abt = lyapeq::transpose(ab, n);
        let mut terms: Vec<(usize, Vec<f64>)> = basis
            .iter()
            .map(|(v, e)| (*v, lyap_term(ab, &abt, e, *s, n)))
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
        return (None, solver);
    }
    let pw = sdp::sym_value(&r.x, n);
    let pb = match &pre {
        Some(l) => lyapeq::matmul(&lyapeq::matmul(l, &pw, n), &lyapeq::transpose(l, n), n),
        None => pw,
    };
    (Some(pb), solver)
}

/// What a search optimizes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Goal {
    /// Any certificate: the Lyapunov-equation candidate first (with
    /// [`CertSearch::LyapunovFirst`]), the SDP when it fails.
    Feasible,
    /// The largest margin `t` with `I <= P <= kappa I`: the SDP first (preconditioned by the
    /// Lyapunov solution), the verified Lyapunov candidate as a fallback when the SDP's answer
    /// fails the exact re-check (with [`CertSearch::LyapunovFirst`]).
    MaxMargin,
}

/// Searches a certificate for the given inequalities (common order `n`) as configured, maps
/// the answer back and verifies it exactly.
pub(crate) fn search(ineqs: &[Ineq], n: usize, opts: &CertOptions) -> Found {
    search_for(ineqs, n, opts, Goal::Feasible)
}

/// [`search`] with an explicit [`Goal`].
pub(crate) fn search_for(ineqs: &[Ineq], n: usize, opts: &CertOptions, goal: Goal) -> Found {
    let none = |solver: SolverOutcome, method: Method| Found {
        p: None,
        margin: None,
        claimed: false,
        solver,
        method,
    };
    let Some(bal) = Balanced::new(ineqs, n) else {
        return none(SolverOutcome::not_run("data not finite"), Method::Sdp);
    };
    // The reported P must be exactly the verified one: the power-of-two map back is exact
    // unless it under- or overflows, which this rejects.
    let exact_back = |q: &[f64]| {
        let p = bal.unmap(q);
        (bal.map(&p) == q).then_some(p)
    };
    let candidate = lyapunov_candidate(&bal);
    let lyapunov = || -> Option<Found> {
        let pb = candidate.as_deref()?;
        let (q, m) = finish(pb, &bal);
        let m = m.ok()?;
        Some(Found {
            p: Some(exact_back(&q)?),
            margin: Some(m),
            claimed: true,
            solver: SolverOutcome::not_run("Lyapunov-equation certificate verified"),
            method: Method::Lyapunov,
        })
    };
    let lyapunov_first = opts.search == CertSearch::LyapunovFirst;
    if lyapunov_first && goal == Goal::Feasible {
        if let Some(f) = lyapunov() {
            return f;
        }
    }
    let (pb, solver) = sdp_candidate(&bal, candidate.as_deref(), opts);
    let sdp = pb.map(|pb| {
        let (q, r) = finish(&pb, &bal);
        let p = exact_back(&q);
        Found {
            margin: r.ok().filter(|_| p.is_some()),
            p: Some(p.unwrap_or_else(|| bal.unmap(&q))),
            claimed: true,
            solver: solver.clone(),
            method: Method::Sdp,
        }
    });
    match sdp {
        Some(f) if f.margin.is_some() => f,
        // The SDP's answer did not verify (or there was none): a verified Lyapunov candidate
        // still certifies, without the maximal margin.
        _ if lyapunov_first && goal == Goal::MaxMargin => match lyapunov() {
            Some(mut f) => {
                f.solver = SolverOutcome {
                    status: format!("{} (its answer not verified)", solver.status),
                    iterations: solver.iterations,
                };
                f
            }
            None => sdp.unwrap_or_else(|| none(solver, Method::Sdp)),
        },
        Some(f) => f,
        None => none(solver, Method::Sdp),
    }
}

fn rows(p: &[f64], n: usize) -> Vec<Vec<f64>> {
    p.chunks(n).map(|r| r.to_vec()).collect()
}

const METHOD_SDP: &str = "Clarabel SDP (PSD cone) in balanced coordinates (D = diag of powers \
of 2; preconditioned by the Lyapunov-equation solution when one exists), P rounded to a dyadic \
grid, mapped back exactly, re-verified by exact rational LDL^T";

fn method_name(m: Method, lyap: &str, opts: &CertOptions, goal: Goal) -> String {
    let lyapunov_first = opts.search == CertSearch::LyapunovFirst;
    match (m, goal) {
        (Method::Lyapunov, _) => {
            let fallback = if goal == Goal::MaxMargin {
                " (the SDP's maximal-margin answer was not verified)"
            } else {
                ""
            };
            format!(
                "Lyapunov equation {lyap} = -I in balanced coordinates (D = diag of powers of 2, \
Kronecker solve), P rounded to a dyadic grid, mapped back exactly, re-verified by exact \
rational LDL^T{fallback}"
            )
        }
        (Method::Sdp, Goal::MaxMargin) => {
            format!("{METHOD_SDP}; margin maximized with I <= P <= kappa I")
        }
        (Method::Sdp, Goal::Feasible) if lyapunov_first => {
            format!("{METHOD_SDP} (the Lyapunov-equation candidate was not verified)")
        }
        (Method::Sdp, Goal::Feasible) => METHOD_SDP.into(),
    }
}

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
            method: METHOD_SDP.into(),
            solver: SolverOutcome {
                status: "not run".into(),
                iterations: 0,
            },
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
            .map(|p| rows(p, d)),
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

/// Upper end for the observer's decay-rate bisection: `-max Re eig(A_o)` (floating point).
pub(crate) fn decay_upper(a: &[f64], n: usize) -> f64 {
    let m = faer::Mat::<f64>::from_fn(n, n, |i, j| a[i * n + j]);
    match m.eigenvalues() {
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
            solver: SolverOutcome {
                status: "not run".into(),
                iterations: 0,
            },
            detail: "observer.L must be non-empty and finite, beta_o finite and >= 0".into(),
        };
    }
    let a = companion_observer(l);
    let beta_up = rational_upper(beta_o)
        .map(|r| ratio_to_f64(&r))
        .unwrap_or(beta_o);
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
    let k = balance::balance(&a, n);
    let ab = balance::apply(&a, n, &k);
    // The SDP (preconditioned by the Lyapunov solution) bounds the whitened P by kappa; the
    // Lyapunov candidate itself only needs to be accurate enough in floating point for the
    // exact re-check: kappa^2 bounds its condition.
    let cond_max = opts.p_bound * opts.p_bound;
    let feasible = |beta: f64| decay_feasible(&ab, n, beta, cond_max);
    let hi0 = decay_upper(&a, n);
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
            .map(|p| rows(p, n)),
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

fn flat(p: &[Vec<f64>]) -> Option<(Vec<f64>, usize)> {
    let n = p.len();
    p.iter().all(|r| r.len() == n).then(|| (p.concat(), n))
}

/// The Theorem 1 inequalities at both ends of the `rho` range:
/// `A_t(rho)^T P + P A_t(rho) = C^T P + P C + 2 rho P`, so `rho` enters as the shift `s = 2 rho`,
/// which the re-check rounds up to a rational (affine in `rho`, so the two ends cover the
/// range).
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

/// Re-checks a reported `P` (original coordinates) exactly against the inequalities.
fn verify_reported(p: &[Vec<f64>], ineqs: &[Ineq]) -> Option<f64> {
    let (pf, n) = flat(p)?;
    if pf.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let bal = Balanced::new(ineqs, n)?;
    // P_b = D P D is exact (powers of two), and the balanced check is congruent to the
    // original one.
    let pb = bal.map(&pf);
    if bal.unmap(&pb) != pf {
        return None;
    }
    verify_balanced(&pb, &bal).ok()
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
    if p.len() != a.len() || a.is_empty() || !rho_max.is_finite() {
        return None;
    }
    verify_reported(p, &controller_ineqs(a, rho_max))
}

/// Re-verifies an observer certificate: exact check that `P - I > 0` and
/// `-(A_o^T P + P A_o + 2 beta P)` is positive definite (`beta` rounded up). Returns the
/// verified `eps`.
pub fn verify_observer(p: &[Vec<f64>], l: &[f64], beta: f64) -> Option<f64> {
    if p.len() != l.len() || l.is_empty() || !beta.is_finite() {
        return None;
    }
    verify_reported(
        p,
        &[Ineq {
            a: companion_observer(l),
            s: 2.0 * beta,
        }],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_different_matrices_use_the_sdp() {
        // A_1 = [[-1, 1], [0, -1]], A_2 = A_1^T share P = I (A_i + A_i^T = [[-2, 1], [1, -2]] has
        // eigenvalues -1, -3), but no single Lyapunov equation covers both: the SDP is used.
        let ineqs = [
            Ineq {
                a: vec![-1.0, 1.0, 0.0, -1.0],
                s: 0.0,
            },
            Ineq {
                a: vec![-1.0, 0.0, 1.0, -1.0],
                s: 0.0,
            },
        ];
        let bal = Balanced::new(&ineqs, 2).unwrap();
        assert!(lyapunov_candidate(&bal).is_none());
        let f = search(&ineqs, 2, &CertOptions::default());
        assert_eq!(f.method, Method::Sdp);
        assert!(f.margin.unwrap() > 0.0, "{:?}", f.solver);
        // P = I scaled: margin / lambda_min(P) close to the best possible 1
        let p = f.p.unwrap();
        let lam = min_eig(&p, 2);
        assert!(f.margin.unwrap() / lam > 0.5);
    }

    #[test]
    fn finish_rejects_a_corrupted_candidate() {
        let ineqs = [Ineq {
            a: vec![0.0, 1.0, -2.0, -3.0],
            s: 0.0,
        }];
        let bal = Balanced::new(&ineqs, 2).unwrap();
        let good = lyapunov_candidate(&bal).unwrap();
        assert!(finish(&good, &bal).1.is_ok());
        // flip the coupling: [[5/4, -1/4], [-1/4, 1/4]] is positive definite but no certificate
        // (its Lyapunov derivative has a positive eigenvalue)
        let bad = vec![good[0], -good[1], -good[2], good[3]];
        assert_eq!(finish(&bad, &bal).1, Err(Reject::Inequality));
        // and a rounded candidate that is accepted is exactly what verify_balanced accepts
        let (q, m) = finish(&good, &bal);
        assert_eq!(verify_balanced(&q, &bal), m);
    }

    #[test]
    fn shift_upper_is_above_and_short() {
        for s in [
            0.3,
            2.0 * std::f64::consts::E / (1.0 + std::f64::consts::E),
            1e-7,
        ] {
            let u = shift_upper(s);
            assert!(u > s && u < s * (1.0 + 1e-6));
            assert!(super::super::dyadic::decode(u).unwrap().0.unsigned_abs() < 1 << 24);
        }
        assert_eq!(shift_upper(0.0), 0.0);
    }
}
