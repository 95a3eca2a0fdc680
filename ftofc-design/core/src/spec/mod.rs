//! The TOML spec format: parsing (serde, unknown keys rejected) and validation into a typed
//! [`Spec`] whose every number carries its exact rational value.
//!
//! Each rule broken gives an [`Error::Invalid`] that names the field (`observer.poles[1]`) and
//! the rule. Stability of gains given as coefficients is not a parse rule: it is a check, so a
//! user can still see the report of an unstable gain set.
//!
//! Layers, lowest first: `types` (the public types and limits, which pole placement also
//! reads), `raw` (the serde mirror of the file), `parse` (TOML to the mirror, error messages),
//! `validate` (one module per table, and the placed gains' range through
//! [`crate::place`]).

mod parse;
mod raw;
pub(crate) mod types;
mod validate;

pub use types::{
    ControllerSpec, DisturbanceSpec, GainSource, Integrator, NoiseSpec, Num, ObserverSpec,
    PlantDescriptor, PlantModel, PlantSpec, Pole, Spec, SweepSpec, MAX_GAIN, MAX_M, MAX_POLE,
    MAX_STEPS, MAX_TIME, MIN_PHI,
};

use crate::error::{Error, Result};
use std::path::Path;

/// Parses and validates a spec from TOML text. `origin` names it in messages.
///
/// A type error or a missing or unknown key names the dotted field it is in (`observer.T:
/// invalid type: string "five", expected f64`), followed by the parser's line excerpt.
pub fn parse_spec(text: &str, origin: &str) -> Result<Spec> {
    let raw = parse::raw_spec(text, origin)?;
    validate::spec(raw, origin)
}

/// Reads, parses and validates a spec file.
pub fn load_spec(path: &Path) -> Result<Spec> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_spec(&text, &path.display().to_string())
}
