//! ftofc design core: spec, exact arithmetic, pole placement, stability checks, gains and
//! certificates, shared by the `ftofc-design` CLI and the `#[ftofc]` proc-macro.

pub mod certificate;
pub mod eig;
pub mod gains;
pub mod poly;
pub mod profile;
pub mod rational;
pub mod routh;
