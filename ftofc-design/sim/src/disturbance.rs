//! Exogenous disturbances `d(t)` entering the plant's last integrator (docs/MATH.md section 6): the
//! spec's [`DisturbanceSpec`] evaluated as a signal, and its per-sample sampler.

use core::f64::consts::PI;

use crate::error::{finite, non_negative, SimError};
use ftofc_design_core::spec::DisturbanceSpec;

/// A disturbance `d(t)` (the spec's [`DisturbanceSpec`]) as a signal: its value, its exact
/// time derivative and the check of its parameters.
///
/// In the spec's `[plant]` table: `disturbance = "example1"`,
/// `{ kind = "sine", amplitude = A, frequency = W, phase = P }` (`A sin(W t + P)`, `W` in rad/s,
/// `P` in rad), `{ kind = "constant", value }`, `{ kind = "step", value, at }` (`value` from
/// `t = at` on), `{ kind = "ramp", slope, at }` (`slope (t - at)` from `t = at` on), or a list of
/// those meaning their sum. `d` is in the units of `y` per s^p (it enters `xi_p'`).
///
/// ```
/// use ftofc_sim::{DisturbanceSpec, Signal};
/// let d = DisturbanceSpec::Example1;
/// assert!((d.value(0.0) - 0.5).abs() < 1e-15);
/// let s = DisturbanceSpec::Sine { amplitude: 2.0, frequency: 1.0, phase: 0.0 };
/// assert!((s.derivative(0.0) - 2.0).abs() < 1e-15);
/// ```
pub trait Signal {
    /// A constant disturbance `c` (a `sine` of frequency 0 and phase pi/2).
    fn constant(c: f64) -> Self
    where
        Self: Sized;
    /// Checks the parameters: finite amplitude, phase, value and slope, `frequency >= 0`,
    /// `at >= 0`.
    fn validate(&self) -> Result<(), SimError>;
    /// `d(t)`; `t` in seconds.
    fn value(&self, t: f64) -> f64;
    /// `d'(t)`, exact; needed for `xi_{p+1}' = S` bounds (`sigma_S`).
    fn derivative(&self, t: f64) -> f64;
}

/// `d(t) = a_s sin(theta(t)) + a_c cos(theta(t))` with `theta(t) = w t + phase`, as
/// `(w, phase, a_s, a_c)`, for the kinds of this form (`None`: all zero; a constant `c` is
/// `a_c = c`, `w = 0`); `None` for the others (steps, ramps, sums), which the sampler evaluates
/// directly. The products `a_s sin + a_c cos` reproduce [`Signal::value`] exactly (`a = 1/2`
/// scales exactly, `0 * cos` adds nothing, `0 * sin 0 + c * cos 0 = c`).
fn harmonic(d: &DisturbanceSpec) -> Option<(f64, f64, f64, f64)> {
    Some(match *d {
        DisturbanceSpec::None => (0.0, 0.0, 0.0, 0.0),
        DisturbanceSpec::Example1 => (1.0, 0.0, 0.5, 0.5),
        DisturbanceSpec::Example3 => (0.8 * PI, 0.0, 1.0, 0.0),
        DisturbanceSpec::Sine {
            amplitude,
            frequency,
            phase,
        } => (frequency, phase, amplitude, 0.0),
        DisturbanceSpec::Constant { value } => (0.0, 0.0, 0.0, value),
        DisturbanceSpec::Step { .. } | DisturbanceSpec::Ramp { .. } | DisturbanceSpec::Sum(_) => {
            return None
        }
    })
}

impl Signal for DisturbanceSpec {
    fn constant(c: f64) -> Self {
        DisturbanceSpec::Sine {
            amplitude: c,
            frequency: 0.0,
            phase: PI / 2.0,
        }
    }

    fn validate(&self) -> Result<(), SimError> {
        match self {
            DisturbanceSpec::Sine {
                amplitude,
                frequency,
                phase,
            } => {
                finite("plant.disturbance.amplitude", *amplitude)?;
                non_negative("plant.disturbance.frequency", *frequency)?;
                finite("plant.disturbance.phase", *phase)?;
            }
            DisturbanceSpec::Constant { value } => {
                finite("plant.disturbance.value", *value)?;
            }
            DisturbanceSpec::Step { value, at } => {
                finite("plant.disturbance.value", *value)?;
                non_negative("plant.disturbance.at", *at)?;
            }
            DisturbanceSpec::Ramp { slope, at } => {
                finite("plant.disturbance.slope", *slope)?;
                non_negative("plant.disturbance.at", *at)?;
            }
            DisturbanceSpec::Sum(parts) => {
                for d in parts {
                    d.validate()?;
                }
            }
            DisturbanceSpec::None | DisturbanceSpec::Example1 | DisturbanceSpec::Example3 => {}
        }
        Ok(())
    }

    #[inline]
    fn value(&self, t: f64) -> f64 {
        match *self {
            DisturbanceSpec::None => 0.0,
            DisturbanceSpec::Example1 => {
                let (s, c) = t.sin_cos();
                0.5 * (s + c)
            }
            DisturbanceSpec::Example3 => (0.8 * PI * t).sin(),
            DisturbanceSpec::Sine {
                amplitude,
                frequency,
                phase,
            } => amplitude * (frequency * t + phase).sin(),
            DisturbanceSpec::Constant { value } => value,
            DisturbanceSpec::Step { value, at } => {
                if t >= at {
                    value
                } else {
                    0.0
                }
            }
            DisturbanceSpec::Ramp { slope, at } => {
                if t >= at {
                    slope * (t - at)
                } else {
                    0.0
                }
            }
            DisturbanceSpec::Sum(ref parts) => parts.iter().map(|d| d.value(t)).sum(),
        }
    }

    fn derivative(&self, t: f64) -> f64 {
        match *self {
            DisturbanceSpec::None => 0.0,
            DisturbanceSpec::Example1 => {
                let (s, c) = t.sin_cos();
                0.5 * (c - s)
            }
            DisturbanceSpec::Example3 => 0.8 * PI * (0.8 * PI * t).cos(),
            DisturbanceSpec::Sine {
                amplitude,
                frequency,
                phase,
            } => amplitude * frequency * (frequency * t + phase).cos(),
            // A step's derivative is an impulse at `at`, not a number; 0 elsewhere.
            DisturbanceSpec::Constant { .. } | DisturbanceSpec::Step { .. } => 0.0,
            DisturbanceSpec::Ramp { slope, at } => {
                if t >= at {
                    slope
                } else {
                    0.0
                }
            }
            DisturbanceSpec::Sum(ref parts) => parts.iter().map(|d| d.derivative(t)).sum(),
        }
    }
}

/// Samples between two exact re-synchronisations of [`DisturbanceSampler`].
pub const RESYNC_STEPS: u32 = 64;

/// `d(t_k)` at the samples `t_k = k dt`, `k = 0, 1, 2, ...`, without a `sin`/`cos` per sample.
///
/// Every disturbance is `a_s sin(theta) + a_c cos(theta)` with `theta(t) = w t + phase`, so
/// `(sin theta_k, cos theta_k)` advance by a fixed rotation by `w dt`, written in the
/// increment form `s += b c - a s`, `c -= a c + b s` (`a = 2 sin^2(w dt / 2)`, `b = sin(w dt)`)
/// that keeps small angles accurate. Every [`RESYNC_STEPS`] samples the pair is recomputed
/// exactly from `theta(k dt)`, so the difference from [`Signal::value`]`(k dt)` stays at a
/// few rounding errors of `|a_s| + |a_c|` (about 1e-14 for the built-in kinds; tested).
///
/// ```
/// use ftofc_sim::{DisturbanceSampler, DisturbanceSpec, Signal};
/// let d = DisturbanceSpec::Example1;
/// let mut s = DisturbanceSampler::new(&d, 1e-3);
/// for k in 0..10_000 {
///     let t = k as f64 * 1e-3;
///     assert!((s.next_value() - d.value(t)).abs() < 1e-13);
/// }
/// ```
#[derive(Debug, Clone)]
pub struct DisturbanceSampler {
    w: f64,
    phase: f64,
    a_s: f64,
    a_c: f64,
    dt: f64,
    /// `2 sin^2(w dt / 2) = 1 - cos(w dt)`.
    vers: f64,
    /// `sin(w dt)`.
    sin_h: f64,
    sin: f64,
    cos: f64,
    k: u64,
    until_sync: u32,
    /// A kind without a harmonic form, evaluated directly at every sample.
    direct: Option<DisturbanceSpec>,
}

impl DisturbanceSampler {
    /// A sampler of `d` at `t_k = k dt` starting at `k = 0`.
    pub fn new(d: &DisturbanceSpec, dt: f64) -> Self {
        let direct = harmonic(d).is_none().then(|| d.clone());
        let (w, phase, a_s, a_c) = harmonic(d).unwrap_or_default();
        let half = (0.5 * w * dt).sin();
        Self {
            w,
            phase,
            a_s,
            a_c,
            dt,
            vers: 2.0 * half * half,
            sin_h: (w * dt).sin(),
            sin: 0.0,
            cos: 1.0,
            k: 0,
            until_sync: 0,
            direct,
        }
    }

    /// `d(t_k)` for the next sample `k` (the first call gives `d(0)`).
    #[inline]
    pub fn next_value(&mut self) -> f64 {
        if let Some(d) = &self.direct {
            let t = self.k as f64 * self.dt;
            self.k += 1;
            return d.value(t);
        }
        if self.until_sync == 0 {
            let t = self.k as f64 * self.dt;
            (self.sin, self.cos) = (self.w * t + self.phase).sin_cos();
            self.until_sync = RESYNC_STEPS;
        }
        let (s, c) = (self.sin, self.cos);
        let v = self.a_s * s + self.a_c * c;
        self.sin = s + (self.sin_h * c - self.vers * s);
        self.cos = c - (self.vers * c + self.sin_h * s);
        self.until_sync -= 1;
        self.k += 1;
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rotation recurrence against `sin`/`cos` evaluated directly at every sample.
    #[test]
    fn sampler_stays_at_rounding_level_of_direct_evaluation() {
        let kinds = [
            DisturbanceSpec::None,
            DisturbanceSpec::Example1,
            DisturbanceSpec::Example3,
            DisturbanceSpec::Sine {
                amplitude: 3.0,
                frequency: 2.5,
                phase: -0.4,
            },
            DisturbanceSpec::Sine {
                amplitude: 1.0,
                frequency: 400.0,
                phase: 1.0,
            },
            DisturbanceSpec::constant(0.7),
        ];
        for d in kinds {
            let (_, _, a_s, a_c) = harmonic(&d).unwrap();
            let scale = a_s.abs() + a_c.abs();
            for (dt, steps) in [(1e-4, 200_000u64), (1e-2, 100_000), (0.37, 10_000)] {
                let mut s = DisturbanceSampler::new(&d, dt);
                let mut worst = 0.0f64;
                for k in 0..steps {
                    let t = k as f64 * dt;
                    let (got, want) = (s.next_value(), d.value(t));
                    // The exact re-synchronisations give the direct value bit for bit (up to
                    // `sin` vs `sin_cos`, both correctly rounded in practice).
                    if k % u64::from(RESYNC_STEPS) == 0 {
                        assert!(
                            (got - want).abs() <= 2.0 * f64::EPSILON * scale,
                            "{d:?} k {k}"
                        );
                    }
                    worst = worst.max((got - want).abs());
                }
                // 64 rotations of a few ulp each, plus the rounding of the phase `w t + P`
                // that the direct form itself has (an ulp of the angle, large for large t).
                let (w, phase, _, _) = harmonic(&d).unwrap();
                let angle = w.abs() * steps as f64 * dt + phase.abs();
                let bound = scale * f64::EPSILON * (4.0 * f64::from(RESYNC_STEPS) + 8.0 * angle);
                assert!(worst <= bound, "{d:?} dt {dt}: {worst:e} > {bound:e}");
            }
        }
    }

    #[test]
    fn harmonic_form_is_the_value() {
        for d in [
            DisturbanceSpec::Example1,
            DisturbanceSpec::Example3,
            DisturbanceSpec::Sine {
                amplitude: -2.0,
                frequency: 0.3,
                phase: 2.0,
            },
        ] {
            let (w, p, a_s, a_c) = harmonic(&d).unwrap();
            for t in [0.0, 0.1, 1.0, 7.3, 100.0] {
                let (s, c) = (w * t + p).sin_cos();
                assert_eq!(a_s * s + a_c * c, d.value(t), "{d:?} at {t}");
            }
        }
    }

    /// The new kinds against their definitions, sampled and direct.
    #[test]
    fn constant_step_ramp_and_sums() {
        let c = DisturbanceSpec::Constant { value: -2.5 };
        let st = DisturbanceSpec::Step {
            value: 3.0,
            at: 0.25,
        };
        let r = DisturbanceSpec::Ramp {
            slope: 4.0,
            at: 0.5,
        };
        let sum = DisturbanceSpec::Sum(vec![c.clone(), st.clone(), r.clone()]);
        let dt = 0.125;
        let mut s = DisturbanceSampler::new(&sum, dt);
        let mut sc = DisturbanceSampler::new(&c, dt);
        for k in 0..16 {
            let t = k as f64 * dt;
            let want = -2.5
                + if t >= 0.25 { 3.0 } else { 0.0 }
                + if t >= 0.5 { 4.0 * (t - 0.5) } else { 0.0 };
            assert_eq!(sum.value(t), want, "t = {t}");
            assert_eq!(s.next_value(), want, "t = {t}");
            assert_eq!(sc.next_value(), -2.5);
            assert_eq!(sum.derivative(t), if t >= 0.5 { 4.0 } else { 0.0 });
        }
        assert!(DisturbanceSpec::Step {
            value: 1.0,
            at: -1.0
        }
        .validate()
        .is_err());
        assert!(
            DisturbanceSpec::Sum(vec![DisturbanceSpec::Constant { value: f64::NAN }])
                .validate()
                .is_err()
        );
    }
}
