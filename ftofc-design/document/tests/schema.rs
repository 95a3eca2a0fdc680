//! The field table matches what the types serialize, and a document reads back as written.

use ftofc_document::*;
use serde_json::Value;
use std::collections::BTreeMap;

fn solver() -> SolverOutcome {
    SolverOutcome {
        status: "Solved".into(),
        iterations: 6,
    }
}

/// A document with every optional field present, so every path appears in its JSON.
fn full() -> DesignReport {
    DesignReport {
        name: "x".into(),
        p: 2,
        m: 0,
        dt: 1e-4,
        dt_range: Some([5e-5, 2e-4]),
        valid: true,
        checks: vec![Check::new("A_o Hurwitz", true, "d").with_hint(Some("h".into()))],
        assumptions: vec!["a".into()],
        observer: ObserverReport {
            t: 5.0,
            w: 1.0,
            l: vec![6.0, 11.0, 6.0],
            k: 3,
            eigenvalues: vec![[-1.0, 0.0]],
            beta_printed: 0.3,
            beta_exact: 0.4,
            remark4_printed: true,
            remark4_exact: true,
            gain_polynomials: vec![vec![1.0, 2.0]],
            sigma_s: Some(0.5),
            profile: ftofc_document::Profile::Unbounded,
        },
        controller: ControllerReport {
            t: 5.0,
            w: 1.0,
            a: vec![1.0],
            eigenvalues: vec![[-1.0, 0.0]],
            k2: 2.0,
            theta: 25.0,
            phi: 0.1,
            b0: 1.0,
            u_min: Some(-1.0),
            u_max: Some(1.0),
            du_max: Some(100.0),
            rho_max_printed: 0.1,
            rho_max_exact: 0.14,
            corollary1_printed: true,
            corollary1: true,
            profile: ftofc_document::Profile::Fixed,
        },
        discretization: DiscretizationReport {
            method: "euler".into(),
            dt: 1e-4,
            max_spectral_radius: 0.9,
            worst_t: Some(0.5),
            samples: 33,
            stable: true,
        },
        certificates: Some(CertificatesReport {
            controller: ControllerCertificate {
                p: Some(vec![vec![2.0]]),
                alpha: Some(3.0),
                verified: true,
                vacuous: false,
                method: "m".into(),
                solver: solver(),
                detail: "d".into(),
            },
            observer: ObserverCertificate {
                p: Some(vec![vec![2.0]]),
                beta: 0.4,
                beta_max: Some(1.9),
                eps: Some(4.0),
                verified: true,
                method: "m".into(),
                solver: solver(),
                detail: "d".into(),
            },
            theta: ThetaBound {
                bound: Some(1.6),
                bound_per_sigma: Some(2.3),
                sigma_s: Some(0.7),
                lambda: Some(1.1),
                verified: true,
                passes: Some(true),
                method: "m".into(),
                solver: solver(),
                detail: "d".into(),
                sampled: Some(SampledTheta {
                    bound_e: Some(1.7),
                    bound_ehat: Some(1.2),
                    eta: Some(0.01),
                    after: Some(5.0),
                    verified: true,
                    detail: "d".into(),
                }),
            },
            sampled: SampledCertificate {
                p: Some(vec![vec![2.0]]),
                r: Some(0.99),
                dt: 1e-4,
                dt_max: Some(2e-3),
                pieces: 4,
                vertices: 17,
                verified: true,
                saturated: Some(SaturatedPhase {
                    p: vec![vec![3.0]],
                    r: 0.98,
                    jump: 4.5,
                }),
                roundoff: Some(Roundoff {
                    single: 1e-5,
                    double: 1e-14,
                    detail: "d".into(),
                }),
                method: "m".into(),
                solver: solver(),
                detail: "d".into(),
            },
        }),
        search: Some("sdp".into()),
        spec: Some("name = \"x\"\n".into()),
        digest: Some("sha256:00".into()),
    }
}

fn kind_of(v: &Value) -> Kind {
    match v {
        Value::Object(_) => Kind::Object,
        Value::String(_) => Kind::String,
        Value::Bool(_) => Kind::Bool,
        Value::Number(n) if n.is_f64() => Kind::Number,
        Value::Number(_) => Kind::Count,
        Value::Array(a) => match a.first() {
            Some(Value::Object(_)) => Kind::Objects,
            Some(Value::Array(_)) => Kind::Rows,
            Some(Value::String(_)) => Kind::Strings,
            _ => Kind::Numbers,
        },
        Value::Null => panic!("the full document has no null"),
    }
}

fn walk(prefix: &str, v: &Value, out: &mut BTreeMap<String, Kind>) {
    let fields = match v {
        Value::Object(m) => m.iter().collect::<Vec<_>>(),
        Value::Array(a) => match a.first() {
            Some(Value::Object(m)) => m.iter().collect(),
            _ => return,
        },
        _ => return,
    };
    for (k, child) in fields {
        let path = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        out.insert(path.clone(), kind_of(child));
        walk(&path, child, out);
    }
}

#[test]
fn the_field_table_is_what_the_types_serialize() {
    let mut seen = BTreeMap::new();
    walk("", &serde_json::to_value(full()).unwrap(), &mut seen);
    let table: BTreeMap<String, Kind> = FIELDS.iter().map(|(p, k)| (p.to_string(), *k)).collect();
    assert_eq!(seen, table);
}

#[test]
fn to_json_writes_the_digest_of_the_rest() {
    let text = full().to_json();
    let v: Value = serde_json::from_str(&text).unwrap();
    let written = v["digest"].as_str().unwrap().to_string();
    // Independently: the canonical form of the document without `digest`, hashed by sha2.
    let mut rest = v.clone();
    rest.as_object_mut().unwrap().remove("digest");
    assert_eq!(canonical(&rest), canonical(&v));
    assert!(!canonical(&v).contains("sha256"));
    assert_eq!(written, digest(&rest));
    assert_ne!(written, "sha256:00");
    // A changed number changes it; the same number spelled differently does not.
    let mut edited = v.clone();
    edited["observer"]["L"][0] = serde_json::json!(6.000000000000001);
    assert_ne!(digest(&edited), written);
    edited["observer"]["L"][0] = serde_json::json!(6);
    assert_eq!(digest(&edited), written);
}

#[test]
fn a_document_reads_back_as_written() {
    let doc = full();
    let back: DesignReport = serde_json::from_str(&serde_json::to_string(&doc).unwrap()).unwrap();
    assert_eq!(back, doc);
}
