//! Lyapunov certificates: found from a Lyapunov equation or by semidefinite programming
//! (Clarabel), then re-verified in exact rational arithmetic, so a certificate is reported as
//! verified only when the inequality holds exactly for the matrix that is reported. Each
//! certificate's `method` names the search that produced it ([`CertSearch`]).
//!
//! What this module decides (docs/MATH.md sections 3-5):
//! - `controller_certificate`: Theorem 1 / Corollary 1, `P >= I` with
//!   `A_t(rho)^T P + P A_t(rho) <= -alpha I` at `rho = 0` and `rho = rho_max`.
//! - `observer_certificate`: Remark 4, `P >= I` with `A_o^T P + P A_o + 2 beta P <= -eps I` at
//!   `beta = beta_o`, and the largest `beta*` for which such a certificate is found.
//! - `theta_bound`: an invariant-ellipsoid bound on the estimation-error terms that `theta`
//!   must dominate (the paper's eq. 45, which it evaluates from simulation).
//! - `sampled_certificate`: the explicit-Euler observer over the whole gain schedule, `P >= I`
//!   and `r < 1` with `A_d^T P A_d <= r^2 P` on a polytope containing it (section 12).
use ftofc_faer_blas as _;

mod controller;
mod dense;
mod lyapeq;
mod observer;
mod sampled;
mod sampled_exact;
mod sampled_hull;
mod sampled_phases;
mod sampled_rounded;
mod sampled_sdp;
mod sampled_search;
pub(crate) mod sdp;
mod search;
mod small;
mod theta_sampled;
mod types;
mod verify;
mod wide;

#[cfg(feature = "internals")]
pub mod balance;
#[cfg(not(feature = "internals"))]
mod balance;
#[cfg(feature = "internals")]
pub mod dyadic;
#[cfg(not(feature = "internals"))]
mod dyadic;
#[cfg(feature = "internals")]
pub mod exact;
#[cfg(not(feature = "internals"))]
mod exact;
#[cfg(feature = "internals")]
pub mod theta;
#[cfg(not(feature = "internals"))]
mod theta;

pub use types::{CertOptions, CertSearch};

#[cfg(feature = "internals")]
pub use controller::{controller_certificate, verify_controller};
#[cfg(feature = "internals")]
pub use observer::{observer_certificate, verify_observer};
#[cfg(feature = "internals")]
pub use sampled::{sampled_certificate, verify_sampled, verify_two_phase};
#[cfg(feature = "internals")]
pub use theta::{error_functional, theta_bound, ThetaBound};
#[cfg(feature = "internals")]
pub use types::{ControllerCertificate, ObserverCertificate, SampledCertificate, SolverOutcome};

#[cfg(not(feature = "internals"))]
pub(crate) use controller::controller_certificate;
#[cfg(not(feature = "internals"))]
pub(crate) use observer::observer_certificate;
#[cfg(not(feature = "internals"))]
pub(crate) use sampled::sampled_certificate;
pub(crate) use sampled::{sampled_certificate_on, Span};
#[cfg(not(feature = "internals"))]
pub(crate) use theta::theta_bound;
pub(crate) use theta_sampled::{sampled_theta, SampledThetaInput};
#[cfg(not(feature = "internals"))]
pub(crate) use types::SolverOutcome;
