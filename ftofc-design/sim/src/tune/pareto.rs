//! What `tune` writes besides `BEST.toml`: every candidate as CSV, and the Pareto front of
//! `J_x` against `J_u` over the accepted candidates (CSV and SVG).

use super::{Candidate, TuneResult};
use ftofc_design_core::Error;
use plotters::prelude::*;
use std::fmt::Write as _;

/// The accepted candidates no other accepted candidate beats in both `J_x` and `J_u`, by
/// increasing `J_x` (equal points: the first evaluated).
pub fn front(r: &TuneResult) -> Vec<&Candidate> {
    let mut ok: Vec<&Candidate> = r.candidates.iter().filter(|c| c.outcome.is_ok()).collect();
    let key = |c: &Candidate| c.outcome.as_ref().map(|s| s.indices).unwrap_or_default();
    ok.sort_by(|a, b| {
        let (ka, kb) = (key(a), key(b));
        ka[0]
            .total_cmp(&kb[0])
            .then(ka[1].total_cmp(&kb[1]))
            .then(a.index.cmp(&b.index))
    });
    let mut out = Vec::new();
    let mut best_u = f64::INFINITY;
    for c in ok {
        let ju = key(c)[1];
        if ju < best_u {
            best_u = ju;
            out.push(c);
        }
    }
    out
}

fn header(r: &TuneResult, first: &str) -> String {
    let mut s = String::from(first);
    for v in &r.vars {
        let _ = write!(s, ",{}", v.param.name());
    }
    s
}

fn values(s: &mut String, c: &Candidate) {
    for v in &c.values {
        let _ = write!(s, ",{v}");
    }
}

/// Every candidate: `candidate,VARS..,accepted,J_x,J_u,J_e,objective,rejected_by` (the reasons
/// `;`-separated).
pub fn candidates_csv(r: &TuneResult) -> String {
    let mut s = header(r, "candidate");
    s.push_str(",accepted,J_x,J_u,J_e,objective,rejected_by\n");
    for c in &r.candidates {
        let _ = write!(s, "{}", c.index);
        values(&mut s, c);
        match &c.outcome {
            Ok(sc) => {
                let [x, u, e] = sc.indices;
                let _ = writeln!(s, ",true,{x},{u},{e},{},", sc.objective);
            }
            Err(why) => {
                let _ = writeln!(s, ",false,,,,,{}", why.join(";"));
            }
        }
    }
    s
}

/// The front ([`front`]): `candidate,VARS..,J_x,J_u,objective`.
pub fn pareto_csv(r: &TuneResult) -> String {
    let mut s = header(r, "candidate");
    s.push_str(",J_x,J_u,objective\n");
    for c in front(r) {
        if let Ok(sc) = &c.outcome {
            let _ = write!(s, "{}", c.index);
            values(&mut s, c);
            let _ = writeln!(s, ",{},{},{}", sc.indices[0], sc.indices[1], sc.objective);
        }
    }
    s
}

/// The SVG: every accepted candidate (grey) and the front (blue line), axes `log10 J_x` and
/// `log10 J_u` (labelled whatever the span, unlike a log axis over less than a decade).
pub fn pareto_svg(r: &TuneResult, title: &str) -> Result<String, Error> {
    let err = |e: &dyn std::fmt::Debug| Error::Numeric {
        origin: title.to_string(),
        what: format!("plotting failed: {e:?}"),
    };
    let pts: Vec<(f64, f64)> = r
        .candidates
        .iter()
        .filter_map(|c| c.outcome.as_ref().ok())
        .map(|s| (s.indices[0], s.indices[1]))
        .filter(|&(x, u)| x > 0.0 && u > 0.0 && x.is_finite() && u.is_finite())
        .map(|(x, u)| (x.log10(), u.log10()))
        .collect();
    let fr: Vec<(f64, f64)> = front(r)
        .iter()
        .filter_map(|c| c.outcome.as_ref().ok())
        .map(|s| (s.indices[0].log10(), s.indices[1].log10()))
        .filter(|p| pts.contains(p))
        .collect();
    let range = |f: fn(&(f64, f64)) -> f64| {
        let lo = pts.iter().map(f).fold(f64::INFINITY, f64::min);
        let hi = pts.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
        if lo.is_finite() {
            let pad = 0.05 * (hi - lo).max(0.1);
            (lo - pad, hi + pad)
        } else {
            (-1.0, 1.0)
        }
    };
    let (x0, x1) = range(|p| p.0);
    let (u0, u1) = range(|p| p.1);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (720, 480)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, u0..u1)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc("log10 J_x")
            .y_desc("log10 J_u")
            .draw()
            .map_err(|e| err(&e))?;
        chart
            .draw_series(
                pts.iter()
                    .map(|&p| Circle::new(p, 2, RGBColor(160, 160, 160).filled())),
            )
            .map_err(|e| err(&e))?
            .label("accepted candidates")
            .legend(|(x, y)| Circle::new((x + 8, y), 3, RGBColor(160, 160, 160).filled()));
        chart
            .draw_series(LineSeries::new(
                fr.iter().copied(),
                RGBColor(31, 119, 180).stroke_width(2),
            ))
            .map_err(|e| err(&e))?
            .label("Pareto front")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], RGBColor(31, 119, 180)));
        chart
            .draw_series(
                fr.iter()
                    .map(|&p| Circle::new(p, 3, RGBColor(31, 119, 180).filled())),
            )
            .map_err(|e| err(&e))?;
        chart
            .configure_series_labels()
            .background_style(WHITE)
            .border_style(BLACK)
            .draw()
            .map_err(|e| err(&e))?;
        root.present().map_err(|e| err(&e))?;
    }
    Ok(svg)
}
