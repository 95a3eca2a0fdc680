//! Example 2's one-link manipulator.

use super::{Plant, PlantContext};
use crate::error::{finite, positive, SimError};
use crate::rng::SplitMix64;

/// Parameters of the one-link manipulator of Example 2 (docs/MATH.md section 6).
///
/// `M a'' + (1 + r) (F(a, a') + G(a)) = tau - tau_d(t) + Xi(t - T_f) Lambda(t) + M d(t)` with
/// - `F = friction_viscous a' + friction_cos cos(3 a)` (printed: `0.8 a' + 1.2 cos(3a)`),
/// - `G = gravity sin(a)` **[reading]**: the printed gravity term is illegible; we take the
///   pendulum torque `m g l sin(a)` with `m = 1 kg`, `l = 1 m`, `g = 9.81 m/s^2`, i.e.
///   `gravity = 9.81 N m`,
/// - `tau_d = 1.2 sin(0.95 t)`, `Lambda = 2 cos(0.8 t)`,
/// - fault profile `Xi(s) = 0` for `s < 0`, `1 - e^{-s}` after, onset `T_f = fault_time`,
/// - `r = uncertainty` in `[0, 1]` **[reading]**: the true friction and gravity exceed the
///   nominal ones by the factor `1 + r`; [`ManipulatorParams::with_seeded_uncertainty`] draws
///   it uniformly from a seed.
///
/// The output is the angle `a`; Example 2's reference `y_r = cos t` is supplied by the
/// harness ([`crate::reference_of`]), not by the model. The nominal input gain is `b0 = 1 / M`, so `tau = M u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ManipulatorParams {
    /// Inertia `M` in kg m^2 (printed 32), `> 0`.
    pub inertia: f64,
    /// Viscous friction coefficient in N m s (printed 0.8).
    pub friction_viscous: f64,
    /// Amplitude of the `cos(3a)` friction term in N m (printed 1.2).
    pub friction_cos: f64,
    /// Gravity torque amplitude `m g l` in N m (our reading: 9.81).
    pub gravity: f64,
    /// Fault onset `T_f` in s (printed 3).
    pub fault_time: f64,
    /// Model-uncertainty factor `r` in `[0, 1]` (default 0).
    pub uncertainty: f64,
}

impl Default for ManipulatorParams {
    fn default() -> Self {
        Self {
            inertia: 32.0,
            friction_viscous: 0.8,
            friction_cos: 1.2,
            gravity: 9.81,
            fault_time: 3.0,
            uncertainty: 0.0,
        }
    }
}

impl ManipulatorParams {
    /// Sets `uncertainty` to a uniform draw in `[0, 1)` from `seed` (deterministic).
    ///
    /// ```
    /// use ftofc_sim::ManipulatorParams;
    /// let a = ManipulatorParams::default().with_seeded_uncertainty(5);
    /// let b = ManipulatorParams::default().with_seeded_uncertainty(5);
    /// assert_eq!(a, b);
    /// assert!((0.0..1.0).contains(&a.uncertainty));
    /// ```
    pub fn with_seeded_uncertainty(mut self, seed: u64) -> Self {
        self.uncertainty = SplitMix64::new(seed).uniform(0.0, 1.0);
        self
    }
}

/// Example 2's one-link manipulator, state `x = (a, a')` (rad, rad/s); see [`ManipulatorParams`].
///
/// ```
/// use ftofc_sim::{Manipulator, ManipulatorParams, Plant};
/// let m = Manipulator::new(ManipulatorParams::default()).unwrap();
/// assert_eq!(m.output(0.0, &[1.0, 0.0]), 1.0); // the angle a
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Manipulator {
    params: ManipulatorParams,
}

impl Manipulator {
    /// Validated constructor: `inertia > 0`, `uncertainty` in `[0, 1]`, the rest finite.
    pub fn new(params: ManipulatorParams) -> Result<Self, SimError> {
        positive("plant.inertia", params.inertia)?;
        finite("plant.friction_viscous", params.friction_viscous)?;
        finite("plant.friction_cos", params.friction_cos)?;
        finite("plant.gravity", params.gravity)?;
        finite("plant.fault_time", params.fault_time)?;
        if !(0.0..=1.0).contains(&params.uncertainty) {
            return Err(SimError::Invalid {
                field: "plant.uncertainty",
                value: params.uncertainty,
                rule: "must be in [0, 1]",
            });
        }
        Ok(Self { params })
    }

    /// The spec's manipulator: default parameters, uncertainty `r` drawn from `plant.seed`
    /// (or the sweep's draw).
    pub fn from_spec(cx: &PlantContext<'_>) -> Result<Self, SimError> {
        let mut params = ManipulatorParams::default().with_seeded_uncertainty(cx.plant.seed);
        if let Some(r) = cx.uncertainty {
            params.uncertainty = r;
        }
        Self::new(params)
    }

    /// The parameters.
    pub fn params(&self) -> &ManipulatorParams {
        &self.params
    }

    /// Angular acceleration `a''` for physical torque `tau` (N m).
    fn acceleration(&self, t: f64, x: &[f64], tau: f64, d: f64) -> f64 {
        let q = &self.params;
        let (a, da) = (x[0], x[1]);
        let friction = q.friction_viscous * da + q.friction_cos * (3.0 * a).cos();
        let gravity = q.gravity * a.sin();
        let tau_d = 1.2 * (0.95 * t).sin();
        let s = t - q.fault_time;
        let fault = if s > 0.0 {
            (1.0 - (-s).exp()) * 2.0 * (0.8 * t).cos()
        } else {
            0.0
        };
        (tau - tau_d + fault - (1.0 + q.uncertainty) * (friction + gravity)) / q.inertia + d
    }
}

impl Plant for Manipulator {
    fn state_dim(&self) -> usize {
        2
    }
    fn relative_degree(&self) -> usize {
        2
    }
    fn nominal_gain(&self) -> f64 {
        1.0 / self.params.inertia
    }
    fn output(&self, _t: f64, x: &[f64]) -> f64 {
        x[0]
    }
    fn derivative(&self, t: f64, x: &[f64], tau: f64, d: f64, dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = self.acceleration(t, x, tau, d);
    }
    fn extended_state(&self, t: f64, x: &[f64], tau: f64, d: f64, out: &mut [f64]) {
        out[0] = x[0];
        out[1] = x[1];
        out[2] = self.acceleration(t, x, tau, d) - tau / self.params.inertia;
    }
}
