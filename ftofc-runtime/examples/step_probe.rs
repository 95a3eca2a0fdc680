//! Out-of-line copies of the generated `step` (p = 1, 2, 4, 8, and f32), whose release
//! machine code `scripts/callgrind-step.sh` inspects for calls into `core::panicking`.
//! A separate binary so that the callgrind example keeps `step` inlined like the baselines.
#![allow(missing_docs)]

use ftofc_runtime::{ftofc, Design, DesignParts};
use std::hint::black_box;

#[ftofc(p = 1)]
pub struct Probe1;
#[ftofc(p = 2)]
pub struct Probe2;
#[ftofc(p = 2, float = f32)]
pub struct Probe2f;
#[ftofc(p = 4)]
pub struct Probe4;
#[ftofc(p = 8)]
pub struct Probe8;

#[inline(never)]
pub fn generated_step_p1(c: &mut Probe1, y: f64) -> f64 {
    c.step(y)
}
#[inline(never)]
pub fn generated_step_p2(c: &mut Probe2, y: f64) -> f64 {
    c.step(y)
}
#[inline(never)]
pub fn generated_step_p2f(c: &mut Probe2f, y: f32) -> f32 {
    c.step(y)
}
#[inline(never)]
pub fn generated_step_p4(c: &mut Probe4, y: f64) -> f64 {
    c.step(y)
}
#[inline(never)]
pub fn generated_step_p8(c: &mut Probe8, y: f64) -> f64 {
    c.step(y)
}

fn design(p: usize) -> Result<Design, ftofc_runtime::DesignError> {
    let l = [1.0; 9];
    let rows: [&[f64]; 9] = [
        &[1.0; 2], &[1.0; 3], &[1.0; 4], &[1.0; 5], &[1.0; 6], &[1.0; 7], &[1.0; 8], &[1.0; 9],
        &[1.0; 10],
    ];
    let a = [1.0; 7];
    Design::from_parts(DesignParts {
        p,
        l: &l[..=p],
        gain_polynomials: &rows[..=p],
        a: &a[..p - 1],
        ..DesignParts::EMPTY
    })
}

fn main() -> Result<(), ftofc_runtime::DesignError> {
    let y = black_box(0.1);
    let mut acc = generated_step_p1(&mut Probe1::new(&design(1)?)?, y);
    acc += generated_step_p2(&mut Probe2::new(&design(2)?)?, y);
    acc += f64::from(generated_step_p2f(&mut Probe2f::new(&design(2)?)?, 0.1));
    acc += generated_step_p4(&mut Probe4::new(&design(4)?)?, y);
    acc += generated_step_p8(&mut Probe8::new(&design(8)?)?, y);
    println!("{acc}");
    Ok(())
}
