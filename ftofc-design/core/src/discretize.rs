//! Explicit-Euler discretization check of the observer error dynamics (beyond the paper).
//!
//! The runtime advances `e' = (A - g(t) c^T) e` by `e_{k+1} = (I + dt (A - g(t_k) c^T)) e_k`.
//! The frozen matrix must have spectral radius below 1 at every `t` in `[0, T_o]` and after
//! saturation (`g = L`). Its eigenvalues are `1 + dt lambda` for the eigenvalues `lambda` of
//! `A - g c^T`, which is how they are computed (more accurate than forming `I + dt F`).

use crate::eig::EigError;
use crate::error::{echo_num, Error};
use crate::gains::gains_from_polynomials;
use crate::spec::Spec;

/// Largest magnitude a coefficient of the gain schedule's polynomials `g_i(x)` may have (so
/// `|g_i(t)| <= (deg + 1) MAX_SCHEDULE` on `[0, T_o)`, where `x <= 1`). The frozen matrices of
/// the Euler check are companion matrices of `g(t)`; above about 1e75 their entries span so many
/// decades that the (unbalanced) Schur iteration stops converging (measured over `p = 3..8`,
/// `m = 0, 32`, `T_o = 1e-3 .. 1e-20`), so the limit keeps fifteen decades of margin. The
/// schedule grows like `(k / T_o)^i`: a small observer `T` at high `p` is what reaches it.
pub const MAX_SCHEDULE: f64 = 1e60;

/// Number of uniformly spaced times in `[0, T_o]` at which the frozen matrix is checked.
pub const SAMPLES: usize = 33;

/// Most implicit double-shift QR sweeps the Schur iteration of one `n x n` frozen matrix may
/// take, per row: `QR_SWEEPS_PER_ROW * n` in all (LAPACK's `dhseqr` allows 30 per eigenvalue;
/// a well-posed companion matrix converges in 2 to 4). Without a bound a badly scaled matrix
/// (entries spanning 1e80) made nalgebra iterate forever; now it is [`EigError::NoConvergence`].
pub const QR_SWEEPS_PER_ROW: usize = 30;

/// Result of the discretization check.
#[derive(Clone, Debug, PartialEq)]
pub struct Discretization {
    /// Largest spectral radius seen.
    pub max_spectral_radius: f64,
    /// Time where it occurred; `None` means after saturation (`t >= T_o`, `g = L`).
    pub worst_t: Option<f64>,
    /// Spectral radius after saturation.
    pub saturated_radius: f64,
    /// Times checked in `[0, T_o]` (plus the saturated matrix), per period.
    pub samples: usize,
    /// The period of the worst matrix (an end of `dt_range`, or `dt`).
    pub dt: f64,
}

impl Discretization {
    /// True when every frozen matrix is a contraction in spectral radius.
    pub fn stable(&self) -> bool {
        self.max_spectral_radius < 1.0
    }
}

/// Spectral radius of `I + dt (A - g c^T)`. nalgebra's Schur (`complex_eigenvalues`) is used here
/// because it is about 10x faster than faer's general eigen-solver at these sizes (9x9: 13 us vs
/// 120 us, measured with `cargo run --release -p ftofc-design-core --example prof`), and this runs
/// for every frozen matrix; the reported eigenvalues of `A_o` and `C_a` come from faer. nalgebra
/// is an implementation detail of this one function (the companion matrix of
/// `companion_matrix(g, CompanionForm::FirstColumn)`, built directly as nalgebra's): its Schur
/// iteration fixes the bits of the reported `max_spectral_radius`.
fn euler_radius(g: &[f64], dt: f64) -> Result<f64, EigError> {
    let n = g.len();
    if g.iter().any(|v| !v.is_finite()) {
        return Err(EigError::NoConvergence(n));
    }
    let entry = |i: usize, j: usize| {
        if j == 0 {
            -g[i]
        } else if j == i + 1 {
            1.0
        } else {
            0.0
        }
    };
    let iters = QR_SWEEPS_PER_ROW * n.max(1);
    let radius = |z: &nalgebra::Complex<f64>| (1.0 + dt * z.re).hypot(dt * z.im);
    // The orders of the specs (2..=9) on the stack, the same iteration (and bits) as the
    // heap-allocated matrix below: `DMatrix::complex_eigenvalues` without its unbounded loop.
    macro_rules! on_stack {
        ($($k:literal)*) => {
            match n {
                $($k => nalgebra::linalg::Schur::try_new(
                    nalgebra::SMatrix::<f64, $k, $k>::from_fn(entry),
                    f64::EPSILON,
                    iters,
                )
                .map(|s| s.complex_eigenvalues().iter().map(radius).fold(0.0, f64::max)),)*
                _ => nalgebra::linalg::Schur::try_new(
                    nalgebra::DMatrix::from_fn(n, n, entry),
                    f64::EPSILON,
                    iters,
                )
                .map(|s| s.complex_eigenvalues().iter().map(radius).fold(0.0, f64::max)),
            }
        };
    }
    let r = on_stack!(2 3 4 5 6 7 8 9).ok_or(EigError::NoConvergence(n))?;
    if r.is_finite() {
        Ok(r)
    } else {
        Err(EigError::NoConvergence(n))
    }
}

/// Refuses (as a bad `observer.T`, exit 2) a gain schedule with a coefficient that is not
/// finite or exceeds [`MAX_SCHEDULE`]: the f64 checks on it would mean nothing.
pub(crate) fn schedule_in_range(spec: &Spec, coeffs: &[Vec<f64>]) -> Result<(), Error> {
    let worst = coeffs
        .iter()
        .enumerate()
        .flat_map(|(i, c)| c.iter().map(move |v| (i, v.abs())))
        .find(|(_, v)| !v.is_finite() || *v > MAX_SCHEDULE);
    let Some((i, v)) = worst else { return Ok(()) };
    Err(Error::Invalid {
        origin: spec.origin.clone(),
        field: "observer.T".into(),
        rule: format!(
            "= {} is too small for p = {}, m = {} and these observer gains: the gain schedule g_{}(t) has a coefficient of magnitude {:.3e} (it grows like ((p + m + 1)/T)^i), above the {MAX_SCHEDULE:e} where f64 eigenvalues of its frozen matrices mean anything; use a larger observer.T (or smaller L / bandwidth, or smaller m)",
            echo_num(spec.observer.t.value),
            spec.p,
            spec.m,
            i + 1,
            v,
        ),
    })
}

/// Checks the Euler-discretized observer at step `dt` for the gain polynomials `coeffs` (valid
/// on `[0, T_o)`) and the saturated gains `l`.
pub fn check_euler(
    coeffs: &[Vec<f64>],
    l: &[f64],
    t_o: f64,
    dt: f64,
) -> Result<Discretization, EigError> {
    let saturated_radius = euler_radius(l, dt)?;
    let mut worst = (saturated_radius, None);
    for s in 0..SAMPLES {
        // The last sample sits just before T_o (the polynomials hold on [0, T_o)).
        let t = t_o * s as f64 / (SAMPLES - 1) as f64 * (1.0 - 1e-12);
        let r = euler_radius(&gains_from_polynomials(coeffs, t, t_o), dt)?;
        if r > worst.0 {
            worst = (r, Some(t));
        }
    }
    Ok(Discretization {
        max_spectral_radius: worst.0,
        worst_t: worst.1,
        saturated_radius,
        samples: SAMPLES + 1,
        dt,
    })
}

/// The periods the sampled-data checks run at: the two ends of the spec's `dt_range`, or `dt`
/// alone. Both ends suffice for the whole range (docs/MATH.md section 13: the frozen radius
/// grows with `dt` for a Hurwitz `F`, and the scaled sampled LMI is affine in `1/dt`). The hook
/// for every per-period check (the sampled certificate loops over these too).
pub fn sampled_periods(spec: &crate::Spec) -> Vec<f64> {
    match spec.dt_range {
        Some([lo, hi]) if lo < hi => vec![lo, hi],
        _ => vec![spec.dt.value],
    }
}

/// [`check_euler`] at each of `periods` (see [`sampled_periods`]): the worst of them (the
/// first on ties, so a single period is exactly `check_euler`).
pub fn check_euler_range(
    coeffs: &[Vec<f64>],
    l: &[f64],
    t_o: f64,
    periods: &[f64],
) -> Result<Discretization, EigError> {
    let mut worst: Option<Discretization> = None;
    for &dt in periods {
        let d = check_euler(coeffs, l, t_o, dt)?;
        if worst
            .as_ref()
            .is_none_or(|w| d.max_spectral_radius > w.max_spectral_radius)
        {
            worst = Some(d);
        }
    }
    match worst {
        Some(w) => Ok(w),
        None => Err(EigError::NoConvergence(l.len())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eig::{companion_matrix, CompanionForm};

    #[test]
    fn scalar_case_is_analytic() {
        // n = 1 (not used by specs, but the formula holds): radius |1 - dt g|.
        let d = check_euler(&[vec![3.0]], &[3.0], 1.0, 0.1).unwrap();
        assert!((d.max_spectral_radius - 0.7).abs() < 1e-12);
        let d = check_euler(&[vec![30.0]], &[30.0], 1.0, 0.1).unwrap();
        assert!((d.max_spectral_radius - 2.0).abs() < 1e-12 && !d.stable());
    }

    #[test]
    fn nalgebra_radius_agrees_with_faer_eigenvalues() {
        let g = [16.0, 89.0, 174.0, 3.0];
        let a = companion_matrix(&g, CompanionForm::FirstColumn);
        let ev = crate::eig::eigenvalues(a.as_ref()).unwrap();
        let dt = 0.01;
        let faer_r = ev
            .iter()
            .map(|z| (1.0 + dt * z[0]).hypot(dt * z[1]))
            .fold(0.0, f64::max);
        assert!((euler_radius(&g, dt).unwrap() - faer_r).abs() < 1e-12);
    }

    #[test]
    fn double_root_radius() {
        // (s + 2)^2 -> L = (4, 4): Euler eigenvalues 1 - 2 dt (double).
        let d = check_euler(
            &[vec![4.0, 0.0], vec![4.0, 0.0, 0.0]],
            &[4.0, 4.0],
            1.0,
            0.01,
        )
        .unwrap();
        assert!((d.max_spectral_radius - 0.98).abs() < 1e-6, "{d:?}");
    }
}
