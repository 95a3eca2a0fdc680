//! The simulation subcommands (`simulate`, `sweep`, `reproduce`): argument checks, output
//! files and exit codes around [`ftofc_sim`].

use crate::exit::{fail, gate_invalid};
use crate::output::{check_destination, check_output_dir, errln, refuse_clobber, write_atomic};
use crate::progress::{interrupt_flag, Progress, EXIT_INTERRUPTED};
use ftofc_design_core::error::{echo_name, EXIT_BAD_INPUT, EXIT_CHECK_FAILED};
use ftofc_design_core::Error;
use ftofc_sim::reproduce::OUTPUTS;
use ftofc_sim::scenario::{plant_table, render_metrics, Overrides, Scenario};
use ftofc_sim::shard::shard_range;
use ftofc_sim::sweep::{run_sweep_range, summary, to_csv, varied, SweepOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// The largest `sweep --threads` accepted: more threads than this only cost memory and start-up
/// (each run is CPU-bound), and a typo such as `--threads 100000` would spawn that many.
pub(crate) const MAX_THREADS: usize = 1024;

/// The largest `sweep --runs` accepted: each run's result (about 200 bytes) is kept for the
/// percentiles and the CSV, so 10^7 runs need about 2 GB.
pub(crate) const MAX_RUNS: usize = 10_000_000;

/// Refuses a bad CSV destination before any work, then loads the spec and requires its
/// `[plant]` table; `Err` is the exit code (the error is printed).
fn load_with_plant(spec_path: &Path, csv: Option<&Path>) -> Result<ftofc_design_core::Spec, u8> {
    if let Some(path) = csv {
        check_destination(path, None).map_err(|e| fail(&e))?;
        refuse_clobber(&[("SPEC", spec_path)], &[("--csv", path)])?;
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
    (allow_invalid, float32): (bool, bool),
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
    if float32 {
        sc.config.shadow_f32 = Some(sc.report.controller.b0);
    }
    // without a CSV, rows are recorded only for the sliding-band measurement (at most ~200k)
    let steps = (sc.config.t_final / sc.config.dt).max(1.0) as usize;
    sc.config.record_every = if csv.is_some() {
        every
    } else {
        (steps / 200_000).max(1)
    };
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
        echo_name(&spec.name), origin, spec.p, sc.config.integrator, sc.config.dt, sc.config.t_final, r.metrics.samples
    )?;
    write!(w, "{}", render_metrics(&r.metrics))?;
    writeln!(w, "{}", band_line(&sc, &r.trajectory))?;
    if let Some(d) = &r.drift {
        writeln!(w, "{}", crate::float32::f32_line(&sc, d))?;
    }
    write!(w, "{}", ftofc_sim::render_summary(&r.summary))?;
    if let Some(path) = csv {
        writeln!(w, "wrote {} ({} rows)", path.display(), r.trajectory.len())?;
    }
    Ok(0)
}

/// `sliding band: measured X (bound Y)`: the largest `|sigmah|` over the last 10 % of the
/// recorded rows against the discrete sliding band of docs/MATH.md section 12.
fn band_line(sc: &Scenario, traj: &ftofc_sim::Trajectory) -> String {
    let c = &sc.report.controller;
    let measured = ftofc_sim::band::measured_band(traj, &c.a)
        .map_or("n/a".to_string(), |b| format!("{b:.3e}"));
    let bound = match ftofc_design_core::sliding_band_bound(sc.report.dt, c.k2, c.theta, c.phi) {
        Some(b) => format!("bound {b:.3e}"),
        None if c.phi > 0.0 => format!("boundary layer phi = {}", c.phi),
        None => "no bound: dt k2 >= 2".to_string(),
    };
    format!("sliding band: measured {measured} ({bound})")
}

/// The `sweep` subcommand, printing to `w`; returns the exit code: 0 when every run stayed
/// finite, 1 ([`EXIT_CHECK_FAILED`]) when any run diverged (the summary and the CSV are still
/// written: they are the result), 2 for bad input, [`EXIT_INTERRUPTED`] (130) when Ctrl-C
/// stopped it (the summary and CSV of the completed runs are written first). `Err` only when
/// writing to `w` failed. `shard = Some((k, m))` runs shard `k` of `m` only ([`shard_range`]).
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
    if opts.runs > MAX_RUNS {
        errln!(
            "error: --runs: at most {MAX_RUNS} (every run's result is kept for the percentiles and the CSV), got {}",
            opts.runs
        );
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
    let requested = range.len();
    let shown = match shard {
        Some(_) => format!(
            ", shard {k}/{m}: runs {}..{} of {}",
            range.start, range.end, opts.runs
        ),
        None => String::new(),
    };
    let never = AtomicBool::new(false);
    let flag = interrupt_flag();
    let cancel = flag.as_deref().unwrap_or(&never);
    cancel.store(false, Ordering::SeqCst);
    let progress = Progress::new(requested);
    let results = run_sweep_range(&spec, opts, range, &|| progress.inc(), cancel);
    progress.finish();
    let results = match results {
        Ok(r) => r,
        Err(e) => return Ok(fail(&e)),
    };
    let interrupted = results.len() < requested;
    // The CSV is the result: it is written before anything is printed, so a closed stdout
    // cannot lose it.
    if let Some(path) = csv {
        if let Err(e) = write_atomic(
            path,
            to_csv(
                &results,
                nx,
                spec.sweep.as_ref().is_some_and(|s| s.dt_jitter.is_some()),
            )
            .as_bytes(),
        ) {
            return Ok(fail(&e));
        }
    }
    writeln!(
        w,
        "sweep of {} ({}): seed {}{shown}, {randomised}",
        echo_name(&spec.name),
        spec.origin,
        opts.seed
    )?;
    if interrupted {
        writeln!(
            w,
            "interrupted (Ctrl-C): {} of {} runs completed; the summary covers those",
            results.len(),
            requested
        )?;
    }
    write!(w, "{}", summary(&results))?;
    if let Some(path) = csv {
        writeln!(w, "wrote {}", path.display())?;
    }
    if interrupted {
        errln!(
            "error: {}: sweep interrupted after {} of {} runs (exit {EXIT_INTERRUPTED})",
            spec.origin,
            results.len(),
            requested
        );
        return Ok(EXIT_INTERRUPTED);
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
    // Two of the files may be links to one (nothing is read: the specs are embedded).
    let files: Vec<PathBuf> = OUTPUTS.iter().map(|name| dir.join(name)).collect();
    let outputs: Vec<(&str, &Path)> = files.iter().map(|f| ("--out", f.as_path())).collect();
    if let Err(code) = refuse_clobber(&[], &outputs) {
        return Ok(code);
    }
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
