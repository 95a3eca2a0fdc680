//! The design document: what `ftofc-design design --json` writes and what the firmware side
//! (`ftofc_runtime::Design::from_json`, the `#[ftofc(spec = "...")]` macro) reads, as one set
//! of serde types (`docs/DESIGN-JSON.md` describes the JSON).
//!
//! The design core fills these types and serializes them; the readers deserialize the same
//! types, so a renamed or retyped field is a compile error on both sides, not a silent drift.
//! `no_std` (with `alloc`); feature `json` adds [`DesignReport::to_json`] and the content
//! digest ([`digest`], [`canonical`]: SHA-256 over the canonical form, `docs/DESIGN-JSON.md`).
//!
//! Reading is lenient where the runtime has always been: unknown keys are ignored, and only
//! what the generated code runs on is required (`p`, `m`, `dt`, `valid`, `observer.T`,
//! `observer.L`, `observer.gain_polynomials`, `controller.T`, `controller.a`, `controller.k2`,
//! `controller.theta`); `observer.w`, `controller.w` and `controller.b0` default to 1,
//! `controller.phi` to 0 (also when `null`), everything else to empty or zero.
//!
//! ```
//! use ftofc_document::DesignReport;
//! let json = r#"{"p": 1, "m": 0, "dt": 0.001, "valid": true,
//!   "observer": {"T": 1.0, "L": [3.0, 2.0], "gain_polynomials": [[7.0, -2.0], [12.0, -8.0, 1.5]]},
//!   "controller": {"T": 1.0, "a": [], "k2": 1.0, "theta": 0.5, "phi": null}}"#;
//! let doc: DesignReport = serde_json::from_str(json).unwrap();
//! assert_eq!((doc.observer.w, doc.controller.b0, doc.controller.phi), (1.0, 1.0, 0.0));
//! assert!(doc.certificates.is_none() && doc.failed().is_empty());
//! ```
#![no_std]

extern crate alloc;

mod certificates;
#[cfg(feature = "json")]
mod digest;
mod fields;
mod profile;
mod report;
#[cfg(feature = "json")]
mod strict;

pub use certificates::{
    CertificatesReport, ControllerCertificate, ObserverCertificate, Roundoff, SampledCertificate,
    SampledTheta, SaturatedPhase, SolverOutcome, ThetaBound,
};
#[cfg(feature = "json")]
pub use digest::{canonical, digest, sha256, DIGEST_KEY};
pub use fields::{field, Kind, FIELDS};
pub use profile::Profile;
pub use report::{
    Check, ControllerReport, DesignReport, DiscretizationReport, Eigenvalue, ObserverReport,
};
#[cfg(feature = "json")]
pub use strict::{read_value, JsonError, MAX_DOCUMENT_BYTES};

/// Defaults for optional numbers that may also be written as `null`.
mod nullable {
    use serde::{Deserialize, Deserializer};

    /// The default of a weight or gain that is absent: 1.
    pub(crate) fn one() -> f64 {
        1.0
    }

    /// `null` reads as 1 (as an absent field does, see [`one`]).
    pub(crate) fn or_one<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(1.0))
    }

    /// `null` reads as 0 (as an absent field does).
    pub(crate) fn or_zero<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(0.0))
    }
}
