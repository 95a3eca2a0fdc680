//! The sampled observer certificate against an independent dense re-check: the schedule is
//! sampled at 10^4 values of `x = 1/mu_1` in `[x_sat, 1]` (gain polynomials evaluated in `f64`
//! here, by their own Horner loop), the saturated gains added, and `A_d^T P A_d <= r^2 P` is
//! tested at every one with nalgebra's Cholesky and symmetric eigenvalues.

use ftofc_design_core::certificate::{
    sampled_certificate, verify_sampled, verify_two_phase, CertOptions,
};
use ftofc_design_core::{design_file, design_str};
use nalgebra::{DMatrix, SymmetricEigen};
use std::path::Path;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// `max eig(P^{-1/2} A_d^T P A_d P^{-1/2})`, i.e. the squared contraction of `A_d` in the
/// `P`-norm, for `A_d = I + dt (A - g c^T)`.
fn p_norm_sq(p: &DMatrix<f64>, g: &[f64], dt: f64) -> f64 {
    let n = g.len();
    let f = companion(g);
    let ad = DMatrix::identity(n, n) + f * dt;
    let l = p.clone().cholesky().expect("P > 0").l();
    let li = l.clone().try_inverse().unwrap();
    let m = &li * ad.transpose() * p * &ad * li.transpose();
    let m = (&m + m.transpose()) * 0.5;
    SymmetricEigen::new(m).eigenvalues.max()
}

/// `A - g c^T`: first column `-g`, ones on the super-diagonal.
fn companion(g: &[f64]) -> DMatrix<f64> {
    let n = g.len();
    DMatrix::from_fn(n, n, |i, j| {
        let first = if j == 0 { -g[i] } else { 0.0 };
        let sup = if j == i + 1 { 1.0 } else { 0.0 };
        first + sup
    })
}

fn dense_recheck(p_rows: &[Vec<f64>], r: f64, coeffs: &[Vec<f64>], l: &[f64], dt: f64) -> f64 {
    let n = l.len();
    let p = DMatrix::from_fn(n, n, |i, j| p_rows[i][j]);
    let x_sat = 2.0 / (1.0 + std::f64::consts::E);
    let mut worst = p_norm_sq(&p, l, dt);
    for s in 0..10_000 {
        let x = x_sat + (1.0 - x_sat) * s as f64 / 9_999.0;
        let g: Vec<f64> = coeffs
            .iter()
            .map(|c| {
                let mut acc = 0.0;
                for v in c.iter().rev() {
                    acc = acc * x + v;
                }
                acc
            })
            .collect();
        worst = worst.max(p_norm_sq(&p, &g, dt));
    }
    assert!(worst <= r * r * (1.0 + 1e-9), "{worst} > r^2 = {}", r * r);
    worst
}

#[test]
fn example_designs_are_certified_and_the_dense_recheck_agrees() {
    for spec in [
        "specs/example1.toml",
        "specs/example2.toml",
        "specs/example3.toml",
    ] {
        let rep = design_file(&root().join(spec)).unwrap();
        let sc = rep.certificates.as_ref().unwrap().sampled.clone();
        assert!(sc.verified, "{spec}: {}", sc.detail);
        let (p, r) = (sc.p.clone().unwrap(), sc.r.unwrap());
        assert!(r < 1.0);
        let coeffs = &rep.observer.gain_polynomials;
        dense_recheck(&p, r, coeffs, &rep.observer.l, rep.dt);
        // the reported P is exactly re-verifiable from the document alone
        assert!(verify_sampled(
            &p,
            r,
            coeffs,
            &rep.observer.l,
            rep.dt,
            sc.pieces
        ));
        // P >= I: its smallest eigenvalue
        let n = p.len();
        let pm = DMatrix::from_fn(n, n, |i, j| p[i][j]);
        assert!(SymmetricEigen::new(pm).eigenvalues.min() >= 1.0 - 1e-9);
        // dt_max is at least dt, and every frozen matrix is still Schur stable there (a
        // necessary condition computed independently)
        let dt_max = sc.dt_max.unwrap();
        assert!(dt_max >= rep.dt, "{spec}: {dt_max}");
        let a_o = companion(&rep.observer.l);
        for z in a_o.complex_eigenvalues().iter() {
            assert!((1.0 + dt_max * z.re).hypot(dt_max * z.im) < 1.0, "{spec}");
        }
    }
}

/// A certificate that is tightened (r below what P certifies) fails the exact check, and so
/// does a step well beyond dt_max.
#[test]
fn corrupted_certificates_are_rejected() {
    let rep = design_file(&root().join("specs/example1.toml")).unwrap();
    let sc = rep.certificates.unwrap().sampled;
    let (p, r) = (sc.p.unwrap(), sc.r.unwrap());
    let (coeffs, l) = (&rep.observer.gain_polynomials, &rep.observer.l);
    // the dense contraction at the saturated gains is a lower bound for r^2
    let n = l.len();
    let pm = DMatrix::from_fn(n, n, |i, j| p[i][j]);
    let floor = p_norm_sq(&pm, l, rep.dt).sqrt();
    assert!(!verify_sampled(
        &p,
        floor * (1.0 - 1e-9),
        coeffs,
        l,
        rep.dt,
        sc.pieces
    ));
    assert!(!verify_sampled(
        &p,
        r,
        coeffs,
        l,
        10.0 * sc.dt_max.unwrap(),
        sc.pieces
    ));
    let mut bad = p.clone();
    bad[0][1] = -bad[0][1];
    bad[1][0] = -bad[1][0];
    assert!(!verify_sampled(&bad, r, coeffs, l, rep.dt, sc.pieces));
}

/// Euler-unstable designs fail the certificate: poles at -2500 with dt = 1e-3 (the frozen
/// radius is 1.5) and, analytically, a scalar-like fast observer.
#[test]
fn euler_unstable_spec_fails_the_certificate() {
    let rep = design_file(&root().join("specs/invalid/check-euler.toml")).unwrap();
    assert!(!rep.valid);
    let c = rep
        .checks
        .iter()
        .find(|c| c.name == "sampled observer certificate")
        .unwrap();
    assert!(!c.passed, "{}", c.detail);
    let sc = rep.certificates.unwrap().sampled;
    assert!(!sc.verified && sc.p.is_none());
    // poles at -2500 (triple): |1 + dt lambda| < 1 needs dt < 2/2500 = 8e-4
    let dt_max = sc.dt_max.expect("smaller steps are certified");
    assert!(dt_max < 8e-4, "{dt_max}");
}

/// p = 1 with constant gains (g = L whatever x): the certificate reduces to one matrix, whose
/// optimal contraction is the spectral radius for a normal enough A_d; r must be at least it.
#[test]
fn constant_gains_match_the_spectral_radius_bound() {
    // (s + 2)(s + 3): L = (5, 6), polynomials constant
    let coeffs = vec![vec![5.0], vec![6.0]];
    let dt = 0.05;
    let c = sampled_certificate(&coeffs, &[5.0, 6.0], dt, &CertOptions::default());
    assert!(c.verified, "{}", c.detail);
    let rho = 1.0 - 2.0 * dt; // eigenvalues 1 - 2 dt, 1 - 3 dt
    let r = c.r.unwrap();
    assert!(r >= rho && r < 1.0, "{r}");
    // and the largest step: |1 - 3 dt| < 1 and |1 - 2 dt| < 1 need dt < 2/3
    let dt_max = c.dt_max.unwrap();
    assert!(dt_max > dt && dt_max < 2.0 / 3.0, "{dt_max}");
}

#[test]
fn design_report_names_the_check() {
    let rep = design_str(ftofc_design_core::EXAMPLE1_SPEC, "example1.toml").unwrap();
    assert!(rep
        .checks
        .iter()
        .any(|c| c.name == "sampled observer certificate" && c.passed));
    let euler = rep
        .checks
        .iter()
        .find(|c| c.name == "Euler discretization")
        .unwrap();
    assert!(euler.detail.starts_with("information"));
}

/// `profile = "fixed"`: the gains are `L` at every time, so the enclosure is the single vertex
/// `L`; its certificate is the one of the constant-gain system: `P` contracts `I + dt A_o` by
/// `r` (nalgebra, independently), and the saturated enclosure of the constant polynomials
/// `g = L` (every control point `L`) re-verifies the same `P` and `r` exactly.
#[test]
fn fixed_profile_is_certified_on_the_single_vertex_l() {
    let rep = design_file(&root().join("specs/paper/example1-fixed.toml")).unwrap();
    let sc = &rep.certificates.as_ref().unwrap().sampled;
    assert!(sc.verified, "{}", sc.detail);
    assert_eq!(sc.vertices, 1);
    let (p, r, l) = (sc.p.clone().unwrap(), sc.r.unwrap(), &rep.observer.l);
    let n = l.len();
    let pm = DMatrix::from_fn(n, n, |i, j| p[i][j]);
    assert!(p_norm_sq(&pm, l, rep.dt) <= r * r);
    let constant: Vec<Vec<f64>> = l.iter().map(|v| vec![*v]).collect();
    assert!(verify_sampled(&p, r, &constant, l, rep.dt, 4));
}

/// A `p = 6`, `m = 2` chain (the golden variant `var-p6-m2`): the jump of the gains at
/// saturation is so large that no common quadratic Lyapunov function exists for the gain curve
/// and `L`. Independent evidence (nalgebra): `F(x_sat) - F_L` has rank one, and
/// `F(x_sat) F_L` has a negative real eigenvalue, which rules a common `P` out (Shorten and
/// Narendra). The two-phase certificate is verified: its curve `P` contracts densely sampled
/// schedule matrices, `P_sat` contracts `I + dt A_L`, `P_sat <= kappa P`, and the exact
/// re-check rejects half the jump or a smaller `r_sat`.
#[test]
fn large_saturation_jump_gets_a_two_phase_certificate() {
    let spec = "name = \"p6m2\"\np = 6\nm = 2\ndt = 1e-4\n[observer]\nT = 1.0\nbandwidth = 10\n\
        sigma_S = 0.5\n[controller]\nT = 2.0\nbandwidth = 2.0\nk2 = 1.5\ntheta = 30.0\nphi = 0.01\n";
    let rep = design_str(spec, "p6m2.toml").unwrap();
    let (coeffs, l, dt) = (&rep.observer.gain_polynomials, &rep.observer.l, rep.dt);
    let n = l.len();
    let g_at = |x: f64| -> Vec<f64> {
        coeffs
            .iter()
            .map(|c| c.iter().rev().fold(0.0, |acc, v| acc * x + v))
            .collect()
    };
    let x_sat = 2.0 / (1.0 + std::f64::consts::E);
    let prod = companion(&g_at(x_sat)) * companion(l);
    let negative_real = prod
        .complex_eigenvalues()
        .iter()
        .any(|z| z.re < 0.0 && z.im.abs() < 1e-9 * z.norm());
    assert!(
        negative_real,
        "F(x_sat) F_L has no negative real eigenvalue"
    );

    let sc = &rep.certificates.as_ref().unwrap().sampled;
    assert!(sc.verified, "{}", sc.detail);
    let sat = sc.saturated.as_ref().expect("a two-phase certificate");
    let (p, r) = (sc.p.clone().unwrap(), sc.r.unwrap());
    let pm = DMatrix::from_fn(n, n, |i, j| p[i][j]);
    let ps = DMatrix::from_fn(n, n, |i, j| sat.p[i][j]);
    for s in 0..2_000 {
        let x = x_sat + (1.0 - x_sat) * s as f64 / 1_999.0;
        assert!(p_norm_sq(&pm, &g_at(x), dt) <= r * r, "x = {x}");
    }
    assert!(p_norm_sq(&ps, l, dt) <= sat.r * sat.r);
    let li = pm.clone().cholesky().unwrap().l().try_inverse().unwrap();
    let m = &li * &ps * li.transpose();
    assert!(
        SymmetricEigen::new((&m + m.transpose()) * 0.5)
            .eigenvalues
            .max()
            <= sat.jump
    );
    assert!(verify_two_phase((&p, r), sat, coeffs, l, dt, sc.pieces));
    let mut half = sat.clone();
    half.jump *= 0.5;
    assert!(!verify_two_phase((&p, r), &half, coeffs, l, dt, sc.pieces));
    let mut faster = sat.clone();
    faster.r = 1.0 - 2.0 * (1.0 - sat.r);
    assert!(!verify_two_phase(
        (&p, r),
        &faster,
        coeffs,
        l,
        dt,
        sc.pieces
    ));
}
