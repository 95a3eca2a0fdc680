//! Sample clocks of the harness: the fixed period (`t_k = k dt`, never accumulated) and the
//! jittered one of `[sweep] dt_jitter` (each sample's period `h_k` drawn uniformly from
//! `[h_lo, h_hi]` by its own stream, `t_{k+1} = t_k + h_k` accumulated).

use crate::error::{positive, SimError};
use crate::rng::SplitMix64;

/// A per-sample period draw: `h_k ~ U[lo, hi)` from `SplitMix64(seed)` (`hi == lo`: `lo`).
///
/// The run samples `t_k` while `t_k < t_final - dt / 2` (`dt` the nominal period), so without
/// jitter the count is the fixed clock's `N = round(t_final / dt)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodJitter {
    /// Shortest period (s, `> 0`).
    pub lo: f64,
    /// Longest period (s, `>= lo`).
    pub hi: f64,
    /// Seed of the period stream (in a sweep, drawn from the run's stream).
    pub seed: u64,
}

impl PeriodJitter {
    /// Validates the range; returns the largest number of samples a run to `t_final` can take.
    pub(crate) fn max_steps(&self, t_final: f64) -> Result<f64, SimError> {
        let lo = positive("sweep.dt_jitter", self.lo)?;
        let hi = positive("sweep.dt_jitter", self.hi)?;
        if lo > hi {
            return Err(SimError::Invalid {
                field: "sweep.dt_jitter",
                value: lo,
                rule: "the shortest period must be <= the longest",
            });
        }
        Ok((t_final / lo).ceil() + 1.0)
    }
}

/// Where the samples of a run are: yields `(t_k, h_k)` in order.
pub(crate) trait Clock {
    /// `true` for a variable period (the controller gets `h_k`, metrics weigh by it).
    const VARIABLE: bool;
    /// The next sample time and its period, or `None` at the end of the run.
    fn next(&mut self) -> Option<(f64, f64)>;
    /// End of the run (the time after the last sample).
    fn end(&self) -> f64;
    /// `(min h_k, max h_k)` so far (`None` for the fixed clock).
    fn periods(&self) -> Option<(f64, f64)>;
}

/// `t_k = k dt` for `k = 0..steps` (the same bits as `k as f64 * dt`).
pub(crate) struct Fixed {
    pub(crate) k: usize,
    pub(crate) steps: usize,
    pub(crate) dt: f64,
}

impl Clock for Fixed {
    const VARIABLE: bool = false;
    #[inline]
    fn next(&mut self) -> Option<(f64, f64)> {
        (self.k < self.steps).then(|| {
            let t = self.k as f64 * self.dt;
            self.k += 1;
            (t, self.dt)
        })
    }
    fn end(&self) -> f64 {
        self.steps as f64 * self.dt
    }
    fn periods(&self) -> Option<(f64, f64)> {
        None
    }
}

/// The accumulated clock of a [`PeriodJitter`].
pub(crate) struct Jittered {
    t: f64,
    until: f64,
    lo: f64,
    hi: f64,
    rng: SplitMix64,
    min: f64,
    max: f64,
}

impl Jittered {
    /// Samples while `t_k < t_final - dt / 2`.
    pub(crate) fn new(j: &PeriodJitter, t_final: f64, dt: f64) -> Self {
        Self {
            t: 0.0,
            until: t_final - 0.5 * dt,
            lo: j.lo,
            hi: j.hi,
            rng: SplitMix64::new(j.seed),
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }
}

impl Clock for Jittered {
    const VARIABLE: bool = true;
    #[inline]
    fn next(&mut self) -> Option<(f64, f64)> {
        (self.t < self.until).then(|| {
            let h = self.rng.uniform(self.lo, self.hi);
            self.min = self.min.min(h);
            self.max = self.max.max(h);
            let t = self.t;
            self.t += h;
            (t, h)
        })
    }
    fn end(&self) -> f64 {
        self.t
    }
    fn periods(&self) -> Option<(f64, f64)> {
        (self.min <= self.max).then_some((self.min, self.max))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jittered_periods_stay_in_range_and_cover_the_run() {
        let j = PeriodJitter {
            lo: 0.8e-3,
            hi: 1.2e-3,
            seed: 5,
        };
        let mut c = Jittered::new(&j, 1.0, 1e-3);
        let (mut n, mut sum) = (0usize, 0.0);
        while let Some((t, h)) = c.next() {
            assert!((0.8e-3..1.2e-3).contains(&h));
            assert!((t - sum).abs() < 1e-12);
            sum += h;
            n += 1;
        }
        // Mean 1e-3: about 1000 samples; the end is past t_final - dt / 2.
        assert!((950..=1050).contains(&n), "{n}");
        assert!(c.end() >= 1.0 - 0.5e-3 && c.end() < 1.0 - 0.5e-3 + 1.2e-3);
        let (lo, hi) = c.periods().unwrap();
        assert!(lo < 0.81e-3 && hi > 1.19e-3, "{lo} {hi}");
        assert!(n as f64 <= j.max_steps(1.0).unwrap());
    }
}
