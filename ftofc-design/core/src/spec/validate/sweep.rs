//! `[sweep]`: the Monte Carlo ranges around `[plant]`.

use super::Ctx;
use crate::error::Result;
use crate::spec::raw::RawSweep;
use crate::spec::types::{PlantModel, PlantSpec, SweepSpec, MAX_GAIN};

/// Validates `[sweep]` against the validated `[plant]` it randomises.
pub(super) fn validate(
    cx: &Ctx,
    sw: RawSweep,
    plant: &PlantSpec,
    dt: f64,
    dt_range: Option<[f64; 2]>,
) -> Result<SweepSpec> {
    let nx = plant.x0.len();
    let x0_spread = match sw.x0_spread {
        None => vec![0.0; nx],
        Some(v) => {
            if v.len() != nx {
                return cx.err(
                    "sweep.x0_spread",
                    format!(
                        "needs one half-width per plant state ({nx}, like plant.x0), got {}",
                        v.len()
                    ),
                );
            }
            for (i, &s) in v.iter().enumerate() {
                cx.non_negative(&format!("sweep.x0_spread[{i}]"), s, MAX_GAIN)?;
            }
            v
        }
    };
    let gain_range = match sw.gain_range {
        None => None,
        Some(v) => {
            if v.len() != 2 {
                return cx.err(
                    "sweep.gain_range",
                    format!("must be [lo, hi], got {} values", v.len()),
                );
            }
            let (lo, hi) = (v[0], v[1]);
            cx.finite("sweep.gain_range[0]", lo)?;
            cx.finite("sweep.gain_range[1]", hi)?;
            if lo > hi {
                return cx.err(
                    "sweep.gain_range",
                    format!("lo must be <= hi, got [{lo}, {hi}]"),
                );
            }
            match plant.model {
                PlantModel::Chain if lo <= 0.0 => {
                    return cx.err("sweep.gain_range", format!("for `chain` it scales the input gain and must be > 0, got [{lo}, {hi}]"))
                }
                PlantModel::Manipulator if lo < 0.0 || hi > 1.0 => {
                    return cx.err("sweep.gain_range", format!("for `manipulator` it is the uncertainty factor and must lie in [0, 1], got [{lo}, {hi}]"))
                }
                PlantModel::Example3 => {
                    return cx.err("sweep.gain_range", "`example3` has no model-uncertainty parameter; remove it")
                }
                _ => {}
            }
            Some((lo, hi))
        }
    };
    let dt_jitter = sw
        .dt_jitter
        .map(|v| super::jitter::dt_jitter(cx, &v, dt, dt_range))
        .transpose()?
        .flatten();
    Ok(SweepSpec {
        x0_spread,
        gain_range,
        dt_jitter,
    })
}
