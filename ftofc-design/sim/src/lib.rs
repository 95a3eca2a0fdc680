//! Simulation library of ftofc: plants, disturbances, measurement noise, integrators, metrics,
//! the closed-loop harness and baseline controllers; the macro-generated observer/controller
//! for every `p` ([`generated`]), scenarios built from a spec ([`scenario`]), the Monte Carlo
//! sweep engine ([`sweep`]) and the reproduction of the paper's examples ([`reproduce`]).
//!
//! The vocabulary (plant models, disturbances, noise, integrators) is the design core's spec
//! types ([`PlantModel`], [`DisturbanceSpec`], [`NoiseSpec`], [`Integrator`]), re-exported
//! here; this crate adds their behaviour ([`Signal`], [`BandLimitedWhite`], [`Integrate`]) and
//! maps each model to its plant ([`build`]). The `ftofc-design` command line is a thin layer
//! over this crate.
//!
//! ```
//! use ftofc_sim::{baseline, simulate, Chain, DisturbanceSpec, SimConfig};
//! // Example 1 plant, Gao's ADRC, 2 s.
//! let plant = Chain::new(2, 1.0).unwrap();
//! let mut ctl = baseline::adrc(2, 20.0, 4.0, 1e-3).unwrap();
//! let cfg = SimConfig { record_every: 100, ..SimConfig::new(1e-3, 2.0) };
//! let r = simulate(&plant, &mut ctl, &DisturbanceSpec::Example1, &[1.0, -1.0], &cfg).unwrap();
//! assert_eq!(r.trajectory.len(), 20);
//! assert!(r.metrics.j_x > 0.0);
//! ```

pub mod band;
pub mod baseline;
mod closed_loop;
mod disturbance;
mod error;
pub mod generated;
mod integrate;
mod jitter;
mod metrics;
mod model;
mod noise;
mod plants;
mod reference;
pub mod reproduce;
pub mod rng;
pub mod scenario;
pub mod shadow;
pub mod shard;
pub mod summary;
pub mod sweep;
mod trajectory;
pub mod tune;
pub mod watch;

pub use closed_loop::{
    divergence_bound, simulate, simulate_observer, OutputFeedback, SimConfig, SimResult,
    StateObserver, MAX_RECORDED_VALUES, MAX_STEPS,
};
pub use disturbance::{DisturbanceSampler, Signal, RESYNC_STEPS};
pub use error::SimError;
pub use ftofc_design_core::spec::{DisturbanceSpec, Integrator, NoiseSpec, PlantModel};
pub use integrate::Integrate;
pub use jitter::PeriodJitter;
pub use metrics::{Metrics, MetricsAccumulator, DEFAULT_TOL};
pub use model::{build, reference_of, Model};
pub use noise::BandLimitedWhite;
pub use plants::{
    Chain, Example3, FixedChain, Manipulator, ManipulatorParams, Plant, PlantContext, MAX_ORDER,
    MAX_STATES,
};
pub use reference::ReferenceSignal;
pub use summary::{render_summary, Summary, SummaryAccumulator};
pub use trajectory::Trajectory;
