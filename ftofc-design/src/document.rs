//! `check FILE.json`: one line for a design document, re-derived by
//! [`ftofc_design_core::recheck::recheck_document`].

use crate::exit::failed_names;
use ftofc_design_core::error::{EXIT_BAD_INPUT, EXIT_CHECK_FAILED};
use ftofc_design_core::recheck::recheck_document;
use ftofc_design_core::recheck::MAX_DOCUMENT_BYTES;
use ftofc_design_core::Error;
use std::io::{self, Read, Write};
use std::path::Path;

/// The text of the document at `path`, at most [`MAX_DOCUMENT_BYTES`] + 1 bytes read (a longer
/// file is refused by the reader without reading the rest).
pub(crate) fn read_bounded(path: &Path, shown: &str) -> Result<String, Error> {
    let parse = |message: String| Error::Parse {
        origin: shown.to_string(),
        message,
    };
    let file =
        std::fs::File::open(path).map_err(|e| parse(format!("cannot read the document: {e}")))?;
    let mut bytes = Vec::new();
    file.take(MAX_DOCUMENT_BYTES as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| parse(format!("cannot read the document: {e}")))?;
    String::from_utf8(bytes).map_err(|e| {
        parse(format!(
            "not UTF-8 text (first bad byte at offset {}); a design document is JSON text",
            e.utf8_error().valid_up_to()
        ))
    })
}

/// Re-derives the document at `path` and writes its line(s): `ok`, `INVALID` (a field that
/// disagrees, or a failing check; exit 1) or `ERROR` (unreadable or bad inputs; exit 2).
pub(crate) fn check_document(w: &mut dyn Write, path: &Path) -> io::Result<u8> {
    let shown = path.display().to_string();
    let outcome = read_bounded(path, &shown).and_then(|text| recheck_document(&text, &shown));
    let r = match outcome {
        Ok(r) => r,
        Err(e) => {
            writeln!(w, "ERROR   {e}")?;
            return Ok(EXIT_BAD_INPUT);
        }
    };
    let name = ftofc_design_core::error::echo_name(&r.name);
    let Some(d) = r.derived.as_ref().filter(|_| r.disagreement.is_none()) else {
        if let Some(dis) = &r.disagreement {
            writeln!(
                w,
                "INVALID {shown}: {name}: the document disagrees with its re-derivation at {dis}",
            )?;
        }
        for c in r.derived.iter().flat_map(|d| d.failed()) {
            writeln!(w, "          {}: {}", c.name, c.detail)?;
        }
        return Ok(EXIT_CHECK_FAILED);
    };
    if d.valid {
        writeln!(
            w,
            "ok      {shown}: {name} ({} checks pass; document re-derived, certificates re-verified)",
            d.checks.len()
        )?;
        return Ok(0);
    } else {
        writeln!(w, "INVALID {shown}: {name}: failed {}", failed_names(d))?;
    }
    for c in d.failed() {
        writeln!(w, "          {}: {}", c.name, c.detail)?;
    }
    Ok(EXIT_CHECK_FAILED)
}
