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
