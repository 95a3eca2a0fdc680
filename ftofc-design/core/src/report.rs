//! The human-readable design report printed by the CLI.

use crate::design::DesignReport;
use crate::eig::format_eigenvalues;
use crate::profile::Rates;
use crate::spec::Profile;
use std::fmt::Write;

fn list(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
    format!("[{}]", parts.join(", "))
}

fn poly(c: &[f64]) -> String {
    let parts: Vec<String> = c
        .iter()
        .enumerate()
        .filter(|(_, v)| **v != 0.0)
        .map(|(j, v)| match j {
            0 => format!("{v:.6}"),
            1 => format!("{v:+.6} x"),
            _ => format!("{v:+.6} x^{j}"),
        })
        .collect();
    if parts.is_empty() {
        "0".to_string()
    } else {
        parts.join(" ")
    }
}

/// Renders the report as text: gains, eigenvalues, both bounds, each check and the verdict.
///
/// ```
/// use ftofc_design_core::{design_str_with, report::render_text, DesignOptions, EXAMPLE1_SPEC};
///
/// let opts = DesignOptions::checks_only();
/// let report = design_str_with(EXAMPLE1_SPEC, "example1.toml", &opts)?;
/// let text = render_text(&report, "example1.toml");
/// assert!(text.contains(&report.name));
/// # Ok::<(), ftofc_design_core::Error>(())
/// ```
pub fn render_text(r: &DesignReport, origin: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "ftofc design report: {} ({origin})",
        crate::error::echo_name(&r.name)
    );
    let _ = writeln!(
        s,
        "  p = {}, m = {}, k = p + m + 1 = {}, dt = {:e} s",
        r.p, r.m, r.observer.k, r.dt
    );
    observer_section(&mut s, &r.observer);
    controller_section(&mut s, &r.controller);
    let d = &r.discretization;
    let _ = writeln!(
        s,
        "\ndiscretization ({}, dt = {:e} s): max frozen-time spectral radius {:.8} -> {} (information; the sampled observer certificate decides)",
        d.method,
        d.dt,
        d.max_spectral_radius,
        if d.stable { "stable" } else { "UNSTABLE" }
    );
    if let Some(cert) = &r.certificates {
        certificates_section(&mut s, cert);
    }
    if !r.assumptions.is_empty() {
        let _ = writeln!(s, "\nassumptions (docs/MATH.md section 11):");
        for a in &r.assumptions {
            let _ = writeln!(s, "  - {a}");
        }
    }
    checks_section(&mut s, r);
    s
}

/// `", profile P"` for a profile other than the default, else nothing.
fn profile_note(p: Profile) -> String {
    if p.is_saturated() {
        String::new()
    } else {
        format!(", profile {}", p.name())
    }
}

/// The observer part of [`render_text`].
fn observer_section(s: &mut String, o: &ftofc_document::ObserverReport) {
    let _ = writeln!(
        s,
        "\nobserver (FT-ESO): T_o = {} s, w_o = {}{}",
        o.t,
        o.w,
        profile_note(o.profile)
    );
    let _ = writeln!(s, "  L             = {}", list(&o.l));
    let _ = writeln!(
        s,
        "  eig(A_o)      = {}",
        format_eigenvalues(&o.eigenvalues, 6)
    );
    let _ = writeln!(
        s,
        "  Remark 4 bound: beta_o exact = {:.6} ({}), printed = {:.6} (k/(2 T_o))",
        o.beta_exact,
        Rates(o.profile).sup_text("k", "T_o"),
        o.beta_printed
    );
    let _ = writeln!(
        s,
        "                  exact: {}, printed: {}",
        pass(o.remark4_exact),
        pass(o.remark4_printed)
    );
    let _ = match o.profile {
        Profile::Saturated => writeln!(
            s,
            "  gains for t < T_o, x = 1/mu_1 in ({:.4}, 1]:",
            2.0 / (1.0 + std::f64::consts::E)
        ),
        Profile::Unbounded => writeln!(s, "  gains for all t, x = 1/mu_1 in (0, 1]:"),
        Profile::Fixed => writeln!(s, "  gains g = L for all t (profile fixed; not used):"),
    };
    for (i, g) in o.gain_polynomials.iter().enumerate() {
        let _ = writeln!(s, "    g_{}(x) = {}", i + 1, poly(g));
    }
}

/// The controller part of [`render_text`].
fn controller_section(s: &mut String, c: &ftofc_document::ControllerReport) {
    let _ = writeln!(
        s,
        "\ncontroller (FT-OFC): T_c = {} s, w_c = {}{}",
        c.t,
        c.w,
        profile_note(c.profile)
    );
    let _ = writeln!(s, "  a             = {}", list(&c.a));
    let _ = writeln!(
        s,
        "  eig(C_a)      = {}",
        format_eigenvalues(&c.eigenvalues, 6)
    );
    let _ = writeln!(
        s,
        "  rho_max       : exact = {:.6} ({}), printed = {:.6} (1/(2 T_c))",
        c.rho_max_exact,
        Rates(c.profile).sup_text("1", "T_c"),
        c.rho_max_printed
    );
    let _ = writeln!(
        s,
        "  Corollary 1   : exact: {}, printed: {}",
        pass(c.corollary1),
        pass(c.corollary1_printed)
    );
    let limits = match (c.u_min, c.u_max) {
        (None, None) => "none".to_string(),
        (lo, hi) => format!(
            "[{}, {}]",
            lo.map_or("-inf".into(), |v| v.to_string()),
            hi.map_or("+inf".into(), |v| v.to_string())
        ),
    };
    let law = if c.phi > 0.0 {
        format!("sat(v/{})", c.phi)
    } else {
        "sgn".to_string()
    };
    let _ = writeln!(
        s,
        "  k2 = {}, theta = {}, switching = {law}, b0 = {}, output limits {limits}",
        c.k2, c.theta, c.b0
    );
}

/// The certificates part of [`render_text`].
fn certificates_section(s: &mut String, cert: &ftofc_document::CertificatesReport) {
    let _ = writeln!(
        s,
        "\ncertificates (Lyapunov equation or Clarabel SDP, re-verified in exact rational arithmetic):"
    );
    let cc = &cert.controller;
    let _ = writeln!(
        s,
        "  controller (Theorem 1): {} - {}",
        status(cc.verified, cc.vacuous),
        cc.detail
    );
    if let Some(p) = &cc.p {
        let _ = writeln!(s, "    P = {}", matrix(p));
    }
    if !cc.vacuous {
        let _ = writeln!(s, "    found by: {}", search_name(&cc.method, &cc.solver));
    }
    let oc = &cert.observer;
    let _ = writeln!(
        s,
        "  observer (Remark 4): {} - {}",
        status(oc.verified, false),
        oc.detail
    );
    if let Some(p) = &oc.p {
        let _ = writeln!(s, "    P = {}", matrix(p));
    }
    let _ = writeln!(s, "    found by: {}", search_name(&oc.method, &oc.solver));
    if let Some(bm) = oc.beta_max {
        let _ = writeln!(
            s,
            "    largest certified decay rate beta* = {bm:.4} (margin beta* - beta_o = {:.4})",
            bm - oc.beta
        );
    }
    let th = &cert.theta;
    let _ = writeln!(s, "  theta (eq. 45 bound): {}", th.detail);
    let _ = writeln!(s, "    found by: {}", search_name(&th.method, &th.solver));
    if let Some(st) = &th.sampled {
        let _ = writeln!(
            s,
            "  theta (sampled loop, docs/MATH.md section 12): {}",
            st.detail
        );
    }
    let sc = &cert.sampled;
    let _ = writeln!(
        s,
        "  sampled observer (explicit Euler, whole schedule): {} - {}",
        status(sc.verified, false),
        sc.detail
    );
    if let Some(p) = &sc.p {
        let _ = writeln!(s, "    P = {}", matrix(p));
    }
    if let Some(ro) = &sc.roundoff {
        let _ = writeln!(s, "    round-off of the generated observer: {}", ro.detail);
    }
}

/// The checks and the verdict of [`render_text`].
fn checks_section(s: &mut String, r: &DesignReport) {
    let _ = writeln!(s, "\nchecks:");
    for ch in &r.checks {
        let _ = writeln!(
            s,
            "  [{}] {}: {}",
            if ch.passed { "pass" } else { "FAIL" },
            ch.name,
            ch.detail
        );
        if let Some(h) = &ch.hint {
            let _ = writeln!(s, "         hint: {h}");
        }
    }
    let failed = r.failed();
    if failed.is_empty() {
        let _ = writeln!(s, "\nverdict: VALID - all {} checks pass", r.checks.len());
        if let Some(w) = crate::hint::noise_warning(r) {
            let _ = writeln!(s, "warning: {w}");
        }
    } else {
        let names: Vec<&str> = failed.iter().map(|c| c.name.as_str()).collect();
        let _ = writeln!(
            s,
            "\nverdict: INVALID - {} of {} checks fail: {}",
            failed.len(),
            r.checks.len(),
            names.join(", ")
        );
    }
}

/// Which search produced a certificate, with Clarabel's status when it ran.
fn search_name(method: &str, solver: &crate::certificate::SolverOutcome) -> String {
    let what = if method.contains("Clarabel SDP") {
        "Clarabel SDP"
    } else if method.contains("Lyapunov equation") {
        "Lyapunov equation"
    } else {
        "-"
    };
    if solver.status.starts_with("not run") {
        what.to_string()
    } else {
        format!(
            "{what} (solver status {}, {} iterations)",
            solver.status, solver.iterations
        )
    }
}

fn status(verified: bool, vacuous: bool) -> &'static str {
    match (verified, vacuous) {
        (_, true) => "vacuous",
        (true, false) => "verified",
        (false, false) => "NOT verified",
    }
}

fn matrix(p: &[Vec<f64>]) -> String {
    let rows: Vec<String> = p
        .iter()
        .map(|r| {
            list(
                &r.iter()
                    .map(|v| (v * 1e6).round() / 1e6)
                    .collect::<Vec<_>>(),
            )
        })
        .collect();
    format!("[{}]", rows.join(", "))
}

fn pass(b: bool) -> &'static str {
    if b {
        "pass"
    } else {
        "FAIL"
    }
}
