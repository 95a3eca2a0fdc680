//! `[observer]`: `T`, `w`, the gains `L` (`p + 1` of them) and the optional `sigma_S`.

use super::Ctx;
use crate::error::Result;
use crate::spec::raw::RawObserver;
use crate::spec::types::{ObserverSpec, MAX_GAIN};

/// Validates `[observer]` for relative degree `p`.
pub(super) fn validate(cx: &Ctx, o: RawObserver, p: usize) -> Result<ObserverSpec> {
    let t_o = cx.time_constant("observer.T", o.t)?;
    let w_o = cx.positive("observer.w", o.w.unwrap_or(1.0), 1e6)?;
    let obs_gains = cx.gain_source("observer", "L", p + 1, o.l, o.poles, o.bandwidth)?;
    let sigma_s = o
        .sigma_s
        .map(|v| cx.non_negative("observer.sigma_S", v, MAX_GAIN))
        .transpose()?;
    Ok(ObserverSpec {
        t: t_o,
        w: w_o,
        gains: obs_gains,
        sigma_s,
        profile: super::setpoint::profile(cx, "observer.profile", o.profile.as_deref())?,
    })
}
