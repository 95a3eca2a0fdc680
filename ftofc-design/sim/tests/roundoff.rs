//! The `f32` generated observer run beside the `f64` closed loop stays within the round-off
//! bound of docs/MATH.md section 12, and the bound is not vacuous (well below the run's
//! magnitudes).

use ftofc_design_core::parse_spec;
use ftofc_design_core::roundoff::{drift_bound, U_F32, U_F64};
use ftofc_sim::scenario::{Overrides, Scenario};

/// A `p = 4` chain (pole-placed observer, bandwidth controller) with a constant load.
const P4: &str = r#"
name = "p4"
p = 4
m = 0
dt = 1e-3
[observer]
T = 1.0
poles = [-4.0, -5.0, -6.0, -7.0, -8.0]
[controller]
T = 1.0
bandwidth = 2.0
k2 = 2.0
theta = 30.0
phi = 0.05
[plant]
model = "chain"
x0 = [1.0, 0.0, 0.0, 0.0]
t_final = 4.0
disturbance = { kind = "constant", value = 2.0 }
"#;

/// (measured drift, f32 + f64 bound, largest magnitude) of the `f32` observer beside the
/// spec's run.
fn shadowed(text: &str, name: &str, t_final: f64) -> (f64, f64, f64) {
    let spec = parse_spec(text, name).unwrap();
    let mut sc = Scenario::new(&spec, &Overrides::default()).unwrap();
    assert!(sc.report.valid, "{name}: {:?}", sc.report.failed());
    sc.config.t_final = sc.config.t_final.min(t_final);
    // nothing needs recording: the drift is measured during the run
    sc.config.record_every = usize::MAX;
    sc.config.shadow_f32 = Some(sc.report.controller.b0);
    let run = sc.run(name).unwrap();
    let d = run.drift.expect("a shadowed run reports its drift");
    assert_eq!(d.samples, run.metrics.samples);
    // the magnitudes are of the run: |y| at least |y_0| = |x0_1|
    let x0 = sc.x0[0].abs();
    assert!(d.magnitudes[d.magnitudes.len() - 2] >= x0, "{name}");
    let r = &sc.report;
    let c = r.certificates.as_ref().unwrap();
    let o = &r.observer;
    let at = |u| {
        drift_bound(
            &c.sampled,
            &o.gain_polynomials,
            &o.l,
            r.dt,
            u,
            &d.magnitudes,
        )
    };
    let bound = at(U_F32).unwrap() + at(U_F64).unwrap();
    let scale = d.magnitudes.iter().copied().fold(0.0, f64::max);
    (d.deviation, bound, scale)
}

#[test]
fn f32_drift_within_a_non_vacuous_bound() {
    for (text, name, t) in [
        (
            include_str!("../../../specs/example1.toml"),
            "example1",
            3.0,
        ),
        (
            include_str!("../../../specs/examples/dc-motor.toml"),
            "dc-motor",
            2.0,
        ),
        (P4, "p4", 4.0),
    ] {
        let (measured, bound, scale) = shadowed(text, name, t);
        eprintln!("{name}: measured {measured:e}, bound {bound:e}, scale {scale:e}");
        // f32 really differs from f64 (the shadow runs the f32 code) ...
        assert!(measured > 0.0, "{name}");
        // ... by less than the bound ...
        assert!(measured <= bound, "{name}: {measured} > {bound}");
        // ... which is well below the state scale (not vacuous)
        assert!(
            bound < 1e-2 * scale,
            "{name}: bound {bound} vs scale {scale}"
        );
    }
}

/// The drift measured beside the run equals a second method: the recorded run replayed open
/// loop into the generated `f32` type, compared with the recorded `f64` estimates of the next
/// sample (Example 1: `b0 = 1`, no reference, so the replayed `u` is bit for bit the applied one).
#[test]
fn shadow_drift_equals_an_open_loop_replay_of_the_recording() {
    use ftofc_sim::shadow::Ftofc2F32;
    let text = include_str!("../../../specs/example1.toml");
    let spec = parse_spec(text, "example1").unwrap();
    let mut sc = Scenario::new(&spec, &Overrides::default()).unwrap();
    sc.config.t_final = 2.0;
    sc.config.record_every = 1;
    sc.config.shadow_f32 = Some(sc.report.controller.b0);
    let run = sc.run("example1").unwrap();
    let d = run.drift.unwrap();
    let traj = &run.trajectory;
    let nx = 2;
    let xh = |k: usize| &traj.row(k)[3 + nx..3 + nx + 3];
    let mut obs = Ftofc2F32::from_design(&sc.design).unwrap();
    let (mut dev, mut ymax) = (0.0f64, 0.0f64);
    for k in 0..traj.len() - 1 {
        let row = traj.row(k);
        obs.observe(row[1] as f32, row[2] as f32);
        for (a, b) in obs.estimates().iter().zip(xh(k + 1)) {
            dev = dev.max((f64::from(*a) - b).abs());
        }
        ymax = ymax.max(row[1].abs());
    }
    assert!(dev > 0.0);
    assert_eq!(dev, d.deviation);
    assert_eq!(d.samples, traj.len());
    assert_eq!(d.magnitudes[3], ymax.max(traj.row(traj.len() - 1)[1].abs()));
}
