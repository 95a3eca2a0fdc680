//! Certificates against answers known independently of the solver.

use ftofc_design_core::certificate::{
    controller_certificate, observer_certificate, theta_bound, verify_controller, verify_observer,
    CertOptions, CertSearch, ThetaBound,
};
use proptest::prelude::*;

#[path = "../benches/support/fixtures.rs"]
mod fixtures;
use fixtures::poly;

/// Controller `a_1..a_{p-1}` from the surface poles (`a_1` is the constant term).
fn surface(roots: &[f64]) -> Vec<f64> {
    let mut c = poly(roots);
    c.reverse();
    c
}

#[test]
fn diagonal_system_known_alpha() {
    // p = 2, a_1 = 1: A_t(rho) = rho - 1. With 1 <= P <= kappa the best is P = kappa,
    // alpha = 2 (1 - rho_max) P; after scaling P to >= I the ratio alpha / P is unchanged.
    let rho = 0.1;
    let c = controller_certificate(&[1.0], rho, &CertOptions::default());
    assert!(c.verified, "{}", c.detail);
    let p = c.p.as_ref().unwrap()[0][0];
    assert!(p >= 1.0);
    let ratio = c.alpha.unwrap() / p;
    assert!(
        (ratio - 2.0 * (1.0 - rho)).abs() < 1e-5,
        "alpha/P = {ratio}"
    );
}

#[test]
fn analytic_lyapunov_solution_verifies_and_corruption_is_rejected() {
    // a = (2, 3): C_a = [[0, 1], [-2, -3]], poles -1, -2. A^T P + P A = -I is solved by
    // P = [[5/4, 1/4], [1/4, 1/4]] (by hand); 8 P >= I and gives alpha = 8 at rho = 0.
    let p8 = vec![vec![10.0, 2.0], vec![2.0, 2.0]];
    let alpha = verify_controller(&p8, &[2.0, 3.0], 0.0).expect("analytic P verifies");
    assert!((alpha - 8.0).abs() < 1e-6, "alpha = {alpha}");
    // corrupted copies: P - I indefinite, and a wrong off-diagonal sign
    assert!(verify_controller(&[vec![10.0, 2.0], vec![2.0, 0.9]], &[2.0, 3.0], 0.0).is_none());
    assert!(verify_controller(&[vec![10.0, -8.0], vec![-8.0, 8.0]], &[2.0, 3.0], 0.0).is_none());
    // a solver-found certificate for the same system verifies, and a corrupted copy of it
    // (one entry pushed by 1e-3 relative in the wrong direction is not enough to be safe in
    // general, so flip the sign of the coupling) is rejected
    let c = controller_certificate(&[2.0, 3.0], 0.2, &CertOptions::default());
    assert!(c.verified, "{}", c.detail);
    let mut p = c.p.clone().unwrap();
    assert!(verify_controller(&p, &[2.0, 3.0], 0.2).is_some());
    p[0][1] = -10.0 * p[0][1] - 1.0;
    p[1][0] = p[0][1];
    assert!(verify_controller(&p, &[2.0, 3.0], 0.2).is_none());
    // shape errors are rejections, not panics
    assert!(verify_controller(&[vec![1.0, 2.0]], &[2.0, 3.0], 0.2).is_none());
}

#[test]
fn p_equal_one_is_vacuous() {
    let c = controller_certificate(&[], 0.3, &CertOptions::default());
    assert!(c.vacuous && c.verified && c.p.is_none());
    assert!(c.detail.contains("vacuous"));
}

#[test]
fn remark4_violated_reports_no_certificate_with_status() {
    // poles -1, -2, -3 (Hurwitz) but beta_o = 1.5 > 1: no P can exist.
    let o = observer_certificate(&[6.0, 11.0, 6.0], 1.5, &CertOptions::default());
    assert!(!o.verified);
    assert!(o.p.is_none());
    assert!(
        o.solver.status.contains("Infeasible"),
        "{}",
        o.solver.status
    );
    assert!(o.detail.contains("no certificate"), "{}", o.detail);
    // beta* is still reported (certificates exist below 1)
    let b = o.beta_max.unwrap();
    assert!(b < 1.0 && b > 0.8, "beta* = {b}");
}

#[test]
fn beta_max_approaches_the_spectral_abscissa() {
    // poles -2, -3, -4, -5: beta* = 2 exactly (Lyapunov: certificate iff beta < 2)
    let l = poly(&[-2.0, -3.0, -4.0, -5.0]);
    let o = observer_certificate(&l, 0.5, &CertOptions::default());
    assert!(o.verified, "{}", o.detail);
    let b = o.beta_max.unwrap();
    assert!(b > 1.8 && b <= 2.0, "beta* = {b}");
    let p = o.p.unwrap();
    assert!(verify_observer(&p, &l, 0.5).is_some());
    assert!(verify_observer(&p, &l, 2.0).is_none());
}

#[test]
fn p8_badly_scaled_companion_is_certified() {
    // p = 8, poles spread over -3..-7: the companion coefficients span about 7 decades.
    let n = 9;
    let obs: Vec<f64> = (0..n)
        .map(|i| -3.0 - 4.0 * i as f64 / (n - 1) as f64)
        .collect();
    let ctl: Vec<f64> = (0..7).map(|i| -3.0 - 4.0 * i as f64 / 6.0).collect();
    let l = poly(&obs);
    assert!(l[8] > 1e6);
    let o = observer_certificate(&l, 1.0, &CertOptions::default());
    assert!(o.verified, "{}", o.detail);
    // beta* is a lower bound (P_b <= kappa I limits how close to 3 it gets); it must at least
    // exceed beta_o, which was certified.
    let b = o.beta_max.unwrap();
    assert!((1.0..=3.0).contains(&b), "beta* = {b}");
    let c = controller_certificate(&surface(&ctl), 0.5, &CertOptions::default());
    assert!(c.verified, "{}", c.detail);
}

#[test]
fn theta_bound_dominates_the_true_peak_gain() {
    // p = 1, L = (3, 2): e_2 = (s + 3) / ((s + 1)(s + 2)) S, impulse response
    // 2 e^{-t} - e^{-2t} > 0, so the peak-to-peak gain is its integral 3/2 (by hand).
    let t = theta_bound(
        &[3.0, 2.0],
        &[],
        0.0,
        0.0,
        Some(1.0),
        25.0,
        &CertOptions::default(),
    );
    assert!(t.verified, "{}", t.detail);
    let b = t.bound.unwrap();
    assert!((1.5..4.5).contains(&b), "bound = {b}");
    assert_eq!(t.passes, Some(true));
    // theta below the bound fails; sigma_S scales the bound linearly
    let t2 = theta_bound(
        &[3.0, 2.0],
        &[],
        0.0,
        0.0,
        Some(2.0),
        1.0,
        &CertOptions::default(),
    );
    assert_eq!(t2.passes, Some(false));
    assert!((t2.bound.unwrap() - 2.0 * b).abs() < 1e-6 * b);
    // without sigma_S: a bound per unit sigma_S, no verdict
    let t3 = theta_bound(
        &[3.0, 2.0],
        &[],
        0.0,
        0.0,
        None,
        1.0,
        &CertOptions::default(),
    );
    assert!(t3.bound.is_none() && t3.passes.is_none() && t3.bound_per_sigma.is_some());
    // bad input is named
    let t4 = theta_bound(
        &[3.0, 2.0],
        &[1.0],
        0.0,
        0.0,
        Some(1.0),
        1.0,
        &CertOptions::default(),
    );
    assert!(t4.detail.contains("len(L)"));
}

/// The theta bound for p = 2, poles -1, -2, -3 (`L = (6, 11, 6)`), `a_1 = 1`, `k2 = 2`,
/// `rho_max = 0.146`, `sigma_S = 1`, `theta = 25`.
fn example1_theta(opts: &CertOptions) -> ThetaBound {
    theta_bound(&[6.0, 11.0, 6.0], &[1.0], 2.0, 0.146, Some(1.0), 25.0, opts)
}

#[test]
fn theta_bound_p2_example1_shape() {
    // p = 2, poles -1, -2, -3, a_1 = 1, k2 = 2: E = (3 + rho) e_2 + e_3; with S = 1 constant
    // the steady state is e = -A_o^{-1} b, so the bound must exceed |c^T A_o^{-1} b|.
    let t = example1_theta(&CertOptions::default());
    assert!(t.verified, "{}", t.detail);
    // steady state for A_o = [[-6,1,0],[-11,0,1],[-6,0,0]], b = e_3: e_1 = 1/6, e_2 = 1, e_3 = 11/6
    let steady = 3.0 * 1.0 + 11.0 / 6.0;
    assert!(
        t.bound.unwrap() >= steady,
        "{} < {steady}",
        t.bound.unwrap()
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]
    #[test]
    fn random_stable_pole_sets_certify(p in 1usize..=8, base in 0.5f64..3.0, gaps in prop::collection::vec(0.5f64..1.0, 9)) {
        // p + 1 distinct real observer poles, spaced by at least 0.5
        let mut obs = Vec::new();
        let mut r = -base;
        for g in gaps.iter().take(p + 1) {
            obs.push(r);
            r -= g;
        }
        let l = poly(&obs);
        let ctl: Vec<f64> = obs.iter().take(p - 1).copied().collect();
        for opts in [CertOptions::default(), sdp_only()] {
            let o = observer_certificate(&l, 0.5 * base, &opts);
            prop_assert!(o.verified, "p = {p}: {}", o.detail);
            prop_assert!(o.beta_max.unwrap() >= o.beta);
            let c = controller_certificate(&surface(&ctl), 0.5 * base, &opts);
            prop_assert!(c.verified, "p = {p}: {}", c.detail);
        }
        let t = theta_bound(&l, &surface(&ctl), 1.0, 0.5 * base, None, 1.0, &CertOptions::default());
        prop_assert!(t.verified, "p = {p}: {}", t.detail);
    }
}

fn sdp_only() -> CertOptions {
    CertOptions {
        search: CertSearch::Sdp,
        ..CertOptions::default()
    }
}

#[test]
fn lyapunov_candidate_is_the_analytic_solution() {
    // Observer L = (3, 2) (poles -1, -2), beta_o = 0: A_o = [[-3, 1], [-2, 0]] and the candidate
    // solves A_o^T P + P A_o = -I in balanced coordinates. By hand (D = I):
    // P = [[1/2, -1/2], [-1/2, 1]], smallest eigenvalue (1.5 - sqrt(1.25))/2 = 0.19, scaled by
    // 2^4 into [2, 4): P = [[8, -8], [-8, 16]] with margin eps = 16 (of -16 I), exactly.
    let o = observer_certificate(&[3.0, 2.0], 0.0, &CertOptions::default());
    assert!(o.verified, "{}", o.detail);
    assert!(o.method.starts_with("Lyapunov equation"), "{}", o.method);
    assert!(
        o.solver.status.starts_with("not run"),
        "{}",
        o.solver.status
    );
    let p = o.p.as_ref().unwrap();
    assert_eq!(p, &vec![vec![8.0, -8.0], vec![-8.0, 16.0]]);
    let eps = o.eps.unwrap();
    assert!(eps <= 16.0 && eps > 16.0 * (1.0 - 1e-6), "eps = {eps}");
}

#[test]
fn controller_margin_is_maximized_by_the_sdp() {
    // The controller certificate maximizes alpha (Clarabel SDP) in both searches; the reported
    // alpha is the exact margin of the reported P.
    for opts in [CertOptions::default(), sdp_only()] {
        let c = controller_certificate(&[2.0, 3.0], 0.0, &opts);
        assert!(c.verified, "{}", c.detail);
        assert!(c.method.starts_with("Clarabel SDP"), "{}", c.method);
        let alpha = verify_controller(c.p.as_ref().unwrap(), &[2.0, 3.0], 0.0).unwrap();
        assert!((alpha - c.alpha.unwrap()).abs() <= 1e-6 * alpha);
        // p = 2 (1 x 1): A_t(rho_max)^T P + P A_t(rho_max) = -2 (a_1 - rho) P, so
        // alpha / P = 2 (a_1 - rho) for any P.
        let c = controller_certificate(&[1.5], 0.25, &opts);
        assert!(c.verified, "{}", c.detail);
        let p = c.p.as_ref().unwrap()[0][0];
        assert!(p >= 1.0, "P = {p}");
        assert!((c.alpha.unwrap() / p - 2.5).abs() < 1e-5);
    }
}

#[test]
fn lyapunov_and_sdp_certificates_both_verify() {
    // Same problems through both searches: each P passes the independent re-check of the
    // reported numbers, and the methods say which search produced it.
    for (obs, beta_o, rho) in [
        (vec![-1.0, -2.0, -3.0], 0.4, 0.146),
        (vec![-2.0, -2.5, -3.0, -3.5, -4.0], 1.0, 0.3),
    ] {
        let l = poly(&obs);
        let a = surface(&obs[..obs.len() - 2]);
        for opts in [CertOptions::default(), sdp_only()] {
            let lyap = opts.search == CertSearch::LyapunovFirst;
            let c = controller_certificate(&a, rho, &opts);
            assert!(c.verified, "{}", c.detail);
            // the controller's alpha is maximized by the SDP in both searches
            assert!(c.method.starts_with("Clarabel SDP"), "{}", c.method);
            let alpha = verify_controller(c.p.as_ref().unwrap(), &a, rho).unwrap();
            assert!((alpha - c.alpha.unwrap()).abs() <= 1e-6 * alpha);
            let o = observer_certificate(&l, beta_o, &opts);
            assert!(o.verified, "{}", o.detail);
            assert_eq!(
                o.method.starts_with("Lyapunov equation"),
                lyap,
                "{}",
                o.method
            );
            assert_eq!(
                o.solver.status.starts_with("not run"),
                lyap,
                "{:?}",
                o.solver
            );
            assert!(verify_observer(o.p.as_ref().unwrap(), &l, beta_o).is_some());
            // beta* approaches the spectral abscissa -obs[0] from below in both searches
            let b = o.beta_max.unwrap();
            assert!(b > beta_o && b < -obs[0], "beta* = {b}");
            assert!(b > 0.7 * -obs[0], "beta* = {b}");
        }
    }
}

#[test]
fn theta_bound_agrees_between_lyapunov_and_sdp() {
    // At fixed lambda the minimal ellipsoid is the Lyapunov solution, i.e. the SDP optimum:
    // the two searches must give the same bound (up to their strictness margins).
    let t1 = example1_theta(&CertOptions::default());
    let t2 = example1_theta(&sdp_only());
    assert!(t1.verified && t2.verified, "{} / {}", t1.detail, t2.detail);
    assert!(t1.method.contains("Lyapunov equation"), "{}", t1.method);
    assert!(t2.method.contains("Clarabel SDP"), "{}", t2.method);
    assert_eq!(t1.lambda, t2.lambda);
    let (b1, b2) = (t1.bound.unwrap(), t2.bound.unwrap());
    assert!((b1 - b2).abs() < 1e-3 * b1, "{b1} vs {b2}");
    // p = 1 peak gain 3/2 (by hand, see above) is below both
    let t = theta_bound(&[3.0, 2.0], &[], 0.0, 0.0, Some(1.0), 25.0, &sdp_only());
    assert!(t.verified && t.bound.unwrap() >= 1.5, "{}", t.detail);
}

#[test]
fn infeasible_problem_falls_back_to_the_sdp_for_its_status() {
    // The Lyapunov test fails (A_o + 1.5 I is not Hurwitz), so the SDP runs and its status is
    // reported, in both searches; the same for the controller (C_a + rho I not Hurwitz).
    for opts in [CertOptions::default(), sdp_only()] {
        let o = observer_certificate(&[6.0, 11.0, 6.0], 1.5, &opts);
        assert!(!o.verified && o.p.is_none());
        assert!(o.solver.status.contains("Infeasible"), "{:?}", o.solver);
        assert!(o.method.starts_with("Clarabel SDP"), "{}", o.method);
        let c = controller_certificate(&[2.0, 3.0], 1.2, &opts);
        assert!(!c.verified && c.p.is_none(), "{}", c.detail);
        assert!(c.solver.status.contains("Infeasible"), "{:?}", c.solver);
    }
}

#[test]
fn theta_bound_p8_sdp_ellipsoid_verifies_and_agrees() {
    // p = 8, observer poles -2, -2.5, ..., -6, surface roots all -1.5: whitening the badly
    // scaled companion matrix is ill-conditioned, and the SDP's ellipsoid mapped back in
    // floating point failed the exact re-check; mapped back exactly it passes.
    let obs: Vec<f64> = (0..9).map(|i| -(2.0 + 0.5 * f64::from(i))).collect();
    let l = poly(&obs);
    let a = surface(&[-1.5; 7]);
    let run = |opts: &CertOptions| theta_bound(&l, &a, 2.0, 0.146, Some(1.0), 25.0, opts);
    let (t1, t2) = (run(&CertOptions::default()), run(&sdp_only()));
    assert!(t1.verified && t2.verified, "{} / {}", t1.detail, t2.detail);
    assert!(t2.method.contains("Clarabel SDP"), "{}", t2.method);
    let (b1, b2) = (t1.bound.unwrap(), t2.bound.unwrap());
    assert!((b1 - b2).abs() < 1e-3 * b1, "{b1} vs {b2}");
}
