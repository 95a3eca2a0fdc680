//! Time-varying FT-ESO gains `g_i(x)`, `x = 1/mu_1`, derived as exact polynomials (SPEC section 4),
//! the symbolic proof that they make `z = M e` obey `z' = A_o z + mu_o b S`, and an independent
//! dense floating-point construction of `g(t) = M^{-1}(w + mu_o L)` to compare against.
//!
//! Derivation. With `mu' = (mu - 1/2)/T_o`, every time derivative of `mu_o = mu_1^k` is `mu_o`
//! times a polynomial in `x`: `mu_o^{(r)} = mu_o P_r(x)`, `P_0 = 1`,
//! `P_{r+1} = P_1 P_r + D P_r` with `D q = q'(x) (-(x - x^2/2)/T_o)` (the time derivative of a
//! polynomial in `x`). Then `M = mu_o N(x)` with `N_ij = (-1)^{i-j} C(n-j, i-j) P_{i-j}`,
//! `w = mu_o W(x)` with `W_i = (-1)^{i-1} C(n, i) P_i`, and `g = N^{-1}(W + L)` by forward
//! substitution (N is unit lower triangular), so `g_i` has degree `<= i`.

use crate::poly::Poly;
use crate::rational::{q_frac, q_int, Q};
use faer::linalg::solvers::Solve;
use faer::Mat;
use num_traits::One;

/// Binomial coefficient `C(n, k)` as `i64` (0 when `k > n`); exact for `n <= 60`.
pub fn binom(n: usize, k: usize) -> i64 {
    if k > n {
        return 0;
    }
    let k = k.min(n - k);
    (0..k).fold(1i64, |acc, i| acc * (n - i) as i64 / (i + 1) as i64)
}

/// The exact symbolic objects of the derivation for one `(p, m, T_o, L)`.
#[derive(Clone, Debug)]
pub struct GainDerivation {
    /// Relative degree.
    pub p: usize,
    /// Exponent `k = p + m + 1`.
    pub k: usize,
    /// `P_0 .. P_n`: `mu_o^{(r)} / mu_o` as polynomials in `x`.
    pub derivative_ratios: Vec<Poly>,
    /// `N(x) = M / mu_o`, row-major, `n x n`.
    pub n_matrix: Vec<Vec<Poly>>,
    /// `W(x) = w / mu_o`.
    pub w_vector: Vec<Poly>,
    /// `g_1 .. g_n` as polynomials in `x`.
    pub gains: Vec<Poly>,
    t_o: Q,
}

/// `D q`: the time derivative of `q(x(t))`, `x = 1/mu_1`: `x' = -(x - x^2/2)/T_o`.
fn d_dt(q: &Poly, t_o: &Q) -> Poly {
    let x_dot = Poly::new(vec![
        Q::from_integer(0.into()),
        -(Q::one() / t_o),
        q_frac(1, 2) / t_o,
    ]);
    &q.derivative() * &x_dot
}

/// Derives the exact gain polynomials for relative degree `p`, exponent `k = p + m + 1`, observer
/// time `T_o` and constant gains `L` (`p + 1` exact values).
pub fn derive(p: usize, k: usize, t_o: &Q, l: &[Q]) -> GainDerivation {
    let n = p + 1;
    // P_1 from mu_o'/mu_o = k mu'/mu = k (1 - x/2)/T_o.
    let p1 = Poly::new(vec![q_int(k as i64) / t_o, -q_frac(k as i64, 2) / t_o]);
    let mut ratios = vec![Poly::constant(Q::one())];
    for r in 0..n {
        let prev = &ratios[r];
        let next = &(&p1 * prev) + &d_dt(prev, t_o);
        ratios.push(next);
    }
    let sign = |e: usize| if e % 2 == 0 { q_int(1) } else { q_int(-1) };
    let n_matrix: Vec<Vec<Poly>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    if i >= j {
                        // 1-based: (-1)^{i-j} C(n - j, i - j) P_{i-j}, with j1 = j + 1.
                        ratios[i - j].scale(&(sign(i - j) * q_int(binom(n - (j + 1), i - j))))
                    } else {
                        Poly::zero()
                    }
                })
                .collect()
        })
        .collect();
    let w_vector: Vec<Poly> = (0..n)
        .map(|i| ratios[i + 1].scale(&(sign(i) * q_int(binom(n, i + 1)))))
        .collect();
    let mut gains: Vec<Poly> = Vec::with_capacity(n);
    for i in 0..n {
        let mut g = &w_vector[i] + &Poly::constant(l[i].clone());
        for (j, gj) in gains.iter().enumerate() {
            g = &g - &(&n_matrix[i][j] * gj);
        }
        gains.push(g);
    }
    GainDerivation {
        p,
        k,
        derivative_ratios: ratios,
        n_matrix,
        w_vector,
        gains,
        t_o: t_o.clone(),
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
    /// Verifies symbolically, in exact arithmetic, every identity the construction rests on.
    pub fn verify(&self, l: &[Q]) -> IdentityCheck {
        let n = self.p + 1;
        let t_o = &self.t_o;
        let p1 = &self.derivative_ratios[1];
        let ratios_consistent = (0..n).all(|r| {
            let r0 = &self.derivative_ratios[r];
            self.derivative_ratios[r + 1] == &(p1 * r0) + &d_dt(r0, t_o)
        });
        let nm = &self.n_matrix;
        let zero = Poly::zero();
        let entry =
            |i: usize, j: usize| -> &Poly { nm.get(i).and_then(|r| r.get(j)).unwrap_or(&zero) };
        let w_consistent = (0..n).all(|i| {
            let d_m = &(p1 * entry(i, 0)) + &d_dt(entry(i, 0), t_o);
            self.w_vector[i] == &d_m - entry(i + 1, 0)
        });
        // (M' + M A - A M)/mu_o = P_1 N + D N + N A - A N; A is the shift (A_{i,i+1} = 1):
        // (N A)_{ij} = N_{i,j-1}, (A N)_{ij} = N_{i+1,j}.
        // Entries with j > i + 1 vanish identically when N is lower triangular (checked first).
        let lower = (0..n).all(|i| (i + 1..n).all(|j| entry(i, j).is_zero()));
        let lyapunov_identity = lower
            && (0..n).all(|i| {
                (0..n.min(i + 2)).all(|j| {
                    let mut lhs = &(p1 * entry(i, j)) + &d_dt(entry(i, j), t_o);
                    if j >= 1 {
                        lhs = &lhs + entry(i, j - 1);
                    }
                    lhs = &lhs - entry(i + 1, j);
                    let rhs = if j == 0 {
                        self.w_vector[i].clone()
                    } else {
                        Poly::zero()
                    };
                    lhs == rhs
                })
            });
        let gains_solve = (0..n).all(|i| {
            let mut s = Poly::zero();
            for j in 0..=i {
                s = &s + &(entry(i, j) * &self.gains[j]);
            }
            s == &self.w_vector[i] + &Poly::constant(l[i].clone())
        });
        IdentityCheck {
            ratios_consistent,
            w_consistent,
            lyapunov_identity,
            gains_solve,
        }
    }

    /// Gain polynomial coefficients as `f64` (ascending in `x`), padded to degree `i` for `g_i`.
    pub fn coefficients_f64(&self) -> Vec<Vec<f64>> {
        self.gains
            .iter()
            .enumerate()
            .map(|(i, g)| {
                (0..=i + 1)
                    .map(|j| crate::rational::to_f64(&g.coeff(j)))
                    .collect()
            })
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
    use crate::rational::from_decimal_f64;

    fn qs(v: &[f64]) -> Vec<Q> {
        v.iter().map(|&x| from_decimal_f64(x).unwrap()).collect()
    }

    #[test]
    fn p1_matches_hand_derivation() {
        // SPEC: g_1 = L_1 + (2 - x) k / T_o for p = 1.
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
