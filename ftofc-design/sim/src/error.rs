//! The one error type of the simulation layer: every variant names the offending field.

use core::fmt;

/// Why a simulation input was rejected (or a run stopped).
///
/// Field names follow the spec file (`plant.x0`, `plant.noise.power`, ...) so a user can find
/// the line to fix.
///
/// ```
/// use ftofc_sim::Chain;
/// let err = Chain::new(0, 1.0).unwrap_err();
/// assert_eq!(err.to_string(), "invalid plant.p = 0: must be an integer in 1..=8");
/// ```
#[derive(Debug, Clone, PartialEq)]
pub enum SimError {
    /// A numeric parameter violates its rule.
    Invalid {
        /// Spec field, e.g. `"plant.noise.power"`.
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// The rule it violates, e.g. `"must be finite and > 0"`.
        rule: &'static str,
    },
    /// A name (model, disturbance kind, ...) is not known.
    UnknownName {
        /// Spec field, e.g. `"plant.model"`.
        field: &'static str,
        /// The rejected name.
        name: String,
        /// The accepted names, comma separated.
        expected: &'static str,
    },
    /// A vector has the wrong length.
    Length {
        /// Spec field, e.g. `"plant.x0"`.
        field: &'static str,
        /// Required length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// The run would record more than [`MAX_RECORDED_VALUES`](super::MAX_RECORDED_VALUES)
    /// trajectory values (rows times columns); it is refused before it starts.
    TooManyRows {
        /// Rows the run would record (`ceil(N / every)`).
        rows: usize,
        /// Values per row.
        row_len: usize,
    },
    /// The closed loop produced a non-finite value (diverged) at time `t`.
    NonFinite {
        /// What became non-finite: `"plant state"`, `"control u"` or `"estimates"`.
        what: &'static str,
        /// Simulation time in seconds.
        t: f64,
    },
    /// The run diverged at time `t`: the plant state left the divergence bound
    /// [`divergence_bound`](super::divergence_bound) (or became non-finite), or an index of the
    /// run is not finite.
    Diverged {
        /// What diverged, e.g. `"plant state x2 = 4.1e6 left |x| <= 2e6"`.
        what: String,
        /// Simulation time in seconds.
        t: f64,
    },
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Invalid { field, value, rule } => {
                write!(f, "invalid {field} = {value}: {rule}")
            }
            SimError::UnknownName {
                field,
                name,
                expected,
            } => write!(f, "unknown {field} {name:?}: expected one of {expected}"),
            SimError::Length {
                field,
                expected,
                got,
            } => write!(f, "{field} has length {got}, expected {expected}"),
            SimError::TooManyRows { rows, row_len } => write!(
                f,
                "the run would record {rows} rows of {row_len} values, more than {} values in \
                 memory: record fewer rows with a larger `every` (CLI --every) or a shorter \
                 plant.t_final",
                super::MAX_RECORDED_VALUES
            ),
            SimError::NonFinite { what, t } => write!(
                f,
                "{what} became non-finite at t = {t} s (the loop diverged; reduce dt or gains)"
            ),
            SimError::Diverged { what, t } => write!(
                f,
                "{what} at t = {t} s (the loop diverged; reduce dt or gains)"
            ),
        }
    }
}

impl std::error::Error for SimError {}

/// `Ok(v)` if `v` is finite and `> 0`.
pub(crate) fn positive(field: &'static str, v: f64) -> Result<f64, SimError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(SimError::Invalid {
            field,
            value: v,
            rule: "must be finite and > 0",
        })
    }
}

/// `Ok(v)` if `v` is finite and `>= 0`.
pub(crate) fn non_negative(field: &'static str, v: f64) -> Result<f64, SimError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(SimError::Invalid {
            field,
            value: v,
            rule: "must be finite and >= 0",
        })
    }
}

/// `Ok(v)` if `v` is finite.
pub(crate) fn finite(field: &'static str, v: f64) -> Result<f64, SimError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(SimError::Invalid {
            field,
            value: v,
            rule: "must be finite",
        })
    }
}
