//! The certificate result and option types: how a search is configured ([`CertOptions`],
//! [`CertSearch`]) and what it reports ([`ControllerCertificate`], [`ObserverCertificate`],
//! [`SolverOutcome`], defined with the rest of the design document in `ftofc-document`).

/// How a certificate is searched; every certificate is re-verified exactly either way.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CertSearch {
    /// Observer and theta: a Lyapunov-equation candidate first; the Clarabel SDP when it fails
    /// the exact re-check or the floating-point test (which is also how an infeasible problem
    /// gets the solver's status). Controller: the SDP maximizing `alpha` (preconditioned by the
    /// Lyapunov solution), with the verified Lyapunov candidate as a fallback when the SDP's
    /// answer does not verify. The default.
    #[default]
    LyapunovFirst,
    /// The Clarabel SDP only (the observer's `beta*` bisection still uses floating-point
    /// Lyapunov tests; Clarabel and the exact re-check run at its end point).
    Sdp,
}

impl CertSearch {
    /// Every search, in the order of [`CertSearch::name`]'s vocabulary.
    pub const ALL: [CertSearch; 2] = [CertSearch::LyapunovFirst, CertSearch::Sdp];

    /// The name the CLI's `--search` and the document's `search` field use.
    ///
    /// ```
    /// use ftofc_design_core::certificate::CertSearch;
    /// assert_eq!(CertSearch::from_name("sdp"), Some(CertSearch::Sdp));
    /// assert_eq!(CertSearch::LyapunovFirst.name(), "lyapunov");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            CertSearch::LyapunovFirst => "lyapunov",
            CertSearch::Sdp => "sdp",
        }
    }

    /// The search named `name` ([`CertSearch::name`]), if any.
    pub fn from_name(name: &str) -> Option<CertSearch> {
        CertSearch::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// Tuning of the certificate search. The defaults suit well-separated stable poles, p = 1..8.
#[derive(Clone, Debug)]
pub struct CertOptions {
    /// Upper bound `kappa` on the SDP's `P` (`I <= P <= kappa I`, in balanced coordinates
    /// preconditioned by the Lyapunov solution when there is one); fixes the scale, since any
    /// positive multiple of a certificate is one. The `beta*` bisection accepts a Lyapunov
    /// solution `P_b` with `trace(P_b) trace(P_b^{-1}) <= kappa^2` (which implies
    /// `cond(P_b) <= kappa^2`).
    pub p_bound: f64,
    /// Smallest accepted margin `t_min` in balanced coordinates (below it: "no certificate").
    pub margin_min: f64,
    /// Bisection steps for the observer's largest decay rate `beta*` (floating-point tests;
    /// the end point is exactly verified).
    pub bisection_steps: usize,
    /// Lyapunov equation first, or the SDP only.
    pub search: CertSearch,
}

impl Default for CertOptions {
    fn default() -> Self {
        Self {
            p_bound: 1e6,
            margin_min: 1e-6,
            bisection_steps: 12,
            search: CertSearch::LyapunovFirst,
        }
    }
}

pub use ftofc_document::{
    ControllerCertificate, ObserverCertificate, SampledCertificate, SolverOutcome,
};
