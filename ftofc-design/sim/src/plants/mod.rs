//! Plant models in the docs/MATH.md section 1 class, with their normal-form (extended) state.
//!
//! Every plant is integrated with a physical input `u_plant`; the harness applies
//! `u_plant = u / b0` (`b0` = [`Plant::nominal_gain`]) to the controller's normalised `u`,
//! so that in normal form `xi_p' = u + Delta`.

//!
//! Each model is one file: its struct, a `from_spec` constructor from a [`PlantContext`] and
//! its [`Plant`] impl; [`crate::model::build`] is the one place that maps the spec's
//! [`PlantModel`](crate::PlantModel) to the constructor (see CONTRIBUTING.md, "Adding a plant").

mod chain;
mod example3;
mod manipulator;

pub use chain::{Chain, FixedChain};
pub use example3::Example3;
pub use manipulator::{Manipulator, ManipulatorParams};

use ftofc_design_core::spec::PlantSpec;

/// Largest plant state dimension (and largest relative degree of [`Chain`]).
pub const MAX_STATES: usize = 8;
/// Largest observer order `p + 1`.
pub const MAX_ORDER: usize = MAX_STATES + 1;

/// A continuous-time single-input single-output plant `x' = f(t, x, u, d)`, `y = h(t, x)`.
///
/// Implementations never allocate and write only the first [`Plant::state_dim`] entries.
pub trait Plant {
    /// Dimension of the state `x` (`<= MAX_STATES`).
    fn state_dim(&self) -> usize;
    /// Relative degree `p` from `u` to the output (observer order is `p + 1`).
    fn relative_degree(&self) -> usize;
    /// Nominal input gain `b0`: in normal form `xi_p' = b0 u_plant + Delta`.
    fn nominal_gain(&self) -> f64;
    /// Measured output in the controller's (error) coordinates, `xi_1 = y - y_r(t)`.
    fn output(&self, t: f64, x: &[f64]) -> f64;
    /// Writes `dx = f(t, x, u_plant, d)`; `t` in s, `d` the disturbance value at `t`.
    fn derivative(&self, t: f64, x: &[f64], u_plant: f64, d: f64, dx: &mut [f64]);
    /// Writes the true extended state `(xi_1, ..., xi_p, Delta)` (length `p + 1`), where
    /// `Delta = xi_p' - b0 u_plant`, the quantity the ESO's last state estimates.
    fn extended_state(&self, t: f64, x: &[f64], u_plant: f64, d: f64, out: &mut [f64]);
}

/// What a plant's `from_spec` constructor gets: the spec's `[plant]` table, the design's
/// relative degree and nominal gain, and a sweep run's uncertainty draw.
#[derive(Debug, Clone, Copy)]
pub struct PlantContext<'a> {
    /// The spec's `[plant]` table.
    pub plant: &'a PlantSpec,
    /// The spec's relative degree `p`.
    pub p: usize,
    /// The controller's nominal input gain `b0`.
    pub b0: f64,
    /// A sweep run's model-uncertainty draw (chain: factor on the true gain; manipulator: `r`),
    /// `None` for the spec's own plant.
    pub uncertainty: Option<f64>,
}
