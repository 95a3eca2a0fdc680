//! The raw serde mirror of the TOML spec: what the file says, unchecked (unknown keys are
//! refused by serde already). [`super::validate`] turns it into a [`super::Spec`].

use serde::{Deserialize, Serialize};

/// The whole file.
#[derive(Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSpec {
    pub(super) name: String,
    pub(super) p: i64,
    #[serde(default)]
    pub(super) m: i64,
    pub(super) dt: f64,
    pub(super) observer: RawObserver,
    pub(super) controller: RawController,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) plant: Option<RawPlant>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) sweep: Option<RawSweep>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) tune: Option<super::tune::RawTune>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) dt_range: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) reference: Option<RawReference>,
}

/// `[reference]`.
#[derive(Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawReference {
    pub(super) rate_bounds: Vec<f64>,
}

/// `[sweep]`.
#[derive(Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSweep {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) x0_spread: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) gain_range: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) dt_jitter: Option<toml::Value>,
}

/// `[observer]`.
#[derive(Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawObserver {
    #[serde(rename = "T")]
    pub(super) t: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) w: Option<f64>,
    #[serde(rename = "L")]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) l: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) poles: Option<Vec<toml::Value>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) bandwidth: Option<f64>,
    #[serde(rename = "sigma_S")]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) sigma_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) profile: Option<String>,
}

/// `[controller]`.
#[derive(Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawController {
    #[serde(rename = "T")]
    pub(super) t: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) w: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) a: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) poles: Option<Vec<toml::Value>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) bandwidth: Option<f64>,
    pub(super) k2: f64,
    pub(super) theta: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) phi: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) b0: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) u_min: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) u_max: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) du_max: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) profile: Option<String>,
}

/// `[plant]`; `disturbance` and `noise` stay TOML values (a name or a table).
#[derive(Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPlant {
    pub(super) model: String,
    pub(super) x0: Vec<f64>,
    pub(super) t_final: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) disturbance: Option<toml::Value>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) noise: Option<toml::Value>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) integrator: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) b0: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) seed: Option<i64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) observer_start: Option<String>,
}
