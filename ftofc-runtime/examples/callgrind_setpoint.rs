//! Runs `steps` calls of one setpoint / measured-period variant (issue 14), for instruction
//! counting with callgrind: `callgrind_setpoint <variant> <steps>` (`list` prints the
//! variants). `scripts/callgrind-steps.sh` subtracts a 0-step run to get instructions per step.
//!
//! Inputs per sample `k`: `y = 0.5 + 1e-3 (k mod 1000)`, `r = 0.4 + 1e-4 (k mod 500)`, the
//! trajectory `[r, 0.1, 0, ...]`, the period `h = dt (0.75 + 0.5 (k mod 97) / 97)` (inside the
//! design's `dt_range = [0.5 dt, 2 dt]`, so never clamped). The `inputs/*` variants compute
//! and sum the same inputs without a controller: the loop's own share of the counts.
#![allow(missing_docs)]

#[path = "../benches/support/impls.rs"]
mod impls;

use ftofc_runtime::ftofc;
use impls::{ranged, Gen2, Gen4, Scalar};
use ladrc_no_std::{LadrcSecondOrder, LadrcSecondOrderConfig};
use std::hint::black_box;

#[ftofc(p = 2, float = f32)]
pub struct Gen2f;

#[ftofc(p = 4, float = f32)]
pub struct Gen4f;

fn y(k: u32) -> f64 {
    0.5 + 1e-3 * f64::from(k % 1000)
}
fn r(k: u32) -> f64 {
    0.4 + 1e-4 * f64::from(k % 500)
}
fn h(dt: f64, k: u32) -> f64 {
    dt * (0.75 + 0.5 * f64::from(k % 97) / 97.0)
}

fn run(steps: u32, mut f: impl FnMut(u32) -> f64) -> f64 {
    let mut acc = 0.0;
    for k in 0..steps {
        acc += f(black_box(k));
    }
    acc
}

/// The generated variants of one type `$c` (float `$f`, trajectory length `$n`), named
/// `$prefix/<method>`.
macro_rules! generated {
    ($v:expr, $steps:expr, $d:expr, $prefix:literal, $c:ty, $f:ty, $n:literal) => {{
        let dt = $d.dt();
        let mut c = <$c>::new(&$d).unwrap();
        let traj = |k: u32| {
            let mut t = [0.0 as $f; $n];
            t[0] = r(k) as $f;
            t[1] = 0.1;
            t
        };
        let (yf, rf, hf) = (|k| y(k) as $f, |k| r(k) as $f, |k| h(dt, k) as $f);
        let steps = $steps;
        match $v.strip_prefix(concat!($prefix, "/")) {
            Some("step") => Some(run(steps, |k| c.step(yf(k)) as f64)),
            Some("step_tracking") => Some(run(steps, |k| c.step_tracking(yf(k), rf(k)) as f64)),
            Some("step_trajectory") => {
                Some(run(steps, |k| c.step_trajectory(yf(k), traj(k)) as f64))
            }
            Some("step_with_period") => {
                Some(run(steps, |k| c.step_with_period(yf(k), hf(k)) as f64))
            }
            Some("step_tracking_with_period") => Some(run(steps, |k| {
                c.step_tracking_with_period(yf(k), rf(k), hf(k)) as f64
            })),
            Some("step_trajectory_with_period") => Some(run(steps, |k| {
                c.step_trajectory_with_period(yf(k), traj(k), hf(k)) as f64
            })),
            Some("try_step") => Some(run(steps, |k| c.try_step(yf(k)).unwrap_or(0.0) as f64)),
            Some("try_step_trajectory_with_period") => Some(run(steps, |k| {
                c.try_step_trajectory_with_period(yf(k), traj(k), hf(k))
                    .unwrap_or(0.0) as f64
            })),
            _ => None,
        }
    }};
}

/// Every variant name, in the order the script prints them.
pub const VARIANTS: &[&str] = &[
    "inputs/y",
    "inputs/y+r",
    "inputs/y+h",
    "inputs/y+r+h",
    "f64-p2/step",
    "f64-p2/step_tracking",
    "f64-p2/step_trajectory",
    "f64-p2/step_with_period",
    "f64-p2/step_tracking_with_period",
    "f64-p2/step_trajectory_with_period",
    "f64-p2/try_step",
    "f64-p2/try_step_trajectory_with_period",
    "f64-p2/hand-written step(y - r)",
    "f32-p2/step",
    "f32-p2/step_tracking",
    "f32-p2/step_trajectory",
    "f32-p2/step_with_period",
    "f32-p2/step_tracking_with_period",
    "f32-p2/step_trajectory_with_period",
    "f32-p2/try_step",
    "f32-p2/try_step_trajectory_with_period",
    "f32/ladrc-no-std update",
    "f32/ladrc-no-std update_with_trajectory",
    "f32/ladrc-no-std update_with_period",
    "f64-p4/step",
    "f64-p4/step_tracking",
    "f64-p4/step_trajectory",
    "f64-p4/step_with_period",
    "f64-p4/try_step",
    "f64-p4/hand-written step(y - r)",
    "f32-p4/step",
    "f32-p4/step_tracking",
    "f32-p4/step_trajectory",
    "f32-p4/step_with_period",
    "f32-p4/try_step",
];

fn measure(v: &str, steps: u32) -> Option<f64> {
    let (d2, d4) = (ranged(2), ranged(4));
    let dt = d2.dt() as f32;
    let ladrc = || {
        let cfg = LadrcSecondOrderConfig::from_bandwidth(dt, 1.0, 2.0, 8.0);
        LadrcSecondOrder::new(cfg)
            .unwrap()
            .with_max_sample_period(2.0 * dt)
            .unwrap()
    };
    let (yf, rf, hf) = (
        |k| y(k) as f32,
        |k| r(k) as f32,
        |k| h(f64::from(dt), k) as f32,
    );
    match v {
        "inputs/y" => Some(run(steps, y)),
        "inputs/y+r" => Some(run(steps, |k| y(k) + r(k))),
        "inputs/y+h" => Some(run(steps, |k| y(k) + h(d2.dt(), k))),
        "inputs/y+r+h" => Some(run(steps, |k| y(k) + r(k) + h(d2.dt(), k))),
        "f64-p2/hand-written step(y - r)" => {
            let mut c = Scalar::<3>::new(&d2);
            Some(run(steps, |k| c.step(y(k) - r(k))))
        }
        "f64-p4/hand-written step(y - r)" => {
            let mut c = Scalar::<5>::new(&d4);
            Some(run(steps, |k| c.step(y(k) - r(k))))
        }
        "f32/ladrc-no-std update" => {
            let mut c = ladrc();
            Some(run(steps, |k| f64::from(c.update(rf(k), yf(k)).control)))
        }
        "f32/ladrc-no-std update_with_trajectory" => {
            let mut c = ladrc();
            Some(run(steps, |k| {
                f64::from(c.update_with_trajectory(rf(k), 0.1, 0.0, yf(k)).control)
            }))
        }
        "f32/ladrc-no-std update_with_period" => {
            let mut c = ladrc();
            Some(run(steps, |k| {
                c.update_with_period(hf(k), rf(k), yf(k))
                    .map_or(0.0, |o| f64::from(o.control))
            }))
        }
        _ => generated!(v, steps, d2, "f64-p2", Gen2, f64, 3)
            .or_else(|| generated!(v, steps, d2, "f32-p2", Gen2f, f32, 3))
            .or_else(|| generated!(v, steps, d4, "f64-p4", Gen4, f64, 5))
            .or_else(|| generated!(v, steps, d4, "f32-p4", Gen4f, f32, 5)),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let variant = args.get(1).map(String::as_str).unwrap_or("list");
    if variant == "list" {
        for v in VARIANTS {
            println!("{v}");
        }
        return;
    }
    let steps: u32 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(100_000);
    match measure(variant, steps) {
        Some(out) => println!("{out}"),
        None => {
            eprintln!("unknown variant {variant}");
            std::process::exit(2);
        }
    }
}
