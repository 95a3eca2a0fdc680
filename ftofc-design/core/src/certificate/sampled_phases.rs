//! The two-phase sampled observer certificate (docs/MATH.md section 12), tried when no common
//! `P` is found for the gain curve and `L` together. A common `P` cannot exist when the jump
//! of the gains at saturation, from `g(x_sat)` to `L`, is too large: `F(x_sat) - F_L` has rank
//! one, and a pair of Hurwitz matrices differing by rank one has a common quadratic Lyapunov
//! function only if `F(x_sat) F_L` has no negative real eigenvalue (Shorten and Narendra);
//! then no enclosure and no step helps. The schedule is used once in order, though: the gains
//! follow the curve until `T_o` and are `L` after it. So the certificate is
//! - `P >= I`, `r < 1` with `A_d^T P A_d <= r^2 P` on the gain curve's enclosure (without `L`),
//! - `P_sat >= I`, `r_sat < 1` with the same for the single matrix `A_L`,
//! - `P_sat <= kappa P` (the switch: `V` grows at most by `kappa`, once),
//!
//! each exactly verified, and `dt_max` is the smaller of the two phases' (each `P` verified at
//! a step certifies every shorter one: `||A_d(h)||_P` is convex in `h` and 1 at `h = 0`).

use super::dense::Mat;
use super::dyadic::ceil_bits;
use super::observer::observer_companion;
use super::sampled_exact::dominates;
use super::sampled_hull::{gain_vertices, Span, Vertex};
use super::sampled_search::{certify_at, dt_max, lyapunov_candidates, Frame, PIECES};
use super::small::Small;
use super::types::{CertOptions, SolverOutcome};

/// One exactly verified phase.
pub(super) struct Phase {
    pub p: Mat<f64>,
    pub r: f64,
    pub dt_max: Option<f64>,
    pub solver: SolverOutcome,
    pub vertices: usize,
}

/// A verified two-phase certificate.
pub(super) struct TwoPhase {
    pub curve: Phase,
    pub saturated: Phase,
    /// `kappa` with `P_sat <= kappa P` exactly.
    pub jump: f64,
    /// Bernstein pieces of the curve's enclosure.
    pub pieces: usize,
}

/// The certificate search of [`super::sampled`] on the vertices `vx` alone.
fn certify_phase(l: &[f64], vx: &[Vertex], dt: f64, opts: &CertOptions) -> Option<Phase> {
    let frame = Frame::new(l, vx);
    let lyap = lyapunov_candidates(&frame);
    let (v, source) = certify_at(&frame, &lyap, vx, dt, opts).ok()?;
    Some(Phase {
        dt_max: dt_max(&frame, &lyap, vx, dt, Some(&source)),
        p: v.p,
        r: v.r,
        solver: v.solver,
        vertices: vx.len(),
    })
}

/// The smallest `kappa` tried (from `lambda_max(P^{-1} Q)`, rounded up to 24 bits) with
/// `kappa P - Q > 0` exactly.
fn jump(p: &Mat<f64>, q: &Mat<f64>) -> Option<f64> {
    let c = Small::from_mat(p)?.cholesky()?;
    let ci = c.lower_inverse();
    let lam = ci.whitened_extremes(&Small::from_mat(q)?).1;
    if !(lam.is_finite() && lam > 0.0) {
        return None;
    }
    [1.0 + 1e-9, 1.001, 1.1, 2.0]
        .into_iter()
        .map(|f| ceil_bits(lam * f, 24))
        .find(|&k| dominates(p, q, k))
}

/// Whether `A - g c^T` is Hurwitz (floating eigenvalues) at the break points of the curve's
/// enclosure: vertex `s d` of `vx` (`pieces d + 1` points) is the curve itself at the left end
/// of piece `s`. Only decides whether the search is worth running.
fn curve_points_hurwitz(vx: &[Vertex], pieces: usize) -> bool {
    let d = vx.len().saturating_sub(1) / pieces.max(1);
    vx.iter()
        .step_by(d.max(1))
        .all(|v| hurwitz(&observer_companion(&v.approx)))
}

/// `m` Hurwitz by its floating eigenvalues (`false` when they cannot be computed).
fn hurwitz(m: &Mat<f64>) -> bool {
    match m.eigenvalues() {
        Ok(ev) => ev.iter().all(|z| z.re < 0.0),
        Err(_) => false,
    }
}

/// Whether the Shorten-Narendra condition (module doc) rules a common `P` out for the curve's
/// first point `g(x_lo)` (`vx[0]`, `x_lo` just below `x_sat`) and `L` (last in `vx`): both
/// Hurwitz and `F(x_lo) F_L` with a negative real eigenvalue (floating point; it only decides
/// that the finer common search is skipped).
pub(super) fn jump_excludes_common(vx: &[Vertex]) -> bool {
    let (Some(first), Some(last)) = (vx.first(), vx.last()) else {
        return false;
    };
    let (a, b) = (
        observer_companion(&first.approx),
        observer_companion(&last.approx),
    );
    if !(hurwitz(&a) && hurwitz(&b)) {
        return false;
    }
    match super::dense::matmul(&a, &b).eigenvalues() {
        Ok(ev) => ev
            .iter()
            .any(|z| z.re < 0.0 && z.im.abs() <= 1e-9 * z.re.abs()),
        Err(_) => false,
    }
}

/// The two-phase certificate for the gain polynomials `coeffs` and `L` at `dt`, or `None`
/// when a phase or the switch is not verified.
pub(super) fn two_phase(
    coeffs: &[Vec<f64>],
    l: &[f64],
    dt: f64,
    opts: &CertOptions,
) -> Option<TwoPhase> {
    for &pieces in &PIECES {
        let mut vx = gain_vertices(Span::Saturated, coeffs, l, pieces)?;
        let lv = vx.pop()?; // L is last
        if !curve_points_hurwitz(&vx, pieces) {
            // a frozen matrix of the curve itself is not Hurwitz: no common P for the curve
            return None;
        }
        let Some(curve) = certify_phase(l, &vx, dt, opts) else {
            continue;
        };
        // the first verified curve is the answer: L and the switch are decided once
        let sat = certify_phase(l, &[lv], dt, opts)?;
        let jump = jump(&curve.p, &sat.p)?;
        return Some(TwoPhase {
            curve,
            saturated: sat,
            jump,
            pieces,
        });
    }
    None
}
