//! Times both certificates (with the beta* bisection) for p = 2 and p = 8.
use ftofc_design_core::certificate::*;
fn poly(roots: &[f64]) -> Vec<f64> {
    let mut c = vec![1.0];
    for &r in roots {
        let mut next = vec![0.0; c.len() + 1];
        for (i, ci) in c.iter().enumerate() {
            next[i] += ci;
            next[i + 1] -= r * ci;
        }
        c = next;
    }
    c[1..].to_vec()
}
fn main() {
    for p in [2usize, 8] {
        let obs: Vec<f64> = (0..=p).map(|i| -3.0 - 4.0 * i as f64 / p as f64).collect();
        let l = poly(&obs);
        let mut a = poly(&obs[..p - 1]);
        a.reverse();
        let o = CertOptions::default();
        let reps = if p == 2 { 50 } else { 3 };
        let t = std::time::Instant::now();
        let mut ok = true;
        for _ in 0..reps {
            ok &= controller_certificate(&a, 0.3, &o).verified;
            ok &= observer_certificate(&l, 1.0, &o).verified;
        }
        println!(
            "p = {p}: {:?} per design (both certificates), verified {ok}",
            t.elapsed() / reps
        );
    }
}
