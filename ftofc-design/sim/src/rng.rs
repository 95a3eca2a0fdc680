//! Seeded pseudo-random numbers without dependencies: SplitMix64 plus Box-Muller.
//!
//! SplitMix64 (Steele, Lea, Flood 2014) is used both as a sequential generator and as a
//! counter-based one (`k`-th output computed directly), so noise values depend only on
//! `(seed, sample index)` and never on the simulation step size.

const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// The SplitMix64 output function applied to a state word.
#[inline]
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// `k`-th output (0-based) of the SplitMix64 stream started from `seed`, in O(1).
///
/// ```
/// use ftofc_sim::rng::{splitmix64_at, SplitMix64};
/// let mut g = SplitMix64::new(7);
/// g.next_u64();
/// assert_eq!(g.next_u64(), splitmix64_at(7, 1));
/// ```
#[inline]
pub fn splitmix64_at(seed: u64, k: u64) -> u64 {
    mix(seed.wrapping_add(k.wrapping_add(1).wrapping_mul(GOLDEN)))
}

/// Uniform in the open interval (0, 1) from 53 random bits (never 0, so `ln` is finite).
#[inline]
fn open01(bits: u64) -> f64 {
    ((bits >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// Standard normal value (mean 0, variance 1) from two uniforms in (0, 1) (Box-Muller, cosine branch).
#[inline]
fn box_muller(u1: f64, u2: f64) -> f64 {
    (-2.0 * u1.ln()).sqrt() * (core::f64::consts::TAU * u2).cos()
}

/// The `k`-th standard normal value of the stream `seed`, computed directly (counter based).
///
/// ```
/// use ftofc_sim::rng::gaussian_at;
/// assert_eq!(gaussian_at(3, 10), gaussian_at(3, 10));
/// assert_ne!(gaussian_at(3, 10), gaussian_at(3, 11));
/// ```
#[inline]
pub fn gaussian_at(seed: u64, k: u64) -> f64 {
    let k2 = k.wrapping_mul(2);
    box_muller(
        open01(splitmix64_at(seed, k2)),
        open01(splitmix64_at(seed, k2.wrapping_add(1))),
    )
}

/// Sequential SplitMix64 generator, for draws that are not tied to time (initial conditions,
/// model-uncertainty factors in Monte Carlo sweeps).
///
/// ```
/// use ftofc_sim::rng::SplitMix64;
/// let mut g = SplitMix64::new(42);
/// let u = g.uniform(-1.0, 1.0);
/// assert!((-1.0..1.0).contains(&u));
/// ```
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    seed: u64,
    k: u64,
}

impl SplitMix64 {
    /// A generator for `seed`; equal seeds give equal streams.
    pub fn new(seed: u64) -> Self {
        Self { seed, k: 0 }
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let v = splitmix64_at(self.seed, self.k);
        self.k = self.k.wrapping_add(1);
        v
    }

    /// Uniform in `[lo, hi)` (returns `lo` when `hi <= lo`).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        if hi > lo {
            lo + (hi - lo) * u
        } else {
            lo
        }
    }

    /// Standard normal value (mean 0, variance 1).
    pub fn gaussian(&mut self) -> f64 {
        let u1 = open01(self.next_u64());
        let u2 = open01(self.next_u64());
        box_muller(u1, u2)
    }
}
