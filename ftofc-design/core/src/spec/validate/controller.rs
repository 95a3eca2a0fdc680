//! `[controller]`: `T`, `w`, the surface gains `a` (`p - 1` of them), `k2`, `theta`, `phi`,
//! `b0` and the output limits.

use super::Ctx;
use crate::error::Result;
use crate::spec::raw::RawController;
use crate::spec::types::{ControllerSpec, MAX_GAIN, MAX_TIME, MIN_PHI};

/// Validates `[controller]` for relative degree `p`.
pub(super) fn validate(cx: &Ctx, c: RawController, p: usize) -> Result<ControllerSpec> {
    let t_c = cx.positive("controller.T", c.t, MAX_TIME)?;
    let w_c = cx.positive("controller.w", c.w.unwrap_or(1.0), 1e6)?;
    let ctl_gains = cx.gain_source("controller", "a", p - 1, c.a, c.poles, c.bandwidth)?;
    let k2 = cx.non_negative("controller.k2", c.k2, MAX_GAIN)?;
    let theta = cx.non_negative("controller.theta", c.theta, MAX_GAIN)?;
    let phi = cx.non_negative("controller.phi", c.phi.unwrap_or(0.0), MAX_GAIN)?;
    if phi.value != 0.0 && phi.value < MIN_PHI {
        return cx.err(
            "controller.phi",
            format!(
                "must be 0 (sgn) or >= {MIN_PHI:e} (the controller computes 1/phi, which must stay <= {MAX_GAIN:e}), got {:e}",
                phi.value
            ),
        );
    }
    let b0 = cx.bounded("controller.b0", c.b0.unwrap_or(1.0), MAX_GAIN)?;
    if b0.value.abs() < 1e-12 {
        return cx.err(
            "controller.b0",
            format!(
                "input gain must be non-zero (|b0| >= 1e-12), got {}",
                b0.value
            ),
        );
    }
    for (field, v) in [("controller.u_min", c.u_min), ("controller.u_max", c.u_max)] {
        if let Some(v) = v {
            cx.bounded(field, v, MAX_GAIN)?;
        }
    }
    if let (Some(lo), Some(hi)) = (c.u_min, c.u_max) {
        if lo >= hi {
            return cx.err(
                "controller.u_min",
                format!("must be < controller.u_max, got {lo} >= {hi}"),
            );
        }
    }
    Ok(ControllerSpec {
        t: t_c,
        w: w_c,
        gains: ctl_gains,
        k2,
        theta,
        phi,
        b0,
        u_min: c.u_min,
        u_max: c.u_max,
        du_max: super::setpoint::du_max(cx, c.du_max)?,
        profile: super::setpoint::profile(cx, "controller.profile", c.profile.as_deref())?,
    })
}
