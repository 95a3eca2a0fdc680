//! The firmware step of docs/TUNING.md's worked example: `specs/examples/dc-motor.toml`
//! designed and verified at compile time, run against a motor model written here
//! (`theta'' = 50 u + d`, Euler at the 1 kHz sample rate, no noise), independent of the
//! simulator. The loop must respect the +-12 V limits, settle within 2 % of the 1 rad step
//! well inside a second, and hold it against the load.

use ftofc_runtime::ftofc;

/// The snippet of docs/TUNING.md, section "Firmware".
#[ftofc(p = 2, spec = "../specs/examples/dc-motor.toml")]
pub struct MotorLoop;

#[test]
fn the_dc_motor_example_settles_within_the_voltage_limits() {
    let mut ctl = MotorLoop::new();
    let dt = MotorLoop::DESIGN.dt();
    assert_eq!(dt, 1e-3);
    let setpoint = 1.0; // rad
    let (mut angle, mut speed) = (0.0f64, 0.0f64);
    let mut settled_from = None;
    for k in 0..2000u32 {
        let t = f64::from(k) * dt;
        // Firmware: read the encoder, subtract the setpoint, one step per 1 ms tick.
        let volts = ctl.step(angle - setpoint);
        assert!(volts.abs() <= 12.0, "k = {k}: {volts} V");
        // The load of the spec: -20 rad/s^2 plus 10 sin(0.5 t) rad/s^2.
        let load = -20.0 + 10.0 * (0.5 * t).sin();
        (angle, speed) = (angle + dt * speed, speed + dt * (50.0 * volts + load));
        let inside = (angle - setpoint).abs() <= 0.02;
        match (inside, settled_from) {
            (true, None) => settled_from = Some(t + dt),
            (false, _) => settled_from = None,
            _ => {}
        }
    }
    let ts = settled_from.expect("settles");
    assert!(ts < 0.7, "2 % settling time {ts} s");
    assert!(
        (angle - setpoint).abs() < 2e-3,
        "final error {}",
        angle - setpoint
    );
    // The ESO's last estimate is the disturbance the loop cancels (Delta = d with b = b0),
    // lagging by S L_2 / L_3 for a slowly varying d (S = d'; e' = A_o e + b S settles at
    // -A_o^{-1} b S), with L = (300, 3e4, 1e6) for all observer poles at -100.
    let d_end = -20.0 + 10.0 * (0.5 * 2.0f64).sin();
    let lag = 5.0 * 1.0f64.cos() * 3e4 / 1e6;
    let delta = ctl.estimates()[2];
    assert!(
        (delta - (d_end - lag)).abs() < 5e-3,
        "{delta} vs {d_end} - {lag}"
    );
}
