//! `spec = "..."`: run the design library at compile time and turn its report into constants.
//!
//! The report is read through its JSON form (`docs/DESIGN-JSON.md`), the same contract the
//! runtime's `Design::from_json` reads, so the macro depends on the document, not on the
//! library's Rust types.

use crate::attr::FloatTy;
use crate::valid::Embedded;
use serde_json::Value;
use std::path::PathBuf;

fn err(lit: &syn::LitStr, msg: impl std::fmt::Display) -> syn::Error {
    syn::Error::new_spanned(lit, msg)
}

fn num(lit: &syn::LitStr, v: &Value, path: &[&str]) -> syn::Result<f64> {
    let mut cur = v;
    for k in path {
        cur = cur
            .get(k)
            .ok_or_else(|| err(lit, format!("design report lacks `{}`", path.join("."))))?;
    }
    cur.as_f64().ok_or_else(|| {
        err(
            lit,
            format!("design report: `{}` is not a number", path.join(".")),
        )
    })
}

fn opt(lit: &syn::LitStr, v: &Value, key: &str) -> syn::Result<Option<f64>> {
    match v.get("controller").and_then(|c| c.get(key)) {
        None | Some(Value::Null) => Ok(None),
        Some(_) => num(lit, v, &["controller", key]).map(Some),
    }
}

fn nums(lit: &syn::LitStr, v: Option<&Value>, what: &str) -> syn::Result<Vec<f64>> {
    let arr = v
        .and_then(Value::as_array)
        .ok_or_else(|| err(lit, format!("design report: `{what}` is not an array")))?;
    arr.iter()
        .map(|x| {
            x.as_f64()
                .ok_or_else(|| err(lit, format!("design report: `{what}` has a non-number")))
        })
        .collect()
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
    let doc: Value = serde_json::from_str(&report.to_json())
        .map_err(|e| err(lit, format!("design report of `{shown}` is not JSON: {e}")))?;
    if doc.get("valid").and_then(Value::as_bool) != Some(true) {
        let failed: Vec<String> = doc
            .get("checks")
            .and_then(Value::as_array)
            .map(|cs| {
                cs.iter()
                    .filter(|c| c.get("passed").and_then(Value::as_bool) != Some(true))
                    .map(|c| {
                        let name = c.get("name").and_then(Value::as_str).unwrap_or("?");
                        let detail = c.get("detail").and_then(Value::as_str).unwrap_or("");
                        format!("{name}: {detail}")
                    })
                    .collect()
            })
            .unwrap_or_default();
        return Err(err(
            lit,
            format!(
                "design `{shown}` fails its checks, refusing to generate code: {}",
                failed.join("; ")
            ),
        ));
    }
    let sp = doc.get("p").and_then(Value::as_u64);
    if sp != Some(p as u64) {
        return Err(err(
            lit,
            format!(
                "`p = {p}` but spec `{shown}` has p = {}",
                sp.map_or("?".to_string(), |v| v.to_string())
            ),
        ));
    }
    let obs = doc.get("observer");
    let ctl = doc.get("controller");
    let l = nums(lit, obs.and_then(|o| o.get("L")), "observer.L")?;
    let polys_v = obs
        .and_then(|o| o.get("gain_polynomials"))
        .and_then(Value::as_array)
        .ok_or_else(|| err(lit, "design report: `observer.gain_polynomials` missing"))?;
    let mut polys = Vec::new();
    for (i, pv) in polys_v.iter().enumerate() {
        let c = nums(lit, Some(pv), "observer.gain_polynomials")?;
        if c.len() != i + 2 {
            return Err(err(
                lit,
                format!(
                    "design report: observer.gain_polynomials[{i}] has {} coefficients, expected {}",
                    c.len(),
                    i + 2
                ),
            ));
        }
        polys.push(c);
    }
    if l.len() != p + 1 || polys.len() != p + 1 {
        return Err(err(
            lit,
            "design report: observer.L / gain_polynomials lengths differ from p + 1",
        ));
    }
    let a = nums(lit, ctl.and_then(|c| c.get("a")), "controller.a")?;
    let m = doc
        .get("m")
        .and_then(Value::as_u64)
        .and_then(|m| usize::try_from(m).ok())
        .ok_or_else(|| err(lit, "design report: `m` missing"))?;
    let e = Embedded {
        path: path.display().to_string(),
        shown: shown.clone(),
        m,
        dt: num(lit, &doc, &["dt"])?,
        t_o: num(lit, &doc, &["observer", "T"])?,
        w_o: num(lit, &doc, &["observer", "w"])?,
        l,
        polys,
        t_c: num(lit, &doc, &["controller", "T"])?,
        w_c: num(lit, &doc, &["controller", "w"])?,
        a,
        k2: num(lit, &doc, &["controller", "k2"])?,
        theta: num(lit, &doc, &["controller", "theta"])?,
        phi: num(lit, &doc, &["controller", "phi"])?,
        b0: num(lit, &doc, &["controller", "b0"]).unwrap_or(1.0),
        u_min: opt(lit, &doc, "u_min")?,
        u_max: opt(lit, &doc, "u_max")?,
    };
    check_float(lit, &e, float)?;
    Ok(e)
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
/// error would name and whether it must stay positive (a step, rate or growth that `f32` would
/// flush to zero): the design's numbers and the derived `1/phi` (when `phi > 0`), `1/b0`,
/// `1/T_c` and the per-sample growth factors `e^{dt/T} - 1` (as `Design::from_parts`
/// computes them, to within a few ulp). Keep in step with `from_design` in `expand.rs`.
fn converted(e: &Embedded) -> Vec<(String, f64, bool)> {
    let mut out = Vec::new();
    for (i, v) in e.l.iter().enumerate() {
        out.push((format!("observer.L[{i}]"), *v, false));
    }
    for (i, c) in e.polys.iter().enumerate() {
        for (j, v) in c.iter().enumerate() {
            out.push((format!("observer.gain_polynomials[{i}][{j}]"), *v, false));
        }
    }
    for (i, v) in e.a.iter().enumerate() {
        out.push((format!("controller.a[{i}]"), *v, false));
    }
    out.push(("dt".into(), e.dt, true));
    out.push(("controller.k2".into(), e.k2, false));
    out.push(("controller.theta".into(), e.theta, false));
    out.push(("controller.b0".into(), e.b0, false));
    if e.phi > 0.0 {
        out.push(("controller.phi (as 1/phi)".into(), 1.0 / e.phi, false));
    }
    out.push(("controller.b0 (as 1/b0)".into(), 1.0 / e.b0, false));
    out.push(("controller.T (as 1/T_c)".into(), 1.0 / e.t_c, true));
    out.push((
        "observer.T (as the growth e^(dt/T_o) - 1)".into(),
        (e.dt / e.t_o).exp_m1(),
        true,
    ));
    out.push((
        "controller.T (as the growth e^(dt/T_c) - 1)".into(),
        (e.dt / e.t_c).exp_m1(),
        true,
    ));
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
