//! `simulate --float f32`: the `float = f32` generated observer run beside the closed loop on
//! the same `y` and `u` ([`ftofc_sim::shadow`]) against the round-off bound of the design
//! report (`certificates.sampled.roundoff`, docs/MATH.md section 12).

use ftofc_design_core::roundoff::{drift_bound, U_F32, U_F64};
use ftofc_sim::scenario::Scenario;
use ftofc_sim::shadow::Drift;

/// `f32 deviation (...): measured X (bound Y)`: `max_k |xih_f32 - xih_f64|_inf` of the run
/// (`d`, measured with [`ftofc_sim::SimConfig::shadow_f32`]) against the sum of the `f32` and
/// the `f64` [`drift_bound`] for the run's magnitudes (each bounds that observer against exact
/// arithmetic, so their difference is within the sum).
pub(crate) fn f32_line(sc: &Scenario, d: &Drift) -> String {
    let r = &sc.report;
    let bound = r.certificates.as_ref().and_then(|c| {
        let at = |u| {
            let (o, s) = (&r.observer, &c.sampled);
            drift_bound(s, &o.gain_polynomials, &o.l, r.dt, u, &d.magnitudes)
        };
        Some(at(U_F32)? + at(U_F64)?)
    });
    let bound = match bound {
        Some(b) => format!("bound {b:.3e}"),
        None => "no bound: the sampled observer certificate is not verified".to_string(),
    };
    format!(
        "f32 deviation (the f32 generated observer beside the f64 controller on the same y, u, {} samples, max |xih_f32 - xih_f64|_inf): measured {:.3e} ({bound})",
        d.samples, d.deviation
    )
}
