//! The reproduction's figures: curves and panels of trajectory columns, drawn as SVG by
//! plotters (its built-in text metrics, so the output is deterministic).

use crate::SimResult;
use ftofc_design_core::Error;
use plotters::prelude::*;

fn draw_err(name: &str, e: impl std::fmt::Debug) -> Error {
    Error::Numeric {
        origin: name.to_string(),
        what: format!("plotting failed: {e:?}"),
    }
}

/// One curve: a label, `(t, value)` points, a colour and whether it is dashed.
#[derive(Clone)]
pub(super) struct Curve {
    pub(super) label: String,
    pub(super) points: Vec<(f64, f64)>,
    pub(super) color: RGBColor,
    pub(super) dashed: bool,
}

/// One panel of a figure.
#[derive(Clone)]
pub(super) struct Panel {
    pub(super) ylabel: String,
    pub(super) xlabel: String,
    pub(super) curves: Vec<Curve>,
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(0, 0, 0),
];

pub(super) fn curve(label: &str, points: Vec<(f64, f64)>, i: usize) -> Curve {
    Curve {
        label: label.to_string(),
        points,
        color: PALETTE[i % PALETTE.len()],
        dashed: false,
    }
}

/// [`curve`], drawn dashed (an estimate beside its run's solid true state).
pub(super) fn dashed(label: &str, points: Vec<(f64, f64)>, i: usize) -> Curve {
    Curve {
        dashed: true,
        ..curve(label, points, i)
    }
}

pub(super) fn col(r: &SimResult, j: usize) -> Vec<(f64, f64)> {
    r.trajectory.rows().map(|row| (row[0], row[j])).collect()
}

/// `log10 max(|v|, 1e-12)` of column `j`.
pub(super) fn log_col(r: &SimResult, j: usize) -> Vec<(f64, f64)> {
    r.trajectory
        .rows()
        .map(|row| (row[0], row[j].abs().max(1e-12).log10()))
        .collect()
}

pub(super) fn x_col(_r: &SimResult, i: usize) -> usize {
    3 + i
}
pub(super) fn xh_col(r: &SimResult, i: usize) -> usize {
    3 + r.trajectory.state_dim() + i
}
pub(super) fn e_col(r: &SimResult, i: usize) -> usize {
    3 + r.trajectory.state_dim() + r.trajectory.order() + i
}

fn bounds(pts: impl Iterator<Item = (f64, f64)>) -> (f64, f64, f64, f64) {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        if y.is_finite() {
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    // No finite value, or a constant curve: give the axis some height.
    if y1.partial_cmp(&y0) != Some(std::cmp::Ordering::Greater) {
        y0 -= 1.0;
        y1 += 1.0;
    }
    let pad = 0.05 * (y1 - y0);
    (x0, x1, y0 - pad, y1 + pad)
}

/// The SVG of a figure of `panels` under `title`; `name` (its file name) labels errors.
pub(super) fn figure(name: &str, title: &str, panels: &[Panel]) -> Result<String, Error> {
    let mut svg = String::new();
    {
        let h = 280 * panels.len() as u32 + 40;
        let root = SVGBackend::with_string(&mut svg, (900, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| draw_err(name, e))?;
        let root = root
            .titled(title, ("sans-serif", 20))
            .map_err(|e| draw_err(name, e))?;
        let areas = root.split_evenly((panels.len(), 1));
        for (area, panel) in areas.iter().zip(panels) {
            let (x0, x1, y0, y1) =
                bounds(panel.curves.iter().flat_map(|c| c.points.iter().copied()));
            let mut chart = ChartBuilder::on(area)
                .margin(8)
                .x_label_area_size(32)
                .y_label_area_size(64)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(|e| draw_err(name, e))?;
            chart
                .configure_mesh()
                .x_desc(panel.xlabel.as_str())
                .y_desc(panel.ylabel.as_str())
                .light_line_style(WHITE)
                .draw()
                .map_err(|e| draw_err(name, e))?;
            for c in &panel.curves {
                let style = c.color.stroke_width(2);
                let pts = c.points.iter().copied();
                let drawn = if c.dashed {
                    chart.draw_series(DashedLineSeries::new(pts, 7, 5, style))
                } else {
                    chart.draw_series(LineSeries::new(pts, style))
                };
                let anno = drawn
                    .map_err(|e| draw_err(name, e))?
                    .label(c.label.as_str());
                if c.dashed {
                    anno.legend(move |(x, y)| {
                        plotters::element::DashedPathElement::new(
                            vec![(x, y), (x + 20, y)],
                            5,
                            3,
                            style,
                        )
                    });
                } else {
                    anno.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
                }
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(|e| draw_err(name, e))?;
        }
        root.present().map_err(|e| draw_err(name, e))?;
    }
    svg.push('\n');
    Ok(svg)
}

pub(super) fn panel(ylabel: &str, curves: Vec<Curve>) -> Panel {
    Panel {
        ylabel: ylabel.to_string(),
        xlabel: "t [s]".to_string(),
        curves,
    }
}

/// States and estimates of runs (Example 1 layout: x1, x2, Delta): each run's estimate (dashed)
/// beside its own true state (solid), in the run's colour.
pub(super) fn states_panels(runs: &[(&str, &SimResult)]) -> Vec<Panel> {
    let names = ["x1", "x2", "Delta = x3"];
    (0..3)
        .map(|i| {
            let mut curves = Vec::new();
            for (k, (label, r)) in runs.iter().enumerate() {
                let truth = if i < 2 {
                    col(r, x_col(r, i))
                } else {
                    r.trajectory
                        .rows()
                        .map(|row| (row[0], row[xh_col(r, 2)] + row[e_col(r, 2)]))
                        .collect()
                };
                curves.push(curve(&format!("{} true, {label}", names[i]), truth, k));
                curves.push(dashed(
                    &format!("{} estimate, {label}", names[i]),
                    col(r, xh_col(r, i)),
                    k,
                ));
            }
            panel(names[i], curves)
        })
        .collect()
}

pub(super) fn error_panels(runs: &[(&str, &SimResult)], n: usize) -> Vec<Panel> {
    (0..n)
        .map(|i| {
            let curves = runs
                .iter()
                .enumerate()
                .map(|(k, (label, r))| curve(label, log_col(r, e_col(r, i)), k))
                .collect();
            panel(&format!("log10 abs(e{})", i + 1), curves)
        })
        .collect()
}

pub(super) fn u_panel(runs: &[(&str, &SimResult)], ylabel: &str) -> Panel {
    panel(
        ylabel,
        runs.iter()
            .enumerate()
            .map(|(k, (label, r))| curve(label, col(r, 2), k))
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{baseline, simulate, Chain, DisturbanceSpec, SimConfig};

    /// Two runs from different initial states: each run's estimate sits beside that run's own
    /// true state (issue 13 item 4), not beside the first run's.
    #[test]
    fn every_estimate_is_drawn_beside_its_own_runs_true_state() {
        let plant = Chain::new(2, 1.0).unwrap();
        let cfg = SimConfig {
            record_every: 10,
            ..SimConfig::new(1e-3, 0.5)
        };
        let run = |x0: &[f64]| {
            let mut ctl = baseline::adrc(2, 20.0, 4.0, 1e-3).unwrap();
            simulate(&plant, &mut ctl, &DisturbanceSpec::Example1, x0, &cfg).unwrap()
        };
        let (a, b) = (run(&[1.0, -1.0]), run(&[-3.0, 2.0]));
        let panels = states_panels(&[("a", &a), ("b", &b)]);
        assert_eq!(panels.len(), 3);
        for (i, p) in panels.iter().take(2).enumerate() {
            assert_eq!(p.curves.len(), 4);
            for (k, r) in [&a, &b].into_iter().enumerate() {
                let (truth, est) = (&p.curves[2 * k], &p.curves[2 * k + 1]);
                assert_eq!(truth.points, col(r, 3 + i));
                assert!(!truth.dashed && est.dashed);
                assert_eq!(est.points, col(r, xh_col(r, i)));
                assert_eq!(truth.color, est.color);
            }
            assert_ne!(p.curves[0].points, p.curves[2].points);
        }
    }
}
