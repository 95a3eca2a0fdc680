//! `ftofc-design reproduce`: the paper's Examples 1-3 run with the generated controller and the
//! baselines in one harness, written as `report.md` plus SVG figures.
//!
//! Output is deterministic (embedded specs, fixed seeds, no timestamps, plotters' SVG backend
//! with its built-in text metrics), so the committed `docs/reproduction/` can be regenerated
//! byte for byte and a test checks that.
//!
//! The prose is the Markdown template `report.md` (loaded with `include_str!`), whose
//! `{name}` placeholders [`fill`] replaces with the values the experiments set; the figures are
//! drawn by `plot`, the tables by `tables`, and each experiment is one function of
//! `experiments`.

mod experiments;
mod fig12;
mod output;
mod plot;
mod tables;

use experiments::Ex1;
use ftofc_design_core::{parse_spec, Error, Spec};
use output::Report;
pub use output::{fill, OutputFile, OUTPUTS};

/// The report's prose, with `{name}` placeholders.
const TEMPLATE: &str = include_str!("report.md");

const EX1: (&str, &str) = (
    "specs/example1.toml",
    include_str!("../../../../specs/example1.toml"),
);
const EX1_PRINTED: (&str, &str) = (
    "specs/paper/example1-printed.toml",
    include_str!("../../../../specs/paper/example1-printed.toml"),
);
const EX1_UNBOUNDED: (&str, &str) = (
    "specs/paper/example1-unbounded.toml",
    include_str!("../../../../specs/paper/example1-unbounded.toml"),
);
const EX1_FIXED: (&str, &str) = (
    "specs/paper/example1-fixed.toml",
    include_str!("../../../../specs/paper/example1-fixed.toml"),
);
const EX2: (&str, &str) = (
    "specs/example2.toml",
    include_str!("../../../../specs/example2.toml"),
);
const EX3: (&str, &str) = (
    "specs/example3.toml",
    include_str!("../../../../specs/example3.toml"),
);

fn load(s: (&str, &str)) -> Result<Spec, Error> {
    parse_spec(s.1, s.0)
}

/// The figures and `report.md` ([`OUTPUTS`], in that order), in memory; the caller writes them.
pub fn reproduce() -> Result<Vec<OutputFile>, Error> {
    let mut r = Report::default();
    let ex1 = Ex1::new(load(EX1)?, load(EX1_PRINTED)?)?;
    experiments::open_loop_observer(&mut r, &ex1)?;
    let r1 = experiments::closed_loop(&mut r, &ex1)?;
    experiments::integrator(&mut r, &ex1, &r1)?;
    experiments::steady_state(&mut r, &ex1)?;
    experiments::convergence_claim(&mut r, &ex1, &r1);
    experiments::initial_conditions(&mut r, &ex1, &r1)?;
    experiments::noise(&mut r, &ex1)?;
    experiments::example2(&mut r, &load(EX2)?)?;
    experiments::example3(&mut r, &load(EX3)?)?;
    let (sat, unb, fix) = (load(EX1)?, load(EX1_UNBOUNDED)?, load(EX1_FIXED)?);
    fig12::profiles(
        &mut r,
        [("saturated", &sat), ("unbounded", &unb), ("fixed", &fix)],
    )?;
    let md = fill(TEMPLATE, &r.values)?;
    r.files.push(("report.md", md.into_bytes()));
    Ok(r.files)
}
