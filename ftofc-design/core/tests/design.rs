//! Design results checked against values computed another way: Vieta's formulas, binomial
//! coefficients, analytic bounds and hand-derived gains.

use ftofc_design_core::{design_str, design_str_with, parse_spec, DesignOptions, DesignReport};

/// The exact checks only: these tests loop over many designs, the SDP certificates are tested
/// in `certificates.rs` and once end to end below.
fn checks_only(text: &str) -> DesignReport {
    design_str_with(text, "t", &DesignOptions::checks_only()).unwrap()
}

fn spec(p: usize, observer: &str, controller: &str) -> String {
    format!(
        "name = \"t\"\np = {p}\ndt = 1e-4\n[observer]\nT = 5.0\n{observer}\n[controller]\nT = 5.0\nk2 = 2.0\ntheta = 25.0\n{controller}\n"
    )
}

#[test]
fn printed_example1_eigenvalues_satisfy_vieta_and_fail_remark4() {
    let r = checks_only(&spec(2, "L = [0.5, 25.0, 5.0]", "a = [1.0]"));
    let ev = &r.observer.eigenvalues;
    // Sum of roots = -L_1, product = -L_3 for s^3 + L_1 s^2 + L_2 s + L_3.
    let sum: f64 = ev.iter().map(|z| z[0]).sum();
    assert!((sum + 0.5).abs() < 1e-12);
    let (re, im) = ev.iter().fold((1.0, 0.0), |(a, b), z| {
        (a * z[0] - b * z[1], a * z[1] + b * z[0])
    });
    assert!((re + 5.0).abs() < 1e-10 && im.abs() < 1e-10);
    assert!(!r.valid && !r.observer.remark4_exact && !r.observer.remark4_printed);
    let e = std::f64::consts::E;
    assert!((r.observer.beta_exact - 3.0 * e / (5.0 * (1.0 + e))).abs() < 1e-15);
    assert!((r.observer.beta_printed - 0.3).abs() < 1e-15);
    assert!((r.controller.rho_max_exact - e / (5.0 * (1.0 + e))).abs() < 1e-15);
    assert!((r.controller.rho_max_printed - 0.1).abs() < 1e-15);
}

#[test]
fn repeated_poles_give_binomial_gains_for_p_8() {
    let r = checks_only(&spec(8, "bandwidth = 2.0", "bandwidth = 2.0"));
    // (s + 2)^9: L_i = C(9, i) 2^i.
    let binom9 = [9.0, 36.0, 84.0, 126.0, 126.0, 84.0, 36.0, 9.0, 1.0];
    let l: Vec<f64> = (0..9)
        .map(|i| binom9[i] * 2f64.powi(i as i32 + 1))
        .collect();
    assert_eq!(r.observer.l, l);
    // (s + 2)^7 ascending: a_i = C(7, i-1) 2^(8-i).
    let a: Vec<f64> = (0..7)
        .map(|i| [1.0, 7.0, 21.0, 35.0, 35.0, 21.0, 7.0][i] * 2f64.powi(7 - i as i32))
        .collect();
    assert_eq!(r.controller.a, a);
    // The 9-fold root: floating eigenvalues scatter, but the exact decision passes and agrees.
    assert!(r.valid, "{:#?}", r.checks);
}

#[test]
fn complex_pair_counts_twice() {
    let r = checks_only(&spec(
        2,
        "poles = [-6.0, { re = -5.0, im = 2.0 }]",
        "a = [1.0]",
    ));
    // (s + 6)(s^2 + 10 s + 29) = s^3 + 16 s^2 + 89 s + 174
    assert_eq!(r.observer.l, vec![16.0, 89.0, 174.0]);
}

#[test]
fn decimal_marginal_case_is_decided_exactly() {
    // s^3 + 0.1 s^2 + 0.9 s + 0.09 = (s + 0.1)(s^2 + 0.9): roots on the imaginary axis.
    // In binary floating point 0.1 * 0.9 > 0.09, which would wrongly pass a float Routh test.
    let (l1, l2, l3) = std::hint::black_box((0.1f64, 0.9f64, 0.09f64));
    assert!(l1 * l2 > l3);
    let r = checks_only(&spec(2, "L = [0.1, 0.9, 0.09]", "a = [1.0]"));
    let hurwitz = r.checks.iter().find(|c| c.name == "A_o Hurwitz").unwrap();
    assert!(!hurwitz.passed, "{}", hurwitz.detail);
    assert!(hurwitz.detail.contains("zero pivot"), "{}", hurwitz.detail);
    assert!(!hurwitz.detail.contains("disagree"), "{}", hurwitz.detail);
}

#[test]
fn p1_gain_matches_hand_derivation_and_corollary_is_vacuous() {
    for m in [0usize, 3] {
        let text = spec(1, "L = [3.0, 2.0]", "").replace("p = 1\n", &format!("p = 1\nm = {m}\n"));
        let r = checks_only(&text);
        let k = (1 + m + 1) as f64;
        // g_1 = L_1 + (2 - x) k / T_o
        assert!((r.observer.gain_polynomials[0][0] - (3.0 + 2.0 * k / 5.0)).abs() < 1e-12);
        assert!((r.observer.gain_polynomials[0][1] + k / 5.0).abs() < 1e-12);
        let cor = r.checks.iter().find(|c| c.name == "Corollary 1").unwrap();
        assert!(cor.passed && cor.detail.contains("vacuous"));
        assert!(r.controller.a.is_empty());
    }
}

#[test]
fn random_stable_pole_sets_are_valid_for_p_1_to_8() {
    // Deterministic pseudo-random poles with real parts in [-9, -1.5] (LCG), real and complex,
    // all p; -1.5 clears the largest Remark 4 bound here (p = 8: 9 e/(5 (1 + e)) = 1.316).
    let mut state: u64 = 12345;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for p in 1..=8 {
        for _ in 0..4 {
            let mut poles = Vec::new();
            let mut count = 0;
            while count < p + 1 {
                let re = -(1.5 + 7.5 * next());
                let re = (re * 100.0).round() / 100.0;
                if count + 2 <= p + 1 && next() < 0.4 {
                    let im = ((0.5 + 3.0 * next()) * 100.0).round() / 100.0;
                    poles.push(format!("{{ re = {re}, im = {im} }}"));
                    count += 2;
                } else {
                    poles.push(format!("{re}"));
                    count += 1;
                }
            }
            let obs = format!("poles = [{}]", poles.join(", "));
            let r = checks_only(&spec(p, &obs, if p > 1 { "bandwidth = 1.5" } else { "" }));
            assert!(r.valid, "p = {p}, {obs}: {:#?}", r.failed());
            // The exact Hurwitz decision agrees with the placed poles (all negative).
            assert!(r.observer.eigenvalues.iter().all(|z| z[0] < 0.0));
        }
    }
}

#[test]
fn spec_numbers_keep_their_exact_decimal() {
    let s = parse_spec(&spec(2, "L = [0.1, 0.3, 0.03]", "a = [1.0]"), "t").unwrap();
    assert_eq!(
        s.dt.exact,
        num_rational::BigRational::new(1.into(), 10_000.into())
    );
}

#[test]
fn certificates_run_end_to_end_and_fail_for_the_printed_gains() {
    let good = design_str(&spec(2, "poles = [-2.0, -3.0, -4.0]", "a = [1.0]"), "t").unwrap();
    let cert = good
        .certificates
        .as_ref()
        .expect("certificates are on by default");
    assert!(
        cert.controller.verified && cert.observer.verified,
        "{:#?}",
        good.failed()
    );
    assert!(good.valid);
    // beta* is at most the true decay rate 2 (slowest pole) and above beta_o.
    let bm = cert.observer.beta_max.unwrap();
    assert!(bm > good.observer.beta_exact && bm <= 2.0 + 1e-9, "{bm}");
    // Printed gains violate Remark 4: no observer certificate can exist.
    let bad = design_str(&spec(2, "L = [0.5, 25.0, 5.0]", "a = [1.0]"), "t").unwrap();
    let oc = &bad.certificates.as_ref().unwrap().observer;
    assert!(!oc.verified);
    assert!(bad
        .failed()
        .iter()
        .any(|c| c.name == "Remark 4 certificate"));
}
