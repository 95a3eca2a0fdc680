//! Each routine against an independent result: naive triple loops for BLAS, reconstruction
//! errors for the factorizations, plus n = 1, lda > n and workspace queries, called through the
//! Fortran-ABI symbols exactly as Clarabel calls them.

use ftofc_faer_blas::*;

/// Small deterministic generator (no dependency), values in [-1, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
    fn mat(&mut self, len: usize) -> Vec<f64> {
        (0..len).map(|_| self.next()).collect()
    }
}

fn c(x: u8) -> core::ffi::c_char {
    x as core::ffi::c_char
}

/// Column-major element with leading dimension.
fn at(a: &[f64], ld: usize, i: usize, j: usize) -> f64 {
    a[i + j * ld]
}

#[test]
fn dgemm_matches_naive_loops_with_padding_and_transposes() {
    let mut g = Lcg(1);
    for &(m, n, k) in &[(1usize, 1usize, 1usize), (3, 4, 5), (7, 2, 6)] {
        for &(ta, tb) in &[(b'N', b'N'), (b'T', b'N'), (b'N', b'T'), (b'T', b'T')] {
            let (ar, ac) = if ta == b'N' { (m, k) } else { (k, m) };
            let (br, bc) = if tb == b'N' { (k, n) } else { (n, k) };
            let (lda, ldb, ldc) = (ar + 2, br + 1, m + 3);
            let a = g.mat(lda * ac);
            let b = g.mat(ldb * bc);
            let c0 = g.mat(ldc * n);
            let mut cc = c0.clone();
            let (alpha, beta) = (0.7, -1.3);
            let (mi, ni, ki) = (m as i32, n as i32, k as i32);
            let (lai, lbi, lci) = (lda as i32, ldb as i32, ldc as i32);
            unsafe {
                dgemm_(
                    &c(ta),
                    &c(tb),
                    &mi,
                    &ni,
                    &ki,
                    &alpha,
                    a.as_ptr(),
                    &lai,
                    b.as_ptr(),
                    &lbi,
                    &beta,
                    cc.as_mut_ptr(),
                    &lci,
                );
            }
            for j in 0..n {
                for i in 0..m {
                    let mut s = 0.0;
                    for l in 0..k {
                        let x = if ta == b'N' {
                            at(&a, lda, i, l)
                        } else {
                            at(&a, lda, l, i)
                        };
                        let y = if tb == b'N' {
                            at(&b, ldb, l, j)
                        } else {
                            at(&b, ldb, j, l)
                        };
                        s += x * y;
                    }
                    let want = alpha * s + beta * at(&c0, ldc, i, j);
                    assert!((cc[i + j * ldc] - want).abs() < 1e-12);
                }
                // padding rows untouched
                for i in m..ldc {
                    assert_eq!(cc[i + j * ldc], c0[i + j * ldc]);
                }
            }
        }
    }
}

#[test]
fn beta_zero_does_not_read_c() {
    let a = [1.0, 2.0];
    let x = [3.0];
    let mut y = [f64::NAN, f64::NAN];
    let (m, n, one, inc) = (2, 1, 1.0, 1);
    unsafe {
        dgemv_(
            &c(b'N'),
            &m,
            &n,
            &one,
            a.as_ptr(),
            &m,
            x.as_ptr(),
            &inc,
            &0.0,
            y.as_mut_ptr(),
            &inc,
        )
    };
    assert_eq!(y, [3.0, 6.0]);
}

#[test]
fn dgemv_dsymv_match_naive() {
    let mut g = Lcg(2);
    let (m, n, lda) = (5usize, 3usize, 7usize);
    let a = g.mat(lda * n);
    let x = g.mat(2 * m);
    let y0 = g.mat(m);
    let mut y = y0.clone();
    let (mi, ni, li, inc1, inc2) = (m as i32, n as i32, lda as i32, 2, 1);
    unsafe {
        dgemv_(
            &c(b'T'),
            &mi,
            &ni,
            &2.0,
            a.as_ptr(),
            &li,
            x.as_ptr(),
            &inc1,
            &0.5,
            y.as_mut_ptr(),
            &inc2,
        )
    };
    for j in 0..n {
        let s: f64 = (0..m).map(|i| at(&a, lda, i, j) * x[2 * i]).sum();
        assert!((y[j] - (2.0 * s + 0.5 * y0[j])).abs() < 1e-12);
    }
    // dsymv with the upper triangle only (lower filled with garbage)
    let n = 4usize;
    let ld = 6usize;
    let mut s = g.mat(ld * n);
    let full: Vec<f64> = (0..n * n)
        .map(|k| {
            let (i, j) = (k % n, k / n);
            at(&s, ld, i.min(j), i.max(j))
        })
        .collect();
    for j in 0..n {
        for i in j + 1..n {
            s[i + j * ld] = 1e300;
        }
    }
    let x = g.mat(n);
    let mut y = vec![0.0; n];
    let (ni, li, inc) = (n as i32, ld as i32, 1);
    unsafe {
        dsymv_(
            &c(b'U'),
            &ni,
            &1.0,
            s.as_ptr(),
            &li,
            x.as_ptr(),
            &inc,
            &0.0,
            y.as_mut_ptr(),
            &inc,
        )
    };
    for i in 0..n {
        let want: f64 = (0..n).map(|j| full[i + j * n] * x[j]).sum();
        assert!((y[i] - want).abs() < 1e-12);
    }
}

#[test]
fn dsyrk_dsyr2k_touch_one_triangle() {
    let mut g = Lcg(3);
    let (n, k) = (4usize, 3usize);
    let a = g.mat(n * k);
    let b = g.mat(n * k);
    let c0 = g.mat(n * n);
    let (ni, ki) = (n as i32, k as i32);
    let mut cc = c0.clone();
    unsafe {
        dsyrk_(
            &c(b'L'),
            &c(b'N'),
            &ni,
            &ki,
            &1.5,
            a.as_ptr(),
            &ni,
            &0.5,
            cc.as_mut_ptr(),
            &ni,
        )
    };
    let mut c2 = c0.clone();
    unsafe {
        dsyr2k_(
            &c(b'U'),
            &c(b'N'),
            &ni,
            &ki,
            &1.0,
            a.as_ptr(),
            &ni,
            b.as_ptr(),
            &ni,
            &0.0,
            c2.as_mut_ptr(),
            &ni,
        )
    };
    for j in 0..n {
        for i in 0..n {
            let aa: f64 = (0..k).map(|l| at(&a, n, i, l) * at(&a, n, j, l)).sum();
            let ab: f64 = (0..k)
                .map(|l| at(&a, n, i, l) * at(&b, n, j, l) + at(&b, n, i, l) * at(&a, n, j, l))
                .sum();
            if i >= j {
                assert!((cc[i + j * n] - (1.5 * aa + 0.5 * c0[i + j * n])).abs() < 1e-12);
            } else {
                assert_eq!(cc[i + j * n], c0[i + j * n]);
            }
            if i <= j {
                assert!((c2[i + j * n] - ab).abs() < 1e-12);
            } else {
                assert_eq!(c2[i + j * n], c0[i + j * n]);
            }
        }
    }
}

fn spd(g: &mut Lcg, n: usize) -> Vec<f64> {
    let b = g.mat(n * n);
    let mut a = vec![0.0; n * n];
    for j in 0..n {
        for i in 0..n {
            a[i + j * n] = (0..n).map(|l| b[i + l * n] * b[j + l * n]).sum::<f64>()
                + if i == j { n as f64 } else { 0.0 };
        }
    }
    a
}

#[test]
fn dpotrf_dpotrs_reconstruct_and_solve() {
    let mut g = Lcg(4);
    for n in [1usize, 5] {
        let a = spd(&mut g, n);
        for uplo in [b'L', b'U'] {
            let mut f = a.clone();
            let (ni, mut info) = (n as i32, -7);
            unsafe { dpotrf_(&c(uplo), &ni, f.as_mut_ptr(), &ni, &mut info) };
            assert_eq!(info, 0);
            // L from the factor, reconstruct L L^T
            let l = |i: usize, j: usize| {
                if i < j {
                    0.0
                } else if uplo == b'L' {
                    f[i + j * n]
                } else {
                    f[j + i * n]
                }
            };
            for j in 0..n {
                for i in 0..n {
                    let r: f64 = (0..n).map(|k| l(i, k) * l(j, k)).sum();
                    assert!((r - a[i + j * n]).abs() < 1e-10);
                }
            }
            let x: Vec<f64> = g.mat(n);
            let mut b: Vec<f64> = (0..n)
                .map(|i| (0..n).map(|j| a[i + j * n] * x[j]).sum())
                .collect();
            let one = 1;
            unsafe {
                dpotrs_(
                    &c(uplo),
                    &ni,
                    &one,
                    f.as_ptr(),
                    &ni,
                    b.as_mut_ptr(),
                    &ni,
                    &mut info,
                )
            };
            assert_eq!(info, 0);
            for i in 0..n {
                assert!((b[i] - x[i]).abs() < 1e-10);
            }
        }
    }
    // not positive definite: info names the failing minor
    let mut bad = vec![1.0, 2.0, 2.0, 1.0];
    let (n, mut info) = (2, 0);
    unsafe { dpotrf_(&c(b'L'), &n, bad.as_mut_ptr(), &n, &mut info) };
    assert_eq!(info, 2);
}

#[test]
fn dgesv_solves_and_reports_singular() {
    let mut g = Lcg(5);
    let n = 6usize;
    let lda = 8usize;
    let a = g.mat(lda * n);
    let x = g.mat(n);
    let mut b: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| at(&a, lda, i, j) * x[j]).sum())
        .collect();
    let mut f = a.clone();
    let mut ipiv = vec![0i32; n];
    let (ni, li, one, mut info) = (n as i32, lda as i32, 1, -1);
    unsafe {
        dgesv_(
            &ni,
            &one,
            f.as_mut_ptr(),
            &li,
            ipiv.as_mut_ptr(),
            b.as_mut_ptr(),
            &ni,
            &mut info,
        )
    };
    assert_eq!(info, 0);
    for i in 0..n {
        assert!((b[i] - x[i]).abs() < 1e-9, "{} vs {}", b[i], x[i]);
    }
    let mut s = vec![1.0, 2.0, 2.0, 4.0];
    let mut rhs = vec![1.0, 1.0];
    let mut ip = vec![0i32; 2];
    let two = 2;
    unsafe {
        dgesv_(
            &two,
            &one,
            s.as_mut_ptr(),
            &two,
            ip.as_mut_ptr(),
            rhs.as_mut_ptr(),
            &two,
            &mut info,
        )
    };
    assert_eq!(info, 2);
}

#[test]
fn dsyevr_query_then_decompose() {
    let mut g = Lcg(6);
    for n in [1usize, 4, 9] {
        let a = spd(&mut g, n);
        let ni = n as i32;
        let mut work = vec![0.0];
        let mut iwork = vec![0i32];
        let (mut m, mut info) = (0, -1);
        let mut w = vec![0.0; n];
        let mut z = vec![0.0; n * n];
        let mut isuppz = vec![0i32; 2 * n];
        let mut f = a.clone();
        let (zero, neg1, izero) = (0.0, -1, 0);
        unsafe {
            dsyevr_(
                &c(b'V'),
                &c(b'A'),
                &c(b'U'),
                &ni,
                f.as_mut_ptr(),
                &ni,
                &zero,
                &zero,
                &izero,
                &izero,
                &-1.0,
                &mut m,
                w.as_mut_ptr(),
                z.as_mut_ptr(),
                &ni,
                isuppz.as_mut_ptr(),
                work.as_mut_ptr(),
                &neg1,
                iwork.as_mut_ptr(),
                &neg1,
                &mut info,
            );
        }
        assert_eq!(info, 0);
        assert!(work[0] >= 26.0 * n as f64 && iwork[0] >= 10 * ni);
        work.resize(work[0] as usize, 0.0);
        iwork.resize(iwork[0] as usize, 0);
        let (lw, liw) = (work.len() as i32, iwork.len() as i32);
        unsafe {
            dsyevr_(
                &c(b'V'),
                &c(b'A'),
                &c(b'U'),
                &ni,
                f.as_mut_ptr(),
                &ni,
                &zero,
                &zero,
                &izero,
                &izero,
                &-1.0,
                &mut m,
                w.as_mut_ptr(),
                z.as_mut_ptr(),
                &ni,
                isuppz.as_mut_ptr(),
                work.as_mut_ptr(),
                &lw,
                iwork.as_mut_ptr(),
                &liw,
                &mut info,
            );
        }
        assert_eq!((info, m), (0, ni));
        assert!(w.windows(2).all(|p| p[0] <= p[1]), "ascending");
        // A = Z diag(w) Z^T and A z_k = w_k z_k
        for j in 0..n {
            for i in 0..n {
                let r: f64 = (0..n).map(|k| z[i + k * n] * w[k] * z[j + k * n]).sum();
                assert!((r - a[i + j * n]).abs() < 1e-9 * (1.0 + w[n - 1]));
            }
        }
        // trace equals the sum of eigenvalues (independent of the vectors)
        let tr: f64 = (0..n).map(|i| a[i + i * n]).sum();
        assert!((tr - w.iter().sum::<f64>()).abs() < 1e-9 * tr);
        // too small a workspace is an argument error
        let short = 1;
        unsafe {
            dsyevr_(
                &c(b'N'),
                &c(b'A'),
                &c(b'U'),
                &ni,
                f.as_mut_ptr(),
                &ni,
                &zero,
                &zero,
                &izero,
                &izero,
                &-1.0,
                &mut m,
                w.as_mut_ptr(),
                z.as_mut_ptr(),
                &ni,
                isuppz.as_mut_ptr(),
                work.as_mut_ptr(),
                &short,
                iwork.as_mut_ptr(),
                &liw,
                &mut info,
            );
        }
        assert_eq!(info, -18);
    }
}

#[test]
fn dgesdd_dgesvd_reconstruct() {
    let mut g = Lcg(7);
    for &(m, n) in &[(1usize, 1usize), (5, 5), (6, 3), (3, 6)] {
        let k = m.min(n);
        let lda = m + 1;
        let a = g.mat(lda * n);
        for gesdd in [true, false] {
            let mut f = a.clone();
            let mut s = vec![0.0; k];
            let mut u = vec![0.0; m * k];
            let mut vt = vec![0.0; k * n];
            let mut work = vec![0.0];
            let mut iwork = vec![0i32; 8 * k];
            let (mi, ni, li, ki) = (m as i32, n as i32, lda as i32, k as i32);
            let mut info = -1;
            for pass in 0..2 {
                let lw = if pass == 0 { -1 } else { work.len() as i32 };
                unsafe {
                    if gesdd {
                        dgesdd_(
                            &c(b'S'),
                            &mi,
                            &ni,
                            f.as_mut_ptr(),
                            &li,
                            s.as_mut_ptr(),
                            u.as_mut_ptr(),
                            &mi,
                            vt.as_mut_ptr(),
                            &ki,
                            work.as_mut_ptr(),
                            &lw,
                            iwork.as_mut_ptr(),
                            &mut info,
                        );
                    } else {
                        dgesvd_(
                            &c(b'S'),
                            &c(b'S'),
                            &mi,
                            &ni,
                            f.as_mut_ptr(),
                            &li,
                            s.as_mut_ptr(),
                            u.as_mut_ptr(),
                            &mi,
                            vt.as_mut_ptr(),
                            &ki,
                            work.as_mut_ptr(),
                            &lw,
                            &mut info,
                        );
                    }
                }
                assert_eq!(info, 0);
                if pass == 0 {
                    work.resize(work[0] as usize, 0.0);
                }
            }
            assert!(s.windows(2).all(|p| p[0] >= p[1]) && s.iter().all(|x| *x >= 0.0));
            for j in 0..n {
                for i in 0..m {
                    let r: f64 = (0..k).map(|l| u[i + l * m] * s[l] * vt[l + j * k]).sum();
                    assert!((r - at(&a, lda, i, j)).abs() < 1e-10);
                }
            }
            // Frobenius norm squared equals the sum of squared singular values
            let fro: f64 = (0..n)
                .map(|j| (0..m).map(|i| at(&a, lda, i, j).powi(2)).sum::<f64>())
                .sum();
            assert!((fro - s.iter().map(|x| x * x).sum::<f64>()).abs() < 1e-10 * fro.max(1.0));
        }
    }
}

#[test]
fn invalid_arguments_are_reported_not_crashed() {
    let mut a = [1.0];
    let (n, bad_lda, mut info) = (2, 1, 0);
    unsafe { dpotrf_(&c(b'L'), &n, a.as_mut_ptr(), &bad_lda, &mut info) };
    assert_eq!(info, -4);
    unsafe { dpotrf_(&c(b'X'), &n, a.as_mut_ptr(), &n, &mut info) };
    assert_eq!(info, -1);
    assert_eq!(
        dense::dgemm(
            b'N',
            b'N',
            2,
            2,
            2,
            1.0,
            &[0.0; 3],
            2,
            &[0.0; 4],
            2,
            0.0,
            &mut [0.0; 4],
            2
        ),
        Err(-7)
    );
}
