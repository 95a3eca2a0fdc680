//! The discrete sliding bands of the sampled switching law (docs/MATH.md section 12, "The
//! band lemma" and "The two bands").
//!
//! With an Euler plant chain and the law of section 5, the true sliding variable `sigma` and
//! the switching one `sigmah` obey, exactly,
//! `sigma_{k+1} = (1 - a_k) sigma_k - h_k theta sgn(sigmah_k) + h_k E_k` and
//! `sigmah_{k+1} = (1 - a_k) sigmah_k - h_k theta sgn(sigmah_k) + h_k Ehat_k`,
//! `a_k = h_k (rho_c + k2)`, `sigma - sigmah = d = c_d^T e`. The lemma ([`band`]) bounds both
//! once `|E| <= W_E`, `|Ehat| <= W_hat` and `|d| <= eta` (the sampled theta bound,
//! `certificates.theta.sampled`); [`band_bounds`] applies it to a design document.

use crate::profile::Rates;
use crate::spec::Profile;
use ftofc_document::DesignReport;

/// The bands of `sigma` and `sigmah` after the reaching phase ([`band_bounds`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BandBounds {
    /// Bound on `limsup |sigma|`, the true sliding variable (`None` when no lemma applies:
    /// boundary layer, `a >= 2`, or, without the certified `eta`, `a < 1` somewhere).
    pub sigma: Option<f64>,
    /// Bound on `limsup |sigmah|`, the switching variable (`None`: boundary layer, `a >= 2`,
    /// or `|Ehat|`'s bound not below `theta` while `a < 1`).
    pub sigmah: Option<f64>,
    /// True when both come from the certified sampled theta bound
    /// (`certificates.theta.sampled`, verified); false when they assume `|E|, |Ehat| <= theta`
    /// (what the design asks of `theta`, not proven here).
    pub certified: bool,
}

/// The band lemma (docs/MATH.md section 12). For
/// `x_{k+1} = (1 - a_k) x_k - h_k theta s_k + h_k w_k` with `h_k <= h`, `a_k` in
/// `[a_lo, a_hi]`, `a_hi < 2`, `|w_k| <= w`, and `s_k = sgn(x_k)` whenever `|x_k| > eta`
/// (`s_k` in `{-1, 0, 1}` otherwise):
/// `B = max((1 - a_lo)^+ eta + h (theta + w), h (theta + w) / (2 - a_hi))` is invariant and
/// `limsup |x_k| <= B`, provided `w <= theta` when `a_lo < 1` (with `w < theta` the excess
/// over `B` then falls by at least `h_min (theta - w)` per step with `a_k <= 1`, so it is
/// reached in finitely many steps when every `a_k <= 1`; steps with `a_k > 1` shrink it by
/// the factor `a_k - 1`, a geometric approach). For `a_lo >= 1` neither `s_k` nor `w < theta`
/// matters. Rounded up by a relative `1e-12` (its `f64` evaluation error is below `1e-15`).
///
/// ```
/// // dt = 1e-4, a = 2e-4, theta = 25, |w| <= 25, eta = 0: B = 2 dt theta = 5e-3
/// let b = ftofc_design_core::band::band(1e-4, (2e-4, 2e-4), 25.0, 25.0, 0.0).unwrap();
/// assert!((b - 5e-3).abs() < 1e-14);
/// ```
pub fn band(h: f64, (a_lo, a_hi): (f64, f64), theta: f64, w: f64, eta: f64) -> Option<f64> {
    let finite = [h, a_lo, a_hi, theta, w, eta].iter().all(|v| v.is_finite());
    if !finite || a_hi >= 2.0 || a_lo < 0.0 || (a_lo < 1.0 && w > theta) {
        return None;
    }
    let drive = h * (theta + w);
    let reach = (1.0 - a_lo).max(0.0) * eta + drive;
    let flip = drive / (2.0 - a_hi);
    Some(up(reach.max(flip)))
}

/// `v` rounded up by a relative `1e-12` (covers the few roundings of [`band`]).
fn up(v: f64) -> f64 {
    v * (1.0 + 1e-12)
}

/// The range `[a_lo, a_hi]` of `a = h (rho_c + k2)` after `T_c` for periods in `[h_lo, h_hi]`:
/// `rho_c = 0` (saturated, fixed) or in `[e/((1+e) T_c), 1/T_c)` (unbounded, docs/MATH.md
/// section 14).
pub(crate) fn a_range((h_lo, h_hi): (f64, f64), k2: f64, profile: Profile, t_c: f64) -> (f64, f64) {
    let rates = Rates(profile);
    let rho_lo = match profile {
        Profile::Unbounded => Rates(Profile::Saturated).sup(1, t_c),
        Profile::Saturated | Profile::Fixed => 0.0,
    };
    (h_lo * (k2 + rho_lo), h_hi * (k2 + rates.steady(t_c)))
}

/// The bands of `sigma` and `sigmah` of a design document after `max(T_o, T_c)` (docs/MATH.md
/// section 12, "The two bands"), for every period in `dt_range` (`dt` without one):
/// `sigmah` by [`band`] with `w = bound_Ehat`, `eta = 0` (it switches on its own sign);
/// `sigma` the smaller of [`band`] with `w = bound_E` and the certified `eta` (the sign of
/// `sigmah` is that of `sigma` once `|sigma| > eta`) and the `sigmah` band plus `eta`. Without
/// a verified `certificates.theta.sampled` (no certificates, no `sigma_S`, the unbounded
/// profile) both assume `|E|, |Ehat| <= theta` (`certified: false`); `sigma` then has a bound
/// only when `sigma = sigmah` (`p = 1`) or `a >= 1` throughout. A boundary layer (`phi > 0`):
/// neither (the band is set by `phi`).
///
/// ```
/// use ftofc_design_core::{band_bounds, design_str, EXAMPLE1_SPEC};
/// let b = band_bounds(&design_str(EXAMPLE1_SPEC, "example1.toml")?);
/// assert!(b.certified && b.sigmah.unwrap() < b.sigma.unwrap());
/// # Ok::<(), ftofc_design_core::Error>(())
/// ```
pub fn band_bounds(report: &DesignReport) -> BandBounds {
    let c = &report.controller;
    if c.phi > 0.0 {
        return BandBounds {
            sigma: None,
            sigmah: None,
            certified: false,
        };
    }
    let periods = longest_periods(report.dt, report.dt_range);
    let a = a_range(periods, c.k2, c.profile, c.t);
    let (h, theta) = (periods.1, c.theta);
    let sampled = report
        .certificates
        .as_ref()
        .and_then(|x| x.theta.sampled.as_ref())
        .filter(|s| s.verified)
        .and_then(|s| Some((s.bound_e?, s.bound_ehat?, s.eta?)));
    match sampled {
        Some(w) => {
            let (sigma, sigmah) = certified_bands(h, a, theta, w);
            BandBounds {
                sigma,
                sigmah,
                certified: true,
            }
        }
        None => {
            let sigmah = band(h, a, theta, theta, 0.0);
            let sigma = if report.p == 1 || a.0 >= 1.0 {
                sigmah
            } else {
                None
            };
            BandBounds {
                sigma,
                sigmah,
                certified: false,
            }
        }
    }
}

/// The certified bands `(sigma, sigmah)` from `(bound_E, bound_Ehat, eta)`
/// ([`band_bounds`]): `sigmah` by [`band`] with `w = bound_Ehat`, `eta = 0`; `sigma` the
/// smaller of [`band`] with `w = bound_E` and `eta`, and the `sigmah` band plus `eta`.
pub(crate) fn certified_bands(
    h: f64,
    a: (f64, f64),
    theta: f64,
    (w_e, w_hat, eta): (f64, f64, f64),
) -> (Option<f64>, Option<f64>) {
    let sigmah = band(h, a, theta, w_hat, 0.0);
    let direct = band(h, a, theta, w_e, eta);
    let via = sigmah.map(|b| up(b + eta));
    let sigma = match (direct, via) {
        (Some(x), Some(y)) => Some(x.min(y)),
        (x, y) => x.or(y),
    };
    (sigma, sigmah)
}

/// The shortest and the longest sampling period: the ends of `dt_range`, `dt` without one.
pub(crate) fn longest_periods(dt: f64, dt_range: Option<[f64; 2]>) -> (f64, f64) {
    let [lo, hi] = dt_range.unwrap_or([dt, dt]);
    (lo.min(dt), hi.max(dt))
}

/// The band of the switching variable at the single period `dt`, assuming `|Ehat| <= theta`
/// ([`band`] with `a = dt k2`, `w = theta`; `None` with a boundary layer or `dt k2 >= 2`).
/// Kept for `simulate` until it prints both bands of [`band_bounds`].
///
/// ```
/// // dt = 1e-4, k2 = 2, theta = 25: a = 2e-4, band 2 dt theta = 5e-3
/// let b = ftofc_design_core::sliding_band_bound(1e-4, 2.0, 25.0, 0.0).unwrap();
/// assert!((b - 5e-3).abs() < 1e-14);
/// ```
pub fn sliding_band_bound(dt: f64, k2: f64, theta: f64, phi: f64) -> Option<f64> {
    let a = dt * k2;
    (phi == 0.0).then(|| band(dt, (a, a), theta, theta, 0.0))?
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lemma's two regimes by hand: `a <= 1` gives `(1 - a) eta + h (theta + w)`,
    /// `1 < a < 2` gives `h (theta + w) / (2 - a)` whatever `eta`.
    #[test]
    fn lemma_regimes() {
        let close = |x: Option<f64>, y: f64| (x.unwrap() - y).abs() <= 2e-12 * y;
        assert!(close(
            band(0.01, (0.5, 0.5), 1.0, 0.5, 0.2),
            0.5 * 0.2 + 0.015
        ));
        assert!(close(band(0.01, (1.5, 1.5), 1.0, 0.5, 10.0), 0.015 / 0.5));
        // straddling 1: the larger of the two
        assert!(close(band(0.01, (0.9, 1.9), 1.0, 0.5, 1.0), 0.015 / 0.1));
        assert!(band(0.01, (2.0, 2.0), 1.0, 0.5, 0.0).is_none());
        // w > theta with a < 1: no lemma; with a >= 1 it holds
        assert!(band(0.01, (0.5, 0.5), 1.0, 1.5, 0.0).is_none());
        assert!(close(band(0.01, (1.5, 1.5), 1.0, 1.5, 0.0), 0.025 / 0.5));
    }

    #[test]
    fn a_range_by_profile() {
        let (lo, hi) = a_range((1e-3, 2e-3), 100.0, Profile::Saturated, 5.0);
        assert_eq!((lo, hi), (0.1, 0.2));
        let (lo, hi) = a_range((1e-3, 1e-3), 100.0, Profile::Unbounded, 5.0);
        let e = std::f64::consts::E;
        assert!((lo - 1e-3 * (100.0 + e / ((1.0 + e) * 5.0))).abs() < 1e-15);
        assert!((hi - 1e-3 * 100.2).abs() < 1e-15);
    }
}
