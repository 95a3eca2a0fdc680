//! The macro-generated FT-ESO + FT-OFC for every supported `p` (the code users ship), and the
//! glue that lets the simulation harness drive it.
//!
//! Nothing here re-implements the observer or the control law: every method of [`Generated`]
//! forwards to the `#[ftofc(p = N)]` type's own method, and the wrappers only convert units at
//! the boundary. [`simulate_generated`] picks the concrete type (and plant) once per run, so the
//! harness loop calls the generated `step` directly, without a per-sample `match` on `p`.

use crate::shadow::{
    Ftofc1F32, Ftofc2F32, Ftofc3F32, Ftofc4F32, Ftofc5F32, Ftofc6F32, Ftofc7F32, Ftofc8F32, Shadow,
};
use crate::{
    simulate, Chain, DisturbanceSpec, OutputFeedback, Plant, SimConfig, SimError, SimResult,
    StateObserver, MAX_ORDER,
};
use ftofc_design_core::spec::ObserverStart;
use ftofc_runtime::{ftofc, Design, DesignError};
use std::any::Any;

/// What the harness needs of a generated observer/controller (`f64` at the interface).
///
/// Implemented for every `FtofcN` (and `float = f32` `FtofcNF32`) by forwarding to its inherent
/// methods of the same names, and for [`Controller`] ([`Controller32`]) by dispatching on `p`.
pub trait Generated: Sized {
    /// Builds it for `design` (see the generated `from_design`).
    ///
    /// # Errors
    /// What the generated constructor reports (`WrongP` for another `p`).
    fn from_design(design: &Design) -> Result<Self, DesignError>;
    /// The generated `step(y)`: physical control `u_k` (already divided by `b0`).
    fn step(&mut self, y: f64) -> f64;
    /// The generated `step_tracking(y, r)`: the setpoint `r` tracked (observer and law on
    /// `y - r`).
    fn step_tracking(&mut self, y: f64, r: f64) -> f64;
    /// The generated `observe(y, u)`: observer update with the applied physical input `u`.
    fn observe(&mut self, y: f64, u: f64);
    /// Writes the generated `estimates()` into `out[..p + 1]` (fewer if `out` is shorter).
    fn estimates_into(&self, out: &mut [f64]);
    /// The generated `reset()`.
    fn reset(&mut self);
    /// The generated bumpless `reset_to(y)`.
    fn reset_to(&mut self, y: f64);
    /// The generated `step_trajectory(y, r)` with `r[..p + 1]` (missing entries zero).
    fn step_trajectory(&mut self, y: f64, r: &[f64]) -> f64;
    /// The generated `step_with_period(y, h)` (`r` empty) or `step_trajectory_with_period(y,
    /// r, h)` (`r[..p + 1]`, missing entries zero): the sample period `h` measured.
    fn with_period(&mut self, y: f64, r: Option<&[f64]>, h: f64) -> f64;
    /// The generated `time()` (s).
    fn time(&self) -> f64;
    /// Relative degree `p`.
    fn p(&self) -> usize;
}

/// The float type of a generated controller, converted to and from the `f64` of the
/// [`Generated`] interface at the boundary (the identity for `f64`, so the `f64` types keep their
/// bits; `as f32` / `f64::from` for `f32`, as [`Shadow`] converts).
trait Float: Copy {
    fn from64(v: f64) -> Self;
    fn to64(self) -> f64;
}

impl Float for f64 {
    #[inline(always)]
    fn from64(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn to64(self) -> f64 {
        self
    }
}

impl Float for f32 {
    #[inline(always)]
    fn from64(v: f64) -> Self {
        v as f32
    }
    #[inline(always)]
    fn to64(self) -> f64 {
        f64::from(self)
    }
}

/// `[F; N]` from `r` (missing entries zero), converted to the generated float `F`.
#[inline(always)]
fn derivatives<F: Float + Default, const N: usize>(r: &[f64]) -> [F; N] {
    let mut a = [F::default(); N];
    for (o, v) in a.iter_mut().zip(r) {
        *o = F::from64(*v);
    }
    a
}

/// [`Generated`] for the generated type `$name` (relative degree `$p`, float `$f`): every method
/// forwards to the generated method of the same name, converting at the boundary.
macro_rules! impl_generated {
    ($name:ident, $p:literal, $f:ty) => {
        impl Generated for $name {
            fn from_design(design: &Design) -> Result<Self, DesignError> {
                $name::from_design(design)
            }
            #[inline]
            fn step(&mut self, y: f64) -> f64 {
                $name::step(self, <$f>::from64(y)).to64()
            }
            #[inline]
            fn step_tracking(&mut self, y: f64, r: f64) -> f64 {
                $name::step_tracking(self, <$f>::from64(y), <$f>::from64(r)).to64()
            }
            #[inline]
            fn observe(&mut self, y: f64, u: f64) {
                $name::observe(self, <$f>::from64(y), <$f>::from64(u))
            }
            #[inline]
            fn estimates_into(&self, out: &mut [f64]) {
                for (o, v) in out.iter_mut().zip($name::estimates(self)) {
                    *o = v.to64();
                }
            }
            fn reset(&mut self) {
                $name::reset(self)
            }
            fn reset_to(&mut self, y: f64) {
                $name::reset_to(self, <$f>::from64(y))
            }
            #[inline]
            fn step_trajectory(&mut self, y: f64, r: &[f64]) -> f64 {
                let a: [$f; $p + 1] = derivatives(r);
                $name::step_trajectory(self, <$f>::from64(y), a).to64()
            }
            #[inline]
            fn with_period(&mut self, y: f64, r: Option<&[f64]>, h: f64) -> f64 {
                let (y, h) = (<$f>::from64(y), <$f>::from64(h));
                match r {
                    None => $name::step_with_period(self, y, h).to64(),
                    Some(r) => {
                        let a: [$f; $p + 1] = derivatives(r);
                        $name::step_trajectory_with_period(self, y, a, h).to64()
                    }
                }
            }
            fn time(&self) -> f64 {
                $name::time(self).to64()
            }
            fn p(&self) -> usize {
                $p
            }
        }
    };
}

/// The enum `$enum` of the generated types `$name` (one per `p`), chosen at run time by the
/// design's `p`, and its [`Generated`] dispatch.
macro_rules! dispatch {
    ($enum:ident, $doc:literal, $($name:ident = $p:literal),* $(,)?) => {
        #[doc = $doc]
        #[derive(Debug)]
        pub enum $enum {
            $(
                #[doc = concat!("`p = ", stringify!($p), "`.")]
                $name($name),
            )*
        }

        impl $enum {
            /// The generated type for `design.p()`, built with its `from_design`.
            ///
            /// # Errors
            /// What the generated constructor reports (`WrongP` cannot happen here).
            pub fn new(design: &Design) -> Result<Self, DesignError> {
                Ok(match design.p() {
                    $($p => $enum::$name($name::from_design(design)?),)*
                    found => return Err(DesignError::WrongP { expected: 8, found }),
                })
            }
        }

        impl Generated for $enum {
            fn from_design(design: &Design) -> Result<Self, DesignError> {
                $enum::new(design)
            }
            #[inline]
            fn step(&mut self, y: f64) -> f64 {
                match self { $($enum::$name(c) => Generated::step(c, y),)* }
            }
            #[inline]
            fn step_tracking(&mut self, y: f64, r: f64) -> f64 {
                match self { $($enum::$name(c) => Generated::step_tracking(c, y, r),)* }
            }
            #[inline]
            fn observe(&mut self, y: f64, u: f64) {
                match self { $($enum::$name(c) => Generated::observe(c, y, u),)* }
            }
            #[inline]
            fn estimates_into(&self, out: &mut [f64]) {
                match self { $($enum::$name(c) => Generated::estimates_into(c, out),)* }
            }
            fn reset(&mut self) {
                match self { $($enum::$name(c) => Generated::reset(c),)* }
            }
            fn reset_to(&mut self, y: f64) {
                match self { $($enum::$name(c) => Generated::reset_to(c, y),)* }
            }
            #[inline]
            fn step_trajectory(&mut self, y: f64, r: &[f64]) -> f64 {
                match self { $($enum::$name(c) => Generated::step_trajectory(c, y, r),)* }
            }
            #[inline]
            fn with_period(&mut self, y: f64, r: Option<&[f64]>, h: f64) -> f64 {
                match self { $($enum::$name(c) => Generated::with_period(c, y, r, h),)* }
            }
            fn time(&self) -> f64 {
                match self { $($enum::$name(c) => Generated::time(c),)* }
            }
            fn p(&self) -> usize {
                match self { $($enum::$name(_) => $p,)* }
            }
        }
    };
}

macro_rules! generated {
    ($($name:ident = $p:literal),* $(,)?) => {
        $(
            #[doc = concat!("`#[ftofc(p = ", stringify!($p), ")]`: generated observer/controller for relative degree ", stringify!($p), ".")]
            #[ftofc(p = $p)]
            #[derive(Debug)]
            pub struct $name;

            impl_generated!($name, $p, f64);
        )*

        dispatch!(
            Controller,
            "One generated controller, chosen at run time by the design's `p`.",
            $($name = $p),*
        );

        /// [`simulate`] with the generated type for `design.p()` and the concrete plant type
        /// `P`, chosen once per run (a chain whose order is `design.p()` runs as
        /// [`FixedChain`](crate::FixedChain)), so the harness loop calls the generated `step`
        /// directly, without a per-sample dispatch on `p` or on the plant.
        ///
        /// # Errors
        /// The outer error is the generated constructor's, the inner one the harness's.
        pub fn simulate_generated<P: Plant + Any>(
            design: &Design,
            plant: &P,
            disturbance: &DisturbanceSpec,
            x0: &[f64],
            config: &SimConfig,
        ) -> Result<Result<SimResult, SimError>, DesignError> {
            fn go<C: Generated, P: Plant + ?Sized>(
                design: &Design,
                plant: &P,
                disturbance: &DisturbanceSpec,
                x0: &[f64],
                config: &SimConfig,
            ) -> Result<Result<SimResult, SimError>, DesignError> {
                let mut ctl = ClosedLoop::<C>::new(design, plant.nominal_gain())?
                    .with_start(config.observer_start);
                if let Some(b0) = config.shadow_f32 {
                    ctl.shadow = Some(Box::new(Shadow::new(design, b0)?));
                }
                let mut r = simulate(plant, &mut ctl, disturbance, x0, config);
                if let (Ok(r), Some(s)) = (&mut r, &ctl.shadow) {
                    r.drift = Some(s.finish());
                }
                Ok(r)
            }
            let chain = (plant as &dyn Any).downcast_ref::<Chain>();
            match design.p() {
                // The chain with its order as a constant: the loop keeps the plant state in
                // registers (same equations, same bits).
                $($p => match chain.and_then(|c| c.fixed::<$p>()) {
                    Some(f) => go::<$name, _>(design, &f, disturbance, x0, config),
                    None => go::<$name, P>(design, plant, disturbance, x0, config),
                },)*
                found => Err(DesignError::WrongP { expected: 8, found }),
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

impl_generated!(Ftofc1F32, 1, f32);
impl_generated!(Ftofc2F32, 2, f32);
impl_generated!(Ftofc3F32, 3, f32);
impl_generated!(Ftofc4F32, 4, f32);
impl_generated!(Ftofc5F32, 5, f32);
impl_generated!(Ftofc6F32, 6, f32);
impl_generated!(Ftofc7F32, 7, f32);
impl_generated!(Ftofc8F32, 8, f32);

dispatch!(
    Controller32,
    "One generated `float = f32` controller ([`crate::shadow`]'s types), chosen at run time by \
     the design's `p`; its [`Generated`] methods take and return `f64`, converted at the \
     boundary (`as f32` in, exact widening out).",
    Ftofc1F32 = 1,
    Ftofc2F32 = 2,
    Ftofc3F32 = 3,
    Ftofc4F32 = 4,
    Ftofc5F32 = 5,
    Ftofc6F32 = 6,
    Ftofc7F32 = 7,
    Ftofc8F32 = 8
);

/// The generated controller in the closed-loop harness.
///
/// The harness expects the *normalised* control `v` (`xi_p' = v + Delta`) and applies
/// `v / b_plant` to the plant, `b_plant` being the plant's nominal gain; the generated `step`
/// returns the physical `u = v / b0`. So `step` here returns `u * b_plant`, and the plant receives
/// exactly the generated `u` (up to one rounding when `b_plant` is not a power of two).
///
/// With [`ObserverStart::Measured`] ([`ClosedLoop::with_start`]) the first sample after each
/// reset first runs the generated bumpless `reset_to(y_0)`.
#[derive(Debug)]
pub struct ClosedLoop<C = Controller> {
    ctl: C,
    b_plant: f64,
    start: ObserverStart,
    /// A measured start is due at the next sample.
    pending: bool,
    /// The `f32` observer beside the controller ([`SimConfig::shadow_f32`]).
    shadow: Option<Box<Shadow>>,
}

impl<C: Generated> ClosedLoop<C> {
    /// Wraps the generated controller for `design`; `b_plant` is the plant's nominal gain.
    ///
    /// # Errors
    /// See [`Generated::from_design`].
    pub fn new(design: &Design, b_plant: f64) -> Result<Self, DesignError> {
        Ok(Self {
            ctl: C::from_design(design)?,
            b_plant,
            start: ObserverStart::Zero,
            pending: false,
            shadow: None,
        })
    }

    /// How the observer starts after each reset (`plant.observer_start`).
    pub fn with_start(mut self, start: ObserverStart) -> Self {
        self.start = start;
        self.pending = start == ObserverStart::Measured;
        self
    }

    /// The wrapped generated controller.
    pub fn controller(&self) -> &C {
        &self.ctl
    }
}

impl<C: Generated> ClosedLoop<C> {
    /// The pending measured start (`reset_to(y)` in the observer's coordinates), if any.
    #[inline]
    fn start(&mut self, y: f64) {
        if self.pending {
            self.pending = false;
            self.ctl.reset_to(y);
            if let Some(s) = &mut self.shadow {
                s.reset_to(y);
            }
        }
    }

    /// The harness's normalised control for the generated physical `u` of the sample `y`
    /// (period `h` when it varies), after the `f32` shadow, if any, observed the same sample.
    #[inline]
    fn finish(&mut self, y: f64, u: f64, h: Option<f64>) -> f64 {
        if let Some(s) = &mut self.shadow {
            let mut xh = [0.0; MAX_ORDER];
            let n = self.ctl.p() + 1;
            self.ctl.estimates_into(&mut xh[..n]);
            s.push(y, u, h, &xh[..n]);
        }
        self.normalised(u)
    }

    /// The harness's normalised control for the generated physical `u`.
    #[inline]
    fn normalised(&self, u: f64) -> f64 {
        // `u * 1 == u`: skip the multiplication on the loop's critical path.
        if self.b_plant == 1.0 {
            u
        } else {
            u * self.b_plant
        }
    }
}

impl<C: Generated> OutputFeedback for ClosedLoop<C> {
    #[inline]
    fn step(&mut self, y: f64) -> f64 {
        self.start(y);
        let u = self.ctl.step(y);
        self.finish(y, u, None)
    }
    /// The generated `step_trajectory`: the observer on the raw `y`, the reference's
    /// derivatives in the law.
    #[inline]
    fn step_trajectory(&mut self, y: f64, _y_err: f64, r: &[f64]) -> f64 {
        self.start(y);
        let u = self.ctl.step_trajectory(y, r);
        self.finish(y, u, None)
    }
    /// The generated `step_with_period`.
    #[inline]
    fn step_with_period(&mut self, y: f64, h: f64) -> f64 {
        self.start(y);
        let u = self.ctl.with_period(y, None, h);
        self.finish(y, u, Some(h))
    }
    /// The generated `step_trajectory_with_period`.
    #[inline]
    fn step_trajectory_with_period(&mut self, y: f64, _y_err: f64, r: &[f64], h: f64) -> f64 {
        self.start(y);
        let u = self.ctl.with_period(y, Some(r), h);
        self.finish(y, u, Some(h))
    }
    fn plant_coordinates(&self) -> bool {
        true
    }
    #[inline]
    fn estimates(&self, out: &mut [f64]) {
        self.ctl.estimates_into(out)
    }
    fn reset(&mut self) {
        self.ctl.reset();
        if let Some(s) = &mut self.shadow {
            s.reset();
        }
        self.pending = self.start == ObserverStart::Measured;
    }
}

/// The generated observer watching a plant driven by a known input (Fig. 1, open loop): each
/// sample runs the generated `observe(y, u)` with the physical input `u = v / b_plant` that the
/// harness applies to the plant for its normalised input `v` (bit for bit the same division).
#[derive(Debug)]
pub struct OpenLoop<C = Controller> {
    ctl: C,
    b_plant: f64,
}

impl<C: Generated> OpenLoop<C> {
    /// Wraps the generated observer of `design`; `b_plant` is the plant's nominal gain.
    ///
    /// # Errors
    /// See [`Generated::from_design`].
    pub fn new(design: &Design, b_plant: f64) -> Result<Self, DesignError> {
        Ok(Self {
            ctl: C::from_design(design)?,
            b_plant,
        })
    }

    /// The wrapped generated observer.
    pub fn observer(&self) -> &C {
        &self.ctl
    }
}

impl<C: Generated> StateObserver for OpenLoop<C> {
    fn observe(&mut self, y: f64, v: f64) {
        self.ctl.observe(y, v / self.b_plant)
    }
    fn estimates(&self, out: &mut [f64]) {
        self.ctl.estimates_into(out)
    }
    fn reset(&mut self) {
        self.ctl.reset()
    }
}
