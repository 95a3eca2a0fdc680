//! Calls every `#[no_panic]` wrapper so the test binary links them: a panic path in any of
//! them fails this build (release only; see the crate docs).
#![cfg(not(debug_assertions))]

use ftofc_no_panic::*;

#[test]
fn steps_link_without_panic_paths() {
    let mut acc = 0.0;
    acc += step1(&mut L1::new(&design(1)).unwrap(), 0.1);
    acc += step2(&mut L2::new(&design(2)).unwrap(), 0.1);
    acc += f64::from(step2f(&mut L2f::new(&design(2)).unwrap(), 0.1));
    acc += step4(&mut L4::new(&design(4)).unwrap(), 0.1);
    acc += step8(&mut L8::new(&design(8)).unwrap(), 0.1);
    let mut o1 = L1::new(&design(1)).unwrap();
    observe1(&mut o1, 0.1, 0.5);
    let mut o2 = L2f::new(&design(2)).unwrap();
    observe2f(&mut o2, 0.1, 0.5);
    let mut o8 = L8::new(&design(8)).unwrap();
    observe8(&mut o8, 0.1, 0.5);
    acc += control2(&L2::new(&design(2)).unwrap(), 0.1);
    acc += control8(&o8, 0.1);
    acc += o1.estimates()[0] + f64::from(o2.estimates()[0]);
    assert!(acc.is_finite());
}

#[test]
fn setpoint_variants_link_without_panic_paths() {
    let (mut c1, mut c2, mut c2f) = (
        L1::new(&design(1)).unwrap(),
        L2::new(&design(2)).unwrap(),
        L2f::new(&design(2)).unwrap(),
    );
    let (mut c4, mut c8) = (L4::new(&design(4)).unwrap(), L8::new(&design(8)).unwrap());
    let dt = design(2).dt();
    let mut acc = step_tracking2(&mut c2, 0.1, 0.2);
    acc += f64::from(step_trajectory_with_period2f(
        &mut c2f, 0.1, [0.2; 3], dt as f32,
    ));
    acc += step_trajectory8(&mut c8, 0.1, [0.2; 9]);
    acc += step_with_period4(&mut c4, 0.1, dt);
    acc += step_tracking_with_period1(&mut c1, 0.1, 0.2, dt);
    acc += try_step_trajectory_with_period2(&mut c2, 0.1, [0.2; 3], dt).unwrap();
    acc += f64::from(try_step2f(&mut c2f, 0.1).unwrap());
    try_observe_tracking_with_period8(&mut c8, 0.1, 0.2, 0.3, dt).unwrap();
    observe_with_period2f(&mut c2f, 0.1, 0.3, dt as f32);
    acc += control_trajectory_with_period4(&c4, 0.1, [0.2; 5], dt);
    reset_to2(&mut c2, 0.5);
    acc += c2.estimates()[0];
    assert!(acc.is_finite());
}
