//! What `Design::from_json` re-checks in `f64` without the design library: `A_o` and `C_a`
//! Hurwitz (a Routh test) and the gain polynomials consistent with `L` (the identity
//! `N(x) g(x) = W(x) + L` of docs/MATH.md section 4, checked at the `n + 1` points
//! `x_j = x_sat + j (1 - x_sat) / n`, `x_sat = 2/(1+e)`, which a polynomial residual of degree
//! `<= n` cannot all pass unless it is (nearly) zero).
//!
//! These are floating-point tests with a stated tolerance, not proofs: the exact decisions are
//! the design library's (`ftofc-design check FILE.json` re-derives the document exactly).

use crate::DesignError;

/// Relative tolerance of the gain identity: `|N g - W - L|_i <= TOL * scale_i`, `scale_i` the
/// same sum with every term taken in absolute value (a bound of the rounding of the
/// evaluation), so a coefficient changed in its 9th significant digit is caught.
const GAIN_TOL: f64 = 1e-9;

/// `x_sat = 2/(1+e)`: `x = 1/mu_1` at `t = T_o`.
const X_SAT: f64 = 2.0 / (1.0 + core::f64::consts::E);

/// Routh test of the monic polynomial `s^d + c_1 s^{d-1} + ... + c_d`: `Err(row)` names the
/// first row of the Routh array whose first entry is not `> 0` (`row` 1-based: row 1 holds
/// `c_1, c_3, ...`), so a root on or right of the imaginary axis is refused.
pub(crate) fn routh(c: &[f64]) -> Result<(), usize> {
    let d = c.len();
    let coeff = |i: usize| {
        if i == 0 {
            1.0
        } else {
            c.get(i - 1).copied().unwrap_or(0.0)
        }
    };
    let width = d / 2 + 1;
    let mut prev: Vec<f64> = (0..width).map(|j| coeff(2 * j)).collect();
    let mut cur: Vec<f64> = (0..width).map(|j| coeff(2 * j + 1)).collect();
    for row in 1..=d {
        let pivot = cur[0];
        if !(pivot.is_finite() && pivot > 0.0) {
            return Err(row);
        }
        let next: Vec<f64> = (0..width)
            .map(|j| {
                let a = prev.get(j + 1).copied().unwrap_or(0.0);
                let b = cur.get(j + 1).copied().unwrap_or(0.0);
                a - prev[0] * b / pivot
            })
            .collect();
        prev = cur;
        cur = next;
    }
    Ok(())
}

/// Polynomials in `x` with ascending `f64` coefficients.
fn mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

fn add(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len().max(b.len())];
    for (i, o) in out.iter_mut().enumerate() {
        *o = a.get(i).unwrap_or(&0.0) + b.get(i).unwrap_or(&0.0);
    }
    out
}

/// `(value, value with every coefficient and x^j taken in absolute value)` by Horner.
fn eval(c: &[f64], x: f64) -> (f64, f64) {
    c.iter().rev().fold((0.0, 0.0), |(v, a), ci| {
        (v * x + ci, a * x.abs() + ci.abs())
    })
}

/// `P_0 .. P_n`, `P_r = mu_o^(r) / mu_o` as polynomials in `x = 1/mu_1`: `P_0 = 1`,
/// `P_1 = (k/T_o)(1 - x/2)`, `P_{r+1} = P_1 P_r + P_r'(x) x'` with `x' = -(x - x^2/2)/T_o`.
fn ratios(n: usize, k: usize, t_o: f64) -> Vec<Vec<f64>> {
    let kt = k as f64 / t_o;
    let p1 = [kt, -0.5 * kt];
    let xdot = [0.0, -1.0 / t_o, 0.5 / t_o];
    let mut out = vec![vec![1.0]];
    for r in 0..n {
        let q = &out[r];
        let dq: Vec<f64> = if q.len() > 1 {
            q.iter()
                .enumerate()
                .skip(1)
                .map(|(j, c)| j as f64 * c)
                .collect()
        } else {
            vec![0.0]
        };
        let next = add(&mul(&p1, q), &mul(&dq, &xdot));
        out.push(next);
    }
    out
}

/// `C(n, k)` in `f64` (exact for the `n <= 9` used).
fn binom(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// The document's gain polynomials against `L`: `sum_{j<=i} N_ij(x) g_j(x) = W_i(x) + L_i`
/// with `N_ij = (-1)^{i-j} C(n-j, i-j) P_{i-j}`, `W_i = (-1)^{i-1} C(n, i) P_i` (1-based),
/// at the points of the module docs. Lengths are already checked (`g_i` has `i + 1`
/// coefficients). A point where the evaluation overflows is skipped (nothing to compare).
pub(crate) fn gains_match_l(
    k: usize,
    t_o: f64,
    l: &[f64],
    polys: &[Vec<f64>],
) -> Result<(), DesignError> {
    let n = l.len();
    let p = ratios(n, k, t_o);
    let sign = |e: usize| if e % 2 == 0 { 1.0 } else { -1.0 };
    for s in 0..=n {
        let x = X_SAT + (1.0 - X_SAT) * s as f64 / n as f64;
        let g: Vec<(f64, f64)> = polys.iter().map(|c| eval(c, x)).collect();
        for i in 1..=n {
            let (w, wa) = eval(&p[i], x);
            let mut res = -sign(i - 1) * binom(n, i) * w - l[i - 1];
            let mut scale = binom(n, i) * wa + l[i - 1].abs();
            for j in 1..=i {
                let (pv, pa) = eval(&p[i - j], x);
                let nij = sign(i - j) * binom(n - j, i - j);
                res += nij * pv * g[j - 1].0;
                scale += nij.abs() * pa * g[j - 1].1;
            }
            if !(res.is_finite() && scale.is_finite()) {
                continue;
            }
            if res.abs() > GAIN_TOL * scale {
                return Err(DesignError::Inconsistent {
                    field: "observer.gain_polynomials",
                    index: i - 1,
                    x,
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn routh_decides_hurwitz() {
        // (s+1)(s+2)(s+3) = s^3 + 6 s^2 + 11 s + 6
        assert_eq!(routh(&[6.0, 11.0, 6.0]), Ok(()));
        // s^3 + s^2 + s + 6: roots 1.0 +- 1.7i (right half-plane); row 2 = (1 - 6)/1 < 0
        assert_eq!(routh(&[1.0, 1.0, 6.0]), Err(2));
        // s^2 + 1: roots on the axis
        assert_eq!(routh(&[0.0, 1.0]), Err(1));
        // s - 1, and the empty polynomial (p = 1: no C_a)
        assert_eq!(routh(&[-1.0]), Err(1));
        assert_eq!(routh(&[]), Ok(()));
        // (s+1)^8 (binomial coefficients)
        let c: Vec<f64> = (1..=8).map(|i| binom(8, i)).collect();
        assert_eq!(routh(&c), Ok(()));
    }

    #[test]
    fn gain_identity_holds_for_the_hand_derived_p1_gains() {
        // docs/MATH.md section 4, p = 1, k = 2, T_o = 1, L = (3, 2):
        // g_1 = 3 + 2 (2 - x) = 7 - 2x, g_2 = 12 - 8x + 1.5x^2.
        let polys = vec![vec![7.0, -2.0], vec![12.0, -8.0, 1.5]];
        assert_eq!(gains_match_l(2, 1.0, &[3.0, 2.0], &polys), Ok(()));
        let mut bad = polys.clone();
        bad[1][2] = 1.5000001;
        assert!(matches!(
            gains_match_l(2, 1.0, &[3.0, 2.0], &bad),
            Err(DesignError::Inconsistent { index: 1, .. })
        ));
        assert!(matches!(
            gains_match_l(2, 1.0, &[3.0, 2.5], &polys),
            Err(DesignError::Inconsistent { index: 1, .. })
        ));
    }
}
