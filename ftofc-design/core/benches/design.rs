//! `design` for p = 1, 2, 4, 8: the exact checks only (spec already parsed; placement, exact
//! Routh-Hurwitz bounds, gain derivation and its symbolic proof, eigenvalue cross-checks, the
//! Euler discretization check), and the full design with certificates for p = 2 and 8, both
//! with the default search (Lyapunov equation first) and with the Clarabel SDP only.
//! Run: `cargo bench -p ftofc-design-core --bench design`.

// `criterion_group!` defines an undocumented public function.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use ftofc_design_core::certificate::{CertOptions, CertSearch};
use ftofc_design_core::{design_with, parse_spec, DesignOptions};
use std::hint::black_box;

#[path = "support/fixtures.rs"]
mod fixtures;
use fixtures::bench_spec as spec;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("design");
    let fast = DesignOptions::checks_only();
    for p in [1usize, 2, 4, 8] {
        let parsed = parse_spec(&spec(p), "bench").expect("valid bench spec");
        assert!(design_with(&parsed, &fast).expect("designs").valid);
        group.bench_function(format!("p={p}"), |b| {
            b.iter(|| design_with(black_box(&parsed), &fast).expect("designs"))
        });
    }
    group.finish();
    let mut group = c.benchmark_group("design+certificates");
    group.sample_size(40);
    let full = DesignOptions::default();
    let sdp = DesignOptions {
        cert: CertOptions {
            search: CertSearch::Sdp,
            ..CertOptions::default()
        },
        ..DesignOptions::default()
    };
    for p in [2usize, 8] {
        let parsed = parse_spec(&spec(p), "bench").expect("valid bench spec");
        for (name, opts) in [("", &full), ("sdp/", &sdp)] {
            let r = design_with(&parsed, opts).expect("designs");
            let c = r.certificates.as_ref().expect("certificates requested");
            // the SDP-only search may end in "solver claimed, not verified" (p = 8 theta)
            assert!(c.controller.verified && c.observer.verified);
            assert!(c.theta.verified || !name.is_empty());
            group.bench_function(format!("{name}p={p}"), |b| {
                b.iter(|| design_with(black_box(&parsed), opts).expect("designs"))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
