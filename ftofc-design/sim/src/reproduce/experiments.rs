//! The reproduction's experiments, one function each: every one runs its closed loops, draws
//! its figures into the [`Report`] and sets the template values of its section of
//! `report.md`.

use super::output::Report;
use super::plot::{
    col, curve, e_col, error_panels, log_col, panel, states_panels, u_panel, xh_col, Panel,
};
use super::tables::{e, paper_table, table, Row};
use crate::baseline::{
    adrc, fixed_time_eso_sliding, linear_eso_sliding, matched_bandwidth, ramped_eso_sliding,
    GainRamp, QuasiContinuous3Smc, SlidingLaw, SmcParams,
};
use crate::scenario::{fmt_time, Overrides, Scenario};
use crate::{
    simulate, Example3 as Ex3, Integrator, ManipulatorParams, OutputFeedback, SimError, SimResult,
};
use ftofc_design_core::spec::NoiseSpec;
use ftofc_design_core::{design, DesignReport, Error, Spec};

/// Rows recorded per run (every `N / ROWS` steps) for the figures.
const ROWS: usize = 1000;
/// Measurement noise of Section 6.1 (the paper does not state its power): variance
/// `power / sample_time = 1e-6`, i.e. a standard deviation of 1e-3 on `y`.
pub(super) const NOISE: NoiseSpec = NoiseSpec {
    power: 1e-9,
    sample_time: 1e-3,
    seed: 2024,
};

/// A [`SimError`] of the reproduction as a numeric error.
fn num(e: SimError) -> Error {
    Error::Numeric {
        origin: "reproduce".into(),
        what: e.to_string(),
    }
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

pub(super) fn scenario(spec: &Spec, x0: Option<[f64; 2]>, noise: bool) -> Result<Scenario, Error> {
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
pub(super) struct Ex1Runs {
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

fn law(spec: &Spec, report: &DesignReport) -> Result<SlidingLaw, Error> {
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
    let num = |e: SimError| Error::Numeric {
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

/// `1 / mu_o(t)` with `mu_o = mu_1^k`, `mu_1 = (1 + e^{t/T})/2`: the decay the time-varying
/// gains contribute to `e = M^{-1} z`.
fn inv_mu_o(t: f64, t_o: f64, k: usize) -> f64 {
    let tt = t.min(t_o);
    (2.0 / (1.0 + (tt / t_o).exp())).powi(k as i32)
}

/// Example 1's two gain sets (designed, printed) and the baselines' matched bandwidths.
pub(super) struct Ex1 {
    designed: Spec,
    printed: Spec,
    rep_d: DesignReport,
    rep_p: DesignReport,
    prm: Ex1Params,
}

/// The slowest observer eigenvalue's real part.
fn max_re(r: &DesignReport) -> f64 {
    r.observer
        .eigenvalues
        .iter()
        .map(|e| e[0])
        .fold(f64::NEG_INFINITY, f64::max)
}

impl Ex1 {
    /// Designs both specs and matches the baselines' bandwidths to their `L`.
    pub(super) fn new(designed: Spec, printed: Spec) -> Result<Self, Error> {
        let rep_d = design(&designed)?;
        let rep_p = design(&printed)?;
        let prm = Ex1Params {
            w0_printed: matched_bandwidth(&rep_p.observer.l).map_err(num)?,
            w0_designed: matched_bandwidth(&rep_d.observer.l).map_err(num)?,
            wc: 1.0,
        };
        Ok(Self {
            designed,
            printed,
            rep_d,
            rep_p,
            prm,
        })
    }

    /// The six Example 1 runs of one initial condition / noise setting.
    fn runs(&self, x0: Option<[f64; 2]>, noise: bool) -> Result<Ex1Runs, Error> {
        ex1_runs(&self.designed, &self.printed, x0, noise, &self.prm)
    }
}

/// Fig. 1: the FT-ESO alone, open loop (`u = 0`).
pub(super) fn open_loop_observer(r: &mut Report, ex: &Ex1) -> Result<(), Error> {
    let o1d = scenario(&ex.designed, None, false)?.run_observer(&ex.designed.origin, |_| 0.0)?;
    let o1p = scenario(&ex.printed, None, false)?.run_observer(&ex.printed.origin, |_| 0.0)?;
    r.figure(
        "fig01-ex1-open-loop-observer.svg",
        "Fig. 1 analog: Example 1 open loop (u = 0), FT-ESO estimates",
        [
            states_panels(&[("designed L", &o1d), ("printed L", &o1p)]),
            error_panels(&[("designed L", &o1d), ("printed L", &o1p)], 3),
        ]
        .concat(),
    )?;
    r.set("t_o", ex.rep_p.observer.t);
    r.set("k", ex.rep_p.observer.k);
    r.set("maxre_p", format!("{:.4}", max_re(&ex.rep_p)));
    r.set("beta_p", format!("{:.4}", -ex.rep_p.observer.beta_exact));
    r.set("conv_p", fmt_time(o1p.metrics.convergence_time));
    r.set("je_p", e(o1p.metrics.j_e));
    r.set("maxre_d", format!("{:.4}", max_re(&ex.rep_d)));
    r.set("beta_d", format!("{:.4}", -ex.rep_d.observer.beta_exact));
    r.set("conv_d", fmt_time(o1d.metrics.convergence_time));
    r.set("je_d", e(o1d.metrics.j_e));
    Ok(())
}

/// Figs. 2-4 and Table 1: the closed loop from `x0 = (1, -1)`; returns the runs (later
/// sections compare against them).
pub(super) fn closed_loop(r: &mut Report, ex: &Ex1) -> Result<Ex1Runs, Error> {
    let r1 = ex.runs(None, false)?;
    let runs1: Vec<(&str, &SimResult)> = vec![
        ("FT-OFC printed L", &r1.printed),
        ("FT-OFC designed L", &r1.designed),
        ("FxT-ESO (matched designed)", &r1.fxt),
    ];
    r.figure(
        "fig02-ex1-states.svg",
        "Fig. 2 analog: Example 1 closed loop, states and estimates, x0 = (1, -1)",
        states_panels(&runs1),
    )?;
    r.figure(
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
    r.figure(
        "fig04-ex1-errors.svg",
        "Fig. 4 analog: Example 1 estimation errors (log10 |e_i|)",
        error_panels(&runs_e, 3),
    )?;
    let prm = &ex.prm;
    r.set("w0_printed", format!("{:.4}", prm.w0_printed));
    r.set("w0_designed", format!("{:.4}", prm.w0_designed));
    r.set("wc", prm.wc);
    r.set("table1", table(&ex1_rows(&r1, prm)));
    r.set(
        "paper1",
        paper_table(
            [
                (Some(1.323e7), Some(2.719e7)),
                (Some(3.834e4), Some(5.99e4)),
                (Some(9.561e7), Some(2.37e9)),
            ],
            &[
                ("printed", &r1.printed.metrics, &r1.fxt_printed.metrics),
                ("designed", &r1.designed.metrics, &r1.fxt.metrics),
            ],
        ),
    );
    Ok(r1)
}

/// The same designed run with an RK4 plant: the integrator's effect on the indices.
pub(super) fn integrator(r: &mut Report, ex: &Ex1, r1: &Ex1Runs) -> Result<(), Error> {
    let mut sc_rk4 = scenario(&ex.designed, None, false)?;
    sc_rk4.config.integrator = Integrator::Rk4;
    let rk4 = sc_rk4.run(&ex.designed.origin)?;
    let rel = |a: f64, b: f64| format!("{:.1e}", (a - b).abs() / b.abs());
    let (me, mr) = (&r1.designed.metrics, &rk4.metrics);
    r.set("rk4_jx", e(mr.j_x));
    r.set("euler_jx", e(me.j_x));
    r.set("rel_jx", rel(mr.j_x, me.j_x));
    r.set("rk4_ju", e(mr.j_u));
    r.set("euler_ju", e(me.j_u));
    r.set("rel_ju", rel(mr.j_u, me.j_u));
    r.set("rk4_je", e(mr.j_e));
    r.set("euler_je", e(me.j_e));
    r.set("rel_je", rel(mr.j_e, me.j_e));
    r.set("dt1", sc_rk4.config.dt);
    Ok(())
}

/// Why `x1` does not settle: the linear ESO's steady response to `d`, predicted and measured
/// over a 40 s run.
pub(super) fn steady_state(r: &mut Report, ex: &Ex1) -> Result<(), Error> {
    let long = {
        let mut spec = ex.designed.clone();
        if let Some(pl) = spec.plant.as_mut() {
            pl.t_final = 40.0;
        }
        let mut sc = Scenario::new(&spec, &Overrides::default())?;
        sc.config.record_every = 10;
        sc.run(&ex.designed.origin)?
    };
    let x1_late = long
        .trajectory
        .rows()
        .filter(|row| row[0] >= 25.0)
        .map(|row| row[3].abs())
        .fold(0.0, f64::max);
    let (l, a1) = (&ex.rep_d.observer.l, ex.rep_d.controller.a[0]);
    // Delta(j) = (L3 - L1) + j (L2 - 1); |x1 / d|(j) = |j (j + L1)| / (|Delta(j)| |j + a1|)
    let gain_x1 = l[0].hypot(1.0) / ((l[2] - l[0]).hypot(l[1] - 1.0) * a1.hypot(1.0));
    r.set(
        "gain_x1",
        format!("{:.4}", gain_x1 * std::f64::consts::FRAC_1_SQRT_2),
    );
    r.set("x1_late", format!("{x1_late:.4}"));
    Ok(())
}

/// The "< 0.6 s" convergence claim: measured convergence times and the `1/mu_o` bound.
pub(super) fn convergence_claim(r: &mut Report, ex: &Ex1, r1: &Ex1Runs) {
    let conv = |r: &SimResult| fmt_time(r.metrics.convergence_time);
    let (t_o, k) = (ex.rep_p.observer.t, ex.rep_p.observer.k);
    r.set("conv_printed", conv(&r1.printed));
    r.set("conv_designed", conv(&r1.designed));
    r.set("conv_fxt_printed", conv(&r1.fxt_printed));
    r.set("conv_fxt", conv(&r1.fxt));
    r.set("inv_mu_06", format!("{:.4}", inv_mu_o(0.6, t_o, k)));
    r.set("inv_mu_to", format!("{:.4}", inv_mu_o(t_o, t_o, k)));
    r.set("tau_p", format!("{:.1}", -1.0 / max_re(&ex.rep_p)));
}

/// Fig. 5 and Table 2: the closed loop from `x0 = (10, -10)`.
pub(super) fn initial_conditions(r: &mut Report, ex: &Ex1, r1: &Ex1Runs) -> Result<(), Error> {
    let r2 = ex.runs(Some([10.0, -10.0]), false)?;
    let both = |label: &str, j: fn(&SimResult) -> Vec<(f64, f64)>| {
        panel(
            label,
            vec![
                curve("x0 = (1, -1)", j(&r1.designed), 0),
                curve("x0 = (10, -10)", j(&r2.designed), 1),
            ],
        )
    };
    r.figure(
        "fig05-ex1-initial-conditions.svg",
        "Fig. 5 analog: Example 1, both initial conditions (designed gains)",
        vec![
            both("x1", |r| col(r, 3)),
            both("x2", |r| col(r, 4)),
            both("log10 abs(e3)", |r| log_col(r, e_col(r, 2))),
        ],
    )?;
    r.set("table2", table(&ex1_rows(&r2, &ex.prm)));
    r.set(
        "paper2",
        paper_table(
            [
                (None, None),
                (Some(3.83e6), Some(3.15e7)),
                (Some(9.2e11), Some(1.4e12)),
            ],
            &[
                ("printed", &r2.printed.metrics, &r2.fxt_printed.metrics),
                ("designed", &r2.designed.metrics, &r2.fxt.metrics),
            ],
        ),
    );
    Ok(())
}

/// Figs. 6-7 and Table 3: Example 1 with measurement noise.
pub(super) fn noise(r: &mut Report, ex: &Ex1) -> Result<(), Error> {
    let r3 = ex.runs(None, true)?;
    let runs3: Vec<(&str, &SimResult)> = vec![
        ("FT-OFC printed L", &r3.printed),
        ("FT-OFC designed L", &r3.designed),
        ("FxT-ESO (matched designed)", &r3.fxt),
    ];
    r.figure(
        "fig06-ex1-noise-states.svg",
        "Fig. 6 analog: Example 1 with measurement noise, states and estimates",
        states_panels(&runs3),
    )?;
    r.figure(
        "fig07-ex1-noise-control.svg",
        "Fig. 7 analog: Example 1 with measurement noise, control input",
        vec![u_panel(&runs3, "u")],
    )?;
    r.set("noise_power", format!("{:e}", NOISE.power));
    r.set("noise_ts", NOISE.sample_time);
    r.set(
        "noise_var",
        format!("{:e}", NOISE.power / NOISE.sample_time),
    );
    r.set("noise_seed", NOISE.seed);
    r.set("table3", table(&ex1_rows(&r3, &ex.prm)));
    Ok(())
}

/// Figs. 8-9: Example 2's manipulator, FT-OFC against the quasi-continuous 3-SMC.
pub(super) fn example2(r: &mut Report, ex2: &Spec) -> Result<(), Error> {
    let sc2 = scenario(ex2, None, false)?;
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
    r.figure(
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
    r.figure(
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
    let unc = ManipulatorParams::default()
        .with_seeded_uncertainty(ex2.plant.as_ref().map(|p| p.seed).unwrap_or(0))
        .uncertainty;
    r.set("unc", format!("{unc:.4}"));
    r.set("smc_alpha", smc_params.alpha);
    r.set("smc_l", smc_params.lipschitz);
    r.set("smc_dt", smc_params.dt);
    r.set(
        "table_ex2",
        table(&[
            Row {
                label: "FT-OFC (example2.toml)".into(),
                m: ft2.metrics,
            },
            Row {
                label: "3-SMC + Levant differentiator".into(),
                m: smc2.metrics,
            },
        ]),
    );
    Ok(())
}

/// The comparison of Example 3 (our reading of "a time-varying exponential approach"): Guo and
/// Zhao's time-varying-gain linear ESO, ramped exponentially from bandwidth 1 to the bandwidth
/// matched to our `L` over the FT-ESO's own horizon `T_o`, with the linear law
/// `u = -k2 y - xih_2` (`theta = 0`): exponential convergence. Returns the run and its
/// parameters `(w0, ramp, k2, theta of our law)`.
fn example3_baseline(
    ex3: &Spec,
    rep3: &DesignReport,
    sc3: &Scenario,
) -> Result<(SimResult, f64, GainRamp, f64, f64), Error> {
    let w0_3 = matched_bandwidth(&rep3.observer.l).map_err(num)?;
    let ramp3 = GainRamp::between(1.0, w0_3, rep3.observer.t).map_err(num)?;
    let mut law3 = law(ex3, rep3)?;
    let (k2_3, theta_3) = (law3.k2, law3.theta);
    (law3.theta, law3.phi) = (0.0, 0.0);
    let tv3 = run_ctl(
        sc3,
        &mut ramped_eso_sliding(w0_3, ramp3, sc3.config.dt, law3).map_err(num)?,
        &ex3.origin,
    )?;
    Ok((tv3, w0_3, ramp3, k2_3, theta_3))
}

/// The zero dynamics `eta(t)` of an Example 3 run, as `(eta1, eta2)` points.
fn eta(r: &SimResult) -> Vec<(f64, f64)> {
    r.trajectory
        .rows()
        .map(|row| {
            let h = Ex3::eta(&row[3..6]);
            (h[0], h[1])
        })
        .collect()
}

/// Figs. 10-11: Example 3's internal dynamics, FT-OFC against the exponential approach.
pub(super) fn example3(r: &mut Report, ex3: &Spec) -> Result<(), Error> {
    const TV: &str = "TV-gain ESO + linear law";
    let sc3 = scenario(ex3, None, false)?;
    let rep3 = design(ex3)?;
    let ft3 = sc3.run(&ex3.origin)?;
    let (tv3, w0_3, ramp3, k2_3, theta_3) = example3_baseline(ex3, &rep3, &sc3)?;
    r.figure(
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
    r.figure(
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
    r.set("w0_3", format!("{w0_3:.4}"));
    r.set("ramp_r0", format!("{:.4}", ramp3.start()));
    r.set("ramp_a", format!("{:.4}", ramp3.rate()));
    r.set("t_o3", rep3.observer.t);
    r.set("k2_3", k2_3);
    r.set("theta_3", theta_3);
    r.set(
        "ratio_jx",
        format!("{:.2}", ft3.metrics.j_x / tv3.metrics.j_x),
    );
    r.set(
        "ratio_ju",
        format!("{:.2}", ft3.metrics.j_u / tv3.metrics.j_u),
    );
    r.set(
        "table_ex3",
        table(&[
            Row {
                label: "FT-OFC (example3.toml)".into(),
                m: ft3.metrics,
            },
            Row {
                label: format!("{TV} (exponential, w0 = {w0_3:.4})"),
                m: tv3.metrics,
            },
        ]),
    );
    Ok(())
}
