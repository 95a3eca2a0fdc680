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

use super::dyadic::decode;
use super::wide::Wide;
use crate::gains::binom;
use crate::rational::{to_f64, Q};
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, ToPrimitive, Zero};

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
    /// The fixed profile: `g = L` at every time, so the enclosure is the single vertex `L`.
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

    /// The enclosure as the detail text names it: `vertices` vertices from `pieces`
    /// subintervals.
    pub(crate) fn text(self, pieces: usize, vertices: usize) -> String {
        match self {
            Span::Saturated => {
                format!("{vertices} vertices ({pieces} Bernstein pieces of [x_sat, 1], and L)")
            }
            Span::Fixed => "the single vertex L (profile fixed: g = L at every time)".into(),
            Span::Unbounded => {
                format!(
                    "{vertices} vertices ({pieces} Bernstein pieces of [0, 1]: profile unbounded)"
                )
            }
        }
    }

    /// The subinterval counts tried, coarse first (one for [`Span::Fixed`], whose enclosure
    /// does not depend on them).
    pub(crate) fn pieces(self, tried: &'static [usize]) -> &'static [usize] {
        match self {
            Span::Fixed => &tried[..1],
            Span::Saturated | Span::Unbounded => tried,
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

/// `c_j = m_j 2^e` exactly: integer mantissas over one common exponent (every `f64` is a
/// dyadic rational); `None` for a non-finite entry.
fn dyadic_coeffs(c: &[f64]) -> Option<(Vec<BigInt>, i64)> {
    let parts: Vec<(i64, i64)> = c.iter().map(|v| decode(*v)).collect::<Option<_>>()?;
    let e = parts
        .iter()
        .filter(|(m, _)| *m != 0)
        .map(|(_, e)| *e)
        .min()
        .unwrap_or(0);
    let m = parts
        .iter()
        .map(|(m, ei)| {
            if *m == 0 {
                BigInt::zero()
            } else {
                BigInt::from(*m) << ((ei - e) as usize)
            }
        })
        .collect();
    Some((m, e))
}

/// The subinterval `[a, a + h]` as integers over one denominator: `a = num / den`,
/// `h = step / den`.
struct Piece<'a> {
    num: &'a BigInt,
    step: &'a BigInt,
    den: &'a BigInt,
}

/// The Bernstein control points of degree `d` on one subinterval of `p(x) = sum_j m_j 2^e x^j`,
/// exactly, in integer arithmetic: with `x = (A + H u) / D`, `D^deg q(u) = 2^e sum_k N_k u^k`,
/// `N_k = sum_{j >= k} m_j C(j, k) A^{j-k} H^k D^{deg-j}` (integers), and
/// `beta_i = sum_{k <= i} C(i, k) / C(d, k) c'_k` over the common denominator
/// `lcm_k C(d, k)`; one reduction per control point.
fn control_points(m: &[BigInt], e: i64, piece: &Piece<'_>, d: usize, lcm: &BigInt) -> Vec<Q> {
    let Some(deg) = m.len().checked_sub(1) else {
        return vec![Q::zero(); d + 1];
    };
    let powers = |x: &BigInt| {
        let mut v = vec![BigInt::one()];
        for k in 0..deg {
            let next = &v[k] * x;
            v.push(next);
        }
        v
    };
    let (pa, ph, pd) = (powers(piece.num), powers(piece.step), powers(piece.den));
    let n: Vec<BigInt> = (0..=deg)
        .map(|k| {
            (k..=deg)
                .map(|j| &m[j] * binom(j, k) * &pa[j - k] * &ph[k] * &pd[deg - j])
                .sum()
        })
        .collect();
    let weights: Vec<BigInt> = (0..=deg).map(|k| lcm / binom(d, k)).collect();
    let (up, down) = (e.max(0) as usize, (-e).max(0) as usize);
    let den = (&pd[deg] * lcm) << down;
    let twos = den.trailing_zeros().unwrap_or(0);
    let odd = (&den >> twos).to_u64();
    (0..=d)
        .map(|i| {
            let num: BigInt = (0..=deg.min(i))
                .map(|k| &n[k] * &weights[k] * binom(i, k))
                .sum();
            lowest_terms(num << up, &den, twos, odd)
        })
        .collect()
}

/// [`control_points`] in fixed-width integers ([`Wide`], no allocation per operation): the
/// same integers, so the same control points. `None` when a number does not fit (or the
/// denominator's odd part or a weight does not fit a machine word); the `BigInt` form
/// decides then.
fn control_points_wide(
    m: &[BigInt],
    e: i64,
    piece: &Piece<'_>,
    d: usize,
    lcm: u64,
) -> Option<Vec<Q>> {
    let deg = m.len().checked_sub(1)?;
    let mw: Vec<Wide> = m.iter().map(Wide::from_big).collect::<Option<_>>()?;
    let powers = |x: &BigInt| -> Option<Vec<Wide>> {
        let x = Wide::from_big(x)?;
        let mut v = vec![Wide::from_i64(1)];
        for k in 0..deg {
            let next = v[k].mul(&x)?;
            v.push(next);
        }
        Some(v)
    };
    let (pa, ph, pd) = (powers(piece.num)?, powers(piece.step)?, powers(piece.den)?);
    let mut n = Vec::with_capacity(deg + 1);
    for k in 0..=deg {
        let mut acc = Wide::ZERO;
        for j in k..=deg {
            let t = mw[j].mul(&pa[j - k])?.mul(&ph[k])?.mul(&pd[deg - j])?;
            acc.add_scaled(&t, binom(j, k), 0)?;
        }
        n.push(acc);
    }
    let (up, down) = (
        u32::try_from(e.max(0)).ok()?,
        u32::try_from((-e).max(0)).ok()?,
    );
    let mut den = Wide::ZERO;
    den.add_scaled(&pd[deg], i64::try_from(lcm).ok()?, down)?;
    let twos = den.trailing_zeros();
    let odd = den.shr(twos).magnitude_u64()?;
    (0..=d)
        .map(|i| {
            let mut num = Wide::ZERO;
            for (k, nk) in n.iter().enumerate().take(deg.min(i) + 1) {
                let w = i64::try_from(lcm / binom(d, k) as u64).ok()?;
                num.add_scaled(nk, w.checked_mul(binom(i, k))?, up)?;
            }
            if num.is_zero() {
                return Some(Q::zero());
            }
            // lowest terms as `lowest_terms` forms them: the gcd is 2^shift gcd(num mod odd, odd)
            let shift = num.trailing_zeros().min(twos);
            let g = num.div_rem_u64(odd).1.gcd(&odd);
            let (numer, denom) = (
                num.shr(shift).div_rem_u64(g).0,
                den.shr(shift).div_rem_u64(g).0,
            );
            Some(Q::new_raw(numer.to_big(), denom.to_big()))
        })
        .collect()
}

/// `num / den` in lowest terms, the same numerator and denominator as `Q::new` gives, but
/// without a big-integer gcd when `den > 0` is `2^twos odd` with an odd part `odd` that fits a
/// `u64` (the pieces' denominators are powers of two times `lcm_k C(d, k)`): the gcd is then
/// `2^min(twos, tz(num)) gcd(num mod odd, odd)`.
fn lowest_terms(num: BigInt, den: &BigInt, twos: u64, odd: Option<u64>) -> Q {
    let Some(odd) = odd.filter(|_| den.is_positive()) else {
        return Q::new(num, den.clone());
    };
    if num.is_zero() {
        return Q::zero();
    }
    let shift = num.trailing_zeros().unwrap_or(0).min(twos);
    let rem = (num.magnitude() % odd).to_u64().unwrap_or(0);
    let g = rem.gcd(&odd);
    // the low `shift` bits are zero, so the shifts are exact (also for a negative `num`)
    Q::new_raw((num >> shift) / g, (den >> shift) / g)
}

/// The vertices: the Bernstein control points of the gain curve on `pieces` equal
/// subintervals of `[span.lower(), 1]` (`pieces d + 1` points for degree `d`: adjacent pieces
/// share their end point, `g` at the break, listed once; point `j` of piece `s` is vertex
/// `s d + j`), then `L` last (not for [`Span::Unbounded`]); for
/// [`Span::Fixed`] `L` alone (the gains are `L` at every time, so every control point would be
/// `L`: the same polytope, one vertex). `None` for non-finite coefficients or no pieces.
pub(crate) fn gain_vertices(
    span: Span,
    coeffs: &[Vec<f64>],
    l: &[f64],
    pieces: usize,
) -> Option<Vec<Vertex>> {
    let ints: Vec<(Vec<BigInt>, i64)> = coeffs
        .iter()
        .map(|c| dyadic_coeffs(c))
        .collect::<Option<_>>()?;
    let lq: Vec<Q> = l.iter().map(|v| Q::from_float(*v)).collect::<Option<_>>()?;
    if pieces == 0 || ints.len() != l.len() {
        return None;
    }
    if span == Span::Fixed {
        return Some(vec![Vertex::new(lq)]);
    }
    let d = ints.iter().map(|c| c.0.len().saturating_sub(1)).max()?;
    let lcm = (0..=d).fold(BigInt::one(), |acc, k| acc.lcm(&BigInt::from(binom(d, k))));
    let lcm_word = lcm.to_u64();
    // span.lower() = u / 2^20 (x_lower() or 0); with den = 2^20 pieces:
    // a_s = (u pieces + s (2^20 - u)) / den
    let lo = span.lower();
    let (u, unit) = (
        lo.numer() * (BigInt::from(1 << 20) / lo.denom()),
        BigInt::from(1 << 20),
    );
    let pieces_int = BigInt::from(pieces);
    let step = &unit - &u;
    let den = &unit * &pieces_int;
    let mut out = Vec::with_capacity(pieces * d + 2);
    for s in 0..pieces {
        let num = &u * &pieces_int + &step * BigInt::from(s);
        let piece = Piece {
            num: &num,
            step: &step,
            den: &den,
        };
        let cps: Vec<Vec<Q>> = ints
            .iter()
            .map(|(m, e)| {
                lcm_word
                    .and_then(|w| control_points_wide(m, *e, &piece, d, w))
                    .unwrap_or_else(|| control_points(m, *e, &piece, d, &lcm))
            })
            .collect();
        // the first control point of a piece is the curve at its left end, the last control
        // point of the piece before (the same rational): listed once
        for j in usize::from(s > 0)..=d {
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
    use crate::rational::q_int;

    /// Coefficients `c'_k` of `q(u) = p(a + h u)` for `p(x) = sum_j c_j x^j` (exact rationals,
    /// the reference for the integer form).
    fn shifted(c: &[Q], a: &Q, h: &Q) -> Vec<Q> {
        let mut out = vec![Q::zero(); c.len()];
        for (j, cj) in c.iter().enumerate() {
            for (k, slot) in out.iter_mut().enumerate().take(j + 1) {
                *slot += cj
                    * q_int(binom(j, k))
                    * num_traits::pow(a.clone(), j - k)
                    * num_traits::pow(h.clone(), k);
            }
        }
        out
    }

    /// Bernstein coefficients of degree `d` on `[0, 1]` of `q(u) = sum_k c_k u^k`:
    /// `beta_j = sum_{k <= j} C(j, k) / C(d, k) c_k` (exact rationals).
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

    /// The gcd-free reduction gives `Q::new`'s numerator and denominator (signs, zero, common
    /// powers of two and odd factors, an odd part too large for the shortcut).
    #[test]
    fn lowest_terms_matches_ratio_new() {
        let dens = [
            BigInt::from(3 * 5 * 7 * 11) << 70,
            BigInt::from(1) << 90,
            BigInt::from(45045),
            (BigInt::from(u64::MAX) * 3u32) << 5,
        ];
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        for den in &dens {
            let twos = den.trailing_zeros().unwrap_or(0);
            let odd = (den >> twos).to_u64();
            for t in 0..300 {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let factor = [1u64, 3, 5, 7, 9, 15, 21, 33, 45045][t % 9];
                let mut num = (BigInt::from(seed >> 11) * factor) << (t % 97);
                if t % 2 == 1 {
                    num = -num;
                }
                if t % 50 == 0 {
                    num = BigInt::zero();
                }
                let got = lowest_terms(num.clone(), den, twos, odd);
                let want = Q::new(num, den.clone());
                assert_eq!((got.numer(), got.denom()), (want.numer(), want.denom()));
            }
        }
    }

    /// The integer-arithmetic vertices are exactly the rational-arithmetic control points
    /// (mixed degrees, a zero coefficient, tiny and huge coefficients, 3 and 4 pieces).
    #[test]
    fn integer_vertices_equal_rational_control_points() {
        let coeffs = vec![
            vec![10.8, -0.9],
            vec![37.88, 0.0, 0.36, -1e-9],
            vec![4.3056e7, -12.024, 1.368],
        ];
        let l = [9.0, 26.0, 24.0];
        for pieces in [3usize, 4] {
            let v = gain_vertices(Span::Saturated, &coeffs, &l, pieces).unwrap();
            let lo = x_lower();
            let h = (Q::one() - &lo) / q_int(pieces as i64);
            for s in 0..pieces {
                let a = &lo + &h * q_int(s as i64);
                for (i, c) in coeffs.iter().enumerate() {
                    let cq: Vec<Q> = c.iter().map(|x| Q::from_float(*x).unwrap()).collect();
                    let b = bernstein(&shifted(&cq, &a, &h), 3);
                    for (j, bj) in b.iter().enumerate() {
                        assert_eq!(&v[s * 3 + j].exact[i], bj, "piece {s} gain {i} point {j}");
                    }
                }
            }
            assert_eq!(v.len(), pieces * 3 + 2);
        }
    }

    /// The fixed-width form gives the same numerators and denominators as the `BigInt` form
    /// (degrees 1 to 9, coefficients spanning 1e-6 .. 1e6, every piece of 1, 4 and 16), and
    /// refuses what does not fit (a coefficient 2^-1000 next to 1 needs a 1000-bit shift).
    #[test]
    fn wide_control_points_equal_bigint() {
        let mut rng = crate::certificate::dense::test_rng(41);
        let mut next = || crate::certificate::dense::unit(rng());
        let mut checked = 0;
        for deg in 1..=9usize {
            let c: Vec<f64> = (0..=deg)
                .map(|_| (next() - 0.5) * 10f64.powi((next() * 12.0) as i32 - 6))
                .collect();
            let (m, e) = dyadic_coeffs(&c).unwrap();
            let d = deg + 1;
            let lcm = (0..=d).fold(BigInt::one(), |acc, k| acc.lcm(&BigInt::from(binom(d, k))));
            for pieces in [1usize, 4, 16] {
                let unit = BigInt::from(1 << 20);
                let u = x_lower().numer().clone();
                let step = &unit - &u;
                let den = &unit * BigInt::from(pieces);
                for s in 0..pieces {
                    let num = &u * BigInt::from(pieces) + &step * BigInt::from(s);
                    let piece = Piece {
                        num: &num,
                        step: &step,
                        den: &den,
                    };
                    let big = control_points(&m, e, &piece, d, &lcm);
                    let wide =
                        control_points_wide(&m, e, &piece, d, lcm.to_u64().unwrap()).expect("fits");
                    for (a, b) in big.iter().zip(&wide) {
                        assert_eq!((a.numer(), a.denom()), (b.numer(), b.denom()));
                    }
                    checked += big.len();
                }
            }
        }
        assert!(checked > 500);
        let (m, e) = dyadic_coeffs(&[1.0, 2f64.powi(-1000)]).unwrap();
        let (num, step, den) = (BigInt::from(1), BigInt::from(1), BigInt::from(2));
        let piece = Piece {
            num: &num,
            step: &step,
            den: &den,
        };
        assert!(control_points_wide(&m, e, &piece, 2, 2).is_none());
    }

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
        assert_eq!(v.len(), 3 * 2 + 2);
        assert_eq!(v[v.len() - 1].approx, vec![9.0, 26.0]);
        // the last control point of the last piece is g(1)
        let g1 = &v[v.len() - 2].approx;
        assert!((g1[0] - 9.9).abs() < 1e-12 && (g1[1] - 31.58).abs() < 1e-12);
    }
}
