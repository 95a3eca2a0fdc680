//! Exact re-verification: decides positive definiteness of symmetric matrices with rational
//! entries (no rounding anywhere), the check that makes a solver's answer a certificate.
//!
//! Every `f64` is a dyadic rational, so a matrix returned by the solver is converted exactly;
//! the test is an `L D L^T` elimination in rationals (equivalently Sylvester's criterion: all
//! pivots are ratios of consecutive leading minors), positive definite iff every pivot is > 0.

use crate::rational::to_f64;
use faer::Mat;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

#[cfg_attr(not(feature = "internals"), allow(dead_code))] // used by tests and `internals` users
/// A dense row-major square matrix of exact rationals.
#[derive(Clone, Debug, PartialEq)]
pub struct RatMat {
    /// Order `n`.
    pub n: usize,
    /// Entries, row-major, `n * n`.
    pub a: Vec<BigRational>,
}

/// The exact value of a finite `f64` (`None` for NaN or infinity).
///
/// ```
/// use ftofc_design_core::certificate::exact::rational;
/// assert_eq!(rational(0.75).unwrap().to_string(), "3/4");
/// assert!(rational(f64::NAN).is_none());
/// ```
pub fn rational(x: f64) -> Option<BigRational> {
    BigRational::from_float(x)
}

/// A rational `r >= x` close to `x` (relative gap about `1e-12`), for constants such as
/// `e / (1 + e)` that are only known as a rounded `f64`: a bound checked at `r` covers `x`.
pub fn rational_upper(x: f64) -> Option<BigRational> {
    let bump = x.abs() * 1e-12 + f64::MIN_POSITIVE;
    rational(x + bump)
}

#[cfg_attr(not(feature = "internals"), allow(dead_code))] // used by tests and `internals` users
impl RatMat {
    /// The exact image of a square `f64` matrix; `None` when an entry is not finite or the
    /// matrix is not square.
    pub fn from_f64(m: &Mat<f64>) -> Option<Self> {
        let n = m.nrows();
        if m.ncols() != n {
            return None;
        }
        let a = (0..n * n)
            .map(|k| rational(m[(k / n, k % n)]))
            .collect::<Option<Vec<_>>>()?;
        Some(Self { n, a })
    }

    /// The identity of order `n`.
    pub fn identity(n: usize) -> Self {
        let mut a = vec![BigRational::zero(); n * n];
        for i in 0..n {
            a[i * n + i] = BigRational::one();
        }
        Self { n, a }
    }

    /// Entry `(i, j)`.
    pub fn at(&self, i: usize, j: usize) -> &BigRational {
        &self.a[i * self.n + j]
    }

    /// The transpose.
    pub fn transpose(&self) -> Self {
        let n = self.n;
        let a = (0..n * n)
            .map(|k| self.a[(k % n) * n + k / n].clone())
            .collect();
        Self { n, a }
    }

    /// `self * other`.
    pub fn mul(&self, other: &Self) -> Self {
        let n = self.n;
        let mut a = vec![BigRational::zero(); n * n];
        for i in 0..n {
            for k in 0..n {
                let x = self.at(i, k);
                if x.is_zero() {
                    continue;
                }
                for j in 0..n {
                    let y = other.at(k, j);
                    if !y.is_zero() {
                        a[i * n + j] += x * y;
                    }
                }
            }
        }
        Self { n, a }
    }

    /// `self + s * other`.
    pub fn add_scaled(&self, s: &BigRational, other: &Self) -> Self {
        let a = self
            .a
            .iter()
            .zip(&other.a)
            .map(|(x, y)| x + s * y)
            .collect();
        Self { n: self.n, a }
    }

    /// `-self`.
    pub fn neg(&self) -> Self {
        Self {
            n: self.n,
            a: self.a.iter().map(|x| -x).collect(),
        }
    }

    /// True when the matrix is exactly symmetric.
    pub fn is_symmetric(&self) -> bool {
        (0..self.n).all(|i| (0..i).all(|j| self.at(i, j) == self.at(j, i)))
    }

    /// The pivots `d_1..d_n` of the symmetric elimination `A = L D L^T`, stopping at the first
    /// pivot that is not > 0 (which is then the last entry). Positive definite iff all `n`
    /// pivots are present and > 0.
    pub fn ldlt_pivots(&self) -> Vec<BigRational> {
        let n = self.n;
        let mut w = self.a.clone();
        let mut piv = Vec::with_capacity(n);
        for k in 0..n {
            let d = w[k * n + k].clone();
            let positive = d.is_positive();
            piv.push(d.clone());
            if !positive {
                break;
            }
            for i in k + 1..n {
                let lik = &w[i * n + k] / &d;
                if lik.is_zero() {
                    continue;
                }
                for j in k + 1..=i {
                    let t = &lik * &w[k * n + j];
                    w[i * n + j] -= t;
                    w[j * n + i] = w[i * n + j].clone();
                }
            }
        }
        piv
    }

    /// Exact decision: symmetric and positive definite.
    pub fn is_positive_definite(&self) -> bool {
        self.is_symmetric() && {
            let p = self.ldlt_pivots();
            p.len() == self.n && p.iter().all(|d| d.is_positive())
        }
    }

    /// Entries as `f64` (nearest).
    pub fn to_f64(&self) -> Mat<f64> {
        Mat::from_fn(self.n, self.n, |i, j| to_f64(&self.a[i * self.n + j]))
    }
}

/// [`rational_upper`] as an `f64` (exact: the bound is itself an `f64`).
pub fn upper_f64(x: f64) -> Option<f64> {
    rational_upper(x).map(|r| to_f64(&r))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::certificate::dense::from_row_major;
    use crate::rational::{q_frac, q_int};

    #[test]
    fn known_definite_and_indefinite_matrices() {
        // [[2, -1], [-1, 2]] is PD (minors 2, 3); [[1, 2], [2, 1]] is not (det -3).
        assert!(
            RatMat::from_f64(&from_row_major(&[2.0, -1.0, -1.0, 2.0], 2))
                .unwrap()
                .is_positive_definite()
        );
        assert!(!RatMat::from_f64(&from_row_major(&[1.0, 2.0, 2.0, 1.0], 2))
            .unwrap()
            .is_positive_definite());
        // PSD but singular is not PD.
        assert!(!RatMat::from_f64(&from_row_major(&[1.0, 1.0, 1.0, 1.0], 2))
            .unwrap()
            .is_positive_definite());
        // Not symmetric.
        assert!(!RatMat::from_f64(&from_row_major(&[2.0, 0.5, 0.0, 2.0], 2))
            .unwrap()
            .is_positive_definite());
    }

    #[test]
    fn pivots_are_ratios_of_leading_minors() {
        // Hilbert 3x3: leading minors 1, 1/12, 1/2160; pivots 1, 1/12, 1/180.
        let h = |i: usize, j: usize| q_frac(1, (i + j + 1) as i64);
        let a = (0..9).map(|k| h(k / 3, k % 3)).collect();
        let m = RatMat { n: 3, a };
        let p = m.ldlt_pivots();
        assert_eq!(p[0], q_int(1));
        assert_eq!(p[1], BigRational::new(1.into(), 12.into()));
        assert_eq!(p[2], BigRational::new(1.into(), 180.into()));
        // a tiny exact perturbation that makes it indefinite is caught
        let mut bad = m.clone();
        bad.a[8] -= BigRational::new(1.into(), 179.into());
        assert!(!bad.is_positive_definite());
    }

    #[test]
    fn upper_bound_is_above() {
        let e = std::f64::consts::E;
        let x = e / (1.0 + e);
        let r = rational_upper(x).unwrap();
        assert!(r > rational(x).unwrap());
        assert!((to_f64(&r) - x).abs() < 1e-11);
    }
}
