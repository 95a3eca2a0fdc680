//! `check FILE.json`: one line for a design document, re-derived by
//! [`ftofc_design_core::recheck::recheck_document`].

use crate::exit::failed_names;
use ftofc_design_core::error::{EXIT_BAD_INPUT, EXIT_CHECK_FAILED};
use ftofc_design_core::recheck::recheck_document;
use ftofc_design_core::Error;
use std::io::{self, Write};
use std::path::Path;

/// Re-derives the document at `path` and writes its line(s): `ok`, `INVALID` (a field that
/// disagrees, or a failing check; exit 1) or `ERROR` (unreadable or bad inputs; exit 2).
pub(crate) fn check_document(w: &mut dyn Write, path: &Path) -> io::Result<u8> {
    let shown = path.display().to_string();
    let outcome = std::fs::read_to_string(path)
        .map_err(|source| Error::Read {
            path: path.to_path_buf(),
            source,
        })
        .and_then(|text| recheck_document(&text, &shown));
    let r = match outcome {
        Ok(r) => r,
        Err(e) => {
            writeln!(w, "ERROR   {e}")?;
            return Ok(EXIT_BAD_INPUT);
        }
    };
    let d = &r.derived;
    if let Some(dis) = &r.disagreement {
        writeln!(
            w,
            "INVALID {shown}: {}: the document disagrees with its re-derivation at {dis}",
            d.name
        )?;
    } else if d.valid {
        writeln!(
            w,
            "ok      {shown}: {} ({} checks pass; document re-derived, certificates re-verified)",
            d.name,
            d.checks.len()
        )?;
        return Ok(0);
    } else {
        writeln!(w, "INVALID {shown}: {}: failed {}", d.name, failed_names(d))?;
    }
    for c in d.failed() {
        writeln!(w, "          {}: {}", c.name, c.detail)?;
    }
    Ok(EXIT_CHECK_FAILED)
}
