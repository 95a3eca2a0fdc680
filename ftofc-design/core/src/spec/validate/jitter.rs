//! `[sweep] dt_jitter`: the per-sample period draw of a sweep run.

use super::Ctx;
use crate::error::{echo_num, Result};

const FIELD: &str = "sweep.dt_jitter";

/// `dt_jitter = r` (relative, `0 <= r < 1`: periods uniform in `[(1 - r) dt, (1 + r) dt]`) or
/// `dt_jitter = { kind = "uniform", range = [h_lo, h_hi] }` (`0 < h_lo <= h_hi`). Either range
/// must lie in `dt_range` (default `[dt, dt]`: without `dt_range` only a zero jitter is
/// accepted). A range that is the single point `dt` is no jitter (`None`).
pub(super) fn dt_jitter(
    cx: &Ctx,
    v: &toml::Value,
    dt: f64,
    dt_range: Option<[f64; 2]>,
) -> Result<Option<(f64, f64)>> {
    let (lo, hi) = match v {
        toml::Value::Table(t) => table(cx, t)?,
        other => {
            let r = cx.number(FIELD, other)?;
            if !(0.0..1.0).contains(&r) {
                return cx.err(
                    FIELD,
                    format!(
                        "a relative jitter r (periods uniform in [(1 - r) dt, (1 + r) dt]) must be in [0, 1), got {}",
                        echo_num(r)
                    ),
                );
            }
            (dt * (1.0 - r), dt * (1.0 + r))
        }
    };
    if lo == dt && hi == dt {
        return Ok(None);
    }
    let [dmin, dmax] = dt_range.unwrap_or([dt, dt]);
    if lo < dmin || hi > dmax {
        let declared = if dt_range.is_some() {
            "dt_range"
        } else {
            "dt_range (not declared: dt only; declare dt_range = [dt_min, dt_max] to jitter)"
        };
        return cx.err(
            FIELD,
            format!(
                "every period must lie in {declared} = [{}, {}] (the periods the generated code accepts), got [{}, {}]",
                echo_num(dmin),
                echo_num(dmax),
                echo_num(lo),
                echo_num(hi)
            ),
        );
    }
    Ok(Some((lo, hi)))
}

/// The table form `{ kind = "uniform", range = [h_lo, h_hi] }`.
fn table(cx: &Ctx, t: &toml::map::Map<String, toml::Value>) -> Result<(f64, f64)> {
    if let Some(k) = t.keys().find(|k| *k != "kind" && *k != "range") {
        return cx.err(
            FIELD,
            format!("unknown key `{k}` (expected `kind` and `range`)"),
        );
    }
    match t.get("kind").and_then(toml::Value::as_str) {
        Some("uniform") => {}
        _ => return cx.err(FIELD, "needs kind = \"uniform\" (the only distribution)"),
    }
    let range = match t.get("range").and_then(toml::Value::as_array) {
        Some(a) if a.len() == 2 => a,
        _ => return cx.err(FIELD, "needs range = [h_lo, h_hi] (2 periods in s)"),
    };
    let lo = cx.number("sweep.dt_jitter.range[0]", &range[0])?;
    let hi = cx.number("sweep.dt_jitter.range[1]", &range[1])?;
    cx.positive("sweep.dt_jitter.range[0]", lo, crate::spec::types::MAX_TIME)?;
    cx.positive("sweep.dt_jitter.range[1]", hi, crate::spec::types::MAX_TIME)?;
    if lo > hi {
        return cx.err(
            FIELD,
            format!(
                "range must have h_lo <= h_hi, got [{}, {}]",
                echo_num(lo),
                echo_num(hi)
            ),
        );
    }
    Ok((lo, hi))
}

#[cfg(test)]
mod tests {
    const BASE: &str =
        "name = \"j\"\np = 2\ndt = 1e-3\nDTR\n[observer]\nT = 1.0\nbandwidth = 3.0\n\
        [controller]\nT = 1.0\na = [1.0]\nk2 = 1.0\ntheta = 0.5\n[plant]\nmodel = \"chain\"\n\
        x0 = [1.0, 0.0]\nt_final = 0.1\n[sweep]\n";

    fn jitter(dt_range: &str, line: &str) -> Result<Option<(f64, f64)>, String> {
        let text = format!("{}{line}\n", BASE.replace("DTR", dt_range));
        crate::parse_spec(&text, "j.toml")
            .map(|s| s.sweep.unwrap().dt_jitter)
            .map_err(|e| e.to_string())
    }

    #[test]
    fn relative_and_table_forms_give_the_period_range() {
        let r = "dt_range = [5e-4, 2e-3]";
        let (lo, hi) = jitter(r, "dt_jitter = 0.25").unwrap().unwrap();
        assert!((lo - 0.75e-3).abs() < 1e-18 && (hi - 1.25e-3).abs() < 1e-18);
        assert_eq!(
            jitter(
                r,
                "dt_jitter = { kind = \"uniform\", range = [6e-4, 2e-3] }"
            ),
            Ok(Some((6e-4, 2e-3)))
        );
        // Zero jitter is none, with or without dt_range.
        assert_eq!(jitter("", "dt_jitter = 0"), Ok(None));
        assert_eq!(jitter(r, "dt_jitter = 0.0"), Ok(None));
        // Without dt_range only dt itself is a valid period.
        let e = jitter("", "dt_jitter = 0.1").unwrap_err();
        assert!(
            e.contains("sweep.dt_jitter") && e.contains("not declared"),
            "{e}"
        );
        let e = jitter(r, "dt_jitter = 0.6").unwrap_err();
        assert!(e.contains("must lie in dt_range"), "{e}");
        let e = jitter(r, "dt_jitter = { kind = \"normal\", range = [6e-4, 2e-3] }").unwrap_err();
        assert!(e.contains("kind = \"uniform\""), "{e}");
        let e = jitter(
            r,
            "dt_jitter = { kind = \"uniform\", range = [2e-3, 6e-4] }",
        )
        .unwrap_err();
        assert!(e.contains("h_lo <= h_hi"), "{e}");
    }
}
