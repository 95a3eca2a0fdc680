//! Example 3: relative degree 1 with internal (zero) dynamics.

use super::{Plant, PlantContext};
use crate::error::SimError;

/// Example 3 (p = 1, with internal dynamics), state `x = (x1, x2, x3)`:
///
/// `x1' = -2 x1 + x2 - x3`, `x2' = -x1 x3 - 2 x2 + u`, `x3' = -x1 + u + d(t)`, `y = x3`.
///
/// Normal form: `xi = x3`, `Delta = -x1 + d`, `eta = (x1, x2 - x3)` with
/// `eta' = [[-2, 1], [1, -2]] eta + (0, -x1 x3 - 2 x3 - d)` (zero dynamics for `xi = 0, d = 0`).
///
/// ```
/// use ftofc_sim::Example3;
/// assert_eq!(Example3::eta(&[1.0, 2.0, 0.5]), [1.0, 1.5]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Example3;

impl Example3 {
    /// The spec's Example 3 plant (it has no parameters).
    pub fn from_spec(_cx: &PlantContext<'_>) -> Result<Self, SimError> {
        Ok(Example3)
    }

    /// Internal state `eta = (x1, x2 - x3)`.
    pub fn eta(x: &[f64]) -> [f64; 2] {
        [x[0], x[1] - x[2]]
    }

    /// Zero-dynamics matrix `[[-2, 1], [1, -2]]` (eigenvalues -1, -3).
    pub const ZERO_DYNAMICS: [[f64; 2]; 2] = [[-2.0, 1.0], [1.0, -2.0]];
}

impl Plant for Example3 {
    fn state_dim(&self) -> usize {
        3
    }
    fn relative_degree(&self) -> usize {
        1
    }
    fn nominal_gain(&self) -> f64 {
        1.0
    }
    fn output(&self, _t: f64, x: &[f64]) -> f64 {
        x[2]
    }
    fn derivative(&self, _t: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]) {
        dx[0] = -2.0 * x[0] + x[1] - x[2];
        dx[1] = -x[0] * x[2] - 2.0 * x[1] + u;
        dx[2] = -x[0] + u + d;
    }
    fn extended_state(&self, _t: f64, x: &[f64], _u: f64, d: f64, out: &mut [f64]) {
        out[0] = x[2];
        out[1] = -x[0] + d;
    }
}
