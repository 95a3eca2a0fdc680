//! Exact re-check of a sampled observer certificate (docs/MATH.md section 12): for a dyadic
//! `P` (any `f64` matrix), a dyadic `r` and every vertex gain vector `g_v` (exact rationals),
//! decide `P - I > 0` and `r^2 P - A_v^T P A_v > 0`, `A_v = I + dt (A - g_v c^T)`, in exact
//! arithmetic. With `D_v` the common denominator of `g_v`, `H_v = D_v A_v` has dyadic entries
//! (`dt` is an `f64`), and the inequality is checked as `D_v^2 r^2 P - H_v^T P H_v > 0` on
//! integer matrices with one power-of-two factor ([`super::dyadic`]). A faster sufficient test
//! on rounded vertices ([`super::sampled_rounded`]) goes first; this one decides where it does
//! not prove.

use super::dyadic::{decode, DyadicMat};
use super::sampled_hull::Vertex;
use super::sampled_rounded::{balanced_p, rate_for, FastTest, Rounded};
use crate::rational::Q;
use faer::Mat;
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Zero};

/// One vertex scaled for the exact check: `H_v = D_v A_v` (dyadic) and `D_v^2`.
pub(crate) struct ScaledVertex {
    h: DyadicMat,
    d2: BigInt,
}

/// `D_v A_v` as an exact dyadic matrix and `D_v` (the least common denominator of `g_v`),
/// in integer arithmetic only: with `dt = m 2^e` and `D_v g_i = N_i` (integers), the entries
/// are `D_v` on the diagonal, `m D_v 2^e` above it and `-m N_i 2^e` in the first column.
pub(crate) fn scaled_vertex(g: &[Q], dt: f64) -> Option<ScaledVertex> {
    let n = g.len();
    let (m, e) = decode(dt)?;
    let den = g.iter().fold(BigInt::one(), |acc, x| acc.lcm(x.denom()));
    let m = BigInt::from(m);
    // common exponent min(e, 0): an integer x is x 2^{-e0} 2^{e0}
    let e0 = e.min(0);
    let up = |x: &BigInt, ex: i64| -> BigInt { x << ((ex - e0) as usize) };
    let mut parts = Vec::with_capacity(n * n);
    for (i, gi) in g.iter().enumerate() {
        let ni = gi.numer() * (&den / gi.denom());
        for j in 0..n {
            let mut v = BigInt::zero();
            if i == j {
                v += up(&den, 0);
            }
            if j == i + 1 {
                v += up(&(&m * &den), e);
            }
            if j == 0 {
                v -= up(&(&m * &ni), e);
            }
            parts.push((v, e0));
        }
    }
    Some(ScaledVertex {
        h: DyadicMat::from_parts(n, parts),
        d2: &den * &den,
    })
}

/// `P - I > 0` exactly.
pub(crate) fn above_identity(p: &Mat<f64>) -> bool {
    let n = p.nrows();
    let Some(pd) = DyadicMat::from_f64(p) else {
        return false;
    };
    let Some(id) = DyadicMat::diag(&vec![1.0; n]) else {
        return false;
    };
    pd.add_scaled(-1.0, &id)
        .is_some_and(|m| m.is_positive_definite())
}

/// `kappa P - Q > 0` exactly (`kappa` a positive `f64`): `e^T Q e < kappa e^T P e` for every
/// `e != 0`, the switch of a two-phase certificate.
pub(crate) fn dominates(p: &Mat<f64>, q: &Mat<f64>, kappa: f64) -> bool {
    if !(kappa > 0.0 && kappa.is_finite()) {
        return false;
    }
    let (Some(pd), Some(qd)) = (DyadicMat::from_f64(p), DyadicMat::from_f64(q)) else {
        return false;
    };
    pd.scale(kappa)
        .and_then(|m| m.add_scaled(-1.0, &qd))
        .is_some_and(|m| m.is_positive_definite())
}

/// `P` and `r^2 P` as exact dyadic matrices: the part of the slow test that does not depend on
/// the vertex.
struct SlowP {
    pd: DyadicMat,
    rr: DyadicMat,
}

impl SlowP {
    fn new(p: &Mat<f64>, r: f64) -> Option<SlowP> {
        let pd = DyadicMat::from_f64(p)?;
        if decode(r).is_none() || r <= 0.0 {
            return None;
        }
        let rr = pd.scale(r).and_then(|m| m.scale(r))?;
        Some(SlowP { pd, rr })
    }

    /// `D_v^2 r^2 P - H_v^T P H_v > 0` exactly.
    fn contracts(&self, v: &ScaledVertex) -> bool {
        if v.h.n != self.pd.n {
            return false;
        }
        let lhs = DyadicMat {
            n: self.rr.n,
            m: self.rr.m.iter().map(|x| x * &v.d2).collect(),
            e: self.rr.e,
        };
        let hph = v.h.transpose().mul(&self.pd.mul(&v.h));
        lhs.add_scaled(-1.0, &hph)
            .is_some_and(|m| m.is_positive_definite())
    }
}

/// `r^2 P - A_v^T P A_v > 0` exactly at one vertex scaled by [`scaled_vertex`] at the step
/// (the slow, deciding test alone: the reference the tests compare the combined one with).
#[cfg(test)]
pub(crate) fn contracts_slow(p: &Mat<f64>, r: f64, v: &ScaledVertex) -> bool {
    SlowP::new(p, r).is_some_and(|s| s.contracts(v))
}

/// `r^2 P - A_v^T P A_v > 0` exactly at every vertex (`r`, `dt` and `P` as given, exact), for
/// `P >= I` exactly (the callers' precondition: [`above_identity`] or
/// [`scale_above_identity`]); each vertex with its rounded form for the fast test (`k` the
/// balancing exponents it was rounded with), the slow test where that does not prove: the
/// decision is the slow test's, only faster.
/// The vertices are taken in the order given (put the likely failures first: the decision is
/// the same in any order, a failure is found sooner).
pub(crate) fn contracts_on<'a>(
    p: &Mat<f64>,
    (r, dt): (f64, f64),
    k: &[i32],
    vertices: impl IntoIterator<Item = (&'a Vertex, Option<&'a Rounded>)>,
) -> bool {
    if decode(r).is_none() || r <= 0.0 {
        return false;
    }
    debug_assert!(above_identity(p), "contracts_on needs P >= I");
    let pb = balanced_p(p, k);
    let mut fast_test = match (&pb, rate_for(r, dt)) {
        (Some(pb), Some(b)) => Some(FastTest::new(pb, b, dt)),
        _ => None,
    };
    // the slow test's vertex-independent part, built at its first use
    let mut slow: Option<Option<SlowP>> = None;
    for (v, rounded) in vertices {
        let fast = match (&mut fast_test, rounded) {
            (Some(t), Some(rv)) => t.contracts(rv),
            _ => false,
        };
        if !fast {
            let s = slow.get_or_insert_with(|| SlowP::new(p, r));
            let proven = s
                .as_ref()
                .is_some_and(|s| scaled_vertex(&v.exact, dt).is_some_and(|sv| s.contracts(&sv)));
            if !proven {
                return false;
            }
        }
    }
    true
}

/// The smallest power-of-two multiple of `P` (from `2^-60` up) that is exactly above `I`,
/// starting at the estimate `lambda_min(P)`; `None` when none is found in 120 doublings.
pub(crate) fn scale_above_identity(p: &Mat<f64>, lambda_min: f64) -> Option<Mat<f64>> {
    let mut e = if lambda_min.is_finite() && lambda_min > 0.0 {
        (1.5 / lambda_min).log2().ceil() as i32
    } else {
        0
    };
    e = e.clamp(-900, 900);
    for e in e..e + 120 {
        let f = 2f64.powi(e);
        let q = Mat::from_fn(p.nrows(), p.ncols(), |i, j| p[(i, j)] * f);
        // exact scaling only (no overflow, no subnormal rounding): the inequality is homogeneous
        let exact = (0..p.nrows()).all(|i| (0..p.ncols()).all(|j| q[(i, j)] / f == p[(i, j)]));
        if exact && q.nrows() > 0 && above_identity(&q) {
            return Some(q);
        }
    }
    None
}

/// An `f64` `r >= sqrt(1 - 2 dt beta)` (a few ulps above the rounded square root).
pub(crate) fn r_upper(dt: f64, beta: f64) -> f64 {
    let r2 = 1.0 - 2.0 * dt * beta;
    if r2.is_nan() || r2 <= 0.0 {
        return f64::NAN;
    }
    let r = r2.sqrt();
    r + 4.0 * f64::EPSILON * r
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vertex(g: &[f64]) -> Vertex {
        Vertex {
            exact: g.iter().map(|v| Q::from_float(*v).unwrap()).collect(),
            approx: g.to_vec(),
        }
    }

    /// n = 1: A_d = 1 - dt g, so with P = 2 the contraction is r > |1 - dt g|, exactly.
    #[test]
    fn scalar_contraction_is_decided_exactly() {
        let p = Mat::from_fn(1, 1, |_, _| 2.0);
        let v = [vertex(&[3.0])];
        // the combined test (fast, then slow) and the slow one alone agree
        let on = |r: f64, v: &[Vertex], dt: f64| {
            let rounded = super::super::sampled_rounded::round_vertices(v, &[0]);
            let both = contracts_on(
                &p,
                (r, dt),
                &[0],
                v.iter().zip(rounded.iter().map(Option::as_ref)),
            );
            let slow = v
                .iter()
                .all(|x| contracts_slow(&p, r, &scaled_vertex(&x.exact, dt).unwrap()));
            assert_eq!(both, slow, "r = {r}");
            both
        };
        // |1 - 0.25 * 3| = 0.25
        assert!(on(0.25 + 1e-12, &v, 0.25));
        assert!(!on(0.25, &v, 0.25));
        assert!(above_identity(&p));
        assert!(!above_identity(&Mat::from_fn(1, 1, |_, _| 1.0)));
        // a rational vertex g = 1/3: 1 - dt/3 with dt = 0.75 is exactly 0.75
        let third = Vertex {
            exact: vec![Q::new(BigInt::from(1), BigInt::from(3))],
            approx: vec![1.0 / 3.0],
        };
        assert!(on(0.75 + 1e-12, std::slice::from_ref(&third), 0.75));
        assert!(!on(0.75, &[third], 0.75));
    }

    #[test]
    fn r_upper_is_above() {
        let r = r_upper(1e-4, 0.5);
        assert!(r * r >= 1.0 - 1e-4 && r < 1.0);
        assert!(r_upper(1.0, 1.0).is_nan());
    }
}
