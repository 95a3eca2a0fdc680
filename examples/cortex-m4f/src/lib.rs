//! The `#[ftofc]` `f32` controller of `specs/example1.toml` in closed loop with an `f32`
//! integrator-chain plant, as one `no_std` library that the firmware (thumbv7em-none-eabihf,
//! under QEMU) and the host run unchanged: [`run`] writes the same lines on both, so that
//! `scripts/firmware-m4f.sh` can compare them bit for bit.
//!
//! [`generated_step`] and [`hand_step`] are `#[inline(never)]` wrappers around one `step` of
//! the generated and of the hand-written controller, so that each is one function in the
//! firmware's disassembly (the script counts their Thumb-2 instructions).
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod hand;
pub mod plant;
#[cfg(test)]
mod tests;

use core::fmt::{self, Write};
use ftofc_runtime::ftofc;

/// The controller of specs/example1.toml (`p = 2`), designed and verified at compile time by
/// the design library and generated in `f32`.
#[ftofc(p = 2, float = f32, spec = "../../specs/example1.toml")]
pub struct Controller;

/// The hand-written `f32` reference with the same design (`N = p + 1 = 3`).
pub type HandWritten = hand::Hand<3>;

/// The spec's `[plant]` table in `f32`: `x0 = [1.0, -1.0]`, `t_final = 10.0`, true input gain
/// `b` = the controller's `b0` = 1 (no `plant.b0`).
pub const X0: [f32; 2] = [1.0, -1.0];
/// `t_final / dt = 10 / 1e-4` samples: the spec's whole horizon.
pub const STEPS: u32 = 100_000;
/// One trajectory line every this many samples (the hash covers every sample).
pub const PRINT_EVERY: u32 = 1_000;

/// One `step` of the generated controller, as its own function.
#[inline(never)]
pub fn generated_step(c: &mut Controller, y: f32) -> f32 {
    c.step(y)
}

/// One `step` of the hand-written controller, as its own function.
#[inline(never)]
pub fn hand_step(c: &mut HandWritten, y: f32) -> f32 {
    c.step(y)
}

/// A controller in the loop: one sample and the estimates.
pub trait Sampled {
    /// Control for `y_k`, then the observer update.
    fn sample(&mut self, y: f32) -> f32;
    /// `[xih_1, xih_2, xih_3]`.
    fn estimates(&self) -> [f32; 3];
}

impl Sampled for Controller {
    fn sample(&mut self, y: f32) -> f32 {
        generated_step(self, y)
    }
    fn estimates(&self) -> [f32; 3] {
        Controller::estimates(self)
    }
}

impl Sampled for HandWritten {
    fn sample(&mut self, y: f32) -> f32 {
        hand_step(self, y)
    }
    fn estimates(&self) -> [f32; 3] {
        hand::Hand::estimates(self)
    }
}

/// 32-bit FNV-1a over the bit patterns of every value of the trajectory.
struct Fnv(u32);

impl Fnv {
    fn add(&mut self, v: f32) {
        for b in v.to_bits().to_le_bytes() {
            self.0 = (self.0 ^ u32::from(b)).wrapping_mul(0x0100_0193);
        }
    }
}

/// Runs `ctl` for [`STEPS`] samples of `dt` against the chain at [`X0`], writes the
/// trajectory every [`PRINT_EVERY`] samples (`k`, then the bits of `y_k`, `u_k`, `xih_1..3`
/// after the step, in hex) and a closing line with the final plant state and the FNV-1a hash
/// of `y, u, xih_1..3` over every sample. Returns the final output `y`.
pub fn closed_loop<C: Sampled>(
    name: &str,
    ctl: &mut C,
    dt: f32,
    out: &mut impl Write,
) -> Result<f32, fmt::Error> {
    let mut plant = plant::Chain::new(X0, 1.0);
    let mut hash = Fnv(0x811c_9dc5);
    for k in 0..STEPS {
        let y = plant.y();
        let u = ctl.sample(y);
        let xh = ctl.estimates();
        for v in [y, u, xh[0], xh[1], xh[2]] {
            hash.add(v);
        }
        if k % PRINT_EVERY == 0 {
            writeln!(
                out,
                "{name} k={k} y={:08x} u={:08x} xh={:08x},{:08x},{:08x}",
                y.to_bits(),
                u.to_bits(),
                xh[0].to_bits(),
                xh[1].to_bits(),
                xh[2].to_bits()
            )?;
        }
        plant.euler(k as f32 * dt, dt, u);
    }
    let x = plant.state();
    writeln!(
        out,
        "{name} end k={STEPS} x={:08x},{:08x} fnv1a={:08x}",
        x[0].to_bits(),
        x[1].to_bits(),
        hash.0
    )?;
    Ok(x[0])
}

/// The whole run: the generated controller's trajectory, then the hand-written one's, each
/// from its initial state (`gen` as [`Controller::new`], `hand` as [`HandWritten::new`] of
/// [`Controller::DESIGN`]; the firmware keeps them in static RAM, the host on the stack).
pub fn run(out: &mut impl Write, gen: &mut Controller, hand: &mut HandWritten) -> fmt::Result {
    let dt = Controller::DESIGN.dt() as f32;
    writeln!(
        out,
        "ftofc-m4f: specs/example1.toml, p = 2, f32, dt = {:08x}, {STEPS} samples",
        dt.to_bits()
    )?;
    closed_loop("generated", gen, dt, out)?;
    closed_loop("hand", hand, dt, out)?;
    Ok(())
}
