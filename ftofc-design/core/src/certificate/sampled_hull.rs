//! The polytope that provably contains the observer's gain schedule (docs/MATH.md section 12).
//!
//! During the transient the gains are the polynomials `g_i(x)` (the `f64` coefficients the
//! document and the firmware carry, taken as exact rationals) at `x = 1/mu_1` in
//! `(x_sat, 1]`, `x_sat = 2/(1+e)`; after it, `g = L`. On a subinterval `[a, b]`, with
//! `x = a + (b - a) u`, the vector polynomial `g(x(u))` of degree `d` equals
//! `sum_j beta_j B_{j,d}(u)` with the Bernstein basis `B_{j,d} >= 0`, `sum_j B_{j,d} = 1` on
//! `[0, 1]`: the curve lies in the convex hull of the control points `beta_j`. The vertices
//! here are those control points, exactly, on `pieces` equal subintervals of
//! `[x_lo, 1]` (`x_lo` a dyadic rational below `x_sat`, so the enclosure covers a slightly longer
//! curve), plus `L`.

use crate::gains::binom;
use crate::rational::{q_int, to_f64, Q};
use num_bigint::BigInt;
use num_traits::{One, Zero};

/// A dyadic rational `x_lo <= 2/(1+e)`: `2/(1+e)` rounded down to a multiple of `2^-20`
/// (then one more unit down, far more than the `f64` error of `2/(1+e)`).
pub(crate) fn x_lower() -> Q {
    let e = std::f64::consts::E;
    let units = (2.0 / (1.0 + e) * 1048576.0).floor() as i64 - 1;
    Q::new(BigInt::from(units), BigInt::from(1 << 20))
}

/// Which part of the gain schedule the enclosure covers (docs/MATH.md sections 12 and 14).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Span {
    /// `x in [x_lo, 1]` and `L` (the saturated profile).
    Saturated,
    /// As [`Span::Saturated`], for the fixed profile's constant polynomials `g = L`: every
    /// vertex is `L`.
    Fixed,
    /// `x in [0, 1]`, no `L` (the unbounded profile: `x = 1/mu_1 -> 0`, `L` is never used).
    Unbounded,
}

impl Span {
    /// The lower end of the `x` interval (dyadic).
    fn lower(self) -> Q {
        match self {
            Span::Saturated | Span::Fixed => x_lower(),
            Span::Unbounded => Q::zero(),
        }
    }

    /// The enclosure as the detail text names it.
    pub(crate) fn text(self) -> &'static str {
        match self {
            Span::Saturated => "[x_sat, 1], and L",
            Span::Fixed => "the constants g = L, and L: profile fixed",
            Span::Unbounded => "[0, 1]: profile unbounded",
        }
    }
}

/// One vertex of the enclosure: a gain vector, exactly and as the nearest `f64`s.
#[derive(Clone, Debug)]
pub(crate) struct Vertex {
    pub exact: Vec<Q>,
    pub approx: Vec<f64>,
}

impl Vertex {
    fn new(exact: Vec<Q>) -> Self {
        let approx = exact.iter().map(to_f64).collect();
        Self { exact, approx }
    }
}

/// Coefficients `c'_k` of `q(u) = p(a + h u)` for `p(x) = sum_j c_j x^j` (exact).
fn shifted(c: &[Q], a: &Q, h: &Q) -> Vec<Q> {
    let d = c.len();
    let mut out = vec![Q::zero(); d];
    for (j, cj) in c.iter().enumerate() {
        // (a + h u)^j = sum_k C(j, k) a^{j-k} h^k u^k
        for (k, slot) in out.iter_mut().enumerate().take(j + 1) {
            let term = cj
                * q_int(binom(j, k))
                * num_traits::pow(a.clone(), j - k)
                * num_traits::pow(h.clone(), k);
            *slot += term;
        }
    }
    out
}

/// Bernstein coefficients of degree `d` on `[0, 1]` of `q(u) = sum_k c_k u^k` (`c.len() <= d + 1`):
/// `beta_j = sum_{k <= j} C(j, k) / C(d, k) c_k`.
fn bernstein(c: &[Q], d: usize) -> Vec<Q> {
    (0..=d)
        .map(|j| {
            let mut s = Q::zero();
            for (k, ck) in c.iter().enumerate().take(j + 1) {
                s += ck * Q::new(BigInt::from(binom(j, k)), BigInt::from(binom(d, k)));
            }
            s
        })
        .collect()
}

/// The vertices: the Bernstein control points of the gain curve on `pieces` equal
/// subintervals of `[span.lower(), 1]`, then `L` last ([`Span::Saturated`] only). `None` for
/// non-finite coefficients or no pieces.
pub(crate) fn gain_vertices(
    span: Span,
    coeffs: &[Vec<f64>],
    l: &[f64],
    pieces: usize,
) -> Option<Vec<Vertex>> {
    let exact: Vec<Vec<Q>> = coeffs
        .iter()
        .map(|c| {
            c.iter()
                .map(|v| Q::from_float(*v))
                .collect::<Option<Vec<_>>>()
        })
        .collect::<Option<_>>()?;
    let lq: Vec<Q> = l.iter().map(|v| Q::from_float(*v)).collect::<Option<_>>()?;
    if pieces == 0 || exact.len() != l.len() {
        return None;
    }
    let d = exact.iter().map(|c| c.len().saturating_sub(1)).max()?;
    let lo = span.lower();
    let h = (Q::one() - &lo) / q_int(pieces as i64);
    let mut out = Vec::with_capacity(pieces * (d + 1) + 1);
    for s in 0..pieces {
        let a = &lo + &h * q_int(s as i64);
        let cps: Vec<Vec<Q>> = exact
            .iter()
            .map(|c| bernstein(&shifted(c, &a, &h), d))
            .collect();
        for j in 0..=d {
            out.push(Vertex::new(cps.iter().map(|b| b[j].clone()).collect()));
        }
    }
    if span != Span::Unbounded {
        out.push(Vertex::new(lq));
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gains::horner;

    #[test]
    fn x_lower_is_below_x_sat() {
        let x = to_f64(&x_lower());
        let xs = 2.0 / (1.0 + std::f64::consts::E);
        assert!(x < xs && xs - x < 3e-6, "{x} {xs}");
    }

    /// Bernstein coefficients reproduce the polynomial: sum_j beta_j B_j(u) = p(a + h u), and
    /// the end control points are the end values.
    #[test]
    fn bernstein_reproduces_the_polynomial() {
        let c = [1.5, -2.0, 0.25, 3.0];
        let cq: Vec<Q> = c.iter().map(|v| Q::from_float(*v).unwrap()).collect();
        let (a, h) = (0.5, 0.25);
        let b = bernstein(
            &shifted(&cq, &Q::from_float(a).unwrap(), &Q::from_float(h).unwrap()),
            4,
        );
        for u in [0.0f64, 0.3, 0.7, 1.0] {
            let val: f64 = (0..=4)
                .map(|j| {
                    to_f64(&b[j])
                        * binom(4, j) as f64
                        * u.powi(j as i32)
                        * (1.0 - u).powi(4 - j as i32)
                })
                .sum();
            assert!((val - horner(&c, a + h * u)).abs() < 1e-12, "{u}");
        }
        assert!((to_f64(&b[0]) - horner(&c, a)).abs() < 1e-15);
        assert!((to_f64(&b[4]) - horner(&c, a + h)).abs() < 1e-12);
    }

    #[test]
    fn vertices_count_and_end_points() {
        let coeffs = vec![vec![10.8, -0.9], vec![37.88, -6.66, 0.36]];
        let v = gain_vertices(Span::Saturated, &coeffs, &[9.0, 26.0], 3).unwrap();
        assert_eq!(v.len(), 3 * 3 + 1);
        assert_eq!(v[v.len() - 1].approx, vec![9.0, 26.0]);
        // the last control point of the last piece is g(1)
        let g1 = &v[v.len() - 2].approx;
        assert!((g1[0] - 9.9).abs() < 1e-12 && (g1[1] - 31.58).abs() < 1e-12);
    }
}
