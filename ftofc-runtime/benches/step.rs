//! `step` of the generated code vs a hand-written scalar and a `nalgebra::DMatrix` version,
//! p = 2 and p = 4. Run: `cargo bench -p ftofc-runtime --bench step`.
#![allow(missing_docs)]

#[path = "support/impls.rs"]
mod impls;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use impls::{design, Dense, Gen2, Gen4, Scalar};

fn signal(k: u32) -> f64 {
    0.5 + 1e-3 * f64::from(k % 1000)
}

fn bench(c: &mut Criterion) {
    let (d2, d4) = (design(2), design(4));
    let mut group = c.benchmark_group("step");
    macro_rules! case {
        ($name:expr, $ctl:expr) => {{
            let mut ctl = $ctl;
            let mut k = 0u32;
            group.bench_function($name, |b| {
                b.iter(|| {
                    k = k.wrapping_add(1);
                    black_box(ctl.step(black_box(signal(k))))
                })
            });
        }};
    }
    case!("p2/generated", Gen2::new(&d2).unwrap());
    case!("p2/scalar", Scalar::<3>::new(&d2));
    case!("p2/nalgebra", Dense::new(&d2));
    case!("p4/generated", Gen4::new(&d4).unwrap());
    case!("p4/scalar", Scalar::<5>::new(&d4));
    case!("p4/nalgebra", Dense::new(&d4));
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
