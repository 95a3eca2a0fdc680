//! Floating-point Lyapunov equations and small dense helpers, the cheap first candidates of
//! the certificate search (every candidate is then re-verified exactly; nothing here decides).
//!
//! `F X + X F^T = R` with `X`, `R` symmetric is solved in its Kronecker form restricted to the
//! `n (n + 1) / 2` upper-triangle unknowns (45 for `n = 9`) by Gaussian elimination with partial
//! pivoting; the orders here are small enough that this beats a Schur-based Bartels-Stewart
//! solve and needs no eigen-decomposition.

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

/// Solves `K x = b` in place (Gaussian elimination, partial pivoting); `None` if singular.
pub(crate) fn solve_dense(k: &mut [f64], b: &mut [f64], n: usize) -> Option<Vec<f64>> {
    let scale = k.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if !(scale.is_finite() && scale > 0.0) {
        return None;
    }
    for c in 0..n {
        let (mut piv, mut best) = (c, k[c * n + c].abs());
        for r in c + 1..n {
            let v = k[r * n + c].abs();
            if v > best {
                piv = r;
                best = v;
            }
        }
        if best <= scale * 1e-14 {
            return None;
        }
        if piv != c {
            for j in 0..n {
                k.swap(c * n + j, piv * n + j);
            }
            b.swap(c, piv);
        }
        let d = k[c * n + c];
        for r in c + 1..n {
            let f = k[r * n + c] / d;
            if f == 0.0 {
                continue;
            }
            for j in c + 1..n {
                k[r * n + j] -= f * k[c * n + j];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = vec![0.0; n];
    for c in (0..n).rev() {
        let mut s = b[c];
        for j in c + 1..n {
            s -= k[c * n + j] * x[j];
        }
        x[c] = s / k[c * n + c];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Cholesky factor `L` (row-major, lower) of a symmetric matrix, `None` unless it is
/// numerically positive definite.
pub(crate) fn cholesky(a: &[f64], n: usize) -> Option<Vec<f64>> {
    let mut l = vec![0.0; n * n];
    for j in 0..n {
        let mut d = a[j * n + j];
        for t in 0..j {
            d -= l[j * n + t] * l[j * n + t];
        }
        if !(d > 0.0 && d.is_finite()) {
            return None;
        }
        let d = d.sqrt();
        l[j * n + j] = d;
        for i in j + 1..n {
            let mut s = 0.5 * (a[i * n + j] + a[j * n + i]);
            for t in 0..j {
                s -= l[i * n + t] * l[j * n + t];
            }
            l[i * n + j] = s / d;
        }
    }
    Some(l)
}

/// `L^{-1}` of a lower-triangular `L` with nonzero diagonal (row-major, lower).
pub(crate) fn lower_inverse(l: &[f64], n: usize) -> Vec<f64> {
    let mut w = vec![0.0; n * n];
    for c in 0..n {
        for i in c..n {
            let mut s = if i == c { 1.0 } else { 0.0 };
            for t in c..i {
                s -= l[i * n + t] * w[t * n + c];
            }
            w[i * n + c] = s / l[i * n + i];
        }
    }
    w
}

/// `A^{-1}` of a symmetric positive definite matrix from its Cholesky factor (symmetric).
pub(crate) fn spd_inverse(l: &[f64], n: usize) -> Vec<f64> {
    // W = L^{-1} (lower), A^{-1} = W^T W
    let w = lower_inverse(l, n);
    let mut inv = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = (i..n).map(|t| w[t * n + i] * w[t * n + j]).sum();
            inv[i * n + j] = s;
            inv[j * n + i] = s;
        }
    }
    inv
}

/// `A B` (row-major, `n x n`).
pub(crate) fn matmul(a: &[f64], b: &[f64], n: usize) -> Vec<f64> {
    let mut c = vec![0.0; n * n];
    for i in 0..n {
        for k in 0..n {
            let x = a[i * n + k];
            if x == 0.0 {
                continue;
            }
            for j in 0..n {
                c[i * n + j] += x * b[k * n + j];
            }
        }
    }
    c
}

/// `A^T` (row-major, `n x n`).
pub(crate) fn transpose(a: &[f64], n: usize) -> Vec<f64> {
    (0..n * n).map(|k| a[(k % n) * n + k / n]).collect()
}

/// `A x` (row-major `n x n`, vector of length `n`).
pub(crate) fn matvec(a: &[f64], x: &[f64], n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (0..n).map(|j| a[i * n + j] * x[j]).sum())
        .collect()
}

/// A cheap upper bound on the condition number of a positive definite matrix from its
/// Cholesky factor: `trace(A) trace(A^{-1}) >= lambda_max / lambda_min`.
pub(crate) fn cond_bound(a: &[f64], l: &[f64], n: usize) -> f64 {
    let tr: f64 = (0..n).map(|i| a[i * n + i]).sum();
    let inv = spd_inverse(l, n);
    let tri: f64 = (0..n).map(|i| inv[i * n + i]).sum();
    tr * tri
}

#[cfg(test)]
mod tests {
    use super::*;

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
