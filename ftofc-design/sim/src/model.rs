//! The plant registry: [`build`] maps the spec's [`PlantModel`] to a plant file's constructor,
//! and [`Model`] is what a scenario holds (any [`Plant`], behind `Arc<dyn Model>`).
//!
//! Adding a plant model is one file in `plants/` (its struct, `from_spec`, the [`Plant`] impl)
//! plus one arm in [`build`]; see CONTRIBUTING.md, "Adding a plant".

use crate::generated::simulate_generated;
use crate::plants::{Chain, Example3, Manipulator, Plant, PlantContext};
use crate::{DisturbanceSpec, ReferenceSignal, SimConfig, SimError, SimResult};
use ftofc_design_core::spec::PlantModel;
use ftofc_runtime::{Design, DesignError};
use std::any::Any;
use std::fmt::Debug;
use std::sync::Arc;

/// A plant chosen at run time (from a spec), as a trait object: every [`Plant`] that is
/// `Debug + Send + Sync + 'static` is one (blanket impl), nothing to implement.
///
/// ```
/// use ftofc_sim::{Chain, Model, Plant};
/// let m: std::sync::Arc<dyn Model> = std::sync::Arc::new(Chain::new(3, 1.0).unwrap());
/// assert_eq!(m.state_dim(), 3);
/// assert_eq!(m.as_any().downcast_ref::<Chain>().unwrap().true_gain(), 1.0);
/// ```
pub trait Model: Plant + Debug + Send + Sync {
    /// The concrete plant, for a downcast.
    fn as_any(&self) -> &dyn Any;

    /// [`simulate_generated`] with this plant's concrete type (the harness loop is compiled for
    /// it, without a per-sample dispatch).
    ///
    /// # Errors
    /// The outer error is the generated constructor's, the inner one the harness's.
    fn simulate_generated(
        &self,
        design: &Design,
        disturbance: &DisturbanceSpec,
        x0: &[f64],
        config: &SimConfig,
    ) -> Result<Result<SimResult, SimError>, DesignError>;
}

impl<P: Plant + Debug + Send + Sync + 'static> Model for P {
    fn as_any(&self) -> &dyn Any {
        self
    }

    fn simulate_generated(
        &self,
        design: &Design,
        disturbance: &DisturbanceSpec,
        x0: &[f64],
        config: &SimConfig,
    ) -> Result<Result<SimResult, SimError>, DesignError> {
        simulate_generated(design, self, disturbance, x0, config)
    }
}

/// The plant of the spec's `model`: the one registration of every plant file.
///
/// # Errors
/// What the plant's constructor rejects (a field named in the error).
pub fn build(model: PlantModel, cx: &PlantContext<'_>) -> Result<Arc<dyn Model>, SimError> {
    Ok(match model {
        PlantModel::Chain => Arc::new(Chain::from_spec(cx)?),
        PlantModel::Manipulator => Arc::new(Manipulator::from_spec(cx)?),
        PlantModel::Example3 => Arc::new(Example3::from_spec(cx)?),
    })
}

/// The reference the harness supplies with a model's scenario: Example 2's `y_r = cos t` for
/// the manipulator, none (regulation to zero) for the others.
pub fn reference_of(model: PlantModel) -> Option<ReferenceSignal> {
    match model {
        PlantModel::Manipulator => Some(ReferenceSignal::Cos),
        PlantModel::Chain | PlantModel::Example3 => None,
    }
}
