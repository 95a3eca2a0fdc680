//! The `merge` subcommand: the CSV files of a sharded sweep (`sweep --shard K/M --csv`) back
//! into the unsharded sweep's CSV and summary ([`ftofc_sim::shard::merge`]).

use crate::exit::fail;
use crate::output::{check_destination, errln, refuse_clobber, write_atomic};
use ftofc_design_core::error::EXIT_CHECK_FAILED;
use ftofc_design_core::Error;
use ftofc_sim::sweep::summary;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Merges `parts` into `out`, printing the summary to `w`; returns the exit code: 0, 1 when a
/// merged run diverged (as `sweep`), 2 for an unreadable or inconsistent part or an unwritable
/// `out`. `Err` only when writing to `w` failed.
pub(crate) fn cmd_merge(w: &mut dyn Write, parts: &[PathBuf], out: &Path) -> io::Result<u8> {
    if let Err(e) = check_destination(out, None) {
        return Ok(fail(&e));
    }
    let inputs: Vec<(&str, &Path)> = parts.iter().map(|p| ("PARTS", p.as_path())).collect();
    if let Err(code) = refuse_clobber(&inputs, &[("--out", out)]) {
        return Ok(code);
    }
    let mut texts = Vec::with_capacity(parts.len());
    for p in parts {
        match std::fs::read_to_string(p) {
            Ok(t) => texts.push((p.display().to_string(), t)),
            Err(source) => {
                return Ok(fail(&Error::Parse {
                    origin: p.display().to_string(),
                    message: format!("cannot read shard CSV: {source}"),
                }))
            }
        }
    }
    let merged = match ftofc_sim::shard::merge(&texts) {
        Ok(m) => m,
        Err(e) => return Ok(fail(&e)),
    };
    if let Err(e) = write_atomic(out, merged.csv.as_bytes()) {
        return Ok(fail(&e));
    }
    writeln!(w, "merge of {} files", parts.len())?;
    write!(w, "{}", summary(&merged.runs))?;
    writeln!(w, "wrote {}", out.display())?;
    let diverged = merged.runs.iter().filter(|r| r.metrics.is_none()).count();
    if diverged > 0 {
        errln!(
            "error: {diverged} of {} runs diverged (exit {EXIT_CHECK_FAILED})",
            merged.runs.len()
        );
        return Ok(EXIT_CHECK_FAILED);
    }
    Ok(0)
}
