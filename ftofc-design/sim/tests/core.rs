//! Plants, noise, integrators, metrics and the harness against independently computed values.

use ftofc_sim::{
    simulate, BandLimitedWhite, Chain, DisturbanceSpec, Example3, FixedChain, Integrate,
    Integrator, Manipulator, ManipulatorParams, MetricsAccumulator, Model, OutputFeedback, Plant,
    Signal, SimConfig, SimError,
};
use std::sync::Arc;

/// `u = -gain * y`, estimates all 0.
struct Proportional(f64);

impl OutputFeedback for Proportional {
    fn step(&mut self, y: f64) -> f64 {
        -self.0 * y
    }
    fn estimates(&self, out: &mut [f64]) {
        out.fill(0.0);
    }
    fn reset(&mut self) {}
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn j_x_of_sampled_exponential_matches_geometric_sum_and_integral() {
    // x_k = e^{-t_k}: the rectangle sum is geometric, the integral is (1 - e^{-2T}) / 2.
    let (dt, n) = (1e-3, 5000usize);
    let t_f = n as f64 * dt;
    let mut acc = MetricsAccumulator::new(dt, 0.05);
    for k in 0..n {
        let t = k as f64 * dt;
        acc.push(t, &[(-t).exp()], 0.0, &[0.0]);
    }
    let m = acc.finish();
    let q = (-2.0 * dt).exp();
    let geometric = dt * (1.0 - q.powi(n as i32)) / (1.0 - q);
    assert!(close(m.j_x, geometric, 1e-12), "{} vs {}", m.j_x, geometric);
    let integral = 0.5 * (1.0 - (-2.0 * t_f).exp());
    // Left-rectangle error is about dt/2 * (f(0) - f(T)) < dt.
    assert!(close(m.j_x, integral, dt), "{} vs {}", m.j_x, integral);
    assert!(close(m.sum_x * dt, m.j_x, 1e-15));
}

#[test]
fn harness_metrics_for_proportional_loop_match_closed_form() {
    // x' = u, u = -a x, Euler: x_k = x0 r^k with r = 1 - a dt.
    let (a, dt, t_f, x0) = (2.0, 1e-3, 3.0, 1.5);
    let plant = Chain::new(1, 1.0).unwrap();
    let cfg = SimConfig::new(dt, t_f);
    let r = simulate(
        &plant,
        &mut Proportional(a),
        &DisturbanceSpec::None,
        &[x0],
        &cfg,
    )
    .unwrap();
    let n = 3000;
    let rr = (1.0 - a * dt) * (1.0 - a * dt);
    let sum_x = x0 * x0 * (1.0 - rr.powi(n)) / (1.0 - rr);
    assert_eq!(r.metrics.samples, n as usize);
    assert!(close(r.metrics.sum_x, sum_x, 1e-9 * sum_x));
    assert!(close(r.metrics.sum_u, a * a * sum_x, 1e-9 * sum_x));
    assert!(close(r.metrics.peak_u, a * x0, 1e-12));
    // Continuous-time value int_0^T x0^2 e^{-2at} dt within the Euler/rectangle error.
    let integral = x0 * x0 * (1.0 - (-2.0 * a * t_f).exp()) / (2.0 * a);
    assert!(close(r.metrics.j_x, integral, 10.0 * dt));
    // e = (x - 0, Delta - 0) with Delta = d = 0, so J_e = J_x.
    assert!(close(r.metrics.j_e, r.metrics.j_x, 1e-12));
}

#[test]
fn convergence_time_is_first_sample_after_last_violation() {
    let dt = 1e-3;
    let mut acc = MetricsAccumulator::new(dt, 0.05);
    for k in 0..10_000 {
        let t = k as f64 * dt;
        // e^{-t} <= 0.05 from t = ln 20; a blip at t = 4 s restarts the clock.
        let blip = if k == 4000 { 1.0 } else { 0.0 };
        acc.push(t, &[0.0], 0.0, &[(-t).exp() + blip, 0.0]);
    }
    assert!(close(acc.finish().convergence_time.unwrap(), 4.001, 1e-9));

    let mut acc = MetricsAccumulator::new(dt, 0.05);
    for k in 0..10_000 {
        let t = k as f64 * dt;
        acc.push(t, &[0.0], 0.0, &[(-t).exp()]);
    }
    let expected = (20f64.ln() / dt).ceil() * dt;
    assert!(close(
        acc.finish().convergence_time.unwrap(),
        expected,
        1e-9
    ));

    let mut acc = MetricsAccumulator::new(dt, 0.05);
    acc.push(0.0, &[0.0], 0.0, &[0.0]);
    acc.push(dt, &[0.0], 0.0, &[0.1]);
    assert_eq!(acc.finish().convergence_time, None);
}

#[test]
fn noise_statistics_match_power_over_sample_time() {
    let noise = BandLimitedWhite::new(2e-3, 1e-3, 12345).unwrap();
    let var = noise.variance();
    assert!(close(var, 2.0, 1e-12));
    let n = 200_000u64;
    let xs: Vec<f64> = (0..n).map(|k| noise.sample(k)).collect();
    let nf = n as f64;
    let mean = xs.iter().sum::<f64>() / nf;
    let s2 = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (nf - 1.0);
    // Gaussian: sd(mean) = sqrt(var/N) = 0.0032, sd(s2)/var = sqrt(2/N) = 0.0032; allow 5 sd.
    assert!(mean.abs() < 5.0 * (var / nf).sqrt(), "mean {mean}");
    assert!(
        (s2 / var - 1.0).abs() < 5.0 * (2.0 / nf).sqrt(),
        "variance {s2}"
    );
    // White: lag-1 correlation has sd 1/sqrt(N).
    let lag1 = xs.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / (nf - 1.0) / s2;
    assert!(lag1.abs() < 5.0 / nf.sqrt(), "lag-1 correlation {lag1}");
    // Gaussian shape: P(|x| < sd) = 0.682689, binomial sd 0.00104.
    let inside = xs.iter().filter(|x| x.abs() < var.sqrt()).count() as f64 / nf;
    assert!((inside - 0.682_689).abs() < 0.0052, "inside 1 sd: {inside}");
}

#[test]
fn noise_is_held_for_one_sample_time_and_deterministic() {
    let a = BandLimitedWhite::new(1e-4, 0.01, 7).unwrap();
    let b = BandLimitedWhite::new(1e-4, 0.01, 7).unwrap();
    let c = BandLimitedWhite::new(1e-4, 0.01, 8).unwrap();
    for k in 0..100u64 {
        let t0 = k as f64 * 0.01;
        assert_eq!(a.value(t0), a.value(t0 + 0.0099));
        assert_eq!(a.value(t0), a.sample(k));
        assert_eq!(a.value(t0), b.value(t0));
    }
    assert_ne!(a.value(0.5), c.value(0.5));
    assert_ne!(a.value(0.0), a.value(0.01));
}

#[test]
fn harness_adds_noise_to_measurement_only_and_is_reproducible() {
    let plant = Chain::new(2, 1.0).unwrap();
    let noise = BandLimitedWhite::new(1e-6, 1e-3, 42).unwrap();
    let cfg = SimConfig {
        noise: Some(noise),
        ..SimConfig::new(1e-4, 0.5)
    };
    let run = |cfg: &SimConfig| {
        simulate(
            &plant,
            &mut Proportional(0.0),
            &DisturbanceSpec::Example1,
            &[1.0, -1.0],
            cfg,
        )
        .unwrap()
    };
    let r1 = run(&cfg);
    let r2 = run(&cfg);
    assert_eq!(r1, r2);
    for row in r1.trajectory.rows() {
        // y = x1 + n(t); with u = 0 the state is noise free.
        assert!(close(row[1] - row[3], noise.value(row[0]), 1e-15));
    }
    let other = SimConfig {
        noise: Some(BandLimitedWhite { seed: 43, ..noise }),
        ..cfg
    };
    assert_ne!(run(&other).trajectory, r1.trajectory);
}

/// `x' = -x + d(t)`: has a closed-form solution for `d = sin t`.
struct Leaky;

impl Plant for Leaky {
    fn state_dim(&self) -> usize {
        1
    }
    fn relative_degree(&self) -> usize {
        1
    }
    fn nominal_gain(&self) -> f64 {
        1.0
    }
    fn output(&self, _t: f64, x: &[f64]) -> f64 {
        x[0]
    }
    fn derivative(&self, _t: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]) {
        dx[0] = -x[0] + u + d;
    }
    fn extended_state(&self, _t: f64, x: &[f64], _u: f64, d: f64, out: &mut [f64]) {
        out[0] = x[0];
        out[1] = -x[0] + d;
    }
}

fn integration_error(integrator: Integrator, dt: f64) -> f64 {
    // t_f = 3 s: at 2 s the leading RK4 error term nearly cancels, hiding the order.
    let t_f = 3.0;
    let n = (t_f / dt).round() as usize;
    let mut x = [1.0];
    for k in 0..n {
        integrator.step(&Leaky, k as f64 * dt, dt, 0.0, f64::sin, &mut x);
    }
    // x(t) = (x0 + 1/2) e^{-t} + (sin t - cos t) / 2
    let exact = 1.5 * (-t_f).exp() + 0.5 * (t_f.sin() - t_f.cos());
    (x[0] - exact).abs()
}

#[test]
fn rk4_is_fourth_order_and_euler_first_order() {
    let (e1, e2) = (
        integration_error(Integrator::Rk4, 0.1),
        integration_error(Integrator::Rk4, 0.05),
    );
    let order = (e1 / e2).log2();
    assert!((3.7..4.3).contains(&order), "RK4 observed order {order}");
    assert!(e2 < 1e-6);
    let (e1, e2) = (
        integration_error(Integrator::Euler, 0.01),
        integration_error(Integrator::Euler, 0.005),
    );
    let order = (e1 / e2).log2();
    assert!((0.9..1.1).contains(&order), "Euler observed order {order}");
}

/// `Delta` must equal `(xi_p(t + h) - xi_p(t)) / h - b0 u_plant` (finite difference).
fn check_extended_state<P: Plant + ?Sized>(
    plant: &P,
    t: f64,
    x: &[f64],
    u_plant: f64,
    d: &DisturbanceSpec,
) {
    let p = plant.relative_degree();
    let nx = plant.state_dim();
    let mut xi = [0.0; 9];
    plant.extended_state(t, x, u_plant, d.value(t), &mut xi[..p + 1]);
    assert!(close(xi[0], plant.output(t, x), 1e-15));
    let h = 1e-6;
    let mut x1 = x.to_vec();
    Integrator::Rk4.step(plant, t, h, u_plant, |s| d.value(s), &mut x1);
    let mut xi1 = [0.0; 9];
    plant.extended_state(t + h, &x1, u_plant, d.value(t + h), &mut xi1[..p + 1]);
    for i in 0..p {
        let rate = (xi1[i] - xi[i]) / h;
        let expected = if i + 1 < p {
            xi[i + 1]
        } else {
            plant.nominal_gain() * u_plant + xi[p]
        };
        assert!(
            close(rate, expected, 1e-4 * (1.0 + expected.abs())),
            "xi_{}' = {rate}, expected {expected} (nx = {nx})",
            i + 1
        );
    }
}

#[test]
fn extended_states_are_consistent_with_dynamics() {
    let chain = Chain::new(3, 2.0).unwrap().with_true_gain(2.5).unwrap();
    check_extended_state(
        &chain,
        0.3,
        &[1.0, -2.0, 0.5],
        0.7,
        &DisturbanceSpec::Example1,
    );
    let params = ManipulatorParams::default().with_seeded_uncertainty(3);
    let m = Manipulator::new(params).unwrap();
    check_extended_state(&m, 4.0, &[0.4, -0.3], 5.0, &DisturbanceSpec::None);
    check_extended_state(
        &Example3,
        1.1,
        &[0.5, -1.0, 2.0],
        0.3,
        &DisturbanceSpec::Example3,
    );
    let model: Arc<dyn Model> = Arc::new(Example3);
    check_extended_state(
        &*model,
        0.0,
        &[1.0, 1.0, 1.0],
        -1.0,
        &DisturbanceSpec::Example3,
    );
    // Example 3's printed normal form: Delta = -x1 + d.
    let mut out = [0.0; 2];
    Example3.extended_state(0.25, &[0.5, 9.0, 9.0], 4.0, 0.2, &mut out);
    assert_eq!(out, [9.0, -0.3]);
}

#[test]
fn trajectory_columns_follow_relative_degree() {
    let plant = Chain::new(3, 1.0).unwrap();
    let cfg = SimConfig {
        record_every: 7,
        ..SimConfig::new(0.01, 1.0)
    };
    let r = simulate(
        &plant,
        &mut Proportional(1.0),
        &DisturbanceSpec::None,
        &[1.0, 0.0, 0.0],
        &cfg,
    )
    .unwrap();
    let h = r.trajectory.header();
    assert_eq!(h[..3 + 3 + 4].join(","), "t,y,u,x1,x2,x3,xh1,xh2,xh3,xh4");
    assert_eq!(h.len(), 3 + 3 + 2 * 4);
    assert_eq!(r.trajectory.len(), 100usize.div_ceil(7));
    assert!(close(r.trajectory.row(1)[0], 0.07, 1e-15));
    let mut csv = Vec::new();
    r.trajectory.write_csv(&mut csv).unwrap();
    let text = String::from_utf8(csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 1 + r.trajectory.len());
    assert!(lines[0].starts_with("t,y,u,x1,x2,x3,xh1,xh2,xh3,xh4,e1"));
    let parsed: Vec<f64> = lines[2].split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(parsed, r.trajectory.row(1));
}

#[test]
fn bad_inputs_give_errors_naming_the_field() {
    let msg = |e: SimError| e.to_string();
    // The names are the spec's (one vocabulary): the spec parser rejects unknown ones.
    let e = plant_error("model = \"robot\"");
    assert!(e.contains("plant.model") && e.contains("`robot`") && e.contains("manipulator"));
    let e = plant_error("model = \"chain\"\ndisturbance = \"square\"");
    assert!(e.contains("plant.disturbance") && e.contains("example3"));
    let e = plant_error("model = \"chain\"\ndisturbance = \"sine\"");
    assert!(e.contains("amplitude"));
    let e = plant_error("model = \"chain\"\nintegrator = \"rk5\"");
    assert!(e.contains("plant.integrator"));

    let plant = Chain::new(2, 1.0).unwrap();
    let run = |x0: &[f64], cfg: SimConfig, d: DisturbanceSpec| {
        simulate(&plant, &mut Proportional(1.0), &d, x0, &cfg).unwrap_err()
    };
    let ok = SimConfig::new(0.01, 1.0);
    assert_eq!(
        run(&[1.0, 2.0, 3.0], ok, DisturbanceSpec::None),
        SimError::Length {
            field: "plant.x0",
            expected: 2,
            got: 3
        }
    );
    assert_eq!(
        msg(run(&[1.0], ok, DisturbanceSpec::None)),
        "plant.x0 has length 1, expected 2"
    );
    assert!(msg(run(&[f64::NAN, 0.0], ok, DisturbanceSpec::None)).contains("plant.x0"));
    assert!(msg(run(
        &[1.0, 0.0],
        SimConfig::new(-1.0, 1.0),
        DisturbanceSpec::None
    ))
    .contains("dt"));
    assert!(msg(run(
        &[1.0, 0.0],
        SimConfig::new(0.1, 0.0),
        DisturbanceSpec::None
    ))
    .contains("plant.t_final"));
    let every0 = SimConfig {
        record_every: 0,
        ..ok
    };
    assert!(msg(run(&[1.0, 0.0], every0, DisturbanceSpec::None)).contains("every"));
    let bad_sine = DisturbanceSpec::Sine {
        amplitude: 1.0,
        frequency: -2.0,
        phase: 0.0,
    };
    assert!(msg(run(&[1.0, 0.0], ok, bad_sine)).contains("plant.disturbance.frequency"));
    let noisy = SimConfig {
        noise: Some(BandLimitedWhite {
            power: -1.0,
            sample_time: 0.1,
            seed: 0,
        }),
        ..ok
    };
    assert!(msg(run(&[1.0, 0.0], noisy, DisturbanceSpec::None)).contains("plant.noise.power"));
    assert!(msg(BandLimitedWhite::new(1.0, 0.0, 1).unwrap_err()).contains("sample_time"));
    assert!(msg(Chain::new(9, 1.0).unwrap_err()).contains("plant.p"));
    assert!(msg(Chain::new(2, 0.0).unwrap_err()).contains("plant.b0"));
    let m = ManipulatorParams {
        uncertainty: 1.5,
        ..Default::default()
    };
    assert!(msg(Manipulator::new(m).unwrap_err()).contains("plant.uncertainty"));
}

#[test]
fn divergence_is_reported_not_propagated_as_nan() {
    // u = +1e6 y on x' = u explodes: the harness must stop with an error, not emit inf.
    let plant = Chain::new(1, 1.0).unwrap();
    let err = simulate(
        &plant,
        &mut Proportional(-1e6),
        &DisturbanceSpec::None,
        &[1.0],
        &SimConfig::new(0.1, 100.0),
    )
    .unwrap_err();
    // x_1 = 1 + 0.1e6 = 100001 is inside the bound 1e6 (1 + 1); x_2 = 100001^2 is not.
    assert!(
        matches!(err, SimError::Diverged { t, .. } if t == 0.2),
        "{err}"
    );
}

/// A chain spec (p = 2) whose `[plant]` table is `plant` plus `x0` and `t_final`.
fn plant_spec(plant: &str) -> Result<ftofc_design_core::Spec, ftofc_design_core::Error> {
    let text = format!(
        "name = \"t\"\np = 2\ndt = 1e-3\n[observer]\nT = 1.0\nbandwidth = 3.0\n[controller]\nT = 1.0\n\
         a = [1.0]\nk2 = 1.0\ntheta = 0.5\nphi = 0.2\n[plant]\n{plant}\nx0 = [1.0, -1.0]\nt_final = 0.2\n"
    );
    ftofc_design_core::parse_spec(&text, "t.toml")
}

/// The spec parser's message for a `[plant]` table it refuses.
fn plant_error(plant: &str) -> String {
    plant_spec(plant).unwrap_err().to_string()
}

/// The spec's disturbance and noise tables, as the simulation reads them.
#[test]
fn spec_tables_parse_with_kind_tags() {
    let plant = |s: &str| plant_spec(s).unwrap().plant.unwrap();
    let d = plant("model = \"chain\"\ndisturbance = { kind = \"sine\", amplitude = 2.0, frequency = 3.0, phase = 0.5 }").disturbance;
    assert!(close(d.value(1.0), 2.0 * 3.5f64.sin(), 1e-15));
    let d = plant("model = \"chain\"\ndisturbance = \"example3\"").disturbance;
    assert_eq!(d, DisturbanceSpec::Example3);
    let e = plant_error("model = \"chain\"\ndisturbance = { kind = \"square\" }");
    assert!(e.contains("square"), "{e}");
    let n = plant("model = \"chain\"\nnoise = { kind = \"band_limited_white\", power = 1e-6, sample_time = 0.001, seed = 3 }").noise.unwrap();
    assert_eq!(
        BandLimitedWhite::from_spec(&n),
        BandLimitedWhite::new(1e-6, 1e-3, 3)
    );
    assert_eq!(
        plant("model = \"chain\"\nintegrator = \"rk4\"").integrator,
        Integrator::Rk4
    );
}

/// The chain of order `P` simulated as a [`Chain`] and as a [`FixedChain`] (Euler and RK4,
/// true gain off the nominal one): the compile-time order changes no bit.
fn assert_fixed_chain_matches<const P: usize>() {
    let chain = Chain::new(P, 2.0).unwrap().with_true_gain(2.5).unwrap();
    let fixed: FixedChain<P> = chain.fixed::<P>().unwrap();
    assert!(chain.fixed::<9>().is_none());
    let x0: Vec<f64> = (0..P).map(|i| 1.0 - 0.3 * i as f64).collect();
    for integrator in [Integrator::Euler, Integrator::Rk4] {
        let cfg = SimConfig {
            integrator,
            record_every: 13,
            ..SimConfig::new(1e-3, 0.5)
        };
        let d = DisturbanceSpec::Example1;
        let a = simulate(&chain, &mut Proportional(3.0), &d, &x0, &cfg).unwrap();
        let b = simulate(&fixed, &mut Proportional(3.0), &d, &x0, &cfg).unwrap();
        assert_eq!(a, b, "p = {P}, {integrator:?}");
        assert!(a.metrics.j_x > 0.0);
    }
}

#[test]
fn fixed_chain_is_bit_identical_to_chain() {
    assert_fixed_chain_matches::<1>();
    assert_fixed_chain_matches::<2>();
    assert_fixed_chain_matches::<3>();
    assert_fixed_chain_matches::<4>();
    assert_fixed_chain_matches::<5>();
    assert_fixed_chain_matches::<8>();
}

/// A recording larger than `MAX_RECORDED_VALUES` is refused before the run (it used to abort
/// on the allocation): 1e9 steps of a p = 1 chain, 8 values per row.
#[test]
fn oversized_recording_is_refused_up_front() {
    use ftofc_sim::MAX_RECORDED_VALUES;
    let plant = Chain::new(1, 1.0).unwrap();
    let cfg = SimConfig::new(1e-3, 1e6);
    let e = simulate(
        &plant,
        &mut Proportional(1.0),
        &DisturbanceSpec::None,
        &[1.0],
        &cfg,
    )
    .unwrap_err();
    match e {
        SimError::TooManyRows { rows, row_len } => {
            assert_eq!((rows, row_len), (1_000_000_000, 8));
            assert!(rows * row_len > MAX_RECORDED_VALUES);
        }
        other => panic!("{other}"),
    }
    let msg = e.to_string();
    assert!(
        msg.contains("1000000000 rows") && msg.contains("every"),
        "{msg}"
    );
}

/// Every registered model's plant agrees with the spec's vocabulary: the state count the spec
/// validates `x0` against and the relative degree it requires (see CONTRIBUTING.md, "Adding a
/// plant").
#[test]
fn registered_plants_agree_with_the_spec_models() {
    use ftofc_sim::{build, PlantContext, PlantModel};
    let chain = plant_spec("model = \"chain\"").unwrap();
    // Every registered model, at the relative degree it requires (the chain, which takes the
    // design's, at p = 2).
    for model in PlantModel::ALL {
        let p = model.relative_degree().unwrap_or(2);
        let pl = chain.plant.as_ref().unwrap();
        let cx = PlantContext {
            plant: pl,
            p,
            b0: 1.0,
            uncertainty: None,
        };
        let plant = build(model, &cx).unwrap();
        assert_eq!(plant.state_dim(), model.state_dim(p), "{}", model.name());
        assert_eq!(plant.relative_degree(), p, "{}", model.name());
    }
}
