//! ftofc design core: spec, exact arithmetic, pole placement, stability checks, gains and
//! certificates, shared by the `ftofc-design` CLI and the `#[ftofc]` proc-macro.
//!
//! ```
//! let report = ftofc_design_core::design_str(ftofc_design_core::EXAMPLE1_SPEC, "example1.toml").unwrap();
//! assert!(report.valid);
//! assert_eq!(report.observer.l.len(), report.p + 1);
//! ```

//! # Public API
//!
//! - The design entry points [`design`], [`design_with`], [`design_str`], [`design_str_with`],
//!   [`design_file`] and their options [`DesignOptions`]; the result [`DesignReport`] (the
//!   JSON document of `ftofc-design design --json`) and [`report::render_text`].
//! - The spec: [`parse_spec`], [`load_spec`], [`load_spec_text`], [`Spec`] and its table types
//!   in [`spec`]; the inputs of `check` ([`collect_inputs`], [`is_document`]).
//! - Errors: [`Error`], [`Result`] and the CLI exit codes in [`error`].
//! - The certificate search options [`certificate::CertOptions`], [`certificate::CertSearch`].
//! - [`dense_gains`]: the observer gains at a time `t`, in floating point.
//! - [`linear`]: the constant-gain observer and the loop's linear part as state-space matrices.
//! - [`band_bounds`] ([`BandBounds`]): the discrete sliding bands of `sigma` and `sigmah` under
//!   the sampled switching law (docs/MATH.md section 12), from a design document; [`band`] has
//!   the lemma behind them.
//!
//! # Cargo features
//!
//! - `internals`: makes the computational modules public (exact arithmetic, polynomials,
//!   eigenvalues, pole placement, gain derivation, the certificate searches). Not a stable API;
//!   for profiling and tests (core's own tests, benches and examples enable it).

/// Declares modules that are public with the `internals` feature and private without it.
macro_rules! internal_mods {
    ($($(#[$attr:meta])* $name:ident;)*) => {
        $(
            $(#[$attr])*
            #[cfg(feature = "internals")]
            pub mod $name;
            #[cfg(not(feature = "internals"))]
            mod $name;
        )*
    };
}

pub mod band;
pub mod certificate;
mod design;
pub mod error;
pub mod hint;
pub mod linear;
pub mod recheck;
pub mod report;
pub mod spec;

internal_mods! {
    checks;
    discretize;
    eig;
    gains;
    poly;
    rational;
}

mod assumptions;
mod int;
mod place;
mod profile;
pub mod roundoff;
mod routh;
mod sampled_controller;
mod theta_check;

pub use band::{band_bounds, sliding_band_bound, BandBounds};
pub use checks::Check;
pub use design::{
    design, design_file, design_str, design_str_with, design_with, DesignOptions, DesignReport,
};
pub use error::{Error, Result};
pub use gains::dense_gains;
pub use roundoff::roundoff_bound;
pub use spec::{collect_inputs, is_document, load_spec, load_spec_text, parse_spec, Profile, Spec};

/// The embedded example spec (`specs/example1.toml`), designed when the CLI runs without
/// arguments.
pub const EXAMPLE1_SPEC: &str = include_str!("../../../specs/example1.toml");
