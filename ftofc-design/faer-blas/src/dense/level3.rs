//! BLAS level 3 (matrix-matrix): `dgemm`, `dsyrk`, `dsyr2k`.

use super::{check_ld, dim, is_trans, is_upper, need, scale, span, view, view_mut};
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, Par};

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
