//! Example 2's comparison: a quasi-continuous third-order sliding-mode controller (Levant 2005)
//! fed by Levant's arbitrary-order robust exact differentiator (Levant 2003).

use super::law::switch;
use crate::closed_loop::OutputFeedback;
use crate::error::{positive, SimError};

/// Levant's recommended `lambda_0..lambda_5` (Levant 2003, "Higher-order sliding modes,
/// differentiation and output-feedback control").
const LAMBDA: [f64; 6] = [1.1, 1.5, 2.0, 3.0, 5.0, 8.0];

/// Largest supported differentiator order (the length of Levant's gain table minus one).
pub const MAX_DIFF_ORDER: usize = LAMBDA.len() - 1;

/// Levant's order-`k` robust exact differentiator of a signal `f` with `|f^{(k+1)}| <= L`,
/// recursive form, explicit Euler:
///
/// `v_j = -lambda_{k-j} L^{1/(k-j+1)} |z_j - v_{j-1}|^{(k-j)/(k-j+1)} sgn(z_j - v_{j-1}) + z_{j+1}`
/// (`v_{-1} := f`), `z_j' = v_j` for `j < k`, `z_k' = -lambda_0 L sgn(z_k - v_{k-1})`.
///
/// `z_j` estimates `f^{(j)}`. Starts at `z = 0`.
///
/// ```
/// use ftofc_sim::baseline::LevantDifferentiator;
/// let mut d = LevantDifferentiator::new(2, 2.0, 1e-4).unwrap();
/// for k in 0..100_000 {
///     d.update((k as f64 * 1e-4).sin());
/// }
/// let z = d.state(); // at t = 10 s: sin, cos, -sin
/// assert!((z[1] - 10f64.cos()).abs() < 0.05);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct LevantDifferentiator {
    order: usize,
    lipschitz: f64,
    dt: f64,
    /// `lambda_{k-j} L^{1/(k-j+1)}` for `j = 0..k`.
    gain: [f64; LAMBDA.len()],
    z: [f64; LAMBDA.len()],
}

impl LevantDifferentiator {
    /// Order `k` in `1..=5`, Lipschitz bound `L > 0` of `f^{(k)}`, step `dt > 0`.
    pub fn new(order: usize, lipschitz: f64, dt: f64) -> Result<Self, SimError> {
        if !(1..=MAX_DIFF_ORDER).contains(&order) {
            return Err(SimError::Invalid {
                field: "smc.differentiator_order",
                value: order as f64,
                rule: "must be an integer in 1..=5",
            });
        }
        let lipschitz = positive("smc.lipschitz", lipschitz)?;
        let dt = positive("dt", dt)?;
        let mut gain = [0.0; LAMBDA.len()];
        for (j, g) in gain.iter_mut().enumerate().take(order + 1) {
            *g = LAMBDA[order - j] * lipschitz.powf(1.0 / (order - j + 1) as f64);
        }
        Ok(Self {
            order,
            lipschitz,
            dt,
            gain,
            z: [0.0; LAMBDA.len()],
        })
    }

    /// Lipschitz bound `L`.
    pub fn lipschitz(&self) -> f64 {
        self.lipschitz
    }

    /// Estimates `z_0..z_k` of `f, f', ..., f^{(k)}`.
    pub fn state(&self) -> &[f64] {
        &self.z[..=self.order]
    }

    /// Sets all estimates to 0.
    pub fn reset(&mut self) {
        self.z = [0.0; LAMBDA.len()];
    }

    /// One Euler step with the new sample `f`.
    #[inline]
    pub fn update(&mut self, f: f64) {
        let k = self.order;
        let mut prev = f;
        let mut v = [0.0; LAMBDA.len()];
        for (j, vj) in v.iter_mut().enumerate().take(k) {
            let s = self.z[j] - prev;
            let pw = (k - j) as f64 / (k - j + 1) as f64;
            *vj = -self.gain[j] * s.abs().powf(pw) * switch(s, 0.0) + self.z[j + 1];
            prev = *vj;
        }
        v[k] = -self.gain[k] * switch(self.z[k] - prev, 0.0);
        for (zj, vj) in self.z.iter_mut().zip(&v).take(k + 1) {
            *zj += self.dt * vj;
        }
    }
}

/// Parameters of [`QuasiContinuous3Smc`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmcParams {
    /// Controller gain `alpha > 0` (bound on `|u'|`, in units of `u` per s). Default 10.
    pub alpha: f64,
    /// Differentiator Lipschitz constant `L > 0`, a bound on `|sigma'''|`; default 15.
    pub lipschitz: f64,
    /// Step `dt` in s. Default 1e-4 (the paper's).
    pub dt: f64,
}

impl Default for SmcParams {
    /// Example 2 tuning: `|Delta'|` of the manipulator stays well below 5, so `alpha = 10`
    /// dominates it and `L = 15 >= alpha + sup |Delta'|` bounds `sigma'''`.
    fn default() -> Self {
        Self {
            alpha: 10.0,
            lipschitz: 15.0,
            dt: 1e-4,
        }
    }
}

/// Quasi-continuous 3-SMC (Levant 2005) for a relative-degree-2 plant `sigma'' = Delta + u`,
/// applied to the control derivative (`u' = v`, so `u` is continuous and the sliding order is 3):
///
/// `v = -alpha [sigma'' + 2 (|sigma'| + |sigma|^{2/3})^{-1/2} (sigma' + |sigma|^{2/3} sgn sigma)]
///      / [|sigma''| + 2 (|sigma'| + |sigma|^{2/3})^{1/2}]`
///
/// with `sigma = y` (tracking error), `sigma', sigma''` from an order-2
/// [`LevantDifferentiator`]; `u_{k+1} = u_k + dt v_k`, `u_0 = 0`.
/// Estimates reported to the harness: `(z_0, z_1, z_2 - u)`, i.e. `xih_3 = Delta` estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct QuasiContinuous3Smc {
    params: SmcParams,
    diff: LevantDifferentiator,
    u: f64,
}

impl QuasiContinuous3Smc {
    /// Validated constructor.
    ///
    /// ```
    /// use ftofc_sim::baseline::{QuasiContinuous3Smc, SmcParams};
    /// assert!(QuasiContinuous3Smc::new(SmcParams { alpha: -1.0, ..Default::default() }).is_err());
    /// ```
    pub fn new(params: SmcParams) -> Result<Self, SimError> {
        positive("smc.alpha", params.alpha)?;
        Ok(Self {
            diff: LevantDifferentiator::new(2, params.lipschitz, params.dt)?,
            params,
            u: 0.0,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &SmcParams {
        &self.params
    }

    /// The quasi-continuous law `v(sigma, sigma', sigma'')`; 0 at the origin (its limit is
    /// direction dependent there, and 0 keeps `u` finite).
    pub fn law(alpha: f64, s0: f64, s1: f64, s2: f64) -> f64 {
        let m = (s0 * s0).cbrt(); // |sigma|^{2/3}
        let q = s1.abs() + m;
        let (num, den) = if q > 0.0 {
            let r = q.sqrt();
            (
                s2 + 2.0 * (s1 + m * switch(s0, 0.0)) / r,
                s2.abs() + 2.0 * r,
            )
        } else {
            (s2, s2.abs())
        };
        if den > 0.0 {
            -alpha * num / den
        } else {
            0.0
        }
    }
}

impl OutputFeedback for QuasiContinuous3Smc {
    fn step(&mut self, y: f64) -> f64 {
        let u = self.u;
        self.diff.update(y);
        let z = self.diff.state();
        let v = Self::law(self.params.alpha, z[0], z[1], z[2]);
        self.u += self.params.dt * v;
        u
    }
    fn estimates(&self, out: &mut [f64]) {
        let z = self.diff.state();
        out[0] = z[0];
        out[1] = z[1];
        out[2] = z[2] - self.u;
    }
    fn reset(&mut self) {
        self.diff.reset();
        self.u = 0.0;
    }
}
