//! Safe, column-major implementations of the BLAS/LAPACK routines, on slices.
//!
//! Every function here takes Fortran-style arguments (column-major storage with a leading
//! dimension, `u8` option characters) but safe Rust slices; the `extern "C"` wrappers in the
//! crate root only turn raw pointers into these slices. Dimension errors are returned as the
//! LAPACK `info` convention: `Err(-i)` names the i-th argument (1-based), `Err(i > 0)` is a
//! numerical failure as documented per routine.

mod lapack;
mod level2;
mod level3;

pub use lapack::{
    dgesdd, dgesdd_lwork, dgesv, dgesvd, dgesvd_lwork, dpotrf, dpotrs, dsyevr, dsyevr_liwork,
    dsyevr_lwork, SvdOut, SyevrOut,
};
pub use level2::{dgemv, dsymv};
pub use level3::{dgemm, dsyr2k, dsyrk};

use faer::{MatMut, MatRef};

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

/// Element `(i, j)` of a symmetric matrix stored in one triangle.
fn sym(a: &MatRef<'_, f64>, upper: bool, i: usize, j: usize) -> f64 {
    let (r, c) = if (i <= j) == upper { (i, j) } else { (j, i) };
    a[(r, c)]
}
