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
    parse_spec(&load_spec_text(path)?, &path.display().to_string())
}

/// Reads a spec file's text (what [`load_spec`] parses, as `tune` edits it): an unreadable file
/// is [`Error::Read`], one that is not UTF-8 an [`Error::Parse`] naming the first bad byte.
pub fn load_spec_text(path: &Path) -> Result<String> {
    let bytes = std::fs::read(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    String::from_utf8(bytes).map_err(|e| parse::utf8_error(&path.display().to_string(), &e))
}

/// The inputs of `check PATHS`: files as given, and each folder's entries whose name ends in
/// `.toml` or `.json`, sorted (subfolders are not searched). Such an entry that is not a
/// readable regular file once links are followed (a dangling or looping link, a folder, a FIFO)
/// is an [`Error::Read`] naming it, so that no spec of a folder is skipped silently (and a FIFO
/// is never opened, which could block).
pub fn collect_inputs(paths: &[std::path::PathBuf]) -> Result<Vec<std::path::PathBuf>> {
    let unreadable = |path: &Path, source| Error::Read {
        path: path.to_path_buf(),
        source,
    };
    let mut files = Vec::new();
    for p in paths {
        if !p.is_dir() {
            files.push(p.clone());
            continue;
        }
        let mut found = Vec::new();
        for entry in std::fs::read_dir(p).map_err(|e| unreadable(p, e))? {
            let f = entry.map_err(|e| unreadable(p, e))?.path();
            if f.extension().is_none_or(|x| x != "toml" && x != "json") {
                continue;
            }
            let meta = std::fs::metadata(&f).map_err(|e| unreadable(&f, e))?;
            if !meta.is_file() {
                let kind = if meta.is_dir() {
                    "a folder"
                } else {
                    "not a regular file"
                };
                return Err(unreadable(&f, std::io::Error::other(kind)));
            }
            found.push(f);
        }
        found.sort();
        files.extend(found);
    }
    Ok(files)
}

/// Whether an input of [`collect_inputs`] is a design document (`*.json`) rather than a spec.
pub fn is_document(path: &Path) -> bool {
    path.extension().is_some_and(|x| x == "json")
}
