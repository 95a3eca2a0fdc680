//! The time-varying gain `mu(t, T) = (1 + e^{t/T}) / 2`, its rate `rho = mu'/mu`, and the
//! printed and exact bounds that follow from it (docs/MATH.md section 2).
//!
//! The paper prints `0 <= rho < 1/(2T)`; for the implemented `mu` the exact range on `[0, T)` is
//! `[1/(2T), e/((1+e) T))`, and `rho = 0` after saturation. The toolkit decides on the exact
//! bounds and reports the printed ones beside them.

use crate::certificate::Span;
use crate::checks::Bound;
use crate::rational::{e_over_one_plus_e, q_frac, q_int, Enclosure, Q};
use crate::spec::Profile;
use std::f64::consts::E;

/// The per-profile ranges of the rate `rho = mu'/mu` (and of `mu_o'/mu_o = k rho`), in one
/// place: every check, certificate and report reads them from here (docs/MATH.md section 14).
///
/// | profile | `rho` over `t >= 0` | sup of `T rho` | observer `x = 1/mu_1` |
/// |---|---|---|---|
/// | saturated | `{0} u [1/(2T), e/((1+e)T))` | `e/(1+e)` | `(x_sat, 1]`, then `g = L` |
/// | unbounded | `[1/(2T), 1/T)` | `1` | `(0, 1]` |
/// | fixed | `{0}` | `0` | none: `g = L` |
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Rates(pub(crate) Profile);

impl Rates {
    /// A rigorous enclosure of `sup T rho`.
    pub(crate) fn factor_enclosure(self) -> Enclosure {
        let point = |q: Q| Enclosure {
            lo: q.clone(),
            hi: q,
        };
        match self.0 {
            Profile::Saturated => e_over_one_plus_e(),
            Profile::Unbounded => point(q_int(1)),
            Profile::Fixed => point(q_int(0)),
        }
    }

    /// The exact bound `scale * sup T rho` for a rational `scale` (`k/T_o` for Remark 4,
    /// `1/T_c` for Corollary 1).
    pub(crate) fn bound(self, scale: Q) -> Bound {
        match self.0 {
            Profile::Saturated => Bound::EFactor(scale),
            Profile::Unbounded => Bound::Rational(scale),
            Profile::Fixed => Bound::Rational(q_int(0)),
        }
    }

    /// `sup rho` for the time constant `big_t`, times `scale` (`k` or 1).
    pub(crate) fn sup(self, scale: usize, big_t: f64) -> f64 {
        match self.0 {
            Profile::Saturated => beta_exact(scale, big_t),
            Profile::Unbounded => scale as f64 / big_t,
            Profile::Fixed => 0.0,
        }
    }

    /// The exact sup as text, `"k e/((1+e) T_o)"` style: `what` is the numerator (`"k"`, `"1"`)
    /// and `t` the time constant's name.
    pub(crate) fn sup_text(self, what: &str, t: &str) -> String {
        match self.0 {
            Profile::Saturated if what == "1" => format!("e/((1+e) {t})"),
            Profile::Saturated => format!("{what} e/((1+e) {t})"),
            Profile::Unbounded => format!("{what}/{t}, profile unbounded"),
            Profile::Fixed => "0, profile fixed".to_string(),
        }
    }

    /// The range of `rho` over `t >= 0` as text, for the time constant named `t`.
    pub(crate) fn range_text(self, t: &str) -> String {
        match self.0 {
            Profile::Saturated => format!("{{0}} u [1/(2{t}), e/((1+e) {t}))"),
            Profile::Unbounded => format!("[1/(2{t}), 1/{t})"),
            Profile::Fixed => "{0}".to_string(),
        }
    }

    /// `rho` after the transient (its limit for `t -> inf`): `1/T` when unbounded, else 0.
    pub(crate) fn steady(self, big_t: f64) -> f64 {
        match self.0 {
            Profile::Unbounded => 1.0 / big_t,
            Profile::Saturated | Profile::Fixed => 0.0,
        }
    }
}

/// The part of the gain schedule the sampled observer certificate encloses for `profile`
/// (docs/MATH.md section 14) and the polynomials it encloses: saturated, the design's own on
/// `[x_sat, 1]` and `L`; unbounded, the design's own on `[0, 1]`; fixed, the constants
/// `g_i = L_i` (degree kept), whose enclosure is the single vertex `L`, exactly.
pub(crate) fn certified_schedule(
    profile: Profile,
    coeffs: &[Vec<f64>],
    l: &[f64],
) -> (Span, Vec<Vec<f64>>) {
    let polys = match profile {
        Profile::Saturated | Profile::Unbounded => coeffs.to_vec(),
        Profile::Fixed => coeffs
            .iter()
            .zip(l)
            .map(|(c, &li)| {
                let mut out = vec![0.0; c.len()];
                if let Some(c0) = out.first_mut() {
                    *c0 = li;
                }
                out
            })
            .collect(),
    };
    let span = match profile {
        Profile::Saturated => Span::Saturated,
        Profile::Unbounded => Span::Unbounded,
        Profile::Fixed => Span::Fixed,
    };
    (span, polys)
}

/// `mu(t, T)` before saturation.
pub(crate) fn mu(t: f64, big_t: f64) -> f64 {
    0.5 * (1.0 + (t / big_t).exp())
}

/// `rho(t) = mu'/mu = (1/T)(1 - 1/(2 mu))` before `T`, 0 after.
#[cfg(test)] // only the tests, which check it against `mu`
pub(crate) fn rho(t: f64, big_t: f64) -> f64 {
    if t < big_t {
        (1.0 - 0.5 / mu(t, big_t)) / big_t
    } else {
        0.0
    }
}

/// Printed `rho_max = 1/(2T)` (Corollary 1 as printed).
pub(crate) fn rho_max_printed(big_t: f64) -> f64 {
    0.5 / big_t
}

/// Exact `sup rho = e/((1+e) T)`.
#[cfg(test)]
pub(crate) fn rho_max_exact(big_t: f64) -> f64 {
    E / ((1.0 + E) * big_t)
}

/// Observer exponent `k = p + m + 1` (`mu_o = mu_1^k`).
pub(crate) fn observer_exponent(p: usize, m: usize) -> usize {
    p + m + 1
}

/// Printed Remark 4 bound `beta_o = k/(2 T_o)`.
pub(crate) fn beta_printed(k: usize, t_o: f64) -> f64 {
    k as f64 / (2.0 * t_o)
}

/// Exact Remark 4 bound `beta_o = k e/((1+e) T_o)`.
pub(crate) fn beta_exact(k: usize, t_o: f64) -> f64 {
    k as f64 * E / ((1.0 + E) * t_o)
}

/// Exact printed bound as a rational: `k / (2 T_o)`.
pub(crate) fn beta_printed_q(k: usize, t_o: &Q) -> Q {
    q_frac(k as i64, 2) / t_o
}

/// Printed `rho_max` as a rational: `1/(2T)`.
pub(crate) fn rho_max_printed_q(big_t: &Q) -> Q {
    q_frac(1, 2) / big_t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mu_matches_printed_form_and_starts_at_one() {
        for t in [0.0, 0.3, 2.0, 4.9] {
            let printed = (1.0 + (-t / 5.0f64).exp()) / (2.0 * (-t / 5.0f64).exp());
            assert!((mu(t, 5.0) - printed).abs() < 1e-12);
        }
        assert_eq!(mu(0.0, 5.0), 1.0);
    }

    #[test]
    fn rho_is_derivative_over_mu_and_in_exact_range() {
        let big_t = 5.0;
        for t in [0.0, 1.0, 2.5, 4.99] {
            let h = 1e-6;
            let numeric = (mu(t + h, big_t) - mu(t - h, big_t)) / (2.0 * h) / mu(t, big_t);
            assert!((rho(t, big_t) - numeric).abs() < 1e-8);
            assert!(rho(t, big_t) >= 0.5 / big_t - 1e-15);
            assert!(rho(t, big_t) < rho_max_exact(big_t));
        }
        assert_eq!(rho(5.0, big_t), 0.0);
        // Just before T, rho approaches the exact supremum, above the printed bound.
        assert!((rho(5.0 - 1e-9, big_t) - rho_max_exact(big_t)).abs() < 1e-9);
        assert!(rho_max_exact(big_t) > rho_max_printed(big_t));
    }

    #[test]
    fn example1_bounds() {
        // k = 3, T_o = 5: printed 0.3, exact 3 e / (5 (1 + e)) = 0.438635...
        assert!((beta_printed(3, 5.0) - 0.3).abs() < 1e-15);
        assert!((beta_exact(3, 5.0) - 0.438_635_147_2).abs() < 1e-9);
        let enc = crate::checks::Bound::EFactor(crate::rational::q_frac(3, 5));
        assert!((enc.to_f64() - beta_exact(3, 5.0)).abs() < 1e-15);
    }
}
