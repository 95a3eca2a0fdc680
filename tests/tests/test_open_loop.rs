//! Open-loop observation (the paper's Fig. 1) with the generated `observe`: the Example 1
//! observer (gains designed at compile time) on a double integrator driven by a known input,
//! against the plant's closed-form solution.

use ftofc_runtime::ftofc;

#[ftofc(p = 2, spec = "../specs/example1.toml")]
struct Loop;

/// `x1'' = u(t) + d0` with `u = cos t`, `x(0) = (1, -1)`: the exact state and `Delta = d0`.
fn exact(t: f64, d0: f64) -> [f64; 3] {
    let (x10, x20) = (1.0, -1.0);
    [
        x10 + x20 * t + (1.0 - t.cos()) + 0.5 * d0 * t * t,
        x20 + t.sin() + d0 * t,
        d0,
    ]
}

#[test]
fn open_loop_observer_converges_on_the_analytic_plant() {
    let d0 = 0.7;
    let mut c = Loop::new();
    let dt = Loop::DESIGN.dt();
    let mut worst_late = [0.0f64; 3];
    let mut first = [0.0f64; 3];
    for k in 0..150_000u32 {
        let t = f64::from(k) * dt;
        let x = exact(t, d0);
        if k == 1000 {
            // t = 0.1 s: still far off (the observer starts at zero).
            first = std::array::from_fn(|i| (c.estimates()[i] - x[i]).abs());
        }
        if t >= 8.0 {
            for (w, (h, xi)) in worst_late.iter_mut().zip(c.estimates().iter().zip(x)) {
                *w = w.max((h - xi).abs());
            }
        }
        c.observe(x[0], t.cos());
    }
    assert_eq!(c.nonfinite_count(), 0);
    assert_eq!(c.samples(), 150_000);
    // After T_o = 5 s the constant gains L = (9, 26, 24) hold; what remains is the explicit
    // Euler discretisation error, O(dt) against derivatives of order 1.
    assert!(
        worst_late[0] < 1e-4 && worst_late[1] < 1e-3 && worst_late[2] < 1e-2,
        "errors over t in [8, 15] s: {worst_late:?}"
    );
    assert!(
        first[2] > 0.3,
        "the disturbance estimate starts far off: {first:?}"
    );
}

#[test]
fn saturated_actuator_observation_stays_consistent() {
    // The firmware pattern `control`, actuator, `observe(applied)` on the Example 1 plant with
    // an actuator limited to |u| <= 2 (the design has no limits): the observer follows the
    // plant it really drives, and its disturbance estimate tracks d(t) = (sin t + cos t)/2.
    let mut c = Loop::new();
    let dt = Loop::DESIGN.dt();
    let mut x = [1.0f64, -1.0];
    let mut saturated = 0u32;
    let mut worst_late = 0.0f64;
    for k in 0..100_000u32 {
        let t = f64::from(k) * dt;
        let d = (t.sin() + t.cos()) / 2.0;
        if t >= 8.0 {
            worst_late = worst_late.max((c.estimates()[2] - d).abs());
        }
        let u = c.control(x[0]);
        let applied = u.clamp(-2.0, 2.0);
        saturated += u32::from(applied != u);
        c.observe(x[0], applied);
        x = [x[0] + dt * x[1], x[1] + dt * (applied + d)];
    }
    assert!(
        saturated > 1000,
        "the actuator limit was active: {saturated}"
    );
    assert!(
        worst_late < 0.05,
        "|Delta - xih_3| on [8, 10] s: {worst_late}"
    );
    assert!(x[0].abs() < 0.5, "still regulated: {x:?}");
}
