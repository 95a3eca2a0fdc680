//! Validation of the period range and the slew limit (`DesignParts::dt_range`, `du_max`).

use crate::{DesignError, DesignParts};

/// `[dt_min, dt_max]` of `parts` (`[dt, dt]` when absent), validated: finite,
/// `0 < dt_min <= dt <= dt_max <= min(T_o, T_c)`.
pub(crate) const fn dt_range(parts: &DesignParts<'_>) -> Result<[f64; 2], DesignError> {
    let [lo, hi] = match parts.dt_range {
        Some(r) => r,
        None => return Ok([parts.dt, parts.dt]),
    };
    if !lo.is_finite() || !hi.is_finite() {
        return Err(DesignError::NonFinite {
            field: "dt_range",
            index: if lo.is_finite() { Some(1) } else { Some(0) },
        });
    }
    let rule = if lo <= 0.0 {
        Some(("dt_range[0] must be > 0", lo))
    } else if lo > parts.dt {
        Some(("dt_range[0] must be <= dt", lo))
    } else if hi < parts.dt {
        Some(("dt_range[1] must be >= dt", hi))
    } else if hi > parts.t_o {
        Some(("dt_range[1] must be <= observer.T", hi))
    } else if hi > parts.t_c {
        Some(("dt_range[1] must be <= controller.T", hi))
    } else {
        None
    };
    match rule {
        Some((rule, value)) => Err(DesignError::Range {
            field: "dt_range",
            rule,
            value,
        }),
        None => Ok([lo, hi]),
    }
}

/// `du_max`, if given, must be finite and `> 0`.
pub(crate) const fn du_max(v: Option<f64>) -> Result<(), DesignError> {
    match v {
        Some(v) if !v.is_finite() => Err(DesignError::NonFinite {
            field: "controller.du_max",
            index: None,
        }),
        Some(v) if v <= 0.0 => Err(DesignError::Range {
            field: "controller.du_max",
            rule: "must be > 0",
            value: v,
        }),
        _ => Ok(()),
    }
}
