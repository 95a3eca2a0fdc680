//! `[plant]`: the model and its state, the run length, the disturbance, the measurement noise,
//! the integrator, the true input gain and the uncertainty seed.

use super::Ctx;
use crate::error::Result;
use crate::spec::raw::RawPlant;
use crate::spec::types::{
    DisturbanceSpec, Integrator, NoiseSpec, PlantModel, PlantSpec, MAX_GAIN, MAX_POLE, MAX_STEPS,
    MAX_TIME,
};

/// Validates `[plant]` for relative degree `p` and sample step `dt`.
pub(super) fn validate(cx: &Ctx, pl: RawPlant, p: usize, dt: f64) -> Result<PlantSpec> {
    let model = model(cx, &pl.model, p)?;
    let dim = model.state_dim(p);
    if pl.x0.len() != dim {
        return cx.err(
            "plant.x0",
            format!(
                "`{}` with p = {p} has {dim} states, got {} values",
                model.name(),
                pl.x0.len()
            ),
        );
    }
    for (i, &v) in pl.x0.iter().enumerate() {
        cx.bounded(&format!("plant.x0[{i}]"), v, MAX_GAIN)?;
    }
    cx.positive("plant.t_final", pl.t_final, MAX_TIME)?;
    let steps = (pl.t_final / dt).round();
    if !(1.0..=MAX_STEPS).contains(&steps) {
        return cx.err(
            "plant.t_final",
            format!(
                "t_final / dt must round to a step count in 1..=2^32 (t_final >= dt/2), got t_final = {:e} with dt = {dt:e} ({:e} steps)",
                pl.t_final,
                pl.t_final / dt
            ),
        );
    }
    let disturbance = disturbance(cx, &pl.disturbance)?;
    let noise = noise(cx, &pl.noise, dt)?;
    let integrator = match pl.integrator.as_deref() {
        None | Some("euler") => Integrator::Euler,
        Some("rk4") => Integrator::Rk4,
        Some(other) => {
            return cx.err(
                "plant.integrator",
                format!("unknown integrator `{other}`; known: euler, rk4"),
            )
        }
    };
    let b0 = match pl.b0 {
        None => None,
        Some(v) => {
            let b = cx.bounded("plant.b0", v, MAX_GAIN)?.value;
            if b == 0.0 {
                return cx.err(
                    "plant.b0",
                    "the true input gain must be non-zero (finite, |b0| <= 1e12), got 0",
                );
            }
            Some(b)
        }
    };
    let seed = match pl.seed {
        None => 0,
        Some(s) if s >= 0 => s as u64,
        Some(s) => {
            return cx.err(
                "plant.seed",
                format!("must be a non-negative integer, got {s}"),
            )
        }
    };
    Ok(PlantSpec {
        model,
        x0: pl.x0,
        t_final: pl.t_final,
        disturbance,
        noise,
        integrator,
        b0,
        seed,
        observer_start: super::setpoint::observer_start(cx, pl.observer_start.as_deref())?,
    })
}

/// `plant.model`: a known model whose relative degree (if fixed) is `p`.
fn model(cx: &Ctx, name: &str, p: usize) -> Result<PlantModel> {
    let Some(model) = PlantModel::from_name(name) else {
        let known: Vec<&str> = PlantModel::ALL.iter().map(|m| m.name()).collect();
        return cx.err(
            "plant.model",
            format!("unknown model `{name}`; known: {}", known.join(", ")),
        );
    };
    if let Some(np) = model.relative_degree() {
        if np != p {
            return cx.err(
                "plant.model",
                format!("`{}` has relative degree {np}, but p = {p}", model.name()),
            );
        }
    }
    Ok(model)
}

/// `plant.disturbance`: a name, a `{ kind = .. }` table, or an array of those (their sum).
fn disturbance(cx: &Ctx, d: &Option<toml::Value>) -> Result<DisturbanceSpec> {
    match d {
        None => Ok(DisturbanceSpec::None),
        Some(toml::Value::Array(items)) => {
            let mut parts = Vec::with_capacity(items.len());
            for (i, item) in items.iter().enumerate() {
                let field = format!("plant.disturbance[{i}]");
                if let toml::Value::Array(_) = item {
                    return cx.err(field, "must be a name or a table, not a nested array");
                }
                parts.push(disturbance_term(cx, item, &field)?);
            }
            Ok(DisturbanceSpec::Sum(parts))
        }
        Some(v) => disturbance_term(cx, v, "plant.disturbance"),
    }
}

/// What a table disturbance may be, for messages.
const DISTURBANCE_KINDS: &str = "{ kind = \"sine\", amplitude, frequency, phase }, { kind = \"constant\", value }, { kind = \"step\", value, at }, { kind = \"ramp\", slope, at }";

/// One disturbance at `field`: a name or a `{ kind = .. }` table.
fn disturbance_term(cx: &Ctx, d: &toml::Value, field: &str) -> Result<DisturbanceSpec> {
    let t = match d {
        toml::Value::String(s) => {
            return Ok(match s.as_str() {
                "none" => DisturbanceSpec::None,
                "example1" => DisturbanceSpec::Example1,
                "example3" => DisturbanceSpec::Example3,
                other => {
                    return cx.err(field, format!(
                        "unknown disturbance `{other}`; known: none, example1, example3, or {{ kind = \"sine\", amplitude, frequency, phase }} (or constant, step, ramp; a list is their sum)"
                    ))
                }
            })
        }
        toml::Value::Table(t) => t,
        other => return cx.err(field, format!("must be a name or a table, got {}", other.type_str())),
    };
    let kind = table_kind(cx, t, field, "is required in a table disturbance; known kinds: sine ({ kind = \"sine\", amplitude, frequency, phase }), constant, step, ramp", "sine, constant, step, ramp")?;
    let keys: &[&str] = match kind {
        "sine" => &["kind", "amplitude", "frequency", "phase"],
        "constant" => &["kind", "value"],
        "step" => &["kind", "value", "at"],
        "ramp" => &["kind", "slope", "at"],
        _ => {
            return cx.err(
                format!("{field}.kind"),
                format!("unknown kind `{kind}`; a table disturbance is one of {DISTURBANCE_KINDS}"),
            )
        }
    };
    only_keys(cx, t, field, kind, keys)?;
    let get = |k: &str, default: Option<f64>| table_number(cx, t, field, kind, k, default);
    let gain = |k: &str| -> Result<f64> {
        Ok(cx
            .bounded(&format!("{field}.{k}"), get(k, None)?, MAX_GAIN)?
            .value)
    };
    let at = || -> Result<f64> {
        Ok(cx
            .non_negative(&format!("{field}.at"), get("at", None)?, MAX_TIME)?
            .value)
    };
    Ok(match kind {
        "sine" => {
            let amplitude = gain("amplitude")?;
            let frequency = cx
                .non_negative(
                    &format!("{field}.frequency"),
                    get("frequency", None)?,
                    MAX_POLE,
                )?
                .value;
            let phase = cx
                .bounded(&format!("{field}.phase"), get("phase", Some(0.0))?, 1e6)?
                .value;
            DisturbanceSpec::Sine {
                amplitude,
                frequency,
                phase,
            }
        }
        "constant" => DisturbanceSpec::Constant {
            value: gain("value")?,
        },
        "step" => DisturbanceSpec::Step {
            value: gain("value")?,
            at: at()?,
        },
        _ => DisturbanceSpec::Ramp {
            slope: gain("slope")?,
            at: at()?,
        },
    })
}

/// `plant.noise`: absent, or a `{ kind = "band_limited_white", .. }` table held for at least
/// one step `dt`.
fn noise(cx: &Ctx, n: &Option<toml::Value>, dt: f64) -> Result<Option<NoiseSpec>> {
    Ok(match n {
        None => None,
        Some(toml::Value::Table(t)) => {
            const NOISE: &str = "plant.noise";
            let kind = table_kind(cx, t, NOISE, "is required in a noise table; known kinds: band_limited_white", "band_limited_white")?;
            if kind != "band_limited_white" {
                return cx.err("plant.noise.kind", format!("unknown kind `{kind}`; known: band_limited_white"));
            }
            only_keys(cx, t, NOISE, kind, &["kind", "power", "sample_time", "seed"])?;
            let num = |k: &str| table_number(cx, t, NOISE, kind, k, None);
            let power = cx.non_negative("plant.noise.power", num("power")?, MAX_GAIN)?.value;
            let sample_time = cx.positive("plant.noise.sample_time", num("sample_time")?, MAX_TIME)?.value;
            if sample_time < dt {
                return cx.err("plant.noise.sample_time", format!("must be >= dt = {dt} (each noise sample is held for at least one simulation step), got {sample_time:e}"));
            }
            let seed = match t.get("seed") {
                None => 0,
                Some(toml::Value::Integer(s)) if *s >= 0 => *s as u64,
                Some(_) => return cx.err("plant.noise.seed", "must be a non-negative integer"),
            };
            Some(NoiseSpec { power, sample_time, seed })
        }
        Some(other) => return cx.err("plant.noise", format!("must be a table {{ kind = \"band_limited_white\", power, sample_time, seed }}, got {}", other.type_str())),
    })
}

/// The `kind` entry of the table `t` at `field`: `missing` is the rule when it is absent,
/// `known` lists the kinds when it is not a string.
fn table_kind<'t>(
    cx: &Ctx,
    t: &'t toml::Table,
    field: &str,
    missing: &str,
    known: &str,
) -> Result<&'t str> {
    match t.get("kind") {
        None => cx.err(format!("{field}.kind"), missing),
        Some(toml::Value::String(k)) => Ok(k.as_str()),
        Some(other) => cx.err(
            format!("{field}.kind"),
            format!(
                "must be a string, got {}; known kinds: {known}",
                other.type_str()
            ),
        ),
    }
}

/// Refuses a key of the `kind` table `t` at `field` that is not one of `keys`.
fn only_keys(cx: &Ctx, t: &toml::Table, field: &str, kind: &str, keys: &[&str]) -> Result<()> {
    for key in t.keys() {
        if !keys.contains(&key.as_str()) {
            return cx.err(field, format!("unknown key `{key}` for kind = \"{kind}\""));
        }
    }
    Ok(())
}

/// Entry `k` of the `kind` table `t` at `field` as a number; `default` when it is absent
/// (`None`: the entry is required).
fn table_number(
    cx: &Ctx,
    t: &toml::Table,
    field: &str,
    kind: &str,
    k: &str,
    default: Option<f64>,
) -> Result<f64> {
    match (t.get(k), default) {
        (Some(v), _) => cx.number(&format!("{field}.{k}"), v),
        (None, Some(d)) => Ok(d),
        (None, None) => cx.err(
            format!("{field}.{k}"),
            format!("is required for kind = \"{kind}\""),
        ),
    }
}
