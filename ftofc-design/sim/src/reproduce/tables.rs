//! The reproduction's Markdown tables: metrics per controller, and the paper's values beside
//! ours.

use crate::scenario::fmt_time;
use crate::Metrics;
use std::fmt::Write as _;

/// A labelled closed-loop result for the tables.
pub(super) struct Row {
    pub(super) label: String,
    pub(super) m: Metrics,
}

pub(super) fn e(v: f64) -> String {
    format!("{v:.4e}")
}

pub(super) fn table(rows: &[Row]) -> String {
    let mut s = String::from(
        "| controller | J_x | J_u | J_e | Σ x'x | Σ u² | Σ e'e | observer conv. (tol 0.05) | peak abs(u) |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let m = &r.m;
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.label,
            e(m.j_x),
            e(m.j_u),
            e(m.j_e),
            e(m.sum_x),
            e(m.sum_u),
            e(m.sum_e),
            fmt_time(m.convergence_time),
            e(m.peak_u)
        );
    }
    s
}

/// Paper values beside ours: the paper's proposed/fixed-time, ours FT-OFC/FxT-ESO (sums).
pub(super) fn paper_table(
    paper: [(Option<f64>, Option<f64>); 3],
    ours: &[(&str, &Metrics, &Metrics)],
) -> String {
    let mut s = String::from("| index | paper: proposed | paper: fixed-time | paper ratio |");
    for (label, _, _) in ours {
        let _ = write!(s, " ours {label}: FT-OFC Σ | FxT-ESO Σ | ratio |");
    }
    s.push_str("\n|---|---|---|---|");
    for _ in ours {
        s.push_str("---|---|---|");
    }
    s.push('\n');
    let names = ["J_x", "J_u", "J_e"];
    for (i, name) in names.iter().enumerate() {
        let (a, b) = paper[i];
        let f = |v: Option<f64>| v.map(|v| format!("{v:.4e}")).unwrap_or_else(|| "-".into());
        let ratio = match (a, b) {
            (Some(a), Some(b)) => format!("{:.3}", a / b),
            _ => "-".into(),
        };
        let _ = write!(s, "| {name} | {} | {} | {ratio} |", f(a), f(b));
        for (_, ft, fx) in ours {
            let get = |m: &Metrics| [m.sum_x, m.sum_u, m.sum_e][i];
            let _ = write!(
                s,
                " {} | {} | {:.3} |",
                e(get(ft)),
                e(get(fx)),
                get(ft) / get(fx)
            );
        }
        s.push('\n');
    }
    s
}
