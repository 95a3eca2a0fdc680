//! Times the sampled observer certificate alone and the full design with every certificate for
//! the bench specs p = 2 and p = 8 (medians). Run:
//! `cargo run --release -p ftofc-design-core --example sampled_timing`.
use ftofc_design_core::certificate::{sampled_certificate, CertOptions};
use ftofc_design_core::{design_with, parse_spec, DesignOptions};
use std::time::{Duration, Instant};

#[path = "../benches/support/fixtures.rs"]
mod fixtures;

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn main() {
    for (p, reps) in [(2usize, 200), (8, 10)] {
        let spec = parse_spec(&fixtures::bench_spec(p), "bench").expect("valid bench spec");
        let rep = design_with(&spec, &DesignOptions::default()).expect("designs");
        let sc = &rep.certificates.as_ref().expect("certificates").sampled;
        let (coeffs, l, dt) = (&rep.observer.gain_polynomials, &rep.observer.l, rep.dt);
        let opts = CertOptions::default();
        let ts: Vec<Duration> = (0..reps)
            .map(|_| {
                let t = Instant::now();
                let c = sampled_certificate(coeffs, l, dt, &opts);
                assert_eq!(c.verified, sc.verified);
                t.elapsed()
            })
            .collect();
        let td: Vec<Duration> = (0..reps)
            .map(|_| {
                let t = Instant::now();
                design_with(&spec, &DesignOptions::default()).expect("designs");
                t.elapsed()
            })
            .collect();
        println!(
            "p = {p}: sampled certificate {:?}, full design with all certificates {:?} (medians of {reps}); verified {}, r = {:?}, dt_max = {:?}, {} vertices, solver {}",
            median(ts),
            median(td),
            sc.verified,
            sc.r,
            sc.dt_max,
            sc.vertices,
            sc.solver.status
        );
    }
}
