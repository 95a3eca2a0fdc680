//! ftofc design core (in progress).

pub mod certificate;
