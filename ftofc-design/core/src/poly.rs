//! Polynomials with exact rational coefficients (ascending powers), the algebra behind pole
//! placement, Routh-Hurwitz, shifted stability bounds and the time-varying observer gains.

use crate::int::{self, derivative_gcd_degree_mod_p, fast_or_big, from_bigs, shift_scaled};
use crate::rational::{q_int, to_f64, Q};
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, ToPrimitive, Zero};
use std::ops::{Add, Mul, Neg, Sub};

/// A polynomial `sum_j c[j] v^j` with exact rational coefficients, stored as integer numerators
/// over one common denominator (`c[j] = num[j] / den`), kept in lowest terms with `den > 0` and
/// trailing zeros trimmed: the representation is canonical, so `==` is exact equality. One gcd
/// per polynomial operation instead of one per coefficient operation keeps the exact gain
/// derivation and its symbolic verification cheap.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Poly {
    num: Vec<BigInt>,
    den: BigInt,
}

impl Poly {
    /// From ascending coefficients `c0, c1, ...`.
    pub fn new(coeffs: Vec<Q>) -> Poly {
        let den = coeffs
            .iter()
            .fold(BigInt::one(), |acc, c| acc.lcm(c.denom()));
        let num = coeffs
            .iter()
            .map(|c| c.numer() * (&den / c.denom()))
            .collect();
        Poly::from_parts(num, den)
    }

    /// The polynomial `sum_j num[j] v^j / den` for integer numerators and a non-zero
    /// denominator of either sign (normalised to lowest terms).
    pub fn from_integers(num: Vec<BigInt>, den: BigInt) -> Poly {
        Poly::from_parts(num, den)
    }

    /// Normalises `num / den` (any sign of `den`, any common factor), with machine-integer
    /// gcds when every part fits in `i128`.
    fn from_parts(num: Vec<BigInt>, den: BigInt) -> Poly {
        let small = (|| {
            let (mut n, mut d) = (from_bigs::<i128>(&num)?, den.to_i128()?);
            int::lowest_terms(&mut n, &mut d)?;
            Some(Poly {
                num: n.into_iter().map(BigInt::from).collect(),
                den: BigInt::from(d),
            })
        })();
        small.unwrap_or_else(|| {
            let (mut num, mut den) = (num, den);
            int::lowest_terms(&mut num, &mut den).expect("BigInt arithmetic does not overflow");
            Poly { num, den }
        })
    }

    /// The zero polynomial.
    pub fn zero() -> Poly {
        Poly {
            num: Vec::new(),
            den: BigInt::one(),
        }
    }

    /// The constant `c`.
    pub fn constant(c: Q) -> Poly {
        Poly::new(vec![c])
    }

    /// `c v^k`.
    pub fn monomial(c: Q, k: usize) -> Poly {
        let mut coeffs = vec![Q::zero(); k + 1];
        coeffs[k] = c;
        Poly::new(coeffs)
    }

    /// Ascending coefficients (empty for the zero polynomial).
    pub fn coeffs(&self) -> Vec<Q> {
        (0..self.num.len()).map(|k| self.coeff(k)).collect()
    }

    /// Integer numerators over [`Poly::denominator`], ascending.
    pub fn numerators(&self) -> &[BigInt] {
        &self.num
    }

    /// The common (positive, lowest-terms) denominator.
    pub fn denominator(&self) -> &BigInt {
        &self.den
    }

    /// Coefficient of `v^k` (zero beyond the degree).
    pub fn coeff(&self, k: usize) -> Q {
        match self.num.get(k) {
            Some(v) => Q::new(v.clone(), self.den.clone()),
            None => Q::zero(),
        }
    }

    /// Degree; `None` for the zero polynomial.
    pub fn degree(&self) -> Option<usize> {
        self.num.len().checked_sub(1)
    }

    /// True for the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.num.is_empty()
    }

    /// Multiplies every coefficient by `c`.
    pub fn scale(&self, c: &Q) -> Poly {
        Poly::from_parts(
            self.num.iter().map(|a| a * c.numer()).collect(),
            &self.den * c.denom(),
        )
    }

    /// Formal derivative.
    pub fn derivative(&self) -> Poly {
        Poly::from_parts(
            self.num
                .iter()
                .enumerate()
                .skip(1)
                .map(|(k, a)| a * BigInt::from(k))
                .collect(),
            self.den.clone(),
        )
    }

    /// Exact value at `v`.
    pub fn eval(&self, v: &Q) -> Q {
        let n = self
            .num
            .iter()
            .rev()
            .fold(Q::zero(), |acc, c| acc * v + Q::from_integer(c.clone()));
        n / Q::from_integer(self.den.clone())
    }

    /// `q(s) = self(s - beta)`: the roots move right by `beta`, so `self` has all roots left of
    /// `-beta` exactly when `q` is Hurwitz. Computed on the integer numerators
    /// ([`crate::int::shift_scaled`]).
    pub fn shift(&self, beta: &Q) -> Poly {
        let Some(n) = self.degree() else {
            return Poly::zero();
        };
        let (u, v) = (beta.numer(), beta.denom());
        let num = fast_or_big(
            || {
                let c = from_bigs::<i128>(&self.num)?;
                let (u, v) = (
                    <i128 as int::Int>::from_big(u)?,
                    <i128 as int::Int>::from_big(v)?,
                );
                let s = shift_scaled(&c, &u, &v)?;
                Some(s.iter().map(|&x| BigInt::from(x)).collect())
            },
            || shift_scaled(&self.num, u, v),
        );
        Poly::from_parts(num, &self.den * num_traits::pow(v.clone(), n))
    }

    /// Monic polynomial `prod (v - r)` from real roots and conjugate pairs `(re, im)`, each pair
    /// contributing `(v - re)^2 + im^2`.
    pub fn from_roots(real: &[Q], pairs: &[(Q, Q)]) -> Poly {
        let mut p = Poly::constant(Q::one());
        for r in real {
            p = &p * &Poly::new(vec![-r.clone(), Q::one()]);
        }
        for (re, im) in pairs {
            let quad = Poly::new(vec![re * re + im * im, -(re * q_int(2)), Q::one()]);
            p = &p * &quad;
        }
        p
    }

    /// Leading coefficient (zero for the zero polynomial).
    pub fn leading(&self) -> Q {
        self.degree().map(|d| self.coeff(d)).unwrap_or_else(Q::zero)
    }

    /// Remainder of the division by a non-zero `divisor`.
    pub fn rem(&self, divisor: &Poly) -> Poly {
        let Some(dd) = divisor.degree() else {
            return self.clone();
        };
        let lead = divisor.leading();
        let dcoeffs = divisor.coeffs();
        let mut r = self.coeffs();
        while r.len() > dd && !r.is_empty() {
            let k = r.len() - 1;
            let factor = &r[k] / &lead;
            if !factor.is_zero() {
                for (j, d) in dcoeffs.iter().enumerate() {
                    r[k - dd + j] -= &factor * d;
                }
            }
            r.pop();
            while r.last().is_some_and(Zero::is_zero) {
                r.pop();
            }
        }
        Poly::new(r)
    }

    /// Monic greatest common divisor (Euclid over the rationals).
    pub fn gcd(&self, other: &Poly) -> Poly {
        let (mut a, mut b) = (self.clone(), other.clone());
        while !b.is_zero() {
            let r = a.rem(&b);
            a = b;
            b = r;
        }
        if a.is_zero() {
            return a;
        }
        let lead = a.leading();
        a.scale(&(Q::one() / lead))
    }

    /// Largest root multiplicity, found exactly from repeated gcds with derivatives
    /// (`gcd(p, p')` has each root of multiplicity `k` with multiplicity `k - 1`).
    ///
    /// A squarefree polynomial (the common case) is recognised by one gcd modulo a prime
    /// ([`crate::int::derivative_gcd_degree_mod_p`], a proof when it returns 0); otherwise the
    /// gcds run exactly on the integer numerators (primitive remainder sequences,
    /// [`crate::int::gcd`]), on `i128` with a `BigInt` rerun on overflow.
    pub fn max_root_multiplicity(&self) -> usize {
        match self.degree() {
            None | Some(0) => return 0,
            Some(_) => {}
        }
        if derivative_gcd_degree_mod_p(&self.num) == Some(0) {
            return 1;
        }
        fast_or_big(
            || multiplicity_int(&from_bigs::<i128>(&self.num)?),
            || multiplicity_int(&self.num),
        )
    }

    /// The exact coefficient of `v^k` as the nearest `f64` (the value of `to_f64(&self.coeff(k))`,
    /// reduced with machine-integer gcds when the parts fit).
    pub fn coeff_f64(&self, k: usize) -> f64 {
        let Some(n) = self.num.get(k) else {
            return 0.0;
        };
        let reduced = (|| {
            let (a, b) = (n.to_i128()?, self.den.to_i128()?);
            let g = int::Int::gcd_with(&a, &b)?;
            Some(Q::new_raw(BigInt::from(a / g), BigInt::from(b / g)))
        })();
        match reduced {
            Some(q) => to_f64(&q),
            None => to_f64(&self.coeff(k)),
        }
    }

    /// Coefficients as `f64`, ascending.
    pub fn to_f64(&self) -> Vec<f64> {
        (0..self.num.len()).map(|k| self.coeff_f64(k)).collect()
    }

    /// `self + sign * rhs` over the common denominator.
    fn add_signed(&self, rhs: &Poly, negate: bool) -> Poly {
        let den = self.den.lcm(&rhs.den);
        let (fa, fb) = (&den / &self.den, &den / &rhs.den);
        let n = self.num.len().max(rhs.num.len());
        let zero = BigInt::zero();
        let num = (0..n)
            .map(|k| {
                let a = self.num.get(k).unwrap_or(&zero) * &fa;
                let b = rhs.num.get(k).unwrap_or(&zero) * &fb;
                if negate {
                    a - b
                } else {
                    a + b
                }
            })
            .collect();
        Poly::from_parts(num, den)
    }
}

/// Number of gcds with the derivative until a constant: the largest root multiplicity of a
/// non-constant `f`; `None` on `i128` overflow.
fn multiplicity_int<I: int::Int>(f: &[I]) -> Option<usize> {
    let mut mult = 0;
    let mut current = f.to_vec();
    while current.len() > 1 {
        mult += 1;
        current = int::gcd(&current, &int::derivative(&current)?)?;
    }
    Some(mult)
}

impl Add for &Poly {
    type Output = Poly;
    fn add(self, rhs: &Poly) -> Poly {
        self.add_signed(rhs, false)
    }
}

impl Sub for &Poly {
    type Output = Poly;
    fn sub(self, rhs: &Poly) -> Poly {
        self.add_signed(rhs, true)
    }
}

impl Neg for &Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        Poly {
            num: self.num.iter().map(|c| -c).collect(),
            den: self.den.clone(),
        }
    }
}

impl Mul for &Poly {
    type Output = Poly;
    fn mul(self, rhs: &Poly) -> Poly {
        if self.is_zero() || rhs.is_zero() {
            return Poly::zero();
        }
        let mut out = vec![BigInt::zero(); self.num.len() + rhs.num.len() - 1];
        for (i, a) in self.num.iter().enumerate() {
            if a.is_zero() {
                continue;
            }
            for (j, b) in rhs.num.iter().enumerate() {
                out[i + j] += a * b;
            }
        }
        Poly::from_parts(out, &self.den * &rhs.den)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rational::q_frac;

    fn p(c: &[i64]) -> Poly {
        Poly::new(c.iter().map(|&v| q_int(v)).collect())
    }

    #[test]
    fn roots_give_binomial_coefficients() {
        // (s + 1)^3 = s^3 + 3 s^2 + 3 s + 1
        let roots = vec![q_int(-1); 3];
        assert_eq!(Poly::from_roots(&roots, &[]), p(&[1, 3, 3, 1]));
        // (s + 1 - 2i)(s + 1 + 2i) = s^2 + 2 s + 5
        assert_eq!(
            Poly::from_roots(&[], &[(q_int(-1), q_int(2))]),
            p(&[5, 2, 1])
        );
    }

    #[test]
    fn shift_moves_roots() {
        // (s + 3)(s + 5) shifted by 2 -> (s + 1)(s + 3) = s^2 + 4 s + 3
        assert_eq!(p(&[15, 8, 1]).shift(&q_int(2)), p(&[3, 4, 1]));
        let half = q_frac(1, 2);
        let q = p(&[1, 1]).shift(&half); // s + 1/2
        assert_eq!(q, Poly::new(vec![half, q_int(1)]));
    }

    #[test]
    fn multiplicity_is_exact() {
        let roots = vec![q_int(-1); 6];
        assert_eq!(Poly::from_roots(&roots, &[]).max_root_multiplicity(), 6);
        let mixed = [q_int(-1), q_int(-2), q_int(-2)];
        assert_eq!(Poly::from_roots(&mixed, &[]).max_root_multiplicity(), 2);
        assert_eq!(p(&[5, 2, 1]).max_root_multiplicity(), 1);
        let pair = (q_int(-1), q_int(1));
        assert_eq!(
            Poly::from_roots(&[], &[pair.clone(), pair]).max_root_multiplicity(),
            2
        );
    }

    /// The largest multiplicity from the rational Euclid gcd chain (the reference).
    fn multiplicity_by_rational_gcd(f: &Poly) -> usize {
        let mut mult = 0;
        let mut current = f.clone();
        while current.degree().is_some_and(|d| d > 0) {
            mult += 1;
            current = current.gcd(&current.derivative());
        }
        mult
    }

    #[test]
    fn multiplicity_matches_rational_gcd_and_factorization() {
        let r = |num: i64, den: i64| q_frac(num, den);
        // Long decimals force the BigInt paths; the multiplicities are known by construction.
        let long = crate::rational::from_decimal_f64(-1.234567890123456).unwrap();
        type Case = (Vec<Q>, Vec<(Q, Q)>, usize);
        let cases: Vec<Case> = vec![
            (vec![r(-3, 2); 7], vec![], 7),
            (vec![r(-2, 1), r(-5, 2), r(-3, 1), r(-7, 2)], vec![], 1),
            (vec![long.clone(), long.clone(), r(-1, 3)], vec![], 2),
            (vec![long.clone(); 5], vec![(r(-1, 7), r(22, 7))], 5),
            (vec![r(-9, 4)], vec![(long.clone(), r(3, 1)); 3], 3),
            (vec![], vec![(r(-1, 2), r(1, 3)), (r(-1, 2), r(-1, 3))], 2),
        ];
        for (real, pairs, expect) in cases {
            let f = Poly::from_roots(&real, &pairs);
            assert_eq!(f.max_root_multiplicity(), expect, "{real:?} {pairs:?}");
            assert_eq!(multiplicity_by_rational_gcd(&f), expect);
        }
        assert_eq!(p(&[7]).max_root_multiplicity(), 0);
        assert_eq!(Poly::zero().max_root_multiplicity(), 0);
    }

    #[test]
    fn normalisation_and_coefficients_agree_on_both_paths() {
        let big = num_traits::pow(BigInt::from(10), 40);
        // Same polynomial, built over a huge and a small denominator.
        let a = Poly::from_integers(vec![&big * 3, &big * -6, &big * 9], &big * -12);
        let b = Poly::from_integers(
            vec![BigInt::from(-1), BigInt::from(2), BigInt::from(-3)],
            4.into(),
        );
        assert_eq!(a, b);
        assert_eq!(b.coeffs(), vec![q_frac(-1, 4), q_frac(1, 2), q_frac(-3, 4)]);
        let c = Poly::new(vec![
            q_frac(1, 3),
            Q::new(1.into(), big.clone()),
            q_frac(-22, 7),
        ]);
        for k in 0..4 {
            assert_eq!(c.coeff_f64(k), to_f64(&c.coeff(k)));
            assert_eq!(b.coeff_f64(k), to_f64(&b.coeff(k)));
        }
        assert_eq!(
            Poly::from_integers(vec![BigInt::zero(); 3], 5.into()),
            Poly::zero()
        );
    }

    #[test]
    fn derivative_and_eval() {
        let q = p(&[1, 2, 3]);
        assert_eq!(q.derivative(), p(&[2, 6]));
        assert_eq!(q.eval(&q_int(2)), q_int(17));
    }
}
