//! A bound on the estimation-error terms that `theta` must dominate (docs/MATH.md section 5, eq. 45),
//! from an invariant-ellipsoid certificate instead of simulation.
//!
//! With the output-feedback law, `sigma' = -(rho_c + k2) sigma - theta sgn(sigmah) + E(t)` where
//! `E = c(rho_c)^T e` collects the estimation errors ([`error_functional`]). After `T_o` the
//! error obeys `e' = A_o e + b S` (`M = mu_o I`, so the `mu_o` factors cancel), `|S| <= sigma_S`.
//! If `P > 0`, `lambda > 0` and
//! `[[A_o^T P + P A_o + lambda P, P b], [b^T P, -lambda]] < 0`, then `V = e^T P e / sigma_S^2`
//! obeys `V' < -lambda (V - 1)`: the ellipsoid `V <= 1` is invariant and attracts every
//! trajectory exponentially, and on it `|E| <= sigma_S sqrt(c^T P^{-1} c)`. We minimize
//! `gamma >= c^T P^{-1} c` (Schur complement, at `rho = 0` and at `rho_up`, a double just above
//! the exact `rho_max`; `c` is affine and the bound convex in `rho`, so the two ends cover
//! `[0, rho_max]`) for fixed `lambda` and line-search `lambda` in `(0, 2 beta*)`. The exact
//! re-check uses `c(0)` and `c(rho_up)` formed in rational arithmetic, not their `f64` roundings.
//!
//! For fixed `lambda` (with `b b^T / lambda` the input term, `X = P^{-1}`) the LMI reads
//! `(A_o + lambda/2 I) X + X (A_o + lambda/2 I)^T + b b^T / lambda < 0`, and every feasible `X`
//! dominates the solution `X_0` of the Lyapunov equation with equality, so `X_0` is the minimal
//! ellipsoid and `max_c c^T X_0 c` is the SDP's optimum for that `lambda`. The line search
//! therefore uses Lyapunov solves; the certificate at the chosen `lambda` is `P = X^{-1}` for a
//! slightly enlarged right-hand side (strictness), or, when that fails the exact re-check or with
//! [`CertSearch::Sdp`], Clarabel's solution of the SDP at that `lambda`. Either is re-verified
//! exactly (in balanced coordinates, exactly congruent to the original ones).
//!
//! What it decides: the reported `bound` holds for `t >= T_o` once `e` is in the ellipsoid
//! (always asymptotically, `limsup |E| <= bound`); `theta` passes when `theta > bound`.

use super::balance;
use super::dense::{cholesky, lower_inverse, matmul, matvec, spd_inverse, transpose, Mat};
use super::dyadic::{ceil_bits, truncate_bits, DyadicMat};
use super::exact::{rational, upper_f64};
use super::lyapeq;
use super::observer::{decay_upper, observer_companion};
use super::sdp::{self, Block, LmiProblem};
use super::types::{CertOptions, CertSearch, SolverOutcome};
use super::verify::round_grid;
use crate::rational::q_int;
use num_bigint::BigInt;
use num_rational::BigRational;

pub use ftofc_document::ThetaBound;

/// Coefficients `c` (length `p + 1`) of `E = c^T e`, `e = xi - xih`, for surface `a` (`p - 1`
/// values), `k2` and the current `rho_c`:
/// `E = (rho_c + k2) (e_p + sum_{i=2}^{p-1} a_i e_i) + e_{p+1} + sum_{i=1}^{p-1} a_i e_{i+1}`
/// (for `p = 1`, `sigmah = y` is exact and `E = e_2`).
///
/// ```
/// use ftofc_design_core::certificate::error_functional;
/// // p = 2: E = (a_1 + rho + k2) e_2 + e_3
/// assert_eq!(error_functional(&[1.0], 2.0, 0.5), vec![0.0, 3.5, 1.0]);
/// assert_eq!(error_functional(&[], 2.0, 0.5), vec![0.0, 1.0]);
/// ```
pub fn error_functional(a: &[f64], k2: f64, rho: f64) -> Vec<f64> {
    error_functional_in(a, k2, rho, 0.0, 1.0)
}

/// [`error_functional`] in any arithmetic (`f64` for the search, exact rationals for the
/// re-check), with the same operations in the same order.
pub(super) fn error_functional_in<T>(a: &[T], k2: T, rho: T, zero: T, one: T) -> Vec<T>
where
    T: Clone + core::ops::Add<Output = T> + core::ops::Mul<Output = T>,
{
    let p = a.len() + 1;
    let mut c = vec![zero; p + 1];
    c[p] = one;
    for (i, ai) in a.iter().enumerate() {
        c[i + 1] = c[i + 1].clone() + ai.clone();
    }
    if p >= 2 {
        let g = rho + k2;
        c[p - 1] = c[p - 1].clone() + g.clone();
        for i in 2..p {
            c[i - 1] = c[i - 1].clone() + g.clone() * a[i - 1].clone();
        }
    }
    c
}

/// The exact coefficient vectors `D c(rho)` for each `rho` (balanced coordinates, `D =
/// diag(2^k)`), as dyadic `(mantissa, exponent)` pairs: `c(rho)` is formed in rational
/// arithmetic from the given `f64` values, so the re-check certifies the bound for the true
/// `c` at these `rho`, not for its floating-point rounding.
fn exact_balanced_cs(a: &[f64], k2: f64, rhos: &[f64], k: &[i32]) -> Option<ExactCs> {
    let aq = a.iter().map(|&x| rational(x)).collect::<Option<Vec<_>>>()?;
    rhos.iter()
        .map(|&rho| {
            let c = error_functional_in(&aq, rational(k2)?, rational(rho)?, q_int(0), q_int(1));
            c.iter()
                .zip(k)
                .map(|(ci, &ki)| dyadic_parts(ci).map(|(m, e)| (m, e + i64::from(ki))))
                .collect()
        })
        .collect()
}

/// Exact balanced coefficient vectors, one per `rho` (see [`exact_balanced_cs`]).
type ExactCs = Vec<Vec<(BigInt, i64)>>;

/// `x = m 2^e` for a rational whose denominator is a power of two (`None` otherwise).
fn dyadic_parts(x: &BigRational) -> Option<(BigInt, i64)> {
    let d = x.denom();
    let t = d.bits().checked_sub(1)?;
    if *d != BigInt::from(1) << t {
        return None;
    }
    Some((x.numer().clone(), -i64::try_from(t).ok()?))
}

/// The problem in balanced coordinates: `A_b = D^{-1} A_o D`, `b_b = D^{-1} e_n`, `c_b = D c`.
struct Setup {
    n: usize,
    k: Vec<i32>,
    ab: Mat<f64>,
    bb: Vec<f64>,
    cbs: Vec<Vec<f64>>,
}

impl Setup {
    fn new(ao: &Mat<f64>, cs: &[Vec<f64>], n: usize) -> Self {
        let k = balance::balance(ao);
        let ab = balance::apply(ao, &k);
        let bb = (0..n)
            .map(|i| if i + 1 == n { 2f64.powi(-k[i]) } else { 0.0 })
            .collect();
        let cbs = cs
            .iter()
            .map(|c| (0..n).map(|i| c[i] * 2f64.powi(k[i])).collect())
            .collect();
        Self { n, k, ab, bb, cbs }
    }

    /// `X` with `(A_b + lambda/2 I) X + X (A_b + lambda/2 I)^T = -(b b^T / lambda + w I)`,
    /// `w = eps |b|^2 / lambda`.
    fn ellipsoid(&self, lambda: f64, eps: f64) -> Option<Mat<f64>> {
        let n = self.n;
        let mut f = self.ab.clone();
        for i in 0..n {
            f[(i, i)] += 0.5 * lambda;
        }
        let b2: f64 = self.bb.iter().map(|x| x * x).sum();
        let mut r = Mat::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                r[(i, j)] = -self.bb[i] * self.bb[j] / lambda;
            }
            r[(i, i)] -= eps * b2 / lambda;
        }
        lyapeq::lyap(&f, &r)
    }

    /// The problem in the coordinates where the Lyapunov-equation ellipsoid `X = L L^T` is
    /// the unit ball (`A_w = L^{-1} A_b L`, `b_w = L^{-1} b_b`, `c_w = L^T c_b`), and `L`: the
    /// same SDP by congruence, well scaled for the interior-point method.
    fn whitened(&self, lambda: f64) -> Option<(Setup, Mat<f64>, f64)> {
        let n = self.n;
        let x = self.ellipsoid(lambda, 1e-6)?;
        let l = cholesky(&x)?;
        // c scaled by 1 / sqrt(gamma_0) so that the SDP's gamma is about 1
        let g0 = self.gamma(&x);
        if !(g0.is_finite() && g0 > 0.0) {
            return None;
        }
        let cs = 1.0 / g0.sqrt();
        let li = lower_inverse(&l);
        let lt = transpose(&l);
        let w = Setup {
            n,
            k: self.k.clone(),
            ab: matmul(&matmul(&li, &self.ab), &l),
            bb: matvec(&li, &self.bb),
            cbs: self
                .cbs
                .iter()
                .map(|c| matvec(&lt, c).iter().map(|v| v * cs).collect())
                .collect(),
        };
        Some((w, l, g0))
    }

    /// `max_c c^T X c`.
    fn gamma(&self, x: &Mat<f64>) -> f64 {
        let n = self.n;
        self.cbs
            .iter()
            .map(|c| {
                (0..n)
                    .map(|i| c[i] * (0..n).map(|j| x[(i, j)] * c[j]).sum::<f64>())
                    .sum::<f64>()
            })
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// Minimizes `gamma` for fixed `lambda` with Clarabel, in balanced coordinates; returns
/// `(P_b, gamma)` when the solver claims an answer.
fn solve_fixed(s: &Setup, lambda: f64, margin: f64) -> (Option<(Mat<f64>, f64)>, SolverOutcome) {
    let n = s.n;
    let m = n + 1;
    let (ab, bb) = (&s.ab, &s.bb);
    let ns = sdp::sym_count(n);
    let gvar = ns;
    let basis: Vec<(usize, usize, usize)> = (0..n)
        .flat_map(|j| (0..=j).map(move |i| (i, j)))
        .map(|(i, j)| (sdp::sym_index(i, j), i, j))
        .collect();
    // Block 1: -[[A^T E + E A + lambda E, E b], [b^T E, 0]] for each basis E, F0 = diag(0, lambda).
    // The ellipsoid block's margin is relative to its `lambda` corner: an absolute 1e-6 is
    // below the solver's residuals, and the exact re-check then fails.
    let emargin = margin.max(ELLIPSOID_MARGIN * lambda);
    let mut f0 = Mat::zeros(m, m);
    f0[(m - 1, m - 1)] = lambda;
    for i in 0..m {
        f0[(i, i)] -= emargin;
    }
    let mut terms = Vec::new();
    for &(v, i, j) in &basis {
        let e = sdp::sym_basis(i, j, n);
        let mut f = Mat::zeros(m, m);
        for r in 0..n {
            for c in 0..n {
                let mut acc = lambda * e[(r, c)];
                for t in 0..n {
                    acc += ab[(t, r)] * e[(t, c)] + e[(r, t)] * ab[(t, c)];
                }
                f[(r, c)] = -acc;
            }
            let eb: f64 = (0..n).map(|t| e[(r, t)] * bb[t]).sum();
            f[(r, n)] = -eb;
            f[(n, r)] = -eb;
        }
        terms.push((v, f));
    }
    let mut blocks = vec![Block { dim: m, f0, terms }];
    // Schur blocks [[gamma, c_b^T], [c_b, P_b]] - margin I >= 0.
    for cb in &s.cbs {
        let mut f0 = Mat::zeros(m, m);
        for i in 0..n {
            f0[(0, i + 1)] = cb[i];
            f0[(i + 1, 0)] = cb[i];
        }
        for i in 0..m {
            f0[(i, i)] -= margin;
        }
        let mut g = Mat::zeros(m, m);
        g[(0, 0)] = 1.0;
        let mut terms = vec![(gvar, g)];
        for &(v, i, j) in &basis {
            let mut f = Mat::zeros(m, m);
            f[(i + 1, j + 1)] = 1.0;
            f[(j + 1, i + 1)] = 1.0;
            terms.push((v, f));
        }
        blocks.push(Block { dim: m, f0, terms });
    }
    let mut cobj = vec![0.0; ns + 1];
    cobj[gvar] = 1.0;
    let r = sdp::solve(&LmiProblem {
        nvar: ns + 1,
        c: cobj,
        blocks,
        scalars: Vec::new(),
    });
    let ans = r.answer().map(|x| (sdp::sym_value(x, n), x[gvar]));
    (ans, r.outcome())
}

/// Exact check, in balanced coordinates, of the ellipsoid LMI (strict) and of
/// `c^T P^{-1} c < gamma` for each `c` (via `[[gamma, c^T], [c, P]] > 0`). Returns the verified
/// `gamma` (the smallest of a few candidates above the floating-point value that passes).
fn verify(s: &Setup, cs: &ExactCs, lambda: f64, pr: &DyadicMat, gamma: f64) -> Option<f64> {
    let n = s.n;
    let m = n + 1;
    let ar = DyadicMat::from_f64(&s.ab)?;
    let y = pr.mul(&ar);
    let lyap = y.transpose().add_scaled(1.0, &y)?.add_scaled(lambda, pr)?;
    let kb = -(s.k[n - 1] as i64); // b_b = 2^{-k_n} e_n
    let (lm, le) = super::dyadic::decode(lambda)?;
    // -[[lyap, P b], [b^T P, -lambda]] > 0
    let mut parts = Vec::with_capacity(m * m);
    for i in 0..m {
        for j in 0..m {
            parts.push(match (i < n, j < n) {
                (true, true) => (-&lyap.m[i * n + j], lyap.e),
                (true, false) => (-&pr.m[i * n + n - 1], pr.e + kb),
                (false, true) => (-&pr.m[j * n + n - 1], pr.e + kb),
                (false, false) => (BigInt::from(lm), le),
            });
        }
    }
    if !DyadicMat::from_parts(m, parts).is_positive_definite() {
        return None;
    }
    for f in [1.0 + 1e-9, 1.0 + 1e-6, 1.0 + 1e-3, 1.1, 2.0] {
        let g = ceil_bits(gamma * f, 30);
        let (gm, ge) = super::dyadic::decode(g)?;
        let all = cs.iter().all(|c| {
            let mut parts = Vec::with_capacity(m * m);
            for i in 0..m {
                for j in 0..m {
                    parts.push(match (i, j) {
                        (0, 0) => (BigInt::from(gm), ge),
                        (0, j) => c[j - 1].clone(),
                        (i, 0) => c[i - 1].clone(),
                        (i, j) => (pr.m[(i - 1) * n + j - 1].clone(), pr.e),
                    });
                }
            }
            DyadicMat::from_parts(m, parts).is_positive_definite()
        });
        if all {
            return Some(g);
        }
    }
    None
}

/// `S^T P S` in exact arithmetic, `S` and `P` the given `f64` matrices taken exactly: for
/// `S = L^{-1}` (as computed) and `P = P_w` it is the whitened certificate in balanced
/// coordinates, without the rounding of a floating-point map back. Any invertible `S` gives a
/// congruent `P_b`, so only the exact re-check decides whether it is a certificate.
fn exact_congruence(s: &Mat<f64>, p: &Mat<f64>) -> Option<DyadicMat> {
    let s = DyadicMat::from_f64(s)?;
    let p = DyadicMat::from_f64(p)?;
    Some(s.transpose().mul(&p).mul(&s))
}

/// Rounds a candidate `P_b` (coarse grid first) and verifies it exactly.
fn verify_rounded(s: &Setup, cs: &ExactCs, lambda: f64, pb: &Mat<f64>, gamma: f64) -> Option<f64> {
    [40, 53].iter().find_map(|&bits| {
        let pr = DyadicMat::from_f64(&round_grid(pb, bits))?;
        verify(s, cs, lambda, &pr, gamma)
    })
}

/// The Lyapunov-equation ellipsoid at `lambda`, exactly verified: `P_b = X^{-1}` for a few
/// strictness margins `eps`.
fn lyapunov_ellipsoid(s: &Setup, cs: &ExactCs, lambda: f64) -> Option<f64> {
    [1e-6, 1e-3].iter().find_map(|&eps| {
        let x = s.ellipsoid(lambda, eps)?;
        let l = cholesky(&x)?;
        let pb = spd_inverse(&l);
        verify_rounded(s, cs, lambda, &pb, s.gamma(&x))
    })
}

/// Bounds the error terms under the sup in eq. (45) for observer gains `L`, surface `a`,
/// `k2`, the exact `rho_max` (1/s), and, if given, `sigma_S` (bound on `|S|`, `S = Delta'`);
/// `theta` is compared with the bound when both are available.
///
/// ```
/// use ftofc_design_core::certificate::{theta_bound, CertOptions};
/// // p = 1, L = (3, 2) (poles -1, -2): E = e_2
/// let t = theta_bound(&[3.0, 2.0], &[], 0.0, 0.0, Some(1.0), 25.0, &CertOptions::default());
/// assert!(t.verified && t.passes == Some(true));
/// ```
#[allow(clippy::too_many_arguments)]
pub fn theta_bound(
    l: &[f64],
    a: &[f64],
    k2: f64,
    rho_max: f64,
    sigma_s: Option<f64>,
    theta: f64,
    opts: &CertOptions,
) -> ThetaBound {
    let n = l.len();
    let fail = |detail: String| ThetaBound {
        bound: None,
        bound_per_sigma: None,
        sigma_s,
        lambda: None,
        verified: false,
        passes: None,
        method: "invariant ellipsoid (not searched)".into(),
        solver: sdp::not_run(None),
        detail,
        sampled: None,
    };
    if n != a.len() + 2 {
        return fail(format!(
            "observer.L has {} values, controller.a {}: need len(L) = len(a) + 2",
            n,
            a.len()
        ));
    }
    let finite = l.iter().chain(a).all(|x| x.is_finite());
    if !finite || !k2.is_finite() || !rho_max.is_finite() || rho_max < 0.0 || k2 < 0.0 {
        return fail("L, a, k2 >= 0 and rho_max >= 0 must be finite".into());
    }
    if let Some(s) = sigma_s {
        // sigma_S = 0 (a constant Delta): the ellipsoid shrinks to e = 0, bound 0
        if !s.is_finite() || s < 0.0 {
            return fail(format!("observer.sigma_S must be finite and >= 0, got {s}"));
        }
    }
    let ao = observer_companion(l);
    let beta = decay_upper(&ao);
    if !(beta.is_finite() && beta > 0.0) {
        return fail("A_o is not Hurwitz: no invariant ellipsoid".into());
    }
    let rho_up = upper_f64(rho_max).unwrap_or(rho_max);
    let rhos = [0.0, rho_up];
    let cs: Vec<Vec<f64>> = rhos.iter().map(|&r| error_functional(a, k2, r)).collect();
    let setup = Setup::new(&ao, &cs, n);
    // The same c(0), c(rho_up) exactly (a, k2 and rho_up are finite here).
    let Some(exact_cs) = exact_balanced_cs(a, k2, &rhos, &setup.k) else {
        return fail("a, k2 and rho_max must be finite".into());
    };
    let lam = golden_lambda(&setup, beta);
    let lyap_method = format!(
        "invariant ellipsoid P = X^-1, (A_o + lambda/2 I) X + X (A_o + lambda/2 I)^T = -(b b^T / lambda + w I) \
(Lyapunov equation in balanced coordinates, the minimal ellipsoid for this lambda), lambda by \
{}-point golden-section search, re-verified by exact rational LDL^T",
        GOLDEN_STEPS + 2
    );
    let sdp_method = format!(
        "invariant ellipsoid by Clarabel SDP at lambda from a {}-point golden-section search \
(Lyapunov equations; the SDP preconditioned by the Lyapunov-equation ellipsoid), re-verified by \
exact rational LDL^T",
        GOLDEN_STEPS + 2
    );
    let mut verified = None;
    let mut method = lyap_method;
    let mut solver = sdp::not_run(Some("Lyapunov-equation ellipsoid verified"));
    if opts.search == CertSearch::LyapunovFirst {
        verified = lyapunov_ellipsoid(&setup, &exact_cs, lam);
    }
    if verified.is_none() {
        let (out, res) = sdp_ellipsoid(&setup, &exact_cs, lam, opts);
        solver = out;
        method = if opts.search == CertSearch::LyapunovFirst {
            format!("{sdp_method} (the Lyapunov-equation ellipsoid was not verified)")
        } else {
            sdp_method
        };
        match res {
            Ok(g) => verified = Some(g),
            Err(why) => {
                return ThetaBound {
                    solver,
                    method,
                    lambda: Some(lam),
                    ..fail(why.into())
                }
            }
        }
    }
    let Some(g) = verified else {
        return fail("no invariant ellipsoid".into());
    };
    // sqrt(gamma), rounded up
    let per = {
        let r = g.sqrt();
        r * (1.0 + 1e-12) + f64::MIN_POSITIVE
    };
    let bound = sigma_s.map(|s| s * per);
    let passes = bound.map(|b| theta > b);
    let detail =
        match (bound, passes) {
            (Some(b), Some(ok)) => format!(
            "|E| <= {b:.4} after T_o (invariant ellipsoid, lambda = {lam:.4}); theta = {theta} {}",
            if ok { "exceeds it" } else { "is below it: fails" }
        ),
            _ => format!("|E| <= {per:.4} * sigma_S after T_o (observer.sigma_S not given)"),
        };
    ThetaBound {
        bound,
        bound_per_sigma: Some(per),
        sigma_s,
        lambda: Some(lam),
        verified: true,
        passes,
        method,
        solver,
        detail,
        sampled: None,
    }
}

/// The `lambda` of the smallest Lyapunov-equation ellipsoid: golden-section search in
/// `(0, 2 beta)`, truncated to a short dyadic (any `lambda` in the range is valid, a short one
/// keeps the exact check small).
fn golden_lambda(setup: &Setup, beta: f64) -> f64 {
    let eval = |lam: f64| {
        setup
            .ellipsoid(lam, 0.0)
            .filter(|x| cholesky(x).is_some())
            .map(|x| setup.gamma(&x))
            .filter(|g| g.is_finite())
            .unwrap_or(f64::INFINITY)
    };
    let (mut lo, mut hi) = (0.02 * beta, 1.98 * beta);
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = hi - phi * (hi - lo);
    let mut x2 = lo + phi * (hi - lo);
    let (mut f1, mut f2) = (eval(x1), eval(x2));
    for _ in 0..GOLDEN_STEPS {
        if f1 <= f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - phi * (hi - lo);
            f1 = eval(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + phi * (hi - lo);
            f2 = eval(x2);
        }
    }
    truncate_bits(if f1 <= f2 { x1 } else { x2 }, 20)
}

/// Clarabel's ellipsoid at `lambda` (preconditioned by the Lyapunov-equation ellipsoid when
/// there is one), exactly verified: the solver's answer and the verified `gamma`, or why there
/// is none (the solver found none, or its answer failed the exact re-check).
fn sdp_ellipsoid(
    setup: &Setup,
    exact_cs: &ExactCs,
    lam: f64,
    opts: &CertOptions,
) -> (SolverOutcome, Result<f64, &'static str>) {
    // `back`: `(L^{-1}, P_w)`, to map the whitened answer back exactly when the
    // floating-point map back (ill-conditioned at large p) loses the margin.
    let (ans, out, back) = match setup.whitened(lam) {
        Some((w, l, g0)) => {
            // P_b = L^{-T} P_w L^{-1}, gamma = g0 gamma_w
            let (ans, out) = solve_fixed(&w, lam, opts.margin_min);
            let li = lower_inverse(&l);
            let lit = transpose(&li);
            let back = ans.as_ref().map(|(pw, _)| (li.clone(), pw.clone()));
            let ans = ans.map(|(pw, g)| (matmul(&matmul(&lit, &pw), &li), g * g0));
            (ans, out, back)
        }
        None => {
            let (ans, out) = solve_fixed(setup, lam, opts.margin_min);
            (ans, out, None)
        }
    };
    let Some((pb, g)) = ans else {
        return (out, Err("no invariant ellipsoid found by the solver"));
    };
    let verified = verify_rounded(setup, exact_cs, lam, &pb, g).or_else(|| {
        let (li, pw) = back.as_ref()?;
        verify(setup, exact_cs, lam, &exact_congruence(li, pw)?, g)
    });
    let res = verified.ok_or("solver claimed, not verified: the exact re-check failed");
    (out, res)
}

/// Relative strictness margin of the ellipsoid LMI in the SDP (times `lambda`).
const ELLIPSOID_MARGIN: f64 = 1e-4;

/// Golden-section steps of the `lambda` line search (each one Lyapunov solve).
const GOLDEN_STEPS: usize = 16;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rational::to_f64;

    fn q(x: f64) -> BigRational {
        rational(x).unwrap()
    }

    fn value((m, e): &(BigInt, i64)) -> BigRational {
        let two = BigRational::from_integer(2.into());
        BigRational::from_integer(m.clone()) * two.pow(i32::try_from(*e).unwrap())
    }

    /// p = 3: `c = (0, a1 + (rho + k2) a2, a2 + rho + k2, 1)`, by hand in rationals; the exact
    /// vector (balanced by `2^k`) matches it, and differs from the `f64` one where that rounds.
    #[test]
    fn exact_error_functional_is_the_rational_one() {
        let (a, k2, rho) = ([0.1, 0.3], 0.7, 0.2);
        let k = [3, -1, 0, 2];
        let cs = exact_balanced_cs(&a, k2, &[0.0, rho], &k).unwrap();
        for (c, r) in cs.iter().zip([0.0, rho]) {
            let g = q(r) + q(k2);
            let want = [q(0.0), q(a[0]) + g.clone() * q(a[1]), q(a[1]) + g, q(1.0)];
            for ((got, w), ki) in c.iter().zip(&want).zip(k) {
                let two = BigRational::from_integer(2.into());
                assert_eq!(value(got), w.clone() * two.pow(ki));
            }
        }
        // The floating-point vector is a rounding of it (so the old re-check certified a
        // neighbouring c, not this one).
        let cf = error_functional(&a, k2, rho);
        let exact_c1 = q(a[0]) + (q(rho) + q(k2)) * q(a[1]);
        assert_ne!(q(cf[1]), exact_c1);
        assert!((to_f64(&exact_c1) - cf[1]).abs() < 1e-15);
    }

    #[test]
    fn dyadic_parts_only_for_power_of_two_denominators() {
        assert_eq!(dyadic_parts(&q(0.75)), Some((BigInt::from(3), -2)));
        assert_eq!(dyadic_parts(&q(12.0)), Some((BigInt::from(12), 0)));
        let third = BigRational::new(1.into(), 3.into());
        assert_eq!(dyadic_parts(&third), None);
    }
}
