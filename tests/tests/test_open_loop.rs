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
fn saturated_actuator_observation_has_the_unsaturated_error_dynamics() {
    // The firmware pattern `control`, actuator, `observe(applied)` on the Example 1 plant with an
    // actuator limited to |u| <= 2 (the design has no limits). The input enters plant and
    // observer alike, so the estimation error `e = (x1, x2, d) - xih` obeys the same recursion
    // whatever is applied: it must equal, to rounding, the error of the unsaturated closed loop
    // run with `step`. (Observing with the controller's own, unapplied control would not.)
    let (mut sat, mut free) = (Loop::new(), Loop::new());
    let dt = Loop::DESIGN.dt();
    let (mut xs, mut xf) = ([1.0f64, -1.0], [1.0f64, -1.0]);
    let mut saturated = 0u32;
    let mut worst = 0.0f64;
    for k in 0..100_000u32 {
        let t = f64::from(k) * dt;
        let d = (t.sin() + t.cos()) / 2.0;
        let (es, ef) = (sat.estimates(), free.estimates());
        let err = |x: [f64; 2], h: [f64; 3]| [x[0] - h[0], x[1] - h[1], d - h[2]];
        for (a, b) in err(xs, es).iter().zip(err(xf, ef)) {
            worst = worst.max((a - b).abs());
        }
        let u = sat.control(xs[0]);
        let applied = u.clamp(-2.0, 2.0);
        saturated += u32::from(applied != u);
        sat.observe(xs[0], applied);
        xs = [xs[0] + dt * xs[1], xs[1] + dt * (applied + d)];
        let uf = free.step(xf[0]);
        xf = [xf[0] + dt * xf[1], xf[1] + dt * (uf + d)];
    }
    assert!(
        saturated > 1000,
        "the actuator limit was active: {saturated}"
    );
    assert!(worst < 1e-9, "max |e_saturated - e_free| = {worst:e}");
    assert!(xs.iter().all(|v| v.is_finite()));
}
