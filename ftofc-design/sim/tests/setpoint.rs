//! The harness side of issue 14: Example 2 runs on the generated `step_trajectory` with the
//! reference `y_r = cos t` supplied by the harness, and `plant.observer_start = "measured"`
//! starts the generated observer with `reset_to(y_0)`.

use ftofc_design_core::parse_spec;
use ftofc_sim::generated::Ftofc2;
use ftofc_sim::scenario::{Overrides, Scenario};
use ftofc_sim::{Manipulator, ManipulatorParams, Plant};

fn scenario(text: &str, name: &str, t_final: f64) -> Scenario {
    let spec = parse_spec(text, name).unwrap();
    let mut sc = Scenario::new(&spec, &Overrides::default()).unwrap();
    sc.config.t_final = t_final;
    sc
}

/// Example 2 through the harness is, bit for bit, a plain loop that calls the generated
/// `step_trajectory(a, [cos t, -sin t, -cos t])` on the manipulator (Euler), and it tracks.
#[test]
fn example2_is_the_generated_step_trajectory_on_the_raw_angle() {
    let text = include_str!("../../../specs/example2.toml");
    let sc = scenario(text, "example2.toml", 3.0);
    let run = sc.run("example2").unwrap();
    let m = Manipulator::new(
        ManipulatorParams::default()
            .with_seeded_uncertainty(parse_spec(text, "e").unwrap().plant.unwrap().seed),
    )
    .unwrap();
    let mut ctl = Ftofc2::from_design(&sc.design).unwrap();
    let (dt, b0) = (sc.config.dt, m.nominal_gain());
    let mut x = [0.0f64, 0.0];
    for (k, row) in run.trajectory.rows().enumerate() {
        let t = k as f64 * dt;
        let (s, c) = (t.sin(), t.cos());
        let tau = ctl.step_trajectory(x[0], [c, -s, -c]);
        // Recorded: the tracking error as y, the normalised control b0 tau.
        assert_eq!(row[1].to_bits(), (x[0] - c).to_bits(), "y at sample {k}");
        assert_eq!(row[2].to_bits(), (tau * b0).to_bits(), "u at sample {k}");
        let mut dx = [0.0; 2];
        m.derivative(t, &x, tau, 0.0, &mut dx);
        x = [x[0] + dt * dx[0], x[1] + dt * dx[1]];
    }
    // Tracks cos t from a = 0 (error 1 at t = 0; T_c = 2 s).
    let last = run.trajectory.row(run.trajectory.len() - 1);
    assert!(last[1].abs() < 0.02, "tracking error {} at 3 s", last[1]);
}

const CHAIN: &str =
    "name = \"start\"\np = 2\ndt = 1e-3\n[observer]\nT = 0.5\npoles = [-4.0, -5.0, -6.0]\n\
    [controller]\nT = 0.5\na = [2.0]\nk2 = 2.0\ntheta = 0.5\nphi = 0.05\n\
    [plant]\nmodel = \"chain\"\nx0 = [0.8, 0.0]\nt_final = 0.01\n";

/// `observer_start = "measured"`: the disturbance estimate after the first sample is exactly
/// 0 (zero innovation), against `dt g_3(0) y_0` from the zero start.
#[test]
fn measured_observer_start_is_the_generated_reset_to() {
    let zero = scenario(CHAIN, "zero.toml", 0.01).run("zero").unwrap();
    let text = CHAIN.replace(
        "t_final = 0.01\n",
        "t_final = 0.01\nobserver_start = \"measured\"\n",
    );
    let measured = scenario(&text, "measured.toml", 0.01)
        .run("measured")
        .unwrap();
    // Row layout t, y, u, x1, x2, xh1, xh2, xh3, ...: the estimates before sample k.
    let (z1, m1) = (zero.trajectory.row(1), measured.trajectory.row(1));
    assert_eq!(m1[7], 0.0);
    assert!(z1[7].abs() > 0.1, "{}", z1[7]);
    // The first control is the same (the law reads y, not xih_1).
    assert_eq!(zero.trajectory.row(0)[2], measured.trajectory.row(0)[2]);
    // And the generated reset_to by hand gives the same run.
    let sc = scenario(&text, "measured.toml", 0.01);
    let mut ctl = Ftofc2::from_design(&sc.design).unwrap();
    ctl.reset_to(0.8);
    let u0 = ctl.step(0.8);
    assert_eq!(u0, measured.trajectory.row(0)[2]);
    assert_eq!(ctl.estimates()[2], m1[7]);
}
