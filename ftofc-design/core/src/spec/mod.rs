//! The TOML spec format: parsing (serde, unknown keys rejected) and validation into a typed
//! [`Spec`] whose every number carries its exact rational value.
//!
//! Each rule broken gives an [`Error::Invalid`] that names the field (`observer.poles[1]`) and
//! the rule. Stability of gains given as coefficients is not a parse rule: it is a check, so a
//! user can still see the report of an unstable gain set.

use crate::error::{Error, Result};
use crate::rational::{from_decimal_f64, Q};
use serde::Deserialize;
use std::path::Path;

/// Largest accepted magnitude of a pole or bandwidth (rad/s).
pub const MAX_POLE: f64 = 1e6;
/// Largest accepted magnitude of a gain coefficient (`L_i`, `a_i`, `k2`, `theta`, ...).
pub const MAX_GAIN: f64 = 1e12;
/// Largest accepted time constant `T` (s).
pub const MAX_TIME: f64 = 1e6;
/// Largest accepted `m`.
pub const MAX_M: i64 = 32;
/// Smallest accepted positive boundary layer `phi` (units of `sigma`): the law computes
/// `1/phi`, which this keeps `<= 1e12` (the range of every other gain, [`MAX_GAIN`]) and so
/// finite in `f32` and `f64` with room. `phi = 0` (`sgn`) is accepted too.
pub const MIN_PHI: f64 = 1e-12;
/// Largest number of simulation steps `round(t_final / dt)` (the simulator's limit, `2^32`).
pub const MAX_STEPS: f64 = 4_294_967_296.0;

/// A number from the spec: its `f64` value and the exact rational of its decimal.
#[derive(Clone, Debug, PartialEq)]
pub struct Num {
    /// Value as read.
    pub value: f64,
    /// Exact rational value (the shortest decimal that round-trips to `value`).
    pub exact: Q,
}

impl Num {
    fn new(value: f64) -> Option<Num> {
        Some(Num {
            value,
            exact: from_decimal_f64(value)?,
        })
    }
}

/// One pole: a real pole, or a complex entry standing for a conjugate pair.
#[derive(Clone, Debug, PartialEq)]
pub enum Pole {
    /// A real pole (counts once).
    Real(Num),
    /// `re +- i im` (counts twice).
    Pair {
        /// Real part.
        re: Num,
        /// Imaginary part (non-zero; its sign is irrelevant).
        im: Num,
    },
}

/// How a gain vector is given.
#[derive(Clone, Debug, PartialEq)]
pub enum GainSource {
    /// The coefficients themselves (`L` or `a`).
    Coefficients(Vec<Num>),
    /// Poles to place.
    Poles(Vec<Pole>),
    /// All poles at `-bandwidth`.
    Bandwidth(Num),
}

/// `[observer]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ObserverSpec {
    /// `T_o` (s).
    pub t: Num,
    /// Saturation weight `w_o`.
    pub w: Num,
    /// `L` source.
    pub gains: GainSource,
    /// Optional bound on `|S| = |Delta'|`, for the theta certificate.
    pub sigma_s: Option<Num>,
}

/// `[controller]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerSpec {
    /// `T_c` (s).
    pub t: Num,
    /// Saturation weight `w_c`.
    pub w: Num,
    /// `a` source (`p - 1` values).
    pub gains: GainSource,
    /// Linear gain `k2 >= 0`.
    pub k2: Num,
    /// Switching gain `theta >= 0`.
    pub theta: Num,
    /// Boundary layer `phi >= 0` (0 means `sgn`).
    pub phi: Num,
    /// Nominal input gain `b0 != 0` (default 1).
    pub b0: Num,
    /// Optional lower output limit.
    pub u_min: Option<f64>,
    /// Optional upper output limit.
    pub u_max: Option<f64>,
}

/// Plant models known to the simulator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlantModel {
    /// `x_p' = b0 u + d(t)`, chain of `p` integrators.
    Chain,
    /// Example 2's one-link manipulator (p = 2).
    Manipulator,
    /// Example 3 (p = 1, internal dynamics, 3 states).
    Example3,
}

impl PlantModel {
    /// Number of plant states for relative degree `p`.
    pub fn state_dim(self, p: usize) -> usize {
        match self {
            PlantModel::Chain => p,
            PlantModel::Manipulator => 2,
            PlantModel::Example3 => 3,
        }
    }

    /// Name as written in the spec.
    pub fn name(self) -> &'static str {
        match self {
            PlantModel::Chain => "chain",
            PlantModel::Manipulator => "manipulator",
            PlantModel::Example3 => "example3",
        }
    }
}

/// External disturbance `d(t)`.
#[derive(Clone, Debug, PartialEq)]
pub enum DisturbanceSpec {
    /// `d = 0`.
    None,
    /// `(sin t + cos t)/2`.
    Example1,
    /// `sin(0.8 pi t)`.
    Example3,
    /// `amplitude sin(frequency t + phase)`, frequency in rad/s.
    Sine {
        /// Amplitude.
        amplitude: f64,
        /// Angular frequency (rad/s).
        frequency: f64,
        /// Phase (rad).
        phase: f64,
    },
}

/// Measurement noise on `y`.
#[derive(Clone, Debug, PartialEq)]
pub struct NoiseSpec {
    /// Noise power (PSD height), variance of the held samples is `power / sample_time`.
    pub power: f64,
    /// Hold time of each sample (s).
    pub sample_time: f64,
    /// Seed.
    pub seed: u64,
}

/// Plant integration method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Integrator {
    /// Explicit Euler, sample-k right-hand sides (SPEC convention).
    Euler,
    /// Classical Runge-Kutta 4 for the plant (controller still sampled at `dt`).
    Rk4,
}

/// `[plant]`: what the simulator runs the loop against.
#[derive(Clone, Debug, PartialEq)]
pub struct PlantSpec {
    /// Model.
    pub model: PlantModel,
    /// Initial plant state.
    pub x0: Vec<f64>,
    /// Simulation end time (s).
    pub t_final: f64,
    /// Disturbance.
    pub disturbance: DisturbanceSpec,
    /// Optional measurement noise.
    pub noise: Option<NoiseSpec>,
    /// Integration method.
    pub integrator: Integrator,
    /// True plant input gain (default: the controller's `b0`).
    pub b0: Option<f64>,
    /// Seed of the model-uncertainty draw (manipulator).
    pub seed: u64,
}

/// A validated spec.
#[derive(Clone, Debug, PartialEq)]
pub struct Spec {
    /// Where it came from (file name or `<string>`), used in messages.
    pub origin: String,
    /// Name.
    pub name: String,
    /// Relative degree, 1..=8.
    pub p: usize,
    /// Observer exponent offset, `mu_o = mu_1^(p+m+1)`.
    pub m: usize,
    /// Sample step (s).
    pub dt: Num,
    /// Observer.
    pub observer: ObserverSpec,
    /// Controller.
    pub controller: ControllerSpec,
    /// Optional plant for simulation.
    pub plant: Option<PlantSpec>,
    /// Optional Monte Carlo ranges for `ftofc-design sweep` (requires `[plant]`).
    pub sweep: Option<SweepSpec>,
}

/// `[sweep]`: what `ftofc-design sweep` randomises around the `[plant]` table, each run drawn
/// from its own seed. Noise (if `plant.noise` is set) always gets a fresh seed per run.
///
/// ```toml
/// [sweep]
/// x0_spread = [0.5, 0.5]   # x0[i] uniform in [x0[i] - s[i], x0[i] + s[i]]
/// gain_range = [0.8, 1.2]  # chain: true input gain b = plant.b0 * U(lo, hi);
///                          # manipulator: uncertainty factor r ~ U(lo, hi), within [0, 1]
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSpec {
    /// Half-widths of the uniform initial-state ranges (one per plant state; default zeros).
    pub x0_spread: Vec<f64>,
    /// Range of the model-uncertainty draw (see the type doc), if any.
    pub gain_range: Option<(f64, f64)>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpec {
    name: String,
    p: i64,
    #[serde(default)]
    m: i64,
    dt: f64,
    observer: RawObserver,
    controller: RawController,
    plant: Option<RawPlant>,
    sweep: Option<RawSweep>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    x0_spread: Option<Vec<f64>>,
    gain_range: Option<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObserver {
    #[serde(rename = "T")]
    t: f64,
    w: Option<f64>,
    #[serde(rename = "L")]
    l: Option<Vec<f64>>,
    poles: Option<Vec<toml::Value>>,
    bandwidth: Option<f64>,
    #[serde(rename = "sigma_S")]
    sigma_s: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawController {
    #[serde(rename = "T")]
    t: f64,
    w: Option<f64>,
    a: Option<Vec<f64>>,
    poles: Option<Vec<toml::Value>>,
    bandwidth: Option<f64>,
    k2: f64,
    theta: f64,
    phi: Option<f64>,
    b0: Option<f64>,
    u_min: Option<f64>,
    u_max: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPlant {
    model: String,
    x0: Vec<f64>,
    t_final: f64,
    disturbance: Option<toml::Value>,
    noise: Option<toml::Value>,
    integrator: Option<String>,
    b0: Option<f64>,
    seed: Option<i64>,
}

/// Validation context: the origin for messages.
struct Ctx<'a> {
    origin: &'a str,
}

impl Ctx<'_> {
    fn err<T>(&self, field: impl Into<String>, rule: impl Into<String>) -> Result<T> {
        Err(Error::Invalid {
            origin: self.origin.to_string(),
            field: field.into(),
            rule: rule.into(),
        })
    }

    fn finite(&self, field: &str, v: f64) -> Result<Num> {
        match Num::new(v) {
            Some(n) => Ok(n),
            None => self.err(field, format!("must be a finite number, got {v}")),
        }
    }

    fn positive(&self, field: &str, v: f64, max: f64) -> Result<Num> {
        let n = self.finite(field, v)?;
        if v <= 0.0 {
            return self.err(field, format!("must be > 0, got {v}"));
        }
        if v > max {
            return self.err(field, format!("must be <= {max:e}, got {v:e}"));
        }
        Ok(n)
    }

    fn non_negative(&self, field: &str, v: f64, max: f64) -> Result<Num> {
        let n = self.finite(field, v)?;
        if v < 0.0 {
            return self.err(field, format!("must be >= 0, got {v}"));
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

    fn poles(&self, table: &str, raw: &[toml::Value]) -> Result<Vec<Pole>> {
        let mut poles = Vec::with_capacity(raw.len());
        for (i, v) in raw.iter().enumerate() {
            let field = format!("{table}.poles[{i}]");
            let pole = match v {
                toml::Value::Table(t) => {
                    for key in t.keys() {
                        if key != "re" && key != "im" {
                            return self.err(
                                &field,
                                format!(
                                    "unknown key `{key}`; a complex pole is {{ re = .., im = .. }}"
                                ),
                            );
                        }
                    }
                    let get = |k: &str| -> Result<f64> {
                        match t.get(k) {
                            Some(x) => self.number(&format!("{field}.{k}"), x),
                            None => self.err(
                                &field,
                                format!("missing `{k}`; a complex pole is {{ re = .., im = .. }}"),
                            ),
                        }
                    };
                    let re = self.bounded(&format!("{field}.re"), get("re")?, MAX_POLE)?;
                    let im = self.bounded(&format!("{field}.im"), get("im")?, MAX_POLE)?;
                    if im.value == 0.0 {
                        return self.err(
                            format!("{field}.im"),
                            "must be non-zero; write a real pole as a plain number",
                        );
                    }
                    Pole::Pair { re, im }
                }
                other => Pole::Real(self.bounded(&field, self.number(&field, other)?, MAX_POLE)?),
            };
            let re = match &pole {
                Pole::Real(r) => r.value,
                Pole::Pair { re, .. } => re.value,
            };
            if re >= 0.0 {
                return self.err(&field, format!("real part {re} must be < 0 (a pole in the closed right half-plane is not stable)"));
            }
            if let Pole::Pair { re, im } = &pole {
                let conj_listed = poles.iter().any(|q: &Pole| {
                    matches!(q, Pole::Pair { re: r2, im: i2 } if r2.exact == re.exact && i2.exact == -im.exact.clone())
                });
                if conj_listed {
                    return self.err(&field, format!(
                        "{} {:+}i is the conjugate of an earlier entry: a complex entry already stands for its conjugate pair, list it once",
                        re.value, im.value
                    ));
                }
            }
            poles.push(pole);
        }
        Ok(poles)
    }

    /// Exactly one of coefficients / poles / bandwidth, with the expected count.
    #[allow(clippy::too_many_arguments)]
    fn gain_source(
        &self,
        table: &str,
        coeff_name: &str,
        count: usize,
        coeffs: Option<Vec<f64>>,
        poles: Option<Vec<toml::Value>>,
        bandwidth: Option<f64>,
    ) -> Result<GainSource> {
        let given: Vec<&str> = [
            coeffs.as_ref().map(|_| coeff_name),
            poles.as_ref().map(|_| "poles"),
            bandwidth.as_ref().map(|_| "bandwidth"),
        ]
        .into_iter()
        .flatten()
        .collect();
        if given.len() > 1 {
            return self.err(
                table,
                format!(
                    "give exactly one of `{coeff_name}`, `poles`, `bandwidth`; got {}",
                    given.join(" and ")
                ),
            );
        }
        if let Some(c) = coeffs {
            if c.len() != count {
                return self.err(
                    format!("{table}.{coeff_name}"),
                    format!(
                        "needs {count} values for p = {}, got {}",
                        self.p_of(table, count),
                        c.len()
                    ),
                );
            }
            let nums = c
                .iter()
                .enumerate()
                .map(|(i, &v)| self.bounded(&format!("{table}.{coeff_name}[{i}]"), v, MAX_GAIN))
                .collect::<Result<Vec<_>>>()?;
            return Ok(GainSource::Coefficients(nums));
        }
        if let Some(raw) = poles {
            let poles = self.poles(table, &raw)?;
            let n: usize = poles
                .iter()
                .map(|p| if matches!(p, Pole::Real(_)) { 1 } else { 2 })
                .sum();
            if n != count {
                return self.err(
                    format!("{table}.poles"),
                    format!(
                        "needs {count} poles for p = {} (a complex entry counts twice), got {n}",
                        self.p_of(table, count)
                    ),
                );
            }
            return Ok(GainSource::Poles(poles));
        }
        if let Some(bw) = bandwidth {
            return Ok(GainSource::Bandwidth(self.positive(
                &format!("{table}.bandwidth"),
                bw,
                MAX_POLE,
            )?));
        }
        if count == 0 {
            return Ok(GainSource::Coefficients(Vec::new()));
        }
        self.err(
            table,
            format!("one of `{coeff_name}` ({count} values), `poles` or `bandwidth` is required"),
        )
    }

    fn p_of(&self, table: &str, count: usize) -> usize {
        if table == "observer" {
            count - 1
        } else {
            count + 1
        }
    }
}

/// Parses and validates a spec from TOML text. `origin` names it in messages.
///
/// A type error or a missing or unknown key names the dotted field it is in (`observer.T:
/// invalid type: string "five", expected f64`), followed by the parser's line excerpt.
pub fn parse_spec(text: &str, origin: &str) -> Result<Spec> {
    let raw: RawSpec = deserialize(text).map_err(|(field, e)| {
        let full = e.to_string();
        let message = match field {
            // A missing field of the top level, or a syntax error: no field to name.
            None => full.trim_end().replace('\n', "\n  "),
            Some(field) => {
                // The excerpt ("TOML parse error at line .., column ..", the line, a caret)
                // without the message it ends with, which now leads, after the field.
                let excerpt = full.trim_end();
                let excerpt = excerpt
                    .strip_suffix(e.message().trim_end())
                    .unwrap_or(excerpt)
                    .trim_end();
                if excerpt.is_empty() {
                    format!("{field}: {}", e.message().trim_end())
                } else {
                    format!(
                        "{field}: {}\n  {}",
                        e.message().trim_end(),
                        excerpt.replace('\n', "\n  ")
                    )
                }
            }
        };
        Error::Parse {
            origin: origin.to_string(),
            message,
        }
    })?;
    validate(raw, origin)
}

/// Deserializes `text`, returning on error the dotted path of the field where it happened
/// (`None` at the top level) with the parser's error.
fn deserialize<T: serde::de::DeserializeOwned>(
    text: &str,
) -> std::result::Result<T, (Option<String>, toml::de::Error)> {
    let de = toml::Deserializer::new(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = dotted(e.path());
        (path, e.into_inner())
    })
}

/// `observer.poles[1].re` for a serde path; `None` for the empty (top-level) path.
fn dotted(path: &serde_path_to_error::Path) -> Option<String> {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for seg in path.iter() {
        match seg {
            Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            Segment::Map { key } | Segment::Enum { variant: key } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(key);
            }
            Segment::Unknown => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push('?');
            }
        }
    }
    (!out.is_empty()).then_some(out)
}

/// Reads, parses and validates a spec file.
pub fn load_spec(path: &Path) -> Result<Spec> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_spec(&text, &path.display().to_string())
}

fn validate(raw: RawSpec, origin: &str) -> Result<Spec> {
    let cx = Ctx { origin };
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
    let o = raw.observer;
    let t_o = cx.positive("observer.T", o.t, MAX_TIME)?;
    let w_o = cx.positive("observer.w", o.w.unwrap_or(1.0), 1e6)?;
    let obs_gains = cx.gain_source("observer", "L", p + 1, o.l, o.poles, o.bandwidth)?;
    let sigma_s = o
        .sigma_s
        .map(|v| cx.non_negative("observer.sigma_S", v, MAX_GAIN))
        .transpose()?;
    let c = raw.controller;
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
    let dt = cx.positive("dt", raw.dt, MAX_TIME)?;
    let shortest = t_o.value.min(t_c.value);
    if dt.value > shortest {
        return cx.err("dt", format!("must be <= min(observer.T, controller.T) = {shortest} so the gain schedule is sampled, got {}", dt.value));
    }
    let plant = raw
        .plant
        .map(|pl| validate_plant(&cx, pl, p, dt.value))
        .transpose()?;
    let sweep = match raw.sweep {
        None => None,
        Some(sw) => match &plant {
            None => return cx.err("sweep", "needs a [plant] table to randomise around"),
            Some(pl) => Some(validate_sweep(&cx, sw, pl)?),
        },
    };
    let spec = Spec {
        origin: origin.to_string(),
        name: raw.name,
        p,
        m,
        dt,
        observer: ObserverSpec {
            t: t_o,
            w: w_o,
            gains: obs_gains,
            sigma_s,
        },
        controller: ControllerSpec {
            t: t_c,
            w: w_c,
            gains: ctl_gains,
            k2,
            theta,
            phi,
            b0,
            u_min: c.u_min,
            u_max: c.u_max,
        },
        plant,
        sweep,
    };
    // Placed gains must stay in range: absurd poles overflow the coefficients.
    crate::place::observer_gains(&spec)?;
    crate::place::surface_gains(&spec)?;
    Ok(spec)
}

fn validate_plant(cx: &Ctx, pl: RawPlant, p: usize, dt: f64) -> Result<PlantSpec> {
    let model = match pl.model.as_str() {
        "chain" => PlantModel::Chain,
        "manipulator" => PlantModel::Manipulator,
        "example3" => PlantModel::Example3,
        other => {
            return cx.err(
                "plant.model",
                format!("unknown model `{other}`; known: chain, manipulator, example3"),
            )
        }
    };
    let needs_p = match model {
        PlantModel::Chain => None,
        PlantModel::Manipulator => Some(2),
        PlantModel::Example3 => Some(1),
    };
    if let Some(np) = needs_p {
        if np != p {
            return cx.err(
                "plant.model",
                format!("`{}` has relative degree {np}, but p = {p}", model.name()),
            );
        }
    }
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
    let disturbance = match &pl.disturbance {
        None => DisturbanceSpec::None,
        Some(toml::Value::String(s)) => match s.as_str() {
            "none" => DisturbanceSpec::None,
            "example1" => DisturbanceSpec::Example1,
            "example3" => DisturbanceSpec::Example3,
            other => {
                return cx.err("plant.disturbance", format!(
                    "unknown disturbance `{other}`; known: none, example1, example3, or {{ kind = \"sine\", amplitude, frequency, phase }}"
                ))
            }
        },
        Some(toml::Value::Table(t)) => {
            let kind = match t.get("kind") {
                None => return cx.err("plant.disturbance.kind", "is required in a table disturbance; known kinds: sine ({ kind = \"sine\", amplitude, frequency, phase })"),
                Some(toml::Value::String(k)) => k.as_str(),
                Some(other) => return cx.err("plant.disturbance.kind", format!("must be a string, got {}; known kinds: sine", other.type_str())),
            };
            if kind != "sine" {
                return cx.err("plant.disturbance.kind", format!("unknown kind `{kind}`; a table disturbance is {{ kind = \"sine\", amplitude, frequency, phase }}"));
            }
            for key in t.keys() {
                if !["kind", "amplitude", "frequency", "phase"].contains(&key.as_str()) {
                    return cx.err("plant.disturbance", format!("unknown key `{key}` for kind = \"sine\""));
                }
            }
            let get = |k: &str, default: Option<f64>| -> Result<f64> {
                match (t.get(k), default) {
                    (Some(v), _) => cx.number(&format!("plant.disturbance.{k}"), v),
                    (None, Some(d)) => Ok(d),
                    (None, None) => cx.err(format!("plant.disturbance.{k}"), "is required for kind = \"sine\""),
                }
            };
            let amplitude = cx.bounded("plant.disturbance.amplitude", get("amplitude", None)?, MAX_GAIN)?.value;
            let frequency = cx.non_negative("plant.disturbance.frequency", get("frequency", None)?, MAX_POLE)?.value;
            let phase = cx.bounded("plant.disturbance.phase", get("phase", Some(0.0))?, 1e6)?.value;
            DisturbanceSpec::Sine { amplitude, frequency, phase }
        }
        Some(other) => return cx.err("plant.disturbance", format!("must be a name or a table, got {}", other.type_str())),
    };
    let noise = match &pl.noise {
        None => None,
        Some(toml::Value::Table(t)) => {
            let kind = match t.get("kind") {
                None => return cx.err("plant.noise.kind", "is required in a noise table; known kinds: band_limited_white"),
                Some(toml::Value::String(k)) => k.as_str(),
                Some(other) => return cx.err("plant.noise.kind", format!("must be a string, got {}; known kinds: band_limited_white", other.type_str())),
            };
            if kind != "band_limited_white" {
                return cx.err("plant.noise.kind", format!("unknown kind `{kind}`; known: band_limited_white"));
            }
            for key in t.keys() {
                if !["kind", "power", "sample_time", "seed"].contains(&key.as_str()) {
                    return cx.err("plant.noise", format!("unknown key `{key}` for kind = \"band_limited_white\""));
                }
            }
            let num = |k: &str| -> Result<f64> {
                match t.get(k) {
                    Some(v) => cx.number(&format!("plant.noise.{k}"), v),
                    None => cx.err(format!("plant.noise.{k}"), "is required for kind = \"band_limited_white\""),
                }
            };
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
    };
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
    })
}

fn validate_sweep(cx: &Ctx, sw: RawSweep, plant: &PlantSpec) -> Result<SweepSpec> {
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
    Ok(SweepSpec {
        x0_spread,
        gain_range,
    })
}
