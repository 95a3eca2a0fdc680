//! Ratios of the spec's times that keep the arithmetic meaningful (issue 11): how many samples
//! of `dt` a gain schedule spans.

use super::Ctx;
use crate::error::{echo_num, Result};
use crate::spec::types::{ControllerSpec, ObserverSpec, MAX_STEPS};

/// `observer.T / dt` and `controller.T / dt` at most [`MAX_STEPS`] (`2^32`, the simulator's step
/// limit): with `dt / T` below `2^-32` the Euler check's `1 + dt lambda` (`|lambda| ~ (p + m +
/// 1)/T`) keeps too few digits to decide a spectral radius against 1, and no run can cover the
/// schedule.
pub(super) fn schedule_samples(
    cx: &Ctx,
    dt: f64,
    observer: &ObserverSpec,
    controller: &ControllerSpec,
) -> Result<()> {
    for (field, t) in [
        ("observer.T", observer.t.value),
        ("controller.T", controller.t.value),
    ] {
        schedule_span(cx, field, t, dt)?;
    }
    Ok(())
}

/// The rule of [`schedule_samples`] for one time constant `t` (named `field`).
fn schedule_span(cx: &Ctx, field: &str, t: f64, dt: f64) -> Result<()> {
    let ratio = t / dt;
    if ratio > MAX_STEPS {
        return cx.err(
            field,
            format!(
                "= {} spans {ratio:.3e} samples of dt = {}; at most 2^32 (T / dt <= {MAX_STEPS:e}) keep the discretization check meaningful: use a larger dt or a smaller T",
                echo_num(t),
                echo_num(dt)
            ),
        );
    }
    Ok(())
}

/// Every rule a time constant `t` (`observer.T` or `controller.T`, named `field`) meets in a
/// spec sampled with `dt` (and `dt_range`'s upper end `dt_max`, when given): `0 < t <=
/// MAX_TIME`, at least every period (`dt`, `dt_range` `<= min(T_o, T_c)`) and at most 2^32 of
/// `dt` ([`schedule_samples`]). `tune` checks the ends of a varied `T` range with it.
pub(in crate::spec) fn time_constant_for(
    cx: &Ctx,
    field: &str,
    t: f64,
    dt: f64,
    dt_max: Option<f64>,
) -> Result<()> {
    cx.time_constant(field, t)?;
    let (period, what) = match dt_max {
        Some(hi) => (hi, "dt_range[1]"),
        None => (dt, "dt"),
    };
    if t < period {
        return cx.err(
            field,
            format!(
                "must be >= {what} = {} (every sampling period is at most min(observer.T, controller.T)), got {}",
                echo_num(period),
                echo_num(t)
            ),
        );
    }
    schedule_span(cx, field, t, dt)
}
