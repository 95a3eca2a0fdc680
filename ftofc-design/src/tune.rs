//! The `tune` subcommand: argument checks, output files and the printed summary around
//! [`ftofc_sim::tune`].

use crate::exit::fail;
use crate::output::{check_destination, errln, refuse_clobber, write_atomic};
use crate::progress::{listen, Progress, EXIT_INTERRUPTED};
use crate::simulation::MAX_THREADS;
use ftofc_design_core::error::{EXIT_BAD_INPUT, EXIT_CHECK_FAILED};
use ftofc_design_core::Error;
use ftofc_sim::tune::{
    candidates_csv, front, pareto_csv, pareto_svg, Candidate, TuneOptions, TuneResult,
};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Where `tune` writes.
pub(crate) struct TuneOutputs {
    /// The winning spec.
    pub(crate) best: PathBuf,
    /// Every candidate as CSV.
    pub(crate) csv: Option<PathBuf>,
    /// The Pareto front's SVG (its CSV goes beside it, extension `.csv`).
    pub(crate) pareto: Option<PathBuf>,
}

impl TuneOutputs {
    fn pareto_csv(&self) -> Option<PathBuf> {
        self.pareto.as_ref().map(|p| p.with_extension("csv"))
    }

    /// Every destination with the option that names it, for the checks before any work.
    fn all(&self) -> Vec<(&'static str, PathBuf)> {
        let mut v = vec![("--out", self.best.clone())];
        v.extend(self.csv.clone().map(|p| ("--csv", p)));
        v.extend(self.pareto.clone().map(|p| ("--pareto", p)));
        v.extend(
            self.pareto_csv()
                .map(|p| ("the CSV beside --pareto (its path with extension .csv)", p)),
        );
        v
    }
}

/// `objective ... (J_x = .., J_u = .., J_e = ..)` or the rejection reasons, with the values.
fn describe(c: &Candidate, names: &[&str]) -> String {
    let vals: Vec<String> = names
        .iter()
        .zip(&c.values)
        .map(|(n, v)| format!("{n} = {v}"))
        .collect();
    match &c.outcome {
        Ok(s) => format!(
            "objective {:.6e}\n  J_x = {:.6e}\n  J_u = {:.6e}\n  J_e = {:.6e}\n  {}",
            s.objective,
            s.indices[0],
            s.indices[1],
            s.indices[2],
            vals.join(", ")
        ),
        Err(why) => format!("rejected ({})\n  {}", why.join(", "), vals.join(", ")),
    }
}

/// The `tune` subcommand; returns the exit code: 0, 1 when no candidate passed every check, 2
/// for bad input (a spec without `[tune]` included), [`EXIT_INTERRUPTED`] (130) when Ctrl-C
/// stopped it (the outputs and the summary of the candidates evaluated so far are written
/// first). `Err` only when writing to `w` failed.
pub(crate) fn cmd_tune(
    w: &mut dyn Write,
    spec_path: &Path,
    opts: &TuneOptions,
    outs: &TuneOutputs,
) -> io::Result<u8> {
    if let Some(t) = opts.threads.filter(|&t| t == 0 || t > MAX_THREADS) {
        errln!("error: --threads: must be in 1..={MAX_THREADS}, got {t}");
        return Ok(EXIT_BAD_INPUT);
    }
    let all = outs.all();
    for (_, p) in &all {
        if let Err(e) = check_destination(p, None) {
            return Ok(fail(&e));
        }
    }
    let outputs: Vec<(&str, &Path)> = all.iter().map(|(o, p)| (*o, p.as_path())).collect();
    if let Err(code) = refuse_clobber(&[("SPEC", spec_path)], &outputs) {
        return Ok(code);
    }
    let text = match std::fs::read_to_string(spec_path) {
        Ok(t) => t,
        Err(source) => {
            return Ok(fail(&Error::Read {
                path: spec_path.to_path_buf(),
                source,
            }))
        }
    };
    let origin = spec_path.display().to_string();
    let n = ftofc_design_core::parse_spec(&text, &origin)
        .ok()
        .and_then(|s| s.tune.map(|t| t.vary.len()))
        .unwrap_or(1);
    let planned = opts.evaluations(n);
    let r = match run_interruptible(&text, &origin, opts, planned) {
        Ok(r) => r,
        Err(e) => return Ok(fail(&e)),
    };
    let interrupted = r.candidates.len() < planned;
    let names: Vec<&str> = r.vars.iter().map(|v| v.param.name()).collect();
    let write = |path: &Path, s: &str| write_atomic(path, s.as_bytes());
    let mut written = Vec::new();
    if let Some(p) = &outs.csv {
        if let Err(e) = write(p, &candidates_csv(&r)) {
            return Ok(fail(&e));
        }
        written.push(p.clone());
    }
    if let (Some(svg), Some(csv)) = (&outs.pareto, outs.pareto_csv()) {
        let plot = match pareto_svg(&r, &format!("{origin}: J_x vs J_u")) {
            Ok(s) => s,
            Err(e) => return Ok(fail(&e)),
        };
        for (p, s) in [(svg, plot), (&csv, pareto_csv(&r))] {
            if let Err(e) = write(p, &s) {
                return Ok(fail(&e));
            }
            written.push(p.clone());
        }
    }
    let accepted = r.candidates.iter().filter(|c| c.outcome.is_ok()).count();
    writeln!(
        w,
        "tune of {origin}: seed {}, {} candidates, {accepted} passed every check and stayed finite",
        opts.seed,
        r.candidates.len()
    )?;
    if interrupted {
        writeln!(
            w,
            "interrupted (Ctrl-C): {} of {planned} candidates evaluated; the summary covers those",
            r.candidates.len()
        )?;
    }
    if let Some(start) = r.candidates.iter().find(|c| c.index == 0) {
        writeln!(
            w,
            "start (the spec's values, clamped into the ranges): {}",
            describe(start, &names)
        )?;
    }
    let Some(best) = r.best.map(|i| &r.candidates[i]) else {
        report_rejections(w, &r.rejections())?;
        if interrupted {
            return Ok(interrupted_exit(&origin, r.candidates.len(), planned));
        }
        errln!(
            "error: {origin}: no candidate passed every check; {} not written",
            outs.best.display()
        );
        return Ok(EXIT_CHECK_FAILED);
    };
    writeln!(
        w,
        "best (candidate {}): {}",
        best.index,
        describe(best, &names)
    )?;
    report_rejections(w, &r.rejections())?;
    let fr = front(&r);
    writeln!(
        w,
        "Pareto front J_x vs J_u: {} of {accepted} accepted candidates",
        fr.len()
    )?;
    for c in fr {
        if let Ok(s) = &c.outcome {
            writeln!(
                w,
                "  candidate {:>5}: J_x = {:.6e}, J_u = {:.6e}",
                c.index, s.indices[0], s.indices[1]
            )?;
        }
    }
    if let Err(e) = write(&outs.best, &best.text) {
        return Ok(fail(&e));
    }
    written.insert(0, outs.best.clone());
    for p in written {
        writeln!(w, "wrote {}", p.display())?;
    }
    if interrupted {
        return Ok(interrupted_exit(&origin, r.candidates.len(), planned));
    }
    Ok(0)
}

/// Runs the tuning with Ctrl-C stopping it early ([`ftofc_sim::tune::tune_until`]) and its
/// progress on stderr.
fn run_interruptible(
    text: &str,
    origin: &str,
    opts: &TuneOptions,
    planned: usize,
) -> Result<TuneResult, Error> {
    let phase = listen();
    let progress = Progress::new(planned, "tune", "candidates");
    let r = ftofc_sim::tune::tune_until(text, origin, opts, &|| progress.inc(), phase.stop());
    drop(phase);
    progress.finish();
    r
}

/// Reports an interrupted tuning on stderr; returns [`EXIT_INTERRUPTED`].
fn interrupted_exit(origin: &str, done: usize, planned: usize) -> u8 {
    errln!("error: {origin}: tune interrupted after {done} of {planned} candidates (exit {EXIT_INTERRUPTED})");
    EXIT_INTERRUPTED
}

fn report_rejections(w: &mut dyn Write, rej: &[(String, usize)]) -> io::Result<()> {
    if rej.is_empty() {
        return writeln!(w, "rejected: none");
    }
    writeln!(
        w,
        "rejected candidates by reason (a candidate may fail several checks):"
    )?;
    for (why, n) in rej {
        writeln!(w, "  {n:>5}  {why}")?;
    }
    Ok(())
}
