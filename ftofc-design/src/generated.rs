//! The macro-generated FT-ESO + FT-OFC for every supported `p` (the code users ship), and the
//! glue that lets the simulation harness drive it.
//!
//! Nothing here re-implements the observer or the control law: [`Generated`] dispatches on `p`
//! to one of the `#[ftofc(p = N)]` types and only converts units at the boundary.

use ftofc_runtime::sim::{OutputFeedback, StateObserver};
use ftofc_runtime::{ftofc, Design, DesignError};

macro_rules! generated {
    ($($name:ident = $p:literal),* $(,)?) => {
        $(
            #[doc = concat!("`#[ftofc(p = ", stringify!($p), ")]`: generated observer/controller for relative degree ", stringify!($p), ".")]
            #[ftofc(p = $p)]
            #[derive(Debug)]
            pub struct $name;
        )*

        /// One generated controller, chosen at run time by the design's `p`.
        #[derive(Debug)]
        pub enum Controller {
            $(
                #[doc = concat!("`p = ", stringify!($p), "`.")]
                $name($name),
            )*
        }

        impl Controller {
            /// The generated type for `design.p()`, built with [`from_design`](Ftofc1::from_design).
            ///
            /// # Errors
            /// What the generated constructor reports (`WrongP` cannot happen here).
            pub fn new(design: &Design) -> Result<Self, DesignError> {
                Ok(match design.p() {
                    $($p => Controller::$name($name::from_design(design)?),)*
                    found => return Err(DesignError::WrongP { expected: 8, found }),
                })
            }

            /// `step(y)` of the generated type: the physical control `u_k` (already divided by `b0`).
            #[inline]
            pub fn step(&mut self, y: f64) -> f64 {
                match self { $(Controller::$name(c) => c.step(y),)* }
            }

            /// Writes the generated type's `estimates()` into `out[..p + 1]`.
            #[inline]
            pub fn estimates_into(&self, out: &mut [f64]) {
                match self { $(Controller::$name(c) => out[..$p + 1].copy_from_slice(&c.estimates()),)* }
            }

            /// Adds `delta` to the estimate `xih_p` (see [`OpenLoop`]).
            fn shift_xp(&mut self, delta: f64) {
                match self {
                    $(Controller::$name(c) => {
                        let mut xh = c.estimates();
                        xh[$p - 1] += delta;
                        c.set_estimates(xh);
                    })*
                }
            }

            /// `reset()` of the generated type.
            pub fn reset(&mut self) {
                match self { $(Controller::$name(c) => c.reset(),)* }
            }

            /// `time()` of the generated type (s).
            pub fn time(&self) -> f64 {
                match self { $(Controller::$name(c) => c.time(),)* }
            }

            /// Relative degree `p`.
            pub fn p(&self) -> usize {
                match self { $(Controller::$name(_) => $p,)* }
            }
        }
    };
}

generated!(
    Ftofc1 = 1,
    Ftofc2 = 2,
    Ftofc3 = 3,
    Ftofc4 = 4,
    Ftofc5 = 5,
    Ftofc6 = 6,
    Ftofc7 = 7,
    Ftofc8 = 8
);

/// The generated controller in the closed-loop harness.
///
/// The harness expects the *normalised* control `v` (`xi_p' = v + Delta`) and applies
/// `v / b_plant` to the plant, `b_plant` being the plant's nominal gain; the generated `step`
/// returns the physical `u = v / b0`. So `step` here returns `u * b_plant`, and the plant receives
/// exactly the generated `u` (up to one rounding when `b_plant` is not a power of two).
#[derive(Debug)]
pub struct ClosedLoop {
    ctl: Controller,
    b_plant: f64,
}

impl ClosedLoop {
    /// Wraps the generated controller for `design`; `b_plant` is the plant's nominal gain.
    ///
    /// # Errors
    /// See [`Controller::new`].
    pub fn new(design: &Design, b_plant: f64) -> Result<Self, DesignError> {
        Ok(Self {
            ctl: Controller::new(design)?,
            b_plant,
        })
    }

    /// The wrapped generated controller.
    pub fn controller(&self) -> &Controller {
        &self.ctl
    }
}

impl OutputFeedback for ClosedLoop {
    #[inline]
    fn step(&mut self, y: f64) -> f64 {
        self.ctl.step(y) * self.b_plant
    }
    #[inline]
    fn estimates(&self, out: &mut [f64]) {
        self.ctl.estimates_into(out)
    }
    fn reset(&mut self) {
        self.ctl.reset()
    }
}

/// The generated observer watching a plant driven by a known input (Fig. 1, open loop).
///
/// The generated type has no "observe with this input" entry point (its `step` always applies
/// its own control law), so each sample runs the generated `step(y)`, which computes the gains
/// `g(t)` and the Euler update with its own control `u_gen`, and then corrects the one term the
/// input enters: `xih_p += dt (v_given - b0 u_gen)` through `set_estimates`. The observer
/// equations (gains, injection, schedule) are the generated ones; only the input is replaced.
#[derive(Debug)]
pub struct OpenLoop {
    ctl: Controller,
    b0: f64,
    dt: f64,
}

impl OpenLoop {
    /// Wraps the generated observer of `design`.
    ///
    /// # Errors
    /// See [`Controller::new`].
    pub fn new(design: &Design) -> Result<Self, DesignError> {
        Ok(Self {
            ctl: Controller::new(design)?,
            b0: design.b0(),
            dt: design.dt(),
        })
    }
}

impl StateObserver for OpenLoop {
    fn observe(&mut self, y: f64, v: f64) {
        let u_gen = self.ctl.step(y);
        self.ctl.shift_xp(self.dt * (v - self.b0 * u_gen));
    }
    fn estimates(&self, out: &mut [f64]) {
        self.ctl.estimates_into(out)
    }
    fn reset(&mut self) {
        self.ctl.reset()
    }
}
