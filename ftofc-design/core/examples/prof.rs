//! Per-part timing of the design pipeline at p = 8 (release):
//! `cargo run --release -p ftofc-design-core --example prof`. Numbers in docs/PERFORMANCE.md.

use std::time::Instant;

/// The benchmark's spec (`benches/design.rs`) for relative degree `p`.
fn bench_spec(p: usize) -> String {
    let poles: Vec<String> = (0..=p)
        .map(|i| format!("{}", -(2.0 + i as f64 * 0.5)))
        .collect();
    let ctl = if p > 1 { "bandwidth = 1.5\n" } else { "" };
    format!(
        "name = \"bench\"\np = {p}\ndt = 1e-4\n[observer]\nT = 5.0\npoles = [{}]\n[controller]\nT = 5.0\n{ctl}k2 = 2.0\ntheta = 25.0\n",
        poles.join(", ")
    )
}

fn main() {
    // `prof design N`: only the benchmark's p = 8 design, N times (for callgrind or perf).
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("design") {
        let runs: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(100);
        let spec = ftofc_design_core::parse_spec(&bench_spec(8), "bench").unwrap();
        let opts = ftofc_design_core::DesignOptions::checks_only();
        let t = Instant::now();
        for _ in 0..runs {
            std::hint::black_box(ftofc_design_core::design_with(&spec, &opts).unwrap());
        }
        println!("design p=8: {:?}", t.elapsed() / runs as u32);
        return;
    }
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
