//! `ftofc.Controller`: the macro-generated observer/controller of a design, stepped from
//! Python. Every method is the generated code's, through the simulator's dispatch
//! ([`ftofc_sim::generated::Controller`], `float = f32`: [`Controller32`]), so a loop written
//! in Python computes what the firmware computes, bit for bit.

use crate::{guard_held, Failure, NativeDesign};
use ftofc_runtime::Design;
use ftofc_sim::generated::{Controller, Controller32, Generated};
use pyo3::prelude::*;

/// The generated type for the design's `p`, in the chosen float (boxed: the two differ in size,
/// and one pointer per Python call costs nothing beside the call).
enum Ctl {
    F64(Box<Controller>),
    F32(Box<Controller32>),
}

/// `$body` with `$c` bound to the generated controller, whichever float it is.
macro_rules! with {
    ($self:expr, $c:ident => $body:expr) => {
        match &mut $self.ctl {
            Ctl::F64($c) => $body,
            Ctl::F32($c) => $body,
        }
    };
}

/// The generated controller of a valid design.
#[pyclass(module = "ftofc._ftofc")]
pub(crate) struct NativeController {
    ctl: Ctl,
    p: usize,
}

impl NativeController {
    /// The generated `estimates()`.
    fn read_estimates(&mut self) -> Vec<f64> {
        let mut out = vec![0.0; self.p + 1];
        with!(self, c => c.estimates_into(&mut out));
        out
    }
}

#[pymethods]
impl NativeController {
    /// The generated controller for `design` (refused when the runtime refuses the document:
    /// `valid = false`, unstable gains...; with `allow_invalid` only the digest and the ranges
    /// are checked, as `Design::from_json_allow_invalid`), `float` `"f64"` or `"f32"`.
    #[new]
    fn new(
        py: Python<'_>,
        design: &NativeDesign,
        float: &str,
        allow_invalid: bool,
    ) -> PyResult<Self> {
        let json = design.report.to_json();
        let float = float.to_string();
        guard_held(py, move || {
            let read = if allow_invalid {
                Design::from_json_allow_invalid
            } else {
                Design::from_json
            };
            let d = read(&json)
                .map_err(|e| Failure::Design(format!("the runtime refuses the design: {e}")))?;
            let refused =
                |e| Failure::Design(format!("the generated code refuses the design: {e}"));
            let ctl = match float.as_str() {
                "f64" => Ctl::F64(Box::new(Controller::new(&d).map_err(refused)?)),
                "f32" => Ctl::F32(Box::new(Controller32::new(&d).map_err(refused)?)),
                other => {
                    return Err(Failure::argument(
                        "float",
                        format!("must be \"f64\" or \"f32\", got {other:?}"),
                    ))
                }
            };
            Ok(Self { ctl, p: d.p() })
        })
    }

    /// Relative degree `p`.
    #[getter]
    fn p(&self) -> usize {
        self.p
    }

    /// The generated `step(y)`.
    fn step(&mut self, py: Python<'_>, y: f64) -> PyResult<f64> {
        guard_held(py, || Ok(with!(self, c => c.step(y))))
    }

    /// The generated `step_tracking(y, r)`.
    fn step_tracking(&mut self, py: Python<'_>, y: f64, r: f64) -> PyResult<f64> {
        guard_held(py, || Ok(with!(self, c => c.step_tracking(y, r))))
    }

    /// The generated `step_trajectory(y, [r, r', ..., r^(p)])`.
    fn step_trajectory(&mut self, py: Python<'_>, y: f64, r: Vec<f64>) -> PyResult<f64> {
        let n = self.p + 1;
        guard_held(py, || {
            if r.len() != n {
                return Err(Failure::argument(
                    "r_derivs",
                    format!(
                        "must hold p + 1 = {n} values [r, r', ..., r^(p)], got {}",
                        r.len()
                    ),
                ));
            }
            Ok(with!(self, c => c.step_trajectory(y, &r)))
        })
    }

    /// The generated `step_with_period(y, dt)`.
    fn step_with_period(&mut self, py: Python<'_>, y: f64, dt: f64) -> PyResult<f64> {
        guard_held(py, || Ok(with!(self, c => c.with_period(y, None, dt))))
    }

    /// The generated `reset()`.
    fn reset(&mut self, py: Python<'_>) -> PyResult<()> {
        guard_held(py, || {
            with!(self, c => c.reset());
            Ok(())
        })
    }

    /// The generated bumpless `reset_to(y)`.
    fn reset_to(&mut self, py: Python<'_>, y: f64) -> PyResult<()> {
        guard_held(py, || {
            with!(self, c => c.reset_to(y));
            Ok(())
        })
    }

    /// The generated `estimates()`: `[xih_1, ..., xih_{p+1}]`.
    fn estimates(&mut self, py: Python<'_>) -> PyResult<Vec<f64>> {
        guard_held(py, || Ok(self.read_estimates()))
    }

    /// The generated `time()` (s).
    fn time(&mut self, py: Python<'_>) -> PyResult<f64> {
        guard_held(py, || Ok(with!(self, c => c.time())))
    }
}
