//! The fast exact test of a sampled observer certificate at one vertex (docs/MATH.md section
//! 12, "Rounded vertices"): a *sufficient* condition for `r^2 P - A_v^T P A_v > 0`, decided in
//! exact arithmetic on short numbers. The vertex gains are exact rationals with long
//! denominators (hundreds of bits); here they are rounded to a dyadic grid, and the rounding is
//! paid for by a larger decay rate:
//!
//! with `F = A - g c^T`, `N(F, h, b) = -2 b P - (F^T P + P F) - h F^T P F` and
//! `rho = 1 - 2 dt b`, the identity `rho P - A_d^T P A_d = dt N(F, dt, b)` holds for
//! `A_d = I + dt F`; `N` decreases in `h` (`F^T P F >= 0`), so `N(F, dt_hat, b) > 0` with
//! `dt_hat >= dt` suffices; and for `g = g_hat + delta` with `w^2 >= delta^T P delta` and `P >= I`,
//! `N(F, h, b) >= N(F_hat, h, b + w + h w^2 / 2)` once the right side is positive definite.
//! Everything is evaluated in the balanced coordinates `D^{-1} F D`, `D P D`
//! (`D = diag(2^k_i)`, a congruence: same decision, far fewer bits).

use super::dyadic::{ceil_bits, decode, Dy};
use super::sampled_hull::Vertex;
use super::wide::{Wide, WideMat};
use crate::rational::Q;
use faer::Mat;
use num_bigint::BigInt;
use num_traits::Signed;

/// Significant bits of the grid the balanced gains are rounded to (relative to the largest).
const GRID_BITS: i32 = 48;
/// Significant bits of the bound `W`.
const SHORT_BITS: u32 = 12;
/// Significant bits of the decay rate the rounded vertex is checked at.
const RATE_BITS: u32 = 24;

/// One vertex rounded for the fast test: the balanced, rounded `F_hat_b = D^{-1} F_hat D`
/// and `u2 >= sum_i (h_i - h_hat_i)^2` (exact), `h = D^{-1} g 2^{k_1}` the balanced gains, for
/// the balancing exponents `k` (kept: a test with other exponents is refused).
pub(crate) struct Rounded {
    fb: WideMat,
    u2: Dy,
    k: Vec<i32>,
}

/// `x 2^s` exactly as an `f64`, or `None` when that would overflow or lose bits.
fn shifted(x: f64, s: i32) -> Option<f64> {
    let y = x * 2f64.powi(s);
    (y.is_finite() && y * 2f64.powi(-s) == x).then_some(y)
}

/// `|q - x| <= b` exactly for dyadic `x`, `b` (integer arithmetic, no gcd): with
/// `q = N / D`, `x = m_x 2^{e_x}`, `b = m_b 2^{e_b}` and `s = max(0, -min(e_x, e_b))`,
/// `|N 2^s - m_x D 2^{e_x + s}| <= m_b D 2^{e_b + s}`.
fn within(q: &Q, x: f64, b: f64) -> bool {
    let (Some((mx, ex)), Some((mb, eb))) = (decode(x), decode(b)) else {
        return false;
    };
    let s = (-ex.min(eb)).max(0);
    // fixed width first (no allocation); `BigInt` when a number does not fit
    within_wide(q, (mx, ex), (mb, eb), s).unwrap_or_else(|| within_big(q, (mx, ex), (mb, eb), s))
}

/// [`within`] in [`Wide`] integers, `None` when a number does not fit.
fn within_wide(q: &Q, (mx, ex): (i64, i64), (mb, eb): (i64, i64), s: i64) -> Option<bool> {
    let (n, d) = (Wide::from_big(q.numer())?, Wide::from_big(q.denom())?);
    let shift = |e: i64| u32::try_from(e + s).ok();
    let mut lhs = n.shl(shift(0)?)?;
    lhs.add_scaled(&d, -mx, shift(ex)?)?;
    let mut rhs = Wide::ZERO;
    rhs.add_scaled(&d, mb, shift(eb)?)?;
    Some(lhs.abs().cmp(&rhs) != std::cmp::Ordering::Greater)
}

/// [`within`] in `BigInt`s.
fn within_big(q: &Q, (mx, ex): (i64, i64), (mb, eb): (i64, i64), s: i64) -> bool {
    let (n, d) = (q.numer(), q.denom());
    let lhs = (n << s as usize) - ((BigInt::from(mx) * d) << (ex + s) as usize);
    lhs.abs() <= (BigInt::from(mb) * d) << (eb + s) as usize
}

/// Rounds one vertex (`None` when a value is not representable; the slow test decides then).
fn round_vertex(v: &Vertex, k: &[i32]) -> Option<Rounded> {
    let n = v.approx.len();
    if k.len() != n || n == 0 || v.exact.len() != n {
        return None;
    }
    let h: Vec<f64> = (0..n)
        .map(|i| shifted(v.approx[i], k[0] - k[i]))
        .collect::<Option<_>>()?;
    let big = h.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let ue = if big > 0.0 {
        big.log2().ceil() as i32 - GRID_BITS
    } else {
        -1000
    };
    let unit = 2f64.powi(ue);
    if decode(unit) != Some((1, i64::from(ue))) {
        return None;
    }
    let hh: Vec<f64> = h.iter().map(|x| (x / unit).round() * unit).collect();
    // |h_i - h_hat_i| <= 2 unit exactly, i.e. |g_i - g_hat_i| <= 2 unit 2^{k_i - k_1}
    let ok = (0..n).all(|i| {
        match (
            shifted(hh[i], k[i] - k[0]),
            shifted(2.0 * unit, k[i] - k[0]),
        ) {
            (Some(gh), Some(bound)) => within(&v.exact[i], gh, bound),
            _ => false,
        }
    });
    if !ok {
        return None;
    }
    let mut parts = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            parts.push(if j == 0 {
                decode(-hh[i])?
            } else if j == i + 1 {
                (1, i64::from(k[j] - k[i]))
            } else {
                (0, 0)
            });
        }
    }
    // sum_i (2 unit)^2 = 4 n unit^2, exactly
    Some(Rounded {
        fb: WideMat::from_dyadic(n, &parts)?,
        u2: Dy::new(BigInt::from(4 * n), 2 * i64::from(ue)),
        k: k.to_vec(),
    })
}

/// The vertices rounded for [`FastTest`] (independent of the step and of `P`).
pub(crate) fn round_vertices(vertices: &[Vertex], k: &[i32]) -> Vec<Option<Rounded>> {
    vertices.iter().map(|v| round_vertex(v, k)).collect()
}

/// `P` in balanced coordinates, `D P D` (exact), and `2^{-2 k_1} tr(D P D)`.
pub(crate) struct BalancedP {
    pb: WideMat,
    trace_scaled: Dy,
    k: Vec<i32>,
}

/// `D P D` for `P` (an exact `f64` matrix), `None` for a non-finite entry or one too long.
pub(crate) fn balanced_p(p: &Mat<f64>, k: &[i32]) -> Option<BalancedP> {
    let n = p.nrows();
    if k.len() != n || p.ncols() != n || n == 0 {
        return None;
    }
    let parts = (0..n * n)
        .map(|x| {
            let (i, j) = (x / n, x % n);
            decode(p[(i, j)]).map(|(m, e)| (m, e + (k[i] + k[j]) as i64))
        })
        .collect::<Option<Vec<_>>>()?;
    let trace_scaled = (0..n)
        .map(|i| Dy::new(BigInt::from(parts[i * n + i].0), parts[i * n + i].1))
        .fold(Dy::new(BigInt::from(0), 0), |a, b| a.add(&b))
        .mul(&Dy::new(BigInt::from(1), -2 * i64::from(k[0])));
    Some(BalancedP {
        pb: WideMat::from_dyadic(n, &parts)?,
        trace_scaled,
        k: k.to_vec(),
    })
}

/// [`FastTest::contracts`] at one vertex (the tests' entry point).
#[cfg(test)]
pub(crate) fn fast_contracts(pb: &BalancedP, v: &Rounded, beta: f64, dt: f64) -> bool {
    FastTest::new(pb, beta, dt).contracts(v)
}

/// The sufficient exact test of the module doc for one `P`, rate and step over many vertices.
/// The padded rate `b2 >= beta + W + dt W^2 / 2` depends on the vertex only through its
/// rounding bound `u2`, so it is computed once per distinct `u2` (vertices on the same grid
/// share it).
pub(crate) struct FastTest<'a> {
    pb: &'a BalancedP,
    beta: f64,
    dt: f64,
    rates: Vec<(Dy, Option<(i64, i64)>)>,
}

impl<'a> FastTest<'a> {
    /// The test of `pb` (`D P D`, `P >= I`) at rate `beta` and step `dt`.
    pub(crate) fn new(pb: &'a BalancedP, beta: f64, dt: f64) -> Self {
        Self {
            pb,
            beta,
            dt,
            rates: Vec::new(),
        }
    }

    /// `true` proves `rho P - A_d^T P A_d > 0` at the true vertex `v` for
    /// `rho = 1 - 2 dt beta`, where `P >= I` exactly (the caller's precondition) and `pb` is
    /// `D P D`; `false` means "not proven" only.
    pub(crate) fn contracts(&mut self, v: &Rounded) -> bool {
        let (beta, dt) = (self.beta, self.dt);
        if !(beta >= 0.0 && dt > 0.0) || self.pb.k != v.k {
            return false;
        }
        let rate = match self.rates.iter().find(|(u2, _)| *u2 == v.u2) {
            Some((_, rate)) => *rate,
            None => {
                let rate = padded_rate(self.pb, &v.u2, beta, dt);
                self.rates.push((v.u2.clone(), rate));
                rate
            }
        };
        let (Some((mb, eb)), Some((md, ed))) = (rate, decode(dt)) else {
            return false;
        };
        // N = -2 b2 P_b - (Y + Y^T) - dt F_b^T Y, Y = P_b F_b
        let pb = &self.pb.pb;
        let n = (|| {
            let y = pb.mul(&v.fb)?;
            let fpf = v.fb.tmul(&y)?;
            WideMat::combine(&[
                (pb, false, -mb, eb + 1),
                (&y, false, -1, 0),
                (&y, true, -1, 0),
                (&fpf, false, -md, ed),
            ])
        })();
        n.is_some_and(|n| n.proves_pd())
    }
}

/// The short rate `b2 = mb 2^eb >= beta + W + dt W^2 / 2` for the rounding bound `u2`, with
/// `W^2 >= 2^{-2 k_1} tr(D P D) u2 >= delta^T P delta` (`W` short), every inequality checked
/// exactly; `None` when one of them cannot be formed.
fn padded_rate(pb: &BalancedP, u2: &Dy, beta: f64, dt: f64) -> Option<(i64, i64)> {
    // h = dt (any h >= dt would do; a shorter one rounded up cost the search its sharpest
    // rates, docs/MATH.md)
    let (dtq, bq) = (Dy::from_f64(dt)?, Dy::from_f64(beta)?);
    let w2 = pb.trace_scaled.mul(u2);
    let w = ceil_bits(w2.to_f64().sqrt() * (1.0 + 1e-9), SHORT_BITS);
    let wq = Dy::from_f64(w).filter(|wq| wq.mul(wq).ge(&w2))?;
    let need = bq
        .add(&wq)
        .add(&dtq.mul(&wq).mul(&wq).mul(&Dy::new(BigInt::from(1), -1)));
    let b2 = ceil_bits(need.to_f64() * (1.0 + 1e-12), RATE_BITS);
    Dy::from_f64(b2)
        .is_some_and(|b| b.ge(&need))
        .then(|| decode(b2))
        .flatten()
}

/// A `beta >= 0` with `1 - 2 dt beta <= r^2` exactly (so the fast test at `beta` proves the
/// inequality at `r`), `None` when `r` is not in `(0, 1)`.
pub(crate) fn rate_for(r: f64, dt: f64) -> Option<f64> {
    if !(r > 0.0 && r < 1.0 && dt > 0.0 && dt.is_finite()) {
        return None;
    }
    let (rq, dtq) = (Dy::from_f64(r)?, Dy::from_f64(dt)?);
    let r2 = rq.mul(&rq);
    // (1 - r)(1 + r), not 1 - r * r: 1 - r is exact for r in [1/2, 1], so b is within a few ulps
    // even for r within 1e-7 of 1, where 1 - r * r loses the digits the bumps below allow
    let mut b = (1.0 - r) * (1.0 + r) / (2.0 * dt);
    for _ in 0..4 {
        // 1 - 2 dt b <= r^2  <=>  r^2 + 2 dt b >= 1
        let lhs = r2.add(&dtq.mul(&Dy::from_f64(2.0 * b)?));
        if b >= 0.0 && lhs.ge(&Dy::new(BigInt::from(1), 0)) {
            return Some(b);
        }
        b = b * (1.0 + 1e-12) + f64::MIN_POSITIVE;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::certificate::sampled_exact::{contracts_slow, scaled_vertex};

    /// The fast test never proves what the exact test refutes, and proves every `r` a little
    /// above the exact threshold: n = 2, gains with long denominators (thirds, so rounding is
    /// needed), a non-diagonal `P >= I`, balanced (`k = [1, -1]`) and not.
    #[test]
    fn fast_test_is_sufficient_and_sharp() {
        let third = |a: i64| Q::new(BigInt::from(a), BigInt::from(3));
        let exact = vec![third(10), third(7)];
        let v = Vertex {
            approx: exact.iter().map(crate::rational::to_f64).collect(),
            exact,
        };
        let p = Mat::from_fn(2, 2, |i, j| match (i, j) {
            (0, 0) => 2.0,
            (1, 1) => 1.5,
            _ => -0.25,
        });
        let dt = 1e-2;
        let slow = scaled_vertex(&v.exact, dt).unwrap();
        let rs: Vec<f64> = (0..400).map(|i| 0.9 + 0.1 * i as f64 / 400.0).collect();
        let threshold = rs
            .iter()
            .copied()
            .find(|&r| contracts_slow(&p, r, &slow))
            .expect("some r contracts");
        assert!(threshold > 0.95, "{threshold}");
        for k in [[0, 0], [1, -1]] {
            let rv = round_vertex(&v, &k).expect("rounds");
            let pb = balanced_p(&p, &k).unwrap();
            for &r in &rs {
                let fast = rate_for(r, dt).is_some_and(|b| fast_contracts(&pb, &rv, b, dt));
                assert_eq!(contracts_slow(&p, r, &slow), r >= threshold);
                assert!(!fast || r >= threshold, "proved r = {r} below {threshold}");
                assert!(fast || r < threshold + 1e-3, "not proved r = {r}");
            }
        }
    }

    /// Random vertices of orders 1 to 6 (gains of a stable polynomial with random roots, plus
    /// rational parts with denominators `3^a 2^b`), `P` the Lyapunov solution scaled exactly
    /// above `I`, random balancing exponents and steps, `r` on a grid through the exact
    /// threshold: whenever the fast test proves, the deciding test agrees.
    #[test]
    fn fast_test_never_proves_a_false_inequality() {
        use crate::certificate::observer::observer_companion;
        use crate::certificate::sampled_exact::scale_above_identity;
        let mut rng = crate::certificate::dense::test_rng(2026);
        let mut next = || crate::certificate::dense::unit(rng());
        let (mut proven, mut refuted) = (0, 0);
        for case in 0..60 {
            let n = 1 + case % 6;
            // prod (s + rho_i) = s^n + c_1 s^{n-1} + ... + c_n
            let mut c = vec![1.0];
            for _ in 0..n {
                let rho = 0.5 + 5.0 * next();
                let mut nc = vec![0.0; c.len() + 1];
                for (i, ci) in c.iter().enumerate() {
                    nc[i] += ci;
                    nc[i + 1] += rho * ci;
                }
                c = nc;
            }
            let exact: Vec<Q> = c[1..]
                .iter()
                .map(|ci| {
                    let den = 3i64.pow((next() * 5.0) as u32) << ((next() * 20.0) as u32 + 20);
                    Q::from_float(*ci).unwrap() + Q::new(BigInt::from(1), BigInt::from(den))
                })
                .collect();
            let v = Vertex {
                approx: exact.iter().map(crate::rational::to_f64).collect(),
                exact,
            };
            let f = observer_companion(&v.approx);
            let Some((p, _)) = crate::certificate::search::lyap_shifted(&f, 0.0) else {
                continue;
            };
            let p = crate::certificate::verify::round_grid(&p, 30);
            let Some(p) = scale_above_identity(&p, crate::certificate::dense::min_eig(&p)) else {
                continue;
            };
            let k: Vec<i32> = (0..n).map(|_| (next() * 6.0) as i32 - 3).collect();
            let dt = 10f64.powf(-1.0 - 3.0 * next()) / (1.0 + v.approx[0].abs());
            let slow = scaled_vertex(&v.exact, dt).unwrap();
            let (Some(rv), Some(pb)) = (round_vertex(&v, &k), balanced_p(&p, &k)) else {
                panic!("case {case}: not rounded");
            };
            for i in 0..40 {
                let r = 1.0 - 10f64.powf(-0.5 - 7.0 * i as f64 / 40.0);
                let fast = rate_for(r, dt).is_some_and(|b| fast_contracts(&pb, &rv, b, dt));
                let exact = contracts_slow(&p, r, &slow);
                assert!(
                    !fast || exact,
                    "case {case}: fast proved r = {r}, exact refutes"
                );
                proven += usize::from(fast);
                refuted += usize::from(!exact);
            }
        }
        // both outcomes occur, so the comparison is not vacuous
        assert!(proven > 200 && refuted > 200, "{proven} {refuted}");
    }

    /// The fixed-width and the `BigInt` forms of `within` decide alike: rationals with
    /// denominators up to 2^400 (and a 700-bit one, beyond the fixed width), points at, near
    /// and far from them, bounds from 0 up.
    #[test]
    fn within_forms_agree() {
        let mut rng = crate::certificate::dense::test_rng(7);
        let mut next = || crate::certificate::dense::unit(rng());
        let (mut fitted, mut inside) = (0, 0);
        for case in 0..400 {
            let bits = if case % 50 == 0 {
                700
            } else {
                (next() * 400.0) as usize
            };
            let den = (BigInt::from(1) << bits) + BigInt::from((next() * 1e6) as i64 * 2 + 1);
            let q = Q::new(
                BigInt::from(((next() - 0.5) * 1e15) as i64) * &den / BigInt::from(1000),
                den,
            );
            let x0 = crate::rational::to_f64(&q);
            for (dx, b) in [
                (0.0, 0.0),
                (1e-12, 1e-12),
                (1e-12, 1e-13),
                (3.0, 1.0),
                (0.0, 1e-300),
            ] {
                let x = x0 + dx * x0.abs().max(1.0);
                let b = b * x0.abs().max(1.0);
                let (Some(px), Some(pb)) = (decode(x), decode(b)) else {
                    continue;
                };
                let s = (-px.1.min(pb.1)).max(0);
                let big = within_big(&q, px, pb, s);
                if let Some(w) = within_wide(&q, px, pb, s) {
                    assert_eq!(w, big, "case {case}");
                    fitted += 1;
                }
                inside += usize::from(big);
                assert_eq!(within(&q, x, b), big);
            }
        }
        assert!(fitted > 1000 && inside > 100, "{fitted} {inside}");
    }

    /// `1 - 2 dt b <= r^2` exactly, and `b` within `1e-11` (relative) of the exact
    /// `(1 - r^2) / (2 dt)` (rational arithmetic), also for `r` within `1e-9` of 1 (where
    /// `1 - r * r` in `f64` is off by far more than that).
    #[test]
    fn rate_for_is_exact() {
        let one = Q::from_integer(BigInt::from(1));
        let two = Q::from_integer(BigInt::from(2));
        for (r, dt) in [
            (0.999, 1e-3),
            (1.0 - 4.6e-7, 1e-4),
            (1.0 - 1e-9, 1e-4),
            (0.6, 0.3),
        ] {
            let b = rate_for(r, dt).unwrap_or_else(|| panic!("no rate for r = {r}"));
            let (rq, dtq) = (Q::from_float(r).unwrap(), Q::from_float(dt).unwrap());
            let bq = Q::from_float(b).unwrap();
            assert!(&one - &two * &dtq * &bq <= &rq * &rq, "r = {r}");
            let exact = (&one - &rq * &rq) / (&two * &dtq);
            let rel = crate::rational::to_f64(&((bq - &exact) / exact));
            assert!((0.0..1e-11).contains(&rel), "r = {r}: relative {rel:e}");
        }
        assert!(rate_for(1.0, 1e-3).is_none());
    }
}
