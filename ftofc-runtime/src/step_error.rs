//! Why a checked sample method (`try_step`, `try_observe`, ...) refused a sample.

use core::fmt;

/// A sample the checked methods of a generated controller refused. Nothing was committed:
/// estimates, time, counters and [`last_u`](crate#generated-code) are as before the call.
///
/// ```
/// use ftofc_runtime::StepError;
/// let e = StepError::NonFinite { input: "y" };
/// assert_eq!(e.to_string(), "y: must be a finite number");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum StepError {
    /// An input is NaN or infinite.
    NonFinite {
        /// Which argument: `"y"`, `"r"` (an entry of the reference) or `"u"`.
        input: &'static str,
    },
    /// The measured period is outside the design's `dt_range` (or NaN).
    Period {
        /// The period given, in seconds.
        dt: f64,
        /// `dt_range[0]`.
        min: f64,
        /// `dt_range[1]`.
        max: f64,
    },
    /// The observer update would overflow the float type (the plain method skips such a
    /// sample).
    Overflow,
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            StepError::NonFinite { input } => write!(f, "{input}: must be a finite number"),
            StepError::Period { dt, min, max } => {
                write!(f, "dt: must be in dt_range = [{min}, {max}] (got {dt})")
            }
            StepError::Overflow => f.write_str("the observer update would overflow"),
        }
    }
}

impl core::error::Error for StepError {}
