//! Support for macro-generated code only; not a public API, may change without notice.

use crate::DesignError;

/// The float types `#[ftofc(float = ...)]` accepts.
pub trait Float: Copy {
    /// Converts a validated design value, refusing one that does not fit (f32 overflow).
    ///
    /// # Errors
    /// [`DesignError::NonFinite`] naming `field` when the converted value is not finite.
    fn from_design(v: f64, field: &'static str) -> Result<Self, DesignError>;
    /// Converts without a check (bounds such as `u_min = -inf` are meant to be infinite).
    fn lossy(v: f64) -> Self;
    /// Widens to `f64` (for error values).
    fn to_f64(self) -> f64;
    /// `e^x - 1` for `x` in `[0, 1]` (the measured `dt / T`), to a few ulp, without `std` and
    /// without a call the panic proof cannot see through ([`crate::design::expm1_small`]).
    fn exp_m1(self) -> Self;
    /// Smallest sample count `j >= 0` with `j >= self` (`0` for `self <= 0` or NaN; saturates).
    fn ceil_count(self) -> u64;
}

impl Float for f64 {
    #[inline]
    fn from_design(v: f64, field: &'static str) -> Result<Self, DesignError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(DesignError::NonFinite { field, index: None })
        }
    }
    #[inline]
    fn lossy(v: f64) -> Self {
        v
    }
    #[inline]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline]
    fn exp_m1(self) -> Self {
        crate::design::expm1_small(self)
    }
    #[inline]
    fn ceil_count(self) -> u64 {
        // A float-to-int `as` saturates (NaN and negatives -> 0): no panic path.
        let c = self as u64;
        if (c as f64) < self {
            c.saturating_add(1)
        } else {
            c
        }
    }
}

impl Float for f32 {
    #[inline]
    fn from_design(v: f64, field: &'static str) -> Result<Self, DesignError> {
        #[allow(clippy::cast_possible_truncation)]
        let x = v as f32;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(DesignError::NonFinite { field, index: None })
        }
    }
    #[inline]
    fn lossy(v: f64) -> Self {
        #[allow(clippy::cast_possible_truncation)]
        let x = v as f32;
        x
    }
    #[inline]
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    #[inline]
    fn exp_m1(self) -> Self {
        #[allow(clippy::cast_possible_truncation)]
        let x = crate::design::expm1_small(f64::from(self)) as f32;
        x
    }
    #[inline]
    fn ceil_count(self) -> u64 {
        f64::from(self).ceil_count()
    }
}

/// Converts one coefficient array of a design (already validated) to the generated float type.
///
/// # Errors
/// [`DesignError::NonFinite`] naming `field` and the entry when a value overflows `F`.
#[inline]
pub fn convert<F: Float, const K: usize>(
    src: &[f64],
    field: &'static str,
    index: Option<usize>,
) -> Result<[F; K], DesignError> {
    let mut out = [F::lossy(0.0); K];
    for (i, (o, s)) in out.iter_mut().zip(src).enumerate() {
        *o = F::from_design(*s, field).map_err(|_| DesignError::NonFinite {
            field,
            index: Some(index.unwrap_or(i)),
        })?;
    }
    Ok(out)
}

pub use crate::design::{Design, DesignParts};
pub use crate::DesignError as Error;
pub use crate::Profile;
pub use crate::StepError;
pub use ::core;
