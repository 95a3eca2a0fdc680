//! Runs `steps` calls of one `step` variant, for instruction counting with callgrind:
//! `callgrind_step <gen2|scalar2|nalgebra2|gen4|scalar4|nalgebra4> <steps>`.
//! `scripts/callgrind-step.sh` subtracts a 0-step run to get instructions per step.
#![allow(missing_docs)]

#[path = "../benches/support/impls.rs"]
mod impls;

use impls::{design, Dense, Gen2, Gen4, Scalar};
use std::hint::black_box;

fn run(steps: u64, mut f: impl FnMut(f64) -> f64) -> f64 {
    let mut acc = 0.0;
    for k in 0..steps {
        acc += f(black_box(0.5 + 1e-3 * (k % 1000) as f64));
    }
    acc
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let variant = args.get(1).map(String::as_str).unwrap_or("gen2");
    let steps: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let (d2, d4) = (design(2), design(4));
    let out = match variant {
        "gen2" => {
            let mut c = Gen2::new(&d2).unwrap();
            run(steps, |y| c.step(y))
        }
        "scalar2" => {
            let mut c = Scalar::<3>::new(&d2);
            run(steps, |y| c.step(y))
        }
        "nalgebra2" => {
            let mut c = Dense::new(&d2);
            run(steps, |y| c.step(y))
        }
        "gen4" => {
            let mut c = Gen4::new(&d4).unwrap();
            run(steps, |y| c.step(y))
        }
        "scalar4" => {
            let mut c = Scalar::<5>::new(&d4);
            run(steps, |y| c.step(y))
        }
        "nalgebra4" => {
            let mut c = Dense::new(&d4);
            run(steps, |y| c.step(y))
        }
        other => {
            eprintln!("unknown variant {other}");
            std::process::exit(2);
        }
    };
    println!("{out}");
}
