//! Exact Routh-Hurwitz test: decides, on rational coefficients, whether every root of a real
//! polynomial lies in the open left half-plane.

use crate::int::{collect_exact, content, fast_or_big, from_bigs, Int};
use crate::poly::Poly;

/// Outcome of the Routh-Hurwitz test.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Routh {
    /// True when every root has a negative real part.
    pub hurwitz: bool,
    /// Sign changes in the first column (the number of roots in the open right half-plane when
    /// no zero appears), or `None` when a zero pivot ended the test.
    pub sign_changes: Option<usize>,
    /// Row index (0 = leading row) where a zero pivot appeared, if any: a root on the imaginary
    /// axis or a symmetric root pattern, which is not Hurwitz.
    pub zero_pivot_row: Option<usize>,
}

impl Routh {
    /// One-line explanation.
    pub(crate) fn describe(&self) -> String {
        match (self.hurwitz, self.sign_changes, self.zero_pivot_row) {
            (true, _, _) => "Routh array: first column all positive".to_string(),
            (false, _, Some(row)) => format!(
                "Routh array: zero pivot in row {row} (root on or mirrored about the imaginary axis)"
            ),
            (false, Some(k), None) => {
                format!("Routh array: {k} sign change(s) in the first column ({k} right-half-plane root(s))")
            }
            (false, None, None) => "Routh array: not Hurwitz".to_string(),
        }
    }
}

/// Runs the Routh-Hurwitz test on `poly` (ascending coefficients, any non-zero leading sign).
/// Degree 0 (a non-zero constant) has no roots and counts as Hurwitz.
///
/// The array is built fraction-free on the integer numerators (the polynomial times its
/// positive common denominator), see [`routh_hurwitz_int`].
pub(crate) fn routh_hurwitz(poly: &Poly) -> Routh {
    let nums = poly.numerators();
    fast_or_big(
        || routh_hurwitz_int(&from_bigs::<i128>(nums)?),
        || routh_hurwitz_int(nums),
    )
}

/// Routh-Hurwitz on ascending integer coefficients (trailing zeros trimmed; any leading sign);
/// `None` when an `i128` intermediate overflows.
///
/// Each new row is `|c0|`-scaled (a positive factor, so signs are unchanged) and divided by the
/// gcd of its entries.
pub(crate) fn routh_hurwitz_int<I: Int>(asc: &[I]) -> Option<Routh> {
    let Some(n) = asc.len().checked_sub(1) else {
        return Some(Routh {
            hurwitz: false,
            sign_changes: None,
            zero_pivot_row: Some(0),
        });
    };
    let flip = asc[n].is_negative();
    // Descending coefficients a_0 s^n + a_1 s^{n-1} + ..., normalised to a_0 > 0.
    let desc: Vec<I> = (0..=n)
        .rev()
        .map(|k| {
            if flip {
                asc[k].negated()
            } else {
                Some(asc[k].clone())
            }
        })
        .collect::<Option<_>>()?;
    let width = n / 2 + 1;
    let row = |start: usize| -> Vec<I> {
        (0..width)
            .map(|j| desc.get(start + 2 * j).cloned().unwrap_or_else(I::zero))
            .collect()
    };
    let mut prev = row(0);
    let mut cur = row(1);
    let mut sign_changes = 0;
    let mut last_negative = prev[0].is_negative();
    for r in 1..=n {
        if cur[0].is_zero() {
            return Some(Routh {
                hurwitz: false,
                sign_changes: None,
                zero_pivot_row: Some(r),
            });
        }
        let negative = cur[0].is_negative();
        if negative != last_negative {
            sign_changes += 1;
        }
        last_negative = negative;
        let zero = I::zero();
        let mut next = collect_exact(
            width,
            (0..width).map(|j| {
                let a = prev.get(j + 1).unwrap_or(&zero);
                let b = cur.get(j + 1).unwrap_or(&zero);
                let v = cur[0].times(a)?.minus(&prev[0].times(b)?)?;
                if negative {
                    v.negated()
                } else {
                    Some(v)
                }
            }),
        )?;
        let g = content(&next)?;
        if !g.is_zero() && !g.is_one() {
            for v in &mut next {
                *v = v.exact_div(&g)?;
            }
        }
        prev = cur;
        cur = next;
    }
    Some(Routh {
        hurwitz: sign_changes == 0,
        sign_changes: Some(sign_changes),
        zero_pivot_row: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rational::{q_frac, q_int, Q};

    fn p(c: &[Q]) -> Poly {
        Poly::new(c.to_vec())
    }

    #[test]
    fn known_polynomials() {
        // s^3 + 0.5 s^2 + 25 s + 5: 0.5 * 25 = 12.5 > 5 -> Hurwitz.
        let ex1 = p(&[q_int(5), q_int(25), q_frac(1, 2), q_int(1)]);
        assert!(routh_hurwitz(&ex1).hurwitz);
        // s^3 + s^2 + s + 2: 1 * 1 < 2 -> two RHP roots.
        let bad = p(&[q_int(2), q_int(1), q_int(1), q_int(1)]);
        let r = routh_hurwitz(&bad);
        assert!(!r.hurwitz);
        assert_eq!(r.sign_changes, Some(2));
        // s^2 + 1: roots on the imaginary axis.
        let axis = p(&[q_int(1), q_int(0), q_int(1)]);
        assert!(!routh_hurwitz(&axis).hurwitz);
        // (s + 1)^8 is Hurwitz.
        let eight = Poly::from_roots(&vec![q_int(-1); 8], &[]);
        assert!(routh_hurwitz(&eight).hurwitz);
        // s - 1 is not; s + 1 is; a constant is (no roots).
        assert!(!routh_hurwitz(&p(&[q_int(-1), q_int(1)])).hurwitz);
        assert!(routh_hurwitz(&p(&[q_int(1), q_int(1)])).hurwitz);
        assert!(routh_hurwitz(&p(&[q_int(3)])).hurwitz);
    }

    #[test]
    fn boundary_cases_are_exact() {
        // s^3 + s^2 + 4 s + 4 = (s + 1)(s^2 + 4): marginal, must not pass.
        let marginal = p(&[q_int(4), q_int(4), q_int(1), q_int(1)]);
        assert!(!routh_hurwitz(&marginal).hurwitz);
        // Nudge by 1e-30: now strictly Hurwitz (a_1 a_2 > a_3).
        let eps = Q::new(1.into(), num_traits::pow(num_bigint::BigInt::from(10), 30));
        let nudged = p(&[q_int(4), q_int(4) + eps, q_int(1), q_int(1)]);
        assert!(routh_hurwitz(&nudged).hurwitz);
    }

    #[test]
    fn agrees_with_roots_for_random_real_roots() {
        // Products of (s - r) with r of either sign: Hurwitz iff all r < 0.
        let roots_sets: [&[i64]; 5] = [
            &[-1, -2, -3],
            &[-1, 2],
            &[-5, -5, -5, -5],
            &[1],
            &[-1, -2, -3, -4, 5],
        ];
        for roots in roots_sets {
            let qs: Vec<Q> = roots.iter().map(|&r| q_int(r)).collect();
            let poly = Poly::from_roots(&qs, &[]);
            assert_eq!(
                routh_hurwitz(&poly).hurwitz,
                roots.iter().all(|&r| r < 0),
                "{roots:?}"
            );
        }
    }
}
