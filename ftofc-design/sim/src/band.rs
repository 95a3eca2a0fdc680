//! The measured discrete sliding band (docs/MATH.md section 12): the largest `|sigmah|` over the
//! last 10 % of a run, `sigmah = xih_p + a_1 y + a_2 xih_2 + ... + a_{p-1} xih_{p-1}` (the
//! switching variable of section 5; `p = 1`: `y`), recomputed from the recorded rows.

use crate::trajectory::Trajectory;
use ftofc_design_core::DesignReport;

/// The measured sliding band of a run beside its bound: what `simulate` prints as
/// `sliding band: measured X (bound Y)`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SlidingBand {
    /// [`measured_band`] of the recorded rows (`None`: no rows, `p = 1`, a non-finite value).
    pub measured: Option<f64>,
    /// The discrete sliding band `2 dt theta / min(1, 2 - dt k2)`
    /// ([`sliding_band_bound`](ftofc_design_core::sliding_band_bound)); `None` with a boundary
    /// layer `phi > 0` or when `dt k2 >= 2`.
    pub bound: Option<f64>,
    /// The controller's boundary layer `phi` (0: the sign function).
    pub phi: f64,
}

/// The [`SlidingBand`] of a run of the design `report` that recorded `traj`.
pub fn sliding_band(report: &DesignReport, traj: &Trajectory) -> SlidingBand {
    let c = &report.controller;
    SlidingBand {
        measured: measured_band(traj, &c.a),
        bound: ftofc_design_core::sliding_band_bound(report.dt, c.k2, c.theta, c.phi),
        phi: c.phi,
    }
}

/// The largest `|sigmah|` over the recorded rows with `t >= 0.9 t_last`, for the surface
/// coefficients `a` (`p - 1` values); `None` without rows (or with a non-finite value there).
///
/// ```
/// use ftofc_sim::{band::measured_band, simulate, Chain, DisturbanceSpec, OutputFeedback, SimConfig};
/// /// `u = -y` on `x' = u`: p = 1, sigmah = y = (1 - dt)^k, largest over the last 10 %: at t = 0.9.
/// struct P;
/// impl OutputFeedback for P {
///     fn step(&mut self, y: f64) -> f64 { -y }
///     fn estimates(&self, out: &mut [f64]) { out[..2].fill(0.0) }
///     fn reset(&mut self) {}
/// }
/// let plant = Chain::new(1, 1.0).unwrap();
/// let r = simulate(&plant, &mut P, &DisturbanceSpec::None, &[1.0], &SimConfig::new(0.1, 10.0)).unwrap();
/// let b = measured_band(&r.trajectory, &[]).unwrap();
/// assert!((b - 0.9f64.powi(90)).abs() < 1e-15);
/// ```
pub fn measured_band(traj: &Trajectory, a: &[f64]) -> Option<f64> {
    let p = traj.order().checked_sub(1)?;
    if traj.is_empty() || p == 0 || a.len() + 1 != p {
        return None;
    }
    let xh = 3 + traj.state_dim();
    let t_last = traj.row(traj.len() - 1)[0];
    let mut worst: Option<f64> = None;
    for r in traj.rows().filter(|r| r[0] >= 0.9 * t_last) {
        let mut s = if p == 1 { r[1] } else { r[xh + p - 1] };
        if p > 1 {
            s += a[0] * r[1];
            for (i, ai) in a.iter().enumerate().skip(1) {
                s += ai * r[xh + i];
            }
        }
        if !s.is_finite() {
            return None;
        }
        worst = Some(worst.map_or(s.abs(), |w: f64| w.max(s.abs())));
    }
    worst
}
