//! The simulation subcommands (`simulate`, `sweep`, `reproduce`): argument checks, output
//! files and exit codes around [`ftofc_sim`].

use crate::exit::{fail, gate_invalid};
use crate::output::{
    check_destination, check_output_dir, errln, refuse_clobber, write_atomic, write_atomic_with,
};
use crate::progress::{listen, Progress, EXIT_INTERRUPTED};
use ftofc_design_core::error::{echo_name, EXIT_BAD_INPUT, EXIT_CHECK_FAILED};
use ftofc_design_core::Error;
use ftofc_sim::band::Surface;
use ftofc_sim::reproduce::OUTPUTS;
use ftofc_sim::scenario::{plant_table, render_metrics, Overrides, Scenario};
use ftofc_sim::shard::{shard_range, SweepId};
use ftofc_sim::sweep::{run_sweep_range, summary, to_csv, varied, SweepOptions};
use ftofc_sim::watch::Watch;
use ftofc_sim::SimResult;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Duration;

pub(crate) use ftofc_sim::sweep::{MAX_RUNS, MAX_THREADS};

/// Refuses a bad CSV destination before any work, then loads the spec and requires its
/// `[plant]` table; returns it with the file's bytes. `Err` is the exit code (the error is
/// printed).
fn load_with_plant(
    spec_path: &Path,
    csv: Option<&Path>,
) -> Result<(ftofc_design_core::Spec, Vec<u8>), u8> {
    if let Some(path) = csv {
        check_destination(path, None).map_err(|e| fail(&e))?;
        refuse_clobber(&[("SPEC", spec_path)], &[("--csv", path)])?;
    }
    // One read: the bytes returned are those the spec was parsed from (a sweep CSV's identity).
    let bytes = std::fs::read(spec_path).map_err(|source| {
        fail(&Error::Read {
            path: spec_path.to_path_buf(),
            source,
        })
    })?;
    let spec = match std::str::from_utf8(&bytes) {
        Ok(text) => ftofc_design_core::parse_spec(text, &spec_path.display().to_string()),
        // `load_spec`'s message names the line and column of the first bad byte.
        Err(_) => ftofc_design_core::load_spec(spec_path),
    }
    .map_err(|e| fail(&e))?;
    plant_table(&spec).map_err(|e| fail(&e))?;
    Ok((spec, bytes))
}

/// The `simulate` subcommand, printing to `w`; returns the exit code: 0, 1 when the run
/// diverged, 2 for bad input, [`EXIT_INTERRUPTED`] (130) when Ctrl-C stopped it (the CSV and the
/// lines of the samples simulated so far are written first). `Err` only when writing to `w`
/// failed.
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
        Ok((s, _)) => s,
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
    // Every printed metric accumulates per sample in the harness: rows are recorded for the
    // CSV only.
    sc.config.surface = Surface::new(&sc.report.controller.a);
    sc.config.record_every = if csv.is_some() { every } else { usize::MAX };
    let planned = (sc.config.t_final / sc.config.dt).round().max(1.0) as usize;
    let r = match run_watched(&mut sc, &origin, planned) {
        Ok(r) => r,
        Err(e) => return Ok(fail(&e)),
    };
    // The CSV is the result: it is written before anything is printed, so a closed stdout
    // cannot lose it.
    if let Some(path) = csv {
        if let Err(e) = write_atomic_with(path, |out| r.trajectory.write_csv(out)) {
            return Ok(fail(&e));
        }
    }
    let pl = spec.plant.as_ref().map(|p| p.model.name()).unwrap_or("");
    writeln!(
        w,
        "simulated {} ({}): p = {}, plant {pl}, {:?} integration, dt = {}, t_final = {} s, {} samples",
        echo_name(&spec.name), origin, spec.p, sc.config.integrator, sc.config.dt, sc.config.t_final, r.metrics.samples
    )?;
    if r.interrupted {
        writeln!(
            w,
            "interrupted (Ctrl-C): {} of {planned} samples simulated; the lines below cover those",
            r.metrics.samples
        )?;
    }
    write!(w, "{}", render_metrics(&r.metrics))?;
    write_bands(w, &sc, &r)?;
    if let Some(d) = &r.drift {
        writeln!(w, "{}", crate::float32::f32_line(&sc, d))?;
    }
    write!(w, "{}", ftofc_sim::render_summary(&r.summary))?;
    if let Some(path) = csv {
        writeln!(w, "wrote {} ({} rows)", path.display(), r.trajectory.len())?;
    }
    if r.interrupted {
        errln!(
            "error: {origin}: simulate interrupted after {} of {planned} samples (exit {EXIT_INTERRUPTED})",
            r.metrics.samples
        );
        return Ok(EXIT_INTERRUPTED);
    }
    Ok(0)
}

/// How often the progress of a single run is looked at (it prints every
/// [`crate::progress::LINE_EVERY`] at most).
const POLL: Duration = Duration::from_millis(100);

/// Runs `sc` with Ctrl-C stopping it early (the result then covers the samples simulated, see
/// [`ftofc_sim::watch`]) and its progress on stderr, `planned` samples in all.
fn run_watched(sc: &mut Scenario, origin: &str, planned: usize) -> Result<SimResult, Error> {
    static DONE: AtomicUsize = AtomicUsize::new(0);
    DONE.store(0, Ordering::Relaxed);
    let phase = listen();
    sc.config.watch = Some(Watch {
        stop: phase.stop(),
        done: &DONE,
    });
    let progress = Progress::new(planned, "simulate", "samples");
    let (tx, rx) = mpsc::channel::<()>();
    let sc = &*sc;
    let r = std::thread::scope(|s| {
        let p = &progress;
        s.spawn(move || {
            // Until the sender is dropped (the run ended).
            while rx.recv_timeout(POLL) == Err(mpsc::RecvTimeoutError::Timeout) {
                p.set(DONE.load(Ordering::Relaxed));
            }
        });
        let r = sc.run(origin);
        drop(tx);
        r
    });
    drop(phase);
    progress.finish();
    r
}

/// The two band lines: the true sliding variable `sigma` and the switching variable `sigmah`
/// ([`ftofc_sim::band`]) against the discrete sliding band of docs/MATH.md section 12.
fn write_bands(w: &mut dyn Write, sc: &Scenario, r: &SimResult) -> io::Result<()> {
    let b = ftofc_sim::band::sliding_band(&sc.report, r.band.as_ref());
    for (name, measured, bound) in [
        ("sigma", b.sigma, b.sigma_bound),
        ("sigmah", b.sigmah, b.sigmah_bound),
    ] {
        writeln!(
            w,
            "{}",
            band_line(name, measured, bound, b.certified, b.phi)
        )?;
    }
    Ok(())
}

/// `band of NAME: measured X (bound Y)`: the largest `|NAME|` over the last 10 % of the run
/// (`n/a` for a run stopped before it) beside `bound` (`None`: no bound, the reason from the
/// boundary layer `phi`).
fn band_line(
    name: &str,
    measured: Option<f64>,
    bound: Option<f64>,
    certified: bool,
    phi: f64,
) -> String {
    let measured = measured.map_or("n/a".to_string(), |b| format!("{b:.3e}"));
    let bound = match bound {
        Some(b) if certified => format!("bound {b:.3e}"),
        Some(b) => format!("bound {b:.3e} if |E|, |Ehat| <= theta: not certified"),
        None if phi > 0.0 => format!("boundary layer phi = {phi}"),
        None => "no bound proven for this design, docs/MATH.md section 12".to_string(),
    };
    format!("band of {name}: measured {measured} ({bound})")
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
    let (spec, spec_bytes) = match load_with_plant(spec_path, csv) {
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
    let phase = listen();
    let progress = Progress::new(requested, "sweep", "runs");
    let results = run_sweep_range(&spec, opts, range, &|| progress.inc(), phase.stop());
    drop(phase);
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
                &SweepId::new(&spec_bytes, opts.seed, opts.runs, (k, m)),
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
