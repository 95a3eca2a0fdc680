//! Argument parsing (clap), dispatch of the subcommands, and the design commands (`design`,
//! `check`); the simulation commands are in [`crate::simulation`].

use crate::exit::{exit_for, fail, failed_names};
use crate::output::{check_destination, errln, refuse_clobber, stdout_failure, write_atomic};
use crate::simulation::{cmd_reproduce, cmd_simulate, cmd_sweep};
use clap::{Parser, Subcommand, ValueEnum};
use ftofc_design_core::certificate::CertSearch;
use ftofc_design_core::error::{echo_name, EXIT_BAD_INPUT, EXIT_CHECK_FAILED};
use ftofc_design_core::report::render_text;
use ftofc_design_core::{
    design_str, design_with, load_spec, DesignOptions, DesignReport, Error, EXAMPLE1_SPEC,
};
use ftofc_sim::sweep::SweepOptions;
use std::ffi::OsString;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

const EXAMPLES: &str = "\
Examples:
  ftofc-design                                   design the embedded example (specs/example1.toml)
  ftofc-design design specs/example1.toml        readable report
  ftofc-design design specs/example1.toml --json --out gains.json
  ftofc-design check specs/                      one line per spec, for CI
  ftofc-design check specs/ --search sdp         certificates by Clarabel SDP only
  ftofc-design simulate specs/example1.toml --csv run.csv --every 100
  ftofc-design reproduce --out docs/reproduction
  ftofc-design sweep specs/example1-sweep.toml --runs 1000 --seed 1 --csv sweep.csv
  ftofc-design sweep specs/example1-sweep.toml --runs 1000 --seed 1 --shard 2/4 --csv part2.csv
  ftofc-design merge part1.csv part2.csv part3.csv part4.csv --out sweep.csv
  ftofc-design export-c specs/example1.toml --prefix ctl --float f32 --out firmware/
  ftofc-design tune specs/tune/noisy-p2.toml --budget 300 --out best.toml --pareto pareto.svg

Exit codes: 0 all valid, 1 a check failed (simulate, sweep: a run diverged), 2 a spec or argument could not
be read/parsed/validated or an output could not be written. A closed stdout (`| head`) stops
quietly with exit 0.";

/// Design, verify and export finite-time output-feedback controller gains.
#[derive(Parser, Debug)]
#[command(name = "ftofc-design", version, about, after_help = EXAMPLES)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Design one spec: pole placement, exact stability checks, gain polynomials, report.
    #[command(after_help = EXAMPLES)]
    Design {
        /// The spec file (TOML).
        spec: PathBuf,
        /// Print the JSON design document instead of the text report.
        #[arg(long)]
        json: bool,
        /// Write the JSON design document to FILE atomically (only if every check passes).
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
        /// With --out: write the document even when a check fails (it records valid = false).
        #[arg(long, requires = "out")]
        allow_invalid: bool,
        /// How the Lyapunov certificates are searched (each is re-verified exactly either way).
        #[arg(long, value_enum, default_value_t = Search::Lyapunov)]
        search: Search,
    },
    /// Check specs and design documents (files, or folders of *.toml / *.json): one line each.
    ///
    /// A `*.json` file is a design document (`design --out`): it is re-derived from its own
    /// inputs, its certificates re-verified exactly and every derived field and its digest
    /// compared; the first that disagrees is named (exit 1).
    #[command(after_help = EXAMPLES)]
    Check {
        /// Spec files, design documents (`*.json`) or folders. A folder contributes every entry
        /// whose name ends in `.toml` or `.json`, sorted (subfolders are not searched); an entry
        /// that is not a readable regular file (a dangling or looping link, a folder, a FIFO)
        /// is an error naming it (exit 2).
        #[arg(required = true)]
        paths: Vec<PathBuf>,
        /// How the Lyapunov certificates are searched (each is re-verified exactly either way).
        #[arg(long, value_enum, default_value_t = Search::Lyapunov)]
        search: Search,
    },
    /// Simulate the spec's [plant] in closed loop with the macro-generated observer/controller.
    ///
    /// Exits 1 when the run diverged (state beyond |x| <= 1e6 (1 + |x0|), or not finite).
    #[command(after_help = EXAMPLES)]
    Simulate {
        /// The spec file (TOML) with a [plant] table.
        spec: PathBuf,
        /// Write the trajectory as CSV to FILE (atomically): t,y,u,x1..,xh1..,e1..
        #[arg(long, value_name = "FILE")]
        csv: Option<PathBuf>,
        /// Write one CSV row every N steps.
        #[arg(long, value_name = "N", default_value_t = 1, value_parser = at_least_one)]
        every: u64,
        /// Tolerance of the observer convergence time (|e_i| <= X for all later samples, held
        /// over at least the last 10 % of the run).
        #[arg(long, value_name = "X", default_value_t = ftofc_sim::DEFAULT_TOL)]
        tol: f64,
        /// Run gains that fail a design check (they are reported, and the run goes ahead).
        #[arg(long)]
        allow_invalid: bool,
        /// Also run the `float = f32` generated observer beside the f64 controller on the same
        /// y and u and print its deviation from the f64 observer beside the round-off bound
        /// (docs/MATH.md section 12).
        #[arg(long, value_name = "TYPE", value_parser = ["f64", "f32"], default_value = "f64")]
        float: String,
    },
    /// Regenerate the reproduction report of the paper's Examples 1-3 (report.md + SVG figures).
    #[command(after_help = EXAMPLES)]
    Reproduce {
        /// Output folder (created if missing).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
    /// Monte Carlo sweep: random initial states, noise seeds and model uncertainty ([sweep] table).
    ///
    /// Prints percentiles of the indices over the runs. Exits 1 when any run diverged (the
    /// summary and the CSV are still written, diverged runs marked), 0 otherwise. Without a
    /// [sweep] range and without [plant] noise nothing varies, and the sweep says that all runs
    /// are identical.
    #[command(after_help = EXAMPLES)]
    Sweep {
        /// The spec file (TOML) with [plant] and optionally [sweep].
        spec: PathBuf,
        /// Number of runs, 1..=10000000. Ctrl-C stops early: the summary and CSV of the runs
        /// completed so far are written and the exit code is 130.
        #[arg(long, value_name = "N", value_parser = at_least_one)]
        runs: u64,
        /// Master seed; run i draws from a stream derived from (S, i).
        #[arg(long, value_name = "S", default_value_t = 0)]
        seed: u64,
        /// Write one CSV row per run to FILE (atomically).
        #[arg(long, value_name = "FILE")]
        csv: Option<PathBuf>,
        /// Worker threads, 1..=1024 (default: rayon's, the number of cores).
        #[arg(long, value_name = "T", value_parser = thread_count)]
        threads: Option<u64>,
        /// Run gains that fail a design check.
        #[arg(long)]
        allow_invalid: bool,
        /// Run shard K of M only (1 <= K <= M): runs (K-1)N/M .. KN/M of the N, the same rows
        /// as the unsharded sweep; join the shards' CSV files with `merge`.
        #[arg(long, value_name = "K/M", value_parser = ftofc_sim::shard::parse_shard)]
        shard: Option<(usize, usize)>,
    },
    /// Write the C99 controller of a design that passes every check: DIR/NAME.h and DIR/NAME.c.
    ///
    /// A spec is designed; a design document (*.json) is verified first as `check FILE.json`
    /// does. The C performs the operations of the generated Rust in the same order and gives
    /// the same bits when compiled with -ffp-contract=off (no -ffast-math). Exit 1 (nothing
    /// written) when the design fails a check or the document disagrees with its re-derivation.
    #[command(name = "export-c", after_help = EXAMPLES)]
    ExportC {
        /// The spec (TOML) or design document (*.json).
        input: PathBuf,
        /// Prefix of every exported name (NAME_t, NAME_step, ...): a C identifier.
        #[arg(long, value_name = "NAME")]
        prefix: String,
        /// The C float type: f32 (float) or f64 (double).
        #[arg(long, value_name = "TYPE", value_parser = crate::export_c::parse_float)]
        float: ftofc_cgen::CFloat,
        /// Output folder (created if missing).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
    /// Merge the CSV files of a sharded sweep (`sweep --shard K/M --csv`) into the unsharded
    /// sweep's CSV (byte-identical) and print its summary.
    ///
    /// Exit 2 when a file is unreadable, comes from another sweep (its identity line: spec
    /// digest, seed, runs, K/M), a shard is missing or given twice, a file does not hold
    /// exactly its shard's runs, or a row is not one `sweep` writes; 1 when a merged run
    /// diverged.
    #[command(after_help = EXAMPLES)]
    Merge {
        /// The shards' CSV files, in any order.
        #[arg(required = true)]
        parts: Vec<PathBuf>,
        /// Write the merged CSV to FILE (atomically).
        #[arg(long, value_name = "FILE")]
        out: PathBuf,
    },
    /// Search the values the spec's [tune] table varies for the lowest objective among gain
    /// sets that pass every check (a Latin hypercube, then separable CMA-ES with restarts, on
    /// log-scaled ranges).
    ///
    /// Each candidate is designed with every check (certificates included) and simulated as
    /// `simulate` runs it; BEST.toml is the input with the winning values written in, so
    /// `check` and `simulate` of it reproduce the printed objective. Deterministic for a seed.
    /// Exit 2 for a spec without [tune], 1 when no candidate passes.
    #[command(after_help = EXAMPLES)]
    Tune {
        /// The spec file (TOML) with [plant] and [tune].
        spec: PathBuf,
        /// Candidate evaluations in all (the spec's own values included).
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=1_000_000), required_unless_present = "grid")]
        budget: Option<u64>,
        /// Instead of the optimiser, evaluate the full grid of K log-spaced values per varied
        /// variable (K^n candidates; the baseline for benchmarks).
        #[arg(long, value_name = "K", value_parser = clap::value_parser!(u64).range(2..=1000), conflicts_with = "budget")]
        grid: Option<u64>,
        /// Write the winning spec to FILE (atomically).
        #[arg(long, value_name = "FILE")]
        out: PathBuf,
        /// Seed of the search (and of the [sweep] draws when tune.runs > 1).
        #[arg(long, value_name = "S", default_value_t = 0)]
        seed: u64,
        /// Worker threads, 1..=1024 (default: the number of cores); results do not depend on it.
        #[arg(long, value_name = "T", value_parser = thread_count)]
        threads: Option<u64>,
        /// Write every candidate (values, indices, rejection reasons) as CSV to FILE.
        #[arg(long, value_name = "FILE")]
        csv: Option<PathBuf>,
        /// Draw the Pareto front of J_x vs J_u as SVG to FILE, and write it as CSV beside it
        /// (FILE with extension .csv).
        #[arg(long, value_name = "FILE")]
        pareto: Option<PathBuf>,
    },
}

/// Parses `args` (including the program name) and runs; returns the process exit code.
///
/// Output goes to the process's stdout; see [`run_with`].
pub fn run<I, T>(args: I) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let stdout = std::io::stdout();
    let mut lock = stdout.lock();
    run_with(args, &mut lock)
}

/// As [`run`], with everything the subcommands print to stdout written to `stdout` (clap's
/// `--help` and `--version` still go to the process's stdout).
///
/// A failing `stdout` never panics: a closed pipe stops the command quietly with exit 0 (the
/// reader has what it wants, as with `| head`); any other error prints
/// `error: cannot write to stdout: ...` on stderr and exits 2.
pub fn run_with<I, T>(args: I, stdout: &mut dyn Write) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            // clap reports its own write errors; they are ignored here (no panic either way).
            let _ = e.print();
            return if e.use_stderr() { EXIT_BAD_INPUT } else { 0 };
        }
    };
    match dispatch(cli.command, stdout).and_then(|code| stdout.flush().map(|()| code)) {
        Ok(code) => code,
        Err(e) => stdout_failure(&e),
    }
}

/// Runs one subcommand; `Err` only when writing to `out` failed.
fn dispatch(command: Option<Command>, out: &mut dyn Write) -> io::Result<u8> {
    match command {
        None => match design_str(EXAMPLE1_SPEC, "specs/example1.toml (embedded)") {
            Ok(r) => {
                write!(out, "{}", render_text(&r, "specs/example1.toml (embedded)"))?;
                Ok(exit_for(&r))
            }
            Err(e) => Ok(fail(&e)),
        },
        Some(Command::Design {
            spec,
            json,
            out: file,
            allow_invalid,
            search,
        }) => cmd_design(out, &spec, json, file.as_deref(), allow_invalid, search),
        Some(Command::Check { paths, search }) => cmd_check(out, &paths, search),
        Some(Command::Simulate {
            spec,
            csv,
            every,
            tol,
            allow_invalid,
            float,
        }) => cmd_simulate(
            out,
            &spec,
            csv.as_deref(),
            usize::try_from(every).unwrap_or(usize::MAX),
            tol,
            (allow_invalid, float == "f32"),
        ),
        Some(Command::Reproduce { out: dir }) => cmd_reproduce(out, &dir),
        Some(Command::Sweep {
            spec,
            runs,
            seed,
            csv,
            threads,
            allow_invalid,
            shard,
        }) => {
            let opts = SweepOptions {
                runs: usize::try_from(runs).unwrap_or(usize::MAX),
                seed,
                threads: threads.map(|t| usize::try_from(t).unwrap_or(usize::MAX)),
                allow_invalid,
            };
            cmd_sweep(out, &spec, &opts, shard, csv.as_deref())
        }
        Some(Command::Merge { parts, out: file }) => crate::merge::cmd_merge(out, &parts, &file),
        Some(Command::ExportC {
            input,
            prefix,
            float,
            out: dir,
        }) => crate::export_c::cmd_export_c(
            out,
            &crate::export_c::ExportArgs {
                input: &input,
                prefix: &prefix,
                float,
                out: &dir,
            },
        ),
        Some(Command::Tune {
            spec,
            budget,
            grid,
            out: best,
            seed,
            threads,
            csv,
            pareto,
        }) => {
            let opts = ftofc_sim::tune::TuneOptions {
                budget: budget.map_or(0, |b| usize::try_from(b).unwrap_or(usize::MAX)),
                grid: grid.map(|k| usize::try_from(k).unwrap_or(usize::MAX)),
                seed,
                threads: threads.map(|t| usize::try_from(t).unwrap_or(usize::MAX)),
            };
            let outs = crate::tune::TuneOutputs { best, csv, pareto };
            crate::tune::cmd_tune(out, &spec, &opts, &outs)
        }
    }
}

/// The parser of a count option (`--runs`, `--every`): a whole number >= 1. (clap's own range
/// parser names the unbounded range `1..18446744073709551615`.)
fn at_least_one(arg: &str) -> Result<u64, String> {
    match arg.parse::<u64>() {
        Ok(0) => Err("must be at least 1".into()),
        Ok(n) => Ok(n),
        Err(e) => Err(format!("must be a whole number >= 1 ({e})")),
    }
}

/// The parser of `--threads`: a whole number in `1..=MAX_THREADS`.
fn thread_count(arg: &str) -> Result<u64, String> {
    let max = crate::simulation::MAX_THREADS;
    match arg.parse::<usize>() {
        Ok(n) if (1..=max).contains(&n) => Ok(n as u64),
        _ => Err(format!(
            "must be a whole number in 1..={max} (one per core is the useful maximum)"
        )),
    }
}

/// The certificate search of `design` and `check`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Search {
    /// Lyapunov-equation candidate first, Clarabel SDP when it fails (fast; the default).
    Lyapunov,
    /// Clarabel SDP only (maximizes the controller's alpha; slower).
    Sdp,
}

/// Reads, validates and designs `path` with the default certificate search.
pub(crate) fn design_spec(path: &Path) -> Result<DesignReport, Error> {
    design_path(path, Search::Lyapunov)
}

/// Reads, validates and designs `path` with the certificate search `search`.
fn design_path(path: &Path, search: Search) -> Result<DesignReport, Error> {
    let mut opts = DesignOptions::default();
    opts.cert.search = match search {
        Search::Lyapunov => CertSearch::LyapunovFirst,
        Search::Sdp => CertSearch::Sdp,
    };
    design_with(&load_spec(path)?, &opts)
}

fn cmd_design(
    w: &mut dyn Write,
    spec: &Path,
    json: bool,
    out: Option<&Path>,
    allow_invalid: bool,
    search: Search,
) -> io::Result<u8> {
    // A bad destination is refused before the (possibly slow) design.
    if let Some(path) = out {
        if let Err(e) = check_destination(path, Some("--json without --out")) {
            return Ok(fail(&e));
        }
        if let Err(code) = refuse_clobber(&[("SPEC", spec)], &[("--out", path)]) {
            return Ok(code);
        }
    }
    let report = match design_path(spec, search) {
        Ok(r) => r,
        Err(e) => return Ok(fail(&e)),
    };
    let origin = spec.display().to_string();
    match out {
        Some(path) => {
            if !report.valid && !allow_invalid {
                crate::output::eprint(format_args!("{}", render_text(&report, &origin)));
                errln!(
                    "error: {}: not written: the gain set fails {} (use --allow-invalid to write it anyway)",
                    path.display(),
                    failed_names(&report)
                );
                return Ok(EXIT_CHECK_FAILED);
            }
            let mut doc = report.to_json();
            doc.push('\n');
            if let Err(e) = write_atomic(path, doc.as_bytes()) {
                return Ok(fail(&e));
            }
            if json {
                write!(w, "{doc}")?;
            } else {
                write!(w, "{}", render_text(&report, &origin))?;
                writeln!(w, "wrote {}", path.display())?;
            }
        }
        None if json => writeln!(w, "{}", report.to_json())?,
        None => write!(w, "{}", render_text(&report, &origin))?,
    }
    Ok(exit_for(&report))
}

fn cmd_check(w: &mut dyn Write, paths: &[PathBuf], search: Search) -> io::Result<u8> {
    let files = match ftofc_design_core::collect_inputs(paths) {
        Ok(f) => f,
        Err(e) => return Ok(fail(&e)),
    };
    if files.is_empty() {
        errln!("error: no *.toml specs or *.json documents found in the given paths");
        return Ok(EXIT_BAD_INPUT);
    }
    let mut code = 0;
    for f in &files {
        if ftofc_design_core::is_document(f) {
            code = code.max(crate::document::check_document(w, f)?);
            continue;
        }
        match design_path(f, search) {
            Ok(r) if r.valid => {
                writeln!(
                    w,
                    "ok      {}: {} ({} checks pass)",
                    f.display(),
                    echo_name(&r.name),
                    r.checks.len()
                )?;
                if let Some(warning) = ftofc_design_core::hint::noise_warning(&r) {
                    writeln!(w, "          warning: {warning}")?;
                }
            }
            Ok(r) => {
                writeln!(
                    w,
                    "INVALID {}: {}: failed {}",
                    f.display(),
                    echo_name(&r.name),
                    failed_names(&r)
                )?;
                for c in r.failed() {
                    writeln!(w, "          {}: {}", c.name, c.detail)?;
                    if let Some(h) = &c.hint {
                        writeln!(w, "          hint: {h}")?;
                    }
                }
                code = code.max(EXIT_CHECK_FAILED);
            }
            Err(e) => {
                writeln!(w, "ERROR   {e}")?;
                code = EXIT_BAD_INPUT;
            }
        }
    }
    Ok(code)
}
