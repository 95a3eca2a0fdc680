//! The BLAS/LAPACK routines Clarabel's SDP path calls, implemented on faer with the Fortran ABI.
//!
//! Clarabel (feature `sdp`) calls `dgemm`, `dgemv`, `dsymv`, `dsyrk`, `dsyr2k`, `dpotrf`,
//! `dpotrs`, `dgesv`, `dsyevr`, `dgesdd` and `dgesvd` through the `blas`/`lapack` crates, which
//! only declare the symbols (`dgemm_`, ...). Linking this crate provides them, so the design
//! tool builds on a machine without a system BLAS, Fortran compiler or network.
//!
//! What this crate decides: nothing numerical of its own. Each symbol converts the Fortran
//! arguments (everything by pointer, column-major, 1-byte option characters) into slices and
//! calls the safe implementation in [`dense`], which is where the tests look. Only the subset of
//! options Clarabel uses is guaranteed: `dsyevr` supports `range = 'A'` only, the SVDs support
//! the economy `'S'` jobs only; anything else returns the LAPACK `info = -i` for the offending
//! argument. BLAS routines with invalid arguments return without touching their outputs
//! (reference BLAS would call `xerbla` and stop).
//!
//! Workspace queries (`lwork = -1`, `liwork = -1`) report the LAPACK documented minimum sizes;
//! the implementations allocate their own scratch, so any `lwork` at or above that minimum works.
//!
//! Link it from a crate that uses Clarabel with `use ftofc_faer_blas as _;`.
#![allow(unsafe_code)]
#![allow(clippy::missing_safety_doc)] // every function shares the crate-level contract below

pub mod dense;

use core::ffi::c_char;
use dense::{span, vspan, SvdOut, SyevrOut};

// Safety contract shared by every symbol below (the Fortran BLAS/LAPACK contract): every
// pointer is non-null and valid for the reads/writes the reference routine does with the given
// dimensions, output arrays do not overlap inputs, and no other thread touches them meanwhile.
// Dimensions are validated before any slice is formed; an invalid one forms only empty slices.

/// Element count of a `rows x cols` column-major array with leading dimension `ld`, or `None`
/// when the dimensions are invalid (the safe routine then rejects them before indexing).
fn mlen(rows: i32, cols: i32, ld: i32) -> Option<usize> {
    let r = usize::try_from(rows).ok()?;
    let c = usize::try_from(cols).ok()?;
    let l = usize::try_from(ld).ok()?;
    (l >= r.max(1)).then(|| span(r, c, l))
}

fn vlen(len: i32, inc: i32) -> Option<usize> {
    let n = usize::try_from(len).ok()?;
    (inc != 0).then(|| vspan(n, inc))
}

/// # Safety
/// `p` must be valid for `len` reads when `len > 0`.
unsafe fn rd<'a, T>(p: *const T, len: Option<usize>) -> &'a [T] {
    match len {
        Some(n) if n > 0 && !p.is_null() => {
            // SAFETY: caller guarantees `p` points to `n` initialized elements (BLAS contract).
            unsafe { core::slice::from_raw_parts(p, n) }
        }
        _ => &[],
    }
}

/// # Safety
/// `p` must be valid for `len` reads and writes when `len > 0`, with no other live reference.
unsafe fn wr<'a, T>(p: *mut T, len: Option<usize>) -> &'a mut [T] {
    match len {
        Some(n) if n > 0 && !p.is_null() => {
            // SAFETY: caller guarantees exclusive access to `n` elements at `p` (BLAS contract).
            unsafe { core::slice::from_raw_parts_mut(p, n) }
        }
        _ => &mut [],
    }
}

/// Reads a scalar argument passed by reference.
///
/// # Safety
/// `p` must be valid for one read.
unsafe fn val<T: Copy>(p: *const T) -> T {
    // SAFETY: Fortran passes every scalar by reference; caller guarantees it is valid.
    unsafe { *p }
}

fn ch(c: c_char) -> u8 {
    c as u8
}

fn set_info(info: *mut i32, r: Result<(), i32>) {
    if !info.is_null() {
        // SAFETY: `info` is the routine's output scalar (LAPACK contract).
        unsafe { *info = r.err().unwrap_or(0) };
    }
}

/// BLAS `dgemm`: `C <- alpha op(A) op(B) + beta C` (see [`dense::dgemm`]).
#[no_mangle]
pub unsafe extern "C" fn dgemm_(
    transa: *const c_char,
    transb: *const c_char,
    m: *const i32,
    n: *const i32,
    k: *const i32,
    alpha: *const f64,
    a: *const f64,
    lda: *const i32,
    b: *const f64,
    ldb: *const i32,
    beta: *const f64,
    c: *mut f64,
    ldc: *const i32,
) {
    unsafe {
        let (ta, tb) = (ch(val(transa)), ch(val(transb)));
        let (m, n, k) = (val(m), val(n), val(k));
        let (lda, ldb, ldc) = (val(lda), val(ldb), val(ldc));
        let (ar, ac) = if ta.eq_ignore_ascii_case(&b'N') {
            (m, k)
        } else {
            (k, m)
        };
        let (br, bc) = if tb.eq_ignore_ascii_case(&b'N') {
            (k, n)
        } else {
            (n, k)
        };
        let a = rd(a, mlen(ar, ac, lda));
        let b = rd(b, mlen(br, bc, ldb));
        let c = wr(c, mlen(m, n, ldc));
        let _ = dense::dgemm(
            ta,
            tb,
            m,
            n,
            k,
            val(alpha),
            a,
            lda,
            b,
            ldb,
            val(beta),
            c,
            ldc,
        );
    }
}

/// BLAS `dgemv`: `y <- alpha op(A) x + beta y` (see [`dense::dgemv`]).
#[no_mangle]
pub unsafe extern "C" fn dgemv_(
    trans: *const c_char,
    m: *const i32,
    n: *const i32,
    alpha: *const f64,
    a: *const f64,
    lda: *const i32,
    x: *const f64,
    incx: *const i32,
    beta: *const f64,
    y: *mut f64,
    incy: *const i32,
) {
    unsafe {
        let t = ch(val(trans));
        let (m, n, lda, incx, incy) = (val(m), val(n), val(lda), val(incx), val(incy));
        let (lx, ly) = if t.eq_ignore_ascii_case(&b'N') {
            (n, m)
        } else {
            (m, n)
        };
        let a = rd(a, mlen(m, n, lda));
        let x = rd(x, vlen(lx, incx));
        let y = wr(y, vlen(ly, incy));
        let _ = dense::dgemv(t, m, n, val(alpha), a, lda, x, incx, val(beta), y, incy);
    }
}

/// BLAS `dsymv`: `y <- alpha A x + beta y`, `A` symmetric (see [`dense::dsymv`]).
#[no_mangle]
pub unsafe extern "C" fn dsymv_(
    uplo: *const c_char,
    n: *const i32,
    alpha: *const f64,
    a: *const f64,
    lda: *const i32,
    x: *const f64,
    incx: *const i32,
    beta: *const f64,
    y: *mut f64,
    incy: *const i32,
) {
    unsafe {
        let (n, lda, incx, incy) = (val(n), val(lda), val(incx), val(incy));
        let a = rd(a, mlen(n, n, lda));
        let x = rd(x, vlen(n, incx));
        let y = wr(y, vlen(n, incy));
        let _ = dense::dsymv(
            ch(val(uplo)),
            n,
            val(alpha),
            a,
            lda,
            x,
            incx,
            val(beta),
            y,
            incy,
        );
    }
}

/// BLAS `dsyrk`: `C <- alpha op(A) op(A)^T + beta C` on one triangle (see [`dense::dsyrk`]).
#[no_mangle]
pub unsafe extern "C" fn dsyrk_(
    uplo: *const c_char,
    trans: *const c_char,
    n: *const i32,
    k: *const i32,
    alpha: *const f64,
    a: *const f64,
    lda: *const i32,
    beta: *const f64,
    c: *mut f64,
    ldc: *const i32,
) {
    unsafe {
        let t = ch(val(trans));
        let (n, k, lda, ldc) = (val(n), val(k), val(lda), val(ldc));
        let (ar, ac) = if t.eq_ignore_ascii_case(&b'N') {
            (n, k)
        } else {
            (k, n)
        };
        let a = rd(a, mlen(ar, ac, lda));
        let c = wr(c, mlen(n, n, ldc));
        let _ = dense::dsyrk(
            ch(val(uplo)),
            t,
            n,
            k,
            val(alpha),
            a,
            lda,
            val(beta),
            c,
            ldc,
        );
    }
}

/// BLAS `dsyr2k`: `C <- alpha (op(A) op(B)^T + op(B) op(A)^T) + beta C` (see [`dense::dsyr2k`]).
#[no_mangle]
pub unsafe extern "C" fn dsyr2k_(
    uplo: *const c_char,
    trans: *const c_char,
    n: *const i32,
    k: *const i32,
    alpha: *const f64,
    a: *const f64,
    lda: *const i32,
    b: *const f64,
    ldb: *const i32,
    beta: *const f64,
    c: *mut f64,
    ldc: *const i32,
) {
    unsafe {
        let t = ch(val(trans));
        let (n, k, lda, ldb, ldc) = (val(n), val(k), val(lda), val(ldb), val(ldc));
        let (ar, ac) = if t.eq_ignore_ascii_case(&b'N') {
            (n, k)
        } else {
            (k, n)
        };
        let a = rd(a, mlen(ar, ac, lda));
        let b = rd(b, mlen(ar, ac, ldb));
        let c = wr(c, mlen(n, n, ldc));
        let (al, be) = (val(alpha), val(beta));
        let _ = dense::dsyr2k(ch(val(uplo)), t, n, k, al, a, lda, b, ldb, be, c, ldc);
    }
}

/// LAPACK `dpotrf`: Cholesky factorization (see [`dense::dpotrf`]).
#[no_mangle]
pub unsafe extern "C" fn dpotrf_(
    uplo: *const c_char,
    n: *const i32,
    a: *mut f64,
    lda: *const i32,
    info: *mut i32,
) {
    unsafe {
        let (n, lda) = (val(n), val(lda));
        let a = wr(a, mlen(n, n, lda));
        set_info(info, dense::dpotrf(ch(val(uplo)), n, a, lda));
    }
}

/// LAPACK `dpotrs`: solve with a Cholesky factor (see [`dense::dpotrs`]).
#[no_mangle]
pub unsafe extern "C" fn dpotrs_(
    uplo: *const c_char,
    n: *const i32,
    nrhs: *const i32,
    a: *const f64,
    lda: *const i32,
    b: *mut f64,
    ldb: *const i32,
    info: *mut i32,
) {
    unsafe {
        let (n, nrhs, lda, ldb) = (val(n), val(nrhs), val(lda), val(ldb));
        let a = rd(a, mlen(n, n, lda));
        let b = wr(b, mlen(n, nrhs, ldb));
        set_info(info, dense::dpotrs(ch(val(uplo)), n, nrhs, a, lda, b, ldb));
    }
}

/// LAPACK `dgesv`: solve by LU with partial pivoting (see [`dense::dgesv`]).
#[no_mangle]
pub unsafe extern "C" fn dgesv_(
    n: *const i32,
    nrhs: *const i32,
    a: *mut f64,
    lda: *const i32,
    ipiv: *mut i32,
    b: *mut f64,
    ldb: *const i32,
    info: *mut i32,
) {
    unsafe {
        let (n, nrhs, lda, ldb) = (val(n), val(nrhs), val(lda), val(ldb));
        let a = wr(a, mlen(n, n, lda));
        let ipiv = wr(ipiv, usize::try_from(n).ok());
        let b = wr(b, mlen(n, nrhs, ldb));
        set_info(info, dense::dgesv(n, nrhs, a, lda, ipiv, b, ldb));
    }
}

/// LAPACK `dsyevr` with `range = 'A'` (see [`dense::dsyevr`]).
#[no_mangle]
pub unsafe extern "C" fn dsyevr_(
    jobz: *const c_char,
    range: *const c_char,
    uplo: *const c_char,
    n: *const i32,
    a: *mut f64,
    lda: *const i32,
    _vl: *const f64,
    _vu: *const f64,
    _il: *const i32,
    _iu: *const i32,
    _abstol: *const f64,
    m: *mut i32,
    w: *mut f64,
    z: *mut f64,
    ldz: *const i32,
    isuppz: *mut i32,
    work: *mut f64,
    lwork: *const i32,
    iwork: *mut i32,
    liwork: *const i32,
    info: *mut i32,
) {
    unsafe {
        let jz = ch(val(jobz));
        let (n, lda, ldz, lwork, liwork) = (val(n), val(lda), val(ldz), val(lwork), val(liwork));
        let query = lwork == -1 || liwork == -1;
        let nn = usize::try_from(n).ok();
        let a = wr(a, mlen(n, n, lda));
        let w = wr(w, nn);
        let z = if jz.eq_ignore_ascii_case(&b'V') {
            wr(z, mlen(n, n, ldz))
        } else {
            &mut []
        };
        let isuppz = wr(isuppz, nn.map(|x| 2 * x));
        let work = wr(
            work,
            if query {
                Some(1)
            } else {
                usize::try_from(lwork).ok()
            },
        );
        let iwork = wr(
            iwork,
            if query {
                Some(1)
            } else {
                usize::try_from(liwork).ok()
            },
        );
        let mut mm = 0;
        let out = SyevrOut {
            m: &mut mm,
            w,
            z,
            ldz,
            isuppz,
            work,
            lwork,
            iwork,
            liwork,
        };
        let r = dense::dsyevr(jz, ch(val(range)), ch(val(uplo)), n, a, lda, out);
        if !m.is_null() {
            *m = mm;
        }
        set_info(info, r);
    }
}

/// Builds the SVD output slices shared by `dgesdd_` and `dgesvd_`.
///
/// # Safety
/// As for the SVD routines: `s`, `u`, `vt`, `work` valid for their LAPACK sizes.
#[allow(clippy::too_many_arguments)]
unsafe fn svd_out<'a>(
    m: i32,
    n: i32,
    s: *mut f64,
    u: *mut f64,
    ldu: i32,
    vt: *mut f64,
    ldvt: i32,
    work: *mut f64,
    lwork: i32,
) -> SvdOut<'a> {
    let k = m.min(n);
    let wl = if lwork == -1 {
        Some(1)
    } else {
        usize::try_from(lwork).ok()
    };
    unsafe {
        SvdOut {
            s: wr(s, usize::try_from(k).ok()),
            u: wr(u, mlen(m, k, ldu)),
            ldu,
            vt: wr(vt, mlen(k, n, ldvt)),
            ldvt,
            work: wr(work, wl),
            lwork,
        }
    }
}

/// LAPACK `dgesdd` with `jobz = 'S'` (see [`dense::dgesdd`]).
#[no_mangle]
pub unsafe extern "C" fn dgesdd_(
    jobz: *const c_char,
    m: *const i32,
    n: *const i32,
    a: *mut f64,
    lda: *const i32,
    s: *mut f64,
    u: *mut f64,
    ldu: *const i32,
    vt: *mut f64,
    ldvt: *const i32,
    work: *mut f64,
    lwork: *const i32,
    _iwork: *mut i32,
    info: *mut i32,
) {
    unsafe {
        let (m, n, lda, lwork) = (val(m), val(n), val(lda), val(lwork));
        let out = svd_out(m, n, s, u, val(ldu), vt, val(ldvt), work, lwork);
        let r = {
            let a = wr(a, mlen(m, n, lda));
            dense::dgesdd(ch(val(jobz)), m, n, a, lda, out)
        };
        set_info(info, r);
    }
}

/// LAPACK `dgesvd` with `jobu = jobvt = 'S'` (see [`dense::dgesvd`]).
#[no_mangle]
pub unsafe extern "C" fn dgesvd_(
    jobu: *const c_char,
    jobvt: *const c_char,
    m: *const i32,
    n: *const i32,
    a: *mut f64,
    lda: *const i32,
    s: *mut f64,
    u: *mut f64,
    ldu: *const i32,
    vt: *mut f64,
    ldvt: *const i32,
    work: *mut f64,
    lwork: *const i32,
    info: *mut i32,
) {
    unsafe {
        let (m, n, lda, lwork) = (val(m), val(n), val(lda), val(lwork));
        let out = svd_out(m, n, s, u, val(ldu), vt, val(ldvt), work, lwork);
        let r = {
            let a = wr(a, mlen(m, n, lda));
            dense::dgesvd(ch(val(jobu)), ch(val(jobvt)), m, n, a, lda, out)
        };
        set_info(info, r);
    }
}
