//! ftofc-design CLI library.
