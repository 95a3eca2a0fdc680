//! `ftofc._ftofc`, the native module of the Python package `ftofc` (python/ftofc/__init__.py
//! wraps it; docs/PYTHON.md). Every result is computed by the Rust crates (the design library,
//! the simulator, the tuner, the macro-generated controllers); this crate only converts values
//! at the boundary: specs from Python values to TOML text, results to JSON text and arrays to
//! native-endian `f64` bytes that the Python side views as NumPy arrays.
//!
//! Errors: [`SpecError`] (with `.field` and `.message`) for what the CLI exits 2 on,
//! [`DesignError`] for a design that fails where a valid one is needed, [`DivergedError`] (a
//! `DesignError`) for a run that diverged. A Rust panic never crosses into Python: every entry
//! point runs under [`guard`], which turns one into a `DesignError` naming it a bug.

mod controller;
mod convert;
mod runs;

use ftofc_design_core::certificate::CertSearch;
use ftofc_design_core::report::render_text;
use ftofc_design_core::{design_with, parse_spec, DesignOptions, DesignReport, Error};
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};

create_exception!(
    _ftofc,
    SpecError,
    PyException,
    "A spec, document or argument that cannot be read, parsed or validated (the CLI's exit 2): `.field` names the dotted field (or argument) when there is one, `.message` is the full message."
);
create_exception!(
    _ftofc,
    DesignError,
    PyException,
    "A design that fails a check where a valid one is needed (the CLI's exit 1), or a document the runtime refuses."
);
create_exception!(
    _ftofc,
    DivergedError,
    DesignError,
    "A simulation that diverged (the CLI's `simulate` exit 1)."
);

/// Why a call failed, before it is a Python exception (built once the GIL is held again).
#[derive(Debug)]
pub(crate) enum Failure {
    /// A spec, document or argument error: field (if any) and message.
    Spec(Option<String>, String),
    /// A failing design or a document the runtime refuses.
    Design(String),
    /// A diverged run.
    Diverged(String),
}

impl Failure {
    /// A bad argument of a Python function (what clap refuses with exit 2).
    pub(crate) fn argument(name: &str, rule: impl std::fmt::Display) -> Self {
        Failure::Spec(Some(name.to_string()), format!("{name}: {rule}"))
    }

    /// As a Python exception (the GIL is held).
    pub(crate) fn into_py_err(self, py: Python<'_>) -> PyErr {
        match self {
            Failure::Spec(field, message) => {
                let err = SpecError::new_err(message.clone());
                let value = err.value(py);
                // Setting attributes on a fresh exception instance cannot fail in practice; if
                // it did, the exception is still raised with its message.
                let _ = value.setattr("field", field);
                let _ = value.setattr("message", message);
                err
            }
            Failure::Design(m) => DesignError::new_err(m),
            Failure::Diverged(m) => DivergedError::new_err(m),
        }
    }
}

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        match e {
            Error::Diverged { .. } => Failure::Diverged(e.to_string()),
            other => Failure::Spec(other.field().map(str::to_string), other.to_string()),
        }
    }
}

/// Runs `f` without the GIL (other Python threads go on) and with panics caught: a panic is a
/// `DesignError` that names it a bug, never a Rust panic in Python.
pub(crate) fn guard<T: Send>(
    py: Python<'_>,
    f: impl FnOnce() -> Result<T, Failure> + Send,
) -> PyResult<T> {
    let outcome = py.allow_threads(|| catch_unwind(AssertUnwindSafe(f)));
    settle(py, outcome)
}

/// [`guard`] with the GIL held (cheap calls such as a controller step).
pub(crate) fn guard_held<T>(py: Python<'_>, f: impl FnOnce() -> Result<T, Failure>) -> PyResult<T> {
    settle(py, catch_unwind(AssertUnwindSafe(f)))
}

fn settle<T>(py: Python<'_>, outcome: std::thread::Result<Result<T, Failure>>) -> PyResult<T> {
    match outcome {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(f)) => Err(f.into_py_err(py)),
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic without a message".into());
            Err(DesignError::new_err(format!(
                "internal error (a bug in ftofc, please report it): {what}"
            )))
        }
    }
}

/// The failed checks' names, comma separated (as the CLI lists them).
pub(crate) fn failed_names(r: &DesignReport) -> String {
    let names: Vec<&str> = r.failed().iter().map(|c| c.name.as_str()).collect();
    names.join(", ")
}

/// A design report and the origin its report names.
#[pyclass(frozen, module = "ftofc._ftofc")]
pub(crate) struct NativeDesign {
    pub(crate) report: DesignReport,
    origin: String,
}

#[pymethods]
impl NativeDesign {
    /// Whether every check passed.
    #[getter]
    fn valid(&self) -> bool {
        self.report.valid
    }
    /// Relative degree `p`.
    #[getter]
    fn p(&self) -> usize {
        self.report.p
    }
    /// Where the spec came from (a path, `<string>` or `<dict>`).
    #[getter]
    fn origin(&self) -> &str {
        &self.origin
    }
    /// Observer coefficients `L` (`p + 1`).
    fn l(&self) -> Vec<f64> {
        self.report.observer.l.clone()
    }
    /// Surface coefficients `a` (`p - 1`).
    fn a(&self) -> Vec<f64> {
        self.report.controller.a.clone()
    }
    /// The JSON design document, digest included (`design --json`).
    fn document_json(&self) -> String {
        self.report.to_json()
    }
    /// The text report (`design SPEC`).
    fn report_text(&self) -> String {
        render_text(&self.report, &self.origin)
    }
    /// `[observer_ss, loop_ss]` as JSON ([`ftofc_design_core::linear`]).
    fn linear_json(&self) -> PyResult<String> {
        use ftofc_design_core::linear::{loop_ss, observer_ss};
        let both = [observer_ss(&self.report), loop_ss(&self.report)];
        serde_json::to_string(&both).map_err(|e| DesignError::new_err(e.to_string()))
    }
}

/// `design SPEC [--search sdp]`: the spec `(kind, value)` (see [`convert::spec_text`]) designed
/// with every check.
#[pyfunction]
fn design(
    py: Python<'_>,
    kind: &str,
    value: &Bound<'_, PyAny>,
    search: &str,
) -> PyResult<NativeDesign> {
    let (text, origin) = convert::spec_text(py, kind, value)?;
    let search = search.to_string();
    guard(py, move || {
        let mut opts = DesignOptions::default();
        opts.cert.search = match search.as_str() {
            "default" | "lyapunov" => CertSearch::LyapunovFirst,
            "sdp" => CertSearch::Sdp,
            other => {
                return Err(Failure::argument(
                    "search",
                    format!(
                        "must be \"default\" (Lyapunov equation first) or \"sdp\", got {other:?}"
                    ),
                ))
            }
        };
        let report = design_with(&parse_spec(&text, &origin)?, &opts)?;
        Ok(NativeDesign { report, origin })
    })
}

/// `check FILE.json` for one document: re-derived, certificates re-verified; the document
/// itself when it passes, a `DesignError` naming the first disagreement or failed check.
#[pyfunction]
fn design_from_json(py: Python<'_>, path: std::path::PathBuf) -> PyResult<NativeDesign> {
    guard(py, move || {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|source| Error::Read {
            path: path.clone(),
            source,
        })?;
        let r = ftofc_design_core::recheck::recheck_document(&text, &shown)?;
        let name = &r.name;
        let derived = match (&r.disagreement, &r.derived) {
            (None, Some(d)) => d,
            (dis, _) => {
                let at = dis.as_ref().map_or("digest".to_string(), |d| d.to_string());
                return Err(Failure::Design(format!(
                    "{shown}: {name}: the document disagrees with its re-derivation at {at}"
                )));
            }
        };
        if !derived.valid {
            return Err(Failure::Design(format!(
                "{shown}: {name}: failed {}",
                failed_names(derived)
            )));
        }
        let report: DesignReport = serde_json::from_str(&text).map_err(|e| Error::Parse {
            origin: shown.clone(),
            message: format!("malformed JSON: {e}"),
        })?;
        Ok(NativeDesign {
            report,
            origin: shown,
        })
    })
}

/// The native module.
#[pymodule]
fn _ftofc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SpecError", py.get_type::<SpecError>())?;
    m.add("DesignError", py.get_type::<DesignError>())?;
    m.add("DivergedError", py.get_type::<DivergedError>())?;
    m.add_class::<NativeDesign>()?;
    m.add_class::<controller::NativeController>()?;
    m.add_function(wrap_pyfunction!(design, m)?)?;
    m.add_function(wrap_pyfunction!(design_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(runs::check, m)?)?;
    m.add_function(wrap_pyfunction!(runs::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(runs::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(runs::tune, m)?)?;
    Ok(())
}
