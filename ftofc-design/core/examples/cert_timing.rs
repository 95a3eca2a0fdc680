//! Times the certificates for p = 2 and p = 8 (observer poles spread over -3..-7): controller,
//! observer (with the beta* bisection) and the theta bound, for both searches (Lyapunov
//! equation first, the default; Clarabel SDP only). Prints medians over repeated runs.
//! Run: `cargo run --release -p ftofc-design-core --example cert_timing`.
use ftofc_design_core::certificate::*;
use std::time::{Duration, Instant};

#[path = "../benches/support/fixtures.rs"]
mod fixtures;
use fixtures::poly;

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn time(reps: usize, mut f: impl FnMut() -> bool) -> (Duration, bool) {
    let mut ok = true;
    let mut v = Vec::with_capacity(reps);
    for _ in 0..reps {
        let t = Instant::now();
        ok &= f();
        v.push(t.elapsed());
    }
    (median(v), ok)
}

fn main() {
    for search in [CertSearch::LyapunovFirst, CertSearch::Sdp] {
        let o = CertOptions {
            search,
            ..CertOptions::default()
        };
        for p in [2usize, 8] {
            let obs: Vec<f64> = (0..=p).map(|i| -3.0 - 4.0 * i as f64 / p as f64).collect();
            let l = poly(&obs);
            let mut a = poly(&obs[..p - 1]);
            a.reverse();
            let reps = match (search, p) {
                (CertSearch::LyapunovFirst, 2) => 2000,
                (CertSearch::LyapunovFirst, _) => 50,
                (_, 2) => 100,
                _ => 5,
            };
            let (tc, okc) = time(reps, || controller_certificate(&a, 0.3, &o).verified);
            let (to, oko) = time(reps, || observer_certificate(&l, 1.0, &o).verified);
            let (tt, okt) = time(reps, || {
                theta_bound(&l, &a, 2.0, 0.3, Some(1.0), 25.0, &o).verified
            });
            println!(
                "{search:?} p = {p}: controller {tc:?}, observer {to:?}, theta {tt:?}, sum {:?} (medians of {reps}), verified {}",
                tc + to + tt,
                okc && oko && okt
            );
        }
    }
}
