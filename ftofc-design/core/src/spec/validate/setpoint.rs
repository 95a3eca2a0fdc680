//! The setpoint and timing keys: `dt_range`, `controller.du_max`, `[reference]`,
//! `plant.observer_start`.

use super::Ctx;
use crate::error::Result;
use crate::spec::raw::RawReference;
use crate::spec::setpoint::{ObserverStart, ReferenceSpec};
use crate::spec::types::{MAX_GAIN, MAX_TIME};
use crate::spec::Profile;

/// `dt_range = [dt_min, dt_max]`: `0 < dt_min <= dt <= dt_max <= min(T_o, T_c)`.
pub(super) fn dt_range(
    cx: &Ctx,
    raw: Option<Vec<f64>>,
    dt: f64,
    shortest: f64,
) -> Result<Option<[f64; 2]>> {
    let Some(v) = raw else { return Ok(None) };
    let [lo, hi] = v[..] else {
        return cx.err(
            "dt_range",
            format!(
                "must be [dt_min, dt_max] (2 values), got {} values",
                v.len()
            ),
        );
    };
    cx.positive("dt_range[0]", lo, MAX_TIME)?;
    cx.positive("dt_range[1]", hi, MAX_TIME)?;
    if lo > dt || hi < dt {
        return cx.err(
            "dt_range",
            format!("must contain dt = {dt}: dt_min <= dt <= dt_max, got [{lo}, {hi}]"),
        );
    }
    if hi > shortest {
        return cx.err(
            "dt_range[1]",
            format!("must be <= min(observer.T, controller.T) = {shortest}, got {hi}"),
        );
    }
    Ok(Some([lo, hi]))
}

/// `controller.du_max`: a slew limit `> 0` (units of `u` per second).
pub(super) fn du_max(cx: &Ctx, raw: Option<f64>) -> Result<Option<f64>> {
    raw.map(|v| {
        cx.positive("controller.du_max", v, MAX_GAIN)
            .map(|n| n.value)
    })
    .transpose()
}

/// `[reference]`: `rate_bounds`, `p + 1` finite values `>= 0`.
pub(super) fn reference(
    cx: &Ctx,
    raw: Option<RawReference>,
    p: usize,
) -> Result<Option<ReferenceSpec>> {
    let Some(r) = raw else { return Ok(None) };
    if r.rate_bounds.len() != p + 1 {
        return cx.err(
            "reference.rate_bounds",
            format!(
                "must give p + 1 = {} bounds (on |r'|, ..., |r^(p+1)|), got {}",
                p + 1,
                r.rate_bounds.len()
            ),
        );
    }
    for (i, &v) in r.rate_bounds.iter().enumerate() {
        cx.non_negative(&format!("reference.rate_bounds[{i}]"), v, MAX_GAIN)?;
    }
    Ok(Some(ReferenceSpec {
        rate_bounds: r.rate_bounds,
    }))
}

/// `observer.profile` / `controller.profile` (`field`): one of [`Profile::ALL`], default
/// saturated.
pub(super) fn profile(cx: &Ctx, field: &str, raw: Option<&str>) -> Result<Profile> {
    let Some(name) = raw else {
        return Ok(Profile::default());
    };
    match Profile::from_name(name) {
        Some(p) => Ok(p),
        None => {
            let known: Vec<&str> = Profile::ALL.iter().map(|p| p.name()).collect();
            cx.err(
                field,
                format!("unknown profile `{name}`; known: {}", known.join(", ")),
            )
        }
    }
}

/// `plant.observer_start`: `"zero"` (default) or `"measured"`.
pub(super) fn observer_start(cx: &Ctx, raw: Option<&str>) -> Result<ObserverStart> {
    match raw {
        None | Some("zero") => Ok(ObserverStart::Zero),
        Some("measured") => Ok(ObserverStart::Measured),
        Some(other) => cx.err(
            "plant.observer_start",
            format!("unknown start `{other}`; known: zero, measured"),
        ),
    }
}
