//! Example 1 (docs/MATH.md section 6): the generated observer against the design library's dense
//! `M^{-1}(w + mu_o L)` gains in a plain loop, and `z = M e` against `z' = A_o z + mu_o b S`.

use ftofc_runtime::{ftofc, Design};
use serde_json::Value;
use std::path::Path;

#[ftofc(p = 2)]
struct Loop;

fn example1(dt: Option<f64>) -> (Design, Value) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../specs/example1.toml");
    let report = ftofc_design_core::design_file(&path).expect("example1 designs");
    let mut doc: Value = serde_json::from_str(&report.to_json()).unwrap();
    if let Some(dt) = dt {
        doc["dt"] = dt.into();
        doc["digest"] = ftofc_document::digest(&doc).into();
    }
    (Design::from_json(&doc.to_string()).unwrap(), doc)
}

fn d(t: f64) -> f64 {
    (t.sin() + t.cos()) / 2.0
}

fn d_dot(t: f64) -> f64 {
    (t.cos() - t.sin()) / 2.0
}

/// Closed loop with Euler plant `x1' = x2, x2' = u + d(t)`; returns per sample
/// `(t_k, xi_k = (x1, x2, d(t_k)), xih_k, u_k)`.
type Sample = (f64, [f64; 3], [f64; 3], f64);

fn closed_loop(design: &Design, t_end: f64) -> Vec<Sample> {
    let mut c = Loop::new(design).unwrap();
    let dt = design.dt();
    let mut x = [1.0, -1.0];
    let steps = (t_end / dt).round() as usize;
    let mut out = Vec::with_capacity(steps);
    for k in 0..steps {
        let t = k as f64 * dt;
        let xh = c.estimates();
        let u = c.step(x[0]);
        out.push((t, [x[0], x[1], d(t)], xh, u));
        x = [x[0] + dt * x[1], x[1] + dt * (u + d(t))];
    }
    out
}

#[test]
fn generated_observer_matches_dense_gains_to_1e12() {
    let (design, _) = example1(None);
    let (p, m, t_o, dt) = (design.p(), design.m(), design.t_o(), design.dt());
    let l = design.l().to_vec();
    let run = closed_loop(&design, 10.0);
    // Independent observer: dense gains at t_k, same y_k and applied u_k.
    let mut xr = [0.0f64; 3];
    let mut worst = [0.0f64; 3];
    let mut scale = [0.0f64; 3];
    for (t, xi, xh, u) in &run {
        for i in 0..3 {
            let (e_gen, e_ref) = (xi[i] - xh[i], xi[i] - xr[i]);
            worst[i] = worst[i].max((e_gen - e_ref).abs());
            scale[i] = scale[i].max(e_ref.abs());
        }
        let g = if *t < t_o {
            ftofc_design_core::dense_gains(p, m, t_o, &l, *t)
        } else {
            l.clone()
        };
        let e = xi[0] - xr[0];
        xr = [
            xr[0] + dt * (xr[1] + g[0] * e),
            xr[1] + dt * (xr[2] + u + g[1] * e),
            xr[2] + dt * (g[2] * e),
        ];
    }
    for i in 0..3 {
        let rel = worst[i] / scale[i];
        eprintln!(
            "e_{}: max |e_gen - e_dense| / max |e_dense| = {rel:.3e}",
            i + 1
        );
        assert!(rel <= 1e-12, "component {i}: {rel:e}");
    }
    // A comparison of two zero trajectories would prove nothing: the errors are O(1).
    assert!(scale.iter().all(|s| *s > 0.1), "{scale:?}");
}

fn binom(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// `mu_o^{(r)}(t)` for `mu_o = ((1 + e^{t/T})/2)^k`, by the binomial expansion.
fn mu_o_deriv(k: usize, t_o: f64, t: f64, r: i32) -> f64 {
    (0..=k)
        .map(|j| binom(k, j) * (j as f64 / t_o).powi(r) * (j as f64 * t / t_o).exp())
        .sum::<f64>()
        / 2f64.powi(k as i32)
}

/// Max over `t_k < t_end` of `|(z_{k+1} - z_k)/dt - (A_o z_k + mu_o b S)|`, and of `|z'|`.
fn z_residual(dt: f64, t_end: f64) -> (f64, f64) {
    let (design, _) = example1(Some(dt));
    let (p, t_o) = (design.p(), design.t_o());
    let n = p + 1;
    let k = p + design.m() + 1;
    let l = design.l().to_vec();
    let run = closed_loop(&design, t_end + 2.0 * dt);
    let z_of = |t: f64, e: [f64; 3]| -> [f64; 3] {
        let mut z = [0.0; 3];
        for i in 0..n {
            for j in 0..=i {
                let sign = if (i - j) % 2 == 0 { 1.0 } else { -1.0 };
                z[i] +=
                    sign * binom(n - 1 - j, i - j) * mu_o_deriv(k, t_o, t, (i - j) as i32) * e[j];
            }
        }
        z
    };
    let err = |s: &Sample| [s.1[0] - s.2[0], s.1[1] - s.2[1], s.1[2] - s.2[2]];
    let (mut worst, mut size) = (0.0f64, 0.0f64);
    for w in run.windows(2) {
        let t = w[0].0;
        if t >= t_end {
            break;
        }
        let (z0, z1) = (z_of(t, err(&w[0])), z_of(w[1].0, err(&w[1])));
        // A_o z: first column -L, ones on the super-diagonal; b = e_n.
        let mu_o = mu_o_deriv(k, t_o, t, 0);
        for i in 0..n {
            let mut rhs = -l[i] * z0[0] + if i + 1 < n { z0[i + 1] } else { 0.0 };
            if i + 1 == n {
                rhs += mu_o * d_dot(t);
            }
            let lhs = (z1[i] - z0[i]) / dt;
            worst = worst.max((lhs - rhs).abs());
            size = size.max(lhs.abs());
        }
    }
    (worst, size)
}

#[test]
fn z_follows_the_linear_error_system_to_first_order() {
    let (r1, s1) = z_residual(2e-4, 1.0);
    let (r2, _) = z_residual(1e-4, 1.0);
    eprintln!("residual dt=2e-4: {r1:.3e}, dt=1e-4: {r2:.3e}, |z'| up to {s1:.3e}");
    assert!(r2 < 1e-2 * s1, "residual {r2} against |z'| {s1}");
    let ratio = r1 / r2;
    assert!(
        (1.7..2.3).contains(&ratio),
        "first-order convergence, ratio {ratio}"
    );
}
