//! Cross-crate tests of ftofc live in this package's `tests/` folder.
