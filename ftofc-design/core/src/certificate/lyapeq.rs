//! Floating-point Lyapunov equations, the cheap first candidates of
//! the certificate search (every candidate is then re-verified exactly; nothing here decides).
//!
//! `F X + X F^T = R` with `X`, `R` symmetric is solved in its Kronecker form restricted to the
//! `n (n + 1) / 2` upper-triangle unknowns (45 for `n = 9`) by Gaussian elimination with partial
//! pivoting; the orders here are small enough that this beats a Schur-based Bartels-Stewart
//! solve and needs no eigen-decomposition.

use super::dense::solve_dense;
use super::sdp::{sym_count, sym_index, sym_value};

/// Solves `F X + X F^T = R` for symmetric `X` (row-major `n x n`; `R` is symmetrized). `None`
/// when the operator is (numerically) singular, i.e. `F` has eigenvalues `l_i + l_j = 0`.
pub(crate) fn lyap(f: &[f64], r: &[f64], n: usize) -> Option<Vec<f64>> {
    let nu = sym_count(n);
    let mut k = vec![0.0; nu * nu];
    let mut rhs = vec![0.0; nu];
    for j in 0..n {
        for i in 0..=j {
            let row = sym_index(i, j);
            rhs[row] = 0.5 * (r[i * n + j] + r[j * n + i]);
            let kr = &mut k[row * nu..(row + 1) * nu];
            for t in 0..n {
                // (F X)_ij = sum_t F_it X_tj ; (X F^T)_ij = sum_t X_it F_jt
                kr[sym_index(t, j)] += f[i * n + t];
                kr[sym_index(i, t)] += f[j * n + t];
            }
        }
    }
    let x = solve_dense(&mut k, &mut rhs, nu)?;
    Some(sym_value(&x, n))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::certificate::dense::{cholesky, cond_bound, spd_inverse};

    fn residual(f: &[f64], x: &[f64], r: &[f64], n: usize) -> f64 {
        let mut worst = 0.0f64;
        for i in 0..n {
            for j in 0..n {
                let mut s = 0.0;
                for t in 0..n {
                    s += f[i * n + t] * x[t * n + j] + x[i * n + t] * f[j * n + t];
                }
                worst = worst.max((s - r[i * n + j]).abs());
            }
        }
        worst
    }

    #[test]
    fn analytic_two_by_two() {
        // A = [[0, 1], [-2, -3]]: A^T P + P A = -I has P = [[5/4, 1/4], [1/4, 1/4]] (by hand).
        let at = [0.0, -2.0, 1.0, -3.0];
        let p = lyap(&at, &[-1.0, 0.0, 0.0, -1.0], 2).unwrap();
        let want = [1.25, 0.25, 0.25, 0.25];
        for (a, b) in p.iter().zip(want) {
            assert!((a - b).abs() < 1e-14, "{p:?}");
        }
        assert_eq!(lyap(&[-1.0], &[-2.0], 1).unwrap(), vec![1.0]);
        // singular operator: F = diag(1, -1) has l_1 + l_2 = 0
        assert!(lyap(&[1.0, 0.0, 0.0, -1.0], &[1.0, 0.0, 0.0, 1.0], 2).is_none());
    }

    #[test]
    fn residuals_small_for_companion_matrices() {
        // observer companion of (s + 1)...(s + 6), transposed as in A^T P + P A
        let l = [21.0, 175.0, 735.0, 1624.0, 1764.0, 720.0];
        let n = 6;
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            a[i * n] = -l[i];
            if i + 1 < n {
                a[i * n + i + 1] = 1.0;
            }
        }
        let at: Vec<f64> = (0..n * n).map(|k| a[(k % n) * n + k / n]).collect();
        let mut r = vec![0.0; n * n];
        for i in 0..n {
            r[i * n + i] = -1.0;
        }
        let p = lyap(&at, &r, n).unwrap();
        let scale = p.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(residual(&at, &p, &r, n) < 1e-9 * scale.max(1.0));
        let ch = cholesky(&p, n).expect("P > 0 for a Hurwitz A");
        let inv = spd_inverse(&ch, n);
        for i in 0..n {
            for j in 0..n {
                let s: f64 = (0..n).map(|t| p[i * n + t] * inv[t * n + j]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((s - want).abs() < 1e-6, "{i} {j} {s}");
            }
        }
        assert!(cond_bound(&p, &ch, n) >= 1.0);
        assert!(cholesky(&[1.0, 2.0, 2.0, 1.0], 2).is_none());
    }
}
