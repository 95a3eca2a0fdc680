//! Validation of the raw mirror into a [`Spec`]: the top-level keys here, one module per
//! table, and last the range of the gains placement derives from the poles.

mod controller;
mod gains;
mod jitter;
mod observer;
mod plant;
mod range;
mod setpoint;
mod sweep;

pub(super) use range::time_constant_for;

use super::raw::RawSpec;
use super::types::{Num, Spec, MAX_M, MAX_TIME};
use crate::error::{echo_num, shorten_echoes, Error, Result};

/// Validation context: the origin for messages.
pub(super) struct Ctx<'a> {
    origin: &'a str,
}

impl Ctx<'_> {
    pub(super) fn err<T>(&self, field: impl Into<String>, rule: impl Into<String>) -> Result<T> {
        Err(Error::Invalid {
            origin: self.origin.to_string(),
            field: field.into(),
            rule: shorten_echoes(&rule.into()),
        })
    }

    fn finite(&self, field: &str, v: f64) -> Result<Num> {
        match Num::new(v) {
            Some(n) => Ok(n),
            None => self.err(
                field,
                format!("must be a finite number, got {}", echo_num(v)),
            ),
        }
    }

    fn positive(&self, field: &str, v: f64, max: f64) -> Result<Num> {
        let n = self.finite(field, v)?;
        if v <= 0.0 {
            return self.err(field, format!("must be > 0, got {}", echo_num(v)));
        }
        if v < f64::MIN_POSITIVE {
            return self.err(
                field,
                format!(
                    "= {v:e} is subnormal, below the smallest normal f64 {:e} (its reciprocal overflows and it has lost digits); no time, weight or bandwidth is meaningful that small",
                    f64::MIN_POSITIVE
                ),
            );
        }
        if v > max {
            return self.err(field, format!("must be <= {max:e}, got {v:e}"));
        }
        Ok(n)
    }

    pub(super) fn non_negative(&self, field: &str, v: f64, max: f64) -> Result<Num> {
        let n = self.finite(field, v)?;
        if v < 0.0 {
            return self.err(field, format!("must be >= 0, got {}", echo_num(v)));
        }
        if v > max {
            return self.err(field, format!("must be <= {max:e}, got {v:e}"));
        }
        Ok(n)
    }

    fn bounded(&self, field: &str, v: f64, max: f64) -> Result<Num> {
        let n = self.finite(field, v)?;
        if v.abs() > max {
            return self.err(field, format!("magnitude must be <= {max:e}, got {v:e}"));
        }
        Ok(n)
    }

    fn number(&self, field: &str, v: &toml::Value) -> Result<f64> {
        match v {
            toml::Value::Float(f) => Ok(*f),
            toml::Value::Integer(i) => Ok(*i as f64),
            other => self.err(field, format!("must be a number, got {}", other.type_str())),
        }
    }
}

/// Validates every table, in file order (the first broken rule is the one reported).
pub(super) fn spec(raw: RawSpec, origin: &str) -> Result<Spec> {
    let cx = Ctx { origin };
    // Serialized before the tables are consumed; an error only matters for a valid spec.
    let canonical = toml::to_string(&raw);
    if raw.name.trim().is_empty() {
        return cx.err("name", "must not be empty");
    }
    if !(1..=8).contains(&raw.p) {
        return cx.err(
            "p",
            format!("relative degree must be in 1..=8, got {}", raw.p),
        );
    }
    let p = raw.p as usize;
    if !(0..=MAX_M).contains(&raw.m) {
        return cx.err(
            "m",
            format!("must be an integer in 0..={MAX_M}, got {}", raw.m),
        );
    }
    let m = raw.m as usize;
    let observer = observer::validate(&cx, raw.observer, p)?;
    let controller = controller::validate(&cx, raw.controller, p)?;
    let dt = cx.positive("dt", raw.dt, MAX_TIME)?;
    let shortest = observer.t.value.min(controller.t.value);
    if dt.value > shortest {
        return cx.err("dt", format!("must be <= min(observer.T, controller.T) = {} so the gain schedule is sampled, got {}", echo_num(shortest), echo_num(dt.value)));
    }
    range::schedule_samples(&cx, dt.value, &observer, &controller)?;
    let dt_range = setpoint::dt_range(&cx, raw.dt_range, dt.value, shortest)?;
    let reference = setpoint::reference(&cx, raw.reference, p)?;
    let plant = raw
        .plant
        .map(|pl| plant::validate(&cx, pl, p, dt.value))
        .transpose()?;
    let sweep = match raw.sweep {
        None => None,
        Some(sw) => match &plant {
            None => return cx.err("sweep", "needs a [plant] table to randomise around"),
            Some(pl) => Some(sweep::validate(&cx, sw, pl, dt.value, dt_range)?),
        },
    };
    let tune = raw
        .tune
        .map(|t| {
            let periods = (dt.value, dt_range.map(|[_, hi]| hi));
            super::tune::validate(&cx, t, plant.is_some(), periods)
        })
        .transpose()?;
    let canonical = canonical.map_err(|e| Error::Numeric {
        origin: origin.to_string(),
        what: format!("cannot write the spec in canonical form: {e}"),
    })?;
    let spec = Spec {
        origin: origin.to_string(),
        canonical,
        name: raw.name,
        p,
        m,
        dt,
        observer,
        controller,
        plant,
        sweep,
        tune,
        dt_range,
        reference,
    };
    // Placed gains must stay in range: absurd poles overflow the coefficients.
    crate::place::observer_gains(&spec)?;
    crate::place::surface_gains(&spec)?;
    Ok(spec)
}
