//! The search for the sampled observer certificate at one enclosure and one step (docs/MATH.md
//! section 12): the coordinates it is posed in ([`Frame`]), the Lyapunov-equation candidates, the
//! Clarabel search by constraint generation ([`super::sampled_sdp`]), the exact verification of
//! a candidate ([`super::sampled_exact`]) and the largest certified step `dt_max`. Used by the
//! common certificate ([`super::sampled`]) and by each phase of the two-phase one
//! ([`super::sampled_phases`]).

use super::balance;
use super::dense::{cholesky, lower_inverse, matmul, min_eig, transpose, Mat};
use super::observer::observer_companion;
use super::sampled_exact::{contracts_on, r_upper, scale_above_identity};
use super::sampled_hull::Vertex;
use super::sampled_rounded::{round_vertices, Rounded};
use super::sampled_sdp::{max_margin, LOOSE_TOL};
use super::sdp;
use super::search::lyap_shifted;
use super::small::Small;
use super::types::{CertOptions, SolverOutcome};
use super::verify::round_grid;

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
    /// The vertices rounded for the fast exact test (balanced by `k`).
    rounded: Vec<Option<Rounded>>,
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
        let rounded = round_vertices(vertices, &k);
        Self {
            k,
            chol,
            fw,
            fb,
            fs,
            rounded,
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
    let trace = |p: &Mat<f64>| -> f64 { (0..n).map(|i| p[(i, i)]).sum() };
    let decay = frame.fb.last().map_or(0.0, |f| match f.eigenvalues() {
        Ok(ev) => -ev.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max),
        Err(_) => 0.0,
    });
    let mut out = Vec::new();
    for h in [0.0, 0.5 * decay.max(0.0)] {
        let ps: Vec<Option<Mat<f64>>> = frame
            .fb
            .iter()
            .map(|f| lyap_shifted(f, h).map(|(p, _)| p))
            .collect();
        // L is the last vertex: its solution over its trace is a candidate by itself
        if let Some(Some(p)) = ps.last() {
            let tr = trace(p);
            out.push(Mat::from_fn(n, n, |i, j| p[(i, j)] / tr));
        }
        // the average of every vertex's solution over its trace, accumulated in place
        let mut avg = Mat::<f64>::zeros(n, n);
        let mut all = true;
        for p in &ps {
            match p {
                Some(p) => {
                    let tr = trace(p);
                    for j in 0..n {
                        for i in 0..n {
                            avg[(i, j)] += p[(i, j)] / tr;
                        }
                    }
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

/// Rounds a balanced `P_b`, maps it back exactly, scales it exactly above `I`, and tries to
/// verify it exactly for `r` from a few rates just below `beta` ([`decay`] of its
/// [`vertex_rates`] `rates`), on the vertices `vx` at `dt`, worst first.
fn finish_at(
    frame: &Frame,
    pb: &Mat<f64>,
    rates: &[f64],
    dt: f64,
    vx: &[Vertex],
) -> Option<(Mat<f64>, f64)> {
    let beta = decay(rates);
    if beta.is_nan() || beta <= 0.0 || vx.len() != frame.rounded.len() {
        return None;
    }
    let order = worst_first(rates);
    for bits in [26, 40, 53] {
        // the matrix verified is exactly the one reported (no exactness of the map needed);
        // the inequality is homogeneous in P, so a power-of-two scale changes nothing
        let q = balance::unmap(&round_grid(pb, bits), &frame.k);
        let Some(p) = scale_above_identity(&q, min_eig(&q)) else {
            continue;
        };
        for f in [1.0 - 1e-6, 0.9, 0.5, 0.1] {
            let r = r_upper(dt, beta * f);
            let worst = order.iter().map(|&i| (&vx[i], frame.rounded[i].as_ref()));
            if r.is_finite() && r < 1.0 && contracts_on(&p, (r, dt), &frame.k, worst) {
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
    let mut cands: Vec<(Vec<f64>, &Mat<f64>)> = lyap
        .iter()
        .map(|pb| (vertex_rates(frame, pb, dt), pb))
        .filter(|(r, _)| decay(r) > 0.0)
        .collect();
    cands.sort_by(|x, y| decay(&y.0).total_cmp(&decay(&x.0)));
    for (rates, pb) in &cands {
        if let Some((p, r)) = finish_at(frame, pb, rates, dt, vx) {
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
        match finish_at(frame, &pb, &rates, dt, vx) {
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
            if finish_at(frame, pb, &rates, cand, vx).is_some() {
                return Some(cand);
            }
        }
    }
    certified.map(|_| dt)
}
