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
    }
    Ok(())
}
