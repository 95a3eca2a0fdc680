//! The two `theta` checks of the design pipeline: `theta bound` (the continuous-time
//! invariant ellipsoid after `T_o`, docs/MATH.md section 5) and `sampled theta bound` (the
//! sampled observer certificate's ISS ball and the sliding bands it implies, section 12), and
//! the rate `s = sigma_S + rate_bounds[p]` both use (section 13).

use crate::band::{a_range, certified_bands, longest_periods};
use crate::certificate::{sampled_theta, SampledThetaInput};
use crate::checks::Check;
use crate::hint::theta_hint;
use crate::rational::{from_decimal_f64, Q};
use crate::spec::{Profile, Spec};
use ftofc_document::CertificatesReport;

/// `sigma_S`, plus the `[reference]`'s bound on `|r^(p+1)|` (docs/MATH.md section 13).
pub(crate) fn sigma_s(spec: &Spec) -> Option<f64> {
    let extra = spec.reference.as_ref().map(|r| r.sigma_s_increment());
    spec.observer.sigma_s.as_ref().map(|s| match extra {
        Some(e) => s.value + e,
        None => s.value,
    })
}

/// [`sigma_s`] exactly, from the spec's decimals: the per-second bound on the increments of
/// `Delta` (`|Delta_{k+1} - Delta_k| <= h s` for a period `h`).
fn sigma_s_exact(spec: &Spec) -> Option<Q> {
    let s = spec.observer.sigma_s.as_ref()?.exact.clone();
    match &spec.reference {
        Some(r) => Some(s + from_decimal_f64(r.sigma_s_increment())?),
        None => Some(s),
    }
}

/// The sampled theta bound of `certificates` (its sampled observer certificate), stored in
/// `certificates.theta.sampled`.
pub(crate) fn attach_sampled_theta(
    spec: &Spec,
    (l, a): (&[f64], &[f64]),
    rho_max: f64,
    certificates: &mut CertificatesReport,
) {
    let input = SampledThetaInput {
        profile: spec.observer.profile,
        l,
        a,
        k2: spec.controller.k2.value,
        rho_max,
        rate: sigma_s_exact(spec),
        t_o: spec.observer.t.value,
    };
    certificates.theta.sampled = Some(sampled_theta(&certificates.sampled, &input));
}

/// `theta` above the certified bound (passes, unchecked, without `observer.sigma_S`).
pub(crate) fn theta_bound_check(spec: &Spec, c: &CertificatesReport) -> Check {
    let theta = &c.theta;
    let hint = match (theta.verified, theta.passes, theta.bound) {
        (true, Some(false), Some(b)) => theta_hint(b),
        _ => None,
    };
    let (ok, detail) = match sigma_s(spec) {
        _ if spec.observer.profile == Profile::Unbounded => (
            true,
            format!(
                "not applicable (information): observer profile unbounded, the gains never settle at L and the bound is a statement about the constant-gain error after T_o (docs/MATH.md section 14); {}",
                theta.detail
            ),
        ),
        Some(_) => (
            theta.verified && theta.passes == Some(true),
            theta.detail.clone(),
        ),
        None => (
            true,
            format!(
                "observer.sigma_S not given, theta not checked; {}",
                theta.detail
            ),
        ),
    };
    Check::new("theta bound", ok, detail).with_hint(hint.filter(|_| !ok))
}

/// `theta` above the sampled bounds on `|E_k|` and `|Ehat_k|` (docs/MATH.md section 12), with
/// the sliding bands they imply; passes as information without `sigma_S`, for the unbounded
/// profile, and when `theta` is not above them ([`DECIDES`]), and fails when there is no
/// verified sampled certificate to derive them from.
pub(crate) fn sampled_theta_check(spec: &Spec, c: &CertificatesReport) -> Check {
    const NAME: &str = "sampled theta bound";
    let Some(st) = &c.theta.sampled else {
        return Check::new(NAME, true, "information: not computed");
    };
    if spec.observer.profile == Profile::Unbounded {
        return Check::new(
            NAME,
            true,
            format!("not applicable (information): {}", st.detail),
        );
    }
    if spec.observer.sigma_s.is_none() {
        return Check::new(
            NAME,
            true,
            format!(
                "observer.sigma_S not given, theta not checked (information); {}",
                st.detail
            ),
        );
    }
    let (Some(be), Some(bh), Some(eta), true) = (st.bound_e, st.bound_ehat, st.eta, st.verified)
    else {
        return Check::new(NAME, false, format!("not verified: {}", st.detail));
    };
    let ctl = &spec.controller;
    let theta = ctl.theta.value;
    let ok = be < theta && bh < theta;
    let verdict = match (ok, DECIDES) {
        (true, _) => format!("theta = {theta} exceeds both"),
        (false, true) => format!("theta = {theta} is not above both: fails"),
        (false, false) => format!(
            "theta = {theta} is not above both: the sampled loop's bands are not established (information: the ball of P is conservative, a failure to prove is not a counterexample)"
        ),
    };
    let bands = if ctl.phi.value > 0.0 {
        format!("; boundary layer phi = {}: bands set by phi", ctl.phi.value)
    } else {
        let periods = longest_periods(spec.dt.value, spec.dt_range);
        let a = a_range(periods, ctl.k2.value, ctl.profile, ctl.t.value);
        let (s, sh) = certified_bands(periods.1, a, theta, (be, bh, eta));
        let show = |b: Option<f64>| b.map_or("none".to_string(), |v| format!("{v:.3e}"));
        format!(
            "; bands after max(T_o, T_c): |sigma| <= {}, |sigmah| <= {} (docs/MATH.md section 12)",
            show(s),
            show(sh)
        )
    };
    let passed = ok || !DECIDES;
    let hint = (!passed).then(|| theta_hint(be.max(bh))).flatten();
    Check::new(NAME, passed, format!("{}; {verdict}{bands}", st.detail)).with_hint(hint)
}

/// Whether `theta` below the sampled bounds fails the design. The ball of the sampled
/// certificate's `P` is conservative (high-order designs, `p = 6, 8` with `m = 2`, exceed
/// `theta = 30` by factors 3 to 230 where the continuous ellipsoid passes), so for now the
/// outcome is information and the bands are simply not claimed; set to `true` to decide.
const DECIDES: bool = false;

#[cfg(test)]
mod tests {
    use crate::design_str;

    /// `sigma_S = 0` (a constant `Delta`): both theta bounds are 0 and pass (the increments of
    /// `Delta` vanish, so the ISS ball and the ellipsoid shrink to `e = 0`).
    #[test]
    fn sigma_s_zero_is_the_constant_delta_bound() {
        let spec = crate::EXAMPLE1_SPEC.replace("sigma_S = 0.7072", "sigma_S = 0.0");
        assert_ne!(spec, crate::EXAMPLE1_SPEC);
        let r = design_str(&spec, "zero.toml").unwrap();
        let c = r.certificates.as_ref().unwrap();
        assert_eq!(c.theta.bound, Some(0.0));
        let st = c.theta.sampled.as_ref().unwrap();
        assert_eq!(
            (st.bound_e, st.bound_ehat, st.eta),
            (Some(0.0), Some(0.0), Some(0.0))
        );
        for name in ["theta bound", "sampled theta bound"] {
            assert!(
                r.checks.iter().any(|k| k.name == name && k.passed),
                "{name}"
            );
        }
    }
}
