//! Scenarios: a spec's `[plant]` in closed loop with the macro-generated observer/controller,
//! in the harness (`ftofc-design simulate`); the scenario builder `reproduce` and `sweep` share.

use crate::generated::OpenLoop;
use crate::model::{build, Model};
use crate::plants::PlantContext;
use crate::{simulate_observer, BandLimitedWhite, Metrics, SimConfig, SimError, SimResult};
use ftofc_design_core::spec::{DisturbanceSpec, PlantSpec};
use ftofc_design_core::{design, DesignReport, Error, Spec};
use ftofc_runtime::Design;
use std::sync::Arc;

/// What a run may change relative to the spec's `[plant]` (used by `sweep`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overrides {
    /// Initial state instead of `plant.x0`.
    pub x0: Option<Vec<f64>>,
    /// Chain: true input gain `b = b_plant * factor` (`b_plant` = `plant.b0`, default the
    /// controller's `b0`); manipulator: uncertainty factor `r`.
    pub uncertainty: Option<f64>,
    /// Noise seed instead of `plant.noise.seed` (ignored without noise).
    pub noise_seed: Option<u64>,
    /// Per-sample period draw (`[sweep] dt_jitter`), if the periods jitter.
    pub jitter: Option<crate::PeriodJitter>,
}

/// Everything one closed-loop run needs, built from a validated spec.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// The design report of the spec's gains.
    pub report: DesignReport,
    /// The runtime design the generated code runs on.
    pub design: Design,
    /// The plant (of the spec's model, see [`build`]).
    pub plant: Arc<dyn Model>,
    /// External disturbance.
    pub disturbance: DisturbanceSpec,
    /// Initial plant state.
    pub x0: Vec<f64>,
    /// Harness settings (dt from the spec, integrator, noise, tolerance).
    pub config: SimConfig,
}

fn sim_err(origin: &str, e: SimError) -> Error {
    match e {
        SimError::NonFinite { what, t } => Error::Diverged {
            origin: origin.to_string(),
            what: format!("the closed loop diverged: {what} became non-finite at t = {t} s"),
        },
        SimError::Diverged { what, t } => Error::Diverged {
            origin: origin.to_string(),
            what: format!("the closed loop diverged: {what} at t = {t} s"),
        },
        other => Error::Invalid {
            origin: origin.to_string(),
            field: field_of(&other),
            rule: other.to_string(),
        },
    }
}

fn field_of(e: &SimError) -> String {
    match e {
        SimError::Invalid { field, .. }
        | SimError::UnknownName { field, .. }
        | SimError::Length { field, .. } => field.to_string(),
        SimError::TooManyRows { .. } => "every".to_string(),
        SimError::NonFinite { what, .. } => what.to_string(),
        SimError::Diverged { .. } => "plant.x0".to_string(),
    }
}

/// The `[plant]` table, or an error naming it.
pub fn plant_table(spec: &Spec) -> Result<&PlantSpec, Error> {
    spec.plant.as_ref().ok_or_else(|| Error::Invalid {
        origin: spec.origin.clone(),
        field: "plant".into(),
        rule: "simulation needs a [plant] table (model, x0, t_final, and optionally disturbance, noise, integrator)".into(),
    })
}

/// The runtime design of a design report (the JSON contract of docs/DESIGN-JSON.md), accepting
/// reports that failed a check (callers decide whether to run those).
pub fn runtime_design(report: &DesignReport, origin: &str) -> Result<Design, Error> {
    Design::from_json_allow_invalid(&report.to_json()).map_err(|e| Error::Numeric {
        origin: origin.to_string(),
        what: format!("design document refused by the runtime: {e}"),
    })
}

impl Scenario {
    /// Designs `spec` and builds its `[plant]` with `ov` applied.
    pub fn new(spec: &Spec, ov: &Overrides) -> Result<Self, Error> {
        let report = design(spec)?;
        Self::with_report(spec, report, ov)
    }

    /// As [`Scenario::new`] with an already computed design report.
    pub fn with_report(spec: &Spec, report: DesignReport, ov: &Overrides) -> Result<Self, Error> {
        let origin = spec.origin.as_str();
        let pl = plant_table(spec)?;
        let design = runtime_design(&report, origin)?;
        let cx = PlantContext {
            plant: pl,
            p: spec.p,
            b0: spec.controller.b0.value,
            uncertainty: ov.uncertainty,
        };
        let plant = build(pl.model, &cx).map_err(|e| sim_err(origin, e))?;
        let x0 = ov.x0.clone().unwrap_or_else(|| pl.x0.clone());
        let noise = match &pl.noise {
            None => None,
            Some(n) => Some(
                BandLimitedWhite::new(n.power, n.sample_time, ov.noise_seed.unwrap_or(n.seed))
                    .map_err(|e| sim_err(origin, e))?,
            ),
        };
        let c = &report.controller;
        let config = SimConfig {
            integrator: pl.integrator,
            noise,
            limits: (
                c.u_min.unwrap_or(f64::NEG_INFINITY),
                c.u_max.unwrap_or(f64::INFINITY),
            ),
            observer_start: pl.observer_start,
            reference: crate::reference_of(pl.model),
            jitter: ov.jitter,
            ..SimConfig::new(spec.dt.value, pl.t_final)
        };
        Ok(Self {
            report,
            design,
            plant,
            disturbance: pl.disturbance.clone(),
            x0,
            config,
        })
    }

    /// Runs the closed loop with the generated controller (see
    /// [`simulate_generated`](crate::generated::simulate_generated)).
    pub fn run(&self, origin: &str) -> Result<SimResult, Error> {
        self.plant
            .simulate_generated(&self.design, &self.disturbance, &self.x0, &self.config)
            .map_err(|e| Error::Numeric {
                origin: origin.to_string(),
                what: e.to_string(),
            })?
            .map_err(|e| sim_err(origin, e))
    }

    /// Runs the generated observer open loop, the plant driven by the normalised input `v(t)`.
    pub fn run_observer(
        &self,
        origin: &str,
        v: impl FnMut(f64) -> f64,
    ) -> Result<SimResult, Error> {
        let mut obs: OpenLoop =
            OpenLoop::new(&self.design, self.plant.nominal_gain()).map_err(|e| Error::Numeric {
                origin: origin.to_string(),
                what: e.to_string(),
            })?;
        simulate_observer(
            &*self.plant,
            &mut obs,
            &self.disturbance,
            &self.x0,
            v,
            &self.config,
        )
        .map_err(|e| sim_err(origin, e))
    }
}

/// Formats an optional time in seconds.
pub fn fmt_time(t: Option<f64>) -> String {
    match t {
        Some(t) => format!("{t:.4} s"),
        None => "not reached".into(),
    }
}

/// The metrics block `simulate` prints (`J_u` and `peak |u|` are of the normalised control
/// `u = b0 u_plant`, as in the CSV; for `b0 = 1` the applied input).
pub fn render_metrics(m: &Metrics) -> String {
    format!(
        "J_x = {:.6e}   (sum over samples {:.6e})\n\
         J_u = {:.6e}   (sum over samples {:.6e})\n\
         J_e = {:.6e}   (sum over samples {:.6e})\n\
         observer convergence time (|e_i| <= {}, held over the last 10 % of the run): {}\n\
         peak |u| = {:.6e}\n\
         (normalised indices: u is the normalised control b0 * u_plant, the input of xi_p' = u + Delta; the CSV's u too)\n",
        m.j_x,
        m.sum_x,
        m.j_u,
        m.sum_u,
        m.j_e,
        m.sum_e,
        m.tol,
        fmt_time(m.convergence_time),
        m.peak_u
    )
}
