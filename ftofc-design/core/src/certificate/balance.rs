//! Diagonal similarity scaling (balancing) by powers of two, so the SDP is solved in
//! coordinates where a companion matrix's coefficients no longer span many decades.
//!
//! `A_b = D^{-1} A D` with `D = diag(2^k_i)`; a certificate `P_b` for `A_b` maps back to
//! `P = D^{-1} P_b D^{-1}` for `A` (`A^T P + P A = D^{-1} (A_b^T P_b + P_b A_b) D^{-1}`). With
//! powers of two both maps are exact in floating point, so the exact re-check sees precisely
//! the transformed solver output.

use faer::Mat;

/// Balances a square matrix (Parlett-Reinsch iteration, 1-norms, radix 2).
/// Returns the exponents `k_i` of `D = diag(2^k_i)`.
///
/// ```
/// use ftofc_design_core::certificate::balance::{balance, apply};
/// // companion of (s + 100)^2: [[0, 1], [-10000, -200]]
/// let a = faer::mat![[0.0, 1.0], [-1.0e4, -200.0]];
/// let k = balance(&a);
/// let b = apply(&a, &k);
/// assert!((0..2).all(|i| (0..2).all(|j| b[(i, j)].abs() <= 256.0)));
/// ```
pub fn balance(a: &Mat<f64>) -> Vec<i32> {
    let n = a.nrows();
    let mut k = vec![0i32; n];
    let mut m = a.clone();
    for _sweep in 0..200 {
        let mut changed = false;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&j| j != i).map(|j| m[(j, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&j| j != i).map(|j| m[(i, j)].abs()).sum();
            if c == 0.0 || r == 0.0 || !c.is_finite() || !r.is_finite() {
                continue;
            }
            // find f = 2^e with c f^2 ~ r (column scaled by f, row by 1/f)
            let mut e = 0i32;
            let (mut cc, mut rr) = (c, r);
            while cc < rr / 2.0 && e < 60 {
                cc *= 2.0;
                rr /= 2.0;
                e += 1;
            }
            while cc > rr * 2.0 && e > -60 {
                cc /= 2.0;
                rr *= 2.0;
                e -= 1;
            }
            if e != 0 && (cc + rr) < 0.95 * (c + r) {
                let f = 2f64.powi(e);
                for j in 0..n {
                    m[(j, i)] *= f;
                    m[(i, j)] /= f;
                }
                k[i] += e;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    k
}

/// `D^{-1} A D` for `D = diag(2^k_i)` (exact).
pub fn apply(a: &Mat<f64>, k: &[i32]) -> Mat<f64> {
    let n = a.nrows();
    let mut m = a.clone();
    for i in 0..n {
        for j in 0..n {
            m[(i, j)] *= 2f64.powi(k[j] - k[i]);
        }
    }
    m
}

/// Maps a certificate for `D^{-1} A D` back: `D^{-1} P_b D^{-1}` (exact).
pub fn unmap(pb: &Mat<f64>, k: &[i32]) -> Mat<f64> {
    let n = pb.nrows();
    let mut m = pb.clone();
    for i in 0..n {
        for j in 0..n {
            m[(i, j)] *= 2f64.powi(-k[i] - k[j]);
        }
    }
    m
}
