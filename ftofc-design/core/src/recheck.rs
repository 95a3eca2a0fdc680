//! Re-verification of a design document (`ftofc-design check FILE.json`): the document's
//! inputs are turned back into a spec and designed again with the same pipeline
//! ([`crate::design_with`]'s analysis and checks), the document's own certificates are
//! re-verified exactly, and every derived field is compared with the document's.
//!
//! - Inputs: `name`, `p`, `m`, `dt`, `observer.{T, w, L, sigma_S}`,
//!   `controller.{T, w, a, k2, theta, phi, b0, u_min, u_max}` become a spec with the
//!   coefficients `L` and `a` given directly; it is validated like any spec (a bad input is an
//!   error naming the field, exit 2).
//! - Derived fields (everything else the types hold, `checks` included) are compared exactly:
//!   the pipeline is deterministic and every number is written in shortest round-trip form,
//!   so an untouched document agrees bit for bit. Exceptions: [`TOLERANCES`] for the numbers
//!   computed from the exact `L` (`observer.gain_polynomials`, and the Euler radius that uses
//!   them): when the spec gave poles or a bandwidth, its exact `L` can differ from the
//!   document's `f64` `L` by half an ulp, and so can they; and `checks.detail`, each check's
//!   description of its numbers (compared in their own fields; the verdict is
//!   `checks.passed`), which then also states what only the exact `L` knows (root
//!   multiplicities). A document designed from coefficients agrees bit for bit everywhere.
//! - Certificates: `controller.P` and `observer.P` are re-verified exactly (the verifier the
//!   design uses) and their margins (`alpha`, `eps`) recomputed from them; `observer.beta` is
//!   recomputed; `beta_max` is re-searched at that rate (a certificate exactly verified
//!   there); the `theta` ellipsoid, which the document does not hold, is recomputed (by the
//!   Lyapunov-first or the SDP search, whichever the document's agrees with). Their `method`,
//!   `solver` and `detail` describe how they were found and are not re-derived, nor are
//!   certificate parts this module does not know.
//! - `digest` is compared last (`ftofc_document::digest` of the document as read).

use crate::certificate::{
    controller_certificate, sampled_certificate_on, theta_bound, upper_f64, verified_at,
    verify_controller, verify_observer, verify_sampled_on, verify_two_phase, CertOptions,
    CertSearch, Span,
};
use crate::design::design_with_certificates;
use crate::error::{Error, Result};
use crate::profile::{certified_schedule, observer_exponent, Rates};
use crate::spec::{parse_spec, Spec};
use ftofc_document::{digest, CertificatesReport, DesignReport, FIELDS};
use serde_json::Value;

/// The fields compared with a relative tolerance instead of exactly (dotted paths without
/// indices), and the tolerance (module docs): the gain polynomials are exact results rounded
/// once, so they move by a few ulps with `L`; the Euler radius is a floating-point eigenvalue
/// of matrices that are near-defective for repeated poles (a bandwidth), whose sensitivity to
/// those ulps is much larger. Its verdict, `discretization.stable`, is compared exactly.
pub const TOLERANCES: [(&str, f64); 2] = [
    ("observer.gain_polynomials", 1e-9),
    ("discretization.max_spectral_radius", 1e-3),
];

/// The fields not compared: each check's one-line description of its numbers, which are
/// compared in their own fields (its verdict is `checks.passed`). With a spec that gave poles
/// or a bandwidth it also states what only the exact `L` knows (root multiplicities, the
/// rounded size of a float difference).
const DESCRIPTIVE: [&str; 1] = ["checks.detail"];

/// A field whose re-derived value is not the document's.
#[derive(Clone, Debug, PartialEq)]
pub struct Disagreement {
    /// Dotted path with indices, e.g. `observer.gain_polynomials[1][2]` (as in
    /// `ftofc_document::FIELDS`).
    pub field: String,
    /// The document's value (JSON, shortened).
    pub document: String,
    /// The re-derived value (JSON, shortened).
    pub derived: String,
}

impl std::fmt::Display for Disagreement {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: the document has {}, re-derived {}",
            self.field, self.document, self.derived
        )
    }
}

/// The outcome of [`recheck_document`].
#[derive(Clone, Debug)]
pub struct Recheck {
    /// The re-derived document (its `digest` is the one computed from the document read).
    pub derived: DesignReport,
    /// The first field (schema order, `digest` last) that disagrees, if any.
    pub disagreement: Option<Disagreement>,
}

impl Recheck {
    /// True when every field agrees and every check passes.
    pub fn passed(&self) -> bool {
        self.disagreement.is_none() && self.derived.valid
    }
}

/// Re-derives the design document `text` (module docs); `origin` names it in errors.
///
/// # Errors
/// [`Error::Parse`] for malformed JSON or a missing or mistyped field, [`Error::Invalid`]
/// for inputs that break a spec rule (the field named as in the document), [`Error::Numeric`]
/// when a numerical step fails: the exit-2 errors of a spec.
///
/// ```
/// use ftofc_design_core::{design_str, recheck::recheck_document, EXAMPLE1_SPEC};
/// let json = design_str(EXAMPLE1_SPEC, "example1.toml")?.to_json();
/// assert!(recheck_document(&json, "gains.json")?.passed());
/// let edited = json.replacen("\"k2\": 2.0", "\"k2\": 3.0", 1);
/// let d = recheck_document(&edited, "gains.json")?.disagreement.unwrap();
/// assert_eq!(d.field, "certificates.theta.bound"); // the theta bound uses k2
/// # Ok::<(), ftofc_design_core::Error>(())
/// ```
pub fn recheck_document(text: &str, origin: &str) -> Result<Recheck> {
    let (doc, value) = read(text, origin)?;
    let spec = parse_spec(&spec_text(&doc), origin)?;
    let certificates = doc.certificates.as_ref().map(|c| reverify(c, &doc, &spec));
    let mut derived = design_with_certificates(&spec, certificates)?;
    derived.digest = Some(digest(&value));
    let disagreement = first_difference(&to_value(&doc, origin)?, &to_value(&derived, origin)?);
    Ok(Recheck {
        derived,
        disagreement,
    })
}

/// The typed document and the JSON value it was read from (for the digest).
fn read(text: &str, origin: &str) -> Result<(DesignReport, Value)> {
    let parse = |message: String| Error::Parse {
        origin: origin.to_string(),
        message,
    };
    let value: Value =
        serde_json::from_str(text).map_err(|e| parse(format!("malformed JSON: {e}")))?;
    let doc = serde_path_to_error::deserialize(&value).map_err(|e| {
        let path = e.path().to_string();
        let field = if path == "." { "document".into() } else { path };
        parse(format!("{field}: {}", e.inner()))
    })?;
    Ok((doc, value))
}

fn to_value(doc: &DesignReport, origin: &str) -> Result<Value> {
    serde_json::to_value(doc).map_err(|e| Error::Numeric {
        origin: origin.to_string(),
        what: format!("cannot serialize the document: {e}"),
    })
}

/// The spec of the document's inputs, as TOML text (`L` and `a` as coefficients).
fn spec_text(doc: &DesignReport) -> String {
    use toml::Value as T;
    let floats = |v: &[f64]| T::Array(v.iter().map(|&x| T::Float(x)).collect());
    let int = |n: usize| T::Integer(i64::try_from(n).unwrap_or(i64::MAX));
    let (o, c) = (&doc.observer, &doc.controller);
    let mut observer = toml::Table::new();
    observer.insert("T".into(), T::Float(o.t));
    observer.insert("w".into(), T::Float(o.w));
    observer.insert("L".into(), floats(&o.l));
    if let Some(s) = o.sigma_s {
        observer.insert("sigma_S".into(), T::Float(s));
    }
    if !o.profile.is_saturated() {
        observer.insert("profile".into(), T::String(o.profile.name().into()));
    }
    let mut controller = toml::Table::new();
    for (key, v) in [
        ("T", c.t),
        ("w", c.w),
        ("k2", c.k2),
        ("theta", c.theta),
        ("phi", c.phi),
        ("b0", c.b0),
    ] {
        controller.insert(key.into(), T::Float(v));
    }
    controller.insert("a".into(), floats(&c.a));
    for (key, v) in [("u_min", c.u_min), ("u_max", c.u_max)] {
        if let Some(v) = v {
            controller.insert(key.into(), T::Float(v));
        }
    }
    if !c.profile.is_saturated() {
        controller.insert("profile".into(), T::String(c.profile.name().into()));
    }
    let mut spec = toml::Table::new();
    spec.insert("name".into(), T::String(doc.name.clone()));
    spec.insert("p".into(), int(doc.p));
    spec.insert("m".into(), int(doc.m));
    spec.insert("dt".into(), T::Float(doc.dt));
    spec.insert("observer".into(), T::Table(observer));
    spec.insert("controller".into(), T::Table(controller));
    spec.to_string()
}

/// The detail of a certificate whose `P` fails the exact re-check.
const REJECTED: &str = "the document's P fails the exact re-check (P >= I and the inequality)";

/// The document's certificates re-verified (module docs); parts that are not re-derived are
/// the document's.
fn reverify(c: &CertificatesReport, doc: &DesignReport, spec: &Spec) -> CertificatesReport {
    let (l, a) = (&doc.observer.l, &doc.controller.a);
    let rho = Rates(spec.controller.profile).sup(1, spec.controller.t.value);
    let k = observer_exponent(spec.p, spec.m);
    let beta_o = Rates(spec.observer.profile).sup(k, spec.observer.t.value);
    let opts = CertOptions::default();
    let mut out = c.clone();
    if a.is_empty() {
        out.controller = controller_certificate(a, rho, &opts);
    } else if c.controller.verified {
        let alpha = c
            .controller
            .p
            .as_ref()
            .and_then(|p| verify_controller(p, a, rho));
        out.controller.alpha = alpha;
        out.controller.verified = alpha.is_some();
        if alpha.is_none() {
            out.controller.detail = REJECTED.into();
        }
    }
    let o = &mut out.observer;
    o.beta = upper_f64(beta_o).unwrap_or(beta_o);
    if c.observer.verified {
        let eps = c
            .observer
            .p
            .as_ref()
            .and_then(|p| verify_observer(p, l, o.beta));
        o.eps = eps;
        o.verified = eps.is_some();
        if eps.is_none() {
            o.detail = REJECTED.into();
        }
    }
    // `beta_max` equal to the certified `beta` is covered by `P`; any other is searched.
    o.beta_max = c
        .observer
        .beta_max
        .filter(|&b| (b == o.beta && o.verified) || verified_at(l, b, &opts));
    let k2 = spec.controller.k2.value;
    let theta = |search| {
        let opts = CertOptions {
            search,
            ..CertOptions::default()
        };
        let (sigma, th) = (doc.observer.sigma_s, spec.controller.theta.value);
        theta_bound(l, a, k2, rho, sigma, th, &opts)
    };
    let first = theta(CertSearch::LyapunovFirst);
    out.theta = if first == c.theta {
        first
    } else {
        let sdp = theta(CertSearch::Sdp);
        if sdp == c.theta {
            sdp
        } else {
            first
        }
    };
    out.sampled = reverify_sampled(c, doc, &opts);
    out
}

/// The sampled certificate: the document's `P` and `r` re-checked exactly on the enclosure of
/// its own gain polynomials at its `dt`; `dt_max` re-derived (the search is deterministic).
fn reverify_sampled(
    c: &CertificatesReport,
    doc: &DesignReport,
    opts: &CertOptions,
) -> ftofc_document::SampledCertificate {
    let (s, l) = (&c.sampled, &doc.observer.l);
    let (span, schedule) =
        certified_schedule(doc.observer.profile, &doc.observer.gain_polynomials, l);
    let coeffs = &schedule;
    let mut out = s.clone();
    out.dt_max = sampled_certificate_on(span, coeffs, l, s.dt, opts).dt_max;
    if s.verified {
        let ok = match (&s.p, s.r, &s.saturated) {
            (Some(p), Some(r), None) => verify_sampled_on(span, p, r, coeffs, l, s.dt, s.pieces),
            (Some(p), Some(r), Some(sat)) => {
                span == Span::Saturated && verify_two_phase((p, r), sat, coeffs, l, s.dt, s.pieces)
            }
            _ => false,
        };
        if !ok {
            out.verified = false;
            out.detail = REJECTED.into();
        }
    }
    crate::roundoff::with_roundoff(out, coeffs, l, doc.dt)
}

/// The first field where `derived` differs from `doc`, in schema order (the order of
/// `ftofc_document::FIELDS`; keys it does not list after, alphabetically).
fn first_difference(doc: &Value, derived: &Value) -> Option<Disagreement> {
    let mut path = String::new();
    diff(doc, derived, &mut path, "")
}

/// The position of a dotted path (indices left out) in `FIELDS`.
fn rank(schema_path: &str) -> usize {
    FIELDS
        .iter()
        .position(|(p, _)| *p == schema_path)
        .unwrap_or(FIELDS.len())
}

fn diff(a: &Value, b: &Value, path: &mut String, schema: &str) -> Option<Disagreement> {
    let differ = |path: &str| {
        let (document, derived) = shorten_pair(a, b);
        Some(Disagreement {
            field: path.to_string(),
            document,
            derived,
        })
    };
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort_by_key(|k| (rank(&join(schema, k)), k.as_str()));
            keys.dedup();
            for k in keys {
                let sub = join(schema, k);
                if DESCRIPTIVE.contains(&sub.as_str()) {
                    continue;
                }
                let len = path.len();
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(k);
                let (va, vb) = (x.get(k.as_str()), y.get(k.as_str()));
                let found = match (va, vb) {
                    (Some(va), Some(vb)) => diff(va, vb, path, &sub),
                    _ => Some(Disagreement {
                        field: path.clone(),
                        document: va.map_or("(absent)".into(), shorten),
                        derived: vb.map_or("(absent)".into(), shorten),
                    }),
                };
                path.truncate(len);
                if found.is_some() {
                    return found;
                }
            }
            None
        }
        (Value::Array(x), Value::Array(y)) => {
            if x.len() != y.len() {
                return differ(path);
            }
            for (i, (va, vb)) in x.iter().zip(y).enumerate() {
                let len = path.len();
                path.push_str(&format!("[{i}]"));
                let found = diff(va, vb, path, schema);
                path.truncate(len);
                if found.is_some() {
                    return found;
                }
            }
            None
        }
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64(), y.as_f64());
            let tol = TOLERANCES
                .iter()
                .find(|(f, _)| *f == schema)
                .map_or(0.0, |(_, t)| *t);
            match (x, y) {
                (Some(x), Some(y)) if x == y || (x - y).abs() <= tol * x.abs().max(y.abs()) => None,
                _ => differ(path),
            }
        }
        _ if a == b => None,
        _ => differ(path),
    }
}

fn join(schema: &str, key: &str) -> String {
    if schema.is_empty() {
        key.to_string()
    } else {
        format!("{schema}.{key}")
    }
}

/// A value as JSON, at most 80 characters (longer ones end in `...`).
fn shorten(v: &Value) -> String {
    clip(&v.to_string(), 0)
}

/// Two values as JSON, each clipped to 80 characters from a little before where they first
/// differ (so the difference shows).
fn shorten_pair(a: &Value, b: &Value) -> (String, String) {
    let (x, y) = (a.to_string(), b.to_string());
    let same = x
        .char_indices()
        .zip(y.chars())
        .find(|((_, c), d)| c != d)
        .map_or(x.len().min(y.len()), |((i, _), _)| i);
    let from = x[..same].char_indices().rev().nth(20).map_or(0, |(i, _)| i);
    (clip(&x, from), clip(&y, from))
}

/// `s` from byte `from` (a char boundary of both texts' common prefix), at most 80 characters.
fn clip(s: &str, from: usize) -> String {
    let head = if from > 0 { "..." } else { "" };
    let rest = &s[from..];
    match rest.char_indices().nth(80) {
        Some((i, _)) => format!("{head}{}...", &rest[..i]),
        None => format!("{head}{rest}"),
    }
}
