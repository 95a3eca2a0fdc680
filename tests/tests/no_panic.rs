//! Link-time proof that the generated `step`, `control` and `observe` have no panic path: `#[no_panic]` turns any
//! reachable panic into a link error. It needs optimizations, hence release only:
//!
//! `cargo test -p ftofc-tests --release --features no-panic --test no_panic`
//!
//! (In debug builds the optimizer does not remove unreachable panics, so this file is
//! compiled only with the feature.)
#![cfg(feature = "no-panic")]

use ftofc_runtime::{ftofc, Design, DesignParts};
use no_panic::no_panic;

#[ftofc(p = 1)]
struct L1;
#[ftofc(p = 2)]
struct L2;
#[ftofc(p = 2, float = f32)]
struct L2f;
#[ftofc(p = 4)]
struct L4;
#[ftofc(p = 8)]
struct L8;

#[no_panic]
fn step1(c: &mut L1, y: f64) -> f64 {
    c.step(y)
}
#[no_panic]
fn step2(c: &mut L2, y: f64) -> f64 {
    c.step(y)
}
#[no_panic]
fn step2f(c: &mut L2f, y: f32) -> f32 {
    c.step(y)
}
#[no_panic]
fn step4(c: &mut L4, y: f64) -> f64 {
    c.step(y)
}
#[no_panic]
fn step8(c: &mut L8, y: f64) -> f64 {
    c.step(y)
}

#[no_panic]
fn observe1(c: &mut L1, y: f64, u: f64) {
    c.observe(y, u)
}
#[no_panic]
fn observe2f(c: &mut L2f, y: f32, u: f32) {
    c.observe(y, u)
}
#[no_panic]
fn observe8(c: &mut L8, y: f64, u: f64) {
    c.observe(y, u)
}
#[no_panic]
fn control2(c: &L2, y: f64) -> f64 {
    c.control(y)
}
#[no_panic]
fn control8(c: &L8, y: f64) -> f64 {
    c.control(y)
}

fn design(p: usize) -> Design {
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
