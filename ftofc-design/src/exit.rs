//! Exit codes: what a failed command prints on stderr and which code it returns.

use crate::output::errln;
use ftofc_design_core::error::EXIT_CHECK_FAILED;
use ftofc_design_core::report::render_text;
use ftofc_design_core::{DesignReport, Error};

/// Prints `error: {e}` on stderr; returns `e`'s exit code.
pub(crate) fn fail(e: &Error) -> u8 {
    errln!("error: {e}");
    e.exit_code()
}

/// 0 for a valid design, [`EXIT_CHECK_FAILED`] otherwise.
pub(crate) fn exit_for(r: &DesignReport) -> u8 {
    if r.valid {
        0
    } else {
        EXIT_CHECK_FAILED
    }
}

/// The names of the failed checks, comma separated.
pub(crate) fn failed_names(r: &DesignReport) -> String {
    let names: Vec<&str> = r.failed().iter().map(|c| c.name.as_str()).collect();
    names.join(", ")
}

/// Refuses (exit 1) a design that failed a check unless `allow_invalid`; prints a note otherwise.
pub(crate) fn gate_invalid(r: &DesignReport, origin: &str, allow_invalid: bool) -> Result<(), u8> {
    if r.valid {
        return Ok(());
    }
    if allow_invalid {
        errln!(
            "warning: {origin}: running gains that fail {} (--allow-invalid)",
            failed_names(r)
        );
        Ok(())
    } else {
        crate::output::eprint(format_args!("{}", render_text(r, origin)));
        errln!("error: {origin}: not simulated: the gain set fails {} (use --allow-invalid to run it anyway)", failed_names(r));
        Err(EXIT_CHECK_FAILED)
    }
}
