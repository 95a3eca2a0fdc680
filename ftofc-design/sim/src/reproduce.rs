//! `ftofc-design reproduce`: the paper's Examples 1-3 run with the generated controller and the
//! baselines in one harness, written as `report.md` plus SVG figures.
//!
//! Output is deterministic (embedded specs, fixed seeds, no timestamps, plotters' SVG backend
//! with its built-in text metrics), so the committed `docs/reproduction/` can be regenerated
//! byte for byte and a test checks that.

use crate::baseline::{
    adrc, fixed_time_eso_sliding, linear_eso_sliding, matched_bandwidth, ramped_eso_sliding,
    GainRamp, QuasiContinuous3Smc, SlidingLaw, SmcParams,
};
use crate::scenario::{fmt_time, Overrides, Scenario};
use crate::{simulate, Example3 as Ex3, Integrator, Metrics, OutputFeedback, SimResult};
use ftofc_design_core::spec::NoiseSpec;
use ftofc_design_core::{parse_spec, Error, Spec};
use plotters::prelude::*;
use std::fmt::Write as _;

const EX1: (&str, &str) = (
    "specs/example1.toml",
    include_str!("../../../specs/example1.toml"),
);
const EX1_PRINTED: (&str, &str) = (
    "specs/paper/example1-printed.toml",
    include_str!("../../../specs/paper/example1-printed.toml"),
);
const EX2: (&str, &str) = (
    "specs/example2.toml",
    include_str!("../../../specs/example2.toml"),
);
const EX3: (&str, &str) = (
    "specs/example3.toml",
    include_str!("../../../specs/example3.toml"),
);

/// Rows recorded per run (every `N / ROWS` steps) for the figures.
const ROWS: usize = 1000;
/// Measurement noise of Section 6.1 (the paper does not state its power): variance
/// `power / sample_time = 1e-6`, i.e. a standard deviation of 1e-3 on `y`.
const NOISE: NoiseSpec = NoiseSpec {
    power: 1e-9,
    sample_time: 1e-3,
    seed: 2024,
};

fn load(s: (&str, &str)) -> Result<Spec, Error> {
    parse_spec(s.1, s.0)
}

fn draw_err(name: &str, e: impl std::fmt::Debug) -> Error {
    Error::Numeric {
        origin: name.to_string(),
        what: format!("plotting failed: {e:?}"),
    }
}

/// One curve: a label, `(t, value)` points and a colour.
#[derive(Clone)]
struct Curve {
    label: String,
    points: Vec<(f64, f64)>,
    color: RGBColor,
}

/// One panel of a figure.
#[derive(Clone)]
struct Panel {
    ylabel: String,
    xlabel: String,
    curves: Vec<Curve>,
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(0, 0, 0),
];

fn curve(label: &str, points: Vec<(f64, f64)>, i: usize) -> Curve {
    Curve {
        label: label.to_string(),
        points,
        color: PALETTE[i % PALETTE.len()],
    }
}

fn col(r: &SimResult, j: usize) -> Vec<(f64, f64)> {
    r.trajectory.rows().map(|row| (row[0], row[j])).collect()
}

/// `log10 max(|v|, 1e-12)` of column `j`.
fn log_col(r: &SimResult, j: usize) -> Vec<(f64, f64)> {
    r.trajectory
        .rows()
        .map(|row| (row[0], row[j].abs().max(1e-12).log10()))
        .collect()
}

fn x_col(_r: &SimResult, i: usize) -> usize {
    3 + i
}
fn xh_col(r: &SimResult, i: usize) -> usize {
    3 + r.trajectory.state_dim() + i
}
fn e_col(r: &SimResult, i: usize) -> usize {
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
fn figure(name: &str, title: &str, panels: &[Panel]) -> Result<String, Error> {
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
                let color = c.color;
                chart
                    .draw_series(LineSeries::new(
                        c.points.iter().copied(),
                        color.stroke_width(2),
                    ))
                    .map_err(|e| draw_err(name, e))?
                    .label(c.label.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    });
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

fn panel(ylabel: &str, curves: Vec<Curve>) -> Panel {
    Panel {
        ylabel: ylabel.to_string(),
        xlabel: "t [s]".to_string(),
        curves,
    }
}

/// A labelled closed-loop result for the tables.
struct Row {
    label: String,
    m: Metrics,
}

fn e(v: f64) -> String {
    format!("{v:.4e}")
}

fn table(rows: &[Row]) -> String {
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
fn paper_table(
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

fn run_ctl<C: OutputFeedback>(
    sc: &Scenario,
    ctl: &mut C,
    origin: &str,
) -> Result<SimResult, Error> {
    simulate(&*sc.plant, ctl, &sc.disturbance, &sc.x0, &sc.config).map_err(|e| Error::Numeric {
        origin: origin.into(),
        what: e.to_string(),
    })
}

fn scenario(spec: &Spec, x0: Option<[f64; 2]>, noise: bool) -> Result<Scenario, Error> {
    let mut spec = spec.clone();
    if let Some(pl) = spec.plant.as_mut() {
        if let Some(x) = x0 {
            pl.x0 = x.to_vec();
        }
        if noise {
            pl.noise = Some(NOISE);
        }
    }
    let mut sc = Scenario::new(&spec, &Overrides::default())?;
    let steps = (sc.config.t_final / sc.config.dt).round() as usize;
    sc.config.record_every = (steps / ROWS).max(1);
    Ok(sc)
}

/// The four Example 1 controllers of one scenario and their results.
struct Ex1Runs {
    printed: SimResult,
    designed: SimResult,
    fxt_printed: SimResult,
    fxt: SimResult,
    leso: SimResult,
    adrc: SimResult,
}

struct Ex1Params {
    w0_printed: f64,
    w0_designed: f64,
    wc: f64,
}

fn law(spec: &Spec, report: &ftofc_design_core::DesignReport) -> Result<SlidingLaw, Error> {
    let c = &report.controller;
    SlidingLaw::new(c.a.clone(), spec.controller.k2.value, c.theta, c.phi).map_err(|e| {
        Error::Numeric {
            origin: spec.origin.clone(),
            what: e.to_string(),
        }
    })
}

fn ex1_runs(
    designed: &Spec,
    printed: &Spec,
    x0: Option<[f64; 2]>,
    noise: bool,
    prm: &Ex1Params,
) -> Result<Ex1Runs, Error> {
    let scp = scenario(printed, x0, noise)?;
    let scd = scenario(designed, x0, noise)?;
    let o = designed.origin.as_str();
    let num = |e: crate::SimError| Error::Numeric {
        origin: o.into(),
        what: e.to_string(),
    };
    let dt = scd.config.dt;
    let lw = law(designed, &scd.report)?;
    Ok(Ex1Runs {
        printed: scp.run(&printed.origin)?,
        designed: scd.run(o)?,
        fxt_printed: run_ctl(
            &scd,
            &mut fixed_time_eso_sliding(prm.w0_printed, dt, lw.clone()).map_err(num)?,
            o,
        )?,
        fxt: run_ctl(
            &scd,
            &mut fixed_time_eso_sliding(prm.w0_designed, dt, lw.clone()).map_err(num)?,
            o,
        )?,
        leso: run_ctl(
            &scd,
            &mut linear_eso_sliding(prm.w0_designed, dt, lw).map_err(num)?,
            o,
        )?,
        adrc: run_ctl(
            &scd,
            &mut adrc(2, prm.w0_designed, prm.wc, dt).map_err(num)?,
            o,
        )?,
    })
}

fn ex1_rows(r: &Ex1Runs, prm: &Ex1Params) -> Vec<Row> {
    vec![
        Row {
            label: "FT-OFC, printed gains L = (0.5, 25, 5)".into(),
            m: r.printed.metrics,
        },
        Row {
            label: format!(
                "FxT-ESO + same law, w0 = {:.4} (matched to printed L)",
                prm.w0_printed
            ),
            m: r.fxt_printed.metrics,
        },
        Row {
            label: "FT-OFC, designed gains L = (9, 26, 24)".into(),
            m: r.designed.metrics,
        },
        Row {
            label: format!(
                "FxT-ESO + same law, w0 = {:.4} (matched to designed L)",
                prm.w0_designed
            ),
            m: r.fxt.metrics,
        },
        Row {
            label: format!("linear ESO + same law, w0 = {:.4}", prm.w0_designed),
            m: r.leso.metrics,
        },
        Row {
            label: format!(
                "ADRC (LESO w0 = {:.4} + PD wc = {})",
                prm.w0_designed, prm.wc
            ),
            m: r.adrc.metrics,
        },
    ]
}

/// States and estimates of a run (Example 1 layout: x1, x2, Delta).
fn states_panels(runs: &[(&str, &SimResult)]) -> Vec<Panel> {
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
                if k == 0 {
                    curves.push(curve(&format!("{} (true)", names[i]), truth, 5));
                }
                curves.push(curve(
                    &format!("{} estimate, {label}", names[i]),
                    col(r, xh_col(r, i)),
                    k,
                ));
            }
            panel(names[i], curves)
        })
        .collect()
}

fn error_panels(runs: &[(&str, &SimResult)], n: usize) -> Vec<Panel> {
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

fn u_panel(runs: &[(&str, &SimResult)], ylabel: &str) -> Panel {
    panel(
        ylabel,
        runs.iter()
            .enumerate()
            .map(|(k, (label, r))| curve(label, col(r, 2), k))
            .collect(),
    )
}

/// `1 / mu_o(t)` with `mu_o = mu_1^k`, `mu_1 = (1 + e^{t/T})/2`: the decay the time-varying
/// gains contribute to `e = M^{-1} z`.
fn inv_mu_o(t: f64, t_o: f64, k: usize) -> f64 {
    let tt = t.min(t_o);
    (2.0 / (1.0 + (tt / t_o).exp())).powi(k as i32)
}

/// The files `reproduce` writes into its output folder, in the order it writes them.
pub const OUTPUTS: [&str; 12] = [
    "fig01-ex1-open-loop-observer.svg",
    "fig02-ex1-states.svg",
    "fig03-ex1-control.svg",
    "fig04-ex1-errors.svg",
    "fig05-ex1-initial-conditions.svg",
    "fig06-ex1-noise-states.svg",
    "fig07-ex1-noise-control.svg",
    "fig08-ex2-tracking.svg",
    "fig09-ex2-torque.svg",
    "fig10-ex3-states.svg",
    "fig11-ex3-zero-dynamics.svg",
    "report.md",
];

/// One output file of [`reproduce`]: its name (one of [`OUTPUTS`]) and its contents.
pub type OutputFile = (&'static str, Vec<u8>);

/// The figures and `report.md` ([`OUTPUTS`], in that order), in memory; the caller writes them.
pub fn reproduce() -> Result<Vec<OutputFile>, Error> {
    let mut files: Vec<OutputFile> = Vec::new();
    let mut fig = |name: &str, title: &str, panels: Vec<Panel>| -> Result<String, Error> {
        let Some(&name) = OUTPUTS.iter().find(|&&o| o == name) else {
            return Err(Error::Numeric {
                origin: name.to_string(),
                what: "internal error: figure missing from OUTPUTS".into(),
            });
        };
        files.push((name, figure(name, title, &panels)?.into_bytes()));
        Ok(name.to_string())
    };
    let designed = load(EX1)?;
    let printed = load(EX1_PRINTED)?;
    let rep_d = ftofc_design_core::design(&designed)?;
    let rep_p = ftofc_design_core::design(&printed)?;
    let num = |e: crate::SimError| Error::Numeric {
        origin: "reproduce".into(),
        what: e.to_string(),
    };
    let prm = Ex1Params {
        w0_printed: matched_bandwidth(&rep_p.observer.l).map_err(num)?,
        w0_designed: matched_bandwidth(&rep_d.observer.l).map_err(num)?,
        wc: 1.0,
    };
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Reproduction of the paper's Examples 1-3\n\n\
         Generated by `ftofc-design reproduce --out docs/reproduction` (deterministic: embedded specs, fixed seeds,\n\
         no timestamps; a test regenerates it and compares byte for byte). Every FT-OFC run below is the\n\
         **macro-generated** observer/controller (`#[ftofc(p = N)]`, `ftofc-design/src/generated.rs`) in the runtime's\n\
         harness (`ftofc_runtime::sim`): explicit Euler for plant and controller, sample-k right-hand sides,\n\
         `dt` from the spec, observer started at zero, `J = ∫ ... dt` (left rectangle rule) and `Σ` = plain sum over\n\
         the samples `k = 0..N-1` (the paper's magnitudes look like sums). Baselines run in the same harness.\n"
    );

    // ---- Example 1: open-loop observer (Fig. 1)
    let o1d = scenario(&designed, None, false)?.run_observer(&designed.origin, |_| 0.0)?;
    let o1p = scenario(&printed, None, false)?.run_observer(&printed.origin, |_| 0.0)?;
    let f1 = fig(
        "fig01-ex1-open-loop-observer.svg",
        "Fig. 1 analog: Example 1 open loop (u = 0), FT-ESO estimates",
        [
            states_panels(&[("designed L", &o1d), ("printed L", &o1p)]),
            error_panels(&[("designed L", &o1d), ("printed L", &o1p)], 3),
        ]
        .concat(),
    )?;
    let t_o = rep_p.observer.t;
    let k = rep_p.observer.k;
    let max_re = |r: &ftofc_design_core::DesignReport| {
        r.observer
            .eigenvalues
            .iter()
            .map(|e| e[0])
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let _ = writeln!(
        md,
        "## Example 1: observer alone (Fig. 1)\n\n\
         Double integrator, `d = (sin t + cos t)/2`, `x(0) = (1, -1)`, `u = 0` (the paper does not state the input of\n\
         its open-loop run), `T_o = {t_o}`, `k = p + m + 1 = {k}`. The run drives the generated type's `observe(y, u)`\n\
         (observer update with the externally applied input, no control law; see `generated::OpenLoop`).\n\n\
         | gains | max Re eig(A_o) | Remark 4 bound -beta_o (exact) | observer conv. (tol 0.05) | J_e |\n|---|---|---|---|---|\n\
         | printed L = (0.5, 25, 5) | {:.4} | {:.4} | {} | {} |\n| designed L = (9, 26, 24) | {:.4} | {:.4} | {} | {} |\n\n![Fig. 1]({f1})\n",
        max_re(&rep_p),
        -rep_p.observer.beta_exact,
        fmt_time(o1p.metrics.convergence_time),
        e(o1p.metrics.j_e),
        max_re(&rep_d),
        -rep_d.observer.beta_exact,
        fmt_time(o1d.metrics.convergence_time),
        e(o1d.metrics.j_e),
    );

    // ---- Example 1 closed loop, x0 = (1, -1)
    let r1 = ex1_runs(&designed, &printed, None, false, &prm)?;
    let runs1: Vec<(&str, &SimResult)> = vec![
        ("FT-OFC printed L", &r1.printed),
        ("FT-OFC designed L", &r1.designed),
        ("FxT-ESO (matched designed)", &r1.fxt),
    ];
    let f2 = fig(
        "fig02-ex1-states.svg",
        "Fig. 2 analog: Example 1 closed loop, states and estimates, x0 = (1, -1)",
        states_panels(&runs1),
    )?;
    let f3 = fig(
        "fig03-ex1-control.svg",
        "Fig. 3 analog: Example 1 control input u",
        vec![u_panel(&runs1, "u")],
    )?;
    let runs_e: Vec<(&str, &SimResult)> = vec![
        ("FT-OFC printed L", &r1.printed),
        ("FT-OFC designed L", &r1.designed),
        ("FxT-ESO (matched designed)", &r1.fxt),
        ("linear ESO (matched designed)", &r1.leso),
    ];
    let f4 = fig(
        "fig04-ex1-errors.svg",
        "Fig. 4 analog: Example 1 estimation errors (log10 |e_i|)",
        error_panels(&runs_e, 3),
    )?;
    let _ = writeln!(
        md,
        "## Example 1: closed loop (Figs. 2-4, Table 1)\n\n\
         Law of SPEC section 5 with `a_1 = 1, k2 = 2, theta = 25, T_c = 5`, `sgn` (no boundary layer). Baselines use the\n\
         same law with `rho = 0` and the **same bandwidth**: `w0 = L_3^(1/3)` (the repeated-pole polynomial with the\n\
         same pole product as the FT-ESO's `L`): w0 = {:.4} for the printed L, {:.4} for the designed L. The\n\
         fixed-time ESO is the bi-limit observer of SPEC section 7 (`a = 1 - 1/(2n)`, `b = 1 + 1/(2n)`,\n\
         `k_i = binom(n,i) w0^i / 2`, equal to the linear gains at unit error). ADRC: the linear ESO of the same `w0`\n\
         plus a PD law with both closed-loop poles at `-wc = -{}` (the sliding surface `a_1 = 1` puts its pole at -1).\n\n\
         ### Table 1 analog: x0 = (1, -1)\n\n{}\n\
         Paper's printed values beside ours (the paper's comparison is its proposed observer vs a fixed-time one; we\n\
         compare ratios because the paper's absolute values match neither our integrals nor our sums):\n\n{}\n\
         ![Fig. 2]({f2})\n\n![Fig. 3]({f3})\n\n![Fig. 4]({f4})\n",
        prm.w0_printed,
        prm.w0_designed,
        prm.wc,
        table(&ex1_rows(&r1, &prm)),
        paper_table(
            [(Some(1.323e7), Some(2.719e7)), (Some(3.834e4), Some(5.99e4)), (Some(9.561e7), Some(2.37e9))],
            &[("printed", &r1.printed.metrics, &r1.fxt_printed.metrics), ("designed", &r1.designed.metrics, &r1.fxt.metrics)]
        ),
    );

    // ---- integrator sensitivity: the same designed run with an RK4 plant
    let mut sc_rk4 = scenario(&designed, None, false)?;
    sc_rk4.config.integrator = Integrator::Rk4;
    let rk4 = sc_rk4.run(&designed.origin)?;
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    let (me, mr) = (&r1.designed.metrics, &rk4.metrics);
    let _ = writeln!(
        md,
        "### Integrator\n\n\
         Every run in this report integrates the plant by explicit Euler (SPEC convention). The same designed-gains run\n\
         with classical RK4 for the plant (`[plant] integrator = \"rk4\"`; the controller is discrete either way, `u` held\n\
         over the step): `J_x` {} vs {} (relative difference {:.1e}), `J_u` {} vs {} ({:.1e}), `J_e` {} vs {} ({:.1e}).\n\
         At `dt = {}` the choice does not change any conclusion.\n",
        e(mr.j_x),
        e(me.j_x),
        rel(mr.j_x, me.j_x),
        e(mr.j_u),
        e(me.j_u),
        rel(mr.j_u, me.j_u),
        e(mr.j_e),
        e(me.j_e),
        rel(mr.j_e, me.j_e),
        sc_rk4.config.dt,
    );

    // ---- why x1 does not settle: the linear ESO's steady-state response to d
    let long = {
        let mut spec = designed.clone();
        if let Some(pl) = spec.plant.as_mut() {
            pl.t_final = 40.0;
        }
        let mut sc = Scenario::new(&spec, &Overrides::default())?;
        sc.config.record_every = 10;
        sc.run(&designed.origin)?
    };
    let x1_late = long
        .trajectory
        .rows()
        .filter(|row| row[0] >= 25.0)
        .map(|row| row[3].abs())
        .fold(0.0, f64::max);
    let (l, a1) = (&rep_d.observer.l, rep_d.controller.a[0]);
    // Delta(j) = (L3 - L1) + j (L2 - 1); |x1 / d|(j) = |j (j + L1)| / (|Delta(j)| |j + a1|)
    let gain_x1 = l[0].hypot(1.0) / ((l[2] - l[0]).hypot(l[1] - 1.0) * a1.hypot(1.0));
    let _ = writeln!(
        md,
        "### Why `x1` does not settle to 0\n\n\
         After `T_o` the FT-ESO is the linear ESO with gains `L`, whose error obeys `Delta(s) e_1 = s d`,\n\
         `e_2 = (s + L_1) e_1`, `Delta(s) = s^3 + L_1 s^2 + L_2 s + L_3`. The `sgn` law holds the *estimated* surface\n\
         `xih_2 + a_1 y = 0`, so the true `x_2 + a_1 x_1 = e_2` and `x_1 = e_2 / (s + a_1)`. For `d = (sin t + cos t)/2`\n\
         (amplitude `1/sqrt 2`, 1 rad/s) the designed gains predict a steady `x_1` amplitude of\n\
         `|x_1/d|(j) / sqrt 2 = {:.4}`; the closed loop run to `t = 40` s measures {:.4} over `t` in [25, 40]\n\
         (`ftofc-design/tests/analytic.rs` asserts the agreement). The observer bandwidth (designed poles), not\n\
         the finite-time design, limits the regulation: faster observer poles shrink it.\n",
        gain_x1 * std::f64::consts::FRAC_1_SQRT_2,
        x1_late,
    );

    // ---- the "< 0.6 s" claim
    let conv = |r: &SimResult| fmt_time(r.metrics.convergence_time);
    let _ = writeln!(
        md,
        "### The \"< 0.6 s\" observer convergence claim is not reproduced\n\n\
         Measured (first time after which every `|e_i| <= 0.05`): printed gains {}, designed gains {}, fixed-time ESO\n\
         matched to the printed gains {}, matched to the designed gains {}. Why the FT-ESO cannot converge in 0.6 s\n\
         with `T_o = 5`: the error is `e = M(t)^(-1) z` with `z' = A_o z + mu_o b S`; the time-varying part\n\
         contributes the factor `1/mu_o(t) = (2/(1 + e^(t/T_o)))^{k}`, which is {:.4} at t = 0.6 s and only {:.4} at\n\
         `t = T_o` (then it stops decreasing: the gains saturate). Everything else must come from `A_o`, whose slowest\n\
         eigenvalue is at Re = {:.4} for the printed `L = (0.5, 25, 5)` (time constant {:.1} s) and {:.4} for the designed\n\
         gains. Moreover `Delta = d(t)` never stops moving (`|S| = |d'| <= 0.71`), so `e_3` keeps a steady residue of\n\
         order `|S| / L_3`, not zero: \"finite time\" here means convergence of `z` up to the `S` term, which the\n\
         paper's tolerance-free claim glosses over. Fig. 4 shows the errors on a log scale. For the designed `L` the\n\
         steady residue is about `|E3/S| |S| = (L_2 / L_3) 0.71 = 0.77` at 1 rad/s, far above the 0.05 tolerance, which is\n\
         why no observer here (ours or a baseline) is ever \"converged\" by that definition.\n\n\
         `J_u` of every run with the sliding law is dominated by the `sgn` chattering: `theta^2 t_f = 25^2 * 10 = 6250`.\n",
        conv(&r1.printed),
        conv(&r1.designed),
        conv(&r1.fxt_printed),
        conv(&r1.fxt),
        inv_mu_o(0.6, t_o, k),
        inv_mu_o(t_o, t_o, k),
        max_re(&rep_p),
        -1.0 / max_re(&rep_p),
        max_re(&rep_d),
    );

    // ---- x0 = (10, -10): Fig. 5, Table 2
    let r2 = ex1_runs(&designed, &printed, Some([10.0, -10.0]), false, &prm)?;
    let f5 = fig(
        "fig05-ex1-initial-conditions.svg",
        "Fig. 5 analog: Example 1, both initial conditions (designed gains)",
        vec![
            panel(
                "x1",
                vec![
                    curve("x0 = (1, -1)", col(&r1.designed, 3), 0),
                    curve("x0 = (10, -10)", col(&r2.designed, 3), 1),
                ],
            ),
            panel(
                "x2",
                vec![
                    curve("x0 = (1, -1)", col(&r1.designed, 4), 0),
                    curve("x0 = (10, -10)", col(&r2.designed, 4), 1),
                ],
            ),
            panel(
                "log10 abs(e3)",
                vec![
                    curve(
                        "x0 = (1, -1)",
                        log_col(&r1.designed, e_col(&r1.designed, 2)),
                        0,
                    ),
                    curve(
                        "x0 = (10, -10)",
                        log_col(&r2.designed, e_col(&r2.designed, 2)),
                        1,
                    ),
                ],
            ),
        ],
    )?;
    let _ = writeln!(
        md,
        "## Example 1: x0 = (10, -10) (Fig. 5, Table 2)\n\n{}\n{}\n![Fig. 5]({f5})\n",
        table(&ex1_rows(&r2, &prm)),
        paper_table(
            [
                (None, None),
                (Some(3.83e6), Some(3.15e7)),
                (Some(9.2e11), Some(1.4e12))
            ],
            &[
                ("printed", &r2.printed.metrics, &r2.fxt_printed.metrics),
                ("designed", &r2.designed.metrics, &r2.fxt.metrics)
            ]
        ),
    );

    // ---- noise: Figs. 6-7, Table 3
    let r3 = ex1_runs(&designed, &printed, None, true, &prm)?;
    let runs3: Vec<(&str, &SimResult)> = vec![
        ("FT-OFC printed L", &r3.printed),
        ("FT-OFC designed L", &r3.designed),
        ("FxT-ESO (matched designed)", &r3.fxt),
    ];
    let f6 = fig(
        "fig06-ex1-noise-states.svg",
        "Fig. 6 analog: Example 1 with measurement noise, states and estimates",
        states_panels(&runs3),
    )?;
    let f7 = fig(
        "fig07-ex1-noise-control.svg",
        "Fig. 7 analog: Example 1 with measurement noise, control input",
        vec![u_panel(&runs3, "u")],
    )?;
    let _ = writeln!(
        md,
        "## Example 1 with measurement noise (Section 6.1: Figs. 6-7, Table 3)\n\n\
         Band-limited white noise on `y`: power {:e}, sample time {} s (variance {:e}), seed {} (the paper does not state its\n\
         noise power). Integrals and sums include the noise's effect on `u` and `e`.\n\n### Table 3 analog\n\n{}\n\
         The paper's noise table is not in our copy (SPEC section 6 lists only the noise-free values).\n\n![Fig. 6]({f6})\n\n![Fig. 7]({f7})\n",
        NOISE.power,
        NOISE.sample_time,
        NOISE.power / NOISE.sample_time,
        NOISE.seed,
        table(&ex1_rows(&r3, &prm)),
    );

    // ---- Example 2
    let ex2 = load(EX2)?;
    let sc2 = scenario(&ex2, None, false)?;
    let ft2 = sc2.run(&ex2.origin)?;
    let smc_params = SmcParams {
        dt: sc2.config.dt,
        ..SmcParams::default()
    };
    let smc2 = run_ctl(
        &sc2,
        &mut QuasiContinuous3Smc::new(smc_params).map_err(num)?,
        &ex2.origin,
    )?;
    let tracking = |r: &SimResult| -> Vec<(f64, f64)> {
        r.trajectory.rows().map(|row| (row[0], row[3])).collect()
    };
    let reference: Vec<(f64, f64)> = ft2
        .trajectory
        .rows()
        .map(|row| (row[0], row[0].cos()))
        .collect();
    let torque = |r: &SimResult| -> Vec<(f64, f64)> {
        r.trajectory
            .rows()
            .map(|row| (row[0], row[2] / ex2.controller.b0.value))
            .collect()
    };
    let f8 = fig(
        "fig08-ex2-tracking.svg",
        "Fig. 8 analog: Example 2 manipulator tracking y_r = cos t",
        vec![
            panel(
                "angle a [rad]",
                vec![
                    curve("y_r = cos t", reference, 5),
                    curve("FT-OFC", tracking(&ft2), 0),
                    curve("3-SMC + Levant", tracking(&smc2), 1),
                ],
            ),
            panel(
                "tracking error y - y_r",
                vec![
                    curve("FT-OFC", col(&ft2, 1), 0),
                    curve("3-SMC + Levant", col(&smc2, 1), 1),
                ],
            ),
        ],
    )?;
    let f9 = fig(
        "fig09-ex2-torque.svg",
        "Fig. 9 analog: Example 2 torque tau = M u",
        vec![panel(
            "tau [N m]",
            vec![
                curve("FT-OFC", torque(&ft2), 0),
                curve("3-SMC + Levant", torque(&smc2), 1),
            ],
        )],
    )?;
    let unc = crate::ManipulatorParams::default()
        .with_seeded_uncertainty(ex2.plant.as_ref().map(|p| p.seed).unwrap_or(0))
        .uncertainty;
    let _ = writeln!(
        md,
        "## Example 2: manipulator tracking (Figs. 8-9)\n\n\
         `M = 32`, `F = 0.8 a' + 1.2 cos(3a)`, gravity **[reading]** `G = 9.81 sin a`, fault `Xi(t - 3) 2 cos(0.8 t)` with\n\
         `Xi(s) = 1 - e^(-s)` after onset, `tau_d = 1.2 sin(0.95 t)`, friction and gravity scaled by `1 + r` with the seeded\n\
         uncertainty `r = {unc:.4}` (seed 1), `a(0) = 0`, `y_r = cos t`. FT-OFC: `specs/example2.toml` (ours; the paper\n\
         does not print its Example 2 gains), `b0 = 1/M`. Comparison: quasi-continuous 3-SMC (Levant) with an order-2\n\
         Levant differentiator, `alpha = {}`, `L = {}` (default tuning: `alpha` dominates `|Delta'|`); both in the same harness\n\
         and step `dt = {}`. Fairness: not matched; the 3-SMC is tuned for a continuous torque, the FT-OFC uses `sgn`.\n\
         Errors and `J_e` for the 3-SMC use its differentiator's estimates `(z0, z1, z2 - u)`. `u` below is the\n\
         normalised control `tau / M`.\n\n{}\n![Fig. 8]({f8})\n\n![Fig. 9]({f9})\n",
        smc_params.alpha,
        smc_params.lipschitz,
        smc_params.dt,
        table(&[Row { label: "FT-OFC (example2.toml)".into(), m: ft2.metrics }, Row { label: "3-SMC + Levant differentiator".into(), m: smc2.metrics }]),
    );

    // ---- Example 3
    let ex3 = load(EX3)?;
    let sc3 = scenario(&ex3, None, false)?;
    let rep3 = ftofc_design_core::design(&ex3)?;
    let ft3 = sc3.run(&ex3.origin)?;
    // The "time-varying exponential approach": Guo and Zhao's time-varying-gain linear ESO,
    // ramped exponentially from bandwidth 1 to the bandwidth matched to our L over the FT-ESO's
    // own horizon T_o, with the linear law u = -k2 y - xih_2 (theta = 0): exponential convergence.
    let w0_3 = matched_bandwidth(&rep3.observer.l).map_err(num)?;
    let ramp3 = GainRamp::between(1.0, w0_3, rep3.observer.t).map_err(num)?;
    let mut law3 = law(&ex3, &rep3)?;
    let (k2_3, theta_3) = (law3.k2, law3.theta);
    (law3.theta, law3.phi) = (0.0, 0.0);
    let tv3 = run_ctl(
        &sc3,
        &mut ramped_eso_sliding(w0_3, ramp3, sc3.config.dt, law3).map_err(num)?,
        &ex3.origin,
    )?;
    let eta = |r: &SimResult| -> Vec<(f64, f64)> {
        r.trajectory
            .rows()
            .map(|row| {
                let h = Ex3::eta(&row[3..6]);
                (h[0], h[1])
            })
            .collect()
    };
    const TV: &str = "TV-gain ESO + linear law";
    let f10 = fig(
        "fig10-ex3-states.svg",
        "Fig. 10 analog: Example 3 states and estimates, FT-OFC vs time-varying exponential approach",
        vec![
            panel(
                "x (FT-OFC)",
                vec![
                    curve("x1", col(&ft3, 3), 0),
                    curve("x2", col(&ft3, 4), 1),
                    curve("x3 = y", col(&ft3, 5), 2),
                ],
            ),
            panel(
                "xi = x3",
                vec![
                    curve("FT-OFC x3", col(&ft3, 5), 0),
                    curve("FT-OFC xih1", col(&ft3, xh_col(&ft3, 0)), 5),
                    curve(&format!("{TV} x3"), col(&tv3, 5), 1),
                ],
            ),
            panel(
                "Delta = -x1 + d",
                vec![
                    curve(
                        "Delta",
                        ft3.trajectory
                            .rows()
                            .map(|row| (row[0], row[xh_col(&ft3, 1)] + row[e_col(&ft3, 1)]))
                            .collect(),
                        5,
                    ),
                    curve("FT-ESO xih2", col(&ft3, xh_col(&ft3, 1)), 0),
                    curve("TV-gain ESO xih2", col(&tv3, xh_col(&tv3, 1)), 1),
                ],
            ),
        ],
    )?;
    let f11 = fig(
        "fig11-ex3-zero-dynamics.svg",
        "Fig. 11 analog: Example 3 control and zero-dynamics phase plane",
        vec![
            u_panel(&[("FT-OFC", &ft3), (TV, &tv3)], "u"),
            Panel {
                ylabel: "eta2 = x2 - x3".into(),
                xlabel: "eta1 = x1".into(),
                curves: vec![
                    curve("FT-OFC eta(t)", eta(&ft3), 0),
                    curve(&format!("{TV} eta(t)"), eta(&tv3), 1),
                ],
            },
        ],
    )?;
    let _ = writeln!(
        md,
        "## Example 3: internal dynamics (Figs. 10-11)\n\n\
         `specs/example3.toml` (ours; the paper does not print its Example 3 gains), `x(0) = (1, -1, 1)`,\n\
         `d = sin(0.8 pi t)`. The zero dynamics `eta = (x1, x2 - x3)` obey `eta' = [[-2, 1], [1, -2]] eta + (0, -x1 x3 - 2 x3 - d)`,\n\
         eigenvalues -1 and -3: once `xi = x3` is held at 0 they decay, driven only by `d`.\n\n\
         Comparison **[reading]**: our copy names only \"a time-varying exponential approach\". We read it as the\n\
         time-varying-gain ESO of Guo and Zhao (injection `i` scaled by `r(t)^i`, `r(t) = min(r_0 e^(a t), 1)`) with a\n\
         linear law, i.e. exponential rather than finite-time convergence: linear ESO of final bandwidth\n\
         `w0 = {w0_3:.4}` (matched to our `L`, same pole product), ramped from bandwidth 1 (`r_0 = {:.4}`, `a = {:.4}` 1/s)\n\
         so that it reaches `w0` at `t = T_o = {}` s, the FT-ESO's own gain horizon; law `u = -k2 y - xih_2` with our\n\
         `k2 = {}` and no switching term (`theta = 0`, `rho = 0`). Fairness: same final observer bandwidth, same linear\n\
         gain, same harness and step; the FT-OFC additionally has `theta = {}`. Measured: the FT-OFC's `J_x` is\n\
         {:.2} times the exponential approach's and its `J_u` {:.2} times (the `sgn` term buys the smaller state\n\
         cost with control effort).\n\n{}\n![Fig. 10]({f10})\n\n![Fig. 11]({f11})\n",
        ramp3.start(),
        ramp3.rate(),
        rep3.observer.t,
        k2_3,
        theta_3,
        ft3.metrics.j_x / tv3.metrics.j_x,
        ft3.metrics.j_u / tv3.metrics.j_u,
        table(&[
            Row { label: "FT-OFC (example3.toml)".into(), m: ft3.metrics },
            Row { label: format!("{TV} (exponential, w0 = {w0_3:.4})"), m: tv3.metrics },
        ]),
    );
    let _ = writeln!(
        md,
        "## What is not reproduced\n\n\
         - The paper's absolute `J` values: neither our integrals nor our plain sums match them (Tables above); the\n\
           ratios proposed/fixed-time are compared instead, and the fixed-time observer is our bi-limit stand-in\n\
           (SPEC section 7), not the comparison paper's exact design.\n\
         - The \"< 0.6 s\" observer convergence (see Example 1).\n\
         - Example 3's comparison controller is our reading of \"a time-varying exponential approach\" (above);\n\
           Example 2's gains and gravity term are our readings.\n"
    );
    files.push(("report.md", md.into_bytes()));
    Ok(files)
}
