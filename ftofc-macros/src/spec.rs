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
    let scalars = [e.dt, e.t_o, e.w_o, e.t_c, e.w_c, e.k2, e.theta, e.phi, e.b0];
    let all =
        e.l.iter()
            .chain(e.polys.iter().flatten())
            .chain(&e.a)
            .chain(&scalars);
    for v in all {
        let fits = match float {
            FloatTy::F64 => v.is_finite(),
            FloatTy::F32 => v.is_finite() && v.abs() < f64::from(f32::MAX),
        };
        if !fits {
            return Err(err(
                lit,
                format!("design `{shown}` has a value {v} that does not fit the float type"),
            ));
        }
    }
    Ok(e)
}
