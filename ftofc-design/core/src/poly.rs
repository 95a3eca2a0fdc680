//! Polynomials with exact rational coefficients (ascending powers), the algebra behind pole
//! placement, Routh-Hurwitz, shifted stability bounds and the time-varying observer gains.

use crate::rational::{q_int, to_f64, Q};
use num_traits::{One, Zero};
use std::ops::{Add, Mul, Neg, Sub};

/// A polynomial `sum_j c[j] v^j` with exact rational coefficients; trailing zeros are trimmed,
/// so the zero polynomial has no coefficients.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Poly {
    coeffs: Vec<Q>,
}

impl Poly {
    /// From ascending coefficients `c0, c1, ...`.
    pub fn new(coeffs: Vec<Q>) -> Poly {
        let mut p = Poly { coeffs };
        p.trim();
        p
    }

    /// The zero polynomial.
    pub fn zero() -> Poly {
        Poly { coeffs: Vec::new() }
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

    fn trim(&mut self) {
        while self.coeffs.last().is_some_and(Zero::is_zero) {
            self.coeffs.pop();
        }
    }

    /// Ascending coefficients (empty for the zero polynomial).
    pub fn coeffs(&self) -> &[Q] {
        &self.coeffs
    }

    /// Coefficient of `v^k` (zero beyond the degree).
    pub fn coeff(&self, k: usize) -> Q {
        self.coeffs.get(k).cloned().unwrap_or_else(Q::zero)
    }

    /// Degree; `None` for the zero polynomial.
    pub fn degree(&self) -> Option<usize> {
        self.coeffs.len().checked_sub(1)
    }

    /// True for the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.coeffs.is_empty()
    }

    /// Multiplies every coefficient by `c`.
    pub fn scale(&self, c: &Q) -> Poly {
        Poly::new(self.coeffs.iter().map(|a| a * c).collect())
    }

    /// Formal derivative.
    pub fn derivative(&self) -> Poly {
        Poly::new(
            self.coeffs
                .iter()
                .enumerate()
                .skip(1)
                .map(|(k, a)| a * q_int(k as i64))
                .collect(),
        )
    }

    /// Exact value at `v`.
    pub fn eval(&self, v: &Q) -> Q {
        self.coeffs
            .iter()
            .rev()
            .fold(Q::zero(), |acc, c| acc * v + c)
    }

    /// `q(s) = self(s - beta)`: the roots move right by `beta`, so `self` has all roots left of
    /// `-beta` exactly when `q` is Hurwitz.
    pub fn shift(&self, beta: &Q) -> Poly {
        // Horner in polynomials: q = (((c_n)(s - beta) + c_{n-1})(s - beta) + ...).
        let linear = Poly::new(vec![-beta.clone(), Q::one()]);
        self.coeffs.iter().rev().fold(Poly::zero(), |acc, c| {
            &(&acc * &linear) + &Poly::constant(c.clone())
        })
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
        self.coeffs.last().cloned().unwrap_or_else(Q::zero)
    }

    /// Remainder of the division by a non-zero `divisor`.
    pub fn rem(&self, divisor: &Poly) -> Poly {
        let Some(dd) = divisor.degree() else {
            return self.clone();
        };
        let lead = divisor.leading();
        let mut r = self.coeffs.clone();
        while r.len() > dd && !r.is_empty() {
            let k = r.len() - 1;
            let factor = &r[k] / &lead;
            if !factor.is_zero() {
                for (j, d) in divisor.coeffs.iter().enumerate() {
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
    pub fn max_root_multiplicity(&self) -> usize {
        let mut mult = 0;
        let mut current = self.clone();
        while current.degree().is_some_and(|d| d > 0) {
            mult += 1;
            current = current.gcd(&current.derivative());
        }
        mult
    }

    /// Coefficients as `f64`, ascending.
    pub fn to_f64(&self) -> Vec<f64> {
        self.coeffs.iter().map(to_f64).collect()
    }
}

impl Add for &Poly {
    type Output = Poly;
    fn add(self, rhs: &Poly) -> Poly {
        let n = self.coeffs.len().max(rhs.coeffs.len());
        Poly::new((0..n).map(|k| self.coeff(k) + rhs.coeff(k)).collect())
    }
}

impl Sub for &Poly {
    type Output = Poly;
    fn sub(self, rhs: &Poly) -> Poly {
        let n = self.coeffs.len().max(rhs.coeffs.len());
        Poly::new((0..n).map(|k| self.coeff(k) - rhs.coeff(k)).collect())
    }
}

impl Neg for &Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        Poly::new(self.coeffs.iter().map(|c| -c).collect())
    }
}

impl Mul for &Poly {
    type Output = Poly;
    fn mul(self, rhs: &Poly) -> Poly {
        if self.is_zero() || rhs.is_zero() {
            return Poly::zero();
        }
        let mut out = vec![Q::zero(); self.coeffs.len() + rhs.coeffs.len() - 1];
        for (i, a) in self.coeffs.iter().enumerate() {
            if a.is_zero() {
                continue;
            }
            for (j, b) in rhs.coeffs.iter().enumerate() {
                out[i + j] += a * b;
            }
        }
        Poly::new(out)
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

    #[test]
    fn derivative_and_eval() {
        let q = p(&[1, 2, 3]);
        assert_eq!(q.derivative(), p(&[2, 6]));
        assert_eq!(q.eval(&q_int(2)), q_int(17));
    }
}
