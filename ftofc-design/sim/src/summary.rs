//! The response summary `simulate` prints in plant units: settling time, overshoot, final
//! error, peak applied input and the fraction of samples at an input limit.
//!
//! Everything is of the noise-free output `y = h(t, x)` (the error coordinate the loop drives
//! to zero, so the "step" is `y(0)`) and of the applied input `u_plant = u / b0`, in the units of
//! `u_min`/`u_max`, accumulated one sample at a time without allocating.

/// Fraction of the run at its end over which the final error is measured, and for which a
/// settled quantity (the output within its band, the estimation errors within `tol`) must have
/// stayed settled for its settling or convergence time to count: the last 10 %.
pub const FINAL_WINDOW: f64 = 0.1;

/// The settling band: `|y| <= SETTLING_BAND |y(0)|` (2 %).
pub const SETTLING_BAND: f64 = 0.02;

/// Relative distance from a limit within which `u_plant` counts as saturated (the generated
/// code clamps `u_plant`; `u = b0 u_plant` and back may round by a few ulp).
const AT_LIMIT: f64 = 1e-9;

/// The response of one run in plant units (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Summary {
    /// First sample time after which `|y| <= 2 % |y(0)|` at every later sample, provided the
    /// last [`FINAL_WINDOW`] of the run is inside the band; `None` otherwise or when `y(0) = 0`.
    pub settling_time: Option<f64>,
    /// Largest excursion of `y` past zero (to the side opposite `y(0)`) in percent of `|y(0)|`
    /// (0 without an excursion; `None` when `y(0) = 0`).
    pub overshoot_percent: Option<f64>,
    /// `y(0)`, the size of the step the loop removes.
    pub y0: f64,
    /// `max |y|` over the last [`FINAL_WINDOW`] of the samples.
    pub final_error: f64,
    /// Mean of `y` over the same samples.
    pub final_mean: f64,
    /// Time of the first sample of that window (s).
    pub final_from: f64,
    /// Samples in that window (0 for a run stopped before it).
    pub final_samples: usize,
    /// `max |u_plant|` (units of `u_min`/`u_max`).
    pub peak_u_plant: f64,
    /// Fraction of samples with `u_plant` at `u_min` or `u_max` (0 without limits).
    pub saturated: f64,
}

/// Accumulates a [`Summary`] one sample at a time.
///
/// ```
/// use ftofc_sim::SummaryAccumulator;
/// // y = (1, 0.5, 0.01, -0.01, 0.0), u_plant at the upper limit twice.
/// let mut s = SummaryAccumulator::new(1.0, 5, (-1.0, 1.0));
/// for (k, (y, u)) in [(1.0, 1.0), (0.5, 1.0), (0.01, 0.3), (-0.01, 0.0), (0.0, 0.0)].into_iter().enumerate() {
///     s.push(k as f64, y, u);
/// }
/// let r = s.finish();
/// assert_eq!(r.settling_time, Some(2.0));
/// assert_eq!(r.overshoot_percent, Some(1.0));
/// assert_eq!((r.peak_u_plant, r.saturated), (1.0, 0.4));
/// assert_eq!((r.final_error, r.final_from), (0.0, 4.0));
/// ```
#[derive(Debug, Clone)]
pub struct SummaryAccumulator {
    dt: f64,
    /// First sample index of the final window.
    final_k: usize,
    samples: usize,
    limits: (f64, f64),
    y0: f64,
    band: f64,
    /// Time of the first sample after the latest one outside the band.
    settled_since: Option<f64>,
    outside: bool,
    excursion: f64,
    final_max: f64,
    final_sum: f64,
    final_n: usize,
    final_from: f64,
    peak_u: f64,
    at_limit: usize,
}

impl SummaryAccumulator {
    /// For `steps` samples of step `dt` and input limits `(u_min, u_max)` (infinite: none).
    pub fn new(dt: f64, steps: usize, limits: (f64, f64)) -> Self {
        let final_k = final_start(steps);
        Self {
            dt,
            final_k,
            samples: 0,
            limits,
            y0: 0.0,
            band: 0.0,
            settled_since: None,
            outside: true,
            excursion: 0.0,
            final_max: 0.0,
            final_sum: 0.0,
            final_n: 0,
            final_from: final_k as f64 * dt,
            peak_u: 0.0,
            at_limit: 0,
        }
    }

    /// Adds sample `k` (time `t`) with noise-free output `y` and applied input `u_plant`.
    #[inline]
    pub fn push(&mut self, t: f64, y: f64, u_plant: f64) {
        if self.samples == 0 {
            self.y0 = y;
            self.band = SETTLING_BAND * y.abs();
        }
        let out = y.abs() > self.band || y.is_nan();
        if out {
            self.settled_since = None;
        } else if self.outside {
            self.settled_since = Some(t);
        }
        self.outside = out;
        self.excursion = self.excursion.max(-y * self.y0.signum());
        if self.samples >= self.final_k {
            self.final_max = self.final_max.max(y.abs());
            self.final_sum += y;
            self.final_n += 1;
        }
        let a = u_plant.abs();
        self.peak_u = self.peak_u.max(a);
        let (lo, hi) = self.limits;
        let near = |l: f64| l.is_finite() && (u_plant - l).abs() <= AT_LIMIT * l.abs().max(1.0);
        if near(lo) || near(hi) {
            self.at_limit += 1;
        }
        self.samples += 1;
    }

    /// The summary of the samples pushed so far.
    pub fn finish(&self) -> Summary {
        let t_end = self.samples as f64 * self.dt;
        let step = self.y0 != 0.0;
        Summary {
            settling_time: settled(self.settled_since.filter(|_| step), t_end),
            overshoot_percent: step.then(|| 100.0 * self.excursion.max(0.0) / self.y0.abs()),
            y0: self.y0,
            final_error: self.final_max,
            final_mean: self.final_sum / self.final_n.max(1) as f64,
            final_from: self.final_from,
            final_samples: self.final_n,
            peak_u_plant: self.peak_u,
            saturated: self.at_limit as f64 / self.samples.max(1) as f64,
        }
    }
}

/// The first sample index of the final window of a run of `steps` samples: the last
/// `ceil(FINAL_WINDOW steps)` samples (at least one).
pub(crate) fn final_start(steps: usize) -> usize {
    steps - ((steps as f64 * FINAL_WINDOW).ceil() as usize).clamp(1, steps)
}

/// `since` if the quantity stayed settled from `since` over at least the last [`FINAL_WINDOW`]
/// of a run ending at `t_end`, else `None` ("not reached": settling in the last samples of a
/// run, or a noisy error that happens to be inside at the end, is not evidence).
pub(crate) fn settled(since: Option<f64>, t_end: f64) -> Option<f64> {
    since.filter(|&t0| t_end - t0 >= FINAL_WINDOW * t_end * (1.0 - 1e-12))
}

/// The summary block `simulate` prints (every line starts with its name).
pub fn render_summary(s: &Summary) -> String {
    let settle = match (s.settling_time, s.y0 != 0.0) {
        (Some(t), _) => format!(
            "{t:.4} s (|y| <= 2 % of |y(0)| = {:.3e} from then on)",
            SETTLING_BAND * s.y0.abs()
        ),
        (None, true) => format!(
            "not reached (|y| <= 2 % of |y(0)| = {:.3e} not held over the last 10 % of the run)",
            SETTLING_BAND * s.y0.abs()
        ),
        (None, false) => "not applicable (y(0) = 0)".into(),
    };
    let overshoot = match s.overshoot_percent {
        Some(o) => format!("{o:.2} % of |y(0)|"),
        None => "not applicable (y(0) = 0)".into(),
    };
    let final_error = if s.final_samples > 0 {
        format!(
            "max |y| = {:.3e}, mean y = {:.3e} over the last 10 % of the run (t >= {:.4} s)",
            s.final_error, s.final_mean, s.final_from
        )
    } else {
        format!(
            "n/a (the run stopped before its last 10 %, t >= {:.4} s)",
            s.final_from
        )
    };
    format!(
        "response of y (noise-free output, error coordinates) and of the applied input u_plant = u / b0:\n\
         settling time (2 %): {settle}\n\
         overshoot: {overshoot}\n\
         final error: {final_error}\n\
         peak |u_plant|: {:.6e} (units of u_min/u_max)\n\
         saturated: {:.2} % of samples at u_min or u_max\n",
        s.peak_u_plant,
        100.0 * s.saturated
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `y = e^{-t/tau}`: the 2 % settling time is `tau ln 50` (to within one sample), no
    /// overshoot, the final error is `e^{-0.9 t_f / tau}` (the first sample of the window).
    #[test]
    fn first_order_exponential() {
        let (tau, dt, steps) = (0.5, 1e-4, 50_000usize);
        let mut s = SummaryAccumulator::new(dt, steps, (f64::NEG_INFINITY, f64::INFINITY));
        for k in 0..steps {
            let t = k as f64 * dt;
            s.push(t, (-t / tau).exp(), 0.0);
        }
        let r = s.finish();
        let ts = r.settling_time.unwrap();
        assert!((ts - tau * 50f64.ln()).abs() <= dt, "{ts}");
        assert_eq!(r.overshoot_percent, Some(0.0));
        let t_f = steps as f64 * dt;
        assert!((r.final_from - 0.9 * t_f).abs() < 1e-12);
        assert!((r.final_error - (-0.9 * t_f / tau).exp()).abs() < 1e-12);
        assert_eq!(r.saturated, 0.0);
    }

    /// `y = e^{-z w t} (cos(w_d t) + z w / w_d sin(w_d t))`, the unit-step error of a second
    /// order system: overshoot `exp(-pi z / sqrt(1 - z^2))`.
    #[test]
    fn second_order_overshoot() {
        let (z, w, dt, steps) = (0.3f64, 10.0, 1e-5, 300_000usize);
        let wd = w * (1.0 - z * z).sqrt();
        let mut s = SummaryAccumulator::new(dt, steps, (-1.0, 1.0));
        for k in 0..steps {
            let t = k as f64 * dt;
            let y = (-z * w * t).exp() * ((wd * t).cos() + z * w / wd * (wd * t).sin());
            s.push(t, y, if k < steps / 4 { -1.0 } else { 0.5 });
        }
        let r = s.finish();
        let want = 100.0 * (-std::f64::consts::PI * z / (1.0 - z * z).sqrt()).exp();
        assert!(
            (r.overshoot_percent.unwrap() - want).abs() < 1e-4,
            "{r:?} vs {want}"
        );
        assert!((r.saturated - 0.25).abs() < 1e-12);
        assert_eq!(r.peak_u_plant, 1.0);
    }

    /// Settling in the last 10 % of the run, or never, is "not reached".
    #[test]
    fn late_or_no_settling_is_not_reached() {
        let mut s = SummaryAccumulator::new(1.0, 100, (f64::NEG_INFINITY, f64::INFINITY));
        for k in 0..100 {
            s.push(k as f64, if k < 95 { 1.0 } else { 0.0 }, 0.0);
        }
        assert_eq!(s.finish().settling_time, None);
        assert_eq!(settled(Some(90.0), 100.0), Some(90.0));
        assert_eq!(settled(Some(90.5), 100.0), None);
        let mut z = SummaryAccumulator::new(1.0, 10, (f64::NEG_INFINITY, f64::INFINITY));
        z.push(0.0, 0.0, 0.0);
        assert_eq!(z.finish().settling_time, None);
        assert_eq!(z.finish().overshoot_percent, None);
    }
}
