//! The document itself and its observer, controller, discretization and check parts.

use crate::certificates::CertificatesReport;
use crate::nullable;
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use serde::{Deserialize, Serialize};

/// An eigenvalue `(re, im)`.
pub type Eigenvalue = [f64; 2];

/// One named check with its one-line detail.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Check {
    /// Stable name, e.g. `"Remark 4"`.
    pub name: String,
    /// Outcome.
    pub passed: bool,
    /// One line: the numbers behind the outcome.
    pub detail: String,
    /// For a failing check: the nearest change that passes, computed and verified (absent when
    /// there is none to give, and for passing checks).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hint: Option<String>,
}

impl Check {
    /// Builds a check.
    ///
    /// ```
    /// let c = ftofc_document::Check::new("Remark 4", true, "holds");
    /// assert_eq!((c.name.as_str(), c.passed, c.detail.as_str()), ("Remark 4", true, "holds"));
    /// ```
    pub fn new(name: &str, passed: bool, detail: impl Into<String>) -> Check {
        Check {
            name: name.to_string(),
            passed,
            detail: detail.into(),
            hint: None,
        }
    }

    /// The check with `hint` attached (see [`Check::hint`]).
    pub fn with_hint(mut self, hint: Option<String>) -> Check {
        self.hint = hint;
        self
    }
}

/// Observer part of the report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObserverReport {
    /// `T_o` (s).
    #[serde(rename = "T")]
    pub t: f64,
    /// Saturation weight.
    #[serde(default = "nullable::one", deserialize_with = "nullable::or_one")]
    pub w: f64,
    /// `L_1..L_n`.
    #[serde(rename = "L")]
    pub l: Vec<f64>,
    /// Exponent `k = p + m + 1`.
    #[serde(default)]
    pub k: usize,
    /// Eigenvalues of `A_o`, `[re, im]`.
    #[serde(default)]
    pub eigenvalues: Vec<Eigenvalue>,
    /// Printed Remark 4 bound `k/(2 T_o)`.
    #[serde(default)]
    pub beta_printed: f64,
    /// Exact Remark 4 bound `k e/((1+e) T_o)`.
    #[serde(default)]
    pub beta_exact: f64,
    /// Remark 4 holds with the printed bound.
    #[serde(default)]
    pub remark4_printed: bool,
    /// Remark 4 holds with the exact bound (this one decides).
    #[serde(default)]
    pub remark4_exact: bool,
    /// `g_i(x) = sum_j c_j x^j`, `x = 1/mu_1`, for `t < T_o`.
    pub gain_polynomials: Vec<Vec<f64>>,
    /// Optional `sigma_S` from the spec.
    #[serde(rename = "sigma_S", skip_serializing_if = "Option::is_none", default)]
    pub sigma_s: Option<f64>,
    /// Gain profile of `mu_1` (absent: saturated).
    #[serde(default, skip_serializing_if = "crate::Profile::is_saturated")]
    pub profile: crate::Profile,
}

/// Controller part of the report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerReport {
    /// `T_c` (s).
    #[serde(rename = "T")]
    pub t: f64,
    /// Saturation weight.
    #[serde(default = "nullable::one", deserialize_with = "nullable::or_one")]
    pub w: f64,
    /// `a_1..a_{p-1}`.
    pub a: Vec<f64>,
    /// Eigenvalues of `C_a = A_t(0)`.
    #[serde(default)]
    pub eigenvalues: Vec<Eigenvalue>,
    /// Linear gain.
    pub k2: f64,
    /// Switching gain.
    pub theta: f64,
    /// Boundary layer (0 = sgn).
    #[serde(default, deserialize_with = "nullable::or_zero")]
    pub phi: f64,
    /// Nominal input gain.
    #[serde(default = "nullable::one", deserialize_with = "nullable::or_one")]
    pub b0: f64,
    /// Lower output limit.
    #[serde(default)]
    pub u_min: Option<f64>,
    /// Upper output limit.
    #[serde(default)]
    pub u_max: Option<f64>,
    /// Slew limit of the control (units per second), absent when none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub du_max: Option<f64>,
    /// Printed `rho_max = 1/(2 T_c)`.
    #[serde(default)]
    pub rho_max_printed: f64,
    /// Exact `rho_max = e/((1+e) T_c)`.
    #[serde(default)]
    pub rho_max_exact: f64,
    /// Corollary 1 with the printed bound.
    #[serde(default)]
    pub corollary1_printed: bool,
    /// Corollary 1 with the exact bound (this one decides).
    #[serde(default)]
    pub corollary1: bool,
    /// Gain profile of `mu_c` (absent: saturated).
    #[serde(default, skip_serializing_if = "crate::Profile::is_saturated")]
    pub profile: crate::Profile,
}

/// Discretization part of the report.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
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

/// The full design document.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DesignReport {
    /// Spec name.
    #[serde(default)]
    pub name: String,
    /// Relative degree.
    pub p: usize,
    /// Observer exponent offset.
    pub m: usize,
    /// Sample step (s).
    pub dt: f64,
    /// Measured-period range `[dt_min, dt_max]`, absent when only `dt`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt_range: Option<[f64; 2]>,
    /// True when every check passed.
    pub valid: bool,
    /// All checks, in order.
    #[serde(default)]
    pub checks: Vec<Check>,
    /// The hypotheses the claims rest on, and, where this spec makes one false, which claim
    /// no longer applies (docs/MATH.md section 11; informational).
    #[serde(default)]
    pub assumptions: Vec<String>,
    /// Observer.
    pub observer: ObserverReport,
    /// Controller.
    pub controller: ControllerReport,
    /// Discretization.
    #[serde(default)]
    pub discretization: DiscretizationReport,
    /// Certificates (absent when not requested).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub certificates: Option<CertificatesReport>,
    /// `"sdp"` when the certificates were searched by the Clarabel SDP only
    /// (`ftofc-design design --search sdp`); absent for the default search (Lyapunov equation
    /// first). `check FILE.json` re-derives with the same search.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub search: Option<String>,
    /// The spec the document was designed from, as canonical TOML text (every key the file
    /// set, in the spec's own table order, numbers in shortest round-trip form): what
    /// `check FILE.json` designs again and compares with every other field. Covered by the
    /// digest. `None` only in documents built in memory without a spec.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub spec: Option<String>,
    /// `"sha256:<hex>"` over the document's canonical form (`crate::digest`, feature `json`).
    /// [`DesignReport::to_json`] writes it; in memory it is `None` until then.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub digest: Option<String>,
}

impl DesignReport {
    /// Pretty JSON (feature `json`): the document `ftofc-design design --json` prints, with
    /// its `digest` computed over the rest of it (any `digest` held in memory is replaced).
    ///
    /// ```
    /// let doc: ftofc_document::DesignReport = serde_json::from_str(r#"{"p": 1, "m": 0,
    ///   "dt": 0.001, "valid": true, "observer": {"T": 1.0, "L": [3.0, 2.0],
    ///   "gain_polynomials": [[7.0, -2.0], [12.0, -8.0, 1.5]]},
    ///   "controller": {"T": 1.0, "a": [], "k2": 1.0, "theta": 0.5}}"#).unwrap();
    /// let v: serde_json::Value = serde_json::from_str(&doc.to_json()).unwrap();
    /// assert_eq!(v["digest"].as_str(), Some(ftofc_document::digest(&v).as_str()));
    /// ```
    #[cfg(feature = "json")]
    pub fn to_json(&self) -> String {
        let sealed = || -> Result<String, serde_json::Error> {
            let mut doc = self.clone();
            doc.digest = None;
            let value = serde_json::to_value(&doc)?;
            doc.digest = Some(crate::digest::digest(&value));
            serde_json::to_string_pretty(&doc)
        };
        sealed().unwrap_or_else(|e| alloc::format!("{{\"error\": \"{e}\"}}"))
    }

    /// The checks that failed.
    pub fn failed(&self) -> Vec<&Check> {
        self.checks.iter().filter(|c| !c.passed).collect()
    }
}
