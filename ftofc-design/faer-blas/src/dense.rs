//! Safe, column-major implementations of the BLAS/LAPACK routines, on slices.
//!
//! Every function here takes Fortran-style arguments (column-major storage with a leading
//! dimension, `u8` option characters) but safe Rust slices; the `extern "C"` wrappers in the
//! crate root only turn raw pointers into these slices. Dimension errors are returned as the
//! LAPACK `info` convention: `Err(-i)` names the i-th argument (1-based), `Err(i > 0)` is a
//! numerical failure as documented per routine.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par, Side};

/// Number of elements a column-major `rows x cols` matrix with leading dimension `ld` spans.
pub fn span(rows: usize, cols: usize, ld: usize) -> usize {
    if rows == 0 || cols == 0 {
        0
    } else {
        ld * (cols - 1) + rows
    }
}

fn all_finite(m: MatRef<'_, f64>) -> bool {
    (0..m.ncols()).all(|j| (0..m.nrows()).all(|i| m[(i, j)].is_finite()))
}

/// Number of elements a strided vector of length `len` with increment `inc` spans.
pub fn vspan(len: usize, inc: i32) -> usize {
    if len == 0 {
        0
    } else {
        1 + (len - 1) * inc.unsigned_abs() as usize
    }
}

fn is_trans(t: u8) -> Option<bool> {
    match t.to_ascii_uppercase() {
        b'N' => Some(false),
        b'T' | b'C' => Some(true),
        _ => None,
    }
}

fn is_upper(u: u8) -> Option<bool> {
    match u.to_ascii_uppercase() {
        b'U' => Some(true),
        b'L' => Some(false),
        _ => None,
    }
}

fn view(a: &[f64], rows: usize, cols: usize, ld: usize) -> MatRef<'_, f64> {
    if rows == 0 || cols == 0 {
        MatRef::from_column_major_slice(&[], rows, cols)
    } else {
        MatRef::from_column_major_slice_with_stride(&a[..span(rows, cols, ld)], rows, cols, ld)
    }
}

fn view_mut(a: &mut [f64], rows: usize, cols: usize, ld: usize) -> MatMut<'_, f64> {
    if rows == 0 || cols == 0 {
        MatMut::from_column_major_slice_mut(&mut [], rows, cols)
    } else {
        let s = span(rows, cols, ld);
        MatMut::from_column_major_slice_with_stride_mut(&mut a[..s], rows, cols, ld)
    }
}

/// Index of element `i` of a BLAS strided vector (negative increments run backwards).
fn vidx(i: usize, len: usize, inc: i32) -> usize {
    let step = inc.unsigned_abs() as usize;
    if inc >= 0 {
        i * step
    } else {
        (len - 1 - i) * step
    }
}

/// Scales `c` by `beta`, treating `beta = 0` as "overwrite" (BLAS: `C` is not read, so NaN
/// in `C` does not propagate).
fn scale(c: &mut f64, beta: f64) {
    if beta == 0.0 {
        *c = 0.0;
    } else if beta != 1.0 {
        *c *= beta;
    }
}

fn check_ld(ld: i32, rows: usize) -> bool {
    ld >= 1 && ld as usize >= rows.max(1)
}

/// `Err(arg)` when a slice is shorter than the dimensions say (safe API only; the Fortran
/// wrappers always pass exactly the span).
fn need(len: usize, required: usize, arg: i32) -> Result<(), i32> {
    if len < required {
        Err(arg)
    } else {
        Ok(())
    }
}

fn dim(x: i32) -> Option<usize> {
    usize::try_from(x).ok()
}

/// `C <- alpha op(A) op(B) + beta C`, `op(A)` is `m x k`, `op(B)` is `k x n`.
#[allow(clippy::too_many_arguments)]
pub fn dgemm(
    transa: u8,
    transb: u8,
    m: i32,
    n: i32,
    k: i32,
    alpha: f64,
    a: &[f64],
    lda: i32,
    b: &[f64],
    ldb: i32,
    beta: f64,
    c: &mut [f64],
    ldc: i32,
) -> Result<(), i32> {
    let ta = is_trans(transa).ok_or(-1)?;
    let tb = is_trans(transb).ok_or(-2)?;
    let m = dim(m).ok_or(-3)?;
    let n = dim(n).ok_or(-4)?;
    let k = dim(k).ok_or(-5)?;
    let (ar, ac) = if ta { (k, m) } else { (m, k) };
    let (br, bc) = if tb { (n, k) } else { (k, n) };
    if !check_ld(lda, ar) {
        return Err(-8);
    }
    if !check_ld(ldb, br) {
        return Err(-10);
    }
    if !check_ld(ldc, m) {
        return Err(-13);
    }
    need(a.len(), span(ar, ac, lda as usize), -7)?;
    need(b.len(), span(br, bc, ldb as usize), -9)?;
    need(c.len(), span(m, n, ldc as usize), -12)?;
    let mut cm = view_mut(c, m, n, ldc as usize);
    for j in 0..n {
        for i in 0..m {
            scale(&mut cm[(i, j)], beta);
        }
    }
    if alpha == 0.0 || k == 0 || m == 0 || n == 0 {
        return Ok(());
    }
    let av = view(a, ar, ac, lda as usize);
    let bv = view(b, br, bc, ldb as usize);
    let av = if ta { av.transpose() } else { av };
    let bv = if tb { bv.transpose() } else { bv };
    matmul(cm, Accum::Add, av, bv, alpha, Par::Seq);
    Ok(())
}

/// `y <- alpha op(A) x + beta y`, `A` is `m x n`.
#[allow(clippy::too_many_arguments)]
pub fn dgemv(
    trans: u8,
    m: i32,
    n: i32,
    alpha: f64,
    a: &[f64],
    lda: i32,
    x: &[f64],
    incx: i32,
    beta: f64,
    y: &mut [f64],
    incy: i32,
) -> Result<(), i32> {
    let t = is_trans(trans).ok_or(-1)?;
    let m = dim(m).ok_or(-2)?;
    let n = dim(n).ok_or(-3)?;
    if !check_ld(lda, m) {
        return Err(-6);
    }
    if incx == 0 {
        return Err(-8);
    }
    if incy == 0 {
        return Err(-11);
    }
    let (lx, ly) = if t { (m, n) } else { (n, m) };
    need(a.len(), span(m, n, lda as usize), -5)?;
    need(x.len(), vspan(lx, incx), -7)?;
    need(y.len(), vspan(ly, incy), -10)?;
    for i in 0..ly {
        scale(&mut y[vidx(i, ly, incy)], beta);
    }
    if alpha == 0.0 {
        return Ok(());
    }
    let av = view(a, m, n, lda as usize);
    for i in 0..ly {
        let mut s = 0.0;
        for j in 0..lx {
            let aij = if t { av[(j, i)] } else { av[(i, j)] };
            s += aij * x[vidx(j, lx, incx)];
        }
        y[vidx(i, ly, incy)] += alpha * s;
    }
    Ok(())
}

/// Element `(i, j)` of a symmetric matrix stored in one triangle.
fn sym(a: &MatRef<'_, f64>, upper: bool, i: usize, j: usize) -> f64 {
    let (r, c) = if (i <= j) == upper { (i, j) } else { (j, i) };
    a[(r, c)]
}

/// `y <- alpha A x + beta y`, `A` symmetric `n x n` stored in triangle `uplo`.
#[allow(clippy::too_many_arguments)]
pub fn dsymv(
    uplo: u8,
    n: i32,
    alpha: f64,
    a: &[f64],
    lda: i32,
    x: &[f64],
    incx: i32,
    beta: f64,
    y: &mut [f64],
    incy: i32,
) -> Result<(), i32> {
    let up = is_upper(uplo).ok_or(-1)?;
    let n = dim(n).ok_or(-2)?;
    if !check_ld(lda, n) {
        return Err(-5);
    }
    if incx == 0 {
        return Err(-7);
    }
    if incy == 0 {
        return Err(-10);
    }
    need(a.len(), span(n, n, lda as usize), -4)?;
    need(x.len(), vspan(n, incx), -6)?;
    need(y.len(), vspan(n, incy), -9)?;
    for i in 0..n {
        scale(&mut y[vidx(i, n, incy)], beta);
    }
    if alpha == 0.0 {
        return Ok(());
    }
    let av = view(a, n, n, lda as usize);
    for i in 0..n {
        let mut s = 0.0;
        for j in 0..n {
            s += sym(&av, up, i, j) * x[vidx(j, n, incx)];
        }
        y[vidx(i, n, incy)] += alpha * s;
    }
    Ok(())
}

/// Writes `beta C + alpha * prod` into triangle `up` of `C` (the other triangle is untouched).
fn update_triangle(c: &mut MatMut<'_, f64>, up: bool, beta: f64, alpha: f64, prod: &Mat<f64>) {
    let n = prod.nrows();
    for j in 0..n {
        let rows = if up { 0..j + 1 } else { j..n };
        for i in rows {
            scale(&mut c[(i, j)], beta);
            c[(i, j)] += alpha * prod[(i, j)];
        }
    }
}

/// `C <- alpha op(A) op(A)^T + beta C` on triangle `uplo`, `op(A)` is `n x k`.
#[allow(clippy::too_many_arguments)]
pub fn dsyrk(
    uplo: u8,
    trans: u8,
    n: i32,
    k: i32,
    alpha: f64,
    a: &[f64],
    lda: i32,
    beta: f64,
    c: &mut [f64],
    ldc: i32,
) -> Result<(), i32> {
    let up = is_upper(uplo).ok_or(-1)?;
    let t = is_trans(trans).ok_or(-2)?;
    let n = dim(n).ok_or(-3)?;
    let k = dim(k).ok_or(-4)?;
    let (ar, ac) = if t { (k, n) } else { (n, k) };
    if !check_ld(lda, ar) {
        return Err(-7);
    }
    if !check_ld(ldc, n) {
        return Err(-10);
    }
    need(a.len(), span(ar, ac, lda as usize), -6)?;
    need(c.len(), span(n, n, ldc as usize), -9)?;
    let av = view(a, ar, ac, lda as usize);
    let op = if t { av.transpose() } else { av };
    let mut prod = Mat::<f64>::zeros(n, n);
    if k > 0 && n > 0 && alpha != 0.0 {
        matmul(
            prod.as_mut(),
            Accum::Replace,
            op,
            op.transpose(),
            1.0,
            Par::Seq,
        );
    }
    let mut cm = view_mut(c, n, n, ldc as usize);
    update_triangle(&mut cm, up, beta, alpha, &prod);
    Ok(())
}

/// `C <- alpha (op(A) op(B)^T + op(B) op(A)^T) + beta C` on triangle `uplo`.
#[allow(clippy::too_many_arguments)]
pub fn dsyr2k(
    uplo: u8,
    trans: u8,
    n: i32,
    k: i32,
    alpha: f64,
    a: &[f64],
    lda: i32,
    b: &[f64],
    ldb: i32,
    beta: f64,
    c: &mut [f64],
    ldc: i32,
) -> Result<(), i32> {
    let up = is_upper(uplo).ok_or(-1)?;
    let t = is_trans(trans).ok_or(-2)?;
    let n = dim(n).ok_or(-3)?;
    let k = dim(k).ok_or(-4)?;
    let (ar, ac) = if t { (k, n) } else { (n, k) };
    if !check_ld(lda, ar) {
        return Err(-7);
    }
    if !check_ld(ldb, ar) {
        return Err(-9);
    }
    if !check_ld(ldc, n) {
        return Err(-12);
    }
    need(a.len(), span(ar, ac, lda as usize), -6)?;
    need(b.len(), span(ar, ac, ldb as usize), -8)?;
    need(c.len(), span(n, n, ldc as usize), -11)?;
    let av = view(a, ar, ac, lda as usize);
    let bv = view(b, ar, ac, ldb as usize);
    let (oa, ob) = if t {
        (av.transpose(), bv.transpose())
    } else {
        (av, bv)
    };
    let mut prod = Mat::<f64>::zeros(n, n);
    if k > 0 && n > 0 && alpha != 0.0 {
        matmul(
            prod.as_mut(),
            Accum::Replace,
            oa,
            ob.transpose(),
            1.0,
            Par::Seq,
        );
        matmul(prod.as_mut(), Accum::Add, ob, oa.transpose(), 1.0, Par::Seq);
    }
    let mut cm = view_mut(c, n, n, ldc as usize);
    update_triangle(&mut cm, up, beta, alpha, &prod);
    Ok(())
}

/// Copies the symmetric matrix stored in triangle `up` of `a` into a full faer matrix.
fn full_sym(a: &[f64], n: usize, lda: usize, up: bool) -> Mat<f64> {
    let av = view(a, n, n, lda);
    Mat::from_fn(n, n, |i, j| sym(&av, up, i, j))
}

/// Cholesky factorization of a symmetric positive definite matrix (LAPACK `dpotrf`).
///
/// On success triangle `uplo` holds `U` (`A = U^T U`) or `L` (`A = L L^T`); the other triangle is
/// untouched. `Err(k > 0)`: the leading minor of order `k` is not positive definite.
pub fn dpotrf(uplo: u8, n: i32, a: &mut [f64], lda: i32) -> Result<(), i32> {
    let up = is_upper(uplo).ok_or(-1)?;
    let n = dim(n).ok_or(-2)?;
    if !check_ld(lda, n) {
        return Err(-4);
    }
    if n == 0 {
        return Ok(());
    }
    need(a.len(), span(n, n, lda as usize), -3)?;
    let lda = lda as usize;
    let full = full_sym(a, n, lda, up);
    if !all_finite(full.as_ref()) {
        return Err(1);
    }
    let llt = full.llt(Side::Lower).map_err(
        |faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index }| {
            index as i32 + 1
        },
    )?;
    let l = llt.L();
    let mut am = view_mut(a, n, n, lda);
    for j in 0..n {
        for i in j..n {
            if up {
                am[(j, i)] = l[(i, j)];
            } else {
                am[(i, j)] = l[(i, j)];
            }
        }
    }
    Ok(())
}

/// Solves `A X = B` with the Cholesky factor from [`dpotrf`] (LAPACK `dpotrs`).
#[allow(clippy::too_many_arguments)]
pub fn dpotrs(
    uplo: u8,
    n: i32,
    nrhs: i32,
    a: &[f64],
    lda: i32,
    b: &mut [f64],
    ldb: i32,
) -> Result<(), i32> {
    let up = is_upper(uplo).ok_or(-1)?;
    let n = dim(n).ok_or(-2)?;
    let nrhs = dim(nrhs).ok_or(-3)?;
    if !check_ld(lda, n) {
        return Err(-5);
    }
    if !check_ld(ldb, n) {
        return Err(-7);
    }
    need(a.len(), span(n, n, lda as usize), -4)?;
    need(b.len(), span(n, nrhs, ldb as usize), -6)?;
    let av = view(a, n, n, lda as usize);
    // L(i, j) for i >= j, read from whichever triangle holds the factor.
    let l = |i: usize, j: usize| if up { av[(j, i)] } else { av[(i, j)] };
    let mut bm = view_mut(b, n, nrhs, ldb as usize);
    for c in 0..nrhs {
        for i in 0..n {
            let mut s = bm[(i, c)];
            for j in 0..i {
                s -= l(i, j) * bm[(j, c)];
            }
            bm[(i, c)] = s / l(i, i);
        }
        for i in (0..n).rev() {
            let mut s = bm[(i, c)];
            for j in i + 1..n {
                s -= l(j, i) * bm[(j, c)];
            }
            bm[(i, c)] = s / l(i, i);
        }
    }
    Ok(())
}

/// Solves `A X = B` by LU with partial pivoting (LAPACK `dgesv`).
///
/// `A` is overwritten by `L` (unit diagonal, below) and `U`; `ipiv[i]` (1-based) is the row
/// interchanged with row `i`. `Err(i > 0)`: `U(i, i)` is exactly zero, no solution computed.
#[allow(clippy::too_many_arguments)]
pub fn dgesv(
    n: i32,
    nrhs: i32,
    a: &mut [f64],
    lda: i32,
    ipiv: &mut [i32],
    b: &mut [f64],
    ldb: i32,
) -> Result<(), i32> {
    let n = dim(n).ok_or(-1)?;
    let nrhs = dim(nrhs).ok_or(-2)?;
    if !check_ld(lda, n) {
        return Err(-4);
    }
    if !check_ld(ldb, n) {
        return Err(-7);
    }
    need(a.len(), span(n, n, lda as usize), -3)?;
    need(ipiv.len(), n, -5)?;
    need(b.len(), span(n, nrhs, ldb as usize), -6)?;
    let mut am = view_mut(a, n, n, lda as usize);
    let mut singular = 0;
    for k in 0..n {
        let mut p = k;
        for i in k + 1..n {
            if am[(i, k)].abs() > am[(p, k)].abs() {
                p = i;
            }
        }
        ipiv[k] = p as i32 + 1;
        if p != k {
            for j in 0..n {
                let t = am[(k, j)];
                am[(k, j)] = am[(p, j)];
                am[(p, j)] = t;
            }
        }
        let piv = am[(k, k)];
        if piv == 0.0 {
            if singular == 0 {
                singular = k as i32 + 1;
            }
            continue;
        }
        for i in k + 1..n {
            am[(i, k)] /= piv;
            let lik = am[(i, k)];
            for j in k + 1..n {
                let ukj = am[(k, j)];
                am[(i, j)] -= lik * ukj;
            }
        }
    }
    if singular != 0 {
        return Err(singular);
    }
    let mut bm = view_mut(b, n, nrhs, ldb as usize);
    for c in 0..nrhs {
        for k in 0..n {
            let p = ipiv[k] as usize - 1;
            if p != k {
                let t = bm[(k, c)];
                bm[(k, c)] = bm[(p, c)];
                bm[(p, c)] = t;
            }
        }
        for i in 0..n {
            let mut s = bm[(i, c)];
            for j in 0..i {
                s -= am[(i, j)] * bm[(j, c)];
            }
            bm[(i, c)] = s;
        }
        for i in (0..n).rev() {
            let mut s = bm[(i, c)];
            for j in i + 1..n {
                s -= am[(i, j)] * bm[(j, c)];
            }
            bm[(i, c)] = s / am[(i, i)];
        }
    }
    Ok(())
}

/// Minimum `lwork` of LAPACK `dsyevr` for order `n`.
pub fn dsyevr_lwork(n: usize) -> usize {
    (26 * n).max(1)
}

/// Minimum `liwork` of LAPACK `dsyevr` for order `n`.
pub fn dsyevr_liwork(n: usize) -> usize {
    (10 * n).max(1)
}

/// Arguments of [`dsyevr`] that are arrays or outputs, grouped to keep the signature readable.
pub struct SyevrOut<'a> {
    /// Number of eigenvalues found (`n` for `range = 'A'`).
    pub m: &'a mut i32,
    /// Eigenvalues, ascending, length `>= n`.
    pub w: &'a mut [f64],
    /// Eigenvectors (columns), `ldz x n`; not touched when `jobz = 'N'`.
    pub z: &'a mut [f64],
    /// Leading dimension of `z`.
    pub ldz: i32,
    /// Support of the eigenvectors (`2n`); filled with the full range `1..=n`.
    pub isuppz: &'a mut [i32],
    /// Workspace; `work[0]` receives the optimal size on a query.
    pub work: &'a mut [f64],
    /// Workspace length, `-1` for a size query.
    pub lwork: i32,
    /// Integer workspace; `iwork[0]` receives the optimal size on a query.
    pub iwork: &'a mut [i32],
    /// Integer workspace length, `-1` for a size query.
    pub liwork: i32,
}

/// All eigenvalues (and optionally eigenvectors) of a symmetric matrix (LAPACK `dsyevr`,
/// `range = 'A'` only; `'V'`/`'I'` give `Err(-2)`). `A` is destroyed (its triangle is zeroed).
pub fn dsyevr(
    jobz: u8,
    range: u8,
    uplo: u8,
    n: i32,
    a: &mut [f64],
    lda: i32,
    out: SyevrOut<'_>,
) -> Result<(), i32> {
    let vectors = match jobz.to_ascii_uppercase() {
        b'V' => true,
        b'N' => false,
        _ => return Err(-1),
    };
    if !range.eq_ignore_ascii_case(&b'A') {
        return Err(-2);
    }
    let up = is_upper(uplo).ok_or(-3)?;
    let n = dim(n).ok_or(-4)?;
    if !check_ld(lda, n) {
        return Err(-6);
    }
    if out.ldz < 1 || (vectors && (out.ldz as usize) < n) {
        return Err(-15);
    }
    if out.lwork == -1 || out.liwork == -1 {
        if out.work.is_empty() || out.iwork.is_empty() {
            return Err(if out.work.is_empty() { -17 } else { -19 });
        }
        out.work[0] = dsyevr_lwork(n) as f64;
        out.iwork[0] = dsyevr_liwork(n) as i32;
        return Ok(());
    }
    if (out.lwork as usize) < dsyevr_lwork(n) || out.lwork < 0 {
        return Err(-18);
    }
    if (out.liwork as usize) < dsyevr_liwork(n) || out.liwork < 0 {
        return Err(-20);
    }
    *out.m = n as i32;
    if n == 0 {
        return Ok(());
    }
    need(a.len(), span(n, n, lda as usize), -5)?;
    need(out.w.len(), n, -13)?;
    need(out.isuppz.len(), 2 * n, -16)?;
    if vectors {
        need(out.z.len(), span(n, n, out.ldz as usize), -14)?;
    }
    let full = full_sym(a, n, lda as usize, up);
    if !all_finite(full.as_ref()) {
        return Err(1);
    }
    if vectors {
        let evd = full.self_adjoint_eigen(Side::Lower).map_err(|_| 1)?;
        let s = evd.S();
        let u = evd.U();
        let mut zm = view_mut(out.z, n, n, out.ldz as usize);
        for j in 0..n {
            out.w[j] = s[j];
            for i in 0..n {
                zm[(i, j)] = u[(i, j)];
            }
        }
    } else {
        let s = full.self_adjoint_eigenvalues(Side::Lower).map_err(|_| 1)?;
        out.w[..n].copy_from_slice(&s);
    }
    for j in 0..n {
        out.isuppz[2 * j] = 1;
        out.isuppz[2 * j + 1] = n as i32;
    }
    Ok(())
}

/// Minimum `lwork` of LAPACK `dgesdd` with `jobz = 'S'`.
pub fn dgesdd_lwork(m: usize, n: usize) -> usize {
    let mn = m.min(n);
    let mx = m.max(n);
    (3 * mn + mx.max(4 * mn * mn + 4 * mn)).max(1)
}

/// Minimum `lwork` of LAPACK `dgesvd`.
pub fn dgesvd_lwork(m: usize, n: usize) -> usize {
    let mn = m.min(n);
    let mx = m.max(n);
    (3 * mn + mx).max(5 * mn).max(1)
}

/// Outputs of an economy SVD ([`dgesdd`], [`dgesvd`]).
pub struct SvdOut<'a> {
    /// Singular values, descending, length `min(m, n)`.
    pub s: &'a mut [f64],
    /// Left singular vectors, `ldu x min(m, n)`.
    pub u: &'a mut [f64],
    /// Leading dimension of `u`.
    pub ldu: i32,
    /// Right singular vectors transposed, `ldvt x n` (`min(m, n)` rows used).
    pub vt: &'a mut [f64],
    /// Leading dimension of `vt`.
    pub ldvt: i32,
    /// Workspace; `work[0]` receives the optimal size on a query.
    pub work: &'a mut [f64],
    /// Workspace length, `-1` for a size query.
    pub lwork: i32,
}

/// Which SVD routine is being emulated (they differ in argument positions and sizes).
#[derive(Clone, Copy)]
enum SvdKind {
    Gesdd,
    Gesvd,
}

fn svd_common(
    kind: SvdKind,
    m: i32,
    n: i32,
    a: &mut [f64],
    lda: i32,
    out: SvdOut<'_>,
) -> Result<(), i32> {
    let (em, en, elda, eldu, eldvt, elwork) = match kind {
        SvdKind::Gesdd => (-2, -3, -5, -8, -10, -12),
        SvdKind::Gesvd => (-3, -4, -6, -9, -11, -13),
    };
    let m = dim(m).ok_or(em)?;
    let n = dim(n).ok_or(en)?;
    if !check_ld(lda, m) {
        return Err(elda);
    }
    let k = m.min(n);
    if !check_ld(out.ldu, m) {
        return Err(eldu);
    }
    if !check_ld(out.ldvt, k) {
        return Err(eldvt);
    }
    let min_work = match kind {
        SvdKind::Gesdd => dgesdd_lwork(m, n),
        SvdKind::Gesvd => dgesvd_lwork(m, n),
    };
    if out.lwork == -1 {
        if out.work.is_empty() {
            return Err(elwork + 1);
        }
        out.work[0] = min_work as f64;
        return Ok(());
    }
    if out.lwork < 0 || (out.lwork as usize) < min_work {
        return Err(elwork);
    }
    if k == 0 {
        return Ok(());
    }
    need(a.len(), span(m, n, lda as usize), elda + 1)?;
    need(out.s.len(), k, elda - 1)?;
    need(out.u.len(), span(m, k, out.ldu as usize), eldu + 1)?;
    need(out.vt.len(), span(k, n, out.ldvt as usize), eldvt + 1)?;
    let av = view(a, m, n, lda as usize).to_owned();
    if !all_finite(av.as_ref()) {
        return Err(1);
    }
    let svd = av.thin_svd().map_err(|_| 1)?;
    let (su, ss, sv) = (svd.U(), svd.S(), svd.V());
    let mut um = view_mut(out.u, m, k, out.ldu as usize);
    for j in 0..k {
        out.s[j] = ss[j];
        for i in 0..m {
            um[(i, j)] = su[(i, j)];
        }
    }
    let mut vtm = view_mut(out.vt, k, n, out.ldvt as usize);
    for j in 0..n {
        for i in 0..k {
            vtm[(i, j)] = sv[(j, i)];
        }
    }
    Ok(())
}

fn svd_job(job: u8) -> bool {
    job.eq_ignore_ascii_case(&b'S')
}

/// Economy SVD `A = U diag(s) V^T` (LAPACK `dgesdd`, `jobz = 'S'` only). `A` is destroyed.
pub fn dgesdd(
    jobz: u8,
    m: i32,
    n: i32,
    a: &mut [f64],
    lda: i32,
    out: SvdOut<'_>,
) -> Result<(), i32> {
    if !svd_job(jobz) {
        return Err(-1);
    }
    svd_common(SvdKind::Gesdd, m, n, a, lda, out)
}

/// Economy SVD (LAPACK `dgesvd`, `jobu = jobvt = 'S'` only). `A` is destroyed.
pub fn dgesvd(
    jobu: u8,
    jobvt: u8,
    m: i32,
    n: i32,
    a: &mut [f64],
    lda: i32,
    out: SvdOut<'_>,
) -> Result<(), i32> {
    if !svd_job(jobu) {
        return Err(-1);
    }
    if !svd_job(jobvt) {
        return Err(-2);
    }
    svd_common(SvdKind::Gesvd, m, n, a, lda, out)
}
