//! Named pass/fail checks and the exact "all roots left of a bound" decision they share.
//!
//! Each stability decision is made exactly (Routh-Hurwitz on rationals; irrational bounds such as
//! `e/(1+e)` enter as rigorous rational enclosures) and cross-checked against floating-point
//! eigenvalues with a multiplicity-aware tolerance; a disagreement fails the check.

use crate::eig::{cross_check, max_real, Eigenvalue};
use crate::int::{fast_or_big, from_bigs, primitive, shift_scaled, Int};
use crate::poly::Poly;
use crate::rational::{e_over_one_plus_e, e_over_one_plus_e_coarse, to_f64, Enclosure, Q};
use crate::routh::routh_hurwitz_int;
use num_bigint::BigInt;

pub use ftofc_document::Check;

/// Exact decision whether every root of a polynomial lies left of `-beta`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Decision {
    /// Proven: all roots left of `-beta`.
    Left,
    /// Proven: some root on or right of `-beta`.
    NotLeft,
    /// `beta` is irrational and a root sits inside the tightest enclosure (width below 1e-30).
    Undecided,
}

/// A stability bound `beta`: a rational, or a rational multiple of the irrational `e/(1+e)`.
#[derive(Clone, Debug, PartialEq)]
pub enum Bound {
    /// A rational bound (the printed ones).
    Rational(Q),
    /// `factor * e/(1+e)` (the exact ones: `k/T_o` for Remark 4, `1/T_c` for Corollary 1).
    EFactor(Q),
}

impl Bound {
    /// Enclosures from coarse to tight, produced lazily: cheap short fractions first.
    fn enclosures(&self) -> impl Iterator<Item = Enclosure> + '_ {
        let levels: &[Enclosure] = match self {
            Bound::Rational(_) => &[],
            Bound::EFactor(_) => e_levels(),
        };
        let point = match self {
            Bound::Rational(q) => Some(Enclosure {
                lo: q.clone(),
                hi: q.clone(),
            }),
            Bound::EFactor(_) => None,
        };
        point
            .into_iter()
            .chain(levels.iter().map(move |enc| match self {
                Bound::EFactor(f) => enc.scale(f),
                Bound::Rational(_) => enc.clone(),
            }))
    }

    /// Nearest `f64` (for reports and the floating cross-check).
    pub fn to_f64(&self) -> f64 {
        match self {
            Bound::Rational(q) => to_f64(q),
            Bound::EFactor(f) => to_f64(f) * (std::f64::consts::E / (1.0 + std::f64::consts::E)),
        }
    }
}

/// Enclosures of `e/(1+e)` 1e-1, 1e-3 and 1e-9 wide (short fractions) and the tight one,
/// computed once. Any enclosure proves what it decides; the coarse ones keep the shifted
/// polynomials small enough for `i128` and decide every bound that is not close to a root.
fn e_levels() -> &'static [Enclosure] {
    static LEVELS: std::sync::OnceLock<Vec<Enclosure>> = std::sync::OnceLock::new();
    LEVELS.get_or_init(|| {
        vec![
            e_over_one_plus_e_coarse(1),
            e_over_one_plus_e_coarse(3),
            e_over_one_plus_e_coarse(9),
            e_over_one_plus_e(),
        ]
    })
}

/// Decides exactly whether all roots of `poly` are left of `-beta`: Routh-Hurwitz on
/// `poly(s - hi)` proves "left", on `poly(s - lo)` proves "not left", for enclosures `[lo, hi]`
/// of `beta` that tighten until one of them decides.
///
/// The shifted polynomial `v^n poly(s - u/v)` and its Routh array are computed on integers
/// (`i128`, rerun on `BigInt` on overflow), without building rational polynomials.
pub fn roots_left_of(poly: &Poly, beta: &Bound) -> Decision {
    for enc in beta.enclosures() {
        if hurwitz_after_shift(poly, &enc.hi) {
            return Decision::Left;
        }
        if !hurwitz_after_shift(poly, &enc.lo) {
            return Decision::NotLeft;
        }
    }
    Decision::Undecided
}

/// Routh-Hurwitz on `poly(s - beta)`: true when every root of `poly` is left of `-beta`.
fn hurwitz_after_shift(poly: &Poly, beta: &Q) -> bool {
    fn run<I: Int>(nums: &[BigInt], beta: &Q) -> Option<bool> {
        let c = from_bigs::<I>(nums)?;
        let (u, v) = (I::from_big(beta.numer())?, I::from_big(beta.denom())?);
        let shifted = primitive(&shift_scaled(&c, &u, &v)?)?;
        Some(routh_hurwitz_int(&shifted)?.hurwitz)
    }
    let nums = poly.numerators();
    fast_or_big(|| run::<i128>(nums, beta), || run::<BigInt>(nums, beta))
}

/// Exact decision plus floating cross-check for "eigenvalues left of `-beta`".
#[derive(Clone, Debug, PartialEq)]
pub struct BoundCheck {
    /// The exact decision.
    pub decision: Decision,
    /// True when the floating eigenvalues agree (within the multiplicity tolerance).
    pub agrees: bool,
    /// `max Re(lambda)` in floating point.
    pub max_real: f64,
    /// Cross-check tolerance.
    pub tolerance: f64,
}

impl BoundCheck {
    /// Passed: proven left and not contradicted by the eigenvalues.
    pub fn passed(&self) -> bool {
        self.decision == Decision::Left && self.agrees
    }

    /// Appends the exact/float agreement to a detail line.
    pub fn annotate(&self, detail: String) -> String {
        let mut d = detail;
        if self.decision == Decision::Undecided {
            d.push_str("; exact test undecided within 1e-30 of the bound (counted as a failure)");
        }
        if !self.agrees {
            d.push_str(&format!(
                "; ERROR: exact Routh-Hurwitz and floating eigenvalues disagree (tolerance {:.1e})",
                self.tolerance
            ));
        }
        d
    }
}

/// Runs [`roots_left_of`] and cross-checks it against eigenvalues `ev` of a matrix with
/// characteristic polynomial `poly` (largest root multiplicity `mult`).
pub fn bound_check(poly: &Poly, beta: &Bound, ev: &[Eigenvalue], mult: usize) -> BoundCheck {
    let decision = roots_left_of(poly, beta);
    let cc = cross_check(decision == Decision::Left, ev, beta.to_f64(), mult);
    let agrees = decision == Decision::Undecided || cc.agrees;
    BoundCheck {
        decision,
        agrees,
        max_real: max_real(ev),
        tolerance: cc.tolerance,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rational::{q_frac, q_int};

    /// `(s + c)^3 (s + 2 c)`: every root left of `-beta` exactly when `c > beta`.
    fn cubic(c: &Q) -> Poly {
        let roots = [-c.clone(), -c.clone(), -c.clone(), -(c * q_int(2))];
        Poly::from_roots(&roots, &[])
    }

    #[test]
    fn rational_bounds_are_exact() {
        let beta = Bound::Rational(q_frac(9, 10));
        assert_eq!(
            roots_left_of(&cubic(&q_frac(91, 100)), &beta),
            Decision::Left
        );
        // A root exactly on -beta is not left of it.
        assert_eq!(
            roots_left_of(&cubic(&q_frac(9, 10)), &beta),
            Decision::NotLeft
        );
        let tiny = Q::new(1.into(), num_traits::pow(BigInt::from(10), 40));
        let c = q_frac(9, 10) + &tiny;
        assert_eq!(roots_left_of(&cubic(&c), &beta), Decision::Left);
        let c = q_frac(9, 10) - &tiny;
        assert_eq!(roots_left_of(&cubic(&c), &beta), Decision::NotLeft);
    }

    #[test]
    fn e_factor_bounds_tighten_until_decided() {
        // beta = (9/5) e/(1+e) = 1.31590544...; the tight enclosure is below 1e-30 wide.
        let factor = q_frac(9, 5);
        let beta = Bound::EFactor(factor.clone());
        let tight = e_over_one_plus_e().scale(&factor);
        let tiny = Q::new(1.into(), num_traits::pow(BigInt::from(10), 40));
        for (c, expect) in [
            (q_int(2), Decision::Left),
            (q_int(1), Decision::NotLeft),
            (q_frac(1316, 1000), Decision::Left),
            (q_frac(1315, 1000), Decision::NotLeft),
            (&tight.hi + &tiny, Decision::Left),
            (&tight.lo - &tiny, Decision::NotLeft),
            ((&tight.lo + &tight.hi) / q_int(2), Decision::Undecided),
        ] {
            assert_eq!(roots_left_of(&cubic(&c), &beta), expect, "c = {c}");
        }
    }

    #[test]
    fn shifted_routh_agrees_on_i128_and_bigint() {
        let p = cubic(&q_frac(7, 3));
        for beta in [q_frac(1, 2), q_frac(7, 3), q_frac(12, 5), q_frac(-1, 7)] {
            let nums = p.numerators();
            let small = {
                let c = from_bigs::<i128>(nums).unwrap();
                let (u, v) = (
                    i128::from_big(beta.numer()).unwrap(),
                    i128::from_big(beta.denom()).unwrap(),
                );
                routh_hurwitz_int(&primitive(&shift_scaled(&c, &u, &v).unwrap()).unwrap()).unwrap()
            };
            let big = crate::routh::routh_hurwitz(&p.shift(&beta));
            assert_eq!(small.hurwitz, big.hurwitz, "beta = {beta}");
            assert_eq!(small.hurwitz, beta < q_frac(7, 3), "beta = {beta}");
            assert_eq!(hurwitz_after_shift(&p, &beta), small.hurwitz);
        }
    }
}
