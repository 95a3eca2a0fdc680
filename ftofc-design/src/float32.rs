//! `simulate --float f32`: the `float = f32` generated observer run beside the closed loop on
//! the same `y` and `u` ([`ftofc_sim::shadow`]) against the round-off bound of the design
//! report (`certificates.sampled.roundoff`, docs/MATH.md section 12).

use ftofc_sim::scenario::Scenario;
use ftofc_sim::shadow::{drift_bound, Drift};

/// `f32 deviation (...): measured X (bound Y)`: `max_k |xih_f32 - xih_f64|_inf` of the run
/// (`d`, measured with [`ftofc_sim::SimConfig::shadow_f32`]) against [`drift_bound`] (the sum
/// of the `f32` and the `f64` round-off bounds for the run's magnitudes).
pub(crate) fn f32_line(sc: &Scenario, d: &Drift) -> String {
    let bound = drift_bound(&sc.report, d);
    let bound = match bound {
        Some(b) => format!("bound {b:.3e}"),
        None => "no bound: the sampled observer certificate is not verified".to_string(),
    };
    format!(
        "f32 deviation (the f32 generated observer beside the f64 controller on the same y, u, {} samples, max |xih_f32 - xih_f64|_inf): measured {:.3e} ({bound})",
        d.samples, d.deviation
    )
}
