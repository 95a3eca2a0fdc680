//! Exact integers for the fast paths: one trait over `i128` (checked: an operation that would
//! overflow returns `None`) and `BigInt` (never overflows), so each exact integer algorithm is
//! written once, run on `i128` first and rerun on `BigInt` when an intermediate overflowed
//! ([`fast_or_big`]). Either way the result is exact; `i128` only avoids heap allocation.
//!
//! Polynomials here are plain `Vec<I>` of ascending coefficients with trailing zeros trimmed
//! (so `==` is exact equality), manipulated by the free functions below.

use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{Signed, ToPrimitive, Zero};

/// An exact integer ring with overflow reporting.
pub(crate) trait Int: Clone + PartialEq + std::fmt::Debug + Sized {
    /// From a machine integer.
    fn from_i64(v: i64) -> Self;
    /// From a big integer, `None` when it does not fit.
    fn from_big(v: &BigInt) -> Option<Self>;
    /// As a big integer.
    fn to_big(&self) -> BigInt;
    /// True for zero.
    fn is_zero(&self) -> bool;
    /// True below zero.
    fn is_negative(&self) -> bool;
    /// `self + o`.
    fn plus(&self, o: &Self) -> Option<Self>;
    /// `self - o`.
    fn minus(&self, o: &Self) -> Option<Self>;
    /// `self * o`.
    fn times(&self, o: &Self) -> Option<Self>;
    /// `-self`.
    fn negated(&self) -> Option<Self>;
    /// Non-negative greatest common divisor (0 when both are 0).
    fn gcd_with(&self, o: &Self) -> Option<Self>;
    /// `self / o` for a non-zero `o` that divides `self`.
    fn exact_div(&self, o: &Self) -> Option<Self>;
    /// Zero.
    fn zero() -> Self {
        Self::from_i64(0)
    }
    /// True for one.
    fn is_one(&self) -> bool {
        *self == Self::from_i64(1)
    }
}

impl Int for i128 {
    fn from_i64(v: i64) -> Self {
        i128::from(v)
    }
    fn from_big(v: &BigInt) -> Option<Self> {
        v.to_i128()
    }
    fn to_big(&self) -> BigInt {
        BigInt::from(*self)
    }
    fn is_zero(&self) -> bool {
        *self == 0
    }
    fn is_negative(&self) -> bool {
        *self < 0
    }
    fn plus(&self, o: &Self) -> Option<Self> {
        self.checked_add(*o)
    }
    fn minus(&self, o: &Self) -> Option<Self> {
        self.checked_sub(*o)
    }
    fn times(&self, o: &Self) -> Option<Self> {
        self.checked_mul(*o)
    }
    fn negated(&self) -> Option<Self> {
        self.checked_neg()
    }
    fn gcd_with(&self, o: &Self) -> Option<Self> {
        i128::try_from(self.unsigned_abs().gcd(&o.unsigned_abs())).ok()
    }
    fn exact_div(&self, o: &Self) -> Option<Self> {
        self.checked_div(*o)
    }
}

impl Int for BigInt {
    fn from_i64(v: i64) -> Self {
        BigInt::from(v)
    }
    fn from_big(v: &BigInt) -> Option<Self> {
        Some(v.clone())
    }
    fn to_big(&self) -> BigInt {
        self.clone()
    }
    fn is_zero(&self) -> bool {
        Zero::is_zero(self)
    }
    fn is_negative(&self) -> bool {
        Signed::is_negative(self)
    }
    fn plus(&self, o: &Self) -> Option<Self> {
        Some(self + o)
    }
    fn minus(&self, o: &Self) -> Option<Self> {
        Some(self - o)
    }
    fn times(&self, o: &Self) -> Option<Self> {
        Some(self * o)
    }
    fn negated(&self) -> Option<Self> {
        Some(-self)
    }
    fn gcd_with(&self, o: &Self) -> Option<Self> {
        Some(Integer::gcd(self, o))
    }
    fn exact_div(&self, o: &Self) -> Option<Self> {
        Some(self / o)
    }
}

/// Runs an exact integer computation on `i128`, and again on `BigInt` if that overflowed.
///
/// `fast` and `big` are the same generic function instantiated twice (Rust closures cannot be
/// generic): `fast_or_big(|| f::<i128>(..), || f::<BigInt>(..))`. The `BigInt` run never
/// overflows, so its `None` would be a logic error.
pub(crate) fn fast_or_big<T>(
    fast: impl FnOnce() -> Option<T>,
    big: impl FnOnce() -> Option<T>,
) -> T {
    fast()
        .or_else(big)
        .expect("BigInt arithmetic does not overflow")
}

/// Collects `len` fallible values into a vector allocated once (`collect::<Option<Vec<_>>>`
/// cannot see the length and regrows).
pub(crate) fn collect_exact<T>(
    len: usize,
    items: impl Iterator<Item = Option<T>>,
) -> Option<Vec<T>> {
    let mut out = Vec::with_capacity(len);
    for item in items {
        out.push(item?);
    }
    Some(out)
}

/// Converts big integers, `None` when one does not fit.
pub(crate) fn from_bigs<I: Int>(v: &[BigInt]) -> Option<Vec<I>> {
    collect_exact(v.len(), v.iter().map(I::from_big))
}

/// Drops trailing zeros (the canonical form).
pub(crate) fn trim<I: Int>(mut v: Vec<I>) -> Vec<I> {
    while v.last().is_some_and(I::is_zero) {
        v.pop();
    }
    v
}

/// Brings `num / den` (a polynomial over a non-zero denominator) to lowest terms in place:
/// trailing zeros trimmed, `den > 0`, no common factor (`den = 1` for the zero polynomial).
pub(crate) fn lowest_terms<I: Int>(num: &mut Vec<I>, den: &mut I) -> Option<()> {
    while num.last().is_some_and(I::is_zero) {
        num.pop();
    }
    if num.is_empty() {
        *den = I::from_i64(1);
        return Some(());
    }
    let mut g = num.iter().try_fold(den.clone(), |acc, v| acc.gcd_with(v))?;
    if den.is_negative() {
        g = g.negated()?;
    }
    if !g.is_one() {
        for v in num.iter_mut() {
            *v = v.exact_div(&g)?;
        }
        *den = den.exact_div(&g)?;
    }
    Some(())
}

/// `a + b`.
pub(crate) fn add<I: Int>(a: &[I], b: &[I]) -> Option<Vec<I>> {
    combine(a, b, I::plus)
}

/// `a - b`.
pub(crate) fn sub<I: Int>(a: &[I], b: &[I]) -> Option<Vec<I>> {
    combine(a, b, I::minus)
}

fn combine<I: Int>(a: &[I], b: &[I], op: impl Fn(&I, &I) -> Option<I>) -> Option<Vec<I>> {
    let zero = I::zero();
    let len = a.len().max(b.len());
    let out = collect_exact(
        len,
        (0..len).map(|k| op(a.get(k).unwrap_or(&zero), b.get(k).unwrap_or(&zero))),
    )?;
    Some(trim(out))
}

/// `a * b` (schoolbook; the polynomials here have degree at most about 10).
pub(crate) fn mul<I: Int>(a: &[I], b: &[I]) -> Option<Vec<I>> {
    if a.is_empty() || b.is_empty() {
        return Some(Vec::new());
    }
    let mut out = vec![I::zero(); a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        if x.is_zero() {
            continue;
        }
        for (j, y) in b.iter().enumerate() {
            out[i + j] = out[i + j].plus(&x.times(y)?)?;
        }
    }
    Some(trim(out))
}

/// `c a`.
pub(crate) fn scale<I: Int>(a: &[I], c: &I) -> Option<Vec<I>> {
    let out = collect_exact(a.len(), a.iter().map(|x| x.times(c)))?;
    Some(trim(out))
}

/// Formal derivative.
pub(crate) fn derivative<I: Int>(a: &[I]) -> Option<Vec<I>> {
    let out = collect_exact(
        a.len().saturating_sub(1),
        a.iter()
            .enumerate()
            .skip(1)
            .map(|(k, x)| x.times(&I::from_i64(k as i64))),
    )?;
    Some(trim(out))
}

/// Non-negative gcd of the coefficients (0 for the zero polynomial).
pub(crate) fn content<I: Int>(a: &[I]) -> Option<I> {
    a.iter().try_fold(I::zero(), |g, x| g.gcd_with(x))
}

/// `a` divided by its content, with a positive leading coefficient (zero stays zero).
pub(crate) fn primitive<I: Int>(a: &[I]) -> Option<Vec<I>> {
    let Some(lead) = a.last() else {
        return Some(Vec::new());
    };
    let mut g = content(a)?;
    if lead.is_negative() {
        g = g.negated()?;
    }
    collect_exact(a.len(), a.iter().map(|x| x.exact_div(&g)))
}

/// Pseudo-remainder of `a` by a non-zero `b`: the remainder of `lc(b)^(deg a - deg b + 1) a`
/// divided by `b`, computed without fractions.
pub(crate) fn pseudo_rem<I: Int>(a: &[I], b: &[I]) -> Option<Vec<I>> {
    let db = b.len() - 1;
    let lead = &b[db];
    let mut r = a.to_vec();
    let mut steps = (r.len() + 1).saturating_sub(b.len());
    while r.len() > db {
        // r <- lead r - r_top v^(deg r - deg b) b, which cancels the top coefficient.
        let top = r.pop().expect("non-empty");
        let shift = r.len() - db;
        for x in r.iter_mut() {
            *x = x.times(lead)?;
        }
        for (j, y) in b[..db].iter().enumerate() {
            r[shift + j] = r[shift + j].minus(&top.times(y)?)?;
        }
        r = trim(r);
        steps -= 1;
    }
    // Complete the factor lc(b)^(deg a - deg b + 1) when top coefficients vanished early.
    for _ in 0..steps {
        r = scale(&r, lead)?;
    }
    Some(r)
}

/// Primitive greatest common divisor over the integers (positive leading coefficient), by the
/// primitive polynomial remainder sequence: `gcd(a, b) = gcd(b, pp(prem(a, b)))` up to units,
/// and by Gauss's lemma the primitive gcd in `Z[v]` is the rational gcd up to a constant.
pub(crate) fn gcd<I: Int>(a: &[I], b: &[I]) -> Option<Vec<I>> {
    let (mut a, mut b) = (primitive(a)?, primitive(b)?);
    if a.len() < b.len() {
        std::mem::swap(&mut a, &mut b);
    }
    while !b.is_empty() {
        let r = primitive(&pseudo_rem(&a, &b)?)?;
        a = b;
        b = r;
    }
    Some(a)
}

/// `v^n f(s - u/v)` for `f` of degree `n` (ascending integer coefficients, `v > 0`): the
/// polynomial whose roots are those of `f` moved right by `u/v`, times the positive `v^n`.
///
/// With `e(t) = sum_j c_j v^{n-j} t^j`, `v^n f(s - u/v) = e(v s - u)`: a Taylor shift of `e` by
/// `-u` (Horner, `n (n + 1)/2` multiply-adds), then coefficient `m` times `v^m`.
pub(crate) fn shift_scaled<I: Int>(c: &[I], u: &I, v: &I) -> Option<Vec<I>> {
    let Some(n) = c.len().checked_sub(1) else {
        return Some(Vec::new());
    };
    let mut a = vec![I::zero(); n + 1];
    let mut power = I::from_i64(1);
    for j in (0..=n).rev() {
        a[j] = c[j].times(&power)?;
        if j > 0 {
            power = power.times(v)?;
        }
    }
    let t0 = u.negated()?;
    for i in 0..n {
        for j in (i..n).rev() {
            a[j] = a[j].plus(&t0.times(&a[j + 1])?)?;
        }
    }
    let mut power = I::from_i64(1);
    for (m, x) in a.iter_mut().enumerate() {
        if m > 0 {
            power = power.times(v)?;
        }
        *x = x.times(&power)?;
    }
    Some(trim(a))
}

/// Arithmetic modulo the Mersenne prime `2^61 - 1`.
mod modp {
    pub(crate) const P: u64 = (1 << 61) - 1;

    pub(crate) fn mul(a: u64, b: u64) -> u64 {
        ((u128::from(a) * u128::from(b)) % u128::from(P)) as u64
    }

    pub(crate) fn sub(a: u64, b: u64) -> u64 {
        if a >= b {
            a - b
        } else {
            a + P - b
        }
    }

    /// Inverse of a non-zero residue (Fermat: `a^(P-2)`).
    pub(crate) fn inv(a: u64) -> u64 {
        let (mut base, mut e, mut acc) = (a, P - 2, 1u64);
        while e > 0 {
            if e & 1 == 1 {
                acc = mul(acc, base);
            }
            base = mul(base, base);
            e >>= 1;
        }
        acc
    }
}

/// Degree of `gcd(f mod P, f' mod P)` for the prime `P = 2^61 - 1`, or `None` when `P` divides
/// the leading coefficient of `f` (or `f` is constant).
///
/// When it is `Some(d)`, the rational `gcd(f, f')` has degree at most `d`: by Gauss's lemma the
/// primitive integer gcd `h` divides `f` and `f'` in `Z[v]`, its leading coefficient divides
/// `lc(f)`, which `P` does not divide, so `h mod P` keeps its degree and divides both residues.
/// So `Some(0)` proves that `f` is squarefree.
pub(crate) fn derivative_gcd_degree_mod_p(f: &[BigInt]) -> Option<usize> {
    let big_p = BigInt::from(modp::P);
    let residue = |x: &BigInt| -> u64 {
        let r = x.mod_floor(&big_p);
        r.to_u64().expect("residue below P")
    };
    let a: Vec<u64> = f.iter().map(residue).collect();
    if a.len() < 2 || *a.last()? == 0 {
        return None;
    }
    let b: Vec<u64> = a
        .iter()
        .enumerate()
        .skip(1)
        .map(|(k, &x)| modp::mul(x, k as u64 % modp::P))
        .collect();
    let trim_p = |mut v: Vec<u64>| {
        while v.last() == Some(&0) {
            v.pop();
        }
        v
    };
    let (mut a, mut b) = (a, trim_p(b));
    // Euclid over GF(P): a <- a mod b.
    while !b.is_empty() {
        let inv = modp::inv(*b.last().expect("non-empty"));
        while a.len() >= b.len() {
            let top = modp::mul(*a.last().expect("non-empty"), inv);
            let shift = a.len() - b.len();
            for (j, &y) in b.iter().enumerate() {
                a[shift + j] = modp::sub(a[shift + j], modp::mul(top, y));
            }
            a = trim_p(a);
            if a.is_empty() {
                break;
            }
        }
        std::mem::swap(&mut a, &mut b);
    }
    Some(a.len().saturating_sub(1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn big(v: &[i64]) -> Vec<BigInt> {
        v.iter().map(|&x| BigInt::from(x)).collect()
    }

    #[test]
    fn i128_overflow_is_reported_and_bigint_recovers() {
        let huge = [i128::MAX / 2, 1];
        assert_eq!(mul(&huge, &[4, 0, 1]), None);
        let hb: Vec<BigInt> = huge.iter().map(|v| BigInt::from(*v)).collect();
        let prod = mul(&hb, &big(&[4, 0, 1])).unwrap();
        assert_eq!(prod[0], BigInt::from(i128::MAX / 2) * 4);
        assert_eq!(i128::MIN.gcd_with(&0), None);
        let r = fast_or_big(
            || mul::<i128>(&huge, &[4]).map(|v| v[0].to_big()),
            || mul::<BigInt>(&hb, &big(&[4])).map(|v| v[0].clone()),
        );
        assert_eq!(r, BigInt::from(i128::MAX / 2) * 4);
    }

    #[test]
    fn gcd_of_known_factorizations() {
        // (v + 1)^2 (v - 3) and (v + 1)(v - 3)(2 v + 5): gcd (v + 1)(v - 3) = v^2 - 2 v - 3.
        let a = mul(&mul(&[1i128, 1], &[1, 1]).unwrap(), &[-3, 1]).unwrap();
        let b = mul(&mul(&[1i128, 1], &[-3, 1]).unwrap(), &[5, 2]).unwrap();
        assert_eq!(gcd(&a, &b).unwrap(), vec![-3, -2, 1]);
        // Coprime: gcd 1; content is removed.
        assert_eq!(gcd(&[6i128, 4], &[9, 3]).unwrap(), vec![1]);
        assert_eq!(gcd(&[0i128, 6], &[0, 0, 4]).unwrap(), vec![0, 1]);
        // (2v + 3)^3 and its derivative 6 (2v + 3)^2: gcd (2v + 3)^2 = 4 v^2 + 12 v + 9.
        let c = mul(&mul(&[3i128, 2], &[3, 2]).unwrap(), &[3, 2]).unwrap();
        assert_eq!(gcd(&c, &derivative(&c).unwrap()).unwrap(), vec![9, 12, 4]);
        assert_eq!(
            gcd(&big(&[27, 54, 36, 8]), &big(&[54, 72, 24])).unwrap(),
            big(&[9, 12, 4])
        );
    }

    #[test]
    fn shift_moves_roots_by_a_fraction() {
        // (s + 3)(s + 5) shifted by 5/2: 4 (s + 1/2)(s + 5/2) = 4 s^2 + 12 s + 5.
        assert_eq!(
            shift_scaled(&[15i128, 8, 1], &5, &2).unwrap(),
            vec![5, 12, 4]
        );
        assert_eq!(
            shift_scaled(&big(&[15, 8, 1]), &BigInt::from(5), &BigInt::from(2)).unwrap(),
            big(&[5, 12, 4])
        );
        // 2 s^3 - 1 shifted by -1/3: 27 (2 (s + 1/3)^3 - 1) = 54 s^3 + 54 s^2 + 18 s - 25.
        assert_eq!(
            shift_scaled(&[-1i128, 0, 0, 2], &-1, &3).unwrap(),
            vec![-25, 18, 54, 54]
        );
    }

    #[test]
    fn modular_squarefree_test() {
        // (v + 1)(v + 2)(v - 7): squarefree; (v + 1)^2 (v + 2): gcd with f' is v + 1.
        assert_eq!(
            derivative_gcd_degree_mod_p(&big(&[-14, -19, -4, 1])),
            Some(0)
        );
        assert_eq!(derivative_gcd_degree_mod_p(&big(&[2, 5, 4, 1])), Some(1));
        // (2 v + 3)^3: gcd (2 v + 3)^2.
        assert_eq!(derivative_gcd_degree_mod_p(&big(&[27, 54, 36, 8])), Some(2));
        // Leading coefficient divisible by P, or a constant: no answer.
        let p = BigInt::from(modp::P);
        assert_eq!(derivative_gcd_degree_mod_p(&[BigInt::from(1), p]), None);
        assert_eq!(derivative_gcd_degree_mod_p(&big(&[5])), None);
    }

    #[test]
    fn pseudo_remainder_matches_definition() {
        // prem(v^3 + 2, 2 v + 1) = 2^3 (v^3 + 2) mod (2 v + 1) = 8 (-1/8 + 2) = 15.
        assert_eq!(pseudo_rem(&[2i128, 0, 0, 1], &[1, 2]).unwrap(), vec![15]);
        assert_eq!(
            pseudo_rem(&[1i128, 1], &[1, 1]).unwrap(),
            Vec::<i128>::new()
        );
    }
}
