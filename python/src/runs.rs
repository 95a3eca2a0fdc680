//! `check`, `simulate`, `sweep` and `tune`: the CLI subcommands' library calls and argument
//! rules, with their results as JSON (and a run's trajectory as `f64` bytes).

use crate::convert::{f64_bytes, spec_text, toml_to_json};
use crate::{failed_names, guard, Failure};
use ftofc_design_core::certificate::CertSearch;
use ftofc_design_core::recheck::recheck_document;
use ftofc_design_core::{design_with, parse_spec, DesignOptions, DesignReport, Error, Spec};
use ftofc_sim::scenario::{plant_table, Overrides, Scenario};
use ftofc_sim::sweep::{self as sw, SweepOptions, MAX_RUNS, MAX_THREADS};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

fn to_json(v: &impl serde::Serialize) -> Result<String, Failure> {
    serde_json::to_string(v).map_err(|e| Failure::Design(e.to_string()))
}

/// The checks that failed, as `check` lists them: name, detail, hint.
fn failed_checks(r: &DesignReport) -> Value {
    Value::Array(r.failed().iter().map(|c| json!(c)).collect())
}

/// `ERROR` for an input whose spec or document could not be read, parsed or validated.
fn error_entry(path: &Path, kind: &str, e: &Error) -> Value {
    json!({"path": path, "kind": kind, "status": "ERROR",
           "error": {"field": e.field(), "message": e.to_string()}})
}

/// One `check` line of a design document ([`recheck_document`]).
fn check_document(path: &Path) -> Value {
    let shown = path.display().to_string();
    let outcome = std::fs::read_to_string(path)
        .map_err(|source| Error::Read {
            path: path.to_path_buf(),
            source,
        })
        .and_then(|text| recheck_document(&text, &shown));
    let r = match outcome {
        Ok(r) => r,
        Err(e) => return error_entry(path, "document", &e),
    };
    let d = r.derived.as_ref();
    let status = if r.passed() { "ok" } else { "INVALID" };
    json!({"path": path, "kind": "document", "status": status, "name": r.name,
           "checks": d.map_or(0, |d| d.checks.len()),
           "failed": d.map_or(Value::Array(Vec::new()), failed_checks),
           "failed_names": d.map(failed_names).unwrap_or_default(),
           "disagreement": r.disagreement.as_ref().map(|x| json!({
               "field": x.field, "document": x.document, "derived": x.derived,
               "message": x.to_string()}))})
}

/// One `check` line of a spec.
fn check_spec(path: &Path, search: CertSearch) -> Value {
    let mut opts = DesignOptions::default();
    opts.cert.search = search;
    match ftofc_design_core::load_spec(path).and_then(|s| design_with(&s, &opts)) {
        Ok(r) => json!({"path": path, "kind": "spec",
            "status": if r.valid { "ok" } else { "INVALID" }, "name": r.name,
            "checks": r.checks.len(), "failed": failed_checks(&r),
            "failed_names": failed_names(&r),
            "warning": ftofc_design_core::hint::noise_warning(&r)}),
        Err(e) => error_entry(path, "spec", &e),
    }
}

/// `check PATHS [--search sdp]`: one entry per spec or document, as the CLI prints them
/// (`status` is `ok`, `INVALID` or `ERROR`). Folders expand as for the CLI
/// ([`ftofc_design_core::collect_inputs`]); an unusable folder entry or no input at all is a
/// `SpecError` (the CLI's exit 2 before any line).
#[pyfunction]
pub(crate) fn check(py: Python<'_>, paths: Vec<PathBuf>, search: &str) -> PyResult<String> {
    let search = match search {
        "default" | "lyapunov" => CertSearch::LyapunovFirst,
        "sdp" => CertSearch::Sdp,
        other => {
            return Err(Failure::argument(
                "search",
                format!("must be \"default\" or \"sdp\", got {other:?}"),
            )
            .into_py_err(py))
        }
    };
    guard(py, move || {
        let files = ftofc_design_core::collect_inputs(&paths)?;
        if files.is_empty() {
            return Err(Failure::Spec(
                None,
                "no *.toml specs or *.json documents found in the given paths".into(),
            ));
        }
        let entries: Vec<Value> = files
            .iter()
            .map(|f| {
                if ftofc_design_core::is_document(f) {
                    check_document(f)
                } else {
                    check_spec(f, search)
                }
            })
            .collect();
        to_json(&entries)
    })
}

/// The spec with its `[plant]` table, or the CLI's exit-2 error.
fn spec_with_plant(text: &str, origin: &str) -> Result<Spec, Failure> {
    let spec = parse_spec(text, origin)?;
    plant_table(&spec)?;
    Ok(spec)
}

/// The `DesignError` of a design that fails a check where a run needs a valid one (the CLI's
/// `not simulated` exit 1), unless `allow_invalid`.
fn gate(r: &DesignReport, origin: &str, allow_invalid: bool) -> Result<(), Failure> {
    if r.valid || allow_invalid {
        return Ok(());
    }
    Err(Failure::Design(format!(
        "{origin}: not simulated: the gain set fails {} (pass allow_invalid=True to run it anyway)",
        failed_names(r)
    )))
}

/// `simulate SPEC --csv F --every N [--tol X] [--float f32]`: returns the trajectory (`f64`
/// bytes, row-major), its column names and the printed results as JSON (run description,
/// metrics, sliding band, `f32` deviation, response summary, the plant's nominal gain).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (kind, value, every, float, tol, allow_invalid))]
pub(crate) fn simulate<'py>(
    py: Python<'py>,
    kind: &str,
    value: &Bound<'py, PyAny>,
    every: usize,
    float: &str,
    tol: f64,
    allow_invalid: bool,
) -> PyResult<(Bound<'py, PyBytes>, Vec<String>, String)> {
    let (text, origin) = spec_text(py, kind, value)?;
    let float32 = match float {
        "f64" => false,
        "f32" => true,
        other => {
            return Err(Failure::argument(
                "float",
                format!("must be \"f64\" or \"f32\", got {other:?}"),
            )
            .into_py_err(py))
        }
    };
    let (bytes, header, results) = guard(py, move || {
        if every == 0 {
            return Err(Failure::argument("every", "must be >= 1"));
        }
        if !(tol.is_finite() && tol > 0.0) {
            return Err(Failure::argument(
                "tol",
                format!("must be a finite number > 0, got {tol}"),
            ));
        }
        let spec = spec_with_plant(&text, &origin)?;
        let mut sc = Scenario::new(&spec, &Overrides::default())?;
        gate(&sc.report, &origin, allow_invalid)?;
        sc.config.tol = tol;
        sc.config.record_every = every;
        sc.config.surface = ftofc_sim::band::Surface::new(&sc.report.controller.a);
        if float32 {
            sc.config.shadow_f32 = Some(sc.report.controller.b0);
        }
        let r = sc.run(&origin)?;
        let band = ftofc_sim::band::sliding_band(&sc.report, r.band.as_ref());
        let drift = r.drift.as_ref().map(|d| {
            json!({"deviation": d.deviation, "samples": d.samples,
                   "bound": ftofc_sim::shadow::drift_bound(&sc.report, d)})
        });
        let plant = spec.plant.as_ref().map(|p| p.model.name()).unwrap_or("");
        let results = json!({
            "name": spec.name, "origin": origin, "p": spec.p, "plant": plant,
            "integrator": format!("{:?}", sc.config.integrator), "dt": sc.config.dt,
            "t_final": sc.config.t_final, "valid": sc.report.valid,
            "b_plant": sc.plant.nominal_gain(), "metrics": r.metrics, "summary": r.summary,
            "band": band, "f32": drift, "periods": r.periods,
        });
        let bytes = f64_bytes(r.trajectory.rows().flatten());
        Ok((bytes, r.trajectory.header(), to_json(&results)?))
    })?;
    Ok((PyBytes::new(py, &bytes), header, results))
}

/// `sweep SPEC --runs N --seed S [--threads T]`: every run (the CSV's columns) and the summary
/// (as data and as the printed text) as JSON.
#[pyfunction]
#[pyo3(signature = (kind, value, runs, seed, threads, allow_invalid))]
pub(crate) fn sweep(
    py: Python<'_>,
    kind: &str,
    value: &Bound<'_, PyAny>,
    runs: usize,
    seed: u64,
    threads: Option<usize>,
    allow_invalid: bool,
) -> PyResult<String> {
    let (text, origin) = spec_text(py, kind, value)?;
    guard(py, move || {
        if runs == 0 || runs > MAX_RUNS {
            return Err(Failure::argument(
                "runs",
                format!("must be in 1..={MAX_RUNS}, got {runs}"),
            ));
        }
        check_threads(threads)?;
        let spec = spec_with_plant(&text, &origin)?;
        let report = ftofc_design_core::design(&spec)?;
        gate(&report, &origin, allow_invalid)?;
        let opts = SweepOptions {
            runs,
            seed,
            threads,
            allow_invalid,
        };
        let results = sw::run_sweep(&spec, &opts, &|| {})?;
        let jittered = spec.sweep.as_ref().is_some_and(|s| s.dt_jitter.is_some());
        let rows: Vec<Value> = results
            .iter()
            .map(|r| {
                let (h_min, h_max) = r.periods.unzip();
                json!({"run": r.index, "x0": r.x0, "uncertainty": r.uncertainty,
                       "noise_seed": r.noise_seed, "h_min": h_min, "h_max": h_max,
                       "metrics": r.metrics})
            })
            .collect();
        to_json(&json!({
            "name": spec.name, "origin": origin, "seed": seed, "jittered": jittered,
            "nx": plant_table(&spec)?.x0.len(), "varied": sw::varied(&spec),
            "runs": rows, "summary": sw::summary_data(&results),
            "summary_text": sw::summary(&results),
        }))
    })
}

fn check_threads(threads: Option<usize>) -> Result<(), Failure> {
    match threads {
        Some(t) if t == 0 || t > MAX_THREADS => Err(Failure::argument(
            "threads",
            format!("must be in 1..={MAX_THREADS}, got {t}"),
        )),
        _ => Ok(()),
    }
}

/// `tune SPEC --budget N --seed S [--threads T]`: every candidate, the best one's spec (text
/// and as JSON), the rejections and the Pareto front, as JSON. No candidate passing is a
/// `DesignError` (the CLI's exit 1).
#[pyfunction]
#[pyo3(signature = (kind, value, budget, seed, threads))]
pub(crate) fn tune(
    py: Python<'_>,
    kind: &str,
    value: &Bound<'_, PyAny>,
    budget: usize,
    seed: u64,
    threads: Option<usize>,
) -> PyResult<String> {
    let (text, origin) = spec_text(py, kind, value)?;
    guard(py, move || {
        if budget == 0 || budget > 1_000_000 {
            return Err(Failure::argument(
                "budget",
                format!("must be in 1..=1000000, got {budget}"),
            ));
        }
        check_threads(threads)?;
        let opts = ftofc_sim::tune::TuneOptions {
            budget,
            grid: None,
            seed,
            threads,
        };
        let r = ftofc_sim::tune::tune(&text, &origin, &opts, &|| {})?;
        let Some(best) = r.best.map(|i| &r.candidates[i]) else {
            let why: Vec<String> = r
                .rejections()
                .iter()
                .map(|(w, n)| format!("{n} {w}"))
                .collect();
            return Err(Failure::Design(format!(
                "{origin}: no candidate passed every check (rejected: {})",
                why.join(", ")
            )));
        };
        let candidates: Vec<Value> = r
            .candidates
            .iter()
            .map(|c| match &c.outcome {
                Ok(s) => json!({"candidate": c.index, "values": c.values, "accepted": true,
                    "J_x": s.indices[0], "J_u": s.indices[1], "J_e": s.indices[2],
                    "objective": s.objective, "rejected_by": ""}),
                Err(why) => json!({"candidate": c.index, "values": c.values, "accepted": false,
                    "rejected_by": why.join(";")}),
            })
            .collect();
        let front: Vec<usize> = ftofc_sim::tune::front(&r).iter().map(|c| c.index).collect();
        let vars: Vec<&str> = r.vars.iter().map(|v| v.param.name()).collect();
        to_json(&json!({
            "vars": vars, "candidates": candidates, "best": best.index,
            "best_text": best.text, "best_spec": toml_to_json(&best.text)?,
            "rejections": r.rejections(), "front": front,
        }))
    })
}
