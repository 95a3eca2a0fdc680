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
//! `crate::place`).

mod keys;
mod parse;
mod raw;
pub(crate) mod setpoint;
pub mod tune;
pub(crate) mod types;
mod validate;

pub use ftofc_document::Profile;
pub use keys::keys;
pub use setpoint::{ObserverStart, ReferenceSpec};
pub use types::{
    ControllerSpec, DisturbanceSpec, GainSource, Integrator, NoiseSpec, Num, ObserverSpec,
    PlantDescriptor, PlantModel, PlantSpec, Pole, Spec, SweepSpec,
};

use crate::error::{Error, Result};
use std::path::Path;

/// Parses and validates a spec from TOML text. `origin` names it in messages.
///
/// A type error or a missing or unknown key names the dotted field it is in (`observer.T:
/// invalid type: string "five", expected f64`), followed by the parser's line excerpt.
///
/// ```
/// use ftofc_design_core::{parse_spec, Error, EXAMPLE1_SPEC};
///
/// let spec = parse_spec(EXAMPLE1_SPEC, "example1.toml")?;
/// assert_eq!(spec.origin, "example1.toml");
/// assert!(matches!(parse_spec("p = 1", "bad.toml"), Err(Error::Parse { .. })));
/// # Ok::<(), Error>(())
/// ```
pub fn parse_spec(text: &str, origin: &str) -> Result<Spec> {
    let raw = parse::raw_spec(text, origin)?;
    validate::spec(raw, origin)
}

/// Reads, parses and validates a spec file.
///
/// ```
/// use std::path::Path;
///
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../specs/example1.toml");
/// let spec = ftofc_design_core::load_spec(Path::new(path))?;
/// assert!(spec.p >= 1);
/// assert!(ftofc_design_core::load_spec(Path::new("no/such/spec.toml")).is_err());
/// # Ok::<(), ftofc_design_core::Error>(())
/// ```
pub fn load_spec(path: &Path) -> Result<Spec> {
    let bytes = std::fs::read(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let origin = path.display().to_string();
    let text = String::from_utf8(bytes).map_err(|e| parse::utf8_error(&origin, &e))?;
    parse_spec(&text, &origin)
}
