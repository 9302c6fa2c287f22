//! What `glidefish simulate` reports about a run: how it ended, the integrator's counters,
//! the final sample and the long-time motion.

use super::domain::Excursion;
use super::motion::{long_time_motion, ClassifyOptions, LongTimeMotion};
use super::record::SampleRecord;
use super::{ControlSchedule, StopReason, Trajectory};
use crate::dynamics::Model;
use crate::sim::dopri::DopriStats;

/// Summary of one simulation.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RunSummary {
    pub vehicle: String,
    /// Simulated time (s).
    pub simulated_s: f64,
    pub stop: StopReason,
    pub stats: DopriStats,
    /// The last sample, in the columns of the trajectory CSV.
    #[cfg_attr(feature = "serde", serde(rename = "final"))]
    pub last: SampleRecord,
    /// The long-time motion ([`crate::sim::motion`]).
    pub motion: LongTimeMotion,
    /// Where the run left the hydrodynamic model's domain ([`crate::sim::domain`]); set by
    /// the caller that watched the samples, empty otherwise (and then not serialised).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Vec::is_empty"))]
    pub domain_excursions: Vec<Excursion>,
}

impl RunSummary {
    /// Summarise `traj` of `vehicle`, simulated with `model` under `schedule`; the motion is
    /// classified with `opts` when the controls are constant.
    pub fn new(vehicle: &str, model: &Model, traj: &Trajectory, schedule: &ControlSchedule, opts: &ClassifyOptions) -> Self {
        let last = traj.samples.last().expect("a trajectory has at least its initial sample");
        RunSummary {
            vehicle: vehicle.to_string(),
            simulated_s: last.t,
            stop: traj.stop,
            stats: traj.stats,
            last: SampleRecord::new(last),
            motion: long_time_motion(model, traj, schedule, opts),
            domain_excursions: Vec::new(),
        }
    }
}
