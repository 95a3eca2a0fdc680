//! Exact matrices of dyadic rationals (`m * 2^e`, `m` an integer), the fast form of the exact
//! re-check.
//!
//! Every finite `f64` is a dyadic rational, and sums and products of dyadic rationals stay
//! dyadic, so the inequalities of a certificate (built from `f64` data and an `f64` matrix `P`)
//! can be evaluated exactly on integer matrices with one common power-of-two exponent: no
//! rational normalization (gcd) anywhere. Positive definiteness of the integer matrix (the
//! exponent is a positive factor) is decided by fraction-free `L D L^T` elimination (Bareiss):
//! its pivots are the leading principal minors, so this is Sylvester's criterion, exactly.

use faer::Mat;
use num_bigint::BigInt;
use num_traits::{One, Signed, Zero};

/// A dense row-major square matrix with entries `m[k] * 2^e` (exact).
#[derive(Clone, Debug, PartialEq)]
pub struct DyadicMat {
    /// Order `n`.
    pub n: usize,
    /// Integer mantissas, row-major, `n * n`.
    pub m: Vec<BigInt>,
    /// The common binary exponent.
    pub e: i64,
}

/// `x = mant * 2^exp` exactly, `mant` odd (or `(0, 0)` for zero); `None` for NaN or infinity.
///
/// ```
/// use ftofc_design_core::certificate::dyadic::decode;
/// assert_eq!(decode(0.75), Some((3, -2)));
/// assert_eq!(decode(-12.0), Some((-3, 2)));
/// assert_eq!(decode(0.0), Some((0, 0)));
/// assert!(decode(f64::INFINITY).is_none());
/// ```
pub fn decode(x: f64) -> Option<(i64, i64)> {
    if !x.is_finite() {
        return None;
    }
    if x == 0.0 {
        return Some((0, 0));
    }
    let bits = x.to_bits();
    let field = ((bits >> 52) & 0x7ff) as i64;
    let frac = (bits & ((1u64 << 52) - 1)) as i64;
    let (mut mant, mut exp) = if field == 0 {
        (frac, -1074)
    } else {
        (frac | (1i64 << 52), field - 1075)
    };
    let tz = mant.trailing_zeros() as i64;
    mant >>= tz;
    exp += tz;
    Some((if x < 0.0 { -mant } else { mant }, exp))
}

/// `x` rounded towards zero to `bits` significant bits (exact dyadic, fewer bits for the
/// exact arithmetic that follows).
pub fn truncate_bits(x: f64, bits: u32) -> f64 {
    match decode(x) {
        Some((m, e)) if m != 0 => {
            let len = 64 - m.unsigned_abs().leading_zeros();
            if len <= bits {
                x
            } else {
                let drop = len - bits;
                let mm = (m.unsigned_abs() >> drop) as f64 * 2f64.powi((e + drop as i64) as i32);
                if m < 0 {
                    -mm
                } else {
                    mm
                }
            }
        }
        _ => x,
    }
}

/// The smallest dyadic `>= x` with at most `bits` significant bits (exact).
///
/// ```
/// use ftofc_design_core::certificate::dyadic::ceil_bits;
/// let u = ceil_bits(0.1, 12);
/// assert!(u >= 0.1 && u < 0.1 * (1.0 + 2f64.powi(-10)));
/// assert_eq!(ceil_bits(-0.1, 12), ftofc_design_core::certificate::dyadic::truncate_bits(-0.1, 12));
/// ```
pub fn ceil_bits(x: f64, bits: u32) -> f64 {
    let t = truncate_bits(x, bits);
    if t >= x || x < 0.0 {
        return t;
    }
    // t < x, both positive: add one unit in the last kept place
    match decode(t) {
        Some((m, e)) if m != 0 => {
            let len = 64 - m.unsigned_abs().leading_zeros();
            let unit = 2f64.powi((e - (bits as i64 - len as i64)) as i32);
            t + unit
        }
        _ => x,
    }
}

/// An exact dyadic scalar `m 2^e` (the scalar side conditions of the fast certificate test).
/// Equality is of the representation (equal parts imply equal values, not conversely).
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Dy {
    m: BigInt,
    e: i64,
}

impl Dy {
    /// The exact value of a finite `f64`.
    pub(crate) fn from_f64(x: f64) -> Option<Dy> {
        decode(x).map(|(m, e)| Dy {
            m: BigInt::from(m),
            e,
        })
    }

    /// `m 2^e` from integer parts.
    pub(crate) fn new(m: BigInt, e: i64) -> Dy {
        Dy { m, e }
    }

    /// `self * o`.
    pub(crate) fn mul(&self, o: &Dy) -> Dy {
        Dy {
            m: &self.m * &o.m,
            e: self.e + o.e,
        }
    }

    /// `self + o`.
    pub(crate) fn add(&self, o: &Dy) -> Dy {
        let e = self.e.min(o.e);
        Dy {
            m: (&self.m << ((self.e - e) as usize)) + (&o.m << ((o.e - e) as usize)),
            e,
        }
    }

    /// `self >= o`.
    pub(crate) fn ge(&self, o: &Dy) -> bool {
        !self.add(&Dy { m: -&o.m, e: o.e }).m.is_negative()
    }

    /// Nearest-ish `f64` (a guess, never a decision).
    pub(crate) fn to_f64(&self) -> f64 {
        use num_traits::ToPrimitive;
        let shift = (self.m.bits() as i64 - 60).max(0);
        let top = (&self.m >> (shift as usize)).to_f64().unwrap_or(0.0);
        let e = (self.e + shift).clamp(-2200, 2200) as i32;
        top * 2f64.powi(e / 2) * 2f64.powi(e - e / 2)
    }
}

impl DyadicMat {
    /// From `(mantissa, exponent)` entries, row-major; the common exponent is the smallest one.
    pub fn from_parts(n: usize, parts: Vec<(BigInt, i64)>) -> Self {
        let e = parts
            .iter()
            .filter(|(m, _)| !m.is_zero())
            .map(|(_, e)| *e)
            .min()
            .unwrap_or(0);
        let m = parts
            .into_iter()
            .map(|(m, ei)| {
                if m.is_zero() {
                    m
                } else {
                    m << ((ei - e) as usize)
                }
            })
            .collect();
        Self { n, m, e }
    }

    /// The exact image of a square `f64` matrix; `None` when an entry is not finite or the
    /// matrix is not square.
    pub fn from_f64(a: &Mat<f64>) -> Option<Self> {
        let n = a.nrows();
        if a.ncols() != n {
            return None;
        }
        let parts = (0..n * n)
            .map(|k| decode(a[(k / n, k % n)]).map(|(m, e)| (BigInt::from(m), e)))
            .collect::<Option<Vec<_>>>()?;
        Some(Self::from_parts(n, parts))
    }

    /// `diag(d)` exactly.
    pub fn diag(d: &[f64]) -> Option<Self> {
        let n = d.len();
        let mut a = Mat::zeros(n, n);
        for (i, x) in d.iter().enumerate() {
            a[(i, i)] = *x;
        }
        Self::from_f64(&a)
    }

    /// The transpose.
    pub fn transpose(&self) -> Self {
        let n = self.n;
        let m = (0..n * n)
            .map(|k| self.m[(k % n) * n + k / n].clone())
            .collect();
        Self { n, m, e: self.e }
    }

    /// `self * other`.
    pub fn mul(&self, other: &Self) -> Self {
        let n = self.n;
        let mut m = vec![BigInt::zero(); n * n];
        for i in 0..n {
            for k in 0..n {
                let x = &self.m[i * n + k];
                if x.is_zero() {
                    continue;
                }
                for j in 0..n {
                    let y = &other.m[k * n + j];
                    if !y.is_zero() {
                        m[i * n + j] += x * y;
                    }
                }
            }
        }
        Self {
            n,
            m,
            e: self.e + other.e,
        }
    }

    /// `self + s * other`, `s` a finite `f64` (exact); `None` when `s` is not finite.
    pub fn add_scaled(&self, s: f64, other: &Self) -> Option<Self> {
        let (sm, se) = decode(s)?;
        let sm = BigInt::from(sm);
        let oe = other.e + se;
        let e = self.e.min(oe);
        let (ls, lo) = ((self.e - e) as usize, (oe - e) as usize);
        let m = self
            .m
            .iter()
            .zip(&other.m)
            .map(|(x, y)| (x << ls) + ((&sm * y) << lo))
            .collect();
        Some(Self { n: self.n, m, e })
    }

    /// `s * self`, `s` a finite `f64` (exact).
    pub fn scale(&self, s: f64) -> Option<Self> {
        let (sm, se) = decode(s)?;
        let sm = BigInt::from(sm);
        Some(Self {
            n: self.n,
            m: self.m.iter().map(|x| x * &sm).collect(),
            e: self.e + se,
        })
    }

    /// True when the matrix is exactly symmetric.
    pub fn is_symmetric(&self) -> bool {
        let n = self.n;
        (0..n).all(|i| (0..i).all(|j| self.m[i * n + j] == self.m[j * n + i]))
    }

    /// Entries as `f64` (nearest-ish); for choosing what to verify, never a decision.
    pub fn to_f64(&self) -> Mat<f64> {
        use num_traits::ToPrimitive;
        let n = self.n;
        Mat::from_fn(n, n, |i, j| {
            let x = &self.m[i * n + j];
            let bits = x.bits() as i64;
            let shift = (bits - 60).max(0);
            let top = (x >> (shift as usize)).to_f64().unwrap_or(0.0);
            let e = self.e + shift;
            top * 2f64.powi(e.clamp(-1100, 1100) as i32)
        })
    }

    /// Exact decision: symmetric and positive definite (Sylvester's criterion by Bareiss
    /// fraction-free elimination: pivot `k` is the leading principal minor of order `k + 1`).
    ///
    /// ```
    /// use ftofc_design_core::certificate::dyadic::DyadicMat;
    /// let a = DyadicMat::from_f64(&faer::mat![[2.0, -1.0], [-1.0, 2.0]]).unwrap();
    /// assert!(a.is_positive_definite());
    /// let b = DyadicMat::from_f64(&faer::mat![[1.0, 2.0], [2.0, 1.0]]).unwrap();
    /// assert!(!b.is_positive_definite());
    /// ```
    pub fn is_positive_definite(&self) -> bool {
        // the fast path pays from order 5 on (measured: slower than Bareiss at order 3)
        self.is_symmetric() && ((self.n > 4 && self.congruence_proves_pd()) || self.bareiss_pd())
    }

    /// The matrix divided by a positive power of two so that its largest entry is of order 1,
    /// as `f64`s (a guess for choosing a congruence, never a decision).
    fn normalized_f64(&self) -> Mat<f64> {
        use num_traits::ToPrimitive;
        let n = self.n;
        let bits = self.m.iter().map(|x| x.bits()).max().unwrap_or(0) as i64;
        Mat::from_fn(n, n, |i, j| {
            let x = &self.m[i * n + j];
            let shift = (x.bits() as i64 - 60).max(0);
            let top = (x >> (shift as usize)).to_f64().unwrap_or(0.0);
            top * 2f64.powi((shift - bits).max(-1100) as i32)
        })
    }

    /// A sufficient exact test (the fast path of [`Self::is_positive_definite`]): with `C` the
    /// floating-point Cholesky factor of a scaled copy and `T` the `f64` matrix `C^{-1}`
    /// (lower triangular with a nonzero diagonal, so invertible), `N = T M T^T` is formed
    /// exactly; a positive diagonal with strict diagonal dominance proves `N`, hence the
    /// congruent `M`, positive definite (Gershgorin). `false` means "not proven" only.
    fn congruence_proves_pd(&self) -> bool {
        let n = self.n;
        let Some(c) = super::dense::cholesky(&self.normalized_f64()) else {
            return false;
        };
        let t = super::dense::lower_inverse(&c);
        if (0..n).any(|i| t[(i, i)] == 0.0) {
            return false;
        }
        let Some(td) = DyadicMat::from_f64(&t) else {
            return false;
        };
        // the common factor 2^e of M is positive: drop it
        let m = DyadicMat {
            n,
            m: self.m.clone(),
            e: 0,
        };
        let nm = td.mul(&m).mul(&td.transpose());
        (0..n).all(|i| {
            let d = &nm.m[i * n + i];
            let off: BigInt = (0..n)
                .filter(|&j| j != i)
                .map(|j| nm.m[i * n + j].abs())
                .sum();
            d.is_positive() && *d > off
        })
    }

    /// Sylvester's criterion by Bareiss fraction-free elimination (the matrix symmetric).
    fn bareiss_pd(&self) -> bool {
        let n = self.n;
        // Drop the common power of two of the mantissas (a positive factor).
        let tz = self
            .m
            .iter()
            .filter_map(|x| x.trailing_zeros())
            .min()
            .unwrap_or(0) as usize;
        let mut a: Vec<BigInt> = self.m.iter().map(|x| x >> tz).collect();
        let mut prev = BigInt::one();
        for k in 0..n {
            let piv = a[k * n + k].clone();
            if !piv.is_positive() {
                return false;
            }
            for i in k + 1..n {
                for j in k + 1..=i {
                    let num = &piv * &a[i * n + j] - &a[i * n + k] * &a[j * n + k];
                    // exact division (Sylvester's identity)
                    debug_assert!((&num % &prev).is_zero());
                    a[i * n + j] = num / &prev;
                }
            }
            prev = piv;
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::certificate::dense::from_row_major;
    use crate::certificate::exact::RatMat;

    #[test]
    fn decode_is_exact() {
        for x in [
            1.0,
            -0.1,
            3.3e-300,
            5e-324,
            1.7e308,
            123.456,
            -2.0f64.powi(-60),
        ] {
            let (m, e) = decode(x).unwrap();
            let h = (e / 2) as i32;
            assert_eq!(m as f64 * 2f64.powi(h) * 2f64.powi(e as i32 - h), x, "{x}");
            assert!(m % 2 != 0);
        }
        assert_eq!(truncate_bits(0.1, 53), 0.1);
        let t = truncate_bits(0.1, 10);
        assert!(t <= 0.1 && t > 0.1 * (1.0 - 2f64.powi(-9)));
    }

    #[test]
    fn agrees_with_rational_ldlt_and_minors() {
        // Pseudo-random symmetric matrices, compared with the rational L D L^T decision.
        let mut rng = crate::certificate::dense::test_rng(12345);
        let mut next = || crate::certificate::dense::unit(rng()) - 0.5;
        let mut agree = 0;
        for n in 1..=6 {
            for _ in 0..20 {
                let mut a = vec![0.0; n * n];
                for i in 0..n {
                    for j in 0..=i {
                        let v = next() * 2f64.powi((next() * 20.0) as i32);
                        a[i * n + j] = v;
                        a[j * n + i] = v;
                    }
                    a[i * n + i] += 0.6 * next().abs() * n as f64;
                }
                let d = DyadicMat::from_f64(&from_row_major(&a, n)).unwrap();
                let r = RatMat::from_f64(&from_row_major(&a, n)).unwrap();
                assert_eq!(d.is_positive_definite(), r.is_positive_definite(), "{a:?}");
                agree += 1;
            }
        }
        assert_eq!(agree, 120);
        // Hilbert-like exact edge: [[1, 1/2], [1/2, 1/4]] is singular, not PD.
        let s = DyadicMat::from_f64(&from_row_major(&[1.0, 0.5, 0.5, 0.25], 2)).unwrap();
        assert!(!s.is_positive_definite());
        // a perturbation by one ulp makes it PD
        let s = DyadicMat::from_f64(&from_row_major(&[1.0, 0.5, 0.5, 0.25 + 2f64.powi(-54)], 2))
            .unwrap();
        assert!(s.is_positive_definite());
    }

    /// The congruence fast path proves well-conditioned positive definite matrices (also huge
    /// mantissas and graded scales) and never a matrix that is not positive definite; where
    /// it does not prove, Bareiss decides (both agree with the rational decision, test above).
    #[test]
    fn congruence_fast_path_is_sound() {
        let pd = [4.0, 1.0, 0.5, 1.0, 3.0, 0.25, 0.5, 0.25, 2.0];
        let d = DyadicMat::from_f64(&from_row_major(&pd, 3)).unwrap();
        assert!(d.congruence_proves_pd() && d.bareiss_pd());
        // graded: D A D with D = diag(2^40, 1, 2^-40), entries times a 300-bit integer
        let g: Vec<f64> = (0..9)
            .map(|k| pd[k] * 2f64.powi(40 * (2 - (k / 3) as i32 - (k % 3) as i32)))
            .collect();
        let mut big = DyadicMat::from_f64(&from_row_major(&g, 3)).unwrap();
        let f = (BigInt::one() << 300usize) + BigInt::from(12345);
        big.m.iter_mut().for_each(|x| *x *= &f);
        assert!(big.congruence_proves_pd() && big.bareiss_pd());
        // singular and indefinite: never proven
        let s = DyadicMat::from_f64(&from_row_major(&[1.0, 0.5, 0.5, 0.25], 2)).unwrap();
        assert!(!s.congruence_proves_pd() && !s.is_positive_definite());
        let ind = DyadicMat::from_f64(&from_row_major(&[1.0, 2.0, 2.0, 1.0], 2)).unwrap();
        assert!(!ind.congruence_proves_pd() && !ind.is_positive_definite());
        // barely indefinite (one ulp below singular): never proven
        let e = DyadicMat::from_f64(&from_row_major(&[1.0, 0.5, 0.5, 0.25 - 2f64.powi(-55)], 2))
            .unwrap();
        assert!(!e.congruence_proves_pd() && !e.is_positive_definite());
    }

    #[test]
    fn products_and_sums_are_exact() {
        let a = DyadicMat::from_f64(&from_row_major(&[0.1, 3.0, -2.5, 1e-20], 2)).unwrap();
        let b = DyadicMat::from_f64(&from_row_major(&[7.0, 0.3, 1e10, -1.0], 2)).unwrap();
        let ra = RatMat::from_f64(&from_row_major(&[0.1, 3.0, -2.5, 1e-20], 2)).unwrap();
        let rb = RatMat::from_f64(&from_row_major(&[7.0, 0.3, 1e10, -1.0], 2)).unwrap();
        let to_rat = |d: &DyadicMat| {
            let a =
                d.m.iter()
                    .map(|x| {
                        let two = num_rational::BigRational::from_integer(BigInt::from(2));
                        num_rational::BigRational::from_integer(x.clone()) * two.pow(d.e as i32)
                    })
                    .collect();
            RatMat { n: d.n, a }
        };
        assert_eq!(to_rat(&a.mul(&b)), ra.mul(&rb));
        let s = a.add_scaled(-0.75, &b).unwrap();
        let rs = ra.add_scaled(&crate::certificate::exact::rational(-0.75).unwrap(), &rb);
        assert_eq!(to_rat(&s), rs);
        assert_eq!(to_rat(&a.transpose()), ra.transpose());
    }
}
