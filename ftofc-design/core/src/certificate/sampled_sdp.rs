//! The Clarabel search of the sampled observer certificate (docs/MATH.md section 12) by
//! constraint generation: maximize the margin `t` of
//! `-(F_v^T P + P F_v) - dt F_v^T P F_v >= t I` over `I <= P <= kappa I` on a few *active*
//! vertices, then add the vertices the answer violates (floating point) and solve again. An
//! answer whose margin on every vertex is within 0.1 % of the active problem's optimum is
//! (near-)optimal for the full problem too (the full optimum is at most the active one); the
//! exact re-check on every vertex decides afterwards, as before. An infeasible active problem
//! proves the full one infeasible (fewer constraints). One solve with 41 PSD blocks of order 9
//! (p = 8) becomes two solves with 3 and 4 blocks (bench spec).

use super::dense::{identity, min_eig, Mat};
use super::sdp::{self, LmiProblem};
use super::small::Small;
use super::types::{CertOptions, SolverOutcome};

/// Vertices in the first active set.
const START: usize = 1;
/// Rounds that add one vertex (the worst violated); later rounds add as many as are active
/// (the worst violated), so a search ends after at most `ONE_BY_ONE + log2(vertices)` more
/// solves.
const ONE_BY_ONE: usize = 4;
/// Clarabel's gap and feasibility tolerance for the first try (the answer is only a candidate:
/// an interior point with a looser gap is as good for the exact re-check, and cheaper).
pub(super) const LOOSE_TOL: f64 = 1e-4;
/// Relative slack accepted on inactive vertices.
const SLACK: f64 = 1e-3;

/// `-(F^T E + E F + 2 beta E) - dt F^T E F` ([`Small::vertex_term`]; `NaN`s beyond order
/// [`MAX_N`](super::small::MAX_N), which no design reaches).
pub(super) fn vertex_term(f: &Mat<f64>, e: &Mat<f64>, beta: f64, dt: f64) -> Mat<f64> {
    match (Small::from_mat(f), Small::from_mat(e)) {
        (Some(f), Some(e)) => f.vertex_term(&e, beta, dt).to_mat(),
        _ => Mat::from_fn(f.nrows(), f.ncols(), |_, _| f64::NAN),
    }
}

/// One Clarabel solve on the vertex matrices `fw[v]`, `v` in `active`: the answer `P_w`, its
/// margin `t`, and the outcome.
fn solve_on(
    fw: &[Mat<f64>],
    active: &[usize],
    dt: f64,
    beta: f64,
    opts: &CertOptions,
    tol: Option<f64>,
) -> (Option<(Mat<f64>, f64)>, SolverOutcome) {
    let n = fw.first().map_or(0, |f| f.nrows());
    let ns = sdp::sym_count(n);
    let (basis, mut blocks) = sdp::bounded_p_blocks(n, opts.p_bound);
    for &v in active {
        let terms = basis
            .iter()
            .map(|(k, e)| (*k, vertex_term(&fw[v], e, beta, dt)))
            .collect();
        blocks.push(sdp::margin_block(n, terms, ns));
    }
    let mut c = vec![0.0; ns + 1];
    c[ns] = -1.0;
    let r = sdp::solve_with(
        &LmiProblem {
            nvar: ns + 1,
            c,
            blocks,
            scalars: vec![(-opts.margin_min, vec![(ns, 1.0)])],
        },
        tol,
        // no iterative refinement: the answer is only a candidate for the exact re-check,
        // and refinement cost a quarter of each solve (docs/PERFORMANCE.md, 2026-12-22)
        false,
    );
    let outcome = r.outcome();
    let ans = r.answer().map(|x| (sdp::sym_value(x, n), x[ns]));
    (ans, outcome)
}

/// Margins `lambda_min` of every vertex block at `P_w` (floating point).
fn margins(fw: &[Mat<f64>], pw: &Mat<f64>, dt: f64, beta: f64) -> Vec<f64> {
    fw.iter()
        .map(|f| min_eig(&vertex_term(f, pw, beta, dt)))
        .collect()
}

/// Indices of the `k` smallest values not yet in `taken` (NaN counts as smallest).
fn worst(values: &[f64], taken: &[usize], k: usize) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..values.len()).filter(|i| !taken.contains(i)).collect();
    let key = |i: &usize| {
        let v = values[*i];
        if v.is_nan() {
            f64::NEG_INFINITY
        } else {
            v
        }
    };
    idx.sort_by(|a, b| key(a).total_cmp(&key(b)));
    idx.truncate(k);
    idx
}

/// Maximizes the margin over `I <= P_w <= kappa I` and every vertex `fw` by constraint
/// generation (module doc), Clarabel's tolerances `tol` (`None`: its defaults). Returns `P_w`
/// (whitened coordinates) and the outcome of the last solve, with the iterations of every
/// solve added up.
pub(super) fn max_margin(
    fw: &[Mat<f64>],
    dt: f64,
    beta: f64,
    opts: &CertOptions,
    tol: Option<f64>,
) -> (Option<Mat<f64>>, SolverOutcome) {
    let n = fw.first().map_or(0, |f| f.nrows());
    // the vertex where the whitening `P_w = I` is worst, the two ends of the gain curve and L
    // (the vertices are ordered along the curve, L last)
    let mut active = worst(&margins(fw, &identity(n, 1.0), dt, beta), &[], START);
    for v in [0, fw.len().saturating_sub(2), fw.len().saturating_sub(1)] {
        if v < fw.len() && !active.contains(&v) {
            active.push(v);
        }
    }
    let mut iterations = 0;
    let mut round = 0;
    loop {
        let (ans, mut outcome) = solve_on(fw, &active, dt, beta, opts, tol);
        iterations += outcome.iterations;
        outcome.iterations = iterations;
        let Some((pw, t)) = ans else {
            return (None, outcome);
        };
        let m = margins(fw, &pw, dt, beta);
        let add = if round < ONE_BY_ONE { 1 } else { active.len() };
        let bad: Vec<usize> = worst(&m, &active, add)
            .into_iter()
            .filter(|&v| m[v].is_nan() || m[v] < t - SLACK * t.abs())
            .collect();
        if bad.is_empty() {
            return (Some(pw), outcome);
        }
        active.extend(bad);
        round += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 48 vertices `F_v = -I + 0.6 (cos t_v N_1 + sin t_v N_2) + 0.9 u_v w_v^T` (`N_1`, `N_2`
    /// nilpotent, `u_v`, `w_v` turning with `t_v`, so the vertices pull `P` different ways; the
    /// search takes several solves): the constraint-generation answer has, on every vertex, a
    /// margin within the slack of one solve on all 48 (an independent solve of the full
    /// problem, also without iterative refinement), and a vertex set with an unstable `F` ends
    /// in a proven infeasibility.
    #[test]
    fn generation_matches_the_full_solve_and_stops_on_infeasibility() {
        let n1 = Mat::from_fn(3, 3, |i, j| if j == i + 1 { 1.0 } else { 0.0 });
        let n2 = Mat::from_fn(3, 3, |i, j| if i == j + 1 { 1.0 } else { 0.0 });
        let fw: Vec<Mat<f64>> = (0..48)
            .map(|v| {
                let t = v as f64 * std::f64::consts::TAU / 48.0;
                let (c, s) = (t.cos(), t.sin());
                let u = [c, s * 0.6, s * 0.8];
                let w = [-s, c * 0.6, c * 0.8];
                Mat::from_fn(3, 3, |i, j| {
                    let d = if i == j { -1.0 } else { 0.0 };
                    d + 0.6 * (c * n1[(i, j)] + s * n2[(i, j)]) + 0.9 * u[i] * w[j]
                })
            })
            .collect();
        let (dt, opts) = (1e-3, CertOptions::default());
        let (pw, outcome) = max_margin(&fw, dt, 0.0, &opts, None);
        let pw = pw.expect("a common P exists");
        let all: Vec<usize> = (0..fw.len()).collect();
        let (full, _) = solve_on(&fw, &all, dt, 0.0, &opts, None);
        let (_, t_full) = full.expect("the full problem is feasible");
        let got = margins(&fw, &pw, dt, 0.0)
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        assert!(
            t_full > 0.0 && got >= t_full * (1.0 - 3.0 * SLACK),
            "{got} vs {t_full}"
        );
        assert!(outcome.iterations > 0);
        // one unstable vertex: no P >= I makes its block positive
        let mut bad = fw.clone();
        bad[17] = Mat::from_fn(3, 3, |i, j| if i == j { 0.5 } else { 0.0 });
        let (none, outcome) = max_margin(&bad, dt, 0.0, &opts, Some(LOOSE_TOL));
        assert!(none.is_none());
        assert!(
            super::super::sdp::proven_infeasible(&outcome),
            "{}",
            outcome.status
        );
    }

    #[test]
    fn worst_picks_smallest_untaken() {
        let v = [3.0, f64::NAN, -1.0, 0.5, 2.0];
        assert_eq!(worst(&v, &[], 2), vec![1, 2]);
        assert_eq!(worst(&v, &[1, 2], 2), vec![3, 4]);
    }
}
