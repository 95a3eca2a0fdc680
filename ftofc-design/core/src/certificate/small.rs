//! Small dense matrices on the stack (order at most [`MAX_N`] = 9, the observer's `p + 1` for
//! `p <= 8`) for the floating-point heuristics that run once per vertex and candidate in the
//! sampled certificate (decay rates, step limits): no allocation per product, and a cyclic
//! Jacobi eigenvalue iteration instead of a general solver. Floating point only: these choose
//! what to verify; the exact check decides.

use super::dense::Mat;

/// Largest order held.
pub(crate) const MAX_N: usize = 9;

/// An `n x n` matrix, `n <= MAX_N`, row-major in a fixed array.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Small {
    n: usize,
    a: [[f64; MAX_N]; MAX_N],
}

impl Small {
    /// The zero matrix of order `n` (`n <= MAX_N`).
    fn zeros(n: usize) -> Self {
        debug_assert!(n <= MAX_N);
        Self {
            n,
            a: [[0.0; MAX_N]; MAX_N],
        }
    }

    /// A copy of `m`, `None` when its order exceeds [`MAX_N`].
    pub(crate) fn from_mat(m: &Mat<f64>) -> Option<Self> {
        let n = m.nrows();
        (n <= MAX_N && m.ncols() == n).then(|| {
            let mut s = Self::zeros(n);
            for i in 0..n {
                for j in 0..n {
                    s.a[i][j] = m[(i, j)];
                }
            }
            s
        })
    }

    /// As a dense matrix.
    pub(crate) fn to_mat(self) -> Mat<f64> {
        Mat::from_fn(self.n, self.n, |i, j| self.a[i][j])
    }

    /// Entry `(i, j)`.
    #[cfg(test)]
    fn at(&self, i: usize, j: usize) -> f64 {
        self.a[i][j]
    }

    /// `self * b`.
    pub(crate) fn mul(&self, b: &Small) -> Small {
        let n = self.n;
        let mut c = Small::zeros(n);
        for i in 0..n {
            for k in 0..n {
                let x = self.a[i][k];
                if x == 0.0 {
                    continue;
                }
                for j in 0..n {
                    c.a[i][j] += x * b.a[k][j];
                }
            }
        }
        c
    }

    /// `self^T`.
    pub(crate) fn t(&self) -> Small {
        let mut c = Small::zeros(self.n);
        for i in 0..self.n {
            for j in 0..self.n {
                c.a[j][i] = self.a[i][j];
            }
        }
        c
    }

    /// `-(F^T E + E F + 2 beta E) - dt F^T E F` for `F = self`, the sampled vertex block.
    pub(crate) fn vertex_term(&self, e: &Small, beta: f64, dt: f64) -> Small {
        let ft = self.t();
        let fte = ft.mul(e);
        let ef = e.mul(self);
        let ftef = fte.mul(self);
        let mut out = Small::zeros(self.n);
        for i in 0..self.n {
            for j in 0..self.n {
                out.a[i][j] =
                    -(fte.a[i][j] + ef.a[i][j] + 2.0 * beta * e.a[i][j]) - dt * ftef.a[i][j];
            }
        }
        out
    }

    /// Lower Cholesky factor of the symmetric part, `None` unless numerically positive
    /// definite.
    pub(crate) fn cholesky(&self) -> Option<Small> {
        let n = self.n;
        let mut l = Small::zeros(n);
        for j in 0..n {
            let mut d = self.a[j][j];
            for t in 0..j {
                d -= l.a[j][t] * l.a[j][t];
            }
            if !(d > 0.0 && d.is_finite()) {
                return None;
            }
            let d = d.sqrt();
            l.a[j][j] = d;
            for i in j + 1..n {
                let mut s = 0.5 * (self.a[i][j] + self.a[j][i]);
                for t in 0..j {
                    s -= l.a[i][t] * l.a[j][t];
                }
                l.a[i][j] = s / d;
            }
        }
        Some(l)
    }

    /// `L^{-1}` of a lower-triangular `L = self` with nonzero diagonal.
    pub(crate) fn lower_inverse(&self) -> Small {
        let n = self.n;
        let mut w = Small::zeros(n);
        for c in 0..n {
            for i in c..n {
                let mut s = if i == c { 1.0 } else { 0.0 };
                for t in c..i {
                    s -= self.a[i][t] * w.a[t][c];
                }
                w.a[i][c] = s / self.a[i][i];
            }
        }
        w
    }

    /// `(lambda_min, lambda_max)` of `X` relative to `P = C C^T`, i.e. of `C^{-1} X C^{-T}`,
    /// with `self = C^{-1}` ([`Small::lower_inverse`] of `P`'s Cholesky factor).
    pub(crate) fn whitened_extremes(&self, x: &Small) -> (f64, f64) {
        self.mul(x).mul(&self.t()).sym_extremes()
    }

    /// `(lambda_min, lambda_max)` of the symmetric part by cyclic Jacobi rotations; `NaN`s
    /// for a non-finite matrix.
    pub(crate) fn sym_extremes(&self) -> (f64, f64) {
        let n = self.n;
        let mut a = Small::zeros(n);
        for i in 0..n {
            for j in 0..n {
                a.a[i][j] = 0.5 * (self.a[i][j] + self.a[j][i]);
            }
        }
        if a.a.iter().flatten().any(|v| !v.is_finite()) {
            return (f64::NAN, f64::NAN);
        }
        let a = &mut a.a;
        for _ in 0..60 {
            let (mut off, mut all) = (0.0, 0.0);
            for (i, row) in a.iter().enumerate().take(n) {
                for (j, v) in row.iter().enumerate().take(n) {
                    let s = v * v;
                    all += s;
                    if i != j {
                        off += s;
                    }
                }
            }
            // off-diagonal Frobenius norm below 1e-13 of the whole: every eigenvalue within
            // 1e-13 of the norm (Weyl), ample for a heuristic (rounding keeps it from 0)
            if off <= all * 1e-26 {
                break;
            }
            for p in 0..n {
                for q in p + 1..n {
                    let apq = a[p][q];
                    if apq == 0.0 {
                        continue;
                    }
                    let theta = (a[q][q] - a[p][p]) / (2.0 * apq);
                    let t = if theta.is_finite() {
                        let t = 1.0 / (theta.abs() + theta.mul_add(theta, 1.0).sqrt());
                        if theta < 0.0 {
                            -t
                        } else {
                            t
                        }
                    } else {
                        0.0
                    };
                    let c = 1.0 / t.mul_add(t, 1.0).sqrt();
                    let s = t * c;
                    for row in a.iter_mut().take(n) {
                        let (kp, kq) = (row[p], row[q]);
                        row[p] = c * kp - s * kq;
                        row[q] = s * kp + c * kq;
                    }
                    // rows p < q
                    let (top, bottom) = a.split_at_mut(q);
                    for (x, y) in top[p].iter_mut().zip(bottom[0].iter_mut()).take(n) {
                        let (pk, qk) = (*x, *y);
                        *x = c * pk - s * qk;
                        *y = s * pk + c * qk;
                    }
                }
            }
        }
        (0..n).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), i| {
            (lo.min(a[i][i]), hi.max(a[i][i]))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::certificate::dense::{max_eig, min_eig};

    /// A deterministic pseudo-random symmetric matrix of order `n`, entries spread over
    /// several decades.
    fn sample(n: usize, seed: u64) -> Mat<f64> {
        let mut s = seed;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 10f64.powi(((s >> 5) % 4) as i32)
        };
        let m = Mat::<f64>::from_fn(n, n, |_, _| next());
        Mat::from_fn(n, n, |i, j| m[(i, j)] + m[(j, i)])
    }

    #[test]
    fn jacobi_extremes_match_the_general_solver() {
        for n in 1..=MAX_N {
            for seed in 0..20 {
                let m = sample(n, seed);
                let (lo, hi) = Small::from_mat(&m).unwrap().sym_extremes();
                let scale = hi.abs().max(lo.abs());
                assert!((lo - min_eig(&m)).abs() <= 1e-12 * scale, "n {n}: {lo}");
                assert!((hi - max_eig(&m)).abs() <= 1e-12 * scale, "n {n}: {hi}");
            }
        }
    }

    #[test]
    fn products_factor_and_inverse_agree_with_the_dense_routines() {
        use crate::certificate::dense::{cholesky, lower_inverse, matmul};
        let (a, b) = (sample(5, 1), sample(5, 2));
        let (sa, sb) = (Small::from_mat(&a).unwrap(), Small::from_mat(&b).unwrap());
        let ab = matmul(&a, &b);
        let sab = sa.mul(&sb);
        let spd = matmul(&a, &a.transpose().to_owned());
        let l = cholesky(&spd).unwrap();
        let sl = Small::from_mat(&spd).unwrap().cholesky().unwrap();
        let (li, sli) = (lower_inverse(&l), sl.lower_inverse());
        for i in 0..5 {
            for j in 0..5 {
                assert_eq!(sab.at(i, j), ab[(i, j)]);
                assert_eq!(sa.t().at(i, j), a[(j, i)]);
                assert_eq!(sl.at(i, j), l[(i, j)]);
                assert_eq!(sli.at(i, j), li[(i, j)]);
            }
        }
        assert!(Small::from_mat(&sample(MAX_N + 1, 0)).is_none());
    }
}
