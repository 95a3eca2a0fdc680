//! What the reproduction produces: the output files, the experiments' [`Report`] (figures and
//! template values) and the template substitution [`fill`].

use super::plot::{self, Panel};
use ftofc_design_core::Error;
use std::fmt::Display;

/// The files `reproduce` writes into its output folder, in the order it writes them.
pub const OUTPUTS: [&str; 14] = [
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
    "fig12-ex1-profiles-states.svg",
    "fig13-ex1-profiles-control.svg",
    "report.md",
];

/// One output file of [`reproduce`]: its name (one of [`OUTPUTS`]) and its contents.
pub type OutputFile = (&'static str, Vec<u8>);

/// What the experiments produce: the figures (in order) and the template's values.
#[derive(Default)]
pub(super) struct Report {
    pub(super) files: Vec<OutputFile>,
    pub(super) values: Vec<(&'static str, String)>,
}

impl Report {
    /// Draws the figure `name` (one of [`OUTPUTS`]).
    pub(super) fn figure(
        &mut self,
        name: &'static str,
        title: &str,
        panels: Vec<Panel>,
    ) -> Result<(), Error> {
        if !OUTPUTS.contains(&name) {
            return Err(internal(format!("figure {name} missing from OUTPUTS")));
        }
        let svg = plot::figure(name, title, &panels)?;
        self.files.push((name, svg.into_bytes()));
        Ok(())
    }

    /// Sets the template placeholder `{key}` to `value` (its `Display`).
    pub(super) fn set(&mut self, key: &'static str, value: impl Display) {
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
