//! The spec's setpoint and timing keys (issue 14): the measured-period range `dt_range`, the
//! slew limit `controller.du_max`, the reference's derivative bounds `[reference]` and the
//! simulation's `plant.observer_start`.

/// `[reference]`: what is known of the setpoint `r(t)` firmware tracks.
///
/// ```toml
/// [reference]
/// rate_bounds = [1.0, 1.0, 1.0]   # |r'|, |r''|, ..., |r^(p+1)| <= these (p + 1 values)
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceSpec {
    /// Bounds on `|r^(i)|` for `i = 1..=p+1` (finite, `>= 0`).
    pub rate_bounds: Vec<f64>,
}

impl ReferenceSpec {
    /// What `step_tracking` adds to `sigma_S`: the bound on `|r^(p+1)|` (docs/MATH.md section
    /// 13; the tracking error's disturbance is `Delta - r^(p)`).
    pub fn sigma_s_increment(&self) -> f64 {
        self.rate_bounds.last().copied().unwrap_or(0.0)
    }
}

/// How the simulation starts the observer (`plant.observer_start`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ObserverStart {
    /// Estimates zero (the generated `reset`).
    #[default]
    Zero,
    /// `xi_1` from the first measurement, the rest zero (the generated `reset_to(y0)`).
    Measured,
}
