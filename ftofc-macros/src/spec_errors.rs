//! The compile errors of `spec = "..."` (feature `spec`), one test per error: the message and
//! that it is spanned on the string literal. The ui tests (`tests/ui`, trybuild) cover the
//! attribute's other errors through rustc; these run the same `run` the macro runs, without a
//! second build of the design library in trybuild's own target directory.

use std::path::Path;

/// The error `#[ftofc(<attr>)] pub struct Loop;` gives, and whether its span is exactly the
/// attribute's only string literal (located in `attr` by its quotes).
fn error_of(attr: &str) -> (String, bool) {
    let tokens: proc_macro2::TokenStream = attr.parse().expect("attribute tokens");
    let item = quote::quote!(
        pub struct Loop;
    );
    let err = crate::run(tokens, item).expect_err("a compile error");
    let (open, close) = (attr.find('"').unwrap(), attr.rfind('"').unwrap());
    let span = err.span();
    let on_literal =
        span.start().line == 1 && span.start().column == open && span.end().column == close + 1;
    (err.to_string(), on_literal)
}

/// A committed spec's path relative to this crate's `CARGO_MANIFEST_DIR`, where `spec` paths
/// are resolved.
const SPECS: &str = "../specs";

#[test]
fn a_missing_file_is_named_with_the_lookup_rule() {
    let (msg, spanned) = error_of(&format!(r#"p = 2, spec = "{SPECS}/does-not-exist.toml""#));
    assert_eq!(msg, format!("spec file `{SPECS}/does-not-exist.toml` not found (paths are relative to CARGO_MANIFEST_DIR)"));
    assert!(spanned);
}

#[test]
fn a_design_that_fails_its_checks_is_refused_naming_them() {
    let (msg, spanned) = error_of(&format!(
        r#"p = 2, spec = "{SPECS}/paper/example1-printed.toml""#
    ));
    // The paper's printed gains L = (0.5, 25, 5) fail Remark 4 (docs/MATH.md): beta_o =
    // 3 e / ((1 + e) 5) = 0.4386 and max Re eig(A_o) = -0.1498.
    let want = format!(
        "design `{SPECS}/paper/example1-printed.toml` fails its checks, refusing to generate code: Remark 4: max Re eig(A_o) = -0.1498 is not left of -0.4386 (exact beta_o = k e/((1+e) T_o), k = 3); printed bound -0.3000 (k/(2 T_o)) fails; Remark 4 certificate: no certificate with I <= P <= 1e6 I (balanced coordinates) at beta_o = 0.4386: solver status PrimalInfeasible"
    );
    assert_eq!(msg, want);
    assert!(spanned);
}

#[test]
fn p_must_match_the_spec() {
    let (msg, spanned) = error_of(&format!(r#"p = 3, spec = "{SPECS}/example1.toml""#));
    assert_eq!(
        msg,
        format!("`p = 3` but spec `{SPECS}/example1.toml` has p = 2")
    );
    assert!(spanned);
}

/// Writes `text` to a fresh file and returns the directory (kept alive) and its path.
fn spec_file(text: &str) -> (tempfile::TempDir, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.toml");
    std::fs::write(&path, text).unwrap();
    let shown = path.display().to_string();
    assert!(Path::new(&shown).is_absolute());
    (dir, shown)
}

#[test]
fn an_invalid_spec_file_shows_the_parse_error() {
    let (_dir, path) = spec_file(
        "name = \"broken\"\np = 2\nm = 0\ndt = 1e-4\n\n[controller]\nT = 5.0\na = [1.0]\nk2 = 2.0\ntheta = 25.0\n",
    );
    let (msg, spanned) = error_of(&format!(r#"p = 2, spec = "{path}""#));
    let want = format!(
        "spec `{path}` is invalid: {path}: TOML parse error at line 1, column 1\n    |\n  1 | name = \"broken\"\n    | ^^^^^^^^^^^^^^^\n  missing field `observer`"
    );
    assert_eq!(msg, want);
    assert!(spanned);
}

#[test]
fn a_phi_whose_reciprocal_overflows_is_refused_by_the_spec_rule() {
    // phi = 1e-39: 1/phi = 1e39 would overflow f32; the spec rule (phi = 0 or >= 1e-12)
    // refuses it for f32 and f64 alike, so `new()` never falls back to an inert controller.
    let (_dir, path) = spec_file(
        "name = \"tiny-phi\"\np = 2\ndt = 1e-4\n\n[observer]\nT = 5.0\npoles = [-2.0, -3.0, -4.0]\n\n[controller]\nT = 5.0\na = [1.0]\nk2 = 2.0\ntheta = 25.0\nphi = 1e-39\n",
    );
    for float in ["f32", "f64"] {
        let (msg, spanned) = error_of(&format!(r#"p = 2, float = {float}, spec = "{path}""#));
        assert_eq!(msg, format!("spec `{path}` is invalid: {path}: controller.phi: must be 0 (sgn) or >= 1e-12 (the controller computes 1/phi, which must stay <= 1e12), got 1e-39"));
        assert!(spanned);
    }
}
