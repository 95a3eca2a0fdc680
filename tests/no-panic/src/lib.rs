//! Link-time proof that the generated `step`, `control` and `observe` have no panic path.
//!
//! Each function below wraps one generated method in `#[no_panic]`, which turns any panic
//! path the optimizer cannot remove into a link error. That needs optimizations, so the proof
//! exists in release builds only (`debug_assertions` off); in a debug build this crate is
//! empty. CI runs it (`.ci/run`):
//!
//! ```text
//! cargo test --release -p ftofc-no-panic
//! ```
//!
//! The variants cover `p = 1, 2, 4, 8` in `f64` and `p = 2` in `f32`, for `step`, `control`,
//! `observe` and the setpoint, measured-period and checked variants (`step_tracking*`,
//! `step_trajectory*`, `*_with_period`, `try_*`) and `reset_to`.
#![cfg(not(debug_assertions))]

use ftofc_runtime::ftofc;
pub use ftofc_runtime::{Design, DesignParts};
use no_panic::no_panic;

#[ftofc(p = 1)]
/// A generated observer/controller under test.
pub struct L1;
#[ftofc(p = 2)]
/// A generated observer/controller under test.
pub struct L2;
#[ftofc(p = 2, float = f32)]
/// A generated observer/controller under test.
pub struct L2f;
#[ftofc(p = 4)]
/// A generated observer/controller under test.
pub struct L4;
#[ftofc(p = 8)]
/// A generated observer/controller under test.
pub struct L8;

#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn step1(c: &mut L1, y: f64) -> f64 {
    c.step(y)
}
#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn step2(c: &mut L2, y: f64) -> f64 {
    c.step(y)
}
#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn step2f(c: &mut L2f, y: f32) -> f32 {
    c.step(y)
}
#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn step4(c: &mut L4, y: f64) -> f64 {
    c.step(y)
}
#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn step8(c: &mut L8, y: f64) -> f64 {
    c.step(y)
}

#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn observe1(c: &mut L1, y: f64, u: f64) {
    c.observe(y, u)
}
#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn observe2f(c: &mut L2f, y: f32, u: f32) {
    c.observe(y, u)
}
#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn observe8(c: &mut L8, y: f64, u: f64) {
    c.observe(y, u)
}
#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn control2(c: &L2, y: f64) -> f64 {
    c.control(y)
}
#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn control8(c: &L8, y: f64) -> f64 {
    c.control(y)
}

/// A valid design of relative degree `p` (all gains 1; the proof needs no particular values).
pub fn design(p: usize) -> Design {
    let l = [1.0; 9];
    let rows: Vec<Vec<f64>> = (0..=p).map(|i| vec![1.0; i + 2]).collect();
    let refs: Vec<&[f64]> = rows.iter().map(Vec::as_slice).collect();
    let a = [1.0; 7];
    Design::from_parts(DesignParts {
        p,
        l: &l[..=p],
        gain_polynomials: &refs,
        a: &a[..p - 1],
        ..DesignParts::EMPTY
    })
    .unwrap()
}

#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn step_tracking2(c: &mut L2, y: f64, r: f64) -> f64 {
    c.step_tracking(y, r)
}
#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn step_trajectory_with_period2f(c: &mut L2f, y: f32, r: [f32; 3], dt: f32) -> f32 {
    c.step_trajectory_with_period(y, r, dt)
}
#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn step_trajectory8(c: &mut L8, y: f64, r: [f64; 9]) -> f64 {
    c.step_trajectory(y, r)
}
#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn step_with_period4(c: &mut L4, y: f64, dt: f64) -> f64 {
    c.step_with_period(y, dt)
}
#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn step_tracking_with_period1(c: &mut L1, y: f64, r: f64, dt: f64) -> f64 {
    c.step_tracking_with_period(y, r, dt)
}
#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn try_step_trajectory_with_period2(
    c: &mut L2,
    y: f64,
    r: [f64; 3],
    dt: f64,
) -> Result<f64, ftofc_runtime::StepError> {
    c.try_step_trajectory_with_period(y, r, dt)
}
#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn try_step2f(c: &mut L2f, y: f32) -> Result<f32, ftofc_runtime::StepError> {
    c.try_step(y)
}
#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn try_observe_tracking_with_period8(
    c: &mut L8,
    y: f64,
    r: f64,
    u: f64,
    dt: f64,
) -> Result<(), ftofc_runtime::StepError> {
    c.try_observe_tracking_with_period(y, r, u, dt)
}
#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn observe_with_period2f(c: &mut L2f, y: f32, u: f32, dt: f32) {
    c.observe_with_period(y, u, dt)
}
#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn control_trajectory_with_period4(c: &L4, y: f64, r: [f64; 5], dt: f64) -> f64 {
    c.control_trajectory_with_period(y, r, dt)
}
#[no_panic]
/// The generated method, proven panic-free at link time.
pub fn reset_to2(c: &mut L2, y: f64) {
    c.reset_to(y)
}
