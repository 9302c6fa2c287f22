//! A closed-loop run as a scenario describes it (`glidefish control run SCENARIO.toml`): the
//! vehicle, the initial state, the schedule, the `[controller]`, `[sensors]`, `[current]` and
//! `[disturbance]` tables, flown in [`crate::sim::closed_loop`].

use glidefish_control::{Autopilot, Commands, Readings};

use crate::heading::regime::RegimeSettings;
use crate::heading::run::{fly, plant, HeadingOutcome, HeadingRunError};
use crate::sim::closed_loop::{self, ControllerLaw, ControllerSpec, LoopConfig, LoopRun};
use crate::sim::current::Current;
use crate::sim::disturbance::Disturbance;
use crate::sim::dopri::DopriOptions;
use crate::sim::sensors::{SensorBank, SensorSetup};
use crate::sim::{ControlSchedule, InitialState, StopRules, Trajectory};
use crate::vehicle::Vehicle;

/// Everything a closed-loop run needs (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct ControlRequest {
    pub initial: InitialState,
    /// The open-loop schedule: what the autopilot leaves to it (all of it without one).
    pub schedule: ControlSchedule,
    pub controller: ControllerSpec,
    pub sensors: SensorSetup,
    /// Run length (s).
    pub duration: f64,
    /// Output interval (s); `None`: one sample per controller tick.
    pub sample_interval: Option<f64>,
    pub integrator: DopriOptions,
    pub stop: StopRules,
    pub current: Current,
    pub disturbance: Disturbance,
    /// How a heading run's regime is judged.
    pub regime: RegimeSettings,
}

/// What a closed-loop run produced.
#[derive(Debug, Clone, PartialEq)]
pub enum ControlOutcome {
    /// No autopilot: the schedule through the sampled loop.
    Schedule(LoopRun),
    /// The heading autopilot, with its telemetry and regime report.
    Heading(Box<HeadingOutcome>),
}

impl ControlOutcome {
    pub fn trajectory(&self) -> &Trajectory {
        match self {
            ControlOutcome::Schedule(r) => &r.trajectory,
            ControlOutcome::Heading(h) => &h.trajectory,
        }
    }
}

/// The autopilot that commands nothing: every actuator follows the schedule.
struct ScheduleOnly;

impl Autopilot for ScheduleOnly {
    fn step(&mut self, _t: f64, _r: &Readings) -> Commands {
        Commands::default()
    }
}

/// Fly `req` on `vehicle`.
pub fn run(vehicle: &Vehicle, req: &ControlRequest) -> Result<ControlOutcome, HeadingRunError> {
    let plant = plant(vehicle, req.controller.servo_lag, &req.current, req.disturbance);
    let cfg = LoopConfig {
        duration: req.duration,
        period: req.controller.period,
        sample_interval: req.sample_interval,
        integrator: req.integrator,
        stop: req.stop,
        record_ticks: false,
    };
    match req.controller.law {
        ControllerLaw::None => {
            let mut bank = SensorBank::new(&req.sensors.suite, req.sensors.seed)?;
            Ok(ControlOutcome::Schedule(closed_loop::run(&plant, &req.initial, &req.schedule, &mut ScheduleOnly, &mut bank, &cfg)?))
        }
        ControllerLaw::Heading(settings) => {
            // a scenario shorter than the regime report's window is judged over its whole length
            let regime = RegimeSettings { window: req.regime.window.min(req.duration), ..req.regime };
            let out = fly(&plant, &req.initial, &req.schedule, settings, &req.sensors.suite, req.sensors.seed, &cfg, &regime)?;
            Ok(ControlOutcome::Heading(Box::new(out)))
        }
    }
}

/// The summary of a closed-loop run, as `control run --format json` prints it.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ControlSummary {
    pub vehicle: String,
    /// "heading" or "none".
    pub controller: &'static str,
    #[cfg_attr(feature = "serde", serde(rename = "period_s"))]
    pub period: f64,
    /// Why the run ended.
    pub stop: crate::sim::StopReason,
    /// The last sample.
    #[cfg_attr(feature = "serde", serde(rename = "final"))]
    pub last: crate::sim::record::SampleRecord,
    pub steps_accepted: u64,
    pub steps_rejected: u64,
    pub field_evaluations: u64,
    /// A heading run's regime report.
    pub regime: Option<crate::heading::regime::RegimeReport>,
    /// A heading run's L_g h and L_g L_f h at the glide.
    pub relative_degree: Option<crate::heading::relative_degree::RelativeDegree>,
}

impl ControlSummary {
    pub fn new(vehicle: &str, req: &ControlRequest, out: &ControlOutcome) -> Self {
        let t = out.trajectory();
        let last = crate::sim::record::SampleRecord::new(t.samples.last().expect("a run has at least its initial sample"));
        let (controller, regime, relative_degree) = match out {
            ControlOutcome::Schedule(_) => ("none", None, None),
            ControlOutcome::Heading(h) => ("heading", Some(h.regime), Some(h.relative_degree)),
        };
        ControlSummary {
            vehicle: vehicle.to_string(),
            controller,
            period: req.controller.period,
            stop: t.stop,
            last,
            steps_accepted: t.stats.accepted,
            steps_rejected: t.stats.rejected,
            field_evaluations: t.stats.evaluations,
            regime,
            relative_degree,
        }
    }
}
