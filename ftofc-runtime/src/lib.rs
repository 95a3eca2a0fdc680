#![doc = include_str!("../README.md")]
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]

mod design;
mod error;
#[cfg(feature = "std")]
mod json;

#[doc(hidden)]
#[path = "private.rs"]
pub mod __private;

pub use design::{Design, DesignParts, MAX_COEFFS, MAX_N, MAX_P};
pub use error::DesignError;

/// Generates the observer/controller for relative degree `p` on a unit struct.
///
/// Keys: `p = N` (`1..=8`, required), `float = f32 | f64` (default `f64`),
/// `spec = "path.toml"` (design and verify at compile time, relative to the using crate's
/// `CARGO_MANIFEST_DIR`; `new()` then takes no argument). See the crate documentation.
pub use ftofc_macros::ftofc;

#[cfg(feature = "std")]
pub mod sim;
