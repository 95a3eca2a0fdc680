//! `spec = "..."`: run the design library at compile time and turn its report into constants.
//!
//! The report is the design document itself (`ftofc_document::DesignReport`, the serde types
//! of `docs/DESIGN-JSON.md` that the runtime's `Design::from_json` also reads), so the macro
//! reads the same typed fields as every other consumer of the document.

use crate::attr::FloatTy;
use crate::converted::{A_FIELD, L_FIELD, POLYS_FIELD, SCALARS};
use crate::valid::Embedded;
use ftofc_design_core::DesignReport;
use std::path::PathBuf;

fn err(lit: &syn::LitStr, msg: impl std::fmt::Display) -> syn::Error {
    syn::Error::new_spanned(lit, msg)
}

/// Designs `lit` (relative to the using crate's `CARGO_MANIFEST_DIR`) and checks it.
pub fn load(lit: &syn::LitStr, p: usize, float: FloatTy) -> syn::Result<Embedded> {
    let shown = lit.value();
    let base = std::env::var_os("CARGO_MANIFEST_DIR")
        .map(PathBuf::from)
        .unwrap_or_default();
    let path = base.join(&shown);
    if !path.is_file() {
        return Err(err(
            lit,
            format!("spec file `{shown}` not found (paths are relative to CARGO_MANIFEST_DIR)"),
        ));
    }
    let report = ftofc_design_core::design_file(&path).map_err(|e| {
        // Name the file as the user wrote it, not by its machine-specific absolute path.
        let msg = e.to_string().replace(&path.display().to_string(), &shown);
        err(lit, format!("spec `{shown}` is invalid: {msg}"))
    })?;
    if !report.valid {
        let failed: Vec<String> = report
            .failed()
            .iter()
            .map(|c| format!("{}: {}", c.name, c.detail))
            .collect();
        return Err(err(
            lit,
            format!(
                "design `{shown}` fails its checks, refusing to generate code: {}",
                failed.join("; ")
            ),
        ));
    }
    if report.p != p {
        return Err(err(
            lit,
            format!("`p = {p}` but spec `{shown}` has p = {}", report.p),
        ));
    }
    let e = embedded(report, path.display().to_string(), shown);
    check_float(lit, &e, float)?;
    Ok(e)
}

/// The document's fields the generated code embeds.
fn embedded(report: DesignReport, path: String, shown: String) -> Embedded {
    let (o, c) = (report.observer, report.controller);
    Embedded {
        path,
        shown,
        m: report.m,
        dt: report.dt,
        t_o: o.t,
        w_o: o.w,
        l: o.l,
        polys: o.gain_polynomials,
        t_c: c.t,
        w_c: c.w,
        a: c.a,
        k2: c.k2,
        theta: c.theta,
        phi: c.phi,
        b0: c.b0,
        u_min: c.u_min,
        u_max: c.u_max,
        dt_range: report.dt_range,
        du_max: c.du_max,
        profile_o: variant(o.profile),
        profile_c: variant(c.profile),
    }
}

/// The `ftofc_runtime::Profile` variant of a document profile.
fn variant(p: ftofc_design_core::Profile) -> &'static str {
    match p {
        ftofc_design_core::Profile::Saturated => "Saturated",
        ftofc_design_core::Profile::Unbounded => "Unbounded",
        ftofc_design_core::Profile::Fixed => "Fixed",
    }
}

/// How a value converted by the generated `from_design` fares in the float type.
fn fits(v: f64, float: FloatTy) -> bool {
    match float {
        FloatTy::F64 => v.is_finite(),
        // Exactly the runtime's conversion (`v as f32`, round to nearest): finite iff it fits.
        #[allow(clippy::cast_possible_truncation)]
        FloatTy::F32 => (v as f32).is_finite(),
    }
}

/// A positive value that the conversion would flush to zero (only `f32` can: every value the
/// spec loader accepts is a normal `f64`).
fn underflows(v: f64, float: FloatTy) -> bool {
    match float {
        FloatTy::F64 => v != 0.0 && v.abs() < f64::MIN_POSITIVE,
        #[allow(clippy::cast_possible_truncation)]
        FloatTy::F32 => v != 0.0 && (v as f32) == 0.0,
    }
}

/// Every value the generated `from_design` converts to the float type, with the field its
/// error would name and whether it must stay positive: the arrays, then the scalar rows of
/// [`SCALARS`] that the generated code converts for this design (the emitter reads the same
/// rows).
fn converted(e: &Embedded) -> Vec<(String, f64, bool)> {
    let mut out = Vec::new();
    for (i, v) in e.l.iter().enumerate() {
        out.push((format!("{L_FIELD}[{i}]"), *v, false));
    }
    for (i, c) in e.polys.iter().enumerate() {
        for (j, v) in c.iter().enumerate() {
            out.push((format!("{POLYS_FIELD}[{i}][{j}]"), *v, false));
        }
    }
    for (i, v) in e.a.iter().enumerate() {
        out.push((format!("{A_FIELD}[{i}]"), *v, false));
    }
    for s in SCALARS {
        if let Some(v) = (s.value)(e) {
            out.push((s.shown.to_string(), v, s.positive));
        }
    }
    out
}

/// Refuses at compile time any design that the generated `from_design` would refuse (a
/// value, or a derived value such as `1/phi`, not finite in the float type) or would run with
/// a positive step, rate or growth flushed to zero, so that `new()` never falls back.
fn check_float(lit: &syn::LitStr, e: &Embedded, float: FloatTy) -> syn::Result<()> {
    let ty = match float {
        FloatTy::F32 => "f32",
        FloatTy::F64 => "f64",
    };
    let shown = &e.shown;
    let hint = match float {
        FloatTy::F32 => "use float = f64 or change the spec",
        FloatTy::F64 => "change the spec",
    };
    let values = converted(e);
    for (field, v, _) in &values {
        if !fits(*v, float) {
            return Err(err(
                lit,
                format!(
                    "design `{shown}` does not fit the float type {ty}: {field} = {v:e} is not a finite {ty} (the generated code would overflow); {hint}"
                ),
            ));
        }
    }
    for (field, v, _) in values.iter().filter(|(_, _, positive)| *positive) {
        if underflows(*v, float) {
            return Err(err(
                lit,
                format!(
                    "design `{shown}` does not fit the float type {ty}: {field} = {v:e} flushes to 0 in {ty} (the generated schedule would not advance); {hint}"
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A p = 2 design whose numbers all fit `f32`; each test breaks one.
    fn design() -> Embedded {
        Embedded {
            path: String::new(),
            shown: "t.toml".into(),
            m: 0,
            dt: 1e-4,
            t_o: 5.0,
            w_o: 1.0,
            l: vec![9.0, 26.0, 24.0],
            polys: vec![
                vec![1.0, 2.0],
                vec![1.0, 2.0, 3.0],
                vec![1.0, 2.0, 3.0, 4.0],
            ],
            t_c: 5.0,
            w_c: 1.0,
            a: vec![1.0],
            k2: 2.0,
            theta: 25.0,
            phi: 0.0,
            b0: 1.0,
            u_min: None,
            u_max: None,
            dt_range: None,
            du_max: None,
            profile_o: "Saturated",
            profile_c: "Saturated",
        }
    }

    fn check(e: &Embedded, float: FloatTy) -> Result<(), String> {
        let lit = syn::LitStr::new("t.toml", proc_macro2::Span::call_site());
        check_float(&lit, e, float).map_err(|e| e.to_string())
    }

    #[test]
    fn a_fitting_design_passes_both_types() {
        let mut e = design();
        check(&e, FloatTy::F32).unwrap();
        e.phi = 1e-12;
        check(&e, FloatTy::F32).unwrap();
        check(&e, FloatTy::F64).unwrap();
    }

    #[test]
    fn reciprocal_of_a_tiny_phi_is_refused_in_f32_only() {
        let mut e = design();
        e.phi = 1e-39;
        let msg = check(&e, FloatTy::F32).unwrap_err();
        assert!(
            msg.contains("controller.phi (as 1/phi)") && msg.contains("is not a finite f32"),
            "{msg}"
        );
        check(&e, FloatTy::F64).unwrap();
        e.phi = 1e-320;
        let msg = check(&e, FloatTy::F64).unwrap_err();
        assert!(
            msg.contains("controller.phi (as 1/phi)") && msg.contains("is not a finite f64"),
            "{msg}"
        );
    }

    #[test]
    fn each_derived_or_direct_value_is_named() {
        type Break = fn(&mut Embedded);
        let cases: [(Break, &str); 8] = [
            (|e| e.b0 = 1e-39, "controller.b0 (as 1/b0)"),
            (|e| e.b0 = 1e39, "controller.b0 = "),
            (
                |e| {
                    e.t_c = 1e-39;
                    e.dt = 1e-39;
                },
                "controller.T (as 1/T_c)",
            ),
            (|e| e.l[2] = 1e39, "observer.L[2]"),
            (|e| e.polys[1][2] = -1e39, "observer.gain_polynomials[1][2]"),
            (|e| e.a[0] = 1e39, "controller.a[0]"),
            (|e| e.k2 = 1e39, "controller.k2"),
            (|e| e.theta = 1e39, "controller.theta"),
        ];
        for (breaks, field) in cases {
            let mut e = design();
            breaks(&mut e);
            let msg = check(&e, FloatTy::F32).unwrap_err();
            assert!(msg.contains(field) && msg.contains("f32"), "{field}: {msg}");
            check(&e, FloatTy::F64).unwrap();
        }
    }

    #[test]
    fn growth_factors_that_overflow_or_flush_to_zero_are_refused() {
        let mut e = design();
        e.dt = 1e300;
        e.t_o = 1e-300;
        let msg = check(&e, FloatTy::F64).unwrap_err();
        assert!(msg.contains("observer.T (as the growth"), "{msg}");
        let mut e = design();
        e.dt = 1e-50;
        let msg = check(&e, FloatTy::F32).unwrap_err();
        assert!(
            msg.contains("dt = ") && msg.contains("flushes to 0"),
            "{msg}"
        );
        check(&e, FloatTy::F64).unwrap();
    }

    #[test]
    fn values_just_below_f32_max_fit() {
        let mut e = design();
        e.k2 = f64::from(f32::MAX);
        check(&e, FloatTy::F32).unwrap();
    }
}
