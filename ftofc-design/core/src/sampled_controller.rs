//! The Euler-sampled sliding loop (docs/MATH.md section 12): the linear part of
//! `sigma_{k+1} = (1 - a_k) sigma_k - dt theta sw(sigmah_k) + dt E_k`,
//! `a_k = dt (rho_c + k2)` (plus `dt theta / phi` inside a boundary layer `phi > 0`), is
//! non-expanding without sign flips for every `rho_c` in `{0} u [1/(2T_c), e/((1+e) T_c))` iff
//! `a < 2` at the closure's top `rho_max = e/((1+e) T_c)` (the lower end `a >= 0` holds since
//! `k2, theta >= 0`). Decided exactly on the spec's decimals with a rigorous enclosure of
//! `e/(1+e)`, and the discrete sliding band it implies.

use crate::checks::Check;
use crate::profile::Rates;
use crate::rational::{q_int, Q};
use crate::spec::Spec;
use num_traits::Zero;

/// The largest `a = dt (rho_c + k2 [+ theta/phi])` over the `rho_c` range (its closure), in
/// floating point, for reports.
fn a_max_f64(rates: Rates, dt: f64, t_c: f64, k2: f64, theta: f64, phi: f64) -> f64 {
    let layer = if phi > 0.0 { theta / phi } else { 0.0 };
    dt * (rates.sup(1, t_c) + k2 + layer)
}

/// Bound on the discrete sliding band `|sigma|` after the reaching phase, with `|E| <= theta`
/// (what the design requires of `theta`): `dt (theta + theta) / min(1, 2 - a)` for the
/// switching law `sgn` with `a = dt k2` (after `T_c`, `rho_c = 0`); `None` when `a >= 2` or
/// with a boundary layer (`phi > 0`: the band is then set by `phi`, not by `dt`).
///
/// ```
/// // dt = 1e-4, k2 = 2, theta = 25: a = 2e-4, band 2 dt theta = 5e-3
/// let b = ftofc_design_core::sliding_band_bound(1e-4, 2.0, 25.0, 0.0).unwrap();
/// assert!((b - 5e-3).abs() < 1e-15);
/// ```
pub fn sliding_band_bound(dt: f64, k2: f64, theta: f64, phi: f64) -> Option<f64> {
    let a = dt * k2;
    (phi == 0.0 && a < 2.0).then(|| dt * 2.0 * theta / (2.0 - a).min(1.0))
}

/// `a < 2` at `rho_max`, exactly: `sup T_c rho_c < T_c (2/dt - k2 - theta/phi)` (`e/(1+e)`
/// for the saturated profile, docs/MATH.md section 14 for the others).
fn decide(spec: &Spec) -> Option<bool> {
    let c = &spec.controller;
    let mut room = q_int(2) / &spec.dt.exact - &c.k2.exact;
    if !c.phi.exact.is_zero() {
        room -= &c.theta.exact / &c.phi.exact;
    }
    let q: Q = &c.t.exact * room;
    let enc = Rates(c.profile).factor_enclosure();
    if enc.hi < q {
        Some(true)
    } else if enc.lo >= q {
        Some(false)
    } else {
        None
    }
}

/// The `sampled controller` check: fails when `dt (rho_c + k2)` (plus `dt theta / phi` with a
/// boundary layer) reaches 2 anywhere on the exact `rho_c` range.
pub(crate) fn sampled_controller_check(spec: &Spec) -> Check {
    let c = &spec.controller;
    let (dt, t_c) = (spec.dt.value, c.t.value);
    let (k2, theta, phi) = (c.k2.value, c.theta.value, c.phi.value);
    let rates = Rates(c.profile);
    let a = a_max_f64(rates, dt, t_c, k2, theta, phi);
    let verdict = decide(spec);
    let what = if phi > 0.0 {
        "dt (rho_c + k2 + theta/phi)"
    } else {
        "dt (rho_c + k2)"
    };
    let band = match sliding_band_bound(dt, k2 + rates.steady(t_c), theta, phi) {
        Some(b) => format!("; discrete sliding band |sigma| <= {b:.3e} after T_c (2 dt theta / min(1, 2 - dt k2), |E| <= theta)"),
        None if phi > 0.0 => format!("; boundary layer phi = {phi}: band set by phi"),
        None => String::new(),
    };
    let (passed, rel) = match verdict {
        Some(true) => (true, "<"),
        Some(false) => (false, ">="),
        None => (false, "undecided against"),
    };
    let hint = (!passed).then(|| hint(dt, a, k2, theta, phi, what));
    Check::new(
        "sampled controller",
        passed,
        format!(
            "max {what} = {a:.4e} {rel} 2 over rho_c in {} (exact): the Euler-sampled sliding variable's linear factor 1 - {what} stays in (-1, 1]{band}",
            rates.range_text("T_c"),
        ),
    )
    .with_hint(hint)
}

/// The hint of a failing `sampled controller` check, `a = max dt (rho_c + k2 + theta/phi)`:
/// the largest `k2` at this `dt` when one exists (`k2 >= 0`); otherwise, with a boundary layer
/// whose `theta/phi` alone leaves no room, the smallest `phi` with `k2` kept; and the largest
/// `dt` for these gains.
fn hint(dt: f64, a: f64, k2: f64, theta: f64, phi: f64, what: &str) -> String {
    let layer = if phi > 0.0 { theta / phi } else { 0.0 };
    let rho = a / dt - k2 - layer;
    let k2_max = 2.0 / dt - rho - layer;
    let change = if k2_max > 0.0 {
        format!("k2 < {} at this dt", sci(k2_max, false))
    } else if phi > 0.0 && 2.0 / dt - rho - k2 > 0.0 {
        format!(
            "phi > {} at this dt and k2 (theta/phi leaves no room for any k2 >= 0)",
            sci(theta / (2.0 / dt - rho - k2), true)
        )
    } else {
        "no k2 >= 0 at this dt".to_string()
    };
    format!(
        "keep {what} < 2: {change}, or dt < {} for these gains",
        sci(2.0 * dt / a, false)
    )
}

/// `v` to 5 significant digits (`{:.4e}`), rounded up (`up`, for a lower bound) or down, so
/// the printed bound is on the safe side.
fn sci(v: f64, up: bool) -> String {
    let s = format!("{v:.4e}");
    let printed: f64 = s.parse().unwrap_or(v);
    if (up && printed < v) || (!up && printed > v) {
        format!("{:.4e}", v * if up { 1.0 + 1e-4 } else { 1.0 - 1e-4 })
    } else {
        s
    }
}

/// `a_max` as an `f64` from the exact decision's inputs (tests).
#[cfg(test)]
fn a_of(spec: &Spec) -> f64 {
    let c = &spec.controller;
    a_max_f64(
        Rates(c.profile),
        spec.dt.value,
        c.t.value,
        c.k2.value,
        c.theta.value,
        c.phi.value,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::parse_spec;

    fn spec(dt: &str, k2: &str, phi: &str) -> Spec {
        let text = format!(
            "name = \"s\"\np = 2\ndt = {dt}\n[observer]\nT = 5.0\nL = [9.0, 26.0, 24.0]\n[controller]\nT = 5.0\na = [1.0]\nk2 = {k2}\ntheta = 25.0\nphi = {phi}\n"
        );
        parse_spec(&text, "t.toml").unwrap()
    }

    #[test]
    fn huge_k2_fails_and_example_passes() {
        assert!(sampled_controller_check(&spec("1e-4", "2.0", "0.0")).passed);
        let bad = sampled_controller_check(&spec("1e-4", "1e12", "0.0"));
        assert!(
            !bad.passed && bad.hint.as_deref().is_some_and(|h| h.contains("k2 <")),
            "{}",
            bad.detail
        );
    }

    /// At the boundary: dt (rho_max + k2) = 2 exactly needs k2 = 2/dt - rho_max, irrational;
    /// k2 just below the f64 boundary passes, just above fails (rho_max = 0.146211... for T_c = 5).
    #[test]
    fn boundary_is_decided_exactly() {
        let rho = std::f64::consts::E / ((1.0 + std::f64::consts::E) * 5.0);
        // dt = 0.5: 2/dt = 4, boundary k2 = 4 - rho = 3.853788...
        assert!(sampled_controller_check(&spec("0.5", "3.8537", "0.0")).passed);
        assert!(!sampled_controller_check(&spec("0.5", "3.8538", "0.0")).passed);
        assert!((a_of(&spec("0.5", "3.8537", "0.0")) - 0.5 * (rho + 3.8537)).abs() < 1e-15);
    }

    #[test]
    fn boundary_layer_counts_theta_over_phi() {
        // theta/phi = 25/1e-3 = 25000; dt = 1e-4: a = 2.5 + ... >= 2
        assert!(!sampled_controller_check(&spec("1e-4", "2.0", "1e-3")).passed);
        assert!(sampled_controller_check(&spec("1e-4", "2.0", "0.1")).passed);
    }

    /// theta/phi = 25/1e-3 = 25000 > 2/dt = 20000: no k2 helps; the hinted phi (with k2 = 2)
    /// passes and 1 % less fails, by fresh checks.
    #[test]
    fn phi_hint_when_the_layer_leaves_no_room() {
        let bad = sampled_controller_check(&spec("1e-4", "2.0", "1e-3"));
        let h = bad.hint.expect("a hint");
        let at = h.find("phi > ").expect(&h) + "phi > ".len();
        let phi: f64 = h[at..].split_whitespace().next().unwrap().parse().unwrap();
        // rho_c + k2 < 2/dt - 25/phi: phi > 25 / (20000 - 2 - 0.1462...) = 1.2502e-3
        let exact = 25.0 / (2e4 - 2.0 - 0.146_211_7);
        assert!(phi >= exact && phi - exact < 2e-7, "{h}");
        let down = format!("{:e}", phi * 0.99);
        assert!(sampled_controller_check(&spec("1e-4", "2.0", &format!("{phi:e}"))).passed);
        assert!(!sampled_controller_check(&spec("1e-4", "2.0", &down)).passed);
    }

    #[test]
    fn band_bound_formula() {
        // a = dt k2 = 1.5 > 1: band 2 dt theta / (2 - 1.5)
        let b = sliding_band_bound(0.01, 150.0, 1.0, 0.0).unwrap();
        assert!((b - 0.02 / 0.5).abs() < 1e-15);
        assert!(sliding_band_bound(0.01, 250.0, 1.0, 0.0).is_none());
        assert!(sliding_band_bound(0.01, 1.0, 1.0, 0.1).is_none());
    }
}
