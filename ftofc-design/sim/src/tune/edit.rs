//! The candidate specs: the input file with the varied values written in by `toml_edit`, which
//! keeps the file's layout, comments and every other table (`[tune]` included). A candidate is
//! this text, parsed as `check` parses `BEST.toml`, so the two cannot differ.

use ftofc_design_core::spec::tune::TuneVar;
use ftofc_design_core::Error;
use toml_edit::{DocumentMut, Item, Value};

/// The parsed input, ready to take values.
#[derive(Clone, Debug)]
pub(super) struct Template {
    doc: DocumentMut,
}

impl Template {
    /// Parses `text` (already accepted by the spec parser, so it is valid TOML).
    pub(super) fn new(text: &str, origin: &str) -> Result<Self, Error> {
        let doc = text.parse::<DocumentMut>().map_err(|e| Error::Parse {
            origin: origin.to_string(),
            message: e.to_string(),
        })?;
        Ok(Self { doc })
    }

    /// The spec text with `values[i]` written for `vars[i]`; a value that replaces other keys
    /// (a bandwidth replaces `L`, `a` and `poles`) removes them.
    pub(super) fn with(&self, vars: &[TuneVar], values: &[f64]) -> String {
        let mut doc = self.doc.clone();
        for (v, &x) in vars.iter().zip(values) {
            let (table, key) = v.param.key();
            let Some(t) = doc.get_mut(table).and_then(Item::as_table_like_mut) else {
                continue; // the spec parser requires both tables
            };
            for old in v.param.replaces() {
                t.remove(old);
            }
            match t.get_mut(key).and_then(Item::as_value_mut) {
                Some(old) => {
                    let decor = old.decor().clone();
                    *old = Value::from(x);
                    *old.decor_mut() = decor;
                }
                None => {
                    t.insert(key, Item::Value(Value::from(x)));
                }
            }
        }
        doc.to_string()
    }
}

/// `x` rounded to 6 significant digits (the values a person reads in `BEST.toml`).
pub(super) fn round6(x: f64) -> f64 {
    format!("{x:.5e}").parse().unwrap_or(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftofc_design_core::spec::tune::TuneParam;

    #[test]
    fn writes_values_keeping_comments_and_replacing_gains() {
        let text = "[observer]\nT = 1.0 # time\nL = [1.0, 2.0]\n[controller]\ntheta = 3.0\n[tune]\nvary = {}\n";
        let t = Template::new(text, "t").unwrap();
        let vars = [
            TuneVar {
                param: TuneParam::ObserverBandwidth,
                lo: 1.0,
                hi: 2.0,
            },
            TuneVar {
                param: TuneParam::ObserverT,
                lo: 1.0,
                hi: 2.0,
            },
            TuneVar {
                param: TuneParam::Theta,
                lo: 1.0,
                hi: 9.0,
            },
        ];
        let out = t.with(&vars, &[12.5, 0.25, 7.0]);
        assert!(out.contains("T = 0.25 # time"), "{out}");
        assert!(!out.contains("L ="), "{out}");
        assert!(out.contains("bandwidth = 12.5"), "{out}");
        assert!(out.contains("theta = 7.0"), "{out}");
        assert!(out.contains("[tune]"), "{out}");
        assert_eq!(round6(1.23456789), 1.23457);
    }
}
