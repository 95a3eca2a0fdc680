//! `ftofc-design`: design, verify and export FT-OFC gain sets. See `ftofc-design --help`.

use std::process::ExitCode;

fn main() -> ExitCode {
    ExitCode::from(ftofc_design::run(std::env::args_os()))
}
