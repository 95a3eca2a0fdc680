//! Runtime support for ftofc-generated code (placeholder).
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]

pub use ftofc_macros::ftofc;

#[cfg(feature = "std")]
pub mod sim;
