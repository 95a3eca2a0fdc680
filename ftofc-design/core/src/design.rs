//! The design pipeline: spec -> placed gains -> an analysis (eigenvalues, exact bound
//! decisions, gain polynomials, discretization) -> the named checks of `CHECKS` (and, with
//! certificates, `CERTIFICATE_CHECKS`) in that order -> a [`DesignReport`] (the JSON document
//! of `ftofc-design design --json`, see `docs/DESIGN-JSON.md`). A new check is one function
//! added to one of the two lists.

use crate::certificate::{
    controller_certificate, observer_certificate, sampled_certificate_on, theta_bound, CertOptions,
    CertSearch,
};
use crate::checks::{bound_check, Bound, BoundCheck, Check, Decision};
use crate::discretize::{check_euler_range, sampled_periods, Discretization};
use crate::eig::{companion_matrix, eigenvalues, format_eigenvalues, CompanionForm, Eigenvalue};
use crate::error::{Error, Result};
use crate::gains::{dense_gains, derive, gains_from_polynomials, GainDerivation};
use crate::hint::{euler_hint, hurwitz_hint, CertTarget, Observer, Target};
use crate::place::{observer_gains, surface_gains, PlacedGains};
use crate::profile::{
    beta_printed, beta_printed_q, certified_schedule, observer_exponent, rho_max_printed,
    rho_max_printed_q, Rates,
};
use crate::rational::q_int;
use crate::routh::routh_hurwitz;
use crate::spec::{load_spec, parse_spec, Spec};
use std::path::Path;

pub use ftofc_document::{
    CertificatesReport, ControllerReport, DesignReport, DiscretizationReport, ObserverReport,
};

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
    ///
    /// ```
    /// use ftofc_design_core::{design_str_with, DesignOptions, EXAMPLE1_SPEC};
    ///
    /// let report = design_str_with(EXAMPLE1_SPEC, "example1.toml", &DesignOptions::checks_only())?;
    /// assert!(report.certificates.is_none());
    /// # Ok::<(), ftofc_design_core::Error>(())
    /// ```
    pub fn checks_only() -> Self {
        DesignOptions {
            certificates: false,
            ..DesignOptions::default()
        }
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
///
/// ```
/// use ftofc_design_core::{design, parse_spec, EXAMPLE1_SPEC};
///
/// let spec = parse_spec(EXAMPLE1_SPEC, "example1.toml")?;
/// let report = design(&spec)?;
/// assert!(report.valid);
/// assert!(report.certificates.is_some());
/// # Ok::<(), ftofc_design_core::Error>(())
/// ```
pub fn design(spec: &Spec) -> Result<DesignReport> {
    design_with(spec, &DesignOptions::default())
}

/// Everything the checks and the report are computed from, derived once from a spec.
struct Analysis<'s> {
    spec: &'s Spec,
    /// Observer exponent `k = p + m + 1`.
    k: usize,
    /// Observer gains `L` and surface coefficients `a`, exact and as floats.
    l: PlacedGains,
    a: PlacedGains,
    /// Eigenvalues of `A_o`, of `C_a`, and the largest root multiplicities.
    ev_o: Vec<Eigenvalue>,
    mult_o: usize,
    ev_c: Vec<Eigenvalue>,
    mult_c: usize,
    /// Exact and printed Remark 4 bounds `beta_o`, and the decisions against them.
    beta_exact: f64,
    beta_printed: f64,
    remark4: BoundCheck,
    remark4_printed: BoundCheck,
    /// Exact and printed `rho_max`, and Corollary 1 against them (`None` for `p = 1`).
    rho_exact: f64,
    rho_printed: f64,
    corollary1: Option<(BoundCheck, BoundCheck)>,
    /// Exact gain derivation and its float coefficients.
    derivation: GainDerivation,
    coeffs: Vec<Vec<f64>>,
    disc: Discretization,
}

impl Analysis<'_> {
    /// The observer as the pole-scale hints need it.
    fn observer(&self) -> Observer<'_> {
        let o = &self.spec.observer;
        Observer {
            p: self.spec.p,
            k: self.k,
            t_o: &o.t.exact,
            t_o_value: o.t.value,
            l: &self.l.exact,
            gains: &o.gains,
        }
    }
}

fn analyse(spec: &Spec) -> Result<Analysis<'_>> {
    let (p, k) = (spec.p, observer_exponent(spec.p, spec.m));
    let (t_o, t_c) = (spec.observer.t.value, spec.controller.t.value);
    let l = observer_gains(spec)?;
    let a = surface_gains(spec)?;
    let a_o = companion_matrix(&l.values, CompanionForm::FirstColumn);
    let ev_o = eigenvalues(a_o.as_ref()).map_err(|e| numeric(spec, format!("A_o Hurwitz: {e}")))?;
    let mult_o = l.char_poly.max_root_multiplicity();
    let (obs, ctl) = (Rates(spec.observer.profile), Rates(spec.controller.profile));
    let beta_x = obs.bound(q_int(k as i64) / &spec.observer.t.exact);
    let remark4 = bound_check(&l.char_poly, &beta_x, &ev_o, mult_o);
    let beta_p = Bound::Rational(beta_printed_q(k, &spec.observer.t.exact));
    let remark4_printed = bound_check(&l.char_poly, &beta_p, &ev_o, mult_o);
    let c_a = companion_matrix(&a.values, CompanionForm::LastRow);
    let ev_c = eigenvalues(c_a.as_ref()).map_err(|e| numeric(spec, format!("A_t Hurwitz: {e}")))?;
    let mult_c = a.char_poly.max_root_multiplicity();
    let corollary1 = (p > 1).then(|| {
        let rho_x = ctl.bound(q_int(1) / &spec.controller.t.exact);
        let rho_p = Bound::Rational(rho_max_printed_q(&spec.controller.t.exact));
        (
            bound_check(&a.char_poly, &rho_x, &ev_c, mult_c),
            bound_check(&a.char_poly, &rho_p, &ev_c, mult_c),
        )
    });
    let derivation = derive(p, k, &spec.observer.t.exact, &l.exact);
    let coeffs = derivation.coefficients_f64();
    crate::discretize::schedule_in_range(spec, &coeffs)?;
    let disc = check_euler_range(&coeffs, &l.values, t_o, &sampled_periods(spec))
        .map_err(|e| numeric(spec, format!("Euler discretization: {e}")))?;
    Ok(Analysis {
        spec,
        k,
        l,
        a,
        ev_o,
        mult_o,
        ev_c,
        mult_c,
        beta_exact: obs.sup(k, t_o),
        beta_printed: beta_printed(k, t_o),
        remark4,
        remark4_printed,
        rho_exact: ctl.sup(1, t_c),
        rho_printed: rho_max_printed(t_c),
        corollary1,
        derivation,
        coeffs,
        disc,
    })
}

/// A check over the analysis; `None` when it does not apply (`A_t Hurwitz` for `p = 1`).
type CheckFn = fn(&Analysis<'_>) -> Option<Check>;

/// The exact and floating checks, in report order.
const CHECKS: &[CheckFn] = &[
    a_o_hurwitz,
    remark4,
    a_t_hurwitz,
    corollary1,
    gain_identity,
    gain_polynomials,
    euler_discretization,
    sampled_controller,
];

/// The certificate checks, in report order, after [`CHECKS`] (when certificates are searched).
const CERTIFICATE_CHECKS: &[fn(&Analysis<'_>, &CertificatesReport) -> Check] = &[
    theorem1_certificate,
    remark4_certificate,
    |x, c| crate::theta_check::theta_bound_check(x.spec, c),
    sampled_observer_certificate,
    |x, c| crate::theta_check::sampled_theta_check(x.spec, c),
];

/// `A_o` Hurwitz: exact Routh-Hurwitz, cross-checked by the eigenvalues.
fn a_o_hurwitz(x: &Analysis<'_>) -> Option<Check> {
    let hurwitz = bound_check(
        &x.l.char_poly,
        &Bound::Rational(q_int(0)),
        &x.ev_o,
        x.mult_o,
    );
    let routh = routh_hurwitz(&x.l.char_poly);
    let hint = not_hurwitz(&hurwitz, &x.spec.observer.gains).then(|| {
        hurwitz_hint(
            "observer",
            x.l.values[x.l.values.len() - 1],
            x.l.values.len(),
            x.beta_exact,
            "Remark 4",
        )
    });
    Some(
        Check::new(
            "A_o Hurwitz",
            hurwitz.passed(),
            hurwitz.annotate(format!(
                "{}; eig(A_o) = {} (max root multiplicity {})",
                routh.describe(),
                format_eigenvalues(&x.ev_o, 4),
                x.mult_o
            )),
        )
        .with_hint(hint.flatten()),
    )
}

/// Whether a Hurwitz check failed by its exact decision for coefficients given directly
/// (poles and bandwidths are validated left of the axis; a contradicted decision has no hint).
fn not_hurwitz(bc: &BoundCheck, gains: &crate::spec::GainSource) -> bool {
    bc.decision == Decision::NotLeft
        && bc.agrees
        && matches!(gains, crate::spec::GainSource::Coefficients(_))
}

/// Remark 4: eigenvalues of `A_o` left of `-beta_o` (exact bound decides; printed reported).
fn remark4(x: &Analysis<'_>) -> Option<Check> {
    let (r, bx, bp, k) = (&x.remark4, x.beta_exact, x.beta_printed, x.k);
    Some(Check::new(
        "Remark 4",
        r.passed(),
        r.annotate(format!(
            "max Re eig(A_o) = {:.4} {} left of -{bx:.4} (exact beta_o = {}, k = {k}); printed bound -{bp:.4} (k/(2 T_o)) {}",
            r.max_real,
            if r.passed() { "is" } else { "is not" },
            Rates(x.spec.observer.profile).sup_text("k", "T_o"),
            verdict(&x.remark4_printed)
        )),
    ).with_hint(failed_hint(r, || Target {
        poly: &x.l.char_poly,
        factor: k,
        t: x.spec.observer.t.value,
        t_exact: &x.spec.observer.t.exact,
        max_real: r.max_real,
        gains: &x.spec.observer.gains,
        table: "observer",
    })))
}

/// The [`Target::hint`] of a bound check that failed by its exact decision (none for a pass
/// or for an undecided or contradicted decision, which no parameter change is known to fix).
fn failed_hint<'a>(bc: &BoundCheck, target: impl FnOnce() -> Target<'a>) -> Option<String> {
    (bc.decision == Decision::NotLeft && bc.agrees)
        .then(|| target().hint())
        .flatten()
}

/// `A_t(0) = C_a` Hurwitz (not applicable for `p = 1`).
fn a_t_hurwitz(x: &Analysis<'_>) -> Option<Check> {
    x.corollary1.as_ref()?;
    let at0 = bound_check(
        &x.a.char_poly,
        &Bound::Rational(q_int(0)),
        &x.ev_c,
        x.mult_c,
    );
    let hint = not_hurwitz(&at0, &x.spec.controller.gains).then(|| {
        let n = x.spec.p - 1;
        hurwitz_hint("controller", x.a.values[0], n, x.rho_exact, "Corollary 1")
    });
    Some(
        Check::new(
            "A_t Hurwitz",
            at0.passed(),
            at0.annotate(format!(
                "{}; eig(C_a) = {}",
                routh_hurwitz(&x.a.char_poly).describe(),
                format_eigenvalues(&x.ev_c, 4)
            )),
        )
        .with_hint(hint.flatten()),
    )
}

/// Corollary 1: `A_t(rho)` Hurwitz over `{0} u [1/(2T_c), rho_max)`; vacuous for `p = 1`.
fn corollary1(x: &Analysis<'_>) -> Option<Check> {
    let Some((cor, cor_p)) = &x.corollary1 else {
        return Some(Check::new(
            "Corollary 1",
            true,
            "p = 1: no reduced sliding motion, the condition is vacuous",
        ));
    };
    let (rx, rp) = (x.rho_exact, x.rho_printed);
    Some(Check::new(
        "Corollary 1",
        cor.passed(),
        cor.annotate(format!(
            "max Re eig(C_a) = {:.4} {} left of -{rx:.4} (exact rho_max = {}); printed bound -{rp:.4} (1/(2 T_c)) {}",
            cor.max_real,
            if cor.passed() { "is" } else { "is not" },
            Rates(x.spec.controller.profile).sup_text("1", "T_c"),
            verdict(cor_p)
        )),
    ).with_hint(failed_hint(cor, || Target {
        poly: &x.a.char_poly,
        factor: 1,
        t: x.spec.controller.t.value,
        t_exact: &x.spec.controller.t.exact,
        max_real: cor.max_real,
        gains: &x.spec.controller.gains,
        table: "controller",
    })))
}

/// The time-varying gains' symbolic identity, verified exactly.
fn gain_identity(x: &Analysis<'_>) -> Option<Check> {
    let (p, k) = (x.spec.p, x.k);
    let identity = x.derivation.verify(&x.l.exact);
    Some(Check::new(
        "gain identity",
        identity.all(),
        if identity.all() {
            format!("M' + M A - A M = w c^T and M g = w + mu_o L hold exactly in x = 1/mu_1 (p = {p}, k = {k})")
        } else {
            format!("symbolic verification failed: {identity:?}")
        },
    ))
}

/// The Horner gain polynomials against the dense formula at 5 times in `[0, T_o)`.
fn gain_polynomials(x: &Analysis<'_>) -> Option<Check> {
    let (spec, t_o) = (x.spec, x.spec.observer.t.value);
    let mut worst_rel: f64 = 0.0;
    for s in 0..5 {
        let t = t_o * s as f64 / 5.0;
        let poly = gains_from_polynomials(&x.coeffs, t, t_o);
        let dense = dense_gains(spec.p, spec.m, t_o, &x.l.values, t);
        for (a, b) in poly.iter().zip(&dense) {
            worst_rel = worst_rel.max((a - b).abs() / b.abs().max(1.0));
        }
    }
    Some(Check::new(
        "gain polynomials",
        worst_rel <= 1e-8,
        format!("Horner g_i(x) vs dense M^-1 (w + mu_o L) at 5 times in [0, T_o): worst relative difference {worst_rel:.1e} (limit 1e-8)"),
    ))
}

/// The Euler discretization's frozen matrices are contractions.
fn euler_discretization(x: &Analysis<'_>) -> Option<Check> {
    let disc = &x.disc;
    let where_ = match disc.worst_t {
        Some(t) => format!("at t = {t:.3} s"),
        None => "after saturation (g = L)".to_string(),
    };
    let hint = (!disc.stable()).then(|| {
        euler_hint(
            &x.observer(),
            &x.l.values,
            &x.coeffs,
            &sampled_periods(x.spec),
        )
    });
    Some(Check::new(
        "Euler discretization",
        disc.stable(),
        format!(
            "information (frozen-time, necessary only; the sampled observer certificate decides): max spectral radius of I + dt (A - g(t) c^T) = {:.8} {where_} ({} frozen matrices, dt = {:e}); after saturation {:.8}",
            disc.max_spectral_radius, disc.samples, disc.dt, disc.saturated_radius
        ),
    ).with_hint(hint))
}

/// `dt (rho_c + k2) < 2` over the exact `rho_c` range (docs/MATH.md section 12).
fn sampled_controller(x: &Analysis<'_>) -> Option<Check> {
    Some(crate::sampled_controller::sampled_controller_check(x.spec))
}

/// Searches and exactly re-verifies the controller, observer and theta certificates.
fn certify(x: &Analysis<'_>, opts: &CertOptions) -> CertificatesReport {
    let c = &x.spec.controller;
    let (l, a) = (&x.l.values, &x.a.values);
    CertificatesReport {
        controller: controller_certificate(a, x.rho_exact, opts),
        observer: observer_certificate(l, x.beta_exact, opts),
        theta: theta_bound(
            l,
            a,
            c.k2.value,
            x.rho_exact,
            crate::theta_check::sigma_s(x.spec),
            c.theta.value,
            opts,
        ),
        // At the longest period of `dt_range`: for a fixed `P` the inequality at a step `h`
        // implies it at every shorter one (docs/MATH.md sections 12, 13).
        sampled: {
            let (span, polys) = certified_schedule(x.spec.observer.profile, &x.coeffs, l);
            crate::roundoff::with_roundoff(
                sampled_certificate_on(span, &polys, l, longest_period(x.spec), opts),
                &polys,
                l,
                x.spec.dt.value,
            )
        },
    }
}

/// The longest measured period the design admits (`dt` without a `dt_range`).
fn longest_period(spec: &Spec) -> f64 {
    sampled_periods(spec)
        .into_iter()
        .fold(spec.dt.value, f64::max)
}

/// Theorem 1's certificate; a failure hints the surface pole scale or `T_c` whose certificate
/// verifies ([`CertTarget`]).
fn theorem1_certificate(x: &Analysis<'_>, c: &CertificatesReport) -> Check {
    let cc = &c.controller;
    let p = x.spec.p as i32;
    let certified = |a: &[f64], t: f64| {
        controller_certificate(
            a,
            Rates(x.spec.controller.profile).sup(1, t),
            &CertOptions::default(),
        )
        .verified
    };
    let hint = (!cc.verified).then(|| {
        CertTarget {
            table: "controller",
            gains: &x.spec.controller.gains,
            exact: &x.a.exact,
            powers: (1..p).map(|i| p - i).collect(),
            max_real: x
                .ev_c
                .iter()
                .map(|z| z[0])
                .fold(f64::NEG_INFINITY, f64::max),
            t: x.spec.controller.t.value,
            factor: 1,
            certified: &certified,
        }
        .hint()
    });
    Check::new("Theorem 1 certificate", cc.verified, cc.detail.clone()).with_hint(hint)
}

/// Remark 4's certificate; a failure hints the observer pole scale or `T_o` whose certificate
/// verifies ([`CertTarget`]).
fn remark4_certificate(x: &Analysis<'_>, c: &CertificatesReport) -> Check {
    let oc = &c.observer;
    let k = x.k;
    let certified = |l: &[f64], t: f64| {
        observer_certificate(
            l,
            Rates(x.spec.observer.profile).sup(k, t),
            &CertOptions::default(),
        )
        .verified
    };
    let hint = (!oc.verified).then(|| {
        CertTarget {
            table: "observer",
            gains: &x.spec.observer.gains,
            exact: &x.l.exact,
            powers: (1..=k as i32).collect(),
            max_real: x.remark4.max_real,
            t: x.spec.observer.t.value,
            factor: k,
            certified: &certified,
        }
        .hint()
    });
    Check::new("Remark 4 certificate", oc.verified, oc.detail.clone()).with_hint(hint)
}

/// The explicit-Euler observer over the whole gain schedule (docs/MATH.md section 12).
fn sampled_observer_certificate(x: &Analysis<'_>, c: &CertificatesReport) -> Check {
    let sc = &c.sampled;
    let hint = (!sc.verified).then(|| crate::hint::sampled_hint(&x.observer(), sc.dt, sc.dt_max));
    Check::new(
        "sampled observer certificate",
        sc.verified,
        sc.detail.clone(),
    )
    .with_hint(hint)
}

/// Designs and checks a validated spec with explicit options.
///
/// ```
/// use ftofc_design_core::{design_with, parse_spec, DesignOptions, EXAMPLE1_SPEC};
///
/// let spec = parse_spec(EXAMPLE1_SPEC, "example1.toml")?;
/// let report = design_with(&spec, &DesignOptions::checks_only())?;
/// assert!(report.valid);
/// assert_eq!(report.observer.l.len(), spec.p + 1);
/// # Ok::<(), ftofc_design_core::Error>(())
/// ```
pub fn design_with(spec: &Spec, opts: &DesignOptions) -> Result<DesignReport> {
    let x = analyse(spec)?;
    let certificates = opts.certificates.then(|| certify(&x, &opts.cert));
    let mut report = checked_report(x, certificates);
    // The default search is not written, so documents of the default design stay as they were.
    report.search = (opts.certificates && opts.cert.search != CertSearch::default())
        .then(|| opts.cert.search.name().to_string());
    Ok(report)
}

/// The checks of [`CHECKS`] (and [`CERTIFICATE_CHECKS`] with certificates) and the document.
fn checked_report(x: Analysis<'_>, certificates: Option<CertificatesReport>) -> DesignReport {
    // The sampled theta bound is a function of the sampled certificate (docs/MATH.md
    // section 12): derived here, so given certificates get it the same way as searched ones.
    let certificates = certificates.map(|mut c| {
        let gains = (&x.l.values[..], &x.a.values[..]);
        crate::theta_check::attach_sampled_theta(x.spec, gains, x.rho_exact, &mut c);
        c
    });
    let mut checks: Vec<Check> = CHECKS.iter().filter_map(|check| check(&x)).collect();
    if let Some(c) = &certificates {
        checks.extend(CERTIFICATE_CHECKS.iter().map(|check| check(&x, c)));
    }
    report(x, checks, certificates)
}

/// The document from the analysis and the checks' outcomes.
fn report(
    x: Analysis<'_>,
    checks: Vec<Check>,
    certificates: Option<CertificatesReport>,
) -> DesignReport {
    let (spec, c) = (x.spec, &x.spec.controller);
    let (corollary1, corollary1_printed) = match &x.corollary1 {
        Some((cor, cor_p)) => (cor.passed(), cor_p.passed()),
        None => (true, true),
    };
    DesignReport {
        name: spec.name.clone(),
        p: spec.p,
        m: spec.m,
        dt: spec.dt.value,
        dt_range: spec.dt_range,
        valid: checks.iter().all(|c| c.passed),
        checks,
        assumptions: crate::assumptions::assumptions(spec),
        observer: ObserverReport {
            t: spec.observer.t.value,
            w: spec.observer.w.value,
            l: x.l.values,
            k: x.k,
            eigenvalues: x.ev_o,
            beta_printed: x.beta_printed,
            beta_exact: x.beta_exact,
            remark4_printed: x.remark4_printed.passed(),
            remark4_exact: x.remark4.passed(),
            gain_polynomials: x.coeffs,
            sigma_s: spec.observer.sigma_s.as_ref().map(|s| s.value),
            profile: spec.observer.profile,
        },
        controller: ControllerReport {
            t: c.t.value,
            w: c.w.value,
            a: x.a.values,
            eigenvalues: x.ev_c,
            k2: c.k2.value,
            theta: c.theta.value,
            phi: c.phi.value,
            b0: c.b0.value,
            u_min: c.u_min,
            u_max: c.u_max,
            du_max: c.du_max,
            rho_max_printed: x.rho_printed,
            rho_max_exact: x.rho_exact,
            corollary1_printed,
            corollary1,
            profile: c.profile,
        },
        discretization: DiscretizationReport {
            method: "euler".to_string(),
            dt: x.disc.dt,
            max_spectral_radius: x.disc.max_spectral_radius,
            worst_t: x.disc.worst_t,
            samples: x.disc.samples,
            stable: x.disc.stable(),
        },
        certificates,
        search: None,
        spec: Some(spec.canonical.clone()),
        digest: None,
    }
}

/// Parses, validates and designs a spec given as TOML text (certificates included).
///
/// ```
/// use ftofc_design_core::{design_str, EXAMPLE1_SPEC};
///
/// let report = design_str(EXAMPLE1_SPEC, "example1.toml")?;
/// assert!(report.valid);
/// assert!(report.checks.iter().all(|c| c.passed));
/// # Ok::<(), ftofc_design_core::Error>(())
/// ```
pub fn design_str(text: &str, origin: &str) -> Result<DesignReport> {
    design(&parse_spec(text, origin)?)
}

/// Parses, validates and designs a spec given as TOML text, with explicit options.
///
/// ```
/// use ftofc_design_core::{design_str_with, DesignOptions, EXAMPLE1_SPEC};
///
/// let report = design_str_with(EXAMPLE1_SPEC, "example1.toml", &DesignOptions::checks_only())?;
/// assert_eq!(report.observer.l.len(), report.p + 1);
/// # Ok::<(), ftofc_design_core::Error>(())
/// ```
pub fn design_str_with(text: &str, origin: &str, opts: &DesignOptions) -> Result<DesignReport> {
    design_with(&parse_spec(text, origin)?, opts)
}

/// Reads, validates and designs a spec file (certificates included).
///
/// ```
/// use std::path::Path;
///
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../specs/example1.toml");
/// let report = ftofc_design_core::design_file(Path::new(path))?;
/// assert!(report.valid);
/// # Ok::<(), ftofc_design_core::Error>(())
/// ```
pub fn design_file(path: &Path) -> Result<DesignReport> {
    design(&load_spec(path)?)
}
