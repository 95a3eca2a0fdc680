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
use super::search::{lyap_shifted, lyap_solution};
use super::small::Small;
use super::types::{CertOptions, SolverOutcome};
use super::verify::round_grid;
use crate::eig::{companion_entry, CompanionForm};

/// Subinterval counts tried for the enclosure, coarse first.
pub(super) static PIECES: [usize; 2] = [4, 16];

/// The coordinates the SDP is posed in: balanced (`D = diag(2^k)`) and whitened by the
/// Cholesky factor `L` of the Lyapunov solution for `A_o` (`F_w = L^T F_b L^{-T}`).
pub(super) struct Frame {
    k: Vec<i32>,
    chol: Option<Mat<f64>>,
    /// The balanced and whitened vertex matrices `F_w`, formed when the SDP first needs them
    /// (the Lyapunov-equation candidates often verify without it).
    fw: std::cell::OnceCell<Vec<Mat<f64>>>,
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
        // D^{-1} F D for the observer companion F of each vertex, built directly (the same
        // products as `balance::apply(&observer_companion(g), &k)`)
        let fb: Vec<Mat<f64>> = vertices
            .iter()
            .map(|v| {
                let g = &v.approx;
                Mat::from_fn(g.len(), g.len(), |i, j| {
                    companion_entry(g, CompanionForm::FirstColumn, i, j) * 2f64.powi(k[j] - k[i])
                })
            })
            .collect();
        let fs = fb.iter().map(Small::from_mat).collect();
        let rounded = round_vertices(vertices, &k);
        Self {
            k,
            chol,
            fw: std::cell::OnceCell::new(),
            fb,
            fs,
            rounded,
        }
    }

    /// The whitened vertex matrices `F_w = L^T F_b L^{-T}` (`F_b` without `L`).
    fn whitened(&self) -> &[Mat<f64>] {
        self.fw.get_or_init(|| match &self.chol {
            Some(c) => {
                let (lt, lit) = (transpose(c), transpose(&lower_inverse(c)));
                self.fb
                    .iter()
                    .map(|f| matmul(&matmul(&lt, f), &lit))
                    .collect()
            }
            None => self.fb.clone(),
        })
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
    let (pw, outcome) = max_margin(frame.whitened(), dt, beta, opts, tol);
    (pw.map(|pw| frame.balanced(&pw)), outcome)
}

/// Half the smallest eigenvalue of `P^{-1/2} M_v P^{-1/2}` at every vertex, for a balanced
/// `P_b` at `dt` (`M_v` the vertex block at `beta = 0`); their minimum is the decay rate
/// `beta(P)`, and `r^2 = 1 - 2 dt beta` is the smallest contraction factor `P` certifies
/// (floating point; the exact check decides). Empty when `P_b` is not positive definite.
fn vertex_rates(frame: &Frame, pb: &Mat<f64>, dt: f64) -> Vec<f64> {
    Rater::new(frame, pb, dt).map_or_else(Vec::new, |r| (0..r.fs.len()).map(|v| r.at(v)).collect())
}

/// The rate of [`vertex_rates`] vertex by vertex, for one `P_b` and `dt`.
struct Rater<'a> {
    fs: &'a [Small],
    p: Small,
    ci: Small,
    dt: f64,
}

impl<'a> Rater<'a> {
    /// `None` when `P_b` is not positive definite (or beyond [`Small`]'s order).
    fn new(frame: &'a Frame, pb: &Mat<f64>, dt: f64) -> Option<Self> {
        let (fs, p) = (frame.fs.as_deref()?, Small::from_mat(pb)?);
        let ci = p.cholesky()?.lower_inverse();
        Some(Self { fs, p, ci, dt })
    }

    /// The rate at vertex `v`.
    fn at(&self, v: usize) -> f64 {
        0.5 * self
            .ci
            .whitened_extremes(&self.fs[v].vertex_term(&self.p, 0.0, self.dt))
            .0
    }
}

/// The Lyapunov candidates ranked as sorting them by [`decay`] (largest first, stable; those
/// with `beta(P) <= 0` left out) ranks them, with the rates of the first one, computed lazily:
/// a candidate whose rate at some vertex is below the best decay found so far ranks after that
/// one, so its other rates are only computed when the first one fails ([`Ranking::rest`]).
struct Ranking<'a> {
    frame: &'a Frame,
    lyap: &'a [Mat<f64>],
    dt: f64,
    /// Every candidate's rates where computed (`None`: pruned).
    rates: Vec<Option<Vec<f64>>>,
    best: Option<usize>,
}

impl<'a> Ranking<'a> {
    fn new(frame: &'a Frame, lyap: &'a [Mat<f64>], dt: f64) -> Self {
        let raters: Vec<Option<Rater>> = lyap.iter().map(|pb| Rater::new(frame, pb, dt)).collect();
        // not positive definite: no rates (left out of the ranking)
        let mut rates: Vec<Option<Vec<f64>>> =
            raters.iter().map(|r| r.is_none().then(Vec::new)).collect();
        let n = frame.fs.as_ref().map_or(0, Vec::len);
        let mut best: Option<(usize, f64, Vec<usize>)> = None;
        if n > 0 {
            // each one's rate at L (the last vertex, usually the slowest) bounds its decay:
            // the candidates with the largest bound first, so the others are pruned early
            let last = n - 1;
            let probe: Vec<f64> = raters
                .iter()
                .map(|r| r.as_ref().map_or(f64::NAN, |r| r.at(last)))
                .collect();
            let mut order: Vec<usize> = (0..lyap.len()).filter(|&i| raters[i].is_some()).collect();
            order.sort_by(|&x, &y| probe[y].total_cmp(&probe[x]));
            for i in order {
                let Some(rater) = &raters[i] else { continue };
                let mut mine = vec![f64::NAN; n];
                mine[last] = probe[i];
                let pruned = match &best {
                    // the best one's worst vertices first: the likeliest to be below its decay
                    Some((_, top, worst)) => {
                        mine[last] < *top
                            || worst.iter().filter(|&&v| v != last).any(|&v| {
                                mine[v] = rater.at(v);
                                mine[v] < *top
                            })
                    }
                    None => {
                        for (v, x) in mine.iter_mut().enumerate().take(last) {
                            *x = rater.at(v);
                        }
                        false
                    }
                };
                if pruned {
                    continue;
                }
                // ties go to the earlier candidate, as in a stable sort
                let d = decay(&mine);
                if d > 0.0
                    && best
                        .as_ref()
                        .is_none_or(|b| d > b.1 || (d == b.1 && i < b.0))
                {
                    best = Some((i, d, worst_first(&mine)));
                }
                rates[i] = Some(mine);
            }
        }
        Self {
            frame,
            lyap,
            dt,
            rates,
            best: best.map(|b| b.0),
        }
    }

    /// The first-ranked candidate and its rates.
    fn first(&self) -> Option<(&'a Mat<f64>, &[f64])> {
        let i = self.best?;
        Some((&self.lyap[i], self.rates[i].as_deref()?))
    }

    /// The other candidates in rank order, with their rates (the pruned ones' completed).
    fn rest(mut self) -> Vec<(Vec<f64>, &'a Mat<f64>)> {
        for (i, r) in self.rates.iter_mut().enumerate() {
            if r.is_none() {
                *r = Some(vertex_rates(self.frame, &self.lyap[i], self.dt));
            }
        }
        let mut cands: Vec<(usize, Vec<f64>)> = self
            .rates
            .into_iter()
            .enumerate()
            .filter_map(|(i, r)| r.map(|r| (i, r)))
            .filter(|(_, r)| decay(r) > 0.0)
            .collect();
        cands.sort_by(|x, y| decay(&y.1).total_cmp(&decay(&x.1)));
        cands
            .into_iter()
            .filter(|(i, _)| Some(*i) != self.best)
            .map(|(i, r)| (r, &self.lyap[i]))
            .collect()
    }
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
            .map(|f| lyap_solution(f, h).filter(positive_definite))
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
        if all && positive_definite(&avg) {
            out.push(avg);
        }
    }
    out
}

/// Numerically positive definite ([`cholesky`] succeeds; on the stack up to [`Small`]'s
/// order, the same arithmetic).
fn positive_definite(p: &Mat<f64>) -> bool {
    match Small::from_mat(p) {
        Some(s) => s.cholesky().is_some(),
        None => cholesky(p).is_some(),
    }
}

/// The largest step at which a fixed balanced `P_b` still certifies (floating point):
/// `min_v 1 / lambda_max(K_v^{-1/2} F_v^T P F_v K_v^{-1/2})`, `K_v = -(F_v^T P + P F_v)`, the
/// largest `dt` with `K_v - dt F_v^T P F_v > 0`; 0 when some `K_v` is not positive definite.
/// With the vertex where it is reached. Given `above = (h, v)`, vertex `v` goes first and the
/// search stops as soon as the limit is known to be `<= h` (the value returned is then only
/// an upper bound `<= h`).
fn dt_limit(frame: &Frame, pb: &Mat<f64>, above: Option<(f64, usize)>) -> (f64, usize) {
    let (Some(fs), Some(p)) = (&frame.fs, Small::from_mat(pb)) else {
        return (0.0, 0);
    };
    let first = above.map_or(0, |a| a.1).min(fs.len().saturating_sub(1));
    let order = std::iter::once(first).chain((0..fs.len()).filter(|&v| v != first));
    let mut best = (f64::INFINITY, first);
    for v in order.take(fs.len()) {
        let f = &fs[v];
        let Some(c) = f.vertex_term(&p, 0.0, 0.0).cholesky() else {
            return (0.0, v);
        };
        let ci = c.lower_inverse();
        let ftpf = f.t().mul(&p).mul(f);
        let lam = ci.whitened_extremes(&ftpf).1;
        if lam > 0.0 && 1.0 / lam < best.0 {
            best = (1.0 / lam, v);
        }
        if above.is_some_and(|a| best.0 <= a.0) {
            // cannot exceed the limit `above` (the caller's best so far)
            return best;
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

/// The balanced `P_b` a verified certificate came from, with its [`vertex_rates`] at `dt`.
pub(super) struct Source {
    pb: Mat<f64>,
    rates: Vec<f64>,
}

/// The fractions of `beta(P)` the exact check tries `r` at, sharpest first: for the reported
/// `r`, and for `dt_max` (where only the existence of some `r < 1` is claimed, so the looser
/// rates, which prove whatever the sharp ones prove, come first).
const SHARP: [f64; 4] = [1.0 - 1e-6, 0.9, 0.5, 0.1];
const ANY_R: [f64; 2] = [0.5, 0.1];

/// Rounds a balanced `P_b`, maps it back exactly, scales it exactly above `I`, and tries to
/// verify it exactly for `r` from the rates `fractions` of `beta` ([`decay`] of its
/// [`vertex_rates`] `rates`), on the vertices `vx` at `dt`, worst first.
fn finish_at(
    frame: &Frame,
    pb: &Mat<f64>,
    (rates, fractions): (&[f64], &[f64]),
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
        for &f in fractions {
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
) -> Result<(Verified, Source), SolverOutcome> {
    let lyapunov_verified = |(p, r): (Mat<f64>, f64), pb: &Mat<f64>, rates: &[f64]| {
        let solver = sdp::not_run(Some("Lyapunov-equation candidate verified"));
        let source = Source {
            pb: pb.clone(),
            rates: rates.to_vec(),
        };
        (Verified { p, r, solver }, source)
    };
    let ranking = Ranking::new(frame, lyap, dt);
    if let Some((pb, rates)) = ranking.first() {
        if let Some(v) = finish_at(frame, pb, (rates, &SHARP), dt, vx) {
            return Ok(lyapunov_verified(v, pb, rates));
        }
    }
    for (rates, pb) in ranking.rest() {
        if let Some(v) = finish_at(frame, pb, (&rates, &SHARP), dt, vx) {
            return Ok(lyapunov_verified(v, pb, &rates));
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
        match finish_at(frame, &pb, (&rates, &SHARP), dt, vx) {
            Some((p, r)) => return Ok((Verified { p, r, solver }, Source { pb, rates })),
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
    certified: Option<&Source>,
) -> Option<f64> {
    let mut best: Option<(f64, usize, &Mat<f64>)> = None;
    // the certified P_b is often one of the Lyapunov candidates: its limit is known then
    let twin = certified.is_some_and(|c| lyap.contains(&c.pb));
    let own = certified.filter(|_| !twin).map(|c| &c.pb);
    for pb in lyap.iter().chain(own) {
        let (h, v) = dt_limit(frame, pb, best.map(|b| (b.0, b.1)));
        if h.is_finite() && h > 0.0 && best.as_ref().is_none_or(|b| h > b.0) {
            best = Some((h, v, pb));
        }
    }
    let base = certified.map_or(0.0, |_| dt);
    if let Some((h, _, pb)) = best {
        // The rates at dt of the certified P_b are known. Each vertex's rate is concave in the
        // step (half the smallest eigenvalue of an affine function of it) and >= 0 at the limit
        // h, so on [dt, h] it is at least rate(dt) (h - cand) / (h - dt): a floating lower
        // bound at no cost, enough for dt_max, which claims only some r < 1. When it does
        // not verify, the rates at cand decide as before.
        let known = certified
            .filter(|c| c.pb == *pb && h > dt)
            .map(|c| &c.rates);
        for f in [0.95, 0.8, 0.5] {
            let cand = h * f;
            if cand <= base {
                continue;
            }
            if let Some(at_dt) = known {
                let scale = (h - cand) / (h - dt);
                let bound: Vec<f64> = at_dt.iter().map(|x| x * scale).collect();
                if finish_at(frame, pb, (&bound, &ANY_R), cand, vx).is_some() {
                    return Some(cand);
                }
            }
            let rates = vertex_rates(frame, pb, cand);
            if finish_at(frame, pb, (&rates, &ANY_R), cand, vx).is_some() {
                return Some(cand);
            }
        }
    }
    certified.map(|_| dt)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::certificate::sampled_hull::{gain_vertices, Span};

    /// The lazy ranking and the pruned step limits choose exactly what ranking and limiting
    /// every candidate in full does: Example 1 (p = 2) and a p = 4 schedule, at steps from
    /// tiny to beyond the Euler limit, on both enclosures.
    #[test]
    fn pruning_changes_no_choice() {
        let cases: [(Vec<Vec<f64>>, Vec<f64>); 2] = [
            (
                vec![
                    vec![10.8, -0.9],
                    vec![37.88, -6.66, 0.36],
                    vec![43.056, -12.024, 1.368, -0.06],
                ],
                vec![9.0, 26.0, 24.0],
            ),
            (
                vec![
                    vec![18.0, -3.0],
                    vec![130.0, -40.0, 2.0],
                    vec![470.0, -200.0, 30.0, -1.0],
                    vec![850.0, -450.0, 90.0, -8.0, 0.2],
                ],
                vec![15.0, 85.0, 225.0, 274.0],
            ),
        ];
        let (mut compared, mut pruned_any) = (0, 0);
        for (coeffs, l) in &cases {
            for pieces in PIECES {
                let vx = gain_vertices(Span::Saturated, coeffs, l, pieces).unwrap();
                let frame = Frame::new(l, &vx);
                let lyap = lyapunov_candidates(&frame);
                assert!(lyap.len() >= 2);
                for dt in [1e-6, 1e-3, 1e-2, 5e-2, 0.2, 1.0] {
                    // in full: every candidate's rates, stably sorted by decay
                    let mut full: Vec<(Vec<f64>, &Mat<f64>)> = lyap
                        .iter()
                        .map(|pb| (vertex_rates(&frame, pb, dt), pb))
                        .filter(|(r, _)| decay(r) > 0.0)
                        .collect();
                    full.sort_by(|x, y| decay(&y.0).total_cmp(&decay(&x.0)));
                    let ranking = Ranking::new(&frame, &lyap, dt);
                    pruned_any += ranking.rates.iter().filter(|r| r.is_none()).count();
                    let mut lazy: Vec<(Vec<f64>, &Mat<f64>)> = Vec::new();
                    if let Some((pb, rates)) = ranking.first() {
                        lazy.push((rates.to_vec(), pb));
                    }
                    lazy.extend(ranking.rest());
                    assert_eq!(lazy.len(), full.len(), "dt {dt}");
                    for (a, b) in lazy.iter().zip(&full) {
                        assert!(std::ptr::eq(a.1, b.1), "dt {dt}: order differs");
                        let same =
                            a.0.iter()
                                .zip(&b.0)
                                .all(|(x, y)| x.to_bits() == y.to_bits());
                        assert!(same, "dt {dt}: rates differ");
                    }
                    compared += full.len();
                }
                // the best step limit, every candidate in full against the pruned search
                let limits: Vec<f64> = lyap.iter().map(|pb| dt_limit(&frame, pb, None).0).collect();
                let mut best: Option<(f64, usize)> = None;
                let mut pruned: Option<(f64, usize, usize)> = None;
                for (i, pb) in lyap.iter().enumerate() {
                    let h = limits[i];
                    if h.is_finite() && h > 0.0 && best.is_none_or(|b| h > b.0) {
                        best = Some((h, i));
                    }
                    let (h, v) = dt_limit(&frame, pb, pruned.map(|b| (b.0, b.1)));
                    if h.is_finite() && h > 0.0 && pruned.is_none_or(|b| h > b.0) {
                        pruned = Some((h, v, i));
                    }
                }
                assert_eq!(best, pruned.map(|b| (b.0, b.2)));
                assert!(best.is_some());
            }
        }
        // the comparison is not vacuous: candidates were ranked and some were pruned
        assert!(compared > 20 && pruned_any > 5, "{compared} {pruned_any}");
    }
}
