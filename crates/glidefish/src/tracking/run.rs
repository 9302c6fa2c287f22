//! One curve-tracking run of §8.4 in the closed-loop simulator: Grace (or any vehicle) from
//! the §8.4 initial state, a reference (κ(t), τ(t), V(t)), one law (2-DOF, feedforward only
//! or PI, [`super::laws`]), the vehicle's actuators (range, lag, rate limit) and instruments.
//!
//! **Initial state (§8.4).** The OCR prints "θ = −72°", v1 = 0.1 m/s, v2 = 0, v3 = 0.04
//! (m/s), ω = 0, "a sagittal-plane glide". The body velocity has α = atan(0.04/0.1) = 21.8°;
//! Grace's steady glides with α near 20° pitch at θ ≈ −0.7° (m0 = 30 g, r_p1 = 1 mm: α = 19.8°,
//! θ = −0.67°), while θ = −72° belongs to α ≈ 0.4° (r_p1 ≈ 2 cm). A glide with v3/v1 = 0.4 is
//! far closer to θ = −7.2° than to −72°: **θ = −7.2° is taken** (the OCR dropped the decimal
//! point), φ = ψ = 0 ([`section_8_4_initial_state`]).
//!
//! **Actuators at t = 0** start at the first tick's command (the feedforward of the reference
//! at t = 0, plus the law's correction), as in the dissertation's simulation where the
//! controls are set at t = 0; after that they follow the vehicle's lags and rate limits.
//!
//! **Instruments** are perfect by default (the dissertation's simulation). Tracking needs
//! the body velocity (V, ż and v1 enter every law): instruments without a velocity log are
//! refused ([`TrackRunError::NoVelocityReading`]).

use crate::dynamics::Model;
use crate::lti::{LtiError, StateSpace};
use crate::sim::closed_loop::{self, LoopConfig};
use crate::sim::sensors::{SensorBank, SensorError, SensorSuite};
use crate::sim::{ControlSchedule, InitialState, SimError, Simulator, Trajectory};
use crate::vehicle::Vehicle;

use super::dc_inverse::DcInverseError;
use super::design::{design, DesignError, DesignOptions};
use super::plant::{spiral_plant, Coordinates, Output, PlantError};
use super::weights::{self, LowPassOptions, WeightError};
use super::discrete::DiscreteController;
use super::feedforward::{self, FeedforwardError, FeedforwardPoint};
use super::laws::{LawState, PiGains, TrackTick, TrackingAutopilot};
use super::metrics::{self, MetricSettings, Metrics};
use super::reference::{Reference, ReferenceError};

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The law of a run.
#[derive(Debug, Clone, PartialEq)]
pub enum Law {
    /// u = u_ff(t).
    Feedforward,
    /// (8.50)–(8.52).
    Pi(PiGains),
    /// u = u_ff(t) + K(y* − y), K continuous (3 in: e = (φ, θ, v1); 3 out: (r_p1, m0, δ)).
    TwoDof(StateSpace),
}

impl Law {
    pub fn name(&self) -> &'static str {
        match self {
            Law::Feedforward => "feedforward",
            Law::Pi(_) => "pi",
            Law::TwoDof(_) => "two-dof",
        }
    }
}

/// Everything a tracking run needs. SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackRequest {
    pub law: Law,
    pub reference: Reference,
    /// Default §8.4 ([`section_8_4_initial_state`]).
    pub initial: InitialState,
    /// Run length (s), default 60 s.
    pub duration: f64,
    /// Controller period (s), default 0.1 s (Grace's, §7.4).
    pub period: f64,
    /// Default perfect; must include a velocity reading.
    pub sensors: SensorSuite,
    pub seed: u64,
    pub metrics: MetricSettings,
}

impl TrackRequest {
    /// §8.4 with `law`: the constant reference [`Reference::section_8_4`], the §8.4 initial
    /// state, 60 s at 10 Hz, perfect instruments.
    pub fn section_8_4(law: Law) -> Self {
        TrackRequest {
            law,
            reference: Reference::section_8_4(),
            initial: section_8_4_initial_state(),
            duration: 60.0,
            period: 0.1,
            sensors: SensorSuite::ideal(),
            seed: 1,
            metrics: MetricSettings::default(),
        }
    }
}

/// §8.4: φ = 0, θ = −7.2° (see the module doc), ψ = 0, v = (0.1, 0, 0.04) m/s, ω = 0.
pub fn section_8_4_initial_state() -> InitialState {
    InitialState { position: [0.0; 3], phi: 0.0, theta: -7.2 * DEG, psi: 0.0, velocity: [0.1, 0.0, 0.04], rate: [0.0; 3] }
}

/// A tracking run's result.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackOutcome {
    /// The trajectory, one sample per controller tick (and the end).
    pub trajectory: Trajectory,
    /// The autopilot's log at every tick: reference and measured κ, τ, V, y*, y, u_ff, u.
    pub ticks: Vec<TrackTick>,
    /// The feedforward plan (one point per tick).
    pub plan: Vec<FeedforwardPoint>,
    pub metrics: Metrics,
}

/// Why a tracking run failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TrackRunError {
    #[error("invalid request: {field} = {value}: {allowed}")]
    InvalidRequest { field: &'static str, value: f64, allowed: &'static str },
    #[error(transparent)]
    Reference(#[from] ReferenceError),
    #[error("the instruments have no velocity reading: tracking needs the body velocity (V, ż, v1)")]
    NoVelocityReading,
    #[error("the 2-DOF controller must have 3 inputs (e = φ, θ, v1) and 3 outputs (r_p1, m0, δ); it has {inputs} and {outputs}")]
    ControllerShape { inputs: usize, outputs: usize },
    #[error("the 2-DOF controller cannot be discretised: {0}")]
    Controller(LtiError),
    #[error(transparent)]
    Feedforward(#[from] FeedforwardError),
    #[error(transparent)]
    Sensors(#[from] SensorError),
    #[error(transparent)]
    Simulation(#[from] SimError),
    #[error("the 2-DOF feedback: {0}")]
    Feedback(#[from] DcInverseError),
    #[error("the H∞ feedback at the reference spiral: {0}")]
    Plant(#[from] PlantError),
    #[error("the H∞ feedback at the reference spiral: {0}")]
    Weights(#[from] WeightError),
    #[error("the H∞ feedback at the reference spiral: {0}")]
    Design(#[from] DesignError),
}

/// The feedback of a 2-DOF run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(rename_all = "kebab-case"))]
pub enum Feedback {
    /// The H∞ design of §8.3.3 with the printed weights, reduced to 7th order.
    HinfPrinted,
    /// The H∞ design with the low-pass error weight, reduced to 7th order.
    HinfLowPass,
    /// The H∞ design with the low-pass error weight, not reduced (11th order: its 7th-order
    /// reduction loses the loop's sensitivity, docs/tracking.md).
    HinfLowPassFull,
    /// (k_p + k_i/s)·G0⁻¹ ([`super::dc_inverse`]).
    DcInverse,
}

impl Feedback {
    pub fn name(self) -> &'static str {
        match self {
            Feedback::HinfPrinted => "hinf-printed",
            Feedback::HinfLowPass => "hinf-low-pass",
            Feedback::HinfLowPassFull => "hinf-low-pass-full",
            Feedback::DcInverse => "dc-inverse",
        }
    }
}

/// The 2-DOF feedback K (inputs e = (φ, θ, v1), outputs (r_p1, m0, δ)) designed at the
/// steady spiral of `reference` at t = 0 (its inverse mapping) on `vehicle`: the H∞ design
/// ([`super::design`], reduced to its default 7th order) with the printed or the low-pass
/// weights, or the DC-inverse PI.
pub fn feedback(vehicle: &Vehicle, reference: &Reference, which: Feedback) -> Result<StateSpace, TrackRunError> {
    if which == Feedback::DcInverse {
        return dc_inverse_feedback(vehicle, reference);
    }
    reference.validate()?;
    let model = Model::new(vehicle);
    let target = reference.at(0.0);
    let inv = crate::equilibrium::spiral::solve_inverse(&model, target.curvature, target.torsion, target.speed, reference.turn, None, &crate::equilibrium::NewtonOptions::default())
        .map_err(|source| TrackRunError::Feedforward(FeedforwardError::NoSpiral { t: 0.0, target, source }))?;
    let plant = spiral_plant(&model, &inv.spiral, &[Output::Phi, Output::Theta, Output::V1], Coordinates::BodyVelocity)?;
    let w = match which {
        Feedback::HinfPrinted => weights::printed(),
        _ => weights::low_pass(&plant, &vehicle.actuators, &LowPassOptions::default())?,
    };
    let d = design(plant, w, &DesignOptions::default())?;
    Ok(if which == Feedback::HinfLowPassFull { d.full.controller } else { d.reduced.controller })
}

/// The DC-inverse feedback ([`super::dc_inverse`], default gains) about the feedforward's
/// spiral of `reference` at t = 0 on `vehicle`.
pub fn dc_inverse_feedback(vehicle: &Vehicle, reference: &Reference) -> Result<StateSpace, TrackRunError> {
    reference.validate()?;
    let model = Model::new(vehicle);
    let plant = Simulator::new(vehicle);
    let plan = feedforward::plan(&model, reference, 1.0, 0, &plant.actuators)?;
    let (kp, ki) = super::dc_inverse::DEFAULT_GAINS;
    Ok(super::dc_inverse::dc_inverse_pi(&model, &plan[0].controls, kp, ki)?)
}

/// Run one tracking experiment on `vehicle`.
pub fn run(vehicle: &Vehicle, req: &TrackRequest) -> Result<TrackOutcome, TrackRunError> {
    let bad = |field, value, allowed| Err(TrackRunError::InvalidRequest { field, value, allowed });
    if !(req.duration > 0.0 && req.duration <= 1e5) {
        return bad("duration", req.duration, "more than 0 and at most 1e5 s");
    }
    if !(req.period > 0.0 && req.period <= 10.0) {
        return bad("period", req.period, "more than 0 and at most 10 s");
    }
    if !(req.duration / req.period <= 1e6) {
        return bad("period", req.period, "at most 1e6 controller ticks per run");
    }
    if !(req.metrics.window > 0.0 && req.metrics.window.is_finite()) {
        return bad("window", req.metrics.window, "positive and finite (s)");
    }
    if !req.metrics.bands.iter().all(|b| *b > 0.0 && b.is_finite()) {
        return bad("band", req.metrics.bands[0].min(req.metrics.bands[1]), "positive and finite");
    }
    req.reference.validate()?;
    if req.sensors.velocity.is_none() {
        return Err(TrackRunError::NoVelocityReading);
    }
    let law = match &req.law {
        Law::Feedforward => LawState::Feedforward,
        Law::Pi(g) => {
            let all = [g.kp_tail, g.ki_tail, g.kp_rp1, g.ki_rp1, g.kp_m0, g.ki_m0];
            if let Some(v) = all.iter().find(|v| !v.is_finite()) {
                return bad("pi_gain", *v, "finite");
            }
            LawState::Pi { gains: *g, integral: [0.0; 3], signs: [0.0; 3] }
        }
        Law::TwoDof(k) => {
            if k.inputs() != 3 || k.outputs() != 3 {
                return Err(TrackRunError::ControllerShape { inputs: k.inputs(), outputs: k.outputs() });
            }
            LawState::TwoDof(DiscreteController::zoh(k, req.period).map_err(TrackRunError::Controller)?)
        }
    };
    let plant = Simulator::new(vehicle);
    let model = Model::new(vehicle);
    let n = (req.duration / req.period).floor() as usize;
    let plan = feedforward::plan(&model, &req.reference, req.period, n, &plant.actuators)?;
    let law = match law {
        LawState::Pi { gains, integral, .. } => {
            // |δ| raises κ, r_p1·turn raises τ, |m0| raises V (docs/tracking.md)
            let m0 = plan[0].controls[1];
            LawState::Pi { gains, integral, signs: [req.reference.turn, m0.signum(), req.reference.turn] }
        }
        other => other,
    };
    let fly = run_with(&plant, req, &plan, law)?;
    Ok(fly)
}

/// Fly `law` on `plant` with a computed feedforward `plan`.
fn run_with(plant: &Simulator, req: &TrackRequest, plan: &[FeedforwardPoint], law: LawState) -> Result<TrackOutcome, TrackRunError> {
    let ranges = feedforward::ranges_in_u_order(&plant.actuators);
    let mut autopilot = TrackingAutopilot::new(plan, req.period, ranges, law);
    // the schedule only places the actuators at t = 0; every tick commands all three
    let first = {
        let mut probe = autopilot.clone();
        let mut instruments = SensorBank::new(&req.sensors, req.seed)?;
        let x = req.initial.to_state();
        let xa: [f64; 13] = x.into();
        closed_loop::Instruments::sample_tick(&mut instruments, 0.0, &xa);
        let r = closed_loop::Instruments::readings(&instruments);
        glidefish_control::Autopilot::step(&mut probe, 0.0, &r);
        probe.log[0].u
    };
    let schedule = ControlSchedule::constant(feedforward::to_controls(&first));
    let mut instruments = SensorBank::new(&req.sensors, req.seed)?;
    let cfg = LoopConfig { duration: req.duration, period: req.period, record_ticks: false, ..Default::default() };
    let run = closed_loop::run(plant, &req.initial, &schedule, &mut autopilot, &mut instruments, &cfg)?;
    let metrics = metrics::measure(&autopilot.log, req.period, &req.metrics, req.reference.variation.as_ref());
    Ok(TrackOutcome { trajectory: run.trajectory, ticks: autopilot.log, plan: plan.to_vec(), metrics })
}
