//! Pole placement: observer gains `L` and surface gains `a` as the coefficients of
//! `prod (s - lambda)`, exactly, for any multiplicity (repeated poles are fine here, unlike
//! python-control's `place`).
//!
//! Conventions (docs/MATH.md sections 3-4): `det(sI - A_o) = s^n + L_1 s^{n-1} + ... + L_n` and
//! `det(sI - C_a) = s^{p-1} + a_{p-1} s^{p-2} + ... + a_1`.

use crate::error::{Error, Result};
use crate::poly::Poly;
use crate::rational::{q_int, to_f64, Q};
use crate::spec::types::{GainSource, Pole, Spec, MAX_GAIN};
use num_traits::One;

/// A placed gain vector with its characteristic polynomial.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PlacedGains {
    /// Exact gains (`L_1..L_n` or `a_1..a_{p-1}`).
    pub exact: Vec<Q>,
    /// The same as `f64`.
    pub values: Vec<f64>,
    /// Monic characteristic polynomial, ascending coefficients.
    pub char_poly: Poly,
}

fn poly_from_source(source: &GainSource, order: usize) -> Option<Poly> {
    match source {
        GainSource::Coefficients(_) => None,
        GainSource::Poles(poles) => {
            let real: Vec<Q> = poles
                .iter()
                .filter_map(|p| match p {
                    Pole::Real(r) => Some(r.exact.clone()),
                    Pole::Pair { .. } => None,
                })
                .collect();
            let pairs: Vec<(Q, Q)> = poles
                .iter()
                .filter_map(|p| match p {
                    Pole::Pair { re, im } => Some((re.exact.clone(), im.exact.clone())),
                    Pole::Real(_) => None,
                })
                .collect();
            Some(Poly::from_roots(&real, &pairs))
        }
        GainSource::Bandwidth(bw) => Some(Poly::from_roots(&vec![-bw.exact.clone(); order], &[])),
    }
}

fn check_range(spec: &Spec, table: &str, source: &GainSource, values: &[f64]) -> Result<()> {
    let worst = values.iter().map(|v| v.abs()).fold(0.0, f64::max);
    if !worst.is_finite() || worst > MAX_GAIN {
        let key = match source {
            GainSource::Poles(_) => "poles",
            GainSource::Bandwidth(_) => "bandwidth",
            GainSource::Coefficients(_) => "gains",
        };
        return Err(Error::Invalid {
            origin: spec.origin.clone(),
            field: format!("{table}.{key}"),
            rule: format!("the gains these give reach {worst:e}; every gain must be <= {MAX_GAIN:e} in magnitude"),
        });
    }
    Ok(())
}

/// The gains as `f64`: given coefficients as read (so a design document's `L` and `a`
/// designed again are the same floats, `crate::recheck`), placed ones rounded from the exact
/// values.
fn float_values(source: &GainSource, exact: &[Q]) -> Vec<f64> {
    match source {
        GainSource::Coefficients(c) => c.iter().map(|v| v.value).collect(),
        _ => exact.iter().map(to_f64).collect(),
    }
}

/// Observer gains `L` (`p + 1` values).
pub(crate) fn observer_gains(spec: &Spec) -> Result<PlacedGains> {
    let n = spec.p + 1;
    let source = &spec.observer.gains;
    let (exact, char_poly) = match source {
        GainSource::Coefficients(c) => {
            let exact: Vec<Q> = c.iter().map(|v| v.exact.clone()).collect();
            let mut asc: Vec<Q> = exact.iter().rev().cloned().collect();
            asc.push(Q::one());
            (exact, Poly::new(asc))
        }
        _ => {
            let poly = poly_from_source(source, n).unwrap_or_else(Poly::zero);
            ((1..=n).map(|i| poly.coeff(n - i)).collect(), poly)
        }
    };
    let values = float_values(source, &exact);
    check_range(spec, "observer", source, &values)?;
    Ok(PlacedGains {
        exact,
        values,
        char_poly,
    })
}

/// Sliding-surface gains `a` (`p - 1` values, empty for p = 1).
pub(crate) fn surface_gains(spec: &Spec) -> Result<PlacedGains> {
    let order = spec.p - 1;
    let source = &spec.controller.gains;
    let (exact, char_poly) = match source {
        GainSource::Coefficients(c) => {
            let exact: Vec<Q> = c.iter().map(|v| v.exact.clone()).collect();
            let mut asc = exact.clone();
            asc.push(Q::one());
            (exact, Poly::new(asc))
        }
        _ => {
            let poly = poly_from_source(source, order).unwrap_or_else(|| Poly::constant(q_int(1)));
            ((0..order).map(|i| poly.coeff(i)).collect(), poly)
        }
    };
    let values = float_values(source, &exact);
    check_range(spec, "controller", source, &values)?;
    Ok(PlacedGains {
        exact,
        values,
        char_poly,
    })
}
