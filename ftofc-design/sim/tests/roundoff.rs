//! The `f32` generated observer replayed on recorded runs stays within the round-off bound of
//! docs/MATH.md section 12, and the bound is not vacuous (well below the run's magnitudes).

use ftofc_design_core::parse_spec;
use ftofc_design_core::roundoff::{drift_bound, U_F32, U_F64};
use ftofc_sim::replay::replay_f32;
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

/// (measured drift, f32 + f64 bound, largest magnitude) of the replay of the spec's run.
fn replay(text: &str, name: &str, t_final: f64) -> (f64, f64, f64) {
    let spec = parse_spec(text, name).unwrap();
    let mut sc = Scenario::new(&spec, &Overrides::default()).unwrap();
    assert!(sc.report.valid, "{name}: {:?}", sc.report.failed());
    sc.config.t_final = sc.config.t_final.min(t_final);
    sc.config.record_every = 1;
    let run = sc.run(name).unwrap();
    let d = replay_f32(
        &sc.design,
        &run.trajectory,
        sc.plant.nominal_gain(),
        sc.report.controller.b0,
        sc.config.observer_start,
    )
    .unwrap();
    assert_eq!(d.samples, run.trajectory.len());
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
        let (measured, bound, scale) = replay(text, name, t);
        eprintln!("{name}: measured {measured:e}, bound {bound:e}, scale {scale:e}");
        // f32 really differs from f64 (the replay runs the f32 code) ...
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
