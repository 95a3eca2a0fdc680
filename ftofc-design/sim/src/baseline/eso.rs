//! Extended state observers: linear and bi-limit (fixed-time) injections, with constant gains or
//! an exponential time-varying gain ramp.

use super::law::binomial;
use crate::error::{positive, SimError};
use crate::plants::MAX_STATES;

/// Output-error injection `phi_i(e)` of an [`Eso`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Injection {
    /// `phi_i(e) = e`.
    Linear,
    /// Bi-limit homogeneous (docs/MATH.md section 7):
    /// `phi_i(e) = (|e|^{a_i} + |e|^{b_i}) sgn(e)`, `a_i = i a - (i - 1)`, `b_i = i b - (i - 1)`,
    /// with `a` in `(1 - 1/n, 1)` and `b` in `(1, 1 + 1/n)`. `a = b = 1` gives `2 e`.
    BiLimit {
        /// Low-degree exponent base `a`.
        a: f64,
        /// High-degree exponent base `b`.
        b: f64,
    },
}

/// Exponential time-varying gain (the time-varying-gain ESO of Guo and Zhao): the gain scale
///
/// `r(t) = min(r_0 e^{a t}, 1)`
///
/// multiplies injection `i` by `r(t)^i`, so an ESO whose constant gains are those of bandwidth
/// `w0` starts at bandwidth `r_0 w0` and reaches `w0` at `t_1 = ln(1 / r_0) / a`. Starting low
/// avoids the peaking of a high-gain observer started far from the state; the convergence is
/// exponential, not finite-time.
///
/// ```
/// use ftofc_sim::baseline::GainRamp;
/// let r = GainRamp::new(0.25, 2.0f64.ln()).unwrap(); // doubles every second
/// assert_eq!(r.scale(0.0), 0.25);
/// assert!((r.scale(1.0) - 0.5).abs() < 1e-15);
/// assert_eq!(r.scale(5.0), 1.0);
/// assert!((r.ramp_time() - 2.0).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GainRamp {
    start: f64,
    rate: f64,
}

impl GainRamp {
    /// Ramp from `r_0 = start` in `(0, 1]` at rate `a = rate > 0` (1/s).
    pub fn new(start: f64, rate: f64) -> Result<Self, SimError> {
        if !(start > 0.0 && start <= 1.0) {
            return Err(SimError::Invalid {
                field: "observer.ramp_start",
                value: start,
                rule: "must be in (0, 1]",
            });
        }
        Ok(Self {
            start,
            rate: positive("observer.ramp_rate", rate)?,
        })
    }

    /// The ramp from bandwidth `w_start` to `w0` that ends at `t_end`:
    /// `r_0 = w_start / w0`, `a = ln(w0 / w_start) / t_end` (needs `0 < w_start < w0`).
    ///
    /// ```
    /// use ftofc_sim::baseline::GainRamp;
    /// let r = GainRamp::between(1.0, 8.0, 3.0).unwrap();
    /// assert_eq!(r.start(), 0.125);
    /// assert!((r.rate() - 2.0f64.ln()).abs() < 1e-15);
    /// assert!((r.ramp_time() - 3.0).abs() < 1e-12);
    /// ```
    pub fn between(w_start: f64, w0: f64, t_end: f64) -> Result<Self, SimError> {
        let w_start = positive("observer.ramp_start", w_start)?;
        let w0 = positive("observer.w0", w0)?;
        let t_end = positive("observer.T", t_end)?;
        if w_start >= w0 {
            return Err(SimError::Invalid {
                field: "observer.ramp_start",
                value: w_start,
                rule: "must be below the final bandwidth w0",
            });
        }
        Self::new(w_start / w0, (w0 / w_start).ln() / t_end)
    }

    /// `r_0`.
    pub fn start(&self) -> f64 {
        self.start
    }
    /// `a` in 1/s.
    pub fn rate(&self) -> f64 {
        self.rate
    }
    /// `t_1 = ln(1 / r_0) / a`: when the scale reaches 1.
    pub fn ramp_time(&self) -> f64 {
        -self.start.ln() / self.rate
    }
    /// `r(t) = min(r_0 e^{a t}, 1)`.
    #[inline]
    pub fn scale(&self, t: f64) -> f64 {
        (self.start * (self.rate * t).exp()).min(1.0)
    }
}

/// ESO of order `n = p + 1` for `xi_p' = u + Delta`, discretised by explicit Euler:
///
/// `xih_i' = xih_{i+1} + [i = p] u + r^i l_i phi_i(y - xih_1)`, `xih_{n}' = r^n l_n phi_n(y - xih_1)`,
///
/// with `r = 1` (constant gains) or `r = r(t_k)` of a [`GainRamp`] ([`Eso::with_gain_ramp`]).
/// Starts (and resets) at `xih = 0` and `t = 0`, like the paper's observers.
///
/// ```
/// use ftofc_sim::baseline::Eso;
/// let mut o = Eso::linear_bandwidth(1, 10.0, 1e-3).unwrap();
/// assert_eq!(o.gains(), &[20.0, 100.0]);
/// o.update(1.0, 0.0);
/// assert_eq!(o.state(), &[0.02, 0.1]);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Eso {
    p: usize,
    dt: f64,
    gains: Vec<f64>,
    injection: Injection,
    exp_a: Vec<f64>,
    exp_b: Vec<f64>,
    ramp: Option<GainRamp>,
    /// Steps taken since the last reset (drives the ramp; `t_k = k dt`).
    k: u64,
    xh: Vec<f64>,
}

fn check_p(p: usize) -> Result<usize, SimError> {
    if (1..=MAX_STATES).contains(&p) {
        Ok(p)
    } else {
        Err(SimError::Invalid {
            field: "p",
            value: p as f64,
            rule: "must be an integer in 1..=8",
        })
    }
}

/// `l_i = binom(n, i) w0^i`, the coefficients of `(s + w0)^n`.
fn bandwidth_gains(n: usize, w0: f64) -> Vec<f64> {
    (1..=n)
        .map(|i| binomial(n, i) * w0.powi(i as i32))
        .collect()
}

impl Eso {
    /// General constructor: `gains = (l_1..l_n)` with `n = p + 1` (finite, `> 0`), step `dt > 0`.
    pub fn new(gains: Vec<f64>, injection: Injection, dt: f64) -> Result<Self, SimError> {
        if gains.len() < 2 {
            return Err(SimError::Length {
                field: "observer.L",
                expected: 2,
                got: gains.len(),
            });
        }
        let p = check_p(gains.len() - 1)?;
        let n = p + 1;
        for &l in &gains {
            positive("observer.L", l)?;
        }
        let dt = positive("dt", dt)?;
        let (a, b) = match injection {
            Injection::Linear => (1.0, 1.0),
            Injection::BiLimit { a, b } => {
                let lo = 1.0 - 1.0 / n as f64;
                let hi = 1.0 + 1.0 / n as f64;
                // a = b = 1 (linear limit) is allowed so the two can be compared exactly.
                if !(a > lo && a <= 1.0) {
                    return Err(SimError::Invalid {
                        field: "observer.a",
                        value: a,
                        rule: "must be in (1 - 1/n, 1], n = p + 1",
                    });
                }
                if !(b >= 1.0 && b < hi) {
                    return Err(SimError::Invalid {
                        field: "observer.b",
                        value: b,
                        rule: "must be in [1, 1 + 1/n), n = p + 1",
                    });
                }
                (a, b)
            }
        };
        let exp = |c: f64| (1..=n).map(|i| i as f64 * c - (i - 1) as f64).collect();
        Ok(Self {
            p,
            dt,
            gains,
            injection,
            exp_a: exp(a),
            exp_b: exp(b),
            ramp: None,
            k: 0,
            xh: vec![0.0; n],
        })
    }

    /// Linear ESO with bandwidth `w0` (rad/s): all observer poles at `-w0`.
    pub fn linear_bandwidth(p: usize, w0: f64, dt: f64) -> Result<Self, SimError> {
        let n = check_p(p)? + 1;
        let w0 = positive("observer.w0", w0)?;
        Self::new(bandwidth_gains(n, w0), Injection::Linear, dt)
    }

    /// Bi-limit fixed-time ESO with default exponents `a = 1 - 1/(2n)`, `b = 1 + 1/(2n)` and
    /// gains `k_i = binom(n, i) w0^i / 2`.
    ///
    /// Fairness: since `a + b = 2`, the slope of `phi_i` at `|e| = 1` is `a_i + b_i = 2`, so at
    /// unit error this observer has exactly the linear ESO's bandwidth-`w0` gains; it is faster
    /// for large errors and (finite-time) for small ones.
    pub fn fixed_time_bandwidth(p: usize, w0: f64, dt: f64) -> Result<Self, SimError> {
        let n = check_p(p)? + 1;
        let w0 = positive("observer.w0", w0)?;
        let gains = bandwidth_gains(n, w0)
            .into_iter()
            .map(|l| 0.5 * l)
            .collect();
        let h = 0.5 / n as f64;
        Self::new(
            gains,
            Injection::BiLimit {
                a: 1.0 - h,
                b: 1.0 + h,
            },
            dt,
        )
    }

    /// The same observer with the time-varying gains `r(t)^i l_i` of `ramp`.
    ///
    /// ```
    /// use ftofc_sim::baseline::{Eso, GainRamp};
    /// let ramp = GainRamp::new(0.5, 1.0).unwrap();
    /// let mut o = Eso::linear_bandwidth(1, 10.0, 1e-3).unwrap().with_gain_ramp(ramp);
    /// o.update(1.0, 0.0); // r = 0.5 at t = 0: gains (0.5 * 20, 0.25 * 100)
    /// assert_eq!(o.state(), &[0.01, 0.025]);
    /// ```
    pub fn with_gain_ramp(mut self, ramp: GainRamp) -> Self {
        self.ramp = Some(ramp);
        self
    }

    /// The gain ramp, if any.
    pub fn gain_ramp(&self) -> Option<GainRamp> {
        self.ramp
    }

    /// Relative degree `p`.
    pub fn relative_degree(&self) -> usize {
        self.p
    }
    /// Gains `l_1..l_n`.
    pub fn gains(&self) -> &[f64] {
        &self.gains
    }
    /// The injection.
    pub fn injection(&self) -> Injection {
        self.injection
    }
    /// Step `dt` in s.
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// Estimates `xih_1..xih_n`.
    pub fn state(&self) -> &[f64] {
        &self.xh
    }
    /// Sets the estimates to 0 and the ramp's clock to `t = 0`.
    pub fn reset(&mut self) {
        self.xh.fill(0.0);
        self.k = 0;
    }

    /// One explicit Euler step with measurement `y` and applied normalised input `u`.
    #[inline]
    pub fn update(&mut self, y: f64, u: f64) {
        let e = y - self.xh[0];
        match self.injection {
            Injection::Linear => self.advance(u, |_| e),
            Injection::BiLimit { .. } => {
                let m = e.abs();
                let (ea, eb) = (&self.exp_a, &self.exp_b);
                let phi = |i: usize| (m.powf(ea[i]) + m.powf(eb[i])).copysign(e);
                let mut v = [0.0; MAX_STATES + 1];
                for (i, vi) in v.iter_mut().enumerate().take(self.p + 1) {
                    *vi = phi(i);
                }
                self.advance(u, |i| v[i]);
            }
        }
    }

    /// `xih_i += dt (xih_{i+1} + [i = p] u + r^i l_i phi_i)`, ascending and in place: `xh[i]`
    /// reads `xh[i + 1]` before that is overwritten. Without a ramp `r = 1`.
    #[inline]
    fn advance(&mut self, u: f64, phi: impl Fn(usize) -> f64) {
        let (p, dt) = (self.p, self.dt);
        // r^i l_i, accumulated; `1.0 * l` is `l` exactly, so constant gains are unchanged.
        let r = self.ramp.map_or(1.0, |g| g.scale(self.k as f64 * dt));
        let mut ri = 1.0;
        for (i, l) in self.gains[..p].iter().enumerate() {
            ri *= r;
            let input = if i + 1 == p { u } else { 0.0 };
            self.xh[i] += dt * (self.xh[i + 1] + input + ri * l * phi(i));
        }
        ri *= r;
        self.xh[p] += dt * (ri * self.gains[p]) * phi(p);
        self.k = self.k.saturating_add(1);
    }
}
