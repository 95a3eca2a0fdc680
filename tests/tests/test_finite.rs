//! From finite inputs the outputs stay finite: 1e7 closed-loop steps of Example 1 (gains
//! designed at compile time from specs/example1.toml), also with x0 = (10, -10), and 1e6
//! open-loop `observe` steps with large, wild inputs.

use ftofc_runtime::ftofc;

#[ftofc(p = 2, spec = "../specs/example1.toml")]
struct Loop;

fn run(x0: [f64; 2], steps: u32) -> (f64, [f64; 2]) {
    let mut c = Loop::new();
    let dt = Loop::DESIGN.dt();
    let mut x = x0;
    let mut peak = 0.0f64;
    for k in 0..steps {
        let u = c.step(x[0]);
        assert!(u.is_finite(), "u at k = {k}");
        peak = peak.max(u.abs());
        let t = f64::from(k) * dt;
        x = [
            x[0] + dt * x[1],
            x[1] + dt * (u + (t.sin() + t.cos()) / 2.0),
        ];
    }
    assert!(c.estimates().iter().all(|v| v.is_finite()));
    assert_eq!(c.nonfinite_count(), 0);
    (peak, x)
}

#[test]
fn ten_million_steps_stay_finite_and_regulate() {
    let (peak, x) = run([1.0, -1.0], 10_000_000);
    // 1000 s of simulated time: the state stays in the band the constant-gain observer's lag
    // on the sinusoidal disturbance allows (|x1| ~ 0.15 here), |u| <= theta + linear terms.
    assert!(
        x[0].abs() < 0.5 && x[1].abs() < 0.5 && peak < 1e3,
        "x = {x:?}, peak |u| = {peak}"
    );
}

#[test]
fn large_initial_state_stays_finite() {
    let (_, x) = run([10.0, -10.0], 200_000);
    assert!(x[0].abs() < 0.5, "x = {x:?}");
}

#[test]
fn embedded_design_is_example1() {
    let d = Loop::DESIGN;
    assert_eq!(
        (d.p(), d.dt(), d.t_o(), d.t_c(), d.k2(), d.theta()),
        (2, 1e-4, 5.0, 5.0, 2.0, 25.0)
    );
    // Poles -2, -3, -4: (s+2)(s+3)(s+4) = s^3 + 9 s^2 + 26 s + 24.
    assert_eq!(d.l(), &[9.0, 26.0, 24.0]);
    // docs/MATH.md section 4: at t = 0 (x = 1) every polynomial is finite; after T_o the gains are L.
    assert!(d.gain_polynomial(2).iter().all(|c| c.is_finite()));
}

#[test]
fn open_loop_observation_with_wild_inputs_stays_finite() {
    // observe(y, u) for a plant the observer does not control: |u| up to 1e3, y far from zero.
    let mut c = Loop::new();
    let dt = Loop::DESIGN.dt();
    let mut x = [10.0f64, -10.0];
    for k in 0..1_000_000u32 {
        let t = f64::from(k) * dt;
        let u = 1e3 * (7.0 * t).sin() * (0.3 * t).cos();
        c.observe(x[0], u);
        assert!(c.estimates().iter().all(|v| v.is_finite()), "k = {k}");
        // A stable plant (x1'' = -x1 - x2 + u / 100) driven by the same input.
        x = [x[0] + dt * x[1], x[1] + dt * (-x[0] - x[1] + u / 100.0)];
        let _ = c.control(x[0]);
    }
    assert_eq!(c.nonfinite_count(), 0);
    assert!(c.last_u().is_finite() && c.control(x[0]).is_finite());
}

#[ftofc(p = 1, float = f32)]
struct Small;

#[ftofc(p = 1)]
struct Wide;

fn design_p1() -> ftofc_runtime::Design {
    ftofc_runtime::Design::from_parts(ftofc_runtime::DesignParts {
        p: 1,
        l: &[3.0, 2.0],
        gain_polynomials: &[&[3.0, 0.1], &[2.0, 0.1, 0.1]],
        ..ftofc_runtime::DesignParts::EMPTY
    })
    .unwrap()
}

/// A finite `y` whose control overflows f32 (`-(rho + k2) y` with `y = 3e38`, `k2 = 2`):
/// `control` returns what `step` returns, the last finite control, never `-inf`.
#[test]
fn control_never_returns_a_non_finite_value_and_matches_step() {
    let mut c = Small::new(&design_p1()).unwrap();
    for y in [0.5f32, -0.25] {
        let u = c.control(y);
        assert_eq!(u.to_bits(), c.step(y).to_bits());
    }
    let last = c.last_u();
    assert!(last.is_finite() && last != 0.0);
    let before = c.estimates();
    let u = c.control(3e38);
    assert!(u.is_finite(), "control gave {u}");
    assert_eq!(u.to_bits(), last.to_bits());
    assert_eq!(c.step(3e38).to_bits(), u.to_bits());
    assert_eq!(c.nonfinite_count(), 1);
    assert_eq!(c.estimates(), before);
}

/// New estimates that are each finite are stored even when their sum would overflow
/// (`1e308 + 1e308`): the skip test is per value, not on the sum.
#[test]
fn large_but_finite_estimates_are_not_skipped() {
    let mut c = Wide::new(&design_p1()).unwrap();
    c.set_estimates([1e308, 1e308]);
    // e = y - xih_1 = 0: xih_1 += dt (xih_2 + u), xih_2 unchanged.
    c.observe(1e308, 0.0);
    assert_eq!(c.nonfinite_count(), 0);
    let dt = 1e-4;
    assert_eq!(c.estimates(), [1e308 + dt * 1e308, 1e308]);
}
