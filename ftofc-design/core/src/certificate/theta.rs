//! A bound on the estimation-error terms that `theta` must dominate (SPEC section 5, eq. 45),
//! from an invariant-ellipsoid certificate instead of simulation.
//!
//! With the output-feedback law, `sigma' = -(rho_c + k2) sigma - theta sgn(sigmah) + E(t)` where
//! `E = c(rho_c)^T e` collects the estimation errors ([`error_functional`]). After `T_o` the
//! error obeys `e' = A_o e + b S` (`M = mu_o I`, so the `mu_o` factors cancel), `|S| <= sigma_S`.
//! If `P > 0`, `lambda > 0` and
//! `[[A_o^T P + P A_o + lambda P, P b], [b^T P, -lambda]] < 0`, then `V = e^T P e / sigma_S^2`
//! obeys `V' < -lambda (V - 1)`: the ellipsoid `V <= 1` is invariant and attracts every
//! trajectory exponentially, and on it `|E| <= sigma_S sqrt(c^T P^{-1} c)`. We minimize
//! `gamma >= c^T P^{-1} c` (Schur complement, at `rho = 0` and `rho = rho_max`; the bound is
//! convex in `rho`) for fixed `lambda` and line-search `lambda` in `(0, 2 beta*)`.
//!
//! What it decides: the reported `bound` holds for `t >= T_o` once `e` is in the ellipsoid
//! (always asymptotically, `limsup |E| <= bound`); `theta` passes when `theta > bound`.

use super::balance;
use super::exact::{ratio_to_f64, rational, rational_upper, RatMat};
use super::lyap::{companion_observer, min_eig, CertOptions, SolverOutcome};
use super::sdp::{self, Block, LmiProblem};
use clarabel::solver::SolverStatus;
use num_rational::BigRational;
use num_traits::{One, Zero};
use serde::Serialize;

/// Result of [`theta_bound`].
#[derive(Clone, Debug, Serialize)]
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
    /// Clarabel's answer at the chosen `lambda`.
    pub solver: SolverOutcome,
    /// One line for the report.
    pub detail: String,
}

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
    let p = a.len() + 1;
    let mut c = vec![0.0; p + 1];
    c[p] = 1.0;
    for (i, ai) in a.iter().enumerate() {
        c[i + 1] += ai;
    }
    if p >= 2 {
        let g = rho + k2;
        c[p - 1] += g;
        for i in 2..p {
            c[i - 1] += g * a[i - 1];
        }
    }
    c
}

struct Attempt {
    gamma: f64,
    p: Vec<f64>,
    status: SolverStatus,
    iterations: u32,
}

/// Minimizes `gamma` for fixed `lambda` in balanced coordinates; returns `P` mapped back.
fn solve_fixed(a: &[f64], cs: &[Vec<f64>], lambda: f64, k: &[i32], margin: f64) -> Attempt {
    let n = cs[0].len();
    let m = n + 1;
    let ab = balance::apply(a, n, k);
    let bb: Vec<f64> = (0..n)
        .map(|i| if i + 1 == n { 2f64.powi(-k[i]) } else { 0.0 })
        .collect();
    let ns = sdp::sym_count(n);
    let gvar = ns;
    let basis: Vec<(usize, usize, usize)> = (0..n)
        .flat_map(|j| (0..=j).map(move |i| (i, j)))
        .map(|(i, j)| (sdp::sym_index(i, j), i, j))
        .collect();
    // Block 1: -[[A^T E + E A + lambda E, E b], [b^T E, 0]] for each basis E, F0 = diag(0, lambda).
    let mut f0 = vec![0.0; m * m];
    f0[m * m - 1] = lambda;
    for i in 0..m {
        f0[i * m + i] -= margin;
    }
    let mut terms = Vec::new();
    for &(v, i, j) in &basis {
        let e = sdp::sym_basis(i, j, n);
        let mut f = vec![0.0; m * m];
        for r in 0..n {
            for c in 0..n {
                let mut s = lambda * e[r * n + c];
                for t in 0..n {
                    s += ab[t * n + r] * e[t * n + c] + e[r * n + t] * ab[t * n + c];
                }
                f[r * m + c] = -s;
            }
            let eb: f64 = (0..n).map(|t| e[r * n + t] * bb[t]).sum();
            f[r * m + n] = -eb;
            f[n * m + r] = -eb;
        }
        terms.push((v, f));
    }
    let mut blocks = vec![Block { dim: m, f0, terms }];
    // Schur blocks [[gamma, c_b^T], [c_b, P_b]] - margin I >= 0, c_b = D c.
    for c in cs {
        let cb: Vec<f64> = (0..n).map(|i| c[i] * 2f64.powi(k[i])).collect();
        let mut f0 = vec![0.0; m * m];
        for i in 0..n {
            f0[i + 1] = cb[i];
            f0[(i + 1) * m] = cb[i];
        }
        for i in 0..m {
            f0[i * m + i] -= margin;
        }
        let mut g = vec![0.0; m * m];
        g[0] = 1.0;
        let mut terms = vec![(gvar, g)];
        for &(v, i, j) in &basis {
            let mut f = vec![0.0; m * m];
            f[(i + 1) * m + j + 1] = 1.0;
            f[(j + 1) * m + i + 1] = 1.0;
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
    let ok = matches!(r.status, SolverStatus::Solved | SolverStatus::AlmostSolved)
        && r.x.iter().all(|x| x.is_finite());
    let p = balance::unmap(&sdp::sym_value(&r.x, n), n, k);
    Attempt {
        gamma: if ok { r.x[gvar] } else { f64::INFINITY },
        p,
        status: r.status,
        iterations: r.iterations,
    }
}

/// Exact check of the ellipsoid LMI (strict) and of `c^T P^{-1} c < gamma` for each `c`
/// (via `[[gamma, c^T], [c, P]] > 0`). Returns the verified `gamma` (the smallest of a few
/// candidates above the solver's value that passes).
fn verify(a: &[f64], cs: &[Vec<f64>], lambda: f64, p: &[f64], gamma: f64) -> Option<BigRational> {
    let n = cs[0].len();
    let m = n + 1;
    let pr = RatMat::from_f64(p, n)?;
    let ar = RatMat::from_f64(a, n)?;
    let lam = rational(lambda)?;
    let one = BigRational::one();
    let lyap = ar
        .transpose()
        .mul(&pr)
        .add_scaled(&one, &pr.mul(&ar))
        .add_scaled(&lam, &pr);
    // -[[lyap, P b], [b^T P, -lambda]] > 0, b = e_n
    let mut big = vec![BigRational::zero(); m * m];
    for i in 0..n {
        for j in 0..n {
            big[i * m + j] = -lyap.at(i, j).clone();
        }
        big[i * m + n] = -pr.at(i, n - 1).clone();
        big[n * m + i] = -pr.at(i, n - 1).clone();
    }
    big[m * m - 1] = lam;
    if !(RatMat { n: m, a: big }).is_positive_definite() {
        return None;
    }
    for f in [1.0 + 1e-9, 1.0 + 1e-6, 1.0 + 1e-3, 1.1, 2.0] {
        let g = rational(gamma * f)?;
        let all = cs.iter().all(|c| {
            let mut s = vec![BigRational::zero(); m * m];
            s[0] = g.clone();
            for i in 0..n {
                let ci = rational(c[i]).unwrap_or_default();
                s[i + 1] = ci.clone();
                s[(i + 1) * m] = ci;
                for j in 0..n {
                    s[(i + 1) * m + j + 1] = pr.at(i, j).clone();
                }
            }
            RatMat { n: m, a: s }.is_positive_definite()
        });
        if all {
            return Some(g);
        }
    }
    None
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
        solver: SolverOutcome {
            status: "not run".into(),
            iterations: 0,
        },
        detail,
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
        if !s.is_finite() || s <= 0.0 {
            return fail(format!("observer.sigma_S must be finite and > 0, got {s}"));
        }
    }
    let ao = companion_observer(l);
    let beta = {
        let m = faer::Mat::<f64>::from_fn(n, n, |i, j| ao[i * n + j]);
        m.eigenvalues()
            .map(|ev| -ev.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max))
            .unwrap_or(f64::NAN)
    };
    if !(beta.is_finite() && beta > 0.0) {
        return fail("A_o is not Hurwitz: no invariant ellipsoid".into());
    }
    let rho_up = rational_upper(rho_max)
        .map(|r| ratio_to_f64(&r))
        .unwrap_or(rho_max);
    let cs = vec![
        error_functional(a, k2, 0.0),
        error_functional(a, k2, rho_up),
    ];
    let k = balance::balance(&ao, n);
    let margin = opts.margin_min;
    // Golden-section search on lambda in (0, 2 beta).
    let eval = |lam: f64| solve_fixed(&ao, &cs, lam, &k, margin);
    let (mut lo, mut hi) = (0.02 * beta, 1.98 * beta);
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = hi - phi * (hi - lo);
    let mut x2 = lo + phi * (hi - lo);
    let (mut f1, mut f2) = (eval(x1), eval(x2));
    for _ in 0..14 {
        if f1.gamma <= f2.gamma {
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
    let (lam, best) = if f1.gamma <= f2.gamma {
        (x1, f1)
    } else {
        (x2, f2)
    };
    let solver = SolverOutcome {
        status: format!("{:?}", best.status),
        iterations: best.iterations,
    };
    let _ = min_eig;
    if !best.gamma.is_finite() {
        return ThetaBound {
            solver,
            ..fail("no invariant ellipsoid found by the solver".into())
        };
    }
    let Some(g) = verify(&ao, &cs, lam, &best.p, best.gamma) else {
        return ThetaBound {
            solver,
            lambda: Some(lam),
            ..fail("solver claimed, not verified: the exact re-check failed".into())
        };
    };
    // sqrt(gamma), rounded up
    let per = {
        let gf = ratio_to_f64(&g);
        let r = gf.sqrt();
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
        solver,
        detail,
    }
}
