//! The `float = f32` generated observer run beside the closed loop (`simulate --float f32`):
//! every sample, after the `f64` generated controller has taken `y_k` and returned `u_k`, the
//! `f32` generated observer observes the same `y_k` and `u_k` (converted at the boundary), so
//! the two observers see identical inputs and their difference is the `f32` code's round-off
//! drift, what the bound of docs/MATH.md section 12 is about (not the divergence of two closed
//! loops whose different controls feed back). Nothing is recorded: the largest deviation and
//! the magnitudes the bound needs are kept as running maxima, so the cost is one `f32` observer
//! update per sample and the memory is constant for any run length.

use crate::MAX_ORDER;
use ftofc_design_core::roundoff::{drift_bound as roundoff_drift, U_F32, U_F64};
use ftofc_design_core::DesignReport;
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
            fn reset(&mut self) {
                match self { $(Observer32::$name(c) => c.reset(),)* }
            }
            fn reset_to(&mut self, y: f64) {
                match self { $(Observer32::$name(c) => c.reset_to(y as f32),)* }
            }
            fn observe(&mut self, y: f64, u: f64, h: Option<f64>) {
                match (self, h) {
                    $(
                        (Observer32::$name(c), None) => c.observe(y as f32, u as f32),
                        (Observer32::$name(c), Some(h)) => {
                            c.observe_with_period(y as f32, u as f32, h as f32)
                        }
                    )*
                }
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

/// What the `f32` observer beside a run measured ([`SimResult::drift`](crate::SimResult)).
#[derive(Clone, Debug, PartialEq)]
pub struct Drift {
    /// `max_k |xih_f32 - xih_f64|_inf` over the run.
    pub deviation: f64,
    /// The run's magnitudes `[max |xih_1|, ..., max |xih_{p+1}|, max |y|, max |b0 u|]` (both
    /// observers), what the round-off bound is a function of.
    pub magnitudes: Vec<f64>,
    /// Samples observed.
    pub samples: usize,
}

/// The a-priori bound on a run's measured [`Drift::deviation`]: the sum of the `f32` and the
/// `f64` round-off bounds ([`roundoff_drift`]) of the design `report` for the run's magnitudes
/// (each bounds that observer against exact arithmetic, so their difference is within the sum);
/// `None` when the sampled observer certificate is not verified (docs/MATH.md section 12).
pub fn drift_bound(report: &DesignReport, d: &Drift) -> Option<f64> {
    let c = report.certificates.as_ref()?;
    let at = |u| {
        let o = &report.observer;
        roundoff_drift(
            &c.sampled,
            &o.gain_polynomials,
            &o.l,
            report.dt,
            u,
            &d.magnitudes,
        )
    };
    Some(at(U_F32)? + at(U_F64)?)
}

/// The `f32` generated observer of a design and the running maxima of its [`Drift`].
#[derive(Debug)]
pub(crate) struct Shadow {
    obs: Observer32,
    /// The design's input gain (for `|b0 u|`).
    b0: f64,
    deviation: f64,
    /// `[max |xih_i| (i = 1..=n), max |y|, max |b0 u|]`.
    magnitudes: [f64; MAX_ORDER + 2],
    n: usize,
    samples: usize,
}

impl Shadow {
    /// The `f32` observer for `design`, input gain `b0`.
    pub(crate) fn new(design: &Design, b0: f64) -> Result<Self, DesignError> {
        Ok(Self {
            obs: Observer32::new(design)?,
            b0,
            deviation: 0.0,
            magnitudes: [0.0; MAX_ORDER + 2],
            n: design.p() + 1,
            samples: 0,
        })
    }

    /// The generated `reset()`; the maxima are kept (a run resets before it starts).
    pub(crate) fn reset(&mut self) {
        self.obs.reset();
    }

    /// The generated bumpless `reset_to(y)`, as the `f64` controller's measured start.
    pub(crate) fn reset_to(&mut self, y: f64) {
        self.obs.reset_to(y);
    }

    /// Observes the sample the `f64` controller just took (`y`, its physical `u`, the period
    /// `h` when it varies) and compares the estimates with `f64_estimates` (the controller's,
    /// after its update).
    #[inline]
    pub(crate) fn push(&mut self, y: f64, u: f64, h: Option<f64>, f64_estimates: &[f64]) {
        self.obs.observe(y, u, h);
        let mut a = [0.0; MAX_ORDER];
        let n = self.n;
        self.obs.estimates_into(&mut a[..n]);
        let m = &mut self.magnitudes;
        for (i, (x, z)) in a[..n].iter().zip(f64_estimates).enumerate() {
            self.deviation = self.deviation.max((x - z).abs());
            m[i] = m[i].max(x.abs()).max(z.abs());
        }
        m[n] = m[n].max(y.abs());
        m[n + 1] = m[n + 1].max((self.b0 * u).abs());
        self.samples += 1;
    }

    /// The measured [`Drift`].
    pub(crate) fn finish(&self) -> Drift {
        Drift {
            deviation: self.deviation,
            magnitudes: self.magnitudes[..self.n + 2].to_vec(),
            samples: self.samples,
        }
    }
}
