//! The `float = f32` generated observer replayed open loop on a recorded run (`simulate
//! --float f32`): the measurements `y_k` and the applied inputs `u_k` of the `f64` run are fed
//! to the `f32` generated observer and to the `f64` one, so their difference is the observer's
//! round-off drift (what the bound of docs/MATH.md section 12 is about), not the divergence of
//! two closed loops whose different controls feed back.
//!
//! Only the boundary converts: `y` and `u` to `f32` going in, the estimates to `f64` coming
//! out; the observer itself is the macro-generated `f32` code.

use crate::generated::{Controller, Generated};
use crate::Trajectory;
use ftofc_design_core::spec::ObserverStart;
use ftofc_runtime::{ftofc, Design, DesignError};

macro_rules! observers_f32 {
    ($($name:ident = $p:tt),* $(,)?) => {
        $(
            #[doc = concat!("`#[ftofc(p = ", stringify!($p), ", float = f32)]`: the generated `f32` observer/controller for relative degree ", stringify!($p), ".")]
            #[ftofc(p = $p, float = f32)]
            #[derive(Debug)]
            pub struct $name;
        )*

        /// One generated `f32` observer, chosen at run time by the design's `p`.
        #[derive(Debug)]
        enum Observer32 {
            $($name($name),)*
        }

        impl Observer32 {
            fn new(design: &Design) -> Result<Self, DesignError> {
                Ok(match design.p() {
                    $($p => Observer32::$name($name::from_design(design)?),)*
                    found => return Err(DesignError::WrongP { expected: 8, found }),
                })
            }
            fn reset_to(&mut self, y: f64) {
                match self { $(Observer32::$name(c) => c.reset_to(y as f32),)* }
            }
            fn observe(&mut self, y: f64, u: f64) {
                match self { $(Observer32::$name(c) => c.observe(y as f32, u as f32),)* }
            }
            fn estimates_into(&self, out: &mut [f64]) {
                match self {
                    $(Observer32::$name(c) => {
                        for (o, v) in out.iter_mut().zip(c.estimates()) {
                            *o = f64::from(v);
                        }
                    })*
                }
            }
        }
    };
}

observers_f32!(
    Ftofc1F32 = 1,
    Ftofc2F32 = 2,
    Ftofc3F32 = 3,
    Ftofc4F32 = 4,
    Ftofc5F32 = 5,
    Ftofc6F32 = 6,
    Ftofc7F32 = 7,
    Ftofc8F32 = 8
);

/// What the replay measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Drift {
    /// `max_k |xih_f32 - xih_f64|_inf` over the replay.
    pub deviation: f64,
    /// The run's magnitudes `[max |xih_1|, ..., max |xih_{p+1}|, max |y|, max |b0 u|]` (both
    /// observers), what the round-off bound is a function of.
    pub magnitudes: Vec<f64>,
    /// Samples replayed.
    pub samples: usize,
}

/// Replays the recorded `traj` (every sample recorded, `record_every = 1`) into the `f32` and
/// the `f64` generated observer of `design`: each row's `y` and physical input
/// `u = v / b_plant` (`v` the recorded normalised control), starting as the closed loop did
/// (`start`, bumpless `reset_to(y_0)` for [`ObserverStart::Measured`]). `b0` is the design's
/// input gain (for the magnitude of `b0 u`).
///
/// # Errors
/// What the generated constructors report.
pub fn replay_f32(
    design: &Design,
    traj: &Trajectory,
    b_plant: f64,
    b0: f64,
    start: ObserverStart,
) -> Result<Drift, DesignError> {
    let mut lo = Observer32::new(design)?;
    let mut hi = Controller::new(design)?;
    let n = design.p() + 1;
    let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
    let mut out = Drift {
        deviation: 0.0,
        magnitudes: vec![0.0; n + 2],
        samples: 0,
    };
    for (k, row) in traj.rows().enumerate() {
        let (y, u) = (row[1], row[2] / b_plant);
        if k == 0 && start == ObserverStart::Measured {
            lo.reset_to(y);
            hi.reset_to(y);
        }
        lo.observe(y, u);
        hi.observe(y, u);
        lo.estimates_into(&mut a);
        hi.estimates_into(&mut b);
        let m = &mut out.magnitudes;
        for (i, (x, z)) in a.iter().zip(&b).enumerate() {
            out.deviation = out.deviation.max((x - z).abs());
            m[i] = m[i].max(x.abs()).max(z.abs());
        }
        m[n] = m[n].max(y.abs());
        m[n + 1] = m[n + 1].max((b0 * u).abs());
        out.samples += 1;
    }
    Ok(out)
}
