//! Example 1 closed loop, 1e5 steps: the macro-generated controller in the runtime harness vs a
//! hand-written scalar loop of the same equations; and sweep throughput at 1 and 2 threads.
//!
//! `cargo bench -p ftofc-design --bench closed_loop`

// `criterion_group!` defines an undocumented public function.
#![allow(missing_docs)]

use criterion::{black_box, criterion_group, Criterion};
use ftofc_design_core::parse_spec;
use ftofc_sim::scenario::{Overrides, Scenario};
use ftofc_sim::sweep::{run_sweep, SweepOptions};

const EX1: &str = include_str!("../../specs/example1.toml");
const EX1_SWEEP: &str = include_str!("../../specs/example1-sweep.toml");

/// The same equations as the generated p = 2 code (docs/MATH.md sections 2, 4, 5), written by hand with
/// the same gain polynomials and the same `mu - 1/2` recursion; returns `J_x`.
fn scalar_loop(l: [f64; 3], polys: &[Vec<f64>], dt: f64, t_o: f64, t_c: f64, steps: usize) -> f64 {
    let (a1, k2, theta) = (1.0, 2.0, 25.0);
    let (g_o, g_c) = ((dt / t_o).exp_m1(), (dt / t_c).exp_m1());
    let (n_o, n_c) = ((t_o / dt).round() as usize, (t_c / dt).round() as usize);
    let (p1, p2, p3) = (&polys[0], &polys[1], &polys[2]);
    let (mut x1, mut x2) = (1.0f64, -1.0f64);
    let (mut h1, mut h2, mut h3) = (0.0f64, 0.0f64, 0.0f64);
    let (mut q_o, mut q_c) = (0.5f64, 0.5f64);
    let mut sum_x = 0.0;
    for k in 0..steps {
        let t = k as f64 * dt;
        let (s, c) = t.sin_cos();
        let d = 0.5 * (s + c);
        let y = x1;
        let e = y - h1;
        let (g1, g2, g3) = if k < n_o {
            let x = 1.0 / (q_o + 0.5);
            (
                p1[0] + x * p1[1],
                p2[0] + x * (p2[1] + x * p2[2]),
                p3[0] + x * (p3[1] + x * (p3[2] + x * p3[3])),
            )
        } else {
            (l[0], l[1], l[2])
        };
        let rho = if k < n_c {
            (1.0 - 0.5 / (q_c + 0.5)) / t_c
        } else {
            0.0
        };
        let sg = h2 + a1 * y;
        let sw = if sg > 0.0 {
            1.0
        } else if sg < 0.0 {
            -1.0
        } else {
            0.0
        };
        let u = -(rho + k2) * sg - a1 * h2 - h3 - theta * sw;
        sum_x += x1 * x1 + x2 * x2;
        let n1 = h1 + dt * (h2 + g1 * e);
        let n2 = h2 + dt * (h3 + u + g2 * e);
        let n3 = h3 + dt * (g3 * e);
        (h1, h2, h3) = (n1, n2, n3);
        x1 += dt * x2;
        x2 += dt * (u + d);
        if k < n_o {
            q_o += q_o * g_o;
        }
        if k < n_c {
            q_c += q_c * g_c;
        }
    }
    sum_x * dt
}

fn closed_loop(c: &mut Criterion) {
    let spec = parse_spec(EX1, "example1.toml").unwrap();
    let mut sc = Scenario::new(&spec, &Overrides::default()).unwrap();
    sc.config.record_every = usize::MAX;
    assert_eq!(sc.config.steps().unwrap(), 100_000);
    let r = &sc.report;
    let l = [r.observer.l[0], r.observer.l[1], r.observer.l[2]];
    let polys = r.observer.gain_polynomials.clone();
    // The two must agree before timing means anything.
    let jx_gen = sc.run("bench").unwrap().metrics.j_x;
    let jx_hand = scalar_loop(l, &polys, 1e-4, 5.0, 5.0, 100_000);
    // sgn chattering turns last-bit differences (mu recursion without compensation) into small
    // trajectory differences, so agreement is to 1e-3, not to rounding.
    assert!(
        (jx_gen - jx_hand).abs() < 1e-3 * jx_hand,
        "{jx_gen} vs {jx_hand}"
    );
    let mut g = c.benchmark_group("example1_closed_loop_1e5_steps");
    g.bench_function("generated_in_harness", |b| {
        b.iter(|| black_box(sc.run("bench").unwrap().metrics.j_x))
    });
    g.bench_function("hand_written_scalar", |b| {
        b.iter(|| black_box(scalar_loop(black_box(l), &polys, 1e-4, 5.0, 5.0, 100_000)))
    });
    g.finish();
}

fn sweep(c: &mut Criterion) {
    let spec = parse_spec(EX1_SWEEP, "example1-sweep.toml").unwrap();
    let mut g = c.benchmark_group("sweep_example1_200_runs");
    g.sample_size(10);
    for threads in [1usize, 2] {
        let opts = SweepOptions {
            runs: 200,
            seed: 1,
            threads: Some(threads),
            allow_invalid: false,
        };
        g.bench_function(format!("threads_{threads}"), |b| {
            b.iter(|| black_box(run_sweep(&spec, &opts, &|| {}).unwrap().len()))
        });
    }
    g.finish();
}

criterion_group!(benches, closed_loop, sweep);

/// `FTOFC_PROFILE=generated:R` (or `hand:R`, or `paired:R` alternating the two) runs that side of the Example 1 loop `R` times
/// without criterion, for `valgrind --tool=callgrind` (instruction counts per step are the
/// difference between two values of `R`, divided by 1e5).
fn profile(which: &str, runs: usize) {
    let spec = parse_spec(EX1, "example1.toml").unwrap();
    let mut sc = Scenario::new(&spec, &Overrides::default()).unwrap();
    sc.config.record_every = usize::MAX;
    let r = &sc.report;
    let l = [r.observer.l[0], r.observer.l[1], r.observer.l[2]];
    let polys = r.observer.gain_polynomials.clone();
    let mut acc = 0.0;
    // "paired" alternates the two, so both see the same machine conditions.
    let mut times: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    for i in 0..runs {
        let side = match which {
            "paired" if i % 2 == 0 => "generated",
            "paired" => "hand",
            w => w,
        };
        let start = std::time::Instant::now();
        acc += match side {
            "generated" => sc.run("profile").unwrap().metrics.j_x,
            "hand" => scalar_loop(black_box(l), &polys, 1e-4, 5.0, 5.0, 100_000),
            other => panic!("FTOFC_PROFILE={other}:R: expected generated, hand or paired"),
        };
        times[usize::from(side == "hand")].push(start.elapsed().as_secs_f64() * 1e3);
    }
    println!("{which} x {runs}: J_x sum {acc}");
    for (side, t) in ["generated", "hand"].iter().zip(&mut times) {
        if t.is_empty() {
            continue;
        }
        t.sort_by(f64::total_cmp);
        let (min, med) = (t[0], t[t.len() / 2]);
        println!("  {side}: ms per run: min {min:.3}, median {med:.3}");
    }
}

fn main() {
    if let Ok(v) = std::env::var("FTOFC_PROFILE") {
        let (which, runs) = v.split_once(':').unwrap_or((v.as_str(), "1"));
        profile(which, runs.parse().expect("FTOFC_PROFILE=which:runs"));
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
