//! Fixed-width signed integers on the stack (sign and a 640-bit magnitude) with checked
//! arithmetic: the exact arithmetic of the fast certificate test ([`super::sampled_rounded`]),
//! where `BigInt`'s allocations cost more than the arithmetic. Every operation returns `None`
//! instead of overflowing, and the caller falls back to `BigInt`: a result is either exact or
//! absent.

use faer::Mat;
use num_bigint::{BigInt, BigUint, Sign};
use std::cmp::Ordering;

/// Limbs of the magnitude.
const L: usize = 10;

/// `(-1)^neg * mag`, `mag` little-endian 64-bit limbs of which the first `len` are in use
/// (`mag[len - 1] != 0`, every limb from `len` on zero); zero is never negative.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Wide {
    neg: bool,
    len: usize,
    mag: [u64; L],
}

/// Number of limbs in use.
fn used(m: &[u64]) -> usize {
    m.iter().rposition(|&x| x != 0).map_or(0, |i| i + 1)
}

/// Compares magnitudes given by their limbs in use (no zero limb at the top).
fn cmp_mag(a: &[u64], b: &[u64]) -> Ordering {
    if a.len() != b.len() {
        return a.len().cmp(&b.len());
    }
    for i in (0..a.len()).rev() {
        match a[i].cmp(&b[i]) {
            Ordering::Equal => continue,
            o => return o,
        }
    }
    Ordering::Equal
}

/// `m += t` in place over the first `top >= t.len()` limbs (every nonzero limb of `m` within
/// them); returns the carry out of limb `top - 1`.
fn add_in(m: &mut [u64; L], top: usize, t: &[u64]) -> bool {
    let mut carry = false;
    for (i, mi) in m.iter_mut().enumerate().take(top) {
        if i >= t.len() && !carry {
            break;
        }
        let ti = t.get(i).copied().unwrap_or(0);
        let (s1, c1) = mi.overflowing_add(ti);
        let (s2, c2) = s1.overflowing_add(u64::from(carry));
        *mi = s2;
        carry = c1 || c2;
    }
    carry
}

/// `m = m - t` (`rev = false`, `m >= t`) or `m = t - m` (`rev = true`, `t >= m`) in place over
/// the first `top` limbs (every nonzero limb of both within them).
fn sub_in(m: &mut [u64; L], top: usize, t: &[u64], rev: bool) {
    let mut borrow = false;
    for (i, mi) in m.iter_mut().enumerate().take(top) {
        let ti = t.get(i).copied().unwrap_or(0);
        let (x, y) = if rev { (ti, *mi) } else { (*mi, ti) };
        let (d1, b1) = x.overflowing_sub(y);
        let (d2, b2) = d1.overflowing_sub(u64::from(borrow));
        *mi = d2;
        borrow = b1 || b2;
    }
}

/// `a b` for magnitudes given by their limbs in use: a fresh magnitude and its length, `None`
/// on overflow.
fn mul_mag(a: &[u64], b: &[u64]) -> Option<([u64; L], usize)> {
    let (la, lb) = (a.len(), b.len());
    if la == 0 || lb == 0 {
        return Some(([0; L], 0));
    }
    if la + lb > L + 1 {
        return None;
    }
    let mut out = [0u64; L + 1];
    for (i, &ai) in a.iter().enumerate() {
        let mut carry = 0u128;
        let x = u128::from(ai);
        for (j, &bj) in b.iter().enumerate() {
            let t = x * u128::from(bj) + u128::from(out[i + j]) + carry;
            out[i + j] = t as u64;
            carry = t >> 64;
        }
        // out[i + lb] is still zero here, and the carry (< 2^64) fits in it
        out[i + lb] = carry as u64;
    }
    if out[L] != 0 {
        return None;
    }
    // the top limbs of a and b are nonzero, so the product has la + lb - 1 or la + lb limbs
    let len = if out[la + lb - 1] != 0 {
        la + lb
    } else {
        la + lb - 1
    };
    let mut mag = [0u64; L];
    mag[..len].copy_from_slice(&out[..len]);
    Some((mag, len))
}

impl Wide {
    /// Zero.
    pub(crate) const ZERO: Wide = Wide {
        neg: false,
        len: 0,
        mag: [0; L],
    };

    /// The limbs in use.
    fn limbs(&self) -> &[u64] {
        &self.mag[..self.len]
    }

    /// From a machine integer.
    pub(crate) fn from_i64(x: i64) -> Wide {
        let mut mag = [0u64; L];
        mag[0] = x.unsigned_abs();
        Wide {
            neg: x < 0,
            len: usize::from(x != 0),
            mag,
        }
    }

    /// From a `BigInt`, `None` when it does not fit.
    pub(crate) fn from_big(x: &BigInt) -> Option<Wide> {
        let mut mag = [0u64; L];
        for (i, d) in x.iter_u64_digits().enumerate() {
            *mag.get_mut(i)? = d;
        }
        Some(Wide {
            neg: x.sign() == Sign::Minus,
            len: used(&mag),
            mag,
        })
    }

    /// As a `BigInt`.
    pub(crate) fn to_big(self) -> BigInt {
        let digits: Vec<u32> = self
            .limbs()
            .iter()
            .flat_map(|&x| [x as u32, (x >> 32) as u32])
            .collect();
        let sign = if self.neg { Sign::Minus } else { Sign::Plus };
        BigInt::from_biguint(sign, BigUint::new(digits))
    }

    /// The magnitude as a `u64`, when it fits.
    pub(crate) fn magnitude_u64(&self) -> Option<u64> {
        (self.len <= 1).then_some(self.mag[0])
    }

    /// Trailing zero bits of the magnitude (0 for zero).
    pub(crate) fn trailing_zeros(&self) -> u64 {
        self.limbs().iter().position(|&x| x != 0).map_or(0, |i| {
            64 * i as u64 + u64::from(self.mag[i].trailing_zeros())
        })
    }

    /// `self / 2^s` for a magnitude whose low `s` bits are zero (else the low bits are lost).
    pub(crate) fn shr(&self, s: u64) -> Wide {
        let (limbs, bits) = ((s / 64) as usize, (s % 64) as u32);
        let mut mag = [0u64; L];
        for i in limbs..self.len {
            let lo = self.mag[i] >> bits;
            let hi = match (bits, self.mag.get(i + 1)) {
                (0, _) | (_, None) => 0,
                (_, Some(&next)) => next << (64 - bits),
            };
            mag[i - limbs] = lo | hi;
        }
        let len = used(&mag);
        Wide {
            neg: self.neg && len > 0,
            len,
            mag,
        }
    }

    /// `(|self| div d, |self| mod d)` for `d > 0`, the quotient with `self`'s sign.
    pub(crate) fn div_rem_u64(&self, d: u64) -> (Wide, u64) {
        let mut mag = [0u64; L];
        let mut rem = 0u128;
        for i in (0..self.len).rev() {
            let cur = (rem << 64) | u128::from(self.mag[i]);
            mag[i] = (cur / u128::from(d)) as u64;
            rem = cur % u128::from(d);
        }
        let len = used(&mag);
        let q = Wide {
            neg: self.neg && len > 0,
            len,
            mag,
        };
        (q, rem as u64)
    }

    /// True for zero.
    pub(crate) fn is_zero(&self) -> bool {
        self.len == 0
    }

    /// True for a value above zero.
    pub(crate) fn is_positive(&self) -> bool {
        !self.neg && !self.is_zero()
    }

    /// `|self|`.
    pub(crate) fn abs(self) -> Wide {
        Wide { neg: false, ..self }
    }

    /// `-self`.
    pub(crate) fn neg(self) -> Wide {
        Wide {
            neg: !self.neg && !self.is_zero(),
            ..self
        }
    }

    /// `self + o`.
    pub(crate) fn add(&self, o: &Wide) -> Option<Wide> {
        let mut s = *self;
        s.add_signed_mag(o.limbs(), o.neg)?;
        Some(s)
    }

    /// `self - o`.
    pub(crate) fn sub(&self, o: &Wide) -> Option<Wide> {
        self.add(&o.neg())
    }

    /// `self * o`.
    pub(crate) fn mul(&self, o: &Wide) -> Option<Wide> {
        let (mag, len) = mul_mag(self.limbs(), o.limbs())?;
        Some(Wide {
            neg: self.neg != o.neg && len > 0,
            len,
            mag,
        })
    }

    /// `self += (-1)^neg t` for a magnitude given by its limbs in use, in place; `None` on
    /// overflow (`self` is then left unchanged; the callers give up on the whole computation).
    fn add_signed_mag(&mut self, t: &[u64], neg: bool) -> Option<()> {
        if t.is_empty() {
            return Some(());
        }
        if self.is_zero() {
            self.mag[..t.len()].copy_from_slice(t);
            self.len = t.len();
            self.neg = neg;
            return Some(());
        }
        let top = self.len.max(t.len());
        if self.neg == neg {
            if top == L {
                // a carry out of the last limb is an overflow: add in a copy
                let mut m = self.mag;
                if add_in(&mut m, top, t) {
                    return None;
                }
                self.mag = m;
                self.len = L;
            } else {
                let carry = add_in(&mut self.mag, top, t);
                self.mag[top] = u64::from(carry);
                self.len = top + usize::from(carry);
            }
            return Some(());
        }
        let rev = cmp_mag(self.limbs(), t) == Ordering::Less;
        sub_in(&mut self.mag, top, t, rev);
        self.len = used(&self.mag[..top]);
        if rev {
            self.neg = neg;
        }
        if self.len == 0 {
            self.neg = false;
        }
        Some(())
    }

    /// `self += x y`, in place (`None` when the product or the sum overflows).
    pub(crate) fn add_product(&mut self, x: &Wide, y: &Wide) -> Option<()> {
        let (t, len) = mul_mag(x.limbs(), y.limbs())?;
        self.add_signed_mag(&t[..len], x.neg != y.neg)
    }

    /// `self += c x 2^s` for a machine integer `c`, in place (`None` when the term or the sum
    /// overflows).
    pub(crate) fn add_scaled(&mut self, x: &Wide, c: i64, s: u32) -> Option<()> {
        let (u, cm) = (x.len, u128::from(c.unsigned_abs()));
        if u == 0 || cm == 0 {
            return Some(());
        }
        // t = x |c| 2^s, limb by limb: the product's limb i (u + 1 of them) lands in limbs
        // i + s/64 and, shifted out, i + s/64 + 1
        let (limbs, bits) = ((s / 64) as usize, s % 64);
        let mut t = [0u64; L];
        let (mut carry, mut spill, mut tl) = (0u64, 0u64, 0usize);
        for i in 0..=u {
            let p = match x.mag.get(i).filter(|_| i < u) {
                Some(&xi) => {
                    let v = u128::from(xi) * cm + u128::from(carry);
                    carry = (v >> 64) as u64;
                    v as u64
                }
                None => carry,
            };
            let (lo, hi) = if bits == 0 {
                (p, 0)
            } else {
                (p << bits, p >> (64 - bits))
            };
            let w = lo | spill;
            spill = hi;
            if w != 0 {
                *t.get_mut(i + limbs)? = w;
                tl = i + limbs + 1;
            }
        }
        if spill != 0 {
            *t.get_mut(u + 1 + limbs)? = spill;
            tl = u + limbs + 2;
        }
        self.add_signed_mag(&t[..tl], x.neg != (c < 0))
    }

    /// `self * 2^s`.
    pub(crate) fn shl(self, s: u32) -> Option<Wide> {
        if self.is_zero() {
            return Some(self);
        }
        let (limbs, bits) = ((s / 64) as usize, s % 64);
        let u = self.len;
        if u + limbs > L {
            return None;
        }
        let mut mag = [0u64; L];
        for i in (0..u).rev() {
            let x = self.mag[i];
            let hi = if bits == 0 { 0 } else { x >> (64 - bits) };
            if hi != 0 {
                if i + limbs + 1 >= L {
                    return None;
                }
                mag[i + limbs + 1] |= hi;
            }
            mag[i + limbs] |= x << bits;
        }
        Some(Wide {
            neg: self.neg,
            len: used(&mag),
            mag,
        })
    }

    /// Signed comparison.
    pub(crate) fn cmp(&self, o: &Wide) -> Ordering {
        match (self.is_zero() || !self.neg, o.is_zero() || !o.neg) {
            (true, false) => Ordering::Greater,
            (false, true) => Ordering::Less,
            (true, true) => cmp_mag(self.limbs(), o.limbs()),
            (false, false) => cmp_mag(o.limbs(), self.limbs()),
        }
    }
}

/// A square matrix `m * 2^e` of [`Wide`] integers with one exponent (row-major).
#[derive(Clone, Debug)]
pub(crate) struct WideMat {
    n: usize,
    m: Vec<Wide>,
    e: i64,
}

impl WideMat {
    /// From `(mantissa, exponent)` entries, row-major, over the smallest exponent of a nonzero
    /// entry; `None` when an entry does not fit.
    pub(crate) fn from_dyadic(n: usize, parts: &[(i64, i64)]) -> Option<WideMat> {
        if parts.len() != n * n {
            return None;
        }
        let e = parts
            .iter()
            .filter(|p| p.0 != 0)
            .map(|p| p.1)
            .min()
            .unwrap_or(0);
        let m = parts
            .iter()
            .map(|&(m, pe)| Wide::from_i64(m).shl(u32::try_from(pe - e).ok()?))
            .collect::<Option<Vec<_>>>()?;
        Some(WideMat { n, m, e })
    }

    /// `self * o`.
    pub(crate) fn mul(&self, o: &WideMat) -> Option<WideMat> {
        self.product(o, false)
    }

    /// `self^T * o`, without forming the transpose.
    pub(crate) fn tmul(&self, o: &WideMat) -> Option<WideMat> {
        self.product(o, true)
    }

    /// `op(self) * o` with `op` the transpose when `transposed`.
    fn product(&self, o: &WideMat, transposed: bool) -> Option<WideMat> {
        let n = self.n;
        let mut m = vec![Wide::ZERO; n * n];
        for i in 0..n {
            for k in 0..n {
                let x = &self.m[if transposed { k * n + i } else { i * n + k }];
                if x.is_zero() {
                    continue;
                }
                for j in 0..n {
                    let y = &o.m[k * n + j];
                    if !y.is_zero() {
                        m[i * n + j].add_product(x, y)?;
                    }
                }
            }
        }
        Some(WideMat {
            n,
            m,
            e: self.e + o.e,
        })
    }

    /// The transpose.
    pub(crate) fn transpose(&self) -> WideMat {
        let n = self.n;
        WideMat {
            n,
            m: (0..n * n).map(|k| self.m[(k % n) * n + k / n]).collect(),
            e: self.e,
        }
    }

    /// `sum_t c_t M_t` (or `M_t^T` for a term marked transposed) for terms
    /// `(M_t, transposed, c_t = mantissa 2^exponent)`, exactly, over the smallest exponent.
    pub(crate) fn combine(terms: &[(&WideMat, bool, i64, i64)]) -> Option<WideMat> {
        let n = terms.first()?.0.n;
        let e = terms.iter().map(|(m, _, _, ce)| m.e + ce).min()?;
        let mut out = vec![Wide::ZERO; n * n];
        for (m, transposed, c, ce) in terms {
            let shift = u32::try_from(m.e + ce - e).ok()?;
            for (k, o) in out.iter_mut().enumerate() {
                let x = if *transposed {
                    &m.m[(k % n) * n + k / n]
                } else {
                    &m.m[k]
                };
                if !x.is_zero() {
                    o.add_scaled(x, *c, shift)?;
                }
            }
        }
        Some(WideMat { n, m: out, e })
    }

    /// Entries as `f64`s divided by a common power of two (a guess, never a decision).
    fn normalized_f64(&self) -> Vec<f64> {
        let top = self.m.iter().map(|x| x.len).max().unwrap_or(0);
        let skip = top.saturating_sub(2);
        self.m
            .iter()
            .map(|x| {
                let mut v = 0.0f64;
                for k in (skip..top).rev() {
                    v = v * 18446744073709551616.0 + x.mag[k] as f64;
                }
                if x.neg {
                    -v
                } else {
                    v
                }
            })
            .collect()
    }

    /// A sufficient exact test of positive definiteness (the matrix symmetric): the leading
    /// principal minors up to order 3, and beyond it the congruence `T M T^T` with `T` the
    /// `f64` inverse Cholesky factor of a scaled copy, strictly diagonally
    /// dominant with a positive diagonal (Gershgorin). `false`: not proven (or overflow).
    pub(crate) fn proves_pd(&self) -> bool {
        let n = self.n;
        let a = |i: usize, j: usize| &self.m[i * n + j];
        if (0..n).any(|i| (0..i).any(|j| a(i, j) != a(j, i))) {
            return false;
        }
        let minors = || -> Option<bool> {
            let m1 = a(0, 0);
            if n == 1 || !m1.is_positive() {
                return Some(m1.is_positive());
            }
            let m2 = m1.mul(a(1, 1))?.sub(&a(0, 1).mul(a(0, 1))?)?;
            if n == 2 || !m2.is_positive() {
                return Some(m2.is_positive());
            }
            let c0 = a(1, 1).mul(a(2, 2))?.sub(&a(1, 2).mul(a(2, 1))?)?;
            let c1 = a(1, 0).mul(a(2, 2))?.sub(&a(1, 2).mul(a(2, 0))?)?;
            let c2 = a(1, 0).mul(a(2, 1))?.sub(&a(1, 1).mul(a(2, 0))?)?;
            let det = a(0, 0)
                .mul(&c0)?
                .sub(&a(0, 1).mul(&c1)?)?
                .add(&a(0, 2).mul(&c2)?)?;
            Some(det.is_positive())
        };
        if n <= 3 {
            return n > 0 && minors() == Some(true);
        }
        self.congruence_proves_pd().unwrap_or(false)
    }

    fn congruence_proves_pd(&self) -> Option<bool> {
        use super::dyadic::decode;
        let n = self.n;
        let f = self.normalized_f64();
        let c = super::dense::cholesky(&Mat::from_fn(n, n, |i, j| f[i * n + j]))?;
        let t = super::dense::lower_inverse(&c);
        let parts = (0..n * n)
            .map(|k| decode(t[(k / n, k % n)]))
            .collect::<Option<Vec<_>>>()?;
        if (0..n).any(|i| parts[i * n + i].0 == 0) {
            return None;
        }
        let tw = WideMat::from_dyadic(n, &parts)?;
        let unscaled = WideMat {
            n,
            m: self.m.clone(),
            e: 0,
        };
        let nm = tw.mul(&unscaled)?.mul(&tw.transpose())?;
        for i in 0..n {
            let mut off = Wide::ZERO;
            for j in (0..n).filter(|&j| j != i) {
                off = off.add(&nm.m[i * n + j].abs())?;
            }
            let d = nm.m[i * n + i];
            if !(d.is_positive() && d.cmp(&off) == Ordering::Greater) {
                return Some(false);
            }
        }
        Some(true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn big(w: &Wide) -> BigInt {
        let digits: Vec<u32> = w
            .mag
            .iter()
            .flat_map(|&x| [x as u32, (x >> 32) as u32])
            .collect();
        let m = BigInt::from_slice(Sign::Plus, &digits);
        if w.neg {
            -m
        } else {
            m
        }
    }

    /// Every operation agrees with `BigInt`, or reports overflow exactly when the true result
    /// does not fit in 640 bits.
    #[test]
    fn agrees_with_bigint() {
        let mut next = crate::certificate::dense::test_rng(99);
        let limit = BigInt::from(1) << (64 * L);
        let fits = |x: &BigInt| x.magnitude() < limit.magnitude();
        for _ in 0..3000 {
            let mut make = || {
                let limbs = (next() % 7) as usize;
                let mut x = BigInt::from(next() as i64);
                for _ in 0..limbs {
                    x = (x << 64usize) + BigInt::from(next());
                }
                x
            };
            let (a, b) = (make(), make());
            let (wa, wb) = (Wide::from_big(&a).unwrap(), Wide::from_big(&b).unwrap());
            assert_eq!(big(&wa), a);
            let c = next() as i64 >> (next() % 60);
            let sh = (next() % 200) as u32;
            let (mut acc_s, mut acc_p) = (wb, wb);
            let scaled = acc_s.add_scaled(&wa, c, sh).map(|()| acc_s);
            let product = acc_p.add_product(&wa, &wa).map(|()| acc_p);
            // differences that cancel the top limbs (the length must shrink with them)
            let near = Wide::from_big(&(&a + BigInt::from(c))).unwrap_or(wa);
            for (got, want) in [
                (wa.sub(&near), &a - big(&near)),
                (near.neg().add(&wa), &a - big(&near)),
                (scaled, &b + ((&a * c) << sh as usize)),
                (product, &b + &a * &a),
                (wa.add(&wb), &a + &b),
                (wa.sub(&wb), &a - &b),
                (wa.mul(&wb), &a * &b),
            ] {
                match got {
                    Some(w) => {
                        assert_eq!(big(&w), want);
                        // the cached length and the sign of zero
                        assert_eq!(w.len, used(&w.mag));
                        assert!(!(w.neg && w.len == 0));
                    }
                    None => assert!(!fits(&want)),
                }
            }
            let s = (next() % 300) as u32;
            match wa.shl(s) {
                Some(w) => assert_eq!(big(&w), &a << s as usize),
                None => assert!(!fits(&(&a << s as usize))),
            }
            assert_eq!(wa.cmp(&wb), a.cmp(&b));
            assert_eq!(
                wa.abs().cmp(&Wide::ZERO) == Ordering::Greater,
                a != BigInt::from(0)
            );
        }
        assert!(Wide::from_big(&limit).is_none());
        assert_eq!(Wide::from_i64(-5).neg(), Wide::from_i64(5));
        assert!(Wide::from_i64(0).neg() == Wide::ZERO && !Wide::ZERO.is_positive());
    }
}
