//! The Fig. 12 analog (issue 13 item 3): Example 1 with the three gain profiles of `mu`
//! (docs/MATH.md section 14), saturated (eq. 48, the default), unbounded and fixed, each
//! run by the generated controller with its profile read from the design.

use super::experiments::scenario;
use super::output::Report;
use super::plot::{col, states_panels, u_panel, x_col};
use super::tables::e;
use crate::scenario::fmt_time;
use crate::SimResult;
use ftofc_design_core::{Error, Spec};
use std::fmt::Write as _;

/// The band `|x_1| <= SETTLE` defines the settling time in the table.
const SETTLE: f64 = 0.2;

/// First recorded time after which `|x_1| <= SETTLE` for the rest of the run.
fn settling(r: &SimResult) -> Option<f64> {
    let x1 = col(r, x_col(r, 0));
    let mut since = None;
    for (t, v) in x1 {
        if v.abs() <= SETTLE {
            since.get_or_insert(t);
        } else {
            since = None;
        }
    }
    since
}

/// Largest `|u|` over recorded samples with `t` in `[from, to)`.
fn peak_u(r: &SimResult, from: f64, to: f64) -> f64 {
    col(r, 2)
        .into_iter()
        .filter(|(t, _)| *t >= from && *t < to)
        .fold(0.0, |m, (_, u)| m.max(u.abs()))
}

/// Figs. 12-13 and Table 4: `runs` are (label, spec) for saturated, unbounded, fixed.
pub(super) fn profiles(r: &mut Report, runs: [(&str, &Spec); 3]) -> Result<(), Error> {
    let mut results = Vec::with_capacity(3);
    for (label, spec) in runs {
        results.push((label, scenario(spec, None, false)?.run(&spec.origin)?));
    }
    let view: Vec<(&str, &SimResult)> = results.iter().map(|(l, s)| (*l, s)).collect();
    r.figure(
        "fig12-ex1-profiles-states.svg",
        "Fig. 12 analog: Example 1 with the three profiles of mu, states and estimates",
        states_panels(&view),
    )?;
    r.figure(
        "fig13-ex1-profiles-control.svg",
        "Fig. 12 analog: Example 1 control input u with the three profiles of mu",
        vec![u_panel(&view, "u")],
    )?;
    let t_o = runs[0].1.observer.t.value;
    let mut s = format!(
        "| profile | peak abs(u) | peak abs(u), t < 1 s | peak abs(u), t >= {t_o} s | J_x | J_u | J_e | observer conv. (tol 0.05) | settling abs(x1) <= {SETTLE} |\n|---|---|---|---|---|---|---|---|---|\n"
    );
    for (label, res) in &results {
        let m = &res.metrics;
        let _ = writeln!(
            s,
            "| {label} | {} | {} | {} | {} | {} | {} | {} | {} |",
            e(m.peak_u),
            e(peak_u(res, 0.0, 1.0)),
            e(peak_u(res, t_o, f64::INFINITY)),
            e(m.j_x),
            e(m.j_u),
            e(m.j_e),
            fmt_time(m.convergence_time),
            fmt_time(settling(res)),
        );
    }
    r.set("table_profiles", s);
    let [(_, sat), (_, unb), (_, fix)] = [&results[0], &results[1], &results[2]];
    let ratio = |a: f64, b: f64| format!("{:.3}", a / b);
    r.set("prof_ju_unb", ratio(unb.metrics.j_u, sat.metrics.j_u));
    r.set("prof_ju_fix", ratio(fix.metrics.j_u, sat.metrics.j_u));
    r.set("prof_jx_unb", ratio(unb.metrics.j_x, sat.metrics.j_x));
    r.set("prof_jx_fix", ratio(fix.metrics.j_x, sat.metrics.j_x));
    r.set(
        "prof_late_unb",
        ratio(
            peak_u(unb, t_o, f64::INFINITY),
            peak_u(sat, t_o, f64::INFINITY),
        ),
    );
    r.set("prof_t_o", t_o);
    Ok(())
}
