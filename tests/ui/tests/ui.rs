//! trybuild ui tests: one file per error of the `#[ftofc]` attribute under `tests/ui/`, each
//! with its `.stderr`. The macro is built without feature `spec` here, so trybuild's own
//! project (in its own target directory) does not rebuild the design library; the errors of
//! `spec = "..."` are tested against the same expansion in `ftofc-macros/src/spec_errors.rs`.

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
