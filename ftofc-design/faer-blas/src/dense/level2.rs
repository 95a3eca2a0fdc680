//! BLAS level 2 (matrix-vector): `dgemv`, `dsymv`.

use super::{check_ld, dim, is_trans, is_upper, need, scale, span, sym, vidx, view, vspan};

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
