//! Time-varying FT-ESO gains `g_i(x)`, `x = 1/mu_1`, derived as exact polynomials (docs/MATH.md section 4),
//! the symbolic proof that they make `z = M e` obey `z' = A_o z + mu_o b S`, and an independent
//! dense floating-point construction of `g(t) = M^{-1}(w + mu_o L)` to compare against.
//!
//! Derivation. With `mu' = (mu - 1/2)/T_o`, every time derivative of `mu_o = mu_1^k` is `mu_o`
//! times a polynomial in `x`: `mu_o^{(r)} = mu_o P_r(x)`, `P_0 = 1`,
//! `P_{r+1} = P_1 P_r + D P_r` with `D q = q'(x) (-(x - x^2/2)/T_o)` (the time derivative of a
//! polynomial in `x`). Then `M = mu_o N(x)` with `N_ij = (-1)^{i-j} C(n-j, i-j) P_{i-j}`,
//! `w = mu_o W(x)` with `W_i = (-1)^{i-1} C(n, i) P_i`, and `g = N^{-1}(W + L)` by forward
//! substitution (N is unit lower triangular), so `g_i` has degree `<= i`.
//!
//! Integer form. In `y = x/2` the operator `P_1 + D` is `T_o^{-1} (k (1 - y) + (y^2 - y) d/dy)`,
//! which has integer coefficients, so `P_r(x) = T_o^{-r} Q_r(x/2)` with `Q_r` in `Z[y]`
//! (`Q_0 = 1`, `Q_{r+1} = k (1 - y) Q_r + (y^2 - y) Q_r'`). Likewise
//! `N_ij = T_o^{-(i-j)} Ñ_ij(x/2)`, `W_i = T_o^{-i} W̃_i(x/2)` and, with `T_o = a/b` in lowest
//! terms and `D = b^n lcm(denominators of L)`, `g_i = T_o^{-i} H_i(x/2) / D` with `H_i` in
//! `Z[y]`. Derivation and verification run on these integer polynomials, on `i128` with a
//! `BigInt` rerun on overflow ([`crate::int`]): no fractions, no gcd per operation.

use crate::int::{add, derivative, fast_or_big, from_bigs, mul, scale, sub, trim, Int};
use crate::poly::Poly;
use crate::rational::Q;
use faer::linalg::solvers::Solve;
use faer::Mat;
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::One;

/// Binomial coefficient `C(n, k)` as `i64` (0 when `k > n`); exact for `n <= 60`.
pub fn binom(n: usize, k: usize) -> i64 {
    if k > n {
        return 0;
    }
    let k = k.min(n - k);
    (0..k).fold(1i64, |acc, i| acc * (n - i) as i64 / (i + 1) as i64)
}

#[cfg_attr(not(feature = "internals"), allow(dead_code))] // used by tests and `internals` users
/// The exact symbolic objects of the derivation for one `(p, m, T_o, L)`.
///
/// Held on integer polynomials in `y = x/2` (module docs, "Integer form"); the rational
/// polynomials in `x` are produced on demand by [`GainDerivation::derivative_ratios`],
/// [`GainDerivation::n_matrix`] and [`GainDerivation::w_vector`].
#[derive(Clone, Debug)]
pub struct GainDerivation {
    /// Relative degree.
    pub p: usize,
    /// Exponent `k = p + m + 1`.
    pub k: usize,
    /// `g_1 .. g_n` as polynomials in `x`.
    pub gains: Vec<Poly>,
    scaled: ScaledForm,
}

/// The integer form on `i128` when every coefficient fits, else on `BigInt`.
#[derive(Clone, Debug)]
enum ScaledForm {
    Small(Scaled<i128>),
    Big(Scaled<BigInt>),
}

/// Integer form of the derivation (module docs): `T_o = a/b`, `D` the common denominator.
#[derive(Clone, Debug)]
struct Scaled<I> {
    /// `Q_0 .. Q_n`, `P_r(x) = T_o^{-r} Q_r(x/2)`.
    ratios: Vec<Vec<I>>,
    /// `Ñ_ij = (-1)^{i-j} C(n-j, i-j) Q_{i-j}` (zero above the diagonal), `N_ij = T_o^{-(i-j)} Ñ_ij`.
    n_matrix: Vec<Vec<Vec<I>>>,
    /// `W̃_i = (-1)^{i-1} C(n, i) Q_i`, `W_i = T_o^{-i} W̃_i`.
    w_vector: Vec<Vec<I>>,
    /// `H_i = D T_o^i g_i`.
    gains: Vec<Vec<I>>,
    k: i64,
    a: BigInt,
    b: BigInt,
    den: BigInt,
}

/// The constants `D T_o^i L_i` (1-based `i`) of the integer form; `None` when one is not an
/// integer (then no integer `H` can solve the system: see [`GainDerivation::verify`]).
fn scaled_constants(t_o: &Q, den: &BigInt, l: &[Q]) -> Option<Vec<BigInt>> {
    let (mut num, mut below) = (den.clone(), BigInt::one());
    l.iter()
        .map(|li| {
            num *= t_o.numer();
            below *= t_o.denom();
            let (q, r) = (&num * li.numer()).div_rem(&(&below * li.denom()));
            r.is_zero().then_some(q)
        })
        .collect()
}

/// True when `g = (num/den) H(x/2)` exactly: `g_m den 2^m = h_m num g_den` for every `m` (no
/// normalisation needed); `None` on `i128` overflow.
fn is_image<J: Int, I: Int>(g: &Poly, h: &[I], num: &BigInt, den: &BigInt) -> Option<bool> {
    let gn = g.numerators();
    if gn.len() != h.len() {
        return Some(false);
    }
    let (num, den) = (J::from_big(num)?, J::from_big(den)?);
    let g_den = J::from_big(g.denominator())?;
    let right_scale = num.times(&g_den)?;
    let mut left_scale = den;
    for (gm, hm) in gn.iter().zip(h) {
        let left = J::from_big(gm)?.times(&left_scale)?;
        let right = J::from_big(&hm.to_big())?.times(&right_scale)?;
        if left != right {
            return Some(false);
        }
        left_scale = left_scale.times(&J::from_i64(2))?;
    }
    Some(true)
}

/// `(num/den) H(x/2)` as a rational polynomial in `x`.
fn x_poly<I: Int>(h: &[I], num: &BigInt, den: &BigInt) -> Poly {
    let Some(e) = h.len().checked_sub(1) else {
        return Poly::zero();
    };
    let coeffs = h
        .iter()
        .enumerate()
        .map(|(m, c)| (c.to_big() * num) << (e - m))
        .collect();
    Poly::from_integers(coeffs, den << e)
}

/// `(-1)^e c` as an integer.
fn signed<I: Int>(e: usize, c: i64) -> I {
    I::from_i64(if e % 2 == 0 { c } else { -c })
}

/// The operator `P_1 + D` in the integer form: `(P_1 + D) (T_o^{-r} q(x/2)) =
/// T_o^{-(r+1)} s(x/2)` with `s = k (1 - y) q + (y^2 - y) q'(y)`, here computed as polynomial
/// products (the derivation uses the coefficient form, the verification this one).
fn time_step<I: Int>(k: i64, q: &[I]) -> Option<Vec<I>> {
    let p1 = [I::from_i64(k), I::from_i64(-k)];
    let y_dot = [I::zero(), I::from_i64(-1), I::from_i64(1)];
    add(&mul(&p1, q)?, &mul(&y_dot, &derivative(q)?)?)
}

impl<I: Int> Scaled<I> {
    /// Runs the derivation; `None` when an `i128` intermediate overflows.
    fn derive(p: usize, k: usize, t_o: &Q, l: &[Q]) -> Option<Scaled<I>> {
        let n = p + 1;
        let (a, b) = (t_o.numer().clone(), t_o.denom().clone());
        let l_den = l.iter().fold(BigInt::one(), |acc, c| acc.lcm(c.denom()));
        let den = num_traits::pow(b.clone(), n) * l_den;
        let constants = from_bigs::<I>(&scaled_constants(t_o, &den, l)?)?;
        let k = k as i64;
        // Q_{r+1} = k (1 - y) Q_r + (y^2 - y) Q_r', coefficient by coefficient:
        // [y^m] = (k - m) q_m - (k + 1 - m) q_{m-1}.
        let mut ratios: Vec<Vec<I>> = vec![vec![I::from_i64(1)]];
        for r in 0..n {
            let q = &ratios[r];
            let zero = I::zero();
            let next = (0..=q.len())
                .map(|m| {
                    let here = q
                        .get(m)
                        .unwrap_or(&zero)
                        .times(&I::from_i64(k - m as i64))?;
                    let below = match m {
                        0 => I::zero(),
                        _ => q[m - 1].times(&I::from_i64(k + 1 - m as i64))?,
                    };
                    here.minus(&below)
                })
                .collect::<Option<Vec<I>>>()?;
            ratios.push(trim(next));
        }
        let mut n_matrix = Vec::with_capacity(n);
        for i in 0..n {
            let mut row = Vec::with_capacity(n);
            for j in 0..n {
                row.push(if i >= j {
                    // 1-based: (-1)^{i-j} C(n - j, i - j) Q_{i-j}, with j1 = j + 1.
                    scale(&ratios[i - j], &signed(i - j, binom(n - (j + 1), i - j)))?
                } else {
                    Vec::new()
                });
            }
            n_matrix.push(row);
        }
        let w_vector = (0..n)
            .map(|i| scale(&ratios[i + 1], &signed(i, binom(n, i + 1))))
            .collect::<Option<Vec<_>>>()?;
        // Forward substitution (N is unit lower triangular):
        // H_i = D W̃_i + D T_o^i L_i - sum_{j<i} Ñ_ij H_j.
        let d = I::from_big(&den)?;
        let mut gains: Vec<Vec<I>> = Vec::with_capacity(n);
        for i in 0..n {
            let mut h = add(&scale(&w_vector[i], &d)?, &trim(vec![constants[i].clone()]))?;
            for (j, hj) in gains.iter().enumerate() {
                h = sub(&h, &mul(&n_matrix[i][j], hj)?)?;
            }
            gains.push(h);
        }
        Some(Scaled {
            ratios,
            n_matrix,
            w_vector,
            gains,
            k,
            a,
            b,
            den,
        })
    }

    /// `b^e` and `a^e` (`T_o^{-e} = b^e / a^e`).
    fn t_power(&self, e: usize) -> (BigInt, BigInt) {
        (
            num_traits::pow(self.b.clone(), e),
            num_traits::pow(self.a.clone(), e),
        )
    }

    /// `g_i = b^i H_i(x/2) / (a^i D)` (1-based `i`).
    fn gain_polys(&self) -> Vec<Poly> {
        self.gains
            .iter()
            .enumerate()
            .map(|(i, h)| {
                let (num, den) = self.t_power(i + 1);
                x_poly(h, &num, &(den * &self.den))
            })
            .collect()
    }

    #[cfg_attr(not(feature = "internals"), allow(dead_code))] // used by tests and `internals` users
    /// Each `q_i` of `qs` as `T_o^{-e(i)} q_i(x/2)`, a rational polynomial in `x`.
    fn t_polys(&self, qs: &[Vec<I>], e: impl Fn(usize) -> usize) -> Vec<Poly> {
        qs.iter()
            .enumerate()
            .map(|(i, q)| {
                let (num, den) = self.t_power(e(i));
                x_poly(q, &num, &den)
            })
            .collect()
    }

    fn ratio_polys(&self) -> Vec<Poly> {
        self.t_polys(&self.ratios, |r| r)
    }

    fn n_polys(&self) -> Vec<Vec<Poly>> {
        self.n_matrix
            .iter()
            .enumerate()
            .map(|(i, row)| self.t_polys(row, |j| i.saturating_sub(j)))
            .collect()
    }

    fn w_polys(&self) -> Vec<Poly> {
        self.t_polys(&self.w_vector, |i| i + 1)
    }

    /// The integer identities (see [`GainDerivation::verify`]); `None` on `i128` overflow.
    fn verify(&self, t_o: &Q, l: &[Q], gains: &[Poly]) -> Option<IdentityCheck> {
        let n = self.ratios.len() - 1;
        let k = self.k;
        let ratios_consistent = self.ratios[0] == [I::from_i64(1)]
            && (0..n).try_fold(true, |ok, r| {
                Some(ok && self.ratios[r + 1] == time_step(k, &self.ratios[r])?)
            })?;
        let nm = &self.n_matrix;
        let empty: Vec<I> = Vec::new();
        let entry =
            |i: usize, j: usize| -> &[I] { nm.get(i).and_then(|r| r.get(j)).unwrap_or(&empty) };
        let mut w_consistent = true;
        for i in 0..n {
            w_consistent &= self.w_vector[i] == sub(&time_step(k, entry(i, 0))?, entry(i + 1, 0))?;
        }
        // (M' + M A - A M)/mu_o = (P_1 + D) N + N A - A N; A is the shift (A_{i,i+1} = 1):
        // (N A)_{ij} = N_{i,j-1}, (A N)_{ij} = N_{i+1,j}. Times T_o^{i-j+1} (every term of entry
        // (i, j) carries T_o^{-(i-j+1)}) this is the integer identity below in y = x/2.
        // Entries with j > i + 1 vanish identically when N is lower triangular (checked first).
        let lower = (0..n).all(|i| (i + 1..n).all(|j| entry(i, j).is_empty()));
        let mut lyapunov_identity = lower;
        for i in 0..n {
            for j in 0..n.min(i + 2) {
                if !lyapunov_identity {
                    break;
                }
                let mut lhs = time_step(k, entry(i, j))?;
                if j >= 1 {
                    lhs = add(&lhs, entry(i, j - 1))?;
                }
                lhs = sub(&lhs, entry(i + 1, j))?;
                lyapunov_identity = if j == 0 {
                    lhs == self.w_vector[i]
                } else {
                    lhs.is_empty()
                };
            }
        }
        // N g = W + L, times D T_o^i: sum_j Ñ_ij H_j = D W̃_i + D T_o^i L_i, for the H whose
        // image is exactly the reported gain polynomials.
        let constants = scaled_constants(t_o, &self.den, l);
        let gains_solve = match constants.map(|c| from_bigs::<I>(&c)) {
            // Not integers: the unique solution of the triangular system has no integer form
            // over this D, while the reported H has one, so they differ.
            None => false,
            Some(constants) => {
                let constants = constants?;
                let d = I::from_big(&self.den)?;
                let mut ok = gains.len() == n && constants.len() == n;
                for (i, (g, h)) in gains.iter().zip(&self.gains).enumerate() {
                    let (num, den) = self.t_power(i + 1);
                    let den = den * &self.den;
                    ok &= fast_or_big(
                        || is_image::<i128, I>(g, h, &num, &den),
                        || is_image::<BigInt, I>(g, h, &num, &den),
                    );
                }
                for (i, c) in constants.iter().enumerate() {
                    if !ok {
                        break;
                    }
                    let mut s: Vec<I> = Vec::new();
                    for j in 0..=i {
                        s = add(&s, &mul(entry(i, j), &self.gains[j])?)?;
                    }
                    let rhs = add(&scale(&self.w_vector[i], &d)?, &trim(vec![c.clone()]))?;
                    ok = s == rhs;
                }
                ok
            }
        };
        Some(IdentityCheck {
            ratios_consistent,
            w_consistent,
            lyapunov_identity,
            gains_solve,
        })
    }

    fn to_big(&self) -> Scaled<BigInt> {
        let conv = |v: &Vec<I>| v.iter().map(I::to_big).collect::<Vec<BigInt>>();
        Scaled {
            ratios: self.ratios.iter().map(conv).collect(),
            n_matrix: self
                .n_matrix
                .iter()
                .map(|row| row.iter().map(conv).collect())
                .collect(),
            w_vector: self.w_vector.iter().map(conv).collect(),
            gains: self.gains.iter().map(conv).collect(),
            k: self.k,
            a: self.a.clone(),
            b: self.b.clone(),
            den: self.den.clone(),
        }
    }
}

/// Derives the exact gain polynomials for relative degree `p`, exponent `k = p + m + 1`, observer
/// time `T_o > 0` and constant gains `L` (`p + 1` exact values).
pub fn derive(p: usize, k: usize, t_o: &Q, l: &[Q]) -> GainDerivation {
    let scaled = match Scaled::<i128>::derive(p, k, t_o, l) {
        Some(s) => ScaledForm::Small(s),
        None => ScaledForm::Big(
            Scaled::<BigInt>::derive(p, k, t_o, l).expect("BigInt arithmetic does not overflow"),
        ),
    };
    let gains = match &scaled {
        ScaledForm::Small(s) => s.gain_polys(),
        ScaledForm::Big(s) => s.gain_polys(),
    };
    GainDerivation {
        p,
        k,
        gains,
        scaled,
    }
}

/// Outcome of the symbolic verification.
#[derive(Clone, Debug, PartialEq)]
pub struct IdentityCheck {
    /// `P_{r+1} = P_1 P_r + D P_r` for every r (the recursion matches its definition).
    pub ratios_consistent: bool,
    /// `W_i` from its closed form equals `D N_{i1} + P_1 N_{i1} - N_{i+1,1}` (its definition).
    pub w_consistent: bool,
    /// `M' + M A - A M = w c^T`, divided by `mu_o`, holds identically in `x`.
    pub lyapunov_identity: bool,
    /// `N g = W + L` holds identically (the gains solve `M g = w + mu_o L`).
    pub gains_solve: bool,
}

impl IdentityCheck {
    /// True when every part holds.
    pub fn all(&self) -> bool {
        self.ratios_consistent && self.w_consistent && self.lyapunov_identity && self.gains_solve
    }
}

impl GainDerivation {
    /// Verifies symbolically, in exact arithmetic, every identity the construction rests on,
    /// for the gain polynomials in [`GainDerivation::gains`] and the constant gains `l`.
    ///
    /// The identities are checked on the integer form (module docs): `x = 2 y` is a ring
    /// isomorphism of the polynomial rings and every identity is homogeneous in `T_o`, so each
    /// integer identity holds exactly when the rational one in `x` does. The reported gains are
    /// first checked to be exactly the images of the integer `H_i`.
    pub fn verify(&self, l: &[Q]) -> IdentityCheck {
        let t_o = self.t_o();
        match &self.scaled {
            ScaledForm::Small(s) => fast_or_big(
                || s.verify(&t_o, l, &self.gains),
                || s.to_big().verify(&t_o, l, &self.gains),
            ),
            ScaledForm::Big(s) => s
                .verify(&t_o, l, &self.gains)
                .expect("BigInt arithmetic does not overflow"),
        }
    }

    /// `T_o` as an exact rational.
    pub fn t_o(&self) -> Q {
        let (a, b) = match &self.scaled {
            ScaledForm::Small(s) => (&s.a, &s.b),
            ScaledForm::Big(s) => (&s.a, &s.b),
        };
        Q::new(a.clone(), b.clone())
    }

    #[cfg_attr(not(feature = "internals"), allow(dead_code))] // used by tests and `internals` users
    /// `P_0 .. P_n`: `mu_o^{(r)} / mu_o` as polynomials in `x`.
    pub fn derivative_ratios(&self) -> Vec<Poly> {
        match &self.scaled {
            ScaledForm::Small(s) => s.ratio_polys(),
            ScaledForm::Big(s) => s.ratio_polys(),
        }
    }

    #[cfg_attr(not(feature = "internals"), allow(dead_code))] // used by tests and `internals` users
    /// `N(x) = M / mu_o`, row-major, `n x n`.
    pub fn n_matrix(&self) -> Vec<Vec<Poly>> {
        match &self.scaled {
            ScaledForm::Small(s) => s.n_polys(),
            ScaledForm::Big(s) => s.n_polys(),
        }
    }

    #[cfg_attr(not(feature = "internals"), allow(dead_code))] // used by tests and `internals` users
    /// `W(x) = w / mu_o`.
    pub fn w_vector(&self) -> Vec<Poly> {
        match &self.scaled {
            ScaledForm::Small(s) => s.w_polys(),
            ScaledForm::Big(s) => s.w_polys(),
        }
    }

    #[cfg_attr(not(feature = "internals"), allow(dead_code))] // used by tests and `internals` users
    /// True when the integer form fits in `i128` (no `BigInt` fallback was needed).
    pub fn fits_i128(&self) -> bool {
        matches!(self.scaled, ScaledForm::Small(_))
    }

    /// Gain polynomial coefficients as `f64` (ascending in `x`), padded to degree `i` for `g_i`.
    pub fn coefficients_f64(&self) -> Vec<Vec<f64>> {
        self.gains
            .iter()
            .enumerate()
            .map(|(i, g)| (0..=i + 1).map(|j| g.coeff_f64(j)).collect())
            .collect()
    }
}

/// Evaluates ascending coefficients at `x` by Horner's rule.
pub fn horner(coeffs: &[f64], x: f64) -> f64 {
    coeffs.iter().rev().fold(0.0, |acc, c| acc * x + c)
}

/// The gains `g(t)` for `t < T_o` from the polynomial coefficients.
pub fn gains_from_polynomials(coeffs: &[Vec<f64>], t: f64, t_o: f64) -> Vec<f64> {
    let x = 1.0 / crate::profile::mu(t, t_o);
    coeffs.iter().map(|c| horner(c, x)).collect()
}

/// Direct numeric `g(t) = M^{-1}(w + mu_o L)` at `t < T_o`, built without the polynomials:
/// `mu_o^{(r)}(t) = 2^{-k} sum_j C(k, j) (j/T_o)^r e^{j t/T_o}` (binomial expansion of
/// `((1 + e^{t/T})/2)^k`), `M` and `w` from their definitions, and an LU solve (faer).
///
/// ```
/// // p = 1, m = 1, T_o = 5 and the observer gains L = (2, 1), at t = 0.5.
/// let g = ftofc_design_core::dense_gains(1, 1, 5.0, &[2.0, 1.0], 0.5);
/// assert_eq!(g.len(), 2);
/// assert!(g.iter().all(|x| x.is_finite()));
/// ```
pub fn dense_gains(p: usize, m: usize, t_o: f64, l: &[f64], t: f64) -> Vec<f64> {
    let n = p + 1;
    let k = p + m + 1;
    let scale = 0.5f64.powi(k as i32);
    let deriv: Vec<f64> = (0..=n)
        .map(|r| {
            (0..=k)
                .map(|j| {
                    let rate = j as f64 / t_o;
                    binom(k, j) as f64 * rate.powi(r as i32) * (rate * t).exp()
                })
                .sum::<f64>()
                * scale
        })
        .collect();
    let sign = |e: usize| if e % 2 == 0 { 1.0 } else { -1.0 };
    let m_entry = |i: usize, j: usize| -> f64 {
        if i >= j && i < n {
            sign(i - j) * binom(n - (j + 1), i - j) as f64 * deriv[i - j]
        } else {
            0.0
        }
    };
    let mat = Mat::<f64>::from_fn(n, n, m_entry);
    // w_i = d/dt M_{i1} - M_{i+1,1}; d/dt M_{i1} = (-1)^{i} C(p, i) mu_o^{(i+1)} (0-based i).
    let rhs = Mat::<f64>::from_fn(n, 1, |i, _| {
        let d_m = sign(i) * binom(p, i) as f64 * deriv[i + 1];
        d_m - m_entry(i + 1, 0) + deriv[0] * l[i]
    });
    let sol = mat.partial_piv_lu().solve(&rhs);
    (0..n).map(|i| sol[(i, 0)]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rational::{from_decimal_f64, q_frac, q_int};

    fn qs(v: &[f64]) -> Vec<Q> {
        v.iter().map(|&x| from_decimal_f64(x).unwrap()).collect()
    }

    #[test]
    fn p1_matches_hand_derivation() {
        // docs/MATH.md section 4: g_1 = L_1 + (2 - x) k / T_o for p = 1.
        for (m, t_o, l1) in [(0usize, 5.0, 3.0), (2, 0.5, 10.0)] {
            let k = 1 + m + 1;
            let d = derive(1, k, &from_decimal_f64(t_o).unwrap(), &qs(&[l1, 2.0]));
            let c = d.coefficients_f64();
            assert!((c[0][0] - (l1 + 2.0 * k as f64 / t_o)).abs() < 1e-12);
            assert!((c[0][1] + k as f64 / t_o).abs() < 1e-12);
        }
    }

    #[test]
    fn identities_hold_symbolically_for_p_1_to_8() {
        for p in 1..=8 {
            let l: Vec<f64> = (0..=p).map(|i| (i + 2) as f64 * 0.75).collect();
            let lq = qs(&l);
            let d = derive(p, p + 1, &from_decimal_f64(2.5).unwrap(), &lq);
            let check = d.verify(&lq);
            assert!(check.all(), "p = {p}: {check:?}");
            for (i, g) in d.gains.iter().enumerate() {
                assert!(g.degree().unwrap_or(0) <= i + 1, "degree of g_{}", i + 1);
            }
        }
    }

    /// The derivation in rational polynomials in `x`, straight from the recursion of the module
    /// docs (the reference the integer form is tested against).
    fn derive_rational(
        p: usize,
        k: usize,
        t_o: &Q,
        l: &[Q],
    ) -> (Vec<Poly>, Vec<Vec<Poly>>, Vec<Poly>, Vec<Poly>) {
        let n = p + 1;
        let x_dot = Poly::new(vec![q_int(0), -(q_int(1) / t_o), q_frac(1, 2) / t_o]);
        let p1 = Poly::new(vec![q_int(k as i64) / t_o, -q_frac(k as i64, 2) / t_o]);
        let mut ratios = vec![Poly::constant(q_int(1))];
        for r in 0..n {
            let prev = &ratios[r];
            let next = &(&p1 * prev) + &(&prev.derivative() * &x_dot);
            ratios.push(next);
        }
        let sign = |e: usize| if e % 2 == 0 { q_int(1) } else { q_int(-1) };
        let n_matrix: Vec<Vec<Poly>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| match i >= j {
                        true => {
                            ratios[i - j].scale(&(sign(i - j) * q_int(binom(n - (j + 1), i - j))))
                        }
                        false => Poly::zero(),
                    })
                    .collect()
            })
            .collect();
        let w: Vec<Poly> = (0..n)
            .map(|i| ratios[i + 1].scale(&(sign(i) * q_int(binom(n, i + 1)))))
            .collect();
        let mut gains: Vec<Poly> = Vec::new();
        for i in 0..n {
            let mut g = &w[i] + &Poly::constant(l[i].clone());
            for (j, gj) in gains.iter().enumerate() {
                g = &g - &(&n_matrix[i][j] * gj);
            }
            gains.push(g);
        }
        (ratios, n_matrix, w, gains)
    }

    #[test]
    fn integer_form_matches_rational_derivation() {
        let cases: [(f64, &[f64]); 4] = [
            (5.0, &[0.75, 1.5, 2.25]),
            (0.3, &[3.0, -1.25, 40.0]),
            (2.5, &[1e-3, 7.0, 0.2]),
            // 15 significant digits: the integer form needs BigInt.
            (
                0.123456789012345,
                &[123456.789012345, 0.987654321098765, 3.3],
            ),
        ];
        for p in 1..=8 {
            for m in [0usize, 1, 3] {
                for (t_o, base) in cases {
                    let l: Vec<f64> = (0..=p).map(|i| base[i % 3] * (i + 1) as f64).collect();
                    let (tq, lq) = (from_decimal_f64(t_o).unwrap(), qs(&l));
                    let k = p + m + 1;
                    let d = derive(p, k, &tq, &lq);
                    let (ratios, n_matrix, w, gains) = derive_rational(p, k, &tq, &lq);
                    assert_eq!(d.gains, gains, "p={p} m={m} T={t_o}");
                    assert_eq!(d.derivative_ratios(), ratios);
                    assert_eq!(d.n_matrix(), n_matrix);
                    assert_eq!(d.w_vector(), w);
                    assert_eq!(d.t_o(), tq);
                    assert!(d.verify(&lq).all(), "p={p} m={m} T={t_o}");
                    if t_o == 5.0 && p <= 8 {
                        assert!(d.fits_i128(), "p={p} m={m}");
                    }
                    if t_o == 0.123456789012345 && p >= 4 {
                        assert!(!d.fits_i128(), "p={p} m={m}");
                    }
                }
            }
        }
    }

    #[test]
    fn bigint_form_agrees_with_i128_form() {
        let lq = qs(&[16.0, 96.0, 256.0, 256.0, 3.5]);
        let tq = from_decimal_f64(5.0).unwrap();
        let small = Scaled::<i128>::derive(4, 6, &tq, &lq).unwrap();
        let big = Scaled::<BigInt>::derive(4, 6, &tq, &lq).unwrap();
        assert_eq!(small.gain_polys(), big.gain_polys());
        assert_eq!(small.to_big().gains, big.gains);
        let g = small.gain_polys();
        assert_eq!(small.verify(&tq, &lq, &g), big.verify(&tq, &lq, &g));
        assert!(big.verify(&tq, &lq, &g).unwrap().all());
        // Wrong constant gains: not the system these gains solve.
        let mut other = lq.clone();
        other[2] += q_frac(1, 3);
        assert!(!big.verify(&tq, &other, &g).unwrap().gains_solve);
        other[2] = lq[2].clone() + q_int(1);
        assert!(!big.verify(&tq, &other, &g).unwrap().gains_solve);
    }

    #[test]
    fn corrupted_gain_fails_verification() {
        let lq = qs(&[0.5, 25.0, 5.0]);
        let mut d = derive(2, 3, &from_decimal_f64(5.0).unwrap(), &lq);
        d.gains[1] = &d.gains[1] + &Poly::constant(q_frac(1, 1_000_000));
        assert!(!d.verify(&lq).gains_solve);
    }

    #[test]
    fn polynomials_agree_with_dense_construction() {
        for (p, m) in [(1usize, 0usize), (2, 0), (2, 1), (4, 0), (8, 0)] {
            let t_o = 5.0;
            let l: Vec<f64> = (1..=p + 1)
                .map(|i| binom(p + 1, i) as f64 * 2f64.powi(i as i32))
                .collect();
            let d = derive(p, p + m + 1, &from_decimal_f64(t_o).unwrap(), &qs(&l));
            let c = d.coefficients_f64();
            for t in [0.0, 0.7, 2.5, 4.99] {
                let poly = gains_from_polynomials(&c, t, t_o);
                let dense = dense_gains(p, m, t_o, &l, t);
                for (a, b) in poly.iter().zip(&dense) {
                    let rel = (a - b).abs() / b.abs().max(1.0);
                    assert!(rel < 1e-9, "p={p} m={m} t={t}: {a} vs {b}");
                }
            }
        }
    }
}
