//! The certificate search shared by the controller (Theorem 1 / Corollary 1) and observer
//! (Remark 4) certificates.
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

use super::dense::{cholesky, cond_bound, lower_inverse, matmul, transpose, Mat};
use super::lyapeq;
use super::sdp::{self, LmiProblem};
use super::types::{CertOptions, CertSearch, SolverOutcome};
use super::verify::{finish, Balanced, Ineq};

/// Which search produced a certificate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Method {
    Lyapunov,
    Sdp,
}

/// The outcome of one search.
pub(crate) struct Found {
    /// `P` in original coordinates: exactly the verified matrix when `margin` is `Some`.
    pub p: Option<Mat<f64>>,
    pub margin: Option<f64>,
    pub claimed: bool,
    pub solver: SolverOutcome,
    pub method: Method,
}

/// `-(A^T E + E A + s E)` for a basis matrix `E` (`E = e_i e_j^T + e_j e_i^T`), sparse form.
fn lyap_term(a: &Mat<f64>, at: &Mat<f64>, e: &Mat<f64>, s: f64) -> Mat<f64> {
    let n = a.nrows();
    let mut out = Mat::zeros(n, n);
    for r in 0..n {
        for c in 0..n {
            let ev = e[(r, c)];
            if ev == 0.0 {
                continue;
            }
            // (A^T E)_{r', c} += at[r', r] E_{r c}; (E A)_{r, c'} += E_{r c} a[c, c']
            for t in 0..n {
                out[(t, c)] -= at[(t, r)] * ev;
                out[(r, t)] -= ev * a[(c, t)];
            }
            out[(r, c)] -= s * ev;
        }
    }
    out
}

/// The Lyapunov-equation candidate `P_b` (module doc), `None` when the inequalities do not
/// share one matrix or the floating-point solution is not positive definite.
fn lyapunov_candidate(bal: &Balanced) -> Option<Mat<f64>> {
    let first = &bal.ab.first()?.0;
    if bal.ab.iter().any(|(b, _, _)| b != first) {
        return None;
    }
    let smax = bal.ab.iter().map(|x| x.2).fold(f64::NEG_INFINITY, f64::max);
    lyap_shifted(first, 0.5 * smax).map(|(p, _)| p)
}

/// `P_b` with `(A_b + h I)^T P_b + P_b (A_b + h I) = -I`, and its Cholesky factor, when it is
/// numerically positive definite.
pub(crate) fn lyap_shifted(ab: &Mat<f64>, h: f64) -> Option<(Mat<f64>, Mat<f64>)> {
    let p = lyap_solution(ab, h)?;
    let l = cholesky(&p)?;
    Some((p, l))
}

/// The solution `P_b` of [`lyap_shifted`] alone (not checked for definiteness).
pub(crate) fn lyap_solution(ab: &Mat<f64>, h: f64) -> Option<Mat<f64>> {
    // F = A_b^T + h I and R = -I, entry by entry
    let f = |i: usize, j: usize| {
        if i == j {
            ab[(j, i)] + h
        } else {
            ab[(j, i)]
        }
    };
    let r = |i: usize, j: usize| if i == j { -1.0 } else { 0.0 };
    lyapeq::lyap_with(ab.nrows(), f, r)
}

/// Floating-point feasibility test of decay rate `beta` for balanced `A_b` (used only to
/// steer the `beta*` bisection): the Lyapunov solution for `A_b + beta I` is positive
/// definite with `trace(P_b) trace(P_b^{-1}) <= kappa`.
pub(crate) fn decay_feasible(ab: &Mat<f64>, beta: f64, kappa: f64) -> bool {
    match lyap_shifted(ab, beta) {
        Some((p, l)) => cond_bound(&p, &l) <= kappa,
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
    lyap: Option<&Mat<f64>>,
    opts: &CertOptions,
) -> (Option<Mat<f64>>, SolverOutcome) {
    let n = bal.n;
    let pre = lyap.and_then(cholesky);
    let mats: Vec<(Mat<f64>, f64)> = bal
        .ab
        .iter()
        .map(|(ab, _, s)| match &pre {
            Some(l) => {
                let lt = transpose(l);
                let lit = transpose(&lower_inverse(l));
                (matmul(&matmul(&lt, ab), &lit), *s)
            }
            None => (ab.clone(), *s),
        })
        .collect();
    let ns = sdp::sym_count(n);
    let tvar = ns;
    let (basis, mut blocks) = sdp::bounded_p_blocks(n, opts.p_bound);
    for (ab, s) in &mats {
        let abt = transpose(ab);
        let terms = basis
            .iter()
            .map(|(v, e)| (*v, lyap_term(ab, &abt, e, *s)))
            .collect();
        blocks.push(sdp::margin_block(n, terms, tvar));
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
    let solver = r.outcome();
    let Some(x) = r.answer() else {
        return (None, solver);
    };
    let pw = sdp::sym_value(x, n);
    let pb = match &pre {
        Some(l) => matmul(&matmul(l, &pw), &transpose(l)),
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
        return none(sdp::not_run(Some("data not finite")), Method::Sdp);
    };
    // The reported P must be exactly the verified one: the power-of-two map back is exact
    // unless it under- or overflows, which this rejects.
    let exact_back = |q: &Mat<f64>| {
        let p = bal.unmap(q);
        (bal.map(&p) == *q).then_some(p)
    };
    let candidate = lyapunov_candidate(&bal);
    let lyapunov = || -> Option<Found> {
        let pb = candidate.as_ref()?;
        let (q, m) = finish(pb, &bal);
        let m = m.ok()?;
        Some(Found {
            p: Some(exact_back(&q)?),
            margin: Some(m),
            claimed: true,
            solver: sdp::not_run(Some("Lyapunov-equation certificate verified")),
            method: Method::Lyapunov,
        })
    };
    let lyapunov_first = opts.search == CertSearch::LyapunovFirst;
    if lyapunov_first && goal == Goal::Feasible {
        if let Some(f) = lyapunov() {
            return f;
        }
    }
    let (pb, solver) = sdp_candidate(&bal, candidate.as_ref(), opts);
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

pub(crate) const METHOD_SDP: &str =
    "Clarabel SDP (PSD cone) in balanced coordinates (D = diag of powers \
of 2; preconditioned by the Lyapunov-equation solution when one exists), P rounded to a dyadic \
grid, mapped back exactly, re-verified by exact rational LDL^T";

pub(crate) fn method_name(m: Method, lyap: &str, opts: &CertOptions, goal: Goal) -> String {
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

#[cfg(test)]
mod tests {
    use super::super::dense::{from_row_major, min_eig};
    use super::super::verify::{verify_balanced, Reject};
    use super::*;

    #[test]
    fn two_different_matrices_use_the_sdp() {
        // A_1 = [[-1, 1], [0, -1]], A_2 = A_1^T share P = I (A_i + A_i^T = [[-2, 1], [1, -2]] has
        // eigenvalues -1, -3), but no single Lyapunov equation covers both: the SDP is used.
        let ineqs = [
            Ineq {
                a: from_row_major(&[-1.0, 1.0, 0.0, -1.0], 2),
                s: 0.0,
            },
            Ineq {
                a: from_row_major(&[-1.0, 0.0, 1.0, -1.0], 2),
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
        let lam = min_eig(&p);
        assert!(f.margin.unwrap() / lam > 0.5);
    }

    #[test]
    fn finish_rejects_a_corrupted_candidate() {
        let ineqs = [Ineq {
            a: from_row_major(&[0.0, 1.0, -2.0, -3.0], 2),
            s: 0.0,
        }];
        let bal = Balanced::new(&ineqs, 2).unwrap();
        let good = lyapunov_candidate(&bal).unwrap();
        assert!(finish(&good, &bal).1.is_ok());
        // flip the coupling: [[5/4, -1/4], [-1/4, 1/4]] is positive definite but no certificate
        // (its Lyapunov derivative has a positive eigenvalue)
        let bad = from_row_major(
            &[good[(0, 0)], -good[(0, 1)], -good[(1, 0)], good[(1, 1)]],
            2,
        );
        assert_eq!(finish(&bad, &bal).1, Err(Reject::Inequality));
        // and a rounded candidate that is accepted is exactly what verify_balanced accepts
        let (q, m) = finish(&good, &bal);
        assert_eq!(verify_balanced(&q, &bal), m);
    }
}
