//! Exact rational numbers: the spec's decimals as exact fractions, and rigorous bounds on `e`.
//!
//! A number in a TOML spec is read as an `f64`; its exact value is taken to be the shortest
//! decimal that round-trips to that `f64` (what the user typed, for any decimal of up to 15
//! significant digits). Every exact decision in the toolkit is made on these fractions.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// Exact rational number used throughout the design core.
pub type Q = BigRational;

/// Exact rational from a small integer.
pub fn q_int(v: i64) -> Q {
    Q::from_integer(BigInt::from(v))
}

/// Exact rational `num / den` (`den != 0`).
pub fn q_frac(num: i64, den: i64) -> Q {
    Q::new(BigInt::from(num), BigInt::from(den))
}

/// The exact rational value of the shortest decimal that round-trips to `v`.
///
/// Returns `None` for non-finite input.
///
/// ```
/// use ftofc_design_core::rational::{from_decimal_f64, q_frac};
/// assert_eq!(from_decimal_f64(0.1), Some(q_frac(1, 10)));
/// assert_eq!(from_decimal_f64(-2.5e-3), Some(q_frac(-1, 400)));
/// ```
pub fn from_decimal_f64(v: f64) -> Option<Q> {
    if !v.is_finite() {
        return None;
    }
    // `{:e}` prints the shortest representation that round-trips, e.g. "1e-4", "-2.5e1".
    let text = format!("{v:e}");
    let (mantissa, exponent) = text.split_once('e')?;
    let exponent: i64 = exponent.parse().ok()?;
    let (negative, mantissa) = match mantissa.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, mantissa),
    };
    let (int_part, frac_part) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let digits: BigInt = format!("{int_part}{frac_part}").parse().ok()?;
    let scale = exponent - frac_part.len() as i64;
    let ten = BigInt::from(10u32);
    let magnitude = if scale >= 0 {
        Q::from_integer(digits * num_traits::pow(ten, scale as usize))
    } else {
        Q::new(digits, num_traits::pow(ten, (-scale) as usize))
    };
    Some(if negative { -magnitude } else { magnitude })
}

/// Nearest `f64` to an exact rational (saturating to `+-inf` only when out of range).
pub fn to_f64(q: &Q) -> f64 {
    if let (Some(n), Some(d)) = (q.numer().to_f64(), q.denom().to_f64()) {
        if n.is_finite() && d.is_finite() && d != 0.0 {
            return n / d;
        }
    }
    // Large numerator or denominator: scale both down by the same power of two.
    let bits = q.numer().bits().max(q.denom().bits()) as i64;
    let shift = (bits - 900).max(0) as usize;
    let n = (q.numer() >> shift).to_f64().unwrap_or(f64::NAN);
    let d = (q.denom() >> shift).to_f64().unwrap_or(f64::NAN);
    if d == 0.0 {
        if q.is_negative() {
            f64::NEG_INFINITY
        } else {
            f64::INFINITY
        }
    } else {
        n / d
    }
}

/// A closed interval `[lo, hi]` of rationals that is known to contain an irrational value.
#[derive(Clone, Debug, PartialEq)]
pub struct Enclosure {
    /// Lower end (exact).
    pub lo: Q,
    /// Upper end (exact).
    pub hi: Q,
}

impl Enclosure {
    #[cfg_attr(not(feature = "internals"), allow(dead_code))] // used by tests and `internals` users
    /// Midpoint as `f64`, for reporting.
    pub fn to_f64(&self) -> f64 {
        to_f64(&((&self.lo + &self.hi) / q_int(2)))
    }

    /// Multiplies the enclosure by a non-negative rational.
    pub fn scale(&self, factor: &Q) -> Enclosure {
        debug_assert!(!factor.is_negative());
        Enclosure {
            lo: &self.lo * factor,
            hi: &self.hi * factor,
        }
    }
}

/// Rigorous enclosure of Euler's number: `sum_{k<=N} 1/k! <= e <= that + 2/(N+1)!`, N = 30
/// (width below 1e-32).
pub fn euler_e() -> Enclosure {
    const TERMS: i64 = 30;
    let mut sum = Q::zero();
    let mut term = Q::one();
    for k in 0..=TERMS {
        if k > 0 {
            term /= q_int(k);
        }
        sum += &term;
    }
    let tail = term * q_frac(2, TERMS + 1);
    Enclosure {
        hi: &sum + tail,
        lo: sum,
    }
}

/// Rigorous enclosure of `e / (1 + e)`, the factor in every exact bound of docs/MATH.md section 2
/// (`e/(1+e) = 1 - 1/(1+e)` is increasing in `e`).
/// Computed once per process.
pub fn e_over_one_plus_e() -> Enclosure {
    static CACHE: std::sync::OnceLock<Enclosure> = std::sync::OnceLock::new();
    CACHE
        .get_or_init(|| {
            let e = euler_e();
            let f = |v: &Q| v / (Q::one() + v);
            Enclosure {
                lo: f(&e.lo),
                hi: f(&e.hi),
            }
        })
        .clone()
}

/// A coarser enclosure of `e/(1+e)` with small denominators (`10^-digits` wide), proven to
/// contain the tight one; exact tests try it first because short fractions keep the rational
/// arithmetic cheap, and fall back to the tight enclosure only when it cannot decide.
pub fn e_over_one_plus_e_coarse(digits: u32) -> Enclosure {
    let tight = e_over_one_plus_e();
    let scale = BigInt::from(10u32).pow(digits);
    let lo = Q::new(
        (&tight.lo * Q::from_integer(scale.clone()))
            .floor()
            .to_integer(),
        scale.clone(),
    );
    let hi = Q::new(
        (&tight.hi * Q::from_integer(scale.clone()))
            .ceil()
            .to_integer(),
        scale,
    );
    debug_assert!(lo <= tight.lo && hi >= tight.hi);
    Enclosure { lo, hi }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_are_exact() {
        assert_eq!(from_decimal_f64(0.5), Some(q_frac(1, 2)));
        assert_eq!(from_decimal_f64(25.0), Some(q_int(25)));
        assert_eq!(from_decimal_f64(1e-4), Some(q_frac(1, 10_000)));
        assert_eq!(from_decimal_f64(1.2345e5), Some(q_frac(123_450, 1)));
        assert_eq!(from_decimal_f64(0.0), Some(q_int(0)));
        assert_eq!(from_decimal_f64(f64::NAN), None);
        assert_eq!(from_decimal_f64(f64::INFINITY), None);
    }

    #[test]
    fn to_f64_round_trips_and_handles_huge_parts() {
        for v in [0.1, -3.75, 1e-300, 1e300, 123456.789] {
            let q = from_decimal_f64(v).unwrap();
            assert_eq!(to_f64(&q), v);
        }
    }

    #[test]
    fn e_enclosure_is_tight_and_contains_e() {
        let e = euler_e();
        assert!(e.lo < e.hi);
        assert!(to_f64(&(&e.hi - &e.lo)) < 1e-30);
        assert!((e.to_f64() - std::f64::consts::E).abs() < 1e-15);
        let coarse = e_over_one_plus_e_coarse(4);
        let tight = e_over_one_plus_e();
        assert!(coarse.lo <= tight.lo && coarse.hi >= tight.hi);
        assert!(to_f64(&(&coarse.hi - &coarse.lo)) <= 2e-4);
        let r = e_over_one_plus_e();
        let expect = std::f64::consts::E / (1.0 + std::f64::consts::E);
        assert!((r.to_f64() - expect).abs() < 1e-15);
    }
}
