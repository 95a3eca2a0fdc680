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
//! eigenvalue per vertex), shrunk by 5 % and exactly verified there. The search at one
//! enclosure is [`super::sampled_search`]; this module tries the enclosures, falls back to the
//! two phases ([`super::sampled_phases`]) and re-verifies reported certificates.

use super::dense::Mat;
use super::sampled_exact::contracts_on;
pub(crate) use super::sampled_hull::Span;
use super::sampled_hull::{gain_vertices, Vertex};
use super::sampled_search::{certify_at, dt_max, lyapunov_candidates, Frame, PIECES};
use super::sdp;
use super::types::{CertOptions, SampledCertificate};
use crate::eig::to_rows;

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
            Ok((v, source)) => {
                out.dt_max = dt_max(&frame, &lyap, &vx, dt, Some(&source));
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
    // balanced like the search (any exponents are sound; these keep the numbers short)
    let k = vx.last().map_or(vec![0; n], |v| {
        super::balance::balance(&super::observer::observer_companion(&v.approx))
    });
    let rounded = super::sampled_rounded::round_vertices(vx, &k);
    super::sampled_exact::above_identity(&pm)
        && contracts_on(
            &pm,
            (r, dt),
            &k,
            vx.iter().zip(rounded.iter().map(Option::as_ref)),
        )
}

/// Re-verifies a reported two-phase certificate exactly (docs/MATH.md section 12): `P`, `r`
/// on the gain curve's enclosure with `pieces` subintervals (without `L`), `P_sat`, `r_sat`
/// on `L`, both `>= I`, and `P_sat <= kappa P` (`sat.jump`).
#[cfg_attr(not(feature = "internals"), allow(dead_code))]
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
