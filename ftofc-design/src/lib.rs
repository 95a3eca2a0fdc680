//! The `ftofc-design` command line: a thin layer over [`ftofc_design_core`].
//!
//! Exit codes are the same for every subcommand: 0 = every spec valid, 1 = a check failed,
//! 2 = a spec (or an argument) could not be read, parsed or validated.

pub mod cli;
pub mod generated;
pub mod output;
pub mod reproduce;
pub mod simulate;
pub mod sweep;

pub use cli::run;
