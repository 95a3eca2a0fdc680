//! Exogenous disturbances `d(t)` entering the plant's last integrator (SPEC section 6).

use core::f64::consts::PI;
use core::str::FromStr;

use super::error::{finite, non_negative, SimError};

/// A disturbance signal `d(t)` and its exact time derivative.
///
/// In the spec's `[plant]` table: `disturbance = { kind = "example1" }` or
/// `{ kind = "sine", amplitude = A, frequency = W, phase = P }` (`A sin(W t + P)`, `W` in rad/s,
/// `P` in rad). A bare name parses with [`FromStr`].
///
/// ```
/// use ftofc_runtime::sim::Disturbance;
/// let d: Disturbance = "example1".parse().unwrap();
/// assert!((d.value(0.0) - 0.5).abs() < 1e-15);
/// let s = Disturbance::Sine { amplitude: 2.0, frequency: 1.0, phase: 0.0 };
/// assert!((s.derivative(0.0) - 2.0).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Disturbance {
    /// `d = 0`.
    #[default]
    None,
    /// Example 1: `d = (sin t + cos t) / 2`.
    Example1,
    /// Example 3: `d = sin(0.8 pi t)`.
    Example3,
    /// `d = amplitude * sin(frequency * t + phase)`; `frequency = 0` gives the constant
    /// `amplitude * sin(phase)`.
    Sine {
        /// Amplitude, in the units of `x_p'`.
        amplitude: f64,
        /// Angular frequency in rad/s (`>= 0`).
        frequency: f64,
        /// Phase in rad.
        phase: f64,
    },
}

/// The accepted `kind` names, for error messages.
pub const DISTURBANCE_KINDS: &str = "none, example1, example3, sine";

impl Disturbance {
    /// A constant disturbance `c` (a `sine` of frequency 0 and phase pi/2).
    pub fn constant(c: f64) -> Self {
        Disturbance::Sine {
            amplitude: c,
            frequency: 0.0,
            phase: PI / 2.0,
        }
    }

    /// Checks the parameters: finite amplitude and phase, `frequency >= 0`.
    pub fn validate(&self) -> Result<(), SimError> {
        if let Disturbance::Sine {
            amplitude,
            frequency,
            phase,
        } = *self
        {
            finite("plant.disturbance.amplitude", amplitude)?;
            non_negative("plant.disturbance.frequency", frequency)?;
            finite("plant.disturbance.phase", phase)?;
        }
        Ok(())
    }

    /// `d(t)`; `t` in seconds.
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        match *self {
            Disturbance::None => 0.0,
            Disturbance::Example1 => {
                let (s, c) = t.sin_cos();
                0.5 * (s + c)
            }
            Disturbance::Example3 => (0.8 * PI * t).sin(),
            Disturbance::Sine {
                amplitude,
                frequency,
                phase,
            } => amplitude * (frequency * t + phase).sin(),
        }
    }

    /// `d'(t)`, exact; needed for `xi_{p+1}' = S` bounds (`sigma_S`).
    pub fn derivative(&self, t: f64) -> f64 {
        match *self {
            Disturbance::None => 0.0,
            Disturbance::Example1 => {
                let (s, c) = t.sin_cos();
                0.5 * (c - s)
            }
            Disturbance::Example3 => 0.8 * PI * (0.8 * PI * t).cos(),
            Disturbance::Sine {
                amplitude,
                frequency,
                phase,
            } => amplitude * frequency * (frequency * t + phase).cos(),
        }
    }
}

impl FromStr for Disturbance {
    type Err = SimError;

    /// Parses a parameterless kind (`none`, `example1`, `example3`); `sine` needs its table.
    fn from_str(s: &str) -> Result<Self, SimError> {
        match s {
            "none" => Ok(Disturbance::None),
            "example1" => Ok(Disturbance::Example1),
            "example3" => Ok(Disturbance::Example3),
            "sine" => Err(SimError::UnknownName {
                field: "plant.disturbance.kind",
                name: s.to_owned(),
                expected: "none, example1, example3 (sine needs a table: \
                           { kind = \"sine\", amplitude, frequency, phase })",
            }),
            _ => Err(SimError::UnknownName {
                field: "plant.disturbance.kind",
                name: s.to_owned(),
                expected: DISTURBANCE_KINDS,
            }),
        }
    }
}
