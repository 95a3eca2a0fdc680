//! debug
use ftofc_design_core::certificate::*;
use ftofc_design_core::{design_with, parse_spec, DesignOptions};
use std::time::{Duration, Instant};
fn spec(p: usize) -> String {
    let poles: Vec<String> = (0..=p)
        .map(|i| format!("{}", -(2.0 + i as f64 * 0.5)))
        .collect();
    let ctl = if p > 1 { "bandwidth = 1.5\n" } else { "" };
    format!(
        "name = \"bench\"\np = {p}\ndt = 1e-4\n[observer]\nT = 5.0\npoles = [{}]\n[controller]\nT = 5.0\n{ctl}k2 = 2.0\ntheta = 25.0\n",
        poles.join(", ")
    )
}
fn med(reps: usize, mut f: impl FnMut()) -> Duration {
    let mut v: Vec<Duration> = (0..reps)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed()
        })
        .collect();
    v.sort();
    v[reps / 2]
}
fn main() {
    let o = CertOptions::default();
    for p in [2usize, 8] {
        let parsed = parse_spec(&spec(p), "bench").unwrap();
        let reps = if p == 2 { 3000 } else { 200 };
        let r = design_with(&parsed, &DesignOptions::checks_only()).unwrap();
        let (l, a) = (r.observer.l.clone(), r.controller.a.clone());
        let (bo, rho) = (r.observer.beta_exact, r.controller.rho_max_exact);
        let td = med(reps, || {
            design_with(&parsed, &DesignOptions::checks_only()).unwrap();
        });
        let tf = med(reps, || {
            design_with(&parsed, &DesignOptions::default()).unwrap();
        });
        let tc = med(reps, || {
            controller_certificate(&a, rho, &o);
        });
        let to = med(reps, || {
            observer_certificate(&l, bo, &o);
        });
        let tt = med(reps, || {
            theta_bound(&l, &a, 2.0, rho, None, 25.0, &o);
        });
        println!("p={p}: design {td:?} full {tf:?} | C {tc:?} O {to:?} T {tt:?}");
    }
}
