#![doc = include_str!("../README.md")]
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]

#[cfg(feature = "std")]
mod consistency;
mod design;
mod error;
#[cfg(feature = "std")]
mod json;
mod limits;
mod profile;
mod step_error;

#[doc(hidden)]
#[path = "private.rs"]
pub mod __private;

pub use design::{Design, DesignParts, MAX_COEFFS, MAX_N, MAX_P};
pub use error::DesignError;
pub use profile::Profile;
pub use step_error::StepError;

/// Generates the observer/controller for relative degree `p` on a unit struct.
///
/// Keys: `p = N` (`1..=8`, required), `float = f32 | f64` (default `f64`),
/// `spec = "path.toml"` (feature `spec`: design and verify at compile time, relative to the
/// using crate's `CARGO_MANIFEST_DIR`; `new()` then takes no argument; without the feature it
/// is a compile error naming it). See the crate documentation.
///
/// The generated type has, besides `new`/`from_design`, `estimates`, `time`, `reset`, ...:
/// - `step(y) -> u`: control for sample `y_k`, then the observer update with that `u_k`;
/// - `control(&self, y) -> u`: the control `step(y)` would return, changing nothing;
/// - `observe(y, u)`: the observer update with an input `u_k` applied from elsewhere (open-loop
///   observation, a saturated or overridden actuator), with the same `b0` scaling and the same
///   time/gain schedule as `step`. `step(y)` is `control(y)` followed by `observe(y, u_k)`,
///   bit for bit.
///
/// ```
/// use ftofc_runtime::{ftofc, Design, DesignParts};
///
/// #[ftofc(p = 1)]
/// pub struct Loop;
///
/// let design = Design::from_parts(DesignParts {
///     p: 1, dt: 1e-3, t_o: 1.0, t_c: 1.0, k2: 1.0, theta: 0.5,
///     l: &[3.0, 2.0],
///     gain_polynomials: &[&[7.0, -2.0], &[2.0, 1.0, 0.5]],
///     ..DesignParts::EMPTY
/// })?;
/// let (mut a, mut b) = (Loop::new(&design)?, Loop::new(&design)?);
/// // An actuator that saturates at |u| <= 0.6: the observer must see what was applied.
/// let u = a.control(0.2);
/// let applied = u.clamp(-0.6, 0.6);
/// a.observe(0.2, applied);
/// assert!((u + 0.8).abs() < 1e-15 && a.last_u() == -0.6);
/// // With the controller's own control, observe is step.
/// let ub = b.step(0.2);
/// let mut c = Loop::new(&design)?;
/// c.observe(0.2, ub);
/// assert_eq!(c.estimates(), b.estimates());
/// assert_eq!(a.time(), b.time());
/// # Ok::<(), ftofc_runtime::DesignError>(())
/// ```
pub use ftofc_macros::ftofc;
