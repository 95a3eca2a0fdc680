//! Seeded band-limited white measurement noise, as Simulink's "Band-Limited White Noise" block.

use super::error::{non_negative, positive, SimError};
use super::rng::gaussian_at;
use ftofc_design_core::spec::NoiseSpec;

/// Zero-order-held Gaussian sequence: on `[k Ts, (k+1) Ts)` the value is
/// `sqrt(power / Ts) * N_k` with `N_k` the `k`-th standard normal draw of `seed`.
///
/// The variance `power / Ts` makes the power spectral density approximately `power` (units of
/// `y^2 / Hz`) below the band limit `1 / (2 Ts)`, as in Simulink. Values depend only on
/// `(seed, k)`, so they do not change with the simulation step `dt`.
///
/// Spec form: `noise = { kind = "band_limited_white", power = 1e-6, sample_time = 1e-3, seed = 1 }`.
///
/// ```
/// use ftofc_sim::BandLimitedWhite;
/// let n = BandLimitedWhite::new(1e-4, 0.01, 7).unwrap();
/// assert_eq!(n.value(0.001), n.value(0.009)); // held within one sample
/// assert!((n.variance() - 1e-2).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BandLimitedWhite {
    /// Noise power (PSD height), `>= 0`, units `y^2 s`.
    pub power: f64,
    /// Hold time `Ts` in seconds, `> 0`.
    pub sample_time: f64,
    /// Seed; equal seeds give equal sequences.
    pub seed: u64,
}

impl BandLimitedWhite {
    /// The noise of the spec's `[plant] noise` table, validated.
    ///
    /// ```
    /// use ftofc_sim::{BandLimitedWhite, NoiseSpec};
    /// let spec = NoiseSpec { power: 1e-6, sample_time: 1e-3, seed: 3 };
    /// assert_eq!(BandLimitedWhite::from_spec(&spec), BandLimitedWhite::new(1e-6, 1e-3, 3));
    /// ```
    pub fn from_spec(n: &NoiseSpec) -> Result<Self, SimError> {
        Self::new(n.power, n.sample_time, n.seed)
    }

    /// Validated constructor.
    pub fn new(power: f64, sample_time: f64, seed: u64) -> Result<Self, SimError> {
        let n = Self {
            power,
            sample_time,
            seed,
        };
        n.validate()?;
        Ok(n)
    }

    /// Checks `power >= 0` and `sample_time > 0` (both finite).
    pub fn validate(&self) -> Result<(), SimError> {
        non_negative("plant.noise.power", self.power)?;
        positive("plant.noise.sample_time", self.sample_time)?;
        Ok(())
    }

    /// Variance of each held value: `power / sample_time`.
    pub fn variance(&self) -> f64 {
        self.power / self.sample_time
    }

    /// Index of the hold interval containing `t` (`t < 0` maps to 0).
    ///
    /// A relative slack of 1e-9 keeps `t = k Ts` computed in floating point in interval `k`.
    pub fn sample_index(&self, t: f64) -> u64 {
        let r = t / self.sample_time;
        if r > 0.0 {
            (r + 1e-9 * r.max(1.0)).floor() as u64
        } else {
            0
        }
    }

    /// Value of the `k`-th held sample.
    pub fn sample(&self, k: u64) -> f64 {
        self.variance().sqrt() * gaussian_at(self.seed, k)
    }

    /// Noise value at time `t` (seconds).
    pub fn value(&self, t: f64) -> f64 {
        self.sample(self.sample_index(t))
    }
}

/// Caches the current held value so a simulation loop draws once per hold interval.
#[derive(Debug, Clone)]
pub(crate) struct NoiseSampler {
    noise: BandLimitedWhite,
    k: u64,
    value: f64,
}

impl NoiseSampler {
    pub(crate) fn new(noise: BandLimitedWhite) -> Self {
        Self {
            noise,
            k: 0,
            value: noise.sample(0),
        }
    }

    #[inline]
    pub(crate) fn value(&mut self, t: f64) -> f64 {
        let k = self.noise.sample_index(t);
        if k != self.k {
            self.k = k;
            self.value = self.noise.sample(k);
        }
        self.value
    }
}
