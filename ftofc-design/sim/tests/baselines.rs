//! Baseline observers/controllers in the harness, against properties that hold independently
//! of the implementation (linear error dynamics, exact steady states, limiting cases).

use ftofc_sim::baseline::{
    adrc, fixed_time_eso_sliding, linear_eso_sliding, matched_bandwidth, ramped_eso_sliding, Eso,
    EsoController, GainRamp, Injection, LevantDifferentiator, PdLaw, QuasiContinuous3Smc,
    SlidingLaw, SmcParams,
};
use ftofc_sim::{
    simulate, simulate_observer, Chain, DisturbanceSpec, Manipulator, ManipulatorParams, Signal,
    SimConfig, SimResult, Trajectory,
};

fn example1_law() -> SlidingLaw {
    SlidingLaw::new(vec![1.0], 2.0, 25.0, 0.0).unwrap()
}

fn last(t: &Trajectory) -> &[f64] {
    t.row(t.len() - 1)
}

/// Open-loop observer run on `x'' = u + 0.7` with `u = 0.3 sin t`.
fn observe(eso: &mut Eso, dt: f64, t_f: f64) -> SimResult {
    let plant = Chain::new(2, 1.0).unwrap();
    simulate_observer(
        &plant,
        eso,
        &DisturbanceSpec::constant(0.7),
        &[1.0, -1.0],
        |t| 0.3 * t.sin(),
        &SimConfig::new(dt, t_f),
    )
    .unwrap()
}

#[test]
fn linear_eso_converges_to_constant_disturbance() {
    let mut eso = Eso::linear_bandwidth(2, 10.0, 1e-3).unwrap();
    let r = observe(&mut eso, 1e-3, 10.0);
    let row = last(&r.trajectory);
    // columns: t y u x1 x2 xh1 xh2 xh3 e1 e2 e3
    assert!((row[7] - 0.7).abs() < 1e-9, "xh3 = {}", row[7]);
    for e in &row[8..11] {
        assert!(e.abs() < 1e-9, "e = {e}");
    }
    // Triple pole at -10: |e| falls below 0.05 within a couple of seconds, not at once.
    let tc = r.metrics.convergence_time.unwrap();
    assert!(tc > 0.1 && tc < 3.0, "convergence time {tc}");
}

#[test]
fn adrc_rejects_constant_disturbance() {
    let plant = Chain::new(2, 1.0).unwrap();
    let mut c = adrc(2, 20.0, 3.0, 1e-3).unwrap();
    let cfg = SimConfig::new(1e-3, 15.0);
    let r = simulate(
        &plant,
        &mut c,
        &DisturbanceSpec::constant(0.7),
        &[1.0, -1.0],
        &cfg,
    )
    .unwrap();
    let row = last(&r.trajectory);
    // Equilibrium: x = 0, xh3 = d, u = -d.
    assert!(
        row[3].abs() < 1e-6 && row[4].abs() < 1e-6,
        "x = {:?}",
        &row[3..5]
    );
    assert!((row[7] - 0.7).abs() < 1e-6);
    assert!((row[2] + 0.7).abs() < 1e-6);
}

#[test]
fn linear_eso_error_does_not_depend_on_the_controller() {
    // e' = (A - L c^T) e + b d' is independent of u for a linear ESO with known u.
    let plant = Chain::new(2, 1.0).unwrap();
    let cfg = SimConfig::new(1e-3, 5.0);
    let mut a = adrc(2, 10.0, 2.0, 1e-3).unwrap();
    let mut b = linear_eso_sliding(10.0, 1e-3, example1_law()).unwrap();
    let ra = simulate(
        &plant,
        &mut a,
        &DisturbanceSpec::Example1,
        &[1.0, -1.0],
        &cfg,
    )
    .unwrap();
    let rb = simulate(
        &plant,
        &mut b,
        &DisturbanceSpec::Example1,
        &[1.0, -1.0],
        &cfg,
    )
    .unwrap();
    assert!(
        (ra.metrics.j_u - rb.metrics.j_u).abs() > 1.0,
        "controllers must differ"
    );
    let rel = (ra.metrics.j_e - rb.metrics.j_e).abs() / ra.metrics.j_e;
    assert!(rel < 1e-9, "J_e {} vs {}", ra.metrics.j_e, rb.metrics.j_e);
}

/// Largest `|e_3|` (disturbance-estimate error) over a run.
fn peak_e3(r: &SimResult) -> f64 {
    r.trajectory
        .rows()
        .map(|row| row[10].abs())
        .fold(0.0, f64::max)
}

#[test]
fn a_ramp_that_starts_at_one_is_the_constant_gain_observer() {
    let mut lin = Eso::linear_bandwidth(2, 10.0, 1e-3).unwrap();
    let mut ramped = lin.clone().with_gain_ramp(GainRamp::new(1.0, 3.0).unwrap());
    let (a, b) = (
        observe(&mut lin, 1e-3, 2.0),
        observe(&mut ramped, 1e-3, 2.0),
    );
    assert_eq!(a.trajectory.rows().count(), b.trajectory.rows().count());
    for (ra, rb) in a.trajectory.rows().zip(b.trajectory.rows()) {
        assert_eq!(ra, rb);
    }
}

#[test]
fn gain_ramp_removes_peaking_and_still_converges() {
    // A high-gain ESO started at xih = 0 against x(0) = (1, -1) peaks in xih_3 like w0^2
    // (the initial error in x1 times l_3 / l_1 = w0^2 / 3 for the first instants); starting the
    // ramp at bandwidth 1 keeps the peak near that of a bandwidth-1 observer.
    let w0 = 50.0;
    let mut high = Eso::linear_bandwidth(2, w0, 1e-4).unwrap();
    let mut ramped = high
        .clone()
        .with_gain_ramp(GainRamp::between(1.0, w0, 2.0).unwrap());
    let (h, r) = (
        observe(&mut high, 1e-4, 6.0),
        observe(&mut ramped, 1e-4, 6.0),
    );
    let (ph, pr) = (peak_e3(&h), peak_e3(&r));
    assert!(ph > w0 * w0 / 10.0, "high-gain peak {ph}");
    assert!(pr < ph / 20.0, "ramped peak {pr} vs {ph}");
    // After the ramp (t >= 2) both are the same linear ESO: errors decay to the constant-d
    // steady state e = 0.
    for e in &last(&r.trajectory)[8..11] {
        assert!(e.abs() < 1e-6, "e = {e}");
    }
}

#[test]
fn ramped_observer_with_linear_law_regulates_exponentially() {
    // p = 1 plant x' = u + 0.7, law u = -2 y - xih_2 (theta = 0): after the ramp the loop is
    // linear with poles -2 (plant) and the observer's; x -> 0 and xih_2 -> 0.7.
    let plant = Chain::new(1, 1.0).unwrap();
    let law = SlidingLaw::new(vec![], 2.0, 0.0, 0.0).unwrap();
    let mut c =
        ramped_eso_sliding(5.0, GainRamp::between(1.0, 5.0, 1.0).unwrap(), 1e-3, law).unwrap();
    let r = simulate(
        &plant,
        &mut c,
        &DisturbanceSpec::constant(0.7),
        &[1.0],
        &SimConfig::new(1e-3, 12.0),
    )
    .unwrap();
    let row = last(&r.trajectory);
    // columns: t y u x1 xh1 xh2 e1 e2
    assert!(row[3].abs() < 1e-6, "x = {}", row[3]);
    assert!((row[5] - 0.7).abs() < 1e-6, "xih_2 = {}", row[5]);
    // Exponential, not finite-time: at t = 4 the state is still visibly non-zero (slowest pole -2
    // gives |x| ~ e^-8 ~ 3e-4 at most times a modest constant).
    let at4 = r.trajectory.rows().find(|row| row[0] >= 4.0).unwrap();
    assert!(
        at4[3].abs() > 1e-7 && at4[3].abs() < 1e-1,
        "x(4) = {}",
        at4[3]
    );
}

#[test]
fn bilimit_observer_with_unit_exponents_is_the_linear_one_with_double_gains() {
    let k = vec![15.0, 150.0, 500.0];
    let double: Vec<f64> = k.iter().map(|v| 2.0 * v).collect();
    let mut ft = Eso::new(k, Injection::BiLimit { a: 1.0, b: 1.0 }, 1e-3).unwrap();
    let mut lin = Eso::new(double, Injection::Linear, 1e-3).unwrap();
    let (a, b) = (observe(&mut ft, 1e-3, 3.0), observe(&mut lin, 1e-3, 3.0));
    for (ra, rb) in a.trajectory.rows().zip(b.trajectory.rows()) {
        for (x, y) in ra.iter().zip(rb) {
            assert!((x - y).abs() <= 1e-9 * (1.0 + y.abs()), "{x} vs {y}");
        }
    }
}

#[test]
fn fixed_time_eso_converges_and_controls_example1() {
    let mut eso = Eso::fixed_time_bandwidth(2, 10.0, 1e-3).unwrap();
    let r = observe(&mut eso, 1e-3, 10.0);
    for e in &last(&r.trajectory)[8..11] {
        assert!(e.abs() < 1e-3, "e = {e}");
    }
    let mut c = fixed_time_eso_sliding(10.0, 1e-4, example1_law()).unwrap();
    let r = regulate_example1(&mut c, 0.01);
    assert!(r.metrics.convergence_time.is_some());
}

/// Runs `c` on Example 1 (x0 = (1, -1), 10 s, dt = 1e-4) and asserts `|x_i| < tol` for t >= 9.
fn regulate_example1(c: &mut EsoController, tol: f64) -> SimResult {
    let plant = Chain::new(2, 1.0).unwrap();
    let cfg = SimConfig {
        record_every: 100,
        ..SimConfig::new(1e-4, 10.0)
    };
    let r = simulate(&plant, c, &DisturbanceSpec::Example1, &[1.0, -1.0], &cfg).unwrap();
    for row in r.trajectory.rows().filter(|r| r[0] >= 9.0) {
        assert!(
            row[3].abs() < tol && row[4].abs() < tol,
            "x = {:?}",
            &row[3..5]
        );
    }
    r
}

#[test]
fn linear_eso_with_section5_law_regulates_example1() {
    let mut c = linear_eso_sliding(10.0, 1e-4, example1_law()).unwrap();
    regulate_example1(&mut c, 0.05);
}

#[test]
fn levant_differentiator_recovers_derivatives_of_sine() {
    let dt = 1e-4;
    let mut d = LevantDifferentiator::new(2, 2.0, dt).unwrap();
    let mut worst = [0.0f64; 2];
    for k in 0..100_000 {
        let t = k as f64 * dt;
        if t > 5.0 {
            let z = d.state();
            worst[0] = worst[0].max((z[1] - t.cos()).abs());
            worst[1] = worst[1].max((z[2] + t.sin()).abs());
        }
        d.update(t.sin());
    }
    // Levant's accuracy is O(dt^{(k+1-i)/(k+1)}) for the i-th derivative; measured 5e-5, 7e-4.
    assert!(worst[0] < 5e-4 && worst[1] < 5e-3, "{worst:?}");
}

#[test]
fn third_order_smc_tracks_the_manipulator_reference() {
    let params = ManipulatorParams::default().with_seeded_uncertainty(1);
    let plant = Manipulator::new(params).unwrap();
    let mut smc = QuasiContinuous3Smc::new(SmcParams::default()).unwrap();
    let cfg = SimConfig {
        record_every: 500,
        ..SimConfig::new(1e-4, 15.0)
    };
    let r = simulate(&plant, &mut smc, &DisturbanceSpec::None, &[0.5, 0.0], &cfg).unwrap();
    for row in r.trajectory.rows().filter(|r| r[0] >= 12.0) {
        // y = a - cos t, and the Delta estimate z2 - u.
        assert!(row[1].abs() < 1e-4, "tracking error {}", row[1]);
        assert!(row[10].abs() < 0.02, "Delta estimation error {}", row[10]);
    }
    assert!(r.metrics.peak_u < 20.0);
}

#[test]
fn bandwidth_helpers_match_hand_expansions() {
    // (s + 2)^3 = s^3 + 6 s^2 + 12 s + 8: PD gains on (x1, x2, x3) = (8, 12, 6).
    assert_eq!(PdLaw::bandwidth(3, 2.0).unwrap().gains(), &[8.0, 12.0, 6.0]);
    // (s + 3)^4 = s^4 + 12 s^3 + 54 s^2 + 108 s + 81.
    let eso = Eso::linear_bandwidth(3, 3.0, 1e-3).unwrap();
    assert_eq!(eso.gains(), &[12.0, 54.0, 108.0, 81.0]);
    // Example 1's printed L = (0.5, 25, 5): w0 = 5^{1/3}.
    let w0 = matched_bandwidth(&[0.5, 25.0, 5.0]).unwrap();
    assert!((w0.powi(3) - 5.0).abs() < 1e-12);
}

#[test]
fn bad_baseline_parameters_name_the_field() {
    let msg = |e: ftofc_sim::SimError| e.to_string();
    assert!(
        msg(Eso::new(vec![1.0, -2.0], Injection::Linear, 1e-3).unwrap_err()).contains("observer.L")
    );
    assert!(msg(Eso::new(vec![1.0], Injection::Linear, 1e-3).unwrap_err()).contains("observer.L"));
    let bad_a = Injection::BiLimit { a: 0.5, b: 1.1 };
    assert!(msg(Eso::new(vec![1.0, 1.0, 1.0], bad_a, 1e-3).unwrap_err()).contains("observer.a"));
    let bad_b = Injection::BiLimit { a: 0.9, b: 1.5 };
    assert!(msg(Eso::new(vec![1.0, 1.0, 1.0], bad_b, 1e-3).unwrap_err()).contains("observer.b"));
    assert!(msg(Eso::linear_bandwidth(2, 10.0, 0.0).unwrap_err()).contains("dt"));
    assert!(msg(SlidingLaw::new(vec![1.0], -2.0, 1.0, 0.0).unwrap_err()).contains("controller.k2"));
    assert!(msg(adrc(2, 10.0, f64::NAN, 1e-3).unwrap_err()).contains("controller.wc"));
    let eso = Eso::linear_bandwidth(3, 10.0, 1e-3).unwrap();
    let law = ftofc_sim::baseline::ControlLaw::Sliding(example1_law());
    assert!(EsoController::new(eso, law).is_err());
    assert!(matched_bandwidth(&[]).is_err());
    assert!(msg(GainRamp::new(0.0, 1.0).unwrap_err()).contains("observer.ramp_start"));
    assert!(msg(GainRamp::new(0.5, f64::INFINITY).unwrap_err()).contains("observer.ramp_rate"));
    assert!(msg(GainRamp::between(5.0, 4.0, 1.0).unwrap_err()).contains("below the final"));
    let smc = SmcParams {
        lipschitz: 0.0,
        ..Default::default()
    };
    assert!(msg(QuasiContinuous3Smc::new(smc).unwrap_err()).contains("smc.lipschitz"));
}

#[test]
fn harness_matches_a_hand_written_loop_of_the_same_equations() {
    // Example 1 with LESO (w0 = 10) + docs/MATH.md section 5 law, written out by hand.
    let (dt, steps) = (1e-4, 20_000);
    let (l1, l2, l3) = (30.0, 300.0, 1000.0);
    let (mut x1, mut x2, mut h1, mut h2, mut h3) = (1.0f64, -1.0f64, 0.0f64, 0.0f64, 0.0f64);
    let (mut sx, mut su, mut se) = (0.0, 0.0, 0.0);
    for k in 0..steps {
        let t = k as f64 * dt;
        let d = 0.5 * (t.sin() + t.cos());
        let sigma = h2 + x1;
        let u = -2.0 * sigma - h2 - h3 - 25.0 * sigma.signum();
        sx += x1 * x1 + x2 * x2;
        su += u * u;
        se += (x1 - h1).powi(2) + (x2 - h2).powi(2) + (d - h3).powi(2);
        let e = x1 - h1;
        h1 += dt * (h2 + l1 * e);
        h2 += dt * (h3 + u + l2 * e);
        h3 += dt * (l3 * e);
        let (n1, n2) = (x1 + dt * x2, x2 + dt * (u + d));
        x1 = n1;
        x2 = n2;
    }
    let plant = Chain::new(2, 1.0).unwrap();
    let mut c = linear_eso_sliding(10.0, dt, example1_law()).unwrap();
    let cfg = SimConfig::new(dt, steps as f64 * dt);
    let r = simulate(
        &plant,
        &mut c,
        &DisturbanceSpec::Example1,
        &[1.0, -1.0],
        &cfg,
    )
    .unwrap();
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(
        rel(r.metrics.sum_x, sx) < 1e-9,
        "{} vs {sx}",
        r.metrics.sum_x
    );
    assert!(
        rel(r.metrics.sum_u, su) < 1e-9,
        "{} vs {su}",
        r.metrics.sum_u
    );
    assert!(
        rel(r.metrics.sum_e, se) < 1e-9,
        "{} vs {se}",
        r.metrics.sum_e
    );
}
