//! The sampled observer certificate (docs/MATH.md section 12): one `P >= I` and `r < 1` with
//! `A_d^T P A_d <= r^2 P` for every `A_d = I + dt (A - g c^T)`, `g` in a polytope that provably
//! contains the gain schedule ([`super::sampled_hull`]).
//!
//! For a fixed `P`, `g -> ||P^{1/2} A_d(g) P^{-1/2}||` is convex (a norm of an affine map), so
//! the inequality on the vertices implies it on their convex hull. Writing
//! `r^2 = 1 - 2 dt beta` and `F = A - g c^T`,
//! `r^2 P - A_d^T P A_d = dt (-(F^T P + P F + 2 beta P) - dt F^T P F)`: linear in `P` for fixed
//! `beta` and vertex, and well scaled as `dt -> 0`. Search: Lyapunov-equation candidates first
//! (`A_o`'s solution and the trace-normalized average of the vertices' solutions, no SDP); when
//! none verifies, Clarabel maximizes the margin `t` of
//! `-(F_v^T P + P F_v) - dt F_v^T P F_v >= t I` over `I <= P <= kappa I` (balanced coordinates,
//! whitened by the Lyapunov solution of `A_o`), by constraint generation on a few vertices
//! with a loose tolerance ([`super::sampled_sdp`]), then, if that answer does not verify (and
//! Clarabel did not prove the active set infeasible), again with its default tolerances. The
//! best `P` is rounded to a dyadic grid and
//! re-verified exactly ([`super::sampled_exact`]) for `r` just above `sqrt(1 - 2 dt beta(P))`.
//! `dt_max`: for each candidate `P`, the largest step it still certifies (a generalized
//! eigenvalue per vertex), shrunk by 5 % and exactly verified there.

use super::balance;
use super::dense::{cholesky, lower_inverse, matmul, min_eig, transpose, Mat};
use super::observer::observer_companion;
use super::sampled_exact::{
    contracts_on, r_upper, scale_above_identity, scaled_vertices, ScaledVertex,
};
pub(crate) use super::sampled_hull::Span;
use super::sampled_hull::{gain_vertices, Vertex};
use super::sampled_sdp::{max_margin, LOOSE_TOL};
use super::sdp;
use super::search::lyap_shifted;
use super::small::Small;
use super::types::{CertOptions, SampledCertificate, SolverOutcome};
use super::verify::round_grid;
use crate::eig::to_rows;

/// Subinterval counts tried for the enclosure, coarse first.
pub(super) static PIECES: [usize; 2] = [4, 16];

/// The coordinates the SDP is posed in: balanced (`D = diag(2^k)`) and whitened by the
/// Cholesky factor `L` of the Lyapunov solution for `A_o` (`F_w = L^T F_b L^{-T}`).
pub(super) struct Frame {
    k: Vec<i32>,
    chol: Option<Mat<f64>>,
    /// The balanced and whitened vertex matrices `F_w`.
    fw: Vec<Mat<f64>>,
    /// The balanced vertex matrices `F_b`.
    fb: Vec<Mat<f64>>,
    /// The same on the stack, for the per-vertex heuristics (`None` beyond order 9).
    fs: Option<Vec<Small>>,
}

impl Frame {
    pub(super) fn new(l: &[f64], vertices: &[Vertex]) -> Self {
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
        let fs = fb.iter().map(Small::from_mat).collect();
        Self {
            k,
            chol,
            fw,
            fb,
            fs,
        }
    }

    /// `P_b = L P_w L^T`.
    fn balanced(&self, pw: &Mat<f64>) -> Mat<f64> {
        match &self.chol {
            Some(c) => matmul(&matmul(c, pw), &transpose(c)),
            None => pw.clone(),
        }
    }
}

/// Clarabel: maximize `t` with `I <= P_w <= kappa I` and every vertex block `>= t I`
/// (constraint generation, [`super::sampled_sdp`]); the answer as `P_b` (balanced coordinates).
fn sdp_at(
    frame: &Frame,
    dt: f64,
    beta: f64,
    opts: &CertOptions,
    tol: Option<f64>,
) -> (Option<Mat<f64>>, SolverOutcome) {
    let (pw, outcome) = max_margin(&frame.fw, dt, beta, opts, tol);
    (pw.map(|pw| frame.balanced(&pw)), outcome)
}

/// Half the smallest eigenvalue of `P^{-1/2} M_v P^{-1/2}` at every vertex, for a balanced
/// `P_b` at `dt` (`M_v` the vertex block at `beta = 0`); their minimum is the decay rate
/// `beta(P)`, and `r^2 = 1 - 2 dt beta` is the smallest contraction factor `P` certifies
/// (floating point; the exact check decides). Empty when `P_b` is not positive definite.
fn vertex_rates(frame: &Frame, pb: &Mat<f64>, dt: f64) -> Vec<f64> {
    let (Some(fs), Some(p)) = (&frame.fs, Small::from_mat(pb)) else {
        return Vec::new();
    };
    let Some(c) = p.cholesky() else {
        return Vec::new();
    };
    let ci = c.lower_inverse();
    fs.iter()
        .map(|f| 0.5 * ci.whitened_extremes(&f.vertex_term(&p, 0.0, dt)).0)
        .collect()
}

/// `beta(P)` from [`vertex_rates`] (`NaN` when there are none).
fn decay(rates: &[f64]) -> f64 {
    if rates.is_empty() {
        return f64::NAN;
    }
    rates.iter().copied().fold(f64::INFINITY, f64::min)
}

/// The vertex indices by rate, smallest (the likeliest to fail the exact check) first.
fn worst_first(rates: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..rates.len()).collect();
    order.sort_by(|a, b| rates[*a].total_cmp(&rates[*b]));
    order
}

/// The Lyapunov-equation candidates `P_b` (balanced): for `A_o` (the saturated gains) and the
/// average of the vertices' solutions, each normalized by its trace (a convex combination of
/// Lyapunov solutions is often a common one), unshifted and shifted by half the decay rate of
/// `A_o` (more robust to the gain variation). Cheap: no SDP.
pub(super) fn lyapunov_candidates(frame: &Frame) -> Vec<Mat<f64>> {
    let n = frame.fb.first().map_or(0, |f| f.nrows());
    let norm = |p: Mat<f64>| {
        let tr: f64 = (0..n).map(|i| p[(i, i)]).sum();
        Mat::from_fn(n, n, |i, j| p[(i, j)] / tr)
    };
    let decay = frame.fb.last().map_or(0.0, |f| match f.eigenvalues() {
        Ok(ev) => -ev.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max),
        Err(_) => 0.0,
    });
    let mut out = Vec::new();
    for h in [0.0, 0.5 * decay.max(0.0)] {
        // L is the last vertex
        if let Some((p, _)) = frame.fb.last().and_then(|f| lyap_shifted(f, h)) {
            out.push(norm(p));
        }
        let mut avg = Mat::<f64>::zeros(n, n);
        let mut all = true;
        for f in &frame.fb {
            match lyap_shifted(f, h) {
                Some((p, _)) => {
                    let p = norm(p);
                    avg = Mat::from_fn(n, n, |i, j| avg[(i, j)] + p[(i, j)]);
                }
                None => all = false,
            }
        }
        if all && cholesky(&avg).is_some() {
            out.push(avg);
        }
    }
    out
}

/// The largest step at which a fixed balanced `P_b` still certifies (floating point):
/// `min_v 1 / lambda_max(K_v^{-1/2} F_v^T P F_v K_v^{-1/2})`, `K_v = -(F_v^T P + P F_v)`, the
/// largest `dt` with `K_v - dt F_v^T P F_v > 0`; 0 when some `K_v` is not positive definite.
fn dt_limit(frame: &Frame, pb: &Mat<f64>) -> f64 {
    let (Some(fs), Some(p)) = (&frame.fs, Small::from_mat(pb)) else {
        return 0.0;
    };
    let mut best = f64::INFINITY;
    for f in fs {
        let Some(c) = f.vertex_term(&p, 0.0, 0.0).cholesky() else {
            return 0.0;
        };
        let ci = c.lower_inverse();
        let ftpf = f.t().mul(&p).mul(f);
        let lam = ci.whitened_extremes(&ftpf).1;
        if lam > 0.0 {
            best = best.min(1.0 / lam);
        }
    }
    best
}

/// A verified certificate at one `dt`.
pub(super) struct Verified {
    pub(super) p: Mat<f64>,
    pub(super) r: f64,
    pub(super) solver: SolverOutcome,
}

/// Rounds a balanced `P_b`, maps it back exactly, and tries to verify it exactly for `r`
/// from a few rates just below `beta` ([`decay`] of its [`vertex_rates`] `rates`), on the
/// vertices `scaled` at `dt`, worst first.
fn finish_at(
    frame: &Frame,
    pb: &Mat<f64>,
    rates: &[f64],
    dt: f64,
    scaled: Option<&[ScaledVertex]>,
) -> Option<(Mat<f64>, f64)> {
    let beta = decay(rates);
    if beta.is_nan() || beta <= 0.0 {
        return None;
    }
    let scaled = scaled?;
    let order = worst_first(rates);
    for bits in [26, 40, 53] {
        // the matrix verified is exactly the one reported (no exactness of the map needed)
        let q = balance::unmap(&round_grid(pb, bits), &frame.k);
        for f in [1.0 - 1e-6, 0.9, 0.5, 0.1] {
            let r = r_upper(dt, beta * f);
            if r.is_finite() && r < 1.0 && contracts_on(&q, r, order.iter().map(|&i| &scaled[i])) {
                let p = scale_above_identity(&q, min_eig(&q))?;
                return Some((p, r));
            }
        }
    }
    None
}

/// Search and exact verification at one `dt` on one enclosure: the Lyapunov candidates
/// `lyap` first (best decay rate first), Clarabel (margin at `beta = 0`) when none verifies.
/// Returns the certificate and the balanced `P_b` it came from.
pub(super) fn certify_at(
    frame: &Frame,
    lyap: &[Mat<f64>],
    vx: &[Vertex],
    dt: f64,
    opts: &CertOptions,
) -> Result<(Verified, Mat<f64>), SolverOutcome> {
    let scaled = scaled_vertices(vx, dt);
    let mut cands: Vec<(Vec<f64>, &Mat<f64>)> = lyap
        .iter()
        .map(|pb| (vertex_rates(frame, pb, dt), pb))
        .filter(|(r, _)| decay(r) > 0.0)
        .collect();
    cands.sort_by(|x, y| decay(&y.0).total_cmp(&decay(&x.0)));
    for (rates, pb) in &cands {
        if let Some((p, r)) = finish_at(frame, pb, rates, dt, scaled.as_deref()) {
            let solver = sdp::not_run(Some("Lyapunov-equation candidate verified"));
            return Ok((Verified { p, r, solver }, (*pb).clone()));
        }
    }
    // constraint generation with a loose tolerance first; when its answer does not verify
    // (or it finds none), again with Clarabel's default tolerances. An active problem Clarabel
    // proves infeasible (its infeasibility tolerance is not loosened) ends the search: the full
    // problem has more constraints.
    let mut failed = sdp::not_run(None);
    for tol in [Some(LOOSE_TOL), None] {
        let (pb, solver) = sdp_at(frame, dt, 0.0, opts, tol);
        let Some(pb) = pb else {
            let proven = sdp::proven_infeasible(&solver);
            failed = solver;
            if proven {
                break;
            }
            continue;
        };
        let rates = vertex_rates(frame, &pb, dt);
        match finish_at(frame, &pb, &rates, dt, scaled.as_deref()) {
            Some((p, r)) => return Ok((Verified { p, r, solver }, pb)),
            None => {
                failed = SolverOutcome {
                    status: format!("{} (its answer not verified)", solver.status),
                    iterations: solver.iterations,
                }
            }
        }
    }
    Err(failed)
}

/// The largest step with a verified certificate among the candidates' [`dt_limit`]s (the
/// verified `P_b` and the Lyapunov candidates `lyap`), shrunk by 5 % and exactly verified there
/// (stepping back to 80 % and 50 % when that fails); at least `dt` when `dt` is certified.
pub(super) fn dt_max(
    frame: &Frame,
    lyap: &[Mat<f64>],
    vx: &[Vertex],
    dt: f64,
    certified: Option<&Mat<f64>>,
) -> Option<f64> {
    let mut best: Option<(f64, &Mat<f64>)> = None;
    for pb in lyap.iter().chain(certified) {
        let h = dt_limit(frame, pb);
        if h.is_finite() && h > 0.0 && best.as_ref().is_none_or(|b| h > b.0) {
            best = Some((h, pb));
        }
    }
    let base = certified.map_or(0.0, |_| dt);
    if let Some((h, pb)) = best {
        for f in [0.95, 0.8, 0.5] {
            let cand = h * f;
            if cand <= base {
                continue;
            }
            let rates = vertex_rates(frame, pb, cand);
            let scaled = scaled_vertices(vx, cand);
            if finish_at(frame, pb, &rates, cand, scaled.as_deref()).is_some() {
                return Some(cand);
            }
        }
    }
    certified.map(|_| dt)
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
    sampled_certificate_on(Span::Saturated, coeffs, l, dt, opts)
}

/// [`sampled_certificate`] on the part `span` of the schedule (docs/MATH.md section 14).
pub(crate) fn sampled_certificate_on(
    span: Span,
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
    for &pieces in span.pieces(&PIECES) {
        let Some(vx) = gain_vertices(span, coeffs, l, pieces) else {
            out.detail = "gain polynomials or L not finite".into();
            return out;
        };
        let frame = Frame::new(l, &vx);
        let lyap = lyapunov_candidates(&frame);
        out.pieces = pieces;
        out.vertices = vx.len();
        match certify_at(&frame, &lyap, &vx, dt, opts) {
            Ok((v, pb)) => {
                out.dt_max = dt_max(&frame, &lyap, &vx, dt, Some(&pb));
                out.detail = format!(
                    "P >= I with A_d^T P A_d <= r^2 P, r = {:.10} (exact check), on {}, dt = {dt:e}; dt_max >= {:e}",
                    v.r,
                    span.text(pieces, vx.len()),
                    out.dt_max.unwrap_or(dt)
                );
                out.p = Some(to_rows(v.p.as_ref()));
                out.r = Some(v.r);
                out.verified = true;
                out.solver = v.solver;
                return out;
            }
            Err(s) => {
                // no common P can exist (rank-one jump at saturation): a finer enclosure
                // cannot help, go to the two phases
                let hopeless =
                    span == Span::Saturated && super::sampled_phases::jump_excludes_common(&vx);
                last = Some((frame, lyap, vx, s));
                if hopeless {
                    break;
                }
            }
        }
    }
    if let Some((frame, lyap, vx, s)) = last {
        out.dt_max = dt_max(&frame, &lyap, &vx, dt, None);
        out.solver = s;
        out.detail = format!(
            "no common P with A_d^T P A_d <= r^2 P, r < 1, on {} at dt = {dt:e}: solver status {}",
            span.text(out.pieces, out.vertices),
            out.solver.status
        );
    }
    if span == Span::Saturated {
        if let Some(two) = super::sampled_phases::two_phase(coeffs, l, dt, opts) {
            return two_phase_report(out, two);
        }
    }
    out
}

/// `out` (the failed common-`P` search) replaced by the verified two-phase certificate.
fn two_phase_report(
    mut out: SampledCertificate,
    two: super::sampled_phases::TwoPhase,
) -> SampledCertificate {
    let (c, s) = (&two.curve, &two.saturated);
    out.dt_max = match (c.dt_max, s.dt_max) {
        (Some(a), Some(b)) => Some(a.min(b)),
        _ => None,
    };
    out.pieces = two.pieces;
    out.vertices = c.vertices + 1;
    out.detail = format!(
        "two phases (no common P for the gain curve and L): P >= I with A_d^T P A_d <= r^2 P, r = {:.10}, on the gain curve ({} vertices, {} Bernstein pieces of [x_sat, 1]); P_sat >= I on L, r_sat = {:.10}; P_sat <= kappa P, kappa = {:.6e} (V grows by at most kappa once, at saturation); exact checks, dt = {:e}; dt_max >= {:e}",
        c.r,
        c.vertices,
        two.pieces,
        s.r,
        two.jump,
        out.dt,
        out.dt_max.unwrap_or(out.dt)
    );
    out.p = Some(to_rows(c.p.as_ref()));
    out.r = Some(c.r);
    out.saturated = Some(ftofc_document::SaturatedPhase {
        p: to_rows(s.p.as_ref()),
        r: s.r,
        jump: two.jump,
    });
    out.verified = true;
    out.solver = c.solver.clone();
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
    verify_sampled_on(Span::Saturated, p, r, coeffs, l, dt, pieces)
}

/// [`verify_sampled`] on the part `span` of the schedule.
pub(crate) fn verify_sampled_on(
    span: Span,
    p: &[Vec<f64>],
    r: f64,
    coeffs: &[Vec<f64>],
    l: &[f64],
    dt: f64,
    pieces: usize,
) -> bool {
    if !well_formed(p, r, l.len()) {
        return false;
    }
    let Some(vx) = gain_vertices(span, coeffs, l, pieces) else {
        return false;
    };
    contracts_exactly(p, r, &vx, dt)
}

/// A reported `P` of order `n` (every row of length `n`) and `r < 1` (not NaN).
fn well_formed(p: &[Vec<f64>], r: f64, n: usize) -> bool {
    p.len() == n && p.iter().all(|row| row.len() == n) && !r.is_nan() && r < 1.0
}

/// `P - I > 0` and `r^2 P - A_v^T P A_v > 0` exactly on every vertex of `vx` at `dt` (`p` of
/// the vertices' order, checked by the callers).
fn contracts_exactly(p: &[Vec<f64>], r: f64, vx: &[Vertex], dt: f64) -> bool {
    let n = p.len();
    let pm = Mat::from_fn(n, n, |i, j| p[i][j]);
    super::sampled_exact::above_identity(&pm)
        && scaled_vertices(vx, dt).is_some_and(|s| contracts_on(&pm, r, &s))
}

/// Re-verifies a reported two-phase certificate exactly (docs/MATH.md section 12): `P`, `r`
/// on the gain curve's enclosure with `pieces` subintervals (without `L`), `P_sat`, `r_sat`
/// on `L`, both `>= I`, and `P_sat <= kappa P` (`sat.jump`).
pub fn verify_two_phase(
    (p, r): (&[Vec<f64>], f64),
    sat: &ftofc_document::SaturatedPhase,
    coeffs: &[Vec<f64>],
    l: &[f64],
    dt: f64,
    pieces: usize,
) -> bool {
    let n = l.len();
    if !(well_formed(p, r, n) && well_formed(&sat.p, sat.r, n)) {
        return false;
    }
    let Some(mut vx) = gain_vertices(Span::Saturated, coeffs, l, pieces) else {
        return false;
    };
    let Some(lv) = vx.pop() else {
        return false;
    };
    let pm = Mat::from_fn(n, n, |i, j| p[i][j]);
    let ps = Mat::from_fn(n, n, |i, j| sat.p[i][j]);
    contracts_exactly(p, r, &vx, dt)
        && contracts_exactly(&sat.p, sat.r, &[lv], dt)
        && super::sampled_exact::dominates(&pm, &ps, sat.jump)
}

const METHOD: &str = "Bernstein enclosure of the gain polynomials on [x_lo, 1] (x_lo a dyadic \
rational below x_sat = 2/(1+e)) and L; Lyapunov-equation candidates (A_o, average over the \
vertices), else Clarabel SDP (PSD cone) in balanced coordinates whitened by the Lyapunov \
solution of A_o, maximizing the margin of -(F^T P + P F) - dt F^T P F at every vertex; P rounded to a dyadic grid, mapped back exactly, \
r^2 P - A_d^T P A_d > 0 and P - I > 0 re-verified by exact LDL^T (Bareiss) at every vertex";
