//! The `ftofc-design` command line: a thin layer over [`ftofc_design_core`] (design, checks) and
//! [`ftofc_sim`] (simulation, sweeps, reproduction): argument parsing, output writing and exit
//! codes.
//!
//! Exit codes are the same for every subcommand: 0 = every spec valid, 1 = a check failed,
//! 2 = a spec (or an argument) could not be read, parsed or validated.

pub mod cli;
mod document;
mod exit;
mod export_c;
mod float32;
mod merge;
pub mod output;
mod progress;
mod simulation;
mod tune;

pub use cli::run;
