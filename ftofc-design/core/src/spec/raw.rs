//! The raw serde mirror of the TOML spec: what the file says, unchecked (unknown keys are
//! refused by serde already). [`super::validate`] turns it into a [`super::Spec`].

use serde::Deserialize;

/// The whole file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSpec {
    pub(super) name: String,
    pub(super) p: i64,
    #[serde(default)]
    pub(super) m: i64,
    pub(super) dt: f64,
    pub(super) observer: RawObserver,
    pub(super) controller: RawController,
    pub(super) plant: Option<RawPlant>,
    pub(super) sweep: Option<RawSweep>,
    pub(super) tune: Option<super::tune::RawTune>,
    pub(super) dt_range: Option<Vec<f64>>,
    pub(super) reference: Option<RawReference>,
}

/// `[reference]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawReference {
    pub(super) rate_bounds: Vec<f64>,
}

/// `[sweep]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSweep {
    pub(super) x0_spread: Option<Vec<f64>>,
    pub(super) gain_range: Option<Vec<f64>>,
    pub(super) dt_jitter: Option<toml::Value>,
}

/// `[observer]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawObserver {
    #[serde(rename = "T")]
    pub(super) t: f64,
    pub(super) w: Option<f64>,
    #[serde(rename = "L")]
    pub(super) l: Option<Vec<f64>>,
    pub(super) poles: Option<Vec<toml::Value>>,
    pub(super) bandwidth: Option<f64>,
    #[serde(rename = "sigma_S")]
    pub(super) sigma_s: Option<f64>,
    pub(super) profile: Option<String>,
}

/// `[controller]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawController {
    #[serde(rename = "T")]
    pub(super) t: f64,
    pub(super) w: Option<f64>,
    pub(super) a: Option<Vec<f64>>,
    pub(super) poles: Option<Vec<toml::Value>>,
    pub(super) bandwidth: Option<f64>,
    pub(super) k2: f64,
    pub(super) theta: f64,
    pub(super) phi: Option<f64>,
    pub(super) b0: Option<f64>,
    pub(super) u_min: Option<f64>,
    pub(super) u_max: Option<f64>,
    pub(super) du_max: Option<f64>,
    pub(super) profile: Option<String>,
}

/// `[plant]`; `disturbance` and `noise` stay TOML values (a name or a table).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPlant {
    pub(super) model: String,
    pub(super) x0: Vec<f64>,
    pub(super) t_final: f64,
    pub(super) disturbance: Option<toml::Value>,
    pub(super) noise: Option<toml::Value>,
    pub(super) integrator: Option<String>,
    pub(super) b0: Option<f64>,
    pub(super) seed: Option<i64>,
    pub(super) observer_start: Option<String>,
}
