//! The design pipeline: spec -> placed gains -> exact and floating checks -> a [`DesignReport`]
//! (the JSON document of `ftofc-design design --json`, see `docs/DESIGN-JSON.md`).

use crate::certificate::{
    controller_certificate, observer_certificate, theta_bound, CertOptions, ControllerCertificate,
    ObserverCertificate, ThetaBound,
};
use crate::checks::{bound_check, Bound, BoundCheck, Check};
use crate::discretize::check_euler;
use crate::discretize::observer_matrix;
use crate::eig::{companion, eigenvalues, format_eigenvalues, Eigenvalue};
use crate::error::{Error, Result};
use crate::gains::{dense_gains, derive, gains_from_polynomials};
use crate::place::{observer_gains, surface_gains};
use crate::profile::{
    beta_exact, beta_printed, beta_printed_q, observer_exponent, rho_max_exact, rho_max_printed,
    rho_max_printed_q,
};
use crate::rational::q_int;
use crate::routh::routh_hurwitz;
use crate::spec::{load_spec, parse_spec, Spec};
use serde::Serialize;
use std::path::Path;

/// Observer part of the report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ObserverReport {
    /// `T_o` (s).
    #[serde(rename = "T")]
    pub t: f64,
    /// Saturation weight.
    pub w: f64,
    /// `L_1..L_n`.
    #[serde(rename = "L")]
    pub l: Vec<f64>,
    /// Exponent `k = p + m + 1`.
    pub k: usize,
    /// Eigenvalues of `A_o`, `[re, im]`.
    pub eigenvalues: Vec<Eigenvalue>,
    /// Printed Remark 4 bound `k/(2 T_o)`.
    pub beta_printed: f64,
    /// Exact Remark 4 bound `k e/((1+e) T_o)`.
    pub beta_exact: f64,
    /// Remark 4 holds with the printed bound.
    pub remark4_printed: bool,
    /// Remark 4 holds with the exact bound (this one decides).
    pub remark4_exact: bool,
    /// `g_i(x) = sum_j c_j x^j`, `x = 1/mu_1`, for `t < T_o`.
    pub gain_polynomials: Vec<Vec<f64>>,
    /// Optional `sigma_S` from the spec.
    #[serde(rename = "sigma_S", skip_serializing_if = "Option::is_none")]
    pub sigma_s: Option<f64>,
}

/// Controller part of the report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ControllerReport {
    /// `T_c` (s).
    #[serde(rename = "T")]
    pub t: f64,
    /// Saturation weight.
    pub w: f64,
    /// `a_1..a_{p-1}`.
    pub a: Vec<f64>,
    /// Eigenvalues of `C_a = A_t(0)`.
    pub eigenvalues: Vec<Eigenvalue>,
    /// Linear gain.
    pub k2: f64,
    /// Switching gain.
    pub theta: f64,
    /// Boundary layer (0 = sgn).
    pub phi: f64,
    /// Nominal input gain.
    pub b0: f64,
    /// Lower output limit.
    pub u_min: Option<f64>,
    /// Upper output limit.
    pub u_max: Option<f64>,
    /// Printed `rho_max = 1/(2 T_c)`.
    pub rho_max_printed: f64,
    /// Exact `rho_max = e/((1+e) T_c)`.
    pub rho_max_exact: f64,
    /// Corollary 1 with the printed bound.
    pub corollary1_printed: bool,
    /// Corollary 1 with the exact bound (this one decides).
    pub corollary1: bool,
}

/// Discretization part of the report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DiscretizationReport {
    /// Always `"euler"`.
    pub method: String,
    /// Step (s).
    pub dt: f64,
    /// Worst spectral radius of `I + dt (A - g(t) c^T)`.
    pub max_spectral_radius: f64,
    /// Where the worst value occurred (null: after saturation).
    pub worst_t: Option<f64>,
    /// Frozen matrices checked.
    pub samples: usize,
    /// `max_spectral_radius < 1`.
    pub stable: bool,
}

/// The Lyapunov certificates (Lyapunov equation or Clarabel SDP, re-verified exactly; each
/// certificate's `method` says which).
#[derive(Clone, Debug, Serialize)]
pub struct CertificatesReport {
    /// Theorem 1 / Corollary 1 certificate for `A_t(rho)`.
    pub controller: ControllerCertificate,
    /// Remark 4 certificate for `A_o` and the largest certified decay rate.
    pub observer: ObserverCertificate,
    /// Invariant-ellipsoid bound behind `theta`.
    pub theta: ThetaBound,
}

/// What [`design_with`] computes beyond the exact checks.
#[derive(Clone, Debug)]
pub struct DesignOptions {
    /// Search and exactly re-verify the Lyapunov certificates; default true.
    pub certificates: bool,
    /// Tuning of the certificate search (`cert.search` selects Lyapunov equation first, the
    /// default, or the Clarabel SDP only).
    pub cert: CertOptions,
}

impl Default for DesignOptions {
    fn default() -> Self {
        DesignOptions {
            certificates: true,
            cert: CertOptions::default(),
        }
    }
}

impl DesignOptions {
    /// The exact checks only (no certificates): what the `design` benchmark measures.
    pub fn checks_only() -> Self {
        DesignOptions {
            certificates: false,
            ..DesignOptions::default()
        }
    }
}

/// The full design document.
#[derive(Clone, Debug, Serialize)]
pub struct DesignReport {
    /// Spec name.
    pub name: String,
    /// Relative degree.
    pub p: usize,
    /// Observer exponent offset.
    pub m: usize,
    /// Sample step (s).
    pub dt: f64,
    /// True when every check passed.
    pub valid: bool,
    /// All checks, in order.
    pub checks: Vec<Check>,
    /// Observer.
    pub observer: ObserverReport,
    /// Controller.
    pub controller: ControllerReport,
    /// Discretization.
    pub discretization: DiscretizationReport,
    /// Certificates (absent when not requested).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub certificates: Option<CertificatesReport>,
}

impl DesignReport {
    /// Pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// The checks that failed.
    pub fn failed(&self) -> Vec<&Check> {
        self.checks.iter().filter(|c| !c.passed).collect()
    }
}

fn numeric(spec: &Spec, what: impl std::fmt::Display) -> Error {
    Error::Numeric {
        origin: spec.origin.clone(),
        what: what.to_string(),
    }
}

fn verdict(bc: &BoundCheck) -> &'static str {
    if bc.passed() {
        "holds"
    } else {
        "fails"
    }
}

/// Designs and checks a validated spec, certificates included.
pub fn design(spec: &Spec) -> Result<DesignReport> {
    design_with(spec, &DesignOptions::default())
}

/// The certificate checks: controller, observer and (with `sigma_S`) theta.
fn certify(
    spec: &Spec,
    l: &[f64],
    a: &[f64],
    beta_o: f64,
    rho_max: f64,
    opts: &CertOptions,
) -> (CertificatesReport, Vec<Check>) {
    let c = &spec.controller;
    let controller = controller_certificate(a, rho_max, opts);
    let observer = observer_certificate(l, beta_o, opts);
    let sigma_s = spec.observer.sigma_s.as_ref().map(|s| s.value);
    let theta = theta_bound(l, a, c.k2.value, rho_max, sigma_s, c.theta.value, opts);
    let mut checks = vec![
        Check::new(
            "Theorem 1 certificate",
            controller.verified,
            controller.detail.clone(),
        ),
        Check::new(
            "Remark 4 certificate",
            observer.verified,
            observer.detail.clone(),
        ),
    ];
    let theta_ok = match sigma_s {
        Some(_) => theta.verified && theta.passes == Some(true),
        None => true,
    };
    let theta_detail = match sigma_s {
        Some(_) => theta.detail.clone(),
        None => format!(
            "observer.sigma_S not given, theta not checked; {}",
            theta.detail
        ),
    };
    checks.push(Check::new("theta bound", theta_ok, theta_detail));
    (
        CertificatesReport {
            controller,
            observer,
            theta,
        },
        checks,
    )
}

/// Designs and checks a validated spec with explicit options.
pub fn design_with(spec: &Spec, opts: &DesignOptions) -> Result<DesignReport> {
    let p = spec.p;
    let k = observer_exponent(p, spec.m);
    let t_o = spec.observer.t.value;
    let t_c = spec.controller.t.value;
    let l = observer_gains(spec)?;
    let a = surface_gains(spec)?;
    let mut checks = Vec::new();

    // Observer: A_o Hurwitz and Remark 4.
    let a_o: Vec<Vec<f64>> = observer_matrix(&l.values);
    let ev_o = eigenvalues(&a_o).map_err(|e| numeric(spec, e))?;
    let mult_o = l.char_poly.max_root_multiplicity();
    let hurwitz = bound_check(&l.char_poly, &Bound::Rational(q_int(0)), &ev_o, mult_o);
    let routh = routh_hurwitz(&l.char_poly);
    checks.push(Check::new(
        "A_o Hurwitz",
        hurwitz.passed(),
        hurwitz.annotate(format!(
            "{}; eig(A_o) = {} (max root multiplicity {mult_o})",
            routh.describe(),
            format_eigenvalues(&ev_o, 4)
        )),
    ));
    let beta_x = Bound::EFactor(q_int(k as i64) / &spec.observer.t.exact);
    let remark4 = bound_check(&l.char_poly, &beta_x, &ev_o, mult_o);
    let remark4_printed = bound_check(
        &l.char_poly,
        &Bound::Rational(beta_printed_q(k, &spec.observer.t.exact)),
        &ev_o,
        mult_o,
    );
    let (bx, bp) = (beta_exact(k, t_o), beta_printed(k, t_o));
    checks.push(Check::new(
        "Remark 4",
        remark4.passed(),
        remark4.annotate(format!(
            "max Re eig(A_o) = {:.4} {} left of -{bx:.4} (exact beta_o = k e/((1+e) T_o), k = {k}); printed bound -{bp:.4} (k/(2 T_o)) {}",
            remark4.max_real,
            if remark4.passed() { "is" } else { "is not" },
            verdict(&remark4_printed)
        )),
    ));

    // Controller: A_t(rho) Hurwitz over {0} u [1/(2T_c), rho_max).
    let ev_c = eigenvalues(&companion(&a.values)).map_err(|e| numeric(spec, e))?;
    let mult_c = a.char_poly.max_root_multiplicity();
    let rho_x = Bound::EFactor(q_int(1) / &spec.controller.t.exact);
    let (rx, rp) = (rho_max_exact(t_c), rho_max_printed(t_c));
    let (corollary1, corollary1_printed) = if p == 1 {
        checks.push(Check::new(
            "Corollary 1",
            true,
            "p = 1: no reduced sliding motion, the condition is vacuous",
        ));
        (true, true)
    } else {
        let at0 = bound_check(&a.char_poly, &Bound::Rational(q_int(0)), &ev_c, mult_c);
        let cor = bound_check(&a.char_poly, &rho_x, &ev_c, mult_c);
        let cor_p = bound_check(
            &a.char_poly,
            &Bound::Rational(rho_max_printed_q(&spec.controller.t.exact)),
            &ev_c,
            mult_c,
        );
        checks.push(Check::new(
            "A_t Hurwitz",
            at0.passed(),
            at0.annotate(format!(
                "{}; eig(C_a) = {}",
                routh_hurwitz(&a.char_poly).describe(),
                format_eigenvalues(&ev_c, 4)
            )),
        ));
        checks.push(Check::new(
            "Corollary 1",
            cor.passed(),
            cor.annotate(format!(
                "max Re eig(C_a) = {:.4} {} left of -{rx:.4} (exact rho_max = e/((1+e) T_c)); printed bound -{rp:.4} (1/(2 T_c)) {}",
                cor.max_real,
                if cor.passed() { "is" } else { "is not" },
                verdict(&cor_p)
            )),
        ));
        (cor.passed(), cor_p.passed())
    };

    // Time-varying gains: exact derivation, symbolic identity, float agreement.
    let derivation = derive(p, k, &spec.observer.t.exact, &l.exact);
    let identity = derivation.verify(&l.exact);
    checks.push(Check::new(
        "gain identity",
        identity.all(),
        if identity.all() {
            format!("M' + M A - A M = w c^T and M g = w + mu_o L hold exactly in x = 1/mu_1 (p = {p}, k = {k})")
        } else {
            format!("symbolic verification failed: {identity:?}")
        },
    ));
    let coeffs = derivation.coefficients_f64();
    let mut worst_rel: f64 = 0.0;
    for s in 0..5 {
        let t = t_o * s as f64 / 5.0;
        let poly = gains_from_polynomials(&coeffs, t, t_o);
        let dense = dense_gains(p, spec.m, t_o, &l.values, t);
        for (x, y) in poly.iter().zip(&dense) {
            worst_rel = worst_rel.max((x - y).abs() / y.abs().max(1.0));
        }
    }
    let poly_ok = worst_rel <= 1e-8;
    checks.push(Check::new(
        "gain polynomials",
        poly_ok,
        format!("Horner g_i(x) vs dense M^-1 (w + mu_o L) at 5 times in [0, T_o): worst relative difference {worst_rel:.1e} (limit 1e-8)"),
    ));

    // Discretization.
    let disc = check_euler(&coeffs, &l.values, t_o, spec.dt.value).map_err(|e| numeric(spec, e))?;
    let where_ = match disc.worst_t {
        Some(t) => format!("at t = {t:.3} s"),
        None => "after saturation (g = L)".to_string(),
    };
    checks.push(Check::new(
        "Euler discretization",
        disc.stable(),
        format!(
            "max spectral radius of I + dt (A - g(t) c^T) = {:.8} {where_} ({} frozen matrices, dt = {:e}); after saturation {:.8}",
            disc.max_spectral_radius, disc.samples, spec.dt.value, disc.saturated_radius
        ),
    ));

    let certificates = if opts.certificates {
        let (report, cert_checks) = certify(spec, &l.values, &a.values, bx, rx, &opts.cert);
        checks.extend(cert_checks);
        Some(report)
    } else {
        None
    };
    let valid = checks.iter().all(|c| c.passed);
    let c = &spec.controller;
    Ok(DesignReport {
        name: spec.name.clone(),
        p,
        m: spec.m,
        dt: spec.dt.value,
        valid,
        checks,
        observer: ObserverReport {
            t: t_o,
            w: spec.observer.w.value,
            l: l.values.clone(),
            k,
            eigenvalues: ev_o,
            beta_printed: bp,
            beta_exact: bx,
            remark4_printed: remark4_printed.passed(),
            remark4_exact: remark4.passed(),
            gain_polynomials: coeffs,
            sigma_s: spec.observer.sigma_s.as_ref().map(|s| s.value),
        },
        controller: ControllerReport {
            t: t_c,
            w: c.w.value,
            a: a.values.clone(),
            eigenvalues: ev_c,
            k2: c.k2.value,
            theta: c.theta.value,
            phi: c.phi.value,
            b0: c.b0.value,
            u_min: c.u_min,
            u_max: c.u_max,
            rho_max_printed: rp,
            rho_max_exact: rx,
            corollary1_printed,
            corollary1,
        },
        discretization: DiscretizationReport {
            method: "euler".to_string(),
            dt: spec.dt.value,
            max_spectral_radius: disc.max_spectral_radius,
            worst_t: disc.worst_t,
            samples: disc.samples,
            stable: disc.stable(),
        },
        certificates,
    })
}

/// Parses, validates and designs a spec given as TOML text (certificates included).
pub fn design_str(text: &str, origin: &str) -> Result<DesignReport> {
    design(&parse_spec(text, origin)?)
}

/// Parses, validates and designs a spec given as TOML text, with explicit options.
pub fn design_str_with(text: &str, origin: &str, opts: &DesignOptions) -> Result<DesignReport> {
    design_with(&parse_spec(text, origin)?, opts)
}

/// Reads, validates and designs a spec file.
pub fn design_file(path: &Path) -> Result<DesignReport> {
    design(&load_spec(path)?)
}
