//! `simulate --float f32`: the `float = f32` generated observer replayed open loop on the run's
//! `y` and `u` ([`ftofc_sim::replay::replay_f32`]) against the round-off bound of the design
//! report (`certificates.sampled.roundoff`, docs/MATH.md section 12).

use ftofc_design_core::roundoff::{drift_bound, U_F32, U_F64};
use ftofc_design_core::Error;
use ftofc_sim::scenario::Scenario;
use ftofc_sim::Trajectory;

/// `f32 deviation (...): measured X (bound Y)`: `max_k |xih_f32 - xih_f64|_inf` of the replay
/// against the sum of the `f32` and the `f64` [`drift_bound`] for the replay's magnitudes (each
/// bounds that observer against exact arithmetic, so their difference is within the sum). `traj` is the run's; it
/// is re-run with every sample recorded when `sc` recorded fewer.
///
/// # Errors
/// The re-run's error or the generated constructor's.
pub(crate) fn f32_line(sc: &Scenario, origin: &str, traj: &Trajectory) -> Result<String, Error> {
    let full;
    let traj = if sc.config.record_every == 1 {
        traj
    } else {
        let mut every = sc.clone();
        every.config.record_every = 1;
        full = every.run(origin)?.trajectory;
        &full
    };
    let numeric = |what: String| Error::Numeric {
        origin: origin.to_string(),
        what,
    };
    let d = ftofc_sim::replay::replay_f32(
        &sc.design,
        traj,
        sc.plant.nominal_gain(),
        sc.report.controller.b0,
        sc.config.observer_start,
    )
    .map_err(|e| numeric(e.to_string()))?;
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
    Ok(format!(
        "f32 deviation (the f64 run's y, u replayed into the f32 and the f64 generated observer, {} samples, max |xih_f32 - xih_f64|_inf): measured {:.3e} ({bound})",
        d.samples, d.deviation
    ))
}
