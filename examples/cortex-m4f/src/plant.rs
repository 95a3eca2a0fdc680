//! The plant of specs/example1.toml in `f32`: the integrator chain `x_1' = x_2`,
//! `x_2' = b u + d(t)`, `y = x_1`, advanced by plain explicit Euler with the right-hand side at
//! sample `k` (as `ftofc-sim`'s `integrator = "euler"`), and the spec's disturbance
//! `disturbance = "example1"`, `d(t) = (sin t + cos t) / 2`, written in `f32` with `+`, `-`,
//! `*`, `/` and one float-to-integer cast only, so that every target that rounds IEEE single
//! precision to nearest computes the same bits.

use core::f32::consts::{FRAC_PI_2, PI};

/// `2 pi` split for an exact range reduction: `TWO_PI_HI = 201/32` has 8 significant bits,
/// so `n * TWO_PI_HI` is exact for every `n < 2^16`; `TWO_PI_LO` is the rest of `2 pi`.
const TWO_PI_HI: f32 = 6.281_25;
const TWO_PI_LO: f32 = 1.935_307_2e-3;
const INV_TWO_PI: f32 = 0.159_154_94;

/// `sin x` for `x >= 0` (`x` up to about `4e5`), absolute error below `1e-6` for
/// `x <= 100` (host test against `f64::sin`).
///
/// Reduction to `r` in `[-pi, pi]` by whole turns, folding to `[-pi/2, pi/2]` by
/// `sin(pi - r) = sin r`, then the Taylor polynomial to degree 11 (truncation error below
/// `(pi/2)^13 / 13! < 4e-10`) by Horner in `r^2`.
pub fn sin(x: f32) -> f32 {
    // floor((x + pi) / 2 pi) for x >= 0: the cast truncates toward zero.
    let n = ((x + PI) * INV_TWO_PI) as u32 as f32;
    let mut r = (x - n * TWO_PI_HI) - n * TWO_PI_LO;
    if r > FRAC_PI_2 {
        r = PI - r;
    } else if r < -FRAC_PI_2 {
        r = -PI - r;
    }
    let r2 = r * r;
    let poly = 1.0
        - r2 / 6.0 * (1.0 - r2 / 20.0 * (1.0 - r2 / 42.0 * (1.0 - r2 / 72.0 * (1.0 - r2 / 110.0))));
    r * poly
}

/// The spec's `disturbance = "example1"`: `d(t) = (sin t + cos t) / 2`, `cos t = sin(t + pi/2)`.
pub fn disturbance(t: f32) -> f32 {
    0.5 * (sin(t) + sin(t + FRAC_PI_2))
}

/// The integrator chain of relative degree `P` with input gain `b` and the example-1
/// disturbance, state `x`.
pub struct Chain<const P: usize> {
    x: [f32; P],
    b: f32,
}

impl<const P: usize> Chain<P> {
    /// The chain at `x0`, input gain `b`.
    pub fn new(x0: [f32; P], b: f32) -> Self {
        Self { x: x0, b }
    }

    /// The measured output `y = x_1`.
    pub fn y(&self) -> f32 {
        self.x[0]
    }

    /// The state.
    pub fn state(&self) -> [f32; P] {
        self.x
    }

    /// One explicit-Euler step `dt` from `t` with input `u`: every right-hand side at `t`.
    pub fn euler(&mut self, t: f32, dt: f32, u: f32) {
        let x = self.x;
        for i in 0..P {
            let rate = if i + 1 < P {
                x[i + 1]
            } else {
                self.b * u + disturbance(t)
            };
            self.x[i] = x[i] + dt * rate;
        }
    }
}
