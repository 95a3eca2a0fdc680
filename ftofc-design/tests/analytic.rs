//! The Example 1 closed loop (macro-generated observer/controller in the runtime harness) against
//! a frequency-response computation that shares no code with it.
//!
//! After `T_o` and `T_c` the FT-ESO is the linear ESO with gains `L`, whose error obeys
//! `(s^3 + L_1 s^2 + L_2 s + L_3) e_1 = s d`, `e_2 = (s + L_1) e_1`. The `sgn` law keeps the
//! *estimated* surface `xih_2 + a_1 y = 0` (ideal sliding: `theta` dominates), so the true
//! `x_2 + a_1 x_1 = e_2` and `x_1 = e_2 / (s + a_1)`. For the sinusoid
//! `d = (sin t + cos t)/2 = (sqrt 2 / 2) sin(t + pi/4)` the steady-state amplitude of `x_1` is
//! therefore `(sqrt 2 / 2) |j (j + L_1)| / (|Delta(j)| |j + a_1|)`. This is why `x_1` does not
//! settle to 0 in Example 1: the observer bandwidth is low next to the disturbance's 1 rad/s.

use ftofc_design_core::parse_spec;
use ftofc_sim::scenario::{Overrides, Scenario};

/// `|z|` of `z = re + j im`.
fn abs(re: f64, im: f64) -> f64 {
    re.hypot(im)
}

/// Steady-state amplitudes `(|e_2|, |x_1|)` predicted at `w = 1` for disturbance amplitude `a_d`.
fn predicted(l: &[f64], a1: f64, a_d: f64) -> (f64, f64) {
    let w = 1.0f64;
    // Delta(jw) = (jw)^3 + L1 (jw)^2 + L2 jw + L3 = (L3 - L1 w^2) + j (L2 w - w^3)
    let delta = abs(l[2] - l[0] * w * w, l[1] * w - w.powi(3));
    let e2 = a_d * w * abs(l[0], w) / delta;
    (e2, e2 / abs(a1, w))
}

#[test]
fn example1_steady_state_matches_the_frequency_response() {
    let text =
        include_str!("../../specs/example1.toml").replace("t_final = 10.0", "t_final = 40.0");
    assert!(text.contains("t_final = 40.0"), "spec layout changed");
    let spec = parse_spec(&text, "example1-long.toml").unwrap();
    let mut sc = Scenario::new(&spec, &Overrides::default()).unwrap();
    sc.config.record_every = 10;
    let r = sc.run("example1-long").unwrap();
    let (l, a1) = (sc.report.observer.l.clone(), sc.report.controller.a[0]);
    let (e2_pred, x1_pred) = predicted(&l, a1, std::f64::consts::FRAC_1_SQRT_2);
    // Columns: t y u x1 x2 xh1 xh2 xh3 e1 e2 e3; two full periods (2 pi) well after T_o = T_c = 5.
    let late = || r.trajectory.rows().filter(|row| row[0] >= 25.0);
    let x1_peak = late().map(|row| row[3].abs()).fold(0.0, f64::max);
    let e2_peak = late().map(|row| row[9].abs()).fold(0.0, f64::max);
    assert!(
        (x1_peak - x1_pred).abs() < 0.005 * x1_pred,
        "x1 amplitude {x1_peak} vs predicted {x1_pred}"
    );
    assert!(
        (e2_peak - e2_pred).abs() < 0.005 * e2_pred,
        "e2 amplitude {e2_peak} vs predicted {e2_pred}"
    );
}
