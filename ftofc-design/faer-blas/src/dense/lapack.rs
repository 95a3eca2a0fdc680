//! LAPACK: Cholesky (`dpotrf`, `dpotrs`), LU solve (`dgesv`), symmetric eigenvalues (`dsyevr`)
//! and economy SVDs (`dgesdd`, `dgesvd`).

use super::{all_finite, check_ld, dim, is_upper, need, span, sym, view, view_mut};
use faer::{Mat, Side};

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
