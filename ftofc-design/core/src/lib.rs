//! ftofc design core (in progress).
