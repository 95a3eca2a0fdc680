//! trybuild ui tests of `#[ftofc]` live in this package's `tests/` folder.
