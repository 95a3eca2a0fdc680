//! Floating-point Lyapunov equations, the cheap first candidates of
//! the certificate search (every candidate is then re-verified exactly; nothing here decides).
//!
//! `F X + X F^T = R` with `X`, `R` symmetric is solved in its Kronecker form restricted to the
//! `n (n + 1) / 2` upper-triangle unknowns (45 for `n = 9`) by Gaussian elimination with partial
//! pivoting; the orders here are small enough that this beats a Schur-based Bartels-Stewart
//! solve and needs no eigen-decomposition.

use super::dense::{solve_dense, Mat};
use super::sdp::{sym_count, sym_index, sym_value};

/// Solves `F X + X F^T = R` for symmetric `X` (`n x n`; `R` is symmetrized). `None` when the
/// operator is (numerically) singular, i.e. `F` has eigenvalues `l_i + l_j = 0`.
pub(crate) fn lyap(f: &Mat<f64>, r: &Mat<f64>) -> Option<Mat<f64>> {
    lyap_with(f.nrows(), |i, j| f[(i, j)], |i, j| r[(i, j)])
}

/// [`lyap`] with `F` and `R` given entry by entry (`f(i, j) = F_ij`), so a caller with a
/// shifted or transposed `F` builds no matrix for it.
pub(crate) fn lyap_with(
    n: usize,
    f: impl Fn(usize, usize) -> f64,
    r: impl Fn(usize, usize) -> f64,
) -> Option<Mat<f64>> {
    let nu = sym_count(n);
    // row-major nu x nu
    let mut k = vec![0.0; nu * nu];
    let mut rhs = vec![0.0; nu];
    for j in 0..n {
        for i in 0..=j {
            let row = sym_index(i, j);
            rhs[row] = 0.5 * (r(i, j) + r(j, i));
            for t in 0..n {
                // (F X)_ij = sum_t F_it X_tj ; (X F^T)_ij = sum_t X_it F_jt
                k[row * nu + sym_index(t, j)] += f(i, t);
                k[row * nu + sym_index(i, t)] += f(j, t);
            }
        }
    }
    solve_dense(&mut k, &mut rhs)?;
    Some(sym_value(&rhs, n))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::certificate::dense::{
        cholesky, cond_bound, from_row_major, identity, max_abs, spd_inverse, transpose,
    };
    use crate::eig::{companion_matrix, CompanionForm};

    fn residual(f: &Mat<f64>, x: &Mat<f64>, r: &Mat<f64>) -> f64 {
        let n = f.nrows();
        let mut worst = 0.0f64;
        for i in 0..n {
            for j in 0..n {
                let mut s = 0.0;
                for t in 0..n {
                    s += f[(i, t)] * x[(t, j)] + x[(i, t)] * f[(j, t)];
                }
                worst = worst.max((s - r[(i, j)]).abs());
            }
        }
        worst
    }

    #[test]
    fn analytic_two_by_two() {
        // A = [[0, 1], [-2, -3]]: A^T P + P A = -I has P = [[5/4, 1/4], [1/4, 1/4]] (by hand).
        let at = from_row_major(&[0.0, -2.0, 1.0, -3.0], 2);
        let p = lyap(&at, &identity(2, -1.0)).unwrap();
        let want = from_row_major(&[1.25, 0.25, 0.25, 0.25], 2);
        for (i, j) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
            assert!((p[(i, j)] - want[(i, j)]).abs() < 1e-14, "{p:?}");
        }
        assert_eq!(
            lyap(&identity(1, -1.0), &identity(1, -2.0)).unwrap(),
            identity(1, 1.0)
        );
        // singular operator: F = diag(1, -1) has l_1 + l_2 = 0
        let f = from_row_major(&[1.0, 0.0, 0.0, -1.0], 2);
        assert!(lyap(&f, &identity(2, 1.0)).is_none());
    }

    #[test]
    fn residuals_small_for_companion_matrices() {
        // observer companion of (s + 1)...(s + 6), transposed as in A^T P + P A
        let l = [21.0, 175.0, 735.0, 1624.0, 1764.0, 720.0];
        let n = 6;
        let at = transpose(&companion_matrix(&l, CompanionForm::FirstColumn));
        let r = identity(n, -1.0);
        let p = lyap(&at, &r).unwrap();
        let scale = max_abs(&p);
        assert!(residual(&at, &p, &r) < 1e-9 * scale.max(1.0));
        let ch = cholesky(&p).expect("P > 0 for a Hurwitz A");
        let inv = spd_inverse(&ch);
        for i in 0..n {
            for j in 0..n {
                let s: f64 = (0..n).map(|t| p[(i, t)] * inv[(t, j)]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((s - want).abs() < 1e-6, "{i} {j} {s}");
            }
        }
        assert!(cond_bound(&p, &ch) >= 1.0);
        assert!(cholesky(&from_row_major(&[1.0, 2.0, 2.0, 1.0], 2)).is_none());
    }
}
