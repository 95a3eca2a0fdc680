//! The simulation subcommands (`simulate`, `sweep`, `reproduce`): argument checks, output
//! files and exit codes around [`ftofc_sim`].

use crate::exit::{fail, gate_invalid};
use crate::output::{check_destination, check_output_dir, errln, write_atomic};
use ftofc_design_core::error::{EXIT_BAD_INPUT, EXIT_CHECK_FAILED};
use ftofc_design_core::Error;
use ftofc_sim::reproduce::OUTPUTS;
use ftofc_sim::scenario::{plant_table, render_metrics, Overrides, Scenario};
use ftofc_sim::shard::shard_range;
use ftofc_sim::sweep::{run_sweep_range, summary, to_csv, varied, SweepOptions};
use std::io::{self, IsTerminal, Write};
use std::path::{Path, PathBuf};

/// The largest `sweep --threads` accepted: more threads than this only cost memory and start-up
/// (each run is CPU-bound), and a typo such as `--threads 100000` would spawn that many.
pub(crate) const MAX_THREADS: usize = 1024;

/// Refuses a bad CSV destination before any work, then loads the spec and requires its
/// `[plant]` table; `Err` is the exit code (the error is printed).
fn load_with_plant(spec_path: &Path, csv: Option<&Path>) -> Result<ftofc_design_core::Spec, u8> {
    if let Some(path) = csv {
        check_destination(path, None).map_err(|e| fail(&e))?;
    }
    let spec = ftofc_design_core::load_spec(spec_path).map_err(|e| fail(&e))?;
    plant_table(&spec).map_err(|e| fail(&e))?;
    Ok(spec)
}

/// The `simulate` subcommand, printing to `w`; returns the exit code. `Err` only when writing to
/// `w` failed.
pub(crate) fn cmd_simulate(
    w: &mut dyn Write,
    spec_path: &Path,
    csv: Option<&Path>,
    every: usize,
    tol: f64,
    allow_invalid: bool,
) -> io::Result<u8> {
    if !(tol.is_finite() && tol > 0.0) {
        errln!("error: --tol: must be a finite number > 0, got {tol}");
        return Ok(EXIT_BAD_INPUT);
    }
    let spec = match load_with_plant(spec_path, csv) {
        Ok(s) => s,
        Err(code) => return Ok(code),
    };
    let origin = spec.origin.clone();
    let mut sc = match Scenario::new(&spec, &Overrides::default()) {
        Ok(s) => s,
        Err(e) => return Ok(fail(&e)),
    };
    if let Err(code) = gate_invalid(&sc.report, &origin, allow_invalid) {
        return Ok(code);
    }
    sc.config.tol = tol;
    sc.config.record_every = if csv.is_some() { every } else { usize::MAX };
    let r = match sc.run(&origin) {
        Ok(r) => r,
        Err(e) => return Ok(fail(&e)),
    };
    // The CSV is the result: it is written before anything is printed, so a closed stdout
    // cannot lose it.
    if let Some(path) = csv {
        let mut buf = Vec::new();
        if let Err(source) = r.trajectory.write_csv(&mut buf) {
            return Ok(fail(&Error::Write {
                path: path.to_path_buf(),
                source,
            }));
        }
        if let Err(e) = write_atomic(path, &buf) {
            return Ok(fail(&e));
        }
    }
    let pl = spec.plant.as_ref().map(|p| p.model.name()).unwrap_or("");
    writeln!(
        w,
        "simulated {} ({}): p = {}, plant {pl}, {:?} integration, dt = {}, t_final = {} s, {} samples",
        spec.name, origin, spec.p, sc.config.integrator, sc.config.dt, sc.config.t_final, r.metrics.samples
    )?;
    write!(w, "{}", render_metrics(&r.metrics))?;
    if let Some(path) = csv {
        writeln!(w, "wrote {} ({} rows)", path.display(), r.trajectory.len())?;
    }
    Ok(0)
}

/// The `sweep` subcommand, printing to `w`; returns the exit code: 0 when every run stayed
/// finite, 1 ([`EXIT_CHECK_FAILED`]) when any run diverged (the summary and the CSV are still
/// written: they are the result), 2 for bad input. `Err` only when writing to `w` failed.
/// `shard = Some((k, m))` runs shard `k` of `m` only ([`shard_range`]).
pub(crate) fn cmd_sweep(
    w: &mut dyn Write,
    spec_path: &Path,
    opts: &SweepOptions,
    shard: Option<(usize, usize)>,
    csv: Option<&Path>,
) -> io::Result<u8> {
    if opts.threads == Some(0) || opts.runs == 0 {
        errln!("error: --runs and --threads must be >= 1");
        return Ok(EXIT_BAD_INPUT);
    }
    if let Some(t) = opts.threads.filter(|&t| t > MAX_THREADS) {
        errln!(
            "error: --threads: at most {MAX_THREADS} (one per core is the useful maximum), got {t}"
        );
        return Ok(EXIT_BAD_INPUT);
    }
    let spec = match load_with_plant(spec_path, csv) {
        Ok(s) => s,
        Err(code) => return Ok(code),
    };
    let nx = plant_table(&spec).map_or(0, |p| p.x0.len());
    let report = match ftofc_design_core::design(&spec) {
        Ok(r) => r,
        Err(e) => return Ok(fail(&e)),
    };
    if let Err(code) = gate_invalid(&report, &spec.origin, opts.allow_invalid) {
        return Ok(code);
    }
    let randomised = match varied(&spec) {
        Some(v) => format!("randomised: {v}"),
        None => {
            if opts.runs > 1 {
                errln!(
                    "warning: {}: nothing varies between runs (no [sweep] range and no [plant] noise): all {} runs are identical",
                    spec.origin,
                    opts.runs
                );
            }
            "nothing varies (no [sweep] range and no [plant] noise): all runs are identical".into()
        }
    };
    let (k, m) = shard.unwrap_or((1, 1));
    let range = shard_range(opts.runs, k, m);
    let bar = if std::io::stderr().is_terminal() {
        let b = indicatif::ProgressBar::new(range.len() as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} runs {elapsed_precise} eta {eta}",
        ) {
            b.set_style(style);
        }
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let shown = match shard {
        Some(_) => format!(
            ", shard {k}/{m}: runs {}..{} of {}",
            range.start, range.end, opts.runs
        ),
        None => String::new(),
    };
    let results = match run_sweep_range(&spec, opts, range, &|| bar.inc(1)) {
        Ok(r) => r,
        Err(e) => {
            bar.abandon();
            return Ok(fail(&e));
        }
    };
    bar.finish_and_clear();
    // The CSV is the result: it is written before anything is printed, so a closed stdout
    // cannot lose it.
    if let Some(path) = csv {
        if let Err(e) = write_atomic(path, to_csv(&results, nx).as_bytes()) {
            return Ok(fail(&e));
        }
    }
    writeln!(
        w,
        "sweep of {} ({}): seed {}{shown}, {randomised}",
        spec.name, spec.origin, opts.seed
    )?;
    write!(w, "{}", summary(&results))?;
    if let Some(path) = csv {
        writeln!(w, "wrote {}", path.display())?;
    }
    let diverged = results.iter().filter(|r| r.metrics.is_none()).count();
    if diverged > 0 {
        errln!(
            "error: {}: {diverged} of {} runs diverged (exit {EXIT_CHECK_FAILED})",
            spec.origin,
            results.len()
        );
        return Ok(EXIT_CHECK_FAILED);
    }
    Ok(0)
}

/// Refuses, before anything is created or written, an output folder that is not a folder (and
/// cannot be created) or that holds a destination of [`OUTPUTS`] that is not a regular file.
fn check_outputs(out: &Path) -> Result<(), Error> {
    check_output_dir(out)?;
    if out.is_dir() {
        for name in OUTPUTS {
            check_destination(&out.join(name), None)?;
        }
    }
    Ok(())
}

/// Writes the reproduction ([`ftofc_sim::reproduce::reproduce`]) into `out`; every destination
/// is checked before any work. Returns the files written.
fn write_reproduction(out: &Path) -> Result<Vec<PathBuf>, Error> {
    check_outputs(out)?;
    std::fs::create_dir_all(out).map_err(|source| Error::Write {
        path: out.to_path_buf(),
        source,
    })?;
    let mut written = Vec::new();
    for (name, contents) in ftofc_sim::reproduce::reproduce()? {
        let path = out.join(name);
        write_atomic(&path, &contents)?;
        written.push(path);
    }
    Ok(written)
}

/// The `reproduce` subcommand: regenerates the reproduction report in `dir`.
pub(crate) fn cmd_reproduce(w: &mut dyn Write, dir: &Path) -> io::Result<u8> {
    match write_reproduction(dir) {
        Ok(files) => {
            for f in files {
                writeln!(w, "wrote {}", f.display())?;
            }
            Ok(0)
        }
        Err(e) => Ok(fail(&e)),
    }
}
