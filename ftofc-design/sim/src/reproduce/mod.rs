//! `ftofc-design reproduce`: the paper's Examples 1-3 run with the generated controller and the
//! baselines in one harness, written as `report.md` plus SVG figures.
//!
//! Output is deterministic (embedded specs, fixed seeds, no timestamps, plotters' SVG backend
//! with its built-in text metrics), so the committed `docs/reproduction/` can be regenerated
//! byte for byte and a test checks that.

//! The prose is the Markdown template `report.md` (loaded with `include_str!`), whose
//! `{name}` placeholders [`fill`] replaces with the values the experiments set; the figures are
//! drawn by `plot`, the tables by `tables`, and each experiment is one function of
//! `experiments`.

mod experiments;
mod plot;
mod tables;

use experiments::Ex1;
use ftofc_design_core::spec::NoiseSpec;
use ftofc_design_core::{parse_spec, Error, Spec};
use plot::Panel;
use std::fmt::Display;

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
const EX2: (&str, &str) = (
    "specs/example2.toml",
    include_str!("../../../../specs/example2.toml"),
);
const EX3: (&str, &str) = (
    "specs/example3.toml",
    include_str!("../../../../specs/example3.toml"),
);

/// Rows recorded per run (every `N / ROWS` steps) for the figures.
const ROWS: usize = 1000;
/// Measurement noise of Section 6.1 (the paper does not state its power): variance
/// `power / sample_time = 1e-6`, i.e. a standard deviation of 1e-3 on `y`.
const NOISE: NoiseSpec = NoiseSpec {
    power: 1e-9,
    sample_time: 1e-3,
    seed: 2024,
};

fn load(s: (&str, &str)) -> Result<Spec, Error> {
    parse_spec(s.1, s.0)
}

/// The files `reproduce` writes into its output folder, in the order it writes them.
pub const OUTPUTS: [&str; 12] = [
    "fig01-ex1-open-loop-observer.svg",
    "fig02-ex1-states.svg",
    "fig03-ex1-control.svg",
    "fig04-ex1-errors.svg",
    "fig05-ex1-initial-conditions.svg",
    "fig06-ex1-noise-states.svg",
    "fig07-ex1-noise-control.svg",
    "fig08-ex2-tracking.svg",
    "fig09-ex2-torque.svg",
    "fig10-ex3-states.svg",
    "fig11-ex3-zero-dynamics.svg",
    "report.md",
];

/// One output file of [`reproduce`]: its name (one of [`OUTPUTS`]) and its contents.
pub type OutputFile = (&'static str, Vec<u8>);

/// What the experiments produce: the figures (in order) and the template's values.
struct Report {
    files: Vec<OutputFile>,
    values: Vec<(&'static str, String)>,
}

impl Report {
    /// Draws the figure `name` (one of [`OUTPUTS`]).
    fn figure(&mut self, name: &'static str, title: &str, panels: Vec<Panel>) -> Result<(), Error> {
        if !OUTPUTS.contains(&name) {
            return Err(internal(format!("figure {name} missing from OUTPUTS")));
        }
        let svg = plot::figure(name, title, &panels)?;
        self.files.push((name, svg.into_bytes()));
        Ok(())
    }

    /// Sets the template placeholder `{key}` to `value` (its `Display`).
    fn set(&mut self, key: &'static str, value: impl Display) {
        self.values.push((key, value.to_string()));
    }
}

fn internal(what: String) -> Error {
    Error::Numeric {
        origin: "reproduce".into(),
        what: format!("internal error: {what}"),
    }
}

/// `template` with every `{name}` replaced by its value in `values`; an unknown or unset name,
/// or a value never used, is an error (the template and the experiments must agree).
pub fn fill(template: &str, values: &[(&str, String)]) -> Result<String, Error> {
    let mut out = String::with_capacity(template.len() + 4096);
    let mut used = vec![false; values.len()];
    let mut rest = template;
    while let Some(open) = rest.find('{') {
        out.push_str(&rest[..open]);
        let after = &rest[open + 1..];
        let close = after
            .find('}')
            .ok_or_else(|| internal("unclosed `{` in the report template".into()))?;
        let key = &after[..close];
        let i = values
            .iter()
            .position(|(k, _)| *k == key)
            .ok_or_else(|| internal(format!("report template placeholder {{{key}}} not set")))?;
        used[i] = true;
        out.push_str(&values[i].1);
        rest = &after[close + 1..];
    }
    out.push_str(rest);
    if let Some(i) = used.iter().position(|u| !u) {
        return Err(internal(format!(
            "value {} not used by the report template",
            values[i].0
        )));
    }
    Ok(out)
}

/// The figures and `report.md` ([`OUTPUTS`], in that order), in memory; the caller writes them.
pub fn reproduce() -> Result<Vec<OutputFile>, Error> {
    let mut r = Report {
        files: Vec::new(),
        values: Vec::new(),
    };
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
    let md = fill(TEMPLATE, &r.values)?;
    r.files.push(("report.md", md.into_bytes()));
    Ok(r.files)
}

#[cfg(test)]
mod tests {
    use super::fill;

    #[test]
    fn fill_replaces_placeholders_and_refuses_mismatches() {
        let v = [("a", "1".to_string()), ("b", "x y".to_string())];
        assert_eq!(fill("{a} and {b}, {a}.", &v).unwrap(), "1 and x y, 1.");
        assert!(fill("{a} {c}", &v).is_err());
        assert!(fill("{a}", &v).is_err());
        assert!(fill("{a", &v).is_err());
    }
}
