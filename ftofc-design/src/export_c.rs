//! `export-c SPEC_OR_DOCUMENT --prefix NAME --float f32|f64 --out DIR`: the C99 controller
//! ([`ftofc_cgen`]) of a design that passes every check, as `DIR/NAME.h` and `DIR/NAME.c`.
//!
//! A spec is designed (every check, certificates included); a design document is verified
//! first exactly as `check FILE.json` does ([`recheck_document`]: re-derived, certificates
//! re-verified, digest compared) and then exported from its own numbers. Any failure writes
//! nothing: exit 1 for a design that fails a check or a document that disagrees with its
//! re-derivation, 2 for unreadable input, a bad prefix or destination.

use crate::exit::{fail, failed_names};
use crate::output::{check_destination, check_output_dir, errln, write_atomic};
use ftofc_cgen::{CFiles, CFloat, ExportError};
use ftofc_design_core::error::EXIT_CHECK_FAILED;
use ftofc_design_core::recheck::recheck_document;
use ftofc_design_core::report::render_text;
use ftofc_design_core::Error;
use std::io::{self, Write};
use std::path::Path;

/// The arguments of `export-c`.
pub(crate) struct ExportArgs<'a> {
    /// The spec (`*.toml`) or design document (`*.json`).
    pub input: &'a Path,
    /// The prefix of every exported name (`NAME_t`, `NAME_step`, ...).
    pub prefix: &'a str,
    /// `f32` or `f64`.
    pub float: CFloat,
    /// The output folder (created if missing).
    pub out: &'a Path,
}

/// Runs `export-c`; `Err` only when writing to `w` failed.
pub(crate) fn cmd_export_c(w: &mut dyn Write, args: &ExportArgs<'_>) -> io::Result<u8> {
    let refuse = |e: ExportError| {
        errln!("error: {}: {e}", args.input.display());
        Ok(e.exit_code())
    };
    if let Err(e) = ftofc_cgen::check_prefix(args.prefix) {
        return refuse(e);
    }
    // Destinations before the (possibly slow) design.
    let paths = [
        args.out.join(format!("{}.h", args.prefix)),
        args.out.join(format!("{}.c", args.prefix)),
    ];
    if let Err(e) = check_output_dir(args.out) {
        return Ok(fail(&e));
    }
    if args.out.is_dir() {
        for p in &paths {
            if let Err(e) = check_destination(p, None) {
                return Ok(fail(&e));
            }
        }
    }
    let files = match verified_export(args) {
        Ok(Ok(files)) => files,
        Ok(Err(e)) => return refuse(e),
        Err(code) => return Ok(code),
    };
    if let Err(e) = std::fs::create_dir_all(args.out) {
        return Ok(fail(&Error::Write {
            path: args.out.to_path_buf(),
            source: e,
        }));
    }
    for (path, text) in paths.iter().zip([&files.header, &files.source]) {
        if let Err(e) = write_atomic(path, text.as_bytes()) {
            return Ok(fail(&e));
        }
    }
    let shown: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    writeln!(w, "wrote {} ({})", shown.join(", "), args.float.c_type())?;
    Ok(0)
}

/// The C of a verified design: `Err(code)` when it was refused (the reason printed).
fn verified_export(args: &ExportArgs<'_>) -> Result<Result<CFiles, ExportError>, u8> {
    let origin = args.input.display().to_string();
    if ftofc_design_core::is_document(args.input) {
        let text = crate::document::read_bounded(args.input, &origin).map_err(|e| fail(&e))?;
        let r = recheck_document(&text, &origin).map_err(|e| fail(&e))?;
        let derived = match (&r.disagreement, &r.derived) {
            (None, Some(d)) => d,
            (dis, _) => {
                let at = dis.as_ref().map_or("digest".to_string(), |d| d.to_string());
                errln!(
                    "error: {origin}: not exported: the document disagrees with its re-derivation at {at}"
                );
                return Err(EXIT_CHECK_FAILED);
            }
        };
        if !derived.valid {
            errln!(
                "error: {origin}: not exported: the design fails {}",
                failed_names(derived)
            );
            return Err(EXIT_CHECK_FAILED);
        }
        return Ok(ftofc_cgen::export_document(&text, args.float, args.prefix));
    }
    let report = crate::cli::design_spec(args.input).map_err(|e| fail(&e))?;
    if !report.valid {
        crate::output::eprint(format_args!("{}", render_text(&report, &origin)));
        errln!(
            "error: {origin}: not exported: the gain set fails {}",
            failed_names(&report)
        );
        return Err(EXIT_CHECK_FAILED);
    }
    Ok(ftofc_cgen::export(&report, args.float, args.prefix))
}

/// `--float`: `f32` or `f64`.
pub(crate) fn parse_float(s: &str) -> Result<CFloat, String> {
    match s {
        "f32" => Ok(CFloat::F32),
        "f64" => Ok(CFloat::F64),
        _ => Err(format!("`{s}`: expected f32 or f64")),
    }
}
