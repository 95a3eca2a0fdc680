//! Small dense floating-point helpers of the certificate search, on faer's `Mat<f64>` (core's
//! one dense matrix type): linear solves, Cholesky, inverses, products and symmetric eigenvalue
//! bounds, written as explicit loops so that every operation's order is fixed. Every result here
//! only proposes a candidate; the exact re-check ([`super::verify`]) decides.

pub(crate) use faer::Mat;

/// Largest `|m_ij|` (0 for an empty matrix; `NaN` entries are skipped).
pub(crate) fn max_abs(m: &Mat<f64>) -> f64 {
    let mut big = 0.0f64;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            big = big.max(m[(i, j)].abs());
        }
    }
    big
}

#[cfg_attr(not(feature = "internals"), allow(dead_code))] // used by tests and `internals` users
/// True when every entry is finite.
pub(crate) fn all_finite(m: &Mat<f64>) -> bool {
    (0..m.ncols()).all(|j| (0..m.nrows()).all(|i| m[(i, j)].is_finite()))
}

/// `f m` entry by entry, in place.
pub(crate) fn scale_in_place(m: &mut Mat<f64>, f: f64) {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            m[(i, j)] *= f;
        }
    }
}

/// Solves `K x = b` in place (Gaussian elimination, partial pivoting) for `K` row-major
/// `n x n`, `n = b.len()`: `b` becomes `x`. `None` if singular (or `x` not finite).
pub(crate) fn solve_dense(k: &mut [f64], b: &mut [f64]) -> Option<()> {
    let n = b.len();
    if k.len() != n * n {
        return None;
    }
    let scale = k.iter().fold(0.0f64, |m, v| m.max(v.abs()));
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
    for c in (0..n).rev() {
        let mut s = b[c];
        for j in c + 1..n {
            s -= k[c * n + j] * b[j];
        }
        b[c] = s / k[c * n + c];
    }
    b.iter().all(|v| v.is_finite()).then_some(())
}

/// Cholesky factor `L` (lower) of a symmetric matrix, `None` unless it is numerically positive
/// definite.
pub(crate) fn cholesky(a: &Mat<f64>) -> Option<Mat<f64>> {
    let n = a.nrows();
    let mut l = Mat::zeros(n, n);
    for j in 0..n {
        let mut d = a[(j, j)];
        for t in 0..j {
            d -= l[(j, t)] * l[(j, t)];
        }
        if !(d > 0.0 && d.is_finite()) {
            return None;
        }
        let d = d.sqrt();
        l[(j, j)] = d;
        for i in j + 1..n {
            let mut s = 0.5 * (a[(i, j)] + a[(j, i)]);
            for t in 0..j {
                s -= l[(i, t)] * l[(j, t)];
            }
            l[(i, j)] = s / d;
        }
    }
    Some(l)
}

/// `L^{-1}` of a lower-triangular `L` with nonzero diagonal (lower).
pub(crate) fn lower_inverse(l: &Mat<f64>) -> Mat<f64> {
    let n = l.nrows();
    let mut w = Mat::zeros(n, n);
    for c in 0..n {
        for i in c..n {
            let mut s = if i == c { 1.0 } else { 0.0 };
            for t in c..i {
                s -= l[(i, t)] * w[(t, c)];
            }
            w[(i, c)] = s / l[(i, i)];
        }
    }
    w
}

/// `A^{-1}` of a symmetric positive definite matrix from its Cholesky factor (symmetric).
pub(crate) fn spd_inverse(l: &Mat<f64>) -> Mat<f64> {
    let n = l.nrows();
    // W = L^{-1} (lower), A^{-1} = W^T W
    let w = lower_inverse(l);
    let mut inv = Mat::zeros(n, n);
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = (i..n).map(|t| w[(t, i)] * w[(t, j)]).sum();
            inv[(i, j)] = s;
            inv[(j, i)] = s;
        }
    }
    inv
}

/// `A B` (square, same order).
pub(crate) fn matmul(a: &Mat<f64>, b: &Mat<f64>) -> Mat<f64> {
    let n = a.nrows();
    let mut c = Mat::zeros(n, n);
    for i in 0..n {
        for k in 0..n {
            let x = a[(i, k)];
            if x == 0.0 {
                continue;
            }
            for j in 0..n {
                c[(i, j)] += x * b[(k, j)];
            }
        }
    }
    c
}

/// `A^T`.
pub(crate) fn transpose(a: &Mat<f64>) -> Mat<f64> {
    a.transpose().to_owned()
}

/// `A x` (square `A`, vector of its order).
pub(crate) fn matvec(a: &Mat<f64>, x: &[f64]) -> Vec<f64> {
    let n = a.nrows();
    (0..n)
        .map(|i| (0..n).map(|j| a[(i, j)] * x[j]).sum())
        .collect()
}

/// A cheap upper bound on the condition number of a positive definite matrix from its
/// Cholesky factor: `trace(A) trace(A^{-1}) >= lambda_max / lambda_min`.
pub(crate) fn cond_bound(a: &Mat<f64>, l: &Mat<f64>) -> f64 {
    let n = a.nrows();
    let tr: f64 = (0..n).map(|i| a[(i, i)]).sum();
    let inv = spd_inverse(l);
    let tri: f64 = (0..n).map(|i| inv[(i, i)]).sum();
    tr * tri
}

/// `scale I` of order `n`.
pub(crate) fn identity(n: usize, scale: f64) -> Mat<f64> {
    let mut m = Mat::zeros(n, n);
    for i in 0..n {
        m[(i, i)] = scale;
    }
    m
}

/// Eigenvalues (ascending) of the symmetric part of a matrix (floating point, for choosing what
/// to try verifying; never a decision by itself).
fn sym_eigenvalues(m: &Mat<f64>) -> Option<Vec<f64>> {
    let n = m.nrows();
    let mat = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (m[(i, j)] + m[(j, i)]));
    mat.self_adjoint_eigenvalues(faer::Side::Lower).ok()
}

/// Smallest eigenvalue of a symmetric matrix (`NaN` when it cannot be computed).
pub(crate) fn min_eig(m: &Mat<f64>) -> f64 {
    sym_eigenvalues(m)
        .and_then(|v| v.first().copied())
        .unwrap_or(f64::NAN)
}

/// Largest eigenvalue of a symmetric matrix (`NaN` when it cannot be computed).
pub(crate) fn max_eig(m: &Mat<f64>) -> f64 {
    sym_eigenvalues(m)
        .and_then(|v| v.last().copied())
        .unwrap_or(f64::NAN)
}

#[cfg_attr(not(feature = "internals"), allow(dead_code))] // used by tests and `internals` users
/// A square matrix given row by row (the report's form of `P`), `None` unless every row has
/// the order's length.
pub(crate) fn from_rows(p: &[Vec<f64>]) -> Option<Mat<f64>> {
    let n = p.len();
    p.iter()
        .all(|r| r.len() == n)
        .then(|| Mat::from_fn(n, n, |i, j| p[i][j]))
}

/// A deterministic pseudo-random stream for tests (64-bit LCG); `unit` maps a draw to
/// `[0, 1)`.
#[cfg(test)]
pub(crate) fn test_rng(mut seed: u64) -> impl FnMut() -> u64 {
    move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        seed
    }
}

/// A draw of [`test_rng`] as a number in `[0, 1)`.
#[cfg(test)]
pub(crate) fn unit(x: u64) -> f64 {
    (x >> 11) as f64 / (1u64 << 53) as f64
}

/// An `n x n` matrix from its entries row by row (tests and examples).
#[cfg(test)]
pub(crate) fn from_row_major(v: &[f64], n: usize) -> Mat<f64> {
    assert_eq!(v.len(), n * n);
    Mat::from_fn(n, n, |i, j| v[i * n + j])
}
