//! The validated spec: the public types [`crate::spec::parse_spec`] returns, and the limits
//! every value is checked against.

use crate::rational::{from_decimal_f64, Q};

/// Largest accepted magnitude of a pole or bandwidth (rad/s).
pub const MAX_POLE: f64 = 1e6;
/// Largest accepted magnitude of a gain coefficient (`L_i`, `a_i`, `k2`, `theta`, ...).
pub const MAX_GAIN: f64 = 1e12;
/// Largest accepted time constant `T` (s).
pub const MAX_TIME: f64 = 1e6;
/// Largest accepted `m`.
pub const MAX_M: i64 = 32;
/// Smallest accepted positive boundary layer `phi` (units of `sigma`): the law computes
/// `1/phi`, which this keeps `<= 1e12` (the range of every other gain, [`MAX_GAIN`]) and so
/// finite in `f32` and `f64` with room. `phi = 0` (`sgn`) is accepted too.
pub const MIN_PHI: f64 = 1e-12;
/// Largest number of simulation steps `round(t_final / dt)` (the simulator's limit, `2^32`).
pub const MAX_STEPS: f64 = 4_294_967_296.0;

/// A number from the spec: its `f64` value and the exact rational of its decimal.
#[derive(Clone, Debug, PartialEq)]
pub struct Num {
    /// Value as read.
    pub value: f64,
    /// Exact rational value (the shortest decimal that round-trips to `value`).
    pub exact: Q,
}

impl Num {
    /// `None` when `value` is not finite.
    pub(super) fn new(value: f64) -> Option<Num> {
        Some(Num {
            value,
            exact: from_decimal_f64(value)?,
        })
    }
}

/// One pole: a real pole, or a complex entry standing for a conjugate pair.
#[derive(Clone, Debug, PartialEq)]
pub enum Pole {
    /// A real pole (counts once).
    Real(Num),
    /// `re +- i im` (counts twice).
    Pair {
        /// Real part.
        re: Num,
        /// Imaginary part (non-zero; its sign is irrelevant).
        im: Num,
    },
}

/// How a gain vector is given.
#[derive(Clone, Debug, PartialEq)]
pub enum GainSource {
    /// The coefficients themselves (`L` or `a`).
    Coefficients(Vec<Num>),
    /// Poles to place.
    Poles(Vec<Pole>),
    /// All poles at `-bandwidth`.
    Bandwidth(Num),
}

/// `[observer]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ObserverSpec {
    /// `T_o` (s).
    pub t: Num,
    /// Saturation weight `w_o`.
    pub w: Num,
    /// `L` source.
    pub gains: GainSource,
    /// Optional bound on `|S| = |Delta'|`, for the theta certificate.
    pub sigma_s: Option<Num>,
    /// Gain profile of `mu_1` (`observer.profile`, default saturated).
    pub profile: crate::spec::Profile,
}

/// `[controller]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerSpec {
    /// `T_c` (s).
    pub t: Num,
    /// Saturation weight `w_c`.
    pub w: Num,
    /// `a` source (`p - 1` values).
    pub gains: GainSource,
    /// Linear gain `k2 >= 0`.
    pub k2: Num,
    /// Switching gain `theta >= 0`.
    pub theta: Num,
    /// Boundary layer `phi >= 0` (0 means `sgn`).
    pub phi: Num,
    /// Nominal input gain `b0 != 0` (default 1).
    pub b0: Num,
    /// Optional lower output limit.
    pub u_min: Option<f64>,
    /// Optional upper output limit.
    pub u_max: Option<f64>,
    /// Optional slew limit of `u` (units per second).
    pub du_max: Option<f64>,
    /// Gain profile of `mu_c` (`controller.profile`, default saturated).
    pub profile: crate::spec::Profile,
}

/// Plant models known to the simulator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlantModel {
    /// `x_p' = b0 u + d(t)`, chain of `p` integrators.
    Chain,
    /// Example 2's one-link manipulator (p = 2).
    Manipulator,
    /// Example 3 (p = 1, internal dynamics, 3 states).
    Example3,
}

/// What the spec knows of a plant model: one row of the registry [`PlantModel::descriptor`].
#[derive(Clone, Copy, Debug)]
pub struct PlantDescriptor {
    /// Name as written in the spec (`plant.model`).
    pub name: &'static str,
    /// The relative degree the model requires, or `None` if it takes the design's `p`.
    pub relative_degree: Option<usize>,
    /// Number of plant states for relative degree `p`.
    pub state_dim: fn(usize) -> usize,
}

impl PlantModel {
    /// Every model, in the order the "known:" list of an unknown name gives them.
    pub const ALL: [PlantModel; 3] = [
        PlantModel::Chain,
        PlantModel::Manipulator,
        PlantModel::Example3,
    ];

    /// The model's registry row: its name, relative degree and state count.
    pub fn descriptor(self) -> PlantDescriptor {
        match self {
            PlantModel::Chain => PlantDescriptor {
                name: "chain",
                relative_degree: None,
                state_dim: |p| p,
            },
            PlantModel::Manipulator => PlantDescriptor {
                name: "manipulator",
                relative_degree: Some(2),
                state_dim: |_| 2,
            },
            PlantModel::Example3 => PlantDescriptor {
                name: "example3",
                relative_degree: Some(1),
                state_dim: |_| 3,
            },
        }
    }

    /// The model spelled `name` in the spec, if any.
    pub fn from_name(name: &str) -> Option<PlantModel> {
        PlantModel::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Number of plant states for relative degree `p`.
    pub fn state_dim(self, p: usize) -> usize {
        (self.descriptor().state_dim)(p)
    }

    /// The relative degree the model requires, or `None` if it takes the design's `p`.
    pub fn relative_degree(self) -> Option<usize> {
        self.descriptor().relative_degree
    }

    /// Name as written in the spec.
    pub fn name(self) -> &'static str {
        self.descriptor().name
    }
}

/// External disturbance `d(t)`, entering the plant's last integrator (`xi_p' = ... + d`), so in
/// the units of `y` per s^p (for a position loop, rad/s^2); see docs/TUNING.md.
#[derive(Clone, Debug, PartialEq)]
pub enum DisturbanceSpec {
    /// `d = 0`.
    None,
    /// `(sin t + cos t)/2`.
    Example1,
    /// `sin(0.8 pi t)`.
    Example3,
    /// `amplitude sin(frequency t + phase)`, frequency in rad/s.
    Sine {
        /// Amplitude.
        amplitude: f64,
        /// Angular frequency (rad/s).
        frequency: f64,
        /// Phase (rad).
        phase: f64,
    },
    /// `d = value` (a constant load).
    Constant {
        /// Value (units of `d`: those of `y` per s^p).
        value: f64,
    },
    /// `d = value` for `t >= at`, 0 before.
    Step {
        /// Height (units of `d`).
        value: f64,
        /// Switching time (s, `>= 0`).
        at: f64,
    },
    /// `d = slope (t - at)` for `t >= at`, 0 before.
    Ramp {
        /// Slope (units of `d` per s).
        slope: f64,
        /// Start time (s, `>= 0`).
        at: f64,
    },
    /// The sum of the listed disturbances (a TOML array).
    Sum(Vec<DisturbanceSpec>),
}

/// Measurement noise on `y`.
#[derive(Clone, Debug, PartialEq)]
pub struct NoiseSpec {
    /// Noise power (PSD height), variance of the held samples is `power / sample_time`.
    pub power: f64,
    /// Hold time of each sample (s).
    pub sample_time: f64,
    /// Seed.
    pub seed: u64,
}

/// Plant integration method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Integrator {
    /// Explicit Euler, sample-k right-hand sides (docs/MATH.md, Conventions).
    Euler,
    /// Classical Runge-Kutta 4 for the plant (controller still sampled at `dt`).
    Rk4,
}

/// `[plant]`: what the simulator runs the loop against.
#[derive(Clone, Debug, PartialEq)]
pub struct PlantSpec {
    /// Model.
    pub model: PlantModel,
    /// Initial plant state.
    pub x0: Vec<f64>,
    /// Simulation end time (s).
    pub t_final: f64,
    /// Disturbance.
    pub disturbance: DisturbanceSpec,
    /// Optional measurement noise.
    pub noise: Option<NoiseSpec>,
    /// Integration method.
    pub integrator: Integrator,
    /// True plant input gain (default: the controller's `b0`).
    pub b0: Option<f64>,
    /// Seed of the model-uncertainty draw (manipulator).
    pub seed: u64,
    /// How the simulation starts the observer.
    pub observer_start: crate::spec::setpoint::ObserverStart,
}

/// A validated spec.
#[derive(Clone, Debug, PartialEq)]
pub struct Spec {
    /// Where it came from (file name or `<string>`), used in messages.
    pub origin: String,
    /// The spec as canonical TOML text: every key the file set, tables in the definition's
    /// order, numbers in shortest round-trip form. Parsing it gives this spec again; the design
    /// document stores it (`spec`) for `check FILE.json` to design again.
    pub canonical: String,
    /// Name.
    pub name: String,
    /// Relative degree, 1..=8.
    pub p: usize,
    /// Observer exponent offset, `mu_o = mu_1^(p+m+1)`.
    pub m: usize,
    /// Sample step (s).
    pub dt: Num,
    /// Observer.
    pub observer: ObserverSpec,
    /// Controller.
    pub controller: ControllerSpec,
    /// Optional plant for simulation.
    pub plant: Option<PlantSpec>,
    /// Optional Monte Carlo ranges for `ftofc-design sweep` (requires `[plant]`).
    pub sweep: Option<SweepSpec>,
    /// Optional `[tune]` table for `ftofc-design tune` (requires `[plant]`).
    pub tune: Option<super::tune::TuneSpec>,
    /// Measured-period range `[dt_min, dt_max]`, if declared (else `dt` only).
    pub dt_range: Option<[f64; 2]>,
    /// What is known of the tracked reference, if declared.
    pub reference: Option<crate::spec::setpoint::ReferenceSpec>,
}

/// `[sweep]`: what `ftofc-design sweep` randomises around the `[plant]` table, each run drawn
/// from its own seed. Noise (if `plant.noise` is set) always gets a fresh seed per run.
///
/// ```toml
/// [sweep]
/// x0_spread = [0.5, 0.5]   # x0[i] uniform in [x0[i] - s[i], x0[i] + s[i]]
/// gain_range = [0.8, 1.2]  # chain: true input gain b = plant.b0 * U(lo, hi);
///                          # manipulator: uncertainty factor r ~ U(lo, hi), within [0, 1]
/// dt_jitter = 0.1          # each sample's period U(0.9 dt, 1.1 dt), within dt_range; or
///                          # dt_jitter = { kind = "uniform", range = [dt_lo, dt_hi] }
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSpec {
    /// Half-widths of the uniform initial-state ranges (one per plant state; default zeros).
    pub x0_spread: Vec<f64>,
    /// Range of the model-uncertainty draw (see the type doc), if any.
    pub gain_range: Option<(f64, f64)>,
    /// Range `[h_lo, h_hi]` of the per-sample period draw, if the periods jitter (`None`: the
    /// fixed `dt`; a zero jitter is `None`).
    pub dt_jitter: Option<(f64, f64)>,
}
