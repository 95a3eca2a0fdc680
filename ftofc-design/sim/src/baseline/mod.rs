//! Baseline observers and controllers for comparisons, run in the same harness as the FT-OFC.
//!
//! - [`Eso`]: extended state observer with linear (bandwidth) or bi-limit homogeneous
//!   fixed-time injection (docs/MATH.md section 7),
//! - [`ControlLaw`]: the docs/MATH.md section 5 output-feedback law with constant gains (`rho = 0`)
//!   and Gao's ADRC PD law,
//! - [`GainRamp`]: exponential time-varying gains for an `Eso` (Guo and Zhao's time-varying-gain
//!   ESO), the "time-varying exponential approach" of Example 3's comparison,
//! - [`EsoController`]: any `Eso` + any `ControlLaw`; constructors [`linear_eso_sliding`],
//!   [`adrc`], [`fixed_time_eso_sliding`], [`ramped_eso_sliding`],
//! - [`QuasiContinuous3Smc`]: third-order sliding-mode controller with Levant's arbitrary-order
//!   differentiator [`LevantDifferentiator`] (Example 2's comparison).
//!
//! Fair comparison: [`matched_bandwidth`] turns an observer polynomial
//! `s^n + L_1 s^{n-1} + ... + L_n` into the bandwidth `w0 = L_n^{1/n}` of the repeated-pole
//! polynomial `(s + w0)^n` with the same product of poles (same constant coefficient).
//! All baselines are discretised by explicit Euler at their `dt`, like the generated code.

mod eso;
mod law;
mod smc;

pub use eso::{Eso, GainRamp, Injection};
pub use law::{binomial, ControlLaw, PdLaw, SlidingLaw};
pub use smc::{LevantDifferentiator, QuasiContinuous3Smc, SmcParams};

use super::closed_loop::{OutputFeedback, StateObserver};
use super::error::SimError;

/// `w0 = L_n^{1/n}`: the bandwidth whose `(s + w0)^n` has the same constant coefficient (pole
/// product) as `s^n + L_1 s^{n-1} + ... + L_n`.
///
/// ```
/// use ftofc_sim::baseline::matched_bandwidth;
/// // (s + 2)^3 = s^3 + 6 s^2 + 12 s + 8
/// assert!((matched_bandwidth(&[6.0, 12.0, 8.0]).unwrap() - 2.0).abs() < 1e-12);
/// ```
pub fn matched_bandwidth(l: &[f64]) -> Result<f64, SimError> {
    let ln = *l.last().ok_or(SimError::Length {
        field: "observer.L",
        expected: 2,
        got: 0,
    })?;
    let ln = super::error::positive("observer.L", ln)?;
    Ok(ln.powf(1.0 / l.len() as f64))
}

/// An [`Eso`] closed by a [`ControlLaw`]: `u_k = law(y_k, xih_k)`, then the observer
/// advances with `(y_k, u_k)`.
#[derive(Debug, Clone, PartialEq)]
pub struct EsoController {
    /// The observer.
    pub observer: Eso,
    /// The control law.
    pub law: ControlLaw,
}

impl EsoController {
    /// Pairs an observer with a law of the same relative degree `p`.
    pub fn new(observer: Eso, law: ControlLaw) -> Result<Self, SimError> {
        if observer.relative_degree() != law.relative_degree() {
            return Err(SimError::Length {
                field: "controller.a",
                expected: observer.relative_degree(),
                got: law.relative_degree(),
            });
        }
        Ok(Self { observer, law })
    }
}

impl OutputFeedback for EsoController {
    #[inline]
    fn step(&mut self, y: f64) -> f64 {
        let u = self.law.control(y, self.observer.state());
        self.observer.update(y, u);
        u
    }
    #[inline]
    fn estimates(&self, out: &mut [f64]) {
        StateObserver::estimates(&self.observer, out);
    }
    fn reset(&mut self) {
        self.observer.reset();
    }
}

impl StateObserver for Eso {
    #[inline]
    fn observe(&mut self, y: f64, u: f64) {
        self.update(y, u);
    }
    #[inline]
    fn estimates(&self, out: &mut [f64]) {
        for (o, v) in out.iter_mut().zip(self.state()) {
            *o = *v;
        }
    }
    fn reset(&mut self) {
        Eso::reset(self);
    }
}

/// Linear ESO with bandwidth `w0` (`l_i = binom(n, i) w0^i`) + docs/MATH.md section 5 law, `rho = 0`.
///
/// ```
/// use ftofc_sim::baseline::{linear_eso_sliding, SlidingLaw};
/// let law = SlidingLaw::new(vec![1.0], 2.0, 25.0, 0.0).unwrap(); // Example 1's a1, k2, theta
/// let c = linear_eso_sliding(10.0, 1e-4, law).unwrap();
/// assert_eq!(c.observer.gains(), &[30.0, 300.0, 1000.0]);
/// ```
pub fn linear_eso_sliding(w0: f64, dt: f64, law: SlidingLaw) -> Result<EsoController, SimError> {
    with_sliding_law(law, |p| Eso::linear_bandwidth(p, w0, dt))
}

/// Gao's linear ADRC: LESO of bandwidth `w0` + `u = -sum k_i xih_i - xih_{p+1}` with the PD
/// gains of `(s + wc)^p` (for `p = 2`: `kp = wc^2`, `kd = 2 wc`), reference 0 in error coordinates.
pub fn adrc(p: usize, w0: f64, wc: f64, dt: f64) -> Result<EsoController, SimError> {
    EsoController::new(
        Eso::linear_bandwidth(p, w0, dt)?,
        ControlLaw::Pd(PdLaw::bandwidth(p, wc)?),
    )
}

/// Bi-limit fixed-time ESO (see [`Eso::fixed_time_bandwidth`]) + docs/MATH.md section 5 law, `rho = 0`.
pub fn fixed_time_eso_sliding(
    w0: f64,
    dt: f64,
    law: SlidingLaw,
) -> Result<EsoController, SimError> {
    with_sliding_law(law, |p| Eso::fixed_time_bandwidth(p, w0, dt))
}

/// Linear ESO of final bandwidth `w0` with the exponential gain ramp `ramp` + docs/MATH.md section 5 law,
/// `rho = 0`. With `theta = 0` the law is linear and the whole loop converges exponentially (the
/// comparison of the paper's Example 3).
///
/// ```
/// use ftofc_sim::baseline::{ramped_eso_sliding, GainRamp, SlidingLaw};
/// use ftofc_sim::OutputFeedback;
/// let law = SlidingLaw::new(vec![], 2.0, 0.0, 0.0).unwrap(); // p = 1: u = -2 y - xih_2
/// let ramp = GainRamp::between(1.0, 4.0, 2.0).unwrap();
/// let mut c = ramped_eso_sliding(4.0, ramp, 1e-3, law).unwrap();
/// assert_eq!(c.observer.gains(), &[8.0, 16.0]); // (s + 4)^2 once the ramp has ended
/// assert_eq!(c.step(1.0), -2.0);
/// ```
pub fn ramped_eso_sliding(
    w0: f64,
    ramp: GainRamp,
    dt: f64,
    law: SlidingLaw,
) -> Result<EsoController, SimError> {
    with_sliding_law(law, |p| {
        Ok(Eso::linear_bandwidth(p, w0, dt)?.with_gain_ramp(ramp))
    })
}

/// The observer `observer(p)` for the law's relative degree `p`, closed by the docs/MATH.md section 5 law.
fn with_sliding_law(
    law: SlidingLaw,
    observer: impl FnOnce(usize) -> Result<Eso, SimError>,
) -> Result<EsoController, SimError> {
    EsoController::new(observer(law.relative_degree())?, ControlLaw::Sliding(law))
}
