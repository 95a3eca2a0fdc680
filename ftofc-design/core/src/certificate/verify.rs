//! Exact re-verification of a floating-point candidate, in balanced coordinates
//! ([`super::balance`], `A_b = D^{-1} A D`, `P_b = D P D`, `D` a diagonal of powers of two), in
//! which the inequalities are exactly congruent to the original ones.
//!
//! A candidate is rounded to a dyadic grid (few significant bits, so the exact arithmetic is
//! small), scaled by a power of two so that `P >= I` with room, and re-verified exactly
//! ([`super::dyadic`]); the reported margin is the one the exact check proved, and the reported
//! `P` is exactly the matrix that was checked.

use super::balance;
use super::dense::{
    all_finite, cholesky, from_rows, max_abs, max_eig, min_eig, scale_in_place, spd_inverse, Mat,
};
use super::dyadic::{ceil_bits, truncate_bits, DyadicMat};
use super::exact::upper_f64;

/// One LMI `-(A^T P + P A + s P) - t I >= 0`, with `A` exact and `s` a rational upper bound
/// (applied to `P >= I`, a larger `s` only makes the inequality stronger).
pub(crate) struct Ineq {
    pub a: Mat<f64>,
    pub s: f64,
}

/// A rational (dyadic) upper bound of a shift `s`: `s` itself when it is exactly 0, else
/// [`super::exact::rational_upper`] rounded up to 24 significant bits (small integers for the exact check).
pub(crate) fn shift_upper(s: f64) -> f64 {
    if s == 0.0 {
        return 0.0;
    }
    let u = upper_f64(s).unwrap_or(f64::NAN);
    // to_f64 of a dyadic f64 is exact; ceil keeps it >= s
    ceil_bits(u, 24)
}

/// Rounds a symmetric matrix to the grid `2^(E - bits)`, `2^E` about its largest entry
/// (`bits >= 53`: unchanged). Exact operations only (power-of-two scaling and `round`).
pub(crate) fn round_grid(m: &Mat<f64>, bits: i32) -> Mat<f64> {
    let n = m.nrows();
    let big = max_abs(m);
    if bits >= 53 || !(big.is_finite() && big > 0.0) {
        return m.clone();
    }
    let e = big.log2().ceil() as i32 - bits;
    let unit = 2f64.powi(e);
    let mut out = Mat::zeros(n, n);
    for i in 0..n {
        for j in i..n {
            let v = (0.5 * (m[(i, j)] + m[(j, i)]) / unit).round() * unit;
            out[(i, j)] = v;
            out[(j, i)] = v;
        }
    }
    out
}

/// The inequalities in balanced coordinates, exact, ready for the re-check.
pub(crate) struct Balanced {
    pub n: usize,
    /// `D = diag(2^k_i)`.
    pub k: Vec<i32>,
    /// `D^2`, exact.
    pub d2: DyadicMat,
    /// `(A_b, A_b exact, s rounded up)` per inequality.
    pub ab: Vec<(Mat<f64>, DyadicMat, f64)>,
}

impl Balanced {
    /// Balances on the first matrix (the others are the same matrix or differ by multiples of
    /// `I`, which commute with `D`). `None` for non-finite data.
    pub(crate) fn new(ineqs: &[Ineq], n: usize) -> Option<Self> {
        let k = balance::balance(&ineqs[0].a);
        Self::with_scaling(ineqs, n, k)
    }

    fn with_scaling(ineqs: &[Ineq], n: usize, k: Vec<i32>) -> Option<Self> {
        let d2: Vec<f64> = k.iter().map(|&ki| 2f64.powi(2 * ki)).collect();
        let d2 = DyadicMat::diag(&d2)?;
        let mut ab = Vec::with_capacity(ineqs.len());
        for q in ineqs {
            let b = balance::apply(&q.a, &k);
            let bx = DyadicMat::from_f64(&b)?;
            let s = shift_upper(q.s);
            if !s.is_finite() {
                return None;
            }
            ab.push((b, bx, s));
        }
        Some(Self { n, k, d2, ab })
    }

    /// `P = D^{-1} P_b D^{-1}` (exact).
    pub(crate) fn unmap(&self, pb: &Mat<f64>) -> Mat<f64> {
        balance::unmap(pb, &self.k)
    }

    /// `P_b = D P D` (exact).
    pub(crate) fn map(&self, p: &Mat<f64>) -> Mat<f64> {
        let neg: Vec<i32> = self.k.iter().map(|x| -x).collect();
        balance::unmap(p, &neg)
    }
}

/// Why an exact re-check failed.
#[derive(Debug, PartialEq)]
pub(crate) enum Reject {
    /// `P - I` is not positive definite.
    BelowIdentity,
    /// One of the inequalities fails (or the data is not finite).
    Inequality,
}

/// Exact check, in balanced coordinates, of `P - I > 0` (`P_b - D^2 > 0`) and of
/// `-(A_i^T P + P A_i + s_i P) - t I > 0` (`M_b - t D^2 > 0`, `M_b` the balanced left-hand
/// side) for each inequality, returning the largest `t >= 0` among a few candidates that passes
/// for all.
pub(crate) fn verify_balanced(pb: &Mat<f64>, bal: &Balanced) -> Result<f64, Reject> {
    let pd = DyadicMat::from_f64(pb).ok_or(Reject::Inequality)?;
    let above = pd.add_scaled(-1.0, &bal.d2).ok_or(Reject::Inequality)?;
    if !above.is_positive_definite() {
        return Err(Reject::BelowIdentity);
    }
    let mut best = f64::INFINITY;
    for (_, abx, s) in &bal.ab {
        let y = pd.mul(abx);
        let m = y
            .transpose()
            .add_scaled(1.0, &y)
            .and_then(|m| m.add_scaled(*s, &pd))
            .and_then(|m| m.scale(-1.0))
            .ok_or(Reject::Inequality)?;
        // float margin in original coordinates: D^{-1} M_b D^{-1}
        let mo = bal.unmap(&m.to_f64());
        let lam = min_eig(&mo);
        let mut cands: Vec<f64> = if lam.is_finite() && lam > 0.0 {
            [1.0 - 1e-9, 1.0 - 1e-6, 1.0 - 1e-3, 0.5, 0.1, 1e-3]
                .iter()
                .map(|f| truncate_bits(lam * f, 24))
                .collect()
        } else {
            Vec::new()
        };
        cands.push(0.0);
        let mut ok = None;
        for t in cands {
            let shifted = m.add_scaled(-t, &bal.d2).ok_or(Reject::Inequality)?;
            if shifted.is_positive_definite() {
                ok = Some(t);
                break;
            }
        }
        let t = ok.ok_or(Reject::Inequality)?;
        best = best.min(t);
    }
    Ok(best)
}

/// `lambda_min(P)` for `P = D^{-1} P_b D^{-1}`, as `1 / lambda_max(D P_b^{-1} D)` (accurate
/// even when `P` is badly scaled).
fn min_eig_original(pb: &Mat<f64>, bal: &Balanced) -> f64 {
    let Some(l) = cholesky(pb) else {
        return f64::NAN;
    };
    let inv = spd_inverse(&l);
    1.0 / max_eig(&bal.map(&inv))
}

/// Rounds a floating-point `P_b` (coarse grid first, finer when the exact check fails),
/// scales it by a power of two so that `P >= I` with room, and verifies it exactly. Returns
/// `(P_b, margin)` of the first that passes, or the last tried `P_b` and the failure.
pub(crate) fn finish(pb: &Mat<f64>, bal: &Balanced) -> (Mat<f64>, Result<f64, Reject>) {
    let mut last = (pb.clone(), Err(Reject::Inequality));
    for bits in [26, 40, 53] {
        let mut q = round_grid(pb, bits);
        let lam = min_eig_original(&q, bal);
        if lam.is_finite() && lam > 0.0 {
            let e = (2.0 / lam).log2().ceil() as i32;
            let f = 2f64.powi(e.clamp(-1000, 1000));
            scale_in_place(&mut q, f);
        }
        let mut res = Err(Reject::Inequality);
        for _ in 0..3 {
            res = verify_balanced(&q, bal);
            match res {
                Ok(_) => return (q, res),
                // P - I failed only because the float eigenvalue was off: double and retry
                Err(Reject::BelowIdentity) => scale_in_place(&mut q, 2.0),
                Err(Reject::Inequality) => break,
            }
        }
        last = (q, res);
    }
    last
}

#[cfg_attr(not(feature = "internals"), allow(dead_code))] // used by tests and `internals` users
/// Re-checks a reported `P` (original coordinates) exactly against the inequalities.
pub(crate) fn verify_reported(p: &[Vec<f64>], ineqs: &[Ineq]) -> Option<f64> {
    let pf = from_rows(p)?;
    let n = pf.nrows();
    if !all_finite(&pf) {
        return None;
    }
    let bal = Balanced::new(ineqs, n)?;
    // P_b = D P D is exact (powers of two), and the balanced check is congruent to the
    // original one.
    let pb = bal.map(&pf);
    if bal.unmap(&pb) != pf {
        return None;
    }
    verify_balanced(&pb, &bal).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shift_upper_is_above_and_short() {
        for s in [
            0.3,
            2.0 * std::f64::consts::E / (1.0 + std::f64::consts::E),
            1e-7,
        ] {
            let u = shift_upper(s);
            assert!(u > s && u < s * (1.0 + 1e-6));
            assert!(super::super::dyadic::decode(u).unwrap().0.unsigned_abs() < 1 << 24);
        }
        assert_eq!(shift_upper(0.0), 0.0);
    }
}
