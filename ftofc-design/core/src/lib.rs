//! ftofc design core: spec, exact arithmetic, pole placement, stability checks, gains and
//! certificates, shared by the `ftofc-design` CLI and the `#[ftofc]` proc-macro.
//!
//! ```
//! let report = ftofc_design_core::design_str(ftofc_design_core::EXAMPLE1_SPEC, "example1.toml").unwrap();
//! assert!(report.valid);
//! assert_eq!(report.observer.l.len(), report.p + 1);
//! ```

pub mod certificate;
pub mod checks;
pub mod design;
pub mod discretize;
pub mod eig;
pub mod error;
pub mod gains;
pub mod int;
pub mod place;
pub mod poly;
pub mod profile;
pub mod rational;
pub mod report;
pub mod routh;
pub mod spec;

pub use checks::Check;
pub use design::{
    design, design_file, design_str, design_str_with, design_with, DesignOptions, DesignReport,
};
pub use error::{Error, Result};
pub use spec::{load_spec, parse_spec, Spec};

/// The embedded example spec (`specs/example1.toml`), designed when the CLI runs without
/// arguments.
pub const EXAMPLE1_SPEC: &str = include_str!("../../../specs/example1.toml");
