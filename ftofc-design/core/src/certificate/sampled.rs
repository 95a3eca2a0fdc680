//! The sampled observer certificate (docs/MATH.md section 12): one `P >= I` and `r < 1` with
//! `A_d^T P A_d <= r^2 P` for every `A_d = I + dt (A - g c^T)`, `g` in a polytope that provably
//! contains the gain schedule ([`super::sampled_hull`]).
//!
//! For a fixed `P`, `g -> ||P^{1/2} A_d(g) P^{-1/2}||` is convex (a norm of an affine map), so
//! the inequality on the vertices implies it on their convex hull. Writing
//! `r^2 = 1 - 2 dt beta` and `F = A - g c^T`,
//! `r^2 P - A_d^T P A_d = dt (-(F^T P + P F + 2 beta P) - dt F^T P F)`: linear in `P` for fixed
//! `beta` and vertex, and well scaled as `dt -> 0`. Search: Clarabel maximizes the margin `t` of
//! `-(F_v^T P + P F_v + 2 beta P) - dt F_v^T P F_v >= t I` over `I <= P <= kappa I` (balanced
//! coordinates, whitened by the Lyapunov solution of `A_o`), first at `beta = 0`, then a short
//! bisection on `beta`; the best `P` is rounded to a dyadic grid and re-verified exactly
//! ([`super::sampled_exact`]) for `r` rounded up. `dt_max` is bisected the same way (Clarabel
//! feasibility at `beta = 0`) and exactly verified at its end point.

use super::balance;
use super::dense::{cholesky, identity, lower_inverse, matmul, min_eig, transpose, Mat};
use super::observer::observer_companion;
use super::sampled_exact::{contracts_on, r_upper, scale_above_identity};
use super::sampled_hull::{gain_vertices, Vertex};
use super::sdp::{self, Block, LmiProblem};
use super::search::lyap_shifted;
use super::types::{CertOptions, SampledCertificate, SolverOutcome};
use super::verify::round_grid;
use crate::eig::to_rows;

/// Subinterval counts tried for the enclosure, coarse first.
const PIECES: [usize; 2] = [4, 16];
/// Clarabel bisection steps on `beta` (the decay rate behind `r`).
const BETA_STEPS: usize = 4;
/// Clarabel bisection steps on `dt` for `dt_max`.
const DT_STEPS: usize = 6;

/// The coordinates the SDP is posed in: balanced (`D = diag(2^k)`) and whitened by the
/// Cholesky factor `L` of the Lyapunov solution for `A_o` (`F_w = L^T F_b L^{-T}`).
struct Frame {
    k: Vec<i32>,
    chol: Option<Mat<f64>>,
    /// The balanced and whitened vertex matrices `F_w`.
    fw: Vec<Mat<f64>>,
    /// The balanced vertex matrices `F_b`.
    fb: Vec<Mat<f64>>,
}

impl Frame {
    fn new(l: &[f64], vertices: &[Vertex]) -> Self {
        let ao = observer_companion(l);
        let k = balance::balance(&ao);
        let chol = lyap_shifted(&balance::apply(&ao, &k), 0.0).map(|(_, c)| c);
        let fb: Vec<Mat<f64>> = vertices
            .iter()
            .map(|v| balance::apply(&observer_companion(&v.approx), &k))
            .collect();
        let fw = fb
            .iter()
            .map(|f| match &chol {
                Some(c) => matmul(&matmul(&transpose(c), f), &transpose(&lower_inverse(c))),
                None => f.clone(),
            })
            .collect();
        Self { k, chol, fw, fb }
    }

    /// `P_b = L P_w L^T`.
    fn balanced(&self, pw: &Mat<f64>) -> Mat<f64> {
        match &self.chol {
            Some(c) => matmul(&matmul(c, pw), &transpose(c)),
            None => pw.clone(),
        }
    }
}

/// `-(F^T E + E F + 2 beta E) - dt F^T E F`.
fn vertex_term(f: &Mat<f64>, e: &Mat<f64>, beta: f64, dt: f64) -> Mat<f64> {
    let ft = transpose(f);
    let fte = matmul(&ft, e);
    let ef = matmul(e, f);
    let ftef = matmul(&fte, f);
    Mat::from_fn(f.nrows(), f.ncols(), |i, j| {
        -(fte[(i, j)] + ef[(i, j)] + 2.0 * beta * e[(i, j)]) - dt * ftef[(i, j)]
    })
}

/// Clarabel: maximize `t` with `I <= P_w <= kappa I` and every vertex block `>= t I`; the
/// answer as `P_b` (balanced coordinates).
fn sdp_at(
    frame: &Frame,
    dt: f64,
    beta: f64,
    opts: &CertOptions,
) -> (Option<Mat<f64>>, SolverOutcome) {
    let n = frame.fw.first().map_or(0, |f| f.nrows());
    let ns = sdp::sym_count(n);
    let basis: Vec<(usize, Mat<f64>)> = (0..n)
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
                .map(|(v, e)| (*v, Mat::from_fn(n, n, |i, j| -e[(i, j)])))
                .collect(),
        },
    ];
    for f in &frame.fw {
        let mut terms: Vec<(usize, Mat<f64>)> = basis
            .iter()
            .map(|(v, e)| (*v, vertex_term(f, e, beta, dt)))
            .collect();
        terms.push((ns, identity(n, -1.0)));
        blocks.push(Block {
            dim: n,
            f0: Mat::zeros(n, n),
            terms,
        });
    }
    let mut c = vec![0.0; ns + 1];
    c[ns] = -1.0;
    let r = sdp::solve(&LmiProblem {
        nvar: ns + 1,
        c,
        blocks,
        scalars: vec![(-opts.margin_min, vec![(ns, 1.0)])],
    });
    let outcome = r.outcome();
    let pb = r.answer().map(|x| frame.balanced(&sdp::sym_value(x, n)));
    (pb, outcome)
}

/// The decay rate `beta(P) = min_v lambda_min(P^{-1/2} M_v P^{-1/2}) / 2` of a balanced `P_b`
/// at `dt` (`M_v` the vertex block at `beta = 0`): `r^2 = 1 - 2 dt beta` is the smallest
/// contraction factor `P` certifies (floating point; the exact check decides).
fn decay_of(frame: &Frame, pb: &Mat<f64>, dt: f64) -> f64 {
    let Some(c) = cholesky(pb) else {
        return f64::NAN;
    };
    let ci = lower_inverse(&c);
    let cit = transpose(&ci);
    frame
        .fb
        .iter()
        .map(|f| 0.5 * min_eig(&matmul(&matmul(&ci, &vertex_term(f, pb, 0.0, dt)), &cit)))
        .fold(f64::INFINITY, f64::min)
}

/// Largest `beta` any certificate could have: `r >= max_v spectral radius of A_v`.
fn decay_upper(frame: &Frame, dt: f64) -> f64 {
    let mut best = f64::INFINITY;
    for f in &frame.fb {
        let rad = match f.eigenvalues() {
            Ok(ev) => ev
                .iter()
                .map(|z| (1.0 + dt * z.re).hypot(dt * z.im))
                .fold(0.0, f64::max),
            Err(_) => f64::NAN,
        };
        best = best.min((1.0 - rad * rad) / (2.0 * dt));
    }
    best
}

/// Largest step at which every vertex's Euler matrix is Schur stable:
/// `min_v min_lambda -2 Re(lambda) / |lambda|^2` (0 when a vertex is not Hurwitz).
fn dt_upper(frame: &Frame) -> f64 {
    let mut best = f64::INFINITY;
    for f in &frame.fb {
        match f.eigenvalues() {
            Ok(ev) => {
                for z in ev.iter() {
                    let m2 = z.re * z.re + z.im * z.im;
                    best = best.min(if z.re < 0.0 { -2.0 * z.re / m2 } else { 0.0 });
                }
            }
            Err(_) => return 0.0,
        }
    }
    best
}

/// A verified certificate at one `dt`.
struct Verified {
    p: Mat<f64>,
    r: f64,
    solver: SolverOutcome,
}

/// Rounds a balanced `P_b`, maps it back exactly, and tries to verify it exactly for `r`
/// from a few rates just below `beta`.
fn finish_at(
    frame: &Frame,
    pb: &Mat<f64>,
    beta: f64,
    dt: f64,
    vx: &[Vertex],
) -> Option<(Mat<f64>, f64)> {
    if beta.is_nan() || beta <= 0.0 {
        return None;
    }
    for bits in [26, 40, 53] {
        // the matrix verified is exactly the one reported (no exactness of the map needed)
        let q = balance::unmap(&round_grid(pb, bits), &frame.k);
        for f in [1.0 - 1e-6, 0.9, 0.5, 0.1] {
            let r = r_upper(dt, beta * f);
            if r.is_finite() && r < 1.0 && contracts_on(&q, r, dt, vx) {
                let p = scale_above_identity(&q, min_eig(&q))?;
                return Some((p, r));
            }
        }
    }
    None
}

/// Search and exact verification at one `dt` on one enclosure; `steps` Clarabel bisection
/// steps on `beta`.
fn certify_at(
    frame: &Frame,
    vx: &[Vertex],
    dt: f64,
    steps: usize,
    opts: &CertOptions,
) -> Result<Verified, SolverOutcome> {
    let (pb0, solver0) = sdp_at(frame, dt, 0.0, opts);
    let Some(pb0) = pb0 else {
        return Err(solver0);
    };
    let mut best = (decay_of(frame, &pb0, dt), pb0, solver0);
    let (mut lo, mut hi) = (best.0.max(0.0), decay_upper(frame, dt));
    for _ in 0..steps {
        if !(hi.is_finite() && hi > lo) {
            break;
        }
        let mid = 0.5 * (lo + hi);
        match sdp_at(frame, dt, mid, opts) {
            (Some(pb), s) => {
                let b = decay_of(frame, &pb, dt);
                lo = mid.max(b);
                if b > best.0 {
                    best = (b, pb, s);
                }
            }
            _ => hi = mid,
        }
    }
    let (beta, pb, solver) = best;
    match finish_at(frame, &pb, beta, dt, vx) {
        Some((p, r)) => Ok(Verified { p, r, solver }),
        None => Err(SolverOutcome {
            status: format!("{} (its answer not verified)", solver.status),
            iterations: solver.iterations,
        }),
    }
}

/// The largest `dt'` with a verified certificate: Clarabel feasibility bisection between a
/// certified step (or 0) and [`dt_upper`], exactly verified at its end point (stepping back
/// towards the certified step when that fails).
fn dt_max(
    frame: &Frame,
    vx: &[Vertex],
    dt: f64,
    certified: bool,
    opts: &CertOptions,
) -> Option<f64> {
    let top = dt_upper(frame);
    let (mut lo, mut hi) = if certified {
        (dt, top)
    } else {
        (0.0, top.min(dt))
    };
    if !(hi.is_finite() && hi > lo) {
        return certified.then_some(dt);
    }
    let feasible = |h: f64| {
        sdp_at(frame, h, 0.0, opts)
            .0
            .is_some_and(|pb| decay_of(frame, &pb, h) > 0.0)
    };
    for _ in 0..DT_STEPS {
        let mid = 0.5 * (lo + hi);
        if feasible(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let base = if certified { dt } else { 0.0 };
    let mut cand = lo;
    for _ in 0..3 {
        if cand > base && certify_at(frame, vx, cand, 0, opts).is_ok() {
            return Some(cand);
        }
        cand = base + 0.5 * (cand - base);
    }
    certified.then_some(dt)
}

/// Searches and exactly verifies the sampled observer certificate for the gain polynomials
/// `coeffs` (ascending in `x = 1/mu_1`, as in the document), the saturated gains `L` and the
/// step `dt`, and bisects for `dt_max`. A function of `dt`, so callers can run it at several
/// steps.
///
/// ```
/// use ftofc_design_core::certificate::{sampled_certificate, CertOptions};
/// // Example 1 (p = 2, T_o = 5, L = (9, 26, 24)) at dt = 1e-3
/// let coeffs = vec![
///     vec![10.8, -0.9],
///     vec![37.88, -6.66, 0.36],
///     vec![43.056, -12.024, 1.368, -0.06],
/// ];
/// let c = sampled_certificate(&coeffs, &[9.0, 26.0, 24.0], 1e-3, &CertOptions::default());
/// assert!(c.verified && c.r.unwrap() < 1.0);
/// assert!(c.dt_max.unwrap() >= 1e-3);
/// ```
pub fn sampled_certificate(
    coeffs: &[Vec<f64>],
    l: &[f64],
    dt: f64,
    opts: &CertOptions,
) -> SampledCertificate {
    let mut out = SampledCertificate {
        dt,
        method: METHOD.into(),
        solver: sdp::not_run(None),
        ..SampledCertificate::default()
    };
    if !(dt.is_finite() && dt > 0.0) || l.is_empty() {
        out.detail = "dt must be finite and > 0, observer.L non-empty".into();
        return out;
    }
    let mut last = None;
    for pieces in PIECES {
        let Some(vx) = gain_vertices(coeffs, l, pieces) else {
            out.detail = "gain polynomials or L not finite".into();
            return out;
        };
        let frame = Frame::new(l, &vx);
        out.pieces = pieces;
        out.vertices = vx.len();
        match certify_at(&frame, &vx, dt, BETA_STEPS, opts) {
            Ok(v) => {
                out.dt_max = dt_max(&frame, &vx, dt, true, opts);
                out.detail = format!(
                    "P >= I with A_d^T P A_d <= r^2 P, r = {:.10} (exact check), on {} vertices ({pieces} Bernstein pieces of [x_sat, 1], and L), dt = {dt:e}; dt_max >= {:e}",
                    v.r,
                    vx.len(),
                    out.dt_max.unwrap_or(dt)
                );
                out.p = Some(to_rows(v.p.as_ref()));
                out.r = Some(v.r);
                out.verified = true;
                out.solver = v.solver;
                return out;
            }
            Err(s) => last = Some((frame, vx, s)),
        }
    }
    if let Some((frame, vx, s)) = last {
        out.dt_max = dt_max(&frame, &vx, dt, false, opts);
        out.solver = s;
        let hint = match out.dt_max {
            Some(h) => format!("a certificate exists for dt <= {h:.4e} with these gains (largest step found by bisection, exactly verified)"),
            None => "no step has a certificate with these gains: the observer's polynomial or the gain schedule needs changing".into(),
        };
        out.detail = format!(
            "no common P with A_d^T P A_d <= r^2 P, r < 1, on {} vertices ({} Bernstein pieces of [x_sat, 1], and L) at dt = {dt:e}: solver status {}\nhint: {hint}",
            out.vertices, out.pieces, out.solver.status
        );
    }
    out
}

#[cfg_attr(not(feature = "internals"), allow(dead_code))] // used by tests and `internals` users
/// Re-verifies a reported sampled certificate exactly: `P - I > 0` and
/// `r^2 P - A_v^T P A_v > 0` on every vertex of the enclosure with `pieces` subintervals, `r < 1`.
///
/// ```
/// use ftofc_design_core::certificate::{sampled_certificate, verify_sampled, CertOptions};
/// let coeffs = vec![vec![4.0, 0.5], vec![4.0, 0.2, 0.1]];
/// let c = sampled_certificate(&coeffs, &[4.0, 4.0], 1e-2, &CertOptions::default());
/// let p = c.p.clone().unwrap();
/// assert!(verify_sampled(&p, c.r.unwrap(), &coeffs, &[4.0, 4.0], 1e-2, c.pieces));
/// assert!(!verify_sampled(&p, 0.5, &coeffs, &[4.0, 4.0], 1e-2, c.pieces));
/// ```
pub fn verify_sampled(
    p: &[Vec<f64>],
    r: f64,
    coeffs: &[Vec<f64>],
    l: &[f64],
    dt: f64,
    pieces: usize,
) -> bool {
    let n = l.len();
    if p.len() != n || p.iter().any(|row| row.len() != n) || r.is_nan() || r >= 1.0 {
        return false;
    }
    let pm = Mat::from_fn(n, n, |i, j| p[i][j]);
    let Some(vx) = gain_vertices(coeffs, l, pieces) else {
        return false;
    };
    super::sampled_exact::above_identity(&pm) && contracts_on(&pm, r, dt, &vx)
}

const METHOD: &str = "Bernstein enclosure of the gain polynomials on [x_lo, 1] (x_lo a dyadic \
rational below x_sat = 2/(1+e)) and L; Clarabel SDP (PSD cone) in balanced coordinates whitened \
by the Lyapunov solution of A_o, maximizing the margin of -(F^T P + P F + 2 beta P) - dt F^T P F \
at every vertex, beta by bisection; P rounded to a dyadic grid, mapped back exactly, \
r^2 P - A_d^T P A_d > 0 and P - I > 0 re-verified by exact LDL^T (Bareiss) at every vertex";
