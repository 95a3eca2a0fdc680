//! Plant models in the SPEC section 1 class, with their normal-form (extended) state.
//!
//! Every plant is integrated with a physical input `u_plant`; the harness applies
//! `u_plant = u / b0` (`b0` = [`Plant::nominal_gain`]) to the controller's normalised `u`,
//! so that in normal form `xi_p' = u + Delta`.

use core::str::FromStr;

use super::error::{finite, positive, SimError};
use super::rng::SplitMix64;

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

/// Integrator chain `x_i' = x_{i+1}`, `x_p' = b u + d(t)`, `y = x_1`
/// (Example 1 is `p = 2`, `b = b0 = 1`).
///
/// `b0` is the nominal gain the controller assumes; `b` the true one (default `b0`), so
/// `Delta = (b - b0) u + d`.
///
/// ```
/// use ftofc_sim::{Chain, Plant};
/// let c = Chain::new(2, 1.0).unwrap();
/// let mut dx = [0.0; 2];
/// c.derivative(0.0, &[1.0, -1.0], 3.0, 0.5, &mut dx);
/// assert_eq!(dx, [-1.0, 3.5]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chain {
    p: usize,
    b0: f64,
    b: f64,
}

impl Chain {
    /// Chain of relative degree `p` (`1..=8`) with input gain `b0` (finite, non-zero).
    pub fn new(p: usize, b0: f64) -> Result<Self, SimError> {
        if !(1..=MAX_STATES).contains(&p) {
            return Err(SimError::Invalid {
                field: "plant.p",
                value: p as f64,
                rule: "must be an integer in 1..=8",
            });
        }
        let b0 = nonzero("plant.b0", b0)?;
        Ok(Self { p, b0, b: b0 })
    }

    /// Sets the true input gain `b` (model uncertainty), finite and non-zero.
    pub fn with_true_gain(mut self, b: f64) -> Result<Self, SimError> {
        self.b = nonzero("plant.b", b)?;
        Ok(self)
    }

    /// True input gain `b`.
    pub fn true_gain(&self) -> f64 {
        self.b
    }

    /// The same chain with its order `P` fixed at compile time, if `P` is this chain's order.
    ///
    /// Equations and results are identical; the harness's loop then knows every state
    /// dimension statically and can keep the plant state in registers (the simulation
    /// dispatches to it once per run).
    ///
    /// ```
    /// use ftofc_sim::{Chain, Plant};
    /// let c = Chain::new(2, 1.0).unwrap();
    /// assert!(c.fixed::<3>().is_none());
    /// let f = c.fixed::<2>().unwrap();
    /// let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
    /// c.derivative(0.0, &[1.0, -1.0], 3.0, 0.5, &mut a);
    /// f.derivative(0.0, &[1.0, -1.0], 3.0, 0.5, &mut b);
    /// assert_eq!(a, b);
    /// ```
    pub fn fixed<const P: usize>(&self) -> Option<FixedChain<P>> {
        (self.p == P).then_some(FixedChain {
            b0: self.b0,
            b: self.b,
        })
    }
}

fn nonzero(field: &'static str, v: f64) -> Result<f64, SimError> {
    if v.is_finite() && v != 0.0 {
        Ok(v)
    } else {
        Err(SimError::Invalid {
            field,
            value: v,
            rule: "must be finite and non-zero",
        })
    }
}

/// A [`Chain`] whose order `P` is a compile-time constant (see [`Chain::fixed`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedChain<const P: usize> {
    b0: f64,
    b: f64,
}

/// `dx` of the chain of order `p`: `dx_i = x_{i+1}`, `dx_p = b u + d`.
#[inline(always)]
fn chain_derivative(p: usize, b: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]) {
    // LLVM turns a short copy loop into a `memmove` call, which costs more per step than
    // the moves; the common small orders are spelled out.
    match p {
        1 => {}
        2 => dx[0] = x[1],
        3 => {
            dx[0] = x[1];
            dx[1] = x[2];
        }
        _ => dx[..p - 1].copy_from_slice(&x[1..p]),
    }
    dx[p - 1] = b * u + d;
}

/// The chain's extended state: `(x_1, ..., x_p, (b - b0) u + d)`.
#[inline(always)]
fn chain_extended_state(p: usize, b: f64, b0: f64, x: &[f64], u: f64, d: f64, out: &mut [f64]) {
    match p {
        1 => out[0] = x[0],
        2 => {
            out[0] = x[0];
            out[1] = x[1];
        }
        _ => out[..p].copy_from_slice(&x[..p]),
    }
    out[p] = (b - b0) * u + d;
}

/// The [`Plant`] methods of a chain of order `$p` with gains `$s.b`, `$s.b0`.
macro_rules! chain_plant {
    ($s:ident, $p:expr) => {
        fn state_dim(&$s) -> usize {
            $p
        }
        fn relative_degree(&$s) -> usize {
            $p
        }
        fn nominal_gain(&$s) -> f64 {
            $s.b0
        }
        #[inline(always)]
        fn output(&$s, _t: f64, x: &[f64]) -> f64 {
            x[0]
        }
        #[inline(always)]
        fn derivative(&$s, _t: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]) {
            chain_derivative($p, $s.b, x, u, d, dx)
        }
        #[inline(always)]
        fn extended_state(&$s, _t: f64, x: &[f64], u: f64, d: f64, out: &mut [f64]) {
            chain_extended_state($p, $s.b, $s.b0, x, u, d, out)
        }
    };
}

impl Plant for Chain {
    chain_plant!(self, self.p);
}

impl<const P: usize> Plant for FixedChain<P> {
    chain_plant!(self, P);
}

/// Parameters of the one-link manipulator of Example 2 (SPEC section 6).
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
/// The output tracks `y_r = cos t`: the controller sees `xi_1 = a - cos t`.
/// The nominal input gain is `b0 = 1 / M`, so `tau = M u`.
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
/// assert_eq!(m.output(0.0, &[1.0, 0.0]), 0.0); // a = y_r(0) = cos 0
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

    /// The parameters.
    pub fn params(&self) -> &ManipulatorParams {
        &self.params
    }

    /// Reference `y_r(t) = cos t` and its first two derivatives.
    pub fn reference(t: f64) -> [f64; 3] {
        let (s, c) = t.sin_cos();
        [c, -s, -c]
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
    fn output(&self, t: f64, x: &[f64]) -> f64 {
        x[0] - t.cos()
    }
    fn derivative(&self, t: f64, x: &[f64], tau: f64, d: f64, dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = self.acceleration(t, x, tau, d);
    }
    fn extended_state(&self, t: f64, x: &[f64], tau: f64, d: f64, out: &mut [f64]) {
        let r = Self::reference(t);
        out[0] = x[0] - r[0];
        out[1] = x[1] - r[1];
        out[2] = self.acceleration(t, x, tau, d) - r[2] - tau / self.params.inertia;
    }
}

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

/// Model names accepted in `plant.model`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelKind {
    /// [`Chain`].
    Chain,
    /// [`Manipulator`].
    Manipulator,
    /// [`Example3`].
    Example3,
}

/// The accepted `plant.model` names, for error messages.
pub const MODEL_NAMES: &str = "chain, manipulator, example3";

impl FromStr for ModelKind {
    type Err = SimError;

    /// ```
    /// use ftofc_sim::ModelKind;
    /// assert_eq!("chain".parse::<ModelKind>().unwrap(), ModelKind::Chain);
    /// let e = "pendulum".parse::<ModelKind>().unwrap_err().to_string();
    /// assert!(e.contains("plant.model") && e.contains("pendulum"));
    /// ```
    fn from_str(s: &str) -> Result<Self, SimError> {
        match s {
            "chain" => Ok(ModelKind::Chain),
            "manipulator" => Ok(ModelKind::Manipulator),
            "example3" => Ok(ModelKind::Example3),
            _ => Err(SimError::UnknownName {
                field: "plant.model",
                name: s.to_owned(),
                expected: MODEL_NAMES,
            }),
        }
    }
}

/// Any of the built-in plants, chosen at run time (e.g. from a spec file).
///
/// ```
/// use ftofc_sim::{Chain, Plant, PlantModel};
/// let m = PlantModel::from(Chain::new(3, 1.0).unwrap());
/// assert_eq!(m.state_dim(), 3);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PlantModel {
    /// See [`Chain`].
    Chain(Chain),
    /// See [`Manipulator`].
    Manipulator(Manipulator),
    /// See [`Example3`].
    Example3(Example3),
}

impl From<Chain> for PlantModel {
    fn from(c: Chain) -> Self {
        PlantModel::Chain(c)
    }
}
impl From<Manipulator> for PlantModel {
    fn from(m: Manipulator) -> Self {
        PlantModel::Manipulator(m)
    }
}
impl From<Example3> for PlantModel {
    fn from(e: Example3) -> Self {
        PlantModel::Example3(e)
    }
}

macro_rules! dispatch {
    ($self:ident, $p:ident => $e:expr) => {
        match $self {
            PlantModel::Chain($p) => $e,
            PlantModel::Manipulator($p) => $e,
            PlantModel::Example3($p) => $e,
        }
    };
}

impl Plant for PlantModel {
    fn state_dim(&self) -> usize {
        dispatch!(self, p => p.state_dim())
    }
    fn relative_degree(&self) -> usize {
        dispatch!(self, p => p.relative_degree())
    }
    fn nominal_gain(&self) -> f64 {
        dispatch!(self, p => p.nominal_gain())
    }
    #[inline]
    fn output(&self, t: f64, x: &[f64]) -> f64 {
        dispatch!(self, p => p.output(t, x))
    }
    #[inline]
    fn derivative(&self, t: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]) {
        dispatch!(self, p => p.derivative(t, x, u, d, dx))
    }
    fn extended_state(&self, t: f64, x: &[f64], u: f64, d: f64, out: &mut [f64]) {
        dispatch!(self, p => p.extended_state(t, x, u, d, out))
    }
}
