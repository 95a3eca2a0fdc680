//! The generated-code dispatch: the per-run concrete types give the bits of the dynamic
//! controller; the open-loop wrapper runs the generated `observe`.

use ftofc_design_core::parse_spec;
use ftofc_sim::generated::{ClosedLoop, Controller, Ftofc2};
use ftofc_sim::scenario::{Overrides, Scenario};
use ftofc_sim::simulate;

fn scenario(text: &str, name: &str) -> Scenario {
    let spec = parse_spec(text, name).unwrap();
    let mut sc = Scenario::new(&spec, &Overrides::default()).unwrap();
    sc.config.t_final = sc.config.t_final.min(2.0);
    sc.config.record_every = 97;
    sc
}

/// The per-run choice of the concrete type gives the bits of the per-sample `match`.
#[test]
fn concrete_dispatch_matches_the_dynamic_controller() {
    for (text, name) in [
        (
            include_str!("../../../specs/example1.toml"),
            "example1.toml",
        ),
        (
            include_str!("../../../specs/example2.toml"),
            "example2.toml",
        ),
        (
            include_str!("../../../specs/example3.toml"),
            "example3.toml",
        ),
    ] {
        let sc = scenario(text, name);
        let fast = sc
            .plant
            .simulate_generated(&sc.design, &sc.disturbance, &sc.x0, &sc.config)
            .unwrap()
            .unwrap();
        let mut ctl = ClosedLoop::<Controller>::new(&sc.design, sc.plant.nominal_gain()).unwrap();
        let slow = simulate(&*sc.plant, &mut ctl, &sc.disturbance, &sc.x0, &sc.config).unwrap();
        assert_eq!(fast, slow, "{name}");
        assert!(fast.trajectory.len() > 10);
    }
}

/// `OpenLoop` is the generated `observe` with the input the plant receives.
#[test]
fn open_loop_runs_the_generated_observe() {
    let sc = scenario(
        include_str!("../../../specs/example1.toml"),
        "example1.toml",
    );
    let v = |t: f64| 0.3 * t.cos();
    let r = sc.run_observer("test", v).unwrap();
    let mut own = Ftofc2::from_design(&sc.design).unwrap();
    let steps = sc.config.steps().unwrap();
    let mut x = [1.0f64, -1.0];
    let dt = sc.config.dt;
    for k in 0..steps {
        let t = k as f64 * dt;
        if k % 97 == 0 {
            // Equal up to the rounding of d(t) (the harness rotates sin/cos, this loop
            // evaluates them).
            let row = r.trajectory.row(k / 97);
            let est = own.estimates();
            let want = x.iter().chain(&est);
            for (got, want) in row[3..8].iter().zip(want) {
                assert!(
                    (got - want).abs() <= 1e-11 * (1.0 + want.abs()),
                    "k {k}: {row:?}"
                );
            }
        }
        own.observe(x[0], v(t));
        let d = (t.sin() + t.cos()) / 2.0;
        x = [x[0] + dt * x[1], x[1] + dt * (v(t) + d)];
    }
}

/// The `f32` dispatch is the `float = f32` generated code: inputs rounded to `f32`, results
/// widened exactly, bit for bit the concrete type's; `step_tracking` is the generated one.
#[test]
fn f32_dispatch_is_the_f32_generated_code() {
    use ftofc_sim::generated::{Controller32, Generated};
    use ftofc_sim::shadow::Ftofc2F32;
    let sc = scenario(
        include_str!("../../../specs/example1.toml"),
        "example1.toml",
    );
    let mut dynamic = Controller32::new(&sc.design).unwrap();
    let mut own = Ftofc2F32::from_design(&sc.design).unwrap();
    let mut f64_dyn = Controller::new(&sc.design).unwrap();
    let mut f64_own = Ftofc2::from_design(&sc.design).unwrap();
    for k in 0..500 {
        let y = 0.8 * (k as f64 * 0.01).cos();
        let u = Generated::step(&mut dynamic, y);
        assert_eq!(u.to_bits(), f64::from(own.step(y as f32)).to_bits(), "{k}");
        let mut xh = [0.0; 3];
        dynamic.estimates_into(&mut xh);
        let want = own.estimates().map(f64::from);
        assert_eq!(xh.map(f64::to_bits), want.map(f64::to_bits));
        let t = Generated::step_tracking(&mut f64_dyn, y, 0.1);
        assert_eq!(t.to_bits(), f64_own.step_tracking(y, 0.1).to_bits());
    }
}
