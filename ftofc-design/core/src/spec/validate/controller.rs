//! `[controller]`: `T`, `w`, the surface gains `a` (`p - 1` of them), `k2`, `theta`, `phi`,
//! `b0` and the output limits.

use super::Ctx;
use crate::error::Result;
use crate::spec::raw::RawController;
use crate::spec::types::{ControllerSpec, MAX_GAIN, MAX_TIME, MIN_PHI};
use crate::spec::Num;

impl Ctx<'_> {
    /// A time constant (`observer.T`, `controller.T`): `0 < T <= MAX_TIME`.
    pub(in crate::spec) fn time_constant(&self, field: &str, v: f64) -> Result<Num> {
        self.positive(field, v, MAX_TIME)
    }

    /// A non-negative gain (`controller.k2`, `controller.theta`): `0 <= v <= MAX_GAIN`.
    pub(in crate::spec) fn gain(&self, field: &str, v: f64) -> Result<Num> {
        self.non_negative(field, v, MAX_GAIN)
    }

    /// The boundary layer `controller.phi`: 0 (`sgn`) or `MIN_PHI <= phi <= MAX_GAIN`.
    pub(in crate::spec) fn phi(&self, field: &str, v: f64) -> Result<Num> {
        let phi = self.non_negative(field, v, MAX_GAIN)?;
        if phi.value != 0.0 && phi.value < MIN_PHI {
            return self.err(
                field,
                format!(
                    "must be 0 (sgn) or >= {MIN_PHI:e} (the controller computes 1/phi, which must stay <= {MAX_GAIN:e}), got {:e}",
                    phi.value
                ),
            );
        }
        Ok(phi)
    }
}

/// Validates `[controller]` for relative degree `p`.
pub(super) fn validate(cx: &Ctx, c: RawController, p: usize) -> Result<ControllerSpec> {
    let t_c = cx.time_constant("controller.T", c.t)?;
    let w_c = cx.positive("controller.w", c.w.unwrap_or(1.0), 1e6)?;
    let ctl_gains = cx.gain_source("controller", "a", p - 1, c.a, c.poles, c.bandwidth)?;
    let k2 = cx.gain("controller.k2", c.k2)?;
    let theta = cx.gain("controller.theta", c.theta)?;
    let phi = cx.phi("controller.phi", c.phi.unwrap_or(0.0))?;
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
