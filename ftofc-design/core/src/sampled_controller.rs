//! The Euler-sampled sliding loop (docs/MATH.md section 12): the linear part of
//! `sigma_{k+1} = (1 - a_k) sigma_k - dt theta sw(sigmah_k) + dt E_k`,
//! `a_k = dt (rho_c + k2)` (plus `dt theta / phi` inside a boundary layer `phi > 0`), is
//! non-expanding (`|1 - a| <= 1`, with a sign flip per step for `1 < a < 2`) for every
//! `rho_c` in `{0} u [1/(2T_c), e/((1+e) T_c))` iff `a < 2` at the closure's top `rho_max = e/((1+e) T_c)` (the lower end `a >= 0` holds since
//! `k2, theta >= 0`). Decided exactly on the spec's decimals with a rigorous enclosure of
//! `e/(1+e)`, at the longest period of `dt_range`; the band it reports is [`crate::band`]'s.

use crate::checks::Check;
use crate::profile::Rates;
use crate::rational::{from_decimal_f64, q_int, Q};
use crate::spec::Spec;
use num_traits::Zero;

/// The largest `a = dt (rho_c + k2 [+ theta/phi])` over the `rho_c` range (its closure), in
/// floating point, for reports.
fn a_max_f64(rates: Rates, dt: f64, t_c: f64, k2: f64, theta: f64, phi: f64) -> f64 {
    let layer = if phi > 0.0 { theta / phi } else { 0.0 };
    dt * (rates.sup(1, t_c) + k2 + layer)
}

/// `a < 2` at `rho_max` and the longest period `h`, exactly:
/// `sup T_c rho_c < T_c (2/h - k2 - theta/phi)` (`e/(1+e)` for the saturated profile,
/// docs/MATH.md section 14 for the others).
fn decide(spec: &Spec, h: &Q) -> Option<bool> {
    let c = &spec.controller;
    let mut room = q_int(2) / h - &c.k2.exact;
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

/// The longest sampling period the design admits (`dt_range`'s upper end, else `dt`), as an
/// `f64` and as the exact decimal the spec wrote.
fn longest_period(spec: &Spec) -> (f64, Q) {
    match spec.dt_range {
        Some([_, hi]) if hi > spec.dt.value => (
            hi,
            from_decimal_f64(hi).unwrap_or_else(|| spec.dt.exact.clone()),
        ),
        _ => (spec.dt.value, spec.dt.exact.clone()),
    }
}

/// The `sampled controller` check: fails when `dt (rho_c + k2)` (plus `dt theta / phi` with a
/// boundary layer) reaches 2 anywhere on the exact `rho_c` range at the longest period `h` of
/// `dt_range` (`dt` without one): `a` grows with the period, so `h` decides for every period
/// of the range (docs/MATH.md sections 12, 13).
pub(crate) fn sampled_controller_check(spec: &Spec) -> Check {
    let c = &spec.controller;
    let (h, h_exact) = longest_period(spec);
    let t_c = c.t.value;
    let (k2, theta, phi) = (c.k2.value, c.theta.value, c.phi.value);
    let rates = Rates(c.profile);
    let a = a_max_f64(rates, h, t_c, k2, theta, phi);
    let verdict = decide(spec, &h_exact);
    let what = if phi > 0.0 {
        "dt (rho_c + k2 + theta/phi)"
    } else {
        "dt (rho_c + k2)"
    };
    let ranged = h > spec.dt.value;
    let at = if ranged {
        format!(" at the longest period dt_range[1] = {h:e}")
    } else {
        String::new()
    };
    let h_lo = spec.dt_range.map_or(spec.dt.value, |[lo, _]| lo);
    let sw = crate::band::a_range((h_lo, h), k2, c.profile, t_c);
    let band = match crate::band::band(h, sw, theta, theta, 0.0) {
        Some(b) if phi == 0.0 => format!("; band of the switching variable |sigmah| <= {b:.3e} after T_c if |Ehat| <= theta (docs/MATH.md section 12; the certified bands are in the sampled theta bound)"),
        _ if phi > 0.0 => format!("; boundary layer phi = {phi}: band set by phi"),
        _ => String::new(),
    };
    let (passed, rel) = match verdict {
        Some(true) => (true, "<"),
        Some(false) => (false, ">="),
        None => (false, "undecided against"),
    };
    let hint = (!passed).then(|| hint(h, a, k2, theta, phi, what, ranged));
    Check::new(
        "sampled controller",
        passed,
        format!(
            "max {what} = {a:.4e} {rel} 2 over rho_c in {}{at} (exact): the Euler-sampled sliding variable's linear factor 1 - {what} stays in (-1, 1]{band}",
            rates.range_text("T_c"),
        ),
    )
    .with_hint(hint)
}

/// The hint of a failing `sampled controller` check, `a = max dt (rho_c + k2 + theta/phi)`:
/// the largest `k2` at this `dt` when one exists (`k2 >= 0`); otherwise, with a boundary layer
/// whose `theta/phi` alone leaves no room, the smallest `phi` with `k2` kept; and the largest
/// `dt` (the upper end of `dt_range`, when `ranged`) for these gains; `dt` is the longest
/// period.
fn hint(dt: f64, a: f64, k2: f64, theta: f64, phi: f64, what: &str, ranged: bool) -> String {
    let period = if ranged { "longest period" } else { "dt" };
    let layer = if phi > 0.0 { theta / phi } else { 0.0 };
    let rho = a / dt - k2 - layer;
    let k2_max = 2.0 / dt - rho - layer;
    let change = if k2_max > 0.0 {
        format!("k2 < {} at this {period}", sci(k2_max, false))
    } else if phi > 0.0 && 2.0 / dt - rho - k2 > 0.0 {
        format!(
            "phi > {} at this {period} and k2 (theta/phi leaves no room for any k2 >= 0)",
            sci(theta / (2.0 / dt - rho - k2), true)
        )
    } else {
        format!("no k2 >= 0 at this {period}")
    };
    let longest = if ranged { "dt_range[1]" } else { "dt" };
    format!(
        "keep {what} < 2: {change}, or {longest} < {} for these gains",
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

    /// `dt k2 = 1.5` at `dt` but 3 at `dt_range[1] = 2e-4`: fails there, and the hinted `k2`
    /// and period pass by fresh checks (`2/h - rho_max = 9999.85...` for `h = 2e-4`).
    #[test]
    fn decided_at_the_longest_period() {
        let ranged = |k2: &str, hi: &str| {
            let text = format!(
                "name = \"s\"\np = 2\ndt = 1e-4\ndt_range = [5e-5, {hi}]\n[observer]\nT = 5.0\nL = [9.0, 26.0, 24.0]\n[controller]\nT = 5.0\na = [1.0]\nk2 = {k2}\ntheta = 25.0\n"
            );
            sampled_controller_check(&parse_spec(&text, "t.toml").unwrap())
        };
        assert!(sampled_controller_check(&spec("1e-4", "15000", "0.0")).passed);
        let bad = ranged("15000", "2e-4");
        let h = bad.hint.clone().expect("a hint");
        assert!(
            !bad.passed && bad.detail.contains("dt_range[1] = 2e-4"),
            "{}",
            bad.detail
        );
        let num = |key: &str| -> f64 {
            let at = h.find(key).expect(&h) + key.len();
            h[at..]
                .split_whitespace()
                .next()
                .unwrap()
                .trim_end_matches(',')
                .parse()
                .unwrap()
        };
        let (k2, hi) = (num("k2 < "), num("dt_range[1] < "));
        let exact_k2 = 2.0 / 2e-4 - std::f64::consts::E / ((1.0 + std::f64::consts::E) * 5.0);
        assert!(k2 <= exact_k2 && exact_k2 - k2 < 1.0, "{h}");
        assert!(ranged(&format!("{k2:e}"), "2e-4").passed);
        assert!(ranged("15000", &format!("{hi:e}")).passed);
        assert!(!ranged("15000", &format!("{:e}", hi * 1.01)).passed);
    }
}
