//! Floating-point eigenvalues (faer) and their cross-check against the exact decisions.
//!
//! The exact Routh-Hurwitz result is the one that counts; eigenvalues are computed to report
//! them and to catch a wrong exact decision. A root of multiplicity `k` is perturbed by about
//! `eps^(1/k)` relative to its size, so the agreement tolerance follows from the exact
//! multiplicity (see [`agreement_tolerance`]).

use faer::{Mat, MatRef};

pub use ftofc_document::Eigenvalue;

/// Errors of the floating-point eigen-solver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EigError {
    /// The QR iteration did not converge or the matrix holds non-finite entries.
    #[error(
        "eigenvalue computation failed for a {0}x{0} matrix (non-finite entries or no convergence)"
    )]
    NoConvergence(usize),
}

/// Eigenvalues of a square matrix, sorted by decreasing real part then decreasing imaginary
/// part.
///
/// ```
/// use ftofc_design_core::eig::{companion_matrix, eigenvalues, CompanionForm};
/// let ev = eigenvalues(companion_matrix(&[2.0, 3.0], CompanionForm::LastRow).as_ref()).unwrap();
/// assert!((ev[0][0] + 1.0).abs() < 1e-12 && (ev[1][0] + 2.0).abs() < 1e-12);
/// ```
pub fn eigenvalues(m: MatRef<'_, f64>) -> Result<Vec<Eigenvalue>, EigError> {
    let n = m.nrows();
    if n == 0 {
        return Ok(Vec::new());
    }
    if (0..n).any(|j| m.col(j).iter().any(|v| !v.is_finite())) {
        return Err(EigError::NoConvergence(n));
    }
    let ev = m.eigenvalues().map_err(|_| EigError::NoConvergence(n))?;
    let mut out: Vec<Eigenvalue> = ev.iter().map(|z| [z.re, z.im]).collect();
    if out.iter().flatten().any(|v| !v.is_finite()) {
        return Err(EigError::NoConvergence(n));
    }
    out.sort_by(|a, b| b[0].total_cmp(&a[0]).then(b[1].total_cmp(&a[1])));
    Ok(out)
}

/// Where a companion matrix holds its coefficients; both forms have ones on the
/// super-diagonal and the characteristic polynomial `s^n + c[n-1] s^{n-1} + ... + c[0]` (for
/// [`CompanionForm::FirstColumn`] with `c` read from the top: `c[0]` is the `s^{n-1}`
/// coefficient).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CompanionForm {
    /// Last row `-c` (`c` ascending, without the leading 1): the sliding surface's `C_a`.
    LastRow,
    /// First column `-c`: the observer's error matrix `A_o = A - L c^T` (`A` the shift matrix,
    /// `c = e_1`).
    FirstColumn,
}

/// The companion matrix of `c` in the given form (the one builder in core).
///
/// ```
/// use ftofc_design_core::eig::{companion_matrix, CompanionForm};
/// let c = companion_matrix(&[6.0, 11.0, 6.0], CompanionForm::LastRow);
/// assert_eq!((c[(0, 1)], c[(2, 0)], c[(2, 2)]), (1.0, -6.0, -6.0));
/// let o = companion_matrix(&[6.0, 11.0, 6.0], CompanionForm::FirstColumn);
/// assert_eq!((o[(0, 1)], o[(1, 0)], o[(2, 0)]), (1.0, -11.0, -6.0));
/// ```
pub fn companion_matrix(c: &[f64], form: CompanionForm) -> Mat<f64> {
    let n = c.len();
    Mat::from_fn(n, n, |i, j| companion_entry(c, form, i, j))
}

/// Entry `(i, j)` of [`companion_matrix`]`(c, form)`, for callers that scale or transform it
/// entry by entry without building it.
pub(crate) fn companion_entry(c: &[f64], form: CompanionForm, i: usize, j: usize) -> f64 {
    match form {
        CompanionForm::LastRow if i + 1 == c.len() => -c[j],
        CompanionForm::FirstColumn if j == 0 => -c[i],
        _ if j == i + 1 => 1.0,
        _ => 0.0,
    }
}

/// The rows of a matrix (the report's row-by-row form).
pub fn to_rows(m: MatRef<'_, f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

/// Formats eigenvalues as `re`, or `re +imi` for complex ones, with `digits` decimals, joined by
/// commas; `(none)` for an empty list. Used by the check details and the text report.
pub fn format_eigenvalues(ev: &[Eigenvalue], digits: usize) -> String {
    if ev.is_empty() {
        return "(none)".to_string();
    }
    let parts: Vec<String> = ev
        .iter()
        .map(|z| {
            if z[1].abs() < 1e-12 {
                format!("{:.digits$}", z[0])
            } else {
                format!("{:.digits$} {:+.digits$}i", z[0], z[1])
            }
        })
        .collect();
    parts.join(", ")
}

/// Largest real part, `-inf` for an empty list.
pub fn max_real(ev: &[Eigenvalue]) -> f64 {
    ev.iter().map(|z| z[0]).fold(f64::NEG_INFINITY, f64::max)
}

/// Largest modulus, 0 for an empty list.
pub fn spectral_radius(ev: &[Eigenvalue]) -> f64 {
    ev.iter().map(|z| z[0].hypot(z[1])).fold(0.0, f64::max)
}

/// Agreement tolerance between an exact stability decision and floating eigenvalues of an
/// `n x n` matrix whose characteristic polynomial has largest root multiplicity `mult`:
/// `(100 n eps)^(1/mult) * max(1, max |lambda|)`.
///
/// For the companion of `(s + 1)^6` this is about 0.06, against an observed error of 5e-3.
pub fn agreement_tolerance(n: usize, mult: usize, ev: &[Eigenvalue]) -> f64 {
    let mult = mult.max(1) as f64;
    let base = 100.0 * n.max(1) as f64 * f64::EPSILON;
    base.powf(1.0 / mult) * spectral_radius(ev).max(1.0)
}

/// Result of comparing an exact "all roots left of `-shift`" decision with eigenvalues.
#[derive(Clone, Debug, PartialEq)]
pub struct CrossCheck {
    /// `max Re(lambda) + shift` in floating point (negative means stable).
    pub float_margin: f64,
    /// Tolerance used (from the multiplicity).
    pub tolerance: f64,
    /// True when both methods agree, or when the float margin is within tolerance of zero (a
    /// decision the floating eigenvalues cannot make).
    pub agrees: bool,
}

/// Compares the exact decision `exact_stable` with `max Re(ev) + shift`.
pub fn cross_check(exact_stable: bool, ev: &[Eigenvalue], shift: f64, mult: usize) -> CrossCheck {
    let float_margin = max_real(ev) + shift;
    let tolerance = agreement_tolerance(ev.len(), mult, ev);
    let agrees = if exact_stable {
        float_margin < tolerance
    } else {
        float_margin > -tolerance
    };
    CrossCheck {
        float_margin,
        tolerance,
        agrees,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn companion_of_known_polynomial() {
        // (s + 1)(s + 2)(s + 3) = s^3 + 6 s^2 + 11 s + 6
        let ev = eigenvalues(companion_matrix(&[6.0, 11.0, 6.0], CompanionForm::LastRow).as_ref()).unwrap();
        let expect = [-1.0, -2.0, -3.0];
        for (z, e) in ev.iter().zip(expect) {
            assert!((z[0] - e).abs() < 1e-12 && z[1].abs() < 1e-12, "{ev:?}");
        }
    }

    #[test]
    fn complex_pair_and_rotation() {
        // [[0, -2], [2, 0]] has eigenvalues +-2i.
        let m = Mat::from_fn(2, 2, |i, j| [[0.0, -2.0], [2.0, 0.0]][i][j]);
        let ev = eigenvalues(m.as_ref()).unwrap();
        assert!((ev[0][1] - 2.0).abs() < 1e-12 && ev[0][0].abs() < 1e-12);
        assert!((ev[1][1] + 2.0).abs() < 1e-12);
    }

    #[test]
    fn sixfold_root_error_is_within_tolerance() {
        // (s + 1)^6: binomial coefficients 1, 6, 15, 20, 15, 6.
        let c = [1.0, 6.0, 15.0, 20.0, 15.0, 6.0];
        let ev = eigenvalues(companion_matrix(&c, CompanionForm::LastRow).as_ref()).unwrap();
        let worst = ev
            .iter()
            .map(|z| (z[0] + 1.0).hypot(z[1]))
            .fold(0.0, f64::max);
        let tol = agreement_tolerance(6, 6, &ev);
        assert!(
            worst > 1e-6,
            "a 6-fold root is expected to lose digits: {worst}"
        );
        assert!(worst < tol, "{worst} vs {tol}");
        // A simple-root tolerance would wrongly reject it.
        assert!(worst > agreement_tolerance(6, 1, &ev));
    }

    #[test]
    fn non_finite_is_an_error() {
        assert!(eigenvalues(Mat::from_fn(1, 1, |_, _| f64::NAN).as_ref()).is_err());
    }
}
