//! The setpoint and measured-period variants (issue 14) against the plain `step`, the
//! hand-written scalar reference of the same equations (`support/impls.rs`, fed `y - r`) and
//! `ladrc-no-std` 0.2's second-order `update` / `update_with_period` (f32), p = 2, one run.
//! Run: `cargo bench -p ftofc-runtime --bench setpoint -- --warm-up-time 1 --measurement-time 2`.
#![allow(missing_docs, unused_braces)]

#[path = "support/impls.rs"]
mod impls;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ftofc_runtime::ftofc;
use impls::{ranged, Gen2, Scalar};
use ladrc_no_std::{LadrcSecondOrder, LadrcSecondOrderConfig};

#[ftofc(p = 2, float = f32)]
pub struct Gen2f;

fn signal(k: u32) -> f64 {
    0.5 + 1e-3 * f64::from(k % 1000)
}

/// A jittered period in `[0.75 dt, 1.25 dt]`.
fn period(dt: f64, k: u32) -> f64 {
    dt * (0.75 + 0.5 * f64::from(k % 97) / 97.0)
}

fn bench(c: &mut Criterion) {
    let d = ranged(2);
    let dt = d.dt();
    let mut group = c.benchmark_group("setpoint");
    macro_rules! case {
        ($name:expr, $ctl:expr, |$c:ident, $k:ident| $call:expr) => {{
            let mut $c = $ctl;
            let mut $k = 0u32;
            group.bench_function($name, |b| {
                b.iter(|| {
                    $k = $k.wrapping_add(1);
                    black_box($call)
                })
            });
        }};
    }
    let r = |k: u32| 0.4 + 1e-4 * f64::from(k % 500);
    case!("f64/step", Gen2::new(&d).unwrap(), |c, k| c
        .step(black_box(signal(k))));
    case!("f64/step_tracking", Gen2::new(&d).unwrap(), |c, k| {
        c.step_tracking(black_box(signal(k)), black_box(r(k)))
    });
    case!("f64/step_trajectory", Gen2::new(&d).unwrap(), |c, k| {
        c.step_trajectory(black_box(signal(k)), black_box([r(k), 0.1, 0.0]))
    });
    case!(
        "f64/step_tracking_with_period",
        Gen2::new(&d).unwrap(),
        |c, k| {
            c.step_tracking_with_period(
                black_box(signal(k)),
                black_box(r(k)),
                black_box(period(dt, k)),
            )
        }
    );
    case!(
        "f64/try_step_trajectory_with_period",
        Gen2::new(&d).unwrap(),
        |c, k| {
            c.try_step_trajectory_with_period(
                black_box(signal(k)),
                black_box([r(k), 0.1, 0.0]),
                black_box(period(dt, k)),
            )
        }
    );
    case!(
        "f64/hand-written step(y - r)",
        Scalar::<3>::new(&d),
        |c, k| { c.step(black_box(signal(k)) - black_box(r(k))) }
    );
    let (rf, sf, pf) = (
        |k: u32| r(k) as f32,
        |k: u32| signal(k) as f32,
        |k: u32| period(dt, k) as f32,
    );
    case!("f32/step", Gen2f::new(&d).unwrap(), |c, k| c
        .step(black_box(sf(k))));
    case!("f32/step_tracking", Gen2f::new(&d).unwrap(), |c, k| {
        c.step_tracking(black_box(sf(k)), black_box(rf(k)))
    });
    case!(
        "f32/step_tracking_with_period",
        Gen2f::new(&d).unwrap(),
        |c, k| {
            c.step_tracking_with_period(black_box(sf(k)), black_box(rf(k)), black_box(pf(k)))
        }
    );
    case!(
        "f32/step_trajectory_with_period",
        Gen2f::new(&d).unwrap(),
        |c, k| {
            c.step_trajectory_with_period(
                black_box(sf(k)),
                black_box([rf(k), 0.1, 0.0]),
                black_box(pf(k)),
            )
        }
    );
    let cfg = LadrcSecondOrderConfig::from_bandwidth(dt as f32, 1.0, 2.0, 8.0);
    case!(
        "f32/ladrc-no-std update",
        LadrcSecondOrder::new(cfg).unwrap(),
        |c, k| { c.update(black_box(rf(k)), black_box(sf(k))).control }
    );
    case!(
        "f32/ladrc-no-std update_with_period",
        LadrcSecondOrder::new(cfg)
            .unwrap()
            .with_max_sample_period(2.0 * dt as f32)
            .unwrap(),
        |c, k| c
            .update_with_period(black_box(pf(k)), black_box(rf(k)), black_box(sf(k)))
            .map(|o| o.control)
    );
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
