//! One-step integrators for the plant: explicit Euler (SPEC convention) and classical RK4.

use super::plant::{Plant, MAX_STATES};

/// Which integrator advances the plant over one step `dt`.
///
/// In both, the control `u` is held constant over the step (zero-order hold, as a sampled
/// controller does). Euler uses the sample-k right-hand side `f(t_k, x_k, u_k, d(t_k))`; RK4
/// evaluates the disturbance at its stage times `t_k`, `t_k + dt/2`, `t_k + dt`, so it is
/// fourth-order accurate for smooth `d` and constant `u`.
///
/// ```
/// use ftofc_sim::{Chain, Integrator};
/// let plant = Chain::new(1, 1.0).unwrap();
/// let mut x = [0.0];
/// Integrator::Euler.step(&plant, 0.0, 0.1, 2.0, |_| 0.0, &mut x);
/// assert!((x[0] - 0.2).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Explicit (forward) Euler, order 1; the paper's method.
    #[default]
    Euler,
    /// Classical Runge-Kutta, order 4.
    Rk4,
}

impl Integrator {
    /// Advances `x` (length `plant.state_dim()`) from `t` to `t + dt` under held input
    /// `u_plant` and disturbance `d(t)`. Allocation free.
    #[inline]
    pub fn step<P, D>(self, plant: &P, t: f64, dt: f64, u_plant: f64, d: D, x: &mut [f64])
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

impl core::str::FromStr for Integrator {
    type Err = super::SimError;

    /// ```
    /// use ftofc_sim::Integrator;
    /// assert_eq!("rk4".parse::<Integrator>().unwrap(), Integrator::Rk4);
    /// assert!("rk45".parse::<Integrator>().is_err());
    /// ```
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "euler" => Ok(Integrator::Euler),
            "rk4" => Ok(Integrator::Rk4),
            _ => Err(super::SimError::UnknownName {
                field: "plant.integrator",
                name: s.to_owned(),
                expected: "euler, rk4",
            }),
        }
    }
}
