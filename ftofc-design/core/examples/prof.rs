//! Per-part timing of the design pipeline at p = 8 (release):
//! `cargo run --release -p ftofc-design-core --example prof`. Numbers in docs/PERFORMANCE.md.

use std::time::Instant;
fn main() {
    let t = Instant::now();
    for _ in 0..100 {
        std::hint::black_box(ftofc_design_core::rational::e_over_one_plus_e());
    }
    println!("e enclosure: {:?}", t.elapsed() / 100);
    let rows =
        ftofc_design_core::eig::companion(&[1.0, 9.0, 36.0, 84.0, 126.0, 126.0, 84.0, 36.0, 9.0]);
    let t = Instant::now();
    for _ in 0..100 {
        std::hint::black_box(ftofc_design_core::eig::eigenvalues(&rows).unwrap());
    }
    println!("eig 9x9: {:?}", t.elapsed() / 100);
    let m = nalgebra::DMatrix::from_fn(9, 9, |i, j| rows[i][j]);
    let t = Instant::now();
    for _ in 0..100 {
        std::hint::black_box(m.clone().complex_eigenvalues());
    }
    println!("nalgebra eig 9x9: {:?}", t.elapsed() / 100);
    let rows = ftofc_design_core::eig::companion(&[1.0, 3.0, 3.0]);
    let t = Instant::now();
    for _ in 0..100 {
        std::hint::black_box(ftofc_design_core::eig::eigenvalues(&rows).unwrap());
    }
    println!("eig 3x3: {:?}", t.elapsed() / 100);
    use ftofc_design_core::{poly::Poly, rational::q_int};
    let poly = Poly::from_roots(&(0..9).map(|i| q_int(-2 - i)).collect::<Vec<_>>(), &[]);
    let enc = ftofc_design_core::checks::Bound::EFactor(ftofc_design_core::rational::q_frac(9, 5));
    let t = Instant::now();
    for _ in 0..10 {
        std::hint::black_box(ftofc_design_core::checks::roots_left_of(&poly, &enc));
    }
    println!("roots_left_of p=8: {:?}", t.elapsed() / 10);
    let l: Vec<_> = poly.coeffs().into_iter().rev().skip(1).collect();
    let t = Instant::now();
    for _ in 0..10 {
        std::hint::black_box(ftofc_design_core::gains::derive(8, 9, &q_int(5), &l));
    }
    println!("derive p=8: {:?}", t.elapsed() / 10);
    let d = ftofc_design_core::gains::derive(8, 9, &q_int(5), &l);
    let t = Instant::now();
    for _ in 0..10 {
        std::hint::black_box(d.verify(&l));
    }
    println!("verify p=8: {:?}", t.elapsed() / 10);
    let t = Instant::now();
    for _ in 0..10 {
        std::hint::black_box(poly.max_root_multiplicity());
    }
    println!("multiplicity p=8: {:?}", t.elapsed() / 10);
}
