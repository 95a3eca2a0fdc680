//! One-step integrators for the plant: explicit Euler (docs/MATH.md, Conventions) and classical RK4, the
//! spec's [`Integrator`] names.

use crate::plants::{Plant, MAX_STATES};
use ftofc_design_core::spec::Integrator;

/// Advancing the plant over one step `dt` by the spec's [`Integrator`].
///
/// In both methods, the control `u` is held constant over the step (zero-order hold, as a
/// sampled controller does). Euler uses the sample-k right-hand side `f(t_k, x_k, u_k, d(t_k))`;
/// RK4 evaluates the disturbance at its stage times `t_k`, `t_k + dt/2`, `t_k + dt`, so it is
/// fourth-order accurate for smooth `d` and constant `u`.
///
/// ```
/// use ftofc_sim::{Chain, Integrate, Integrator};
/// let plant = Chain::new(1, 1.0).unwrap();
/// let mut x = [0.0];
/// Integrator::Euler.step(&plant, 0.0, 0.1, 2.0, |_| 0.0, &mut x);
/// assert!((x[0] - 0.2).abs() < 1e-15);
/// ```
pub trait Integrate {
    /// Advances `x` (length `plant.state_dim()`) from `t` to `t + dt` under held input
    /// `u_plant` and disturbance `d(t)`. Allocation free.
    fn step<P, D>(self, plant: &P, t: f64, dt: f64, u_plant: f64, d: D, x: &mut [f64])
    where
        P: Plant + ?Sized,
        D: Fn(f64) -> f64;
}

impl Integrate for Integrator {
    #[inline]
    fn step<P, D>(self, plant: &P, t: f64, dt: f64, u_plant: f64, d: D, x: &mut [f64])
    where
        P: Plant + ?Sized,
        D: Fn(f64) -> f64,
    {
        let n = plant.state_dim();
        let x = &mut x[..n];
        match self {
            Integrator::Euler => {
                let mut k = [0.0; MAX_STATES];
                plant.derivative(t, x, u_plant, d(t), &mut k[..n]);
                for (xi, ki) in x.iter_mut().zip(&k[..n]) {
                    *xi += dt * ki;
                }
            }
            Integrator::Rk4 => {
                let mut k1 = [0.0; MAX_STATES];
                let mut k2 = [0.0; MAX_STATES];
                let mut k3 = [0.0; MAX_STATES];
                let mut k4 = [0.0; MAX_STATES];
                let mut tmp = [0.0; MAX_STATES];
                let half = 0.5 * dt;
                let d_mid = d(t + half);
                plant.derivative(t, x, u_plant, d(t), &mut k1[..n]);
                for i in 0..n {
                    tmp[i] = x[i] + half * k1[i];
                }
                plant.derivative(t + half, &tmp[..n], u_plant, d_mid, &mut k2[..n]);
                for i in 0..n {
                    tmp[i] = x[i] + half * k2[i];
                }
                plant.derivative(t + half, &tmp[..n], u_plant, d_mid, &mut k3[..n]);
                for i in 0..n {
                    tmp[i] = x[i] + dt * k3[i];
                }
                plant.derivative(t + dt, &tmp[..n], u_plant, d(t + dt), &mut k4[..n]);
                for i in 0..n {
                    x[i] += dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
                }
            }
        }
    }
}
