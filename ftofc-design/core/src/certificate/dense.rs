//! Small dense floating-point helpers of the certificate search (row-major `n x n` matrices):
//! linear solves, Cholesky, inverses, products and symmetric eigenvalue bounds. Every result
//! here only proposes a candidate; the exact re-check ([`super::verify`]) decides.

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

/// `scale I` of order `n`.
pub(crate) fn identity(n: usize, scale: f64) -> Vec<f64> {
    let mut m = vec![0.0; n * n];
    for i in 0..n {
        m[i * n + i] = scale;
    }
    m
}

/// Eigenvalues (ascending) of the symmetric part of a row-major matrix (floating point, for
/// choosing what to try verifying; never a decision by itself).
fn sym_eigenvalues(m: &[f64], n: usize) -> Option<Vec<f64>> {
    let mat = faer::Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (m[i * n + j] + m[j * n + i]));
    mat.self_adjoint_eigenvalues(faer::Side::Lower).ok()
}

/// Smallest eigenvalue of a symmetric row-major matrix (`NaN` when it cannot be computed).
pub(crate) fn min_eig(m: &[f64], n: usize) -> f64 {
    sym_eigenvalues(m, n)
        .and_then(|v| v.first().copied())
        .unwrap_or(f64::NAN)
}

/// Largest eigenvalue of a symmetric row-major matrix (`NaN` when it cannot be computed).
pub(crate) fn max_eig(m: &[f64], n: usize) -> f64 {
    sym_eigenvalues(m, n)
        .and_then(|v| v.last().copied())
        .unwrap_or(f64::NAN)
}

/// The rows of a row-major `n x n` matrix (the report's form of `P`).
pub(crate) fn rows(p: &[f64], n: usize) -> Vec<Vec<f64>> {
    p.chunks(n).map(|r| r.to_vec()).collect()
}

/// A square matrix given row by row as one row-major vector and its order, `None` unless
/// every row has the order's length.
pub(crate) fn flat(p: &[Vec<f64>]) -> Option<(Vec<f64>, usize)> {
    let n = p.len();
    p.iter().all(|r| r.len() == n).then(|| (p.concat(), n))
}

/// A matrix as one row-major vector (the layout of the helpers above).
pub(crate) fn row_major(m: &faer::Mat<f64>) -> Vec<f64> {
    (0..m.nrows())
        .flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)]))
        .collect()
}
