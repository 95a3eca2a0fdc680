//! Per-part timing of the design pipeline at p = 8 (release):
//! `cargo run --release -p ftofc-design-core --example prof`. Numbers in docs/PERFORMANCE.md.
//! `... --example prof -- design N [P or long]` runs only the benchmark's design (p = 8 unless P is
//! given; `long`: 15-digit decimals) N times, e.g. under
//! `valgrind --tool=callgrind` for deterministic instruction counts; `... -- full N [P]` the same
//! with every certificate (the default options).

use std::time::Instant;

#[path = "../benches/support/fixtures.rs"]
mod fixtures;
use fixtures::bench_spec;

/// `prof json FILES..`: the JSON reports of the benchmark specs (p = 1..8, m = 0..2, without
/// certificates), of stress variants (long decimals, so BigInt paths; repeated observer poles
/// just inside and outside the Remark 4 bound) and of each spec file (with certificates), to
/// compare reports across versions.
fn dump_json(files: &[String]) {
    use ftofc_design_core::{design_with, parse_spec, DesignOptions};
    let fast = DesignOptions::checks_only();
    let mut texts = Vec::new();
    for p in 1..=8 {
        for m in 0..=2 {
            texts.push(bench_spec(p).replace("p = ", &format!("m = {m}\np = ")));
        }
        texts.push(
            bench_spec(p)
                .replace("T = 5.0", "T = 0.123456789012345")
                .replace("bandwidth = 1.5", "bandwidth = 23.45678901234"),
        );
        let beta = std::f64::consts::E / (1.0 + std::f64::consts::E) * (p + 1) as f64 / 5.0;
        let start = bench_spec(p).find("poles").unwrap();
        let end = bench_spec(p).find("\n[controller]").unwrap();
        for factor in [1.0 + 1e-7, 1.0 - 1e-7, 1.0 + 1e-12] {
            let mut text = bench_spec(p);
            text.replace_range(start..end, &format!("bandwidth = {}", beta * factor));
            texts.push(text);
        }
    }
    for text in texts {
        let spec = parse_spec(&text, "bench").unwrap();
        println!("{}", design_with(&spec, &fast).unwrap().to_json());
    }
    for f in files {
        match ftofc_design_core::design_file(std::path::Path::new(f)) {
            Ok(r) => println!("{}", r.to_json()),
            Err(e) => println!("{f}: {e}"),
        }
    }
}

fn main() {
    if std::env::args().nth(1).as_deref() == Some("json") {
        dump_json(&std::env::args().skip(2).collect::<Vec<_>>());
        return;
    }
    // `prof design N`: only the benchmark's p = 8 design, N times (for callgrind or perf).
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map(String::as_str);
    if mode == Some("design") || mode == Some("full") {
        let runs: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(100);
        // `prof design N long`: T and the controller bandwidth with 15 significant digits
        // (the BigInt fallbacks).
        // `prof design N P`: the benchmark's spec for relative degree P instead of 8.
        let p: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(8);
        let mut text = bench_spec(p);
        if args.get(3).map(String::as_str) == Some("long") {
            text = text
                .replace("T = 5.0", "T = 0.123456789012345")
                .replace("bandwidth = 1.5", "bandwidth = 23.45678901234");
        }
        let spec = ftofc_design_core::parse_spec(&text, "bench").unwrap();
        let opts = if mode == Some("full") {
            ftofc_design_core::DesignOptions::default()
        } else {
            ftofc_design_core::DesignOptions::checks_only()
        };
        let t = Instant::now();
        for _ in 0..runs {
            std::hint::black_box(ftofc_design_core::design_with(&spec, &opts).unwrap());
        }
        println!("design p={p}: {:?}", t.elapsed() / runs as u32);
        return;
    }
    let t = Instant::now();
    for _ in 0..100 {
        std::hint::black_box(ftofc_design_core::rational::e_over_one_plus_e());
    }
    println!("e enclosure: {:?}", t.elapsed() / 100);
    use ftofc_design_core::eig::{companion_matrix, eigenvalues, CompanionForm};
    let c9 = [1.0, 9.0, 36.0, 84.0, 126.0, 126.0, 84.0, 36.0, 9.0];
    let a9 = companion_matrix(&c9, CompanionForm::LastRow);
    let t = Instant::now();
    for _ in 0..100 {
        std::hint::black_box(eigenvalues(a9.as_ref()).unwrap());
    }
    println!("eig 9x9: {:?}", t.elapsed() / 100);
    let m = nalgebra::DMatrix::from_fn(9, 9, |i, j| a9[(i, j)]);
    let t = Instant::now();
    for _ in 0..100 {
        std::hint::black_box(m.clone().complex_eigenvalues());
    }
    println!("nalgebra eig 9x9: {:?}", t.elapsed() / 100);
    let a3 = companion_matrix(&[1.0, 3.0, 3.0], CompanionForm::LastRow);
    let t = Instant::now();
    for _ in 0..100 {
        std::hint::black_box(eigenvalues(a3.as_ref()).unwrap());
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
    let repeated = Poly::from_roots(&vec![ftofc_design_core::rational::q_frac(-3, 2); 7], &[]);
    let t = Instant::now();
    for _ in 0..10 {
        std::hint::black_box(repeated.max_root_multiplicity());
    }
    println!("multiplicity (s + 1.5)^7: {:?}", t.elapsed() / 10);
    // The benchmark's observer (poles -2, -2.5, ..., -6, T_o = 5).
    let bench_roots: Vec<_> = (0..9)
        .map(|i| ftofc_design_core::rational::q_frac(-4 - i, 2))
        .collect();
    let bench_l: Vec<_> = Poly::from_roots(&bench_roots, &[])
        .coeffs()
        .into_iter()
        .rev()
        .skip(1)
        .collect();
    let t = Instant::now();
    for _ in 0..10 {
        let d = ftofc_design_core::gains::derive(8, 9, &q_int(5), &bench_l);
        std::hint::black_box(d.verify(&bench_l));
    }
    println!("derive + verify, bench spec p=8: {:?}", t.elapsed() / 10);
    let coeffs = ftofc_design_core::gains::derive(8, 9, &q_int(5), &bench_l).coefficients_f64();
    let lf: Vec<f64> = bench_l
        .iter()
        .map(ftofc_design_core::rational::to_f64)
        .collect();
    let t = Instant::now();
    for _ in 0..10 {
        std::hint::black_box(
            ftofc_design_core::discretize::check_euler(&coeffs, &lf, 5.0, 1e-4).unwrap(),
        );
    }
    println!(
        "Euler check, bench spec p=8 (34 eigenproblems): {:?}",
        t.elapsed() / 10
    );
}
