//! The integrator chain (Example 1 for `p = 2`) and its compile-time-order twin.

use super::{Plant, PlantContext, MAX_STATES};
use crate::error::SimError;

/// Integrator chain `x_i' = x_{i+1}`, `x_p' = b u + d(t)`, `y = x_1`
/// (Example 1 is `p = 2`, `b = b0 = 1`).
///
/// `b0` is the nominal gain the controller assumes; `b` the true one (default `b0`), so
/// `Delta = (b - b0) u + d`.
///
/// ```
/// use ftofc_sim::{Chain, Plant};
/// let c = Chain::new(2, 1.0).unwrap();
/// let mut dx = [0.0; 2];
/// c.derivative(0.0, &[1.0, -1.0], 3.0, 0.5, &mut dx);
/// assert_eq!(dx, [-1.0, 3.5]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chain {
    p: usize,
    b0: f64,
    b: f64,
}

impl Chain {
    /// Chain of relative degree `p` (`1..=8`) with input gain `b0` (finite, non-zero).
    pub fn new(p: usize, b0: f64) -> Result<Self, SimError> {
        if !(1..=MAX_STATES).contains(&p) {
            return Err(SimError::Invalid {
                field: "plant.p",
                value: p as f64,
                rule: "must be an integer in 1..=8",
            });
        }
        let b0 = nonzero("plant.b0", b0)?;
        Ok(Self { p, b0, b: b0 })
    }

    /// The spec's chain: relative degree `p`, nominal gain the controller's `b0`, true gain
    /// `plant.b0` (default the controller's `b0`) times the sweep's factor.
    pub fn from_spec(cx: &PlantContext<'_>) -> Result<Self, SimError> {
        let b_true = cx.plant.b0.unwrap_or(cx.b0);
        let b = match cx.uncertainty {
            Some(f) => b_true * f,
            None => b_true,
        };
        Chain::new(cx.p, cx.b0).and_then(|c| c.with_true_gain(b))
    }

    /// Sets the true input gain `b` (model uncertainty), finite and non-zero.
    pub fn with_true_gain(mut self, b: f64) -> Result<Self, SimError> {
        self.b = nonzero("plant.b", b)?;
        Ok(self)
    }

    /// True input gain `b`.
    pub fn true_gain(&self) -> f64 {
        self.b
    }

    /// The same chain with its order `P` fixed at compile time, if `P` is this chain's order.
    ///
    /// Equations and results are identical; the harness's loop then knows every state
    /// dimension statically and can keep the plant state in registers (the simulation
    /// dispatches to it once per run).
    ///
    /// ```
    /// use ftofc_sim::{Chain, Plant};
    /// let c = Chain::new(2, 1.0).unwrap();
    /// assert!(c.fixed::<3>().is_none());
    /// let f = c.fixed::<2>().unwrap();
    /// let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
    /// c.derivative(0.0, &[1.0, -1.0], 3.0, 0.5, &mut a);
    /// f.derivative(0.0, &[1.0, -1.0], 3.0, 0.5, &mut b);
    /// assert_eq!(a, b);
    /// ```
    pub fn fixed<const P: usize>(&self) -> Option<FixedChain<P>> {
        (self.p == P).then_some(FixedChain {
            b0: self.b0,
            b: self.b,
        })
    }
}

fn nonzero(field: &'static str, v: f64) -> Result<f64, SimError> {
    if v.is_finite() && v != 0.0 {
        Ok(v)
    } else {
        Err(SimError::Invalid {
            field,
            value: v,
            rule: "must be finite and non-zero",
        })
    }
}

/// A [`Chain`] whose order `P` is a compile-time constant (see [`Chain::fixed`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedChain<const P: usize> {
    b0: f64,
    b: f64,
}

/// `dx` of the chain of order `p`: `dx_i = x_{i+1}`, `dx_p = b u + d`.
#[inline(always)]
fn chain_derivative(p: usize, b: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]) {
    // LLVM turns a short copy loop into a `memmove` call, which costs more per step than
    // the moves; the common small orders are spelled out.
    match p {
        1 => {}
        2 => dx[0] = x[1],
        3 => {
            dx[0] = x[1];
            dx[1] = x[2];
        }
        _ => dx[..p - 1].copy_from_slice(&x[1..p]),
    }
    dx[p - 1] = b * u + d;
}

/// The chain's extended state: `(x_1, ..., x_p, (b - b0) u + d)`.
#[inline(always)]
fn chain_extended_state(p: usize, b: f64, b0: f64, x: &[f64], u: f64, d: f64, out: &mut [f64]) {
    match p {
        1 => out[0] = x[0],
        2 => {
            out[0] = x[0];
            out[1] = x[1];
        }
        _ => out[..p].copy_from_slice(&x[..p]),
    }
    out[p] = (b - b0) * u + d;
}

/// The [`Plant`] methods of a chain of order `$p` with gains `$s.b`, `$s.b0`.
macro_rules! chain_plant {
    ($s:ident, $p:expr) => {
        fn state_dim(&$s) -> usize {
            $p
        }
        fn relative_degree(&$s) -> usize {
            $p
        }
        fn nominal_gain(&$s) -> f64 {
            $s.b0
        }
        #[inline(always)]
        fn output(&$s, _t: f64, x: &[f64]) -> f64 {
            x[0]
        }
        #[inline(always)]
        fn derivative(&$s, _t: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]) {
            chain_derivative($p, $s.b, x, u, d, dx)
        }
        #[inline(always)]
        fn extended_state(&$s, _t: f64, x: &[f64], u: f64, d: f64, out: &mut [f64]) {
            chain_extended_state($p, $s.b, $s.b0, x, u, d, out)
        }
    };
}

impl Plant for Chain {
    chain_plant!(self, self.p);
}

impl<const P: usize> Plant for FixedChain<P> {
    chain_plant!(self, P);
}
