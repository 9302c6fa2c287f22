//! One heading run of Chapter 7 on the full model: Grace gliding at fixed buoyancy and mass
//! (§7.4: 40 g, 5 mm), the sliding-mode autopilot of `glidefish-control` (7.16)–(7.27) moving
//! the tail at the controller's rate through the servo, from a deviated heading (§7.3:
//! ψ = 30°), with the instruments, current and disturbance of the request; and its regime
//! report ([`super::regime`]).
//!
//! Everything the dissertation does not print is a field of [`HeadingRequest`] with a
//! documented default ([`HeadingRequest::section_7_3`]).

use glidefish_control::heading::{wrap_angle, GainLaw, HeadingAutopilot, HeadingError, HeadingSettings, HeadingTelemetry};
use glidefish_control::{Autopilot, Commands, Readings};

use super::regime::{classify, RegimeError, RegimeReport, RegimeSettings};
use super::relative_degree::{yaw_relative_degree, RelativeDegree};
use crate::dynamics::{derived, Controls, Model};
use crate::equilibrium::glide::{self, Glide};
use crate::equilibrium::{EquilibriumError, NewtonOptions};
use crate::sim::closed_loop::{self, LoopConfig};
use crate::sim::current::Current;
use crate::sim::disturbance::Disturbance;
use crate::sim::sensors::{SensorBank, SensorError, SensorSuite};
use crate::sim::{ControlSchedule, InitialState, SimError, Simulator, Trajectory};
use crate::vehicle::Vehicle;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Everything a heading run needs. SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadingRequest {
    /// The autopilot: gains, ε, tail limit, sign, filter α (defaults: `HeadingSettings::default`).
    pub settings: HeadingSettings,
    /// Net buoyancy m0 (kg) held through the run. Not printed for §7.3; default 40 g, the
    /// experiment's (§7.4).
    pub m0: f64,
    /// Movable-mass displacement r_p1 (m). Not printed for §7.3; default 5 mm (§7.4).
    pub r_p1: f64,
    /// Initial state. Default §7.3: φ = 0, θ = −30°, ψ = 30°, v1 = 0.27 m/s, all else 0.
    pub initial: InitialState,
    /// Run length (s). Default 60 s.
    pub duration: f64,
    /// Controller period T (s). Default 0.1 s (§7.4: sensors read every 100 ms).
    pub period: f64,
    /// The tail servo's first-order lag (s); `None` keeps the vehicle file's (Grace: 10 ms,
    /// §6.2.3).
    pub servo_lag: Option<f64>,
    /// The instruments. Default ideal (exact readings at every tick: the dissertation's
    /// simulation); `SensorSuite::grace()` for Grace's 10 Hz instruments with noise.
    pub sensors: SensorSuite,
    /// Seed of the instruments' noise (the random walk has its own, in `disturbance`).
    pub seed: u64,
    pub current: Current,
    pub disturbance: Disturbance,
    /// The rules of the regime report.
    pub regime: RegimeSettings,
}

impl HeadingRequest {
    /// §7.3's simulation: the default autopilot (k0 = 10, k1 = 10, k2 = 1, k3 = 0.01, (7.26)),
    /// 40 g, 5 mm, the §7.3 initial state, 60 s at 10 Hz, ideal instruments, still water.
    pub fn section_7_3() -> Self {
        HeadingRequest {
            settings: HeadingSettings::default(),
            m0: 0.040,
            r_p1: 0.005,
            initial: section_7_3_initial_state(),
            duration: 60.0,
            period: 0.1,
            servo_lag: None,
            sensors: SensorSuite::ideal(),
            seed: 1,
            current: Current::default(),
            disturbance: Disturbance::default(),
            regime: RegimeSettings::default(),
        }
    }
}

/// §7.3: φ = 0, θ = −30°, ψ = 30°, v1 = 0.27 m/s, v2 = v3 = 0, ω = 0.
pub fn section_7_3_initial_state() -> InitialState {
    InitialState { position: [0.0; 3], phi: 0.0, theta: -30.0 * DEG, psi: 30.0 * DEG, velocity: [0.27, 0.0, 0.0], rate: [0.0; 3] }
}

/// What the autopilot did at one tick (its telemetry).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct HeadingTick {
    #[cfg_attr(feature = "serde", serde(rename = "t_s"))]
    pub t: f64,
    /// The yaw error e = wrap(ψ_f − r) the law saw (rad).
    #[cfg_attr(feature = "serde", serde(rename = "e_deg", serialize_with = "crate::units::serial::deg"))]
    pub e: f64,
    /// ė (rad/s).
    #[cfg_attr(feature = "serde", serde(rename = "e_dot_rad_s"))]
    pub e_dot: f64,
    /// The sliding variable s = ė + k0·e (7.16) (rad/s).
    #[cfg_attr(feature = "serde", serde(rename = "s_rad_s"))]
    pub s: f64,
    /// γ (rad).
    #[cfg_attr(feature = "serde", serde(rename = "gamma_deg", serialize_with = "crate::units::serial::deg"))]
    pub gamma: f64,
    /// The tail command after the limit (rad).
    #[cfg_attr(feature = "serde", serde(rename = "tail_cmd_deg", serialize_with = "crate::units::serial::deg"))]
    pub tail: f64,
    /// Whether the limit clipped it.
    pub saturated: bool,
}

/// A heading run's result.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadingOutcome {
    /// The trajectory, one sample per controller tick (and the end).
    pub trajectory: Trajectory,
    /// The autopilot's telemetry at every tick.
    pub ticks: Vec<HeadingTick>,
    /// The unwrapped yaw error ψ − r at each sample (rad).
    pub yaw_error: Vec<f64>,
    pub regime: RegimeReport,
    /// The steady glide at the run's m0, r_p1 (δ = 0): the x_e of (7.25).
    pub equilibrium: Glide,
    /// L_g h and L_g L_f h at that glide ((7.6)–(7.7)).
    pub relative_degree: RelativeDegree,
}

/// Why a heading run failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum HeadingRunError {
    #[error("{0}")]
    Settings(HeadingError),
    #[error("invalid request: {field} = {value}: {allowed}")]
    InvalidRequest { field: &'static str, value: f64, allowed: &'static str },
    #[error(transparent)]
    Sensors(#[from] SensorError),
    #[error("no steady glide at the run's controls (the equilibrium of (7.25)): {0}")]
    Equilibrium(#[from] EquilibriumError),
    #[error(transparent)]
    Simulation(#[from] SimError),
    #[error("regime report: {0}")]
    Regime(#[from] RegimeError),
}

impl From<HeadingError> for HeadingRunError {
    fn from(e: HeadingError) -> Self {
        HeadingRunError::Settings(e)
    }
}

/// The autopilot with its telemetry recorded at every tick.
struct Recording {
    autopilot: HeadingAutopilot,
    log: Vec<HeadingTick>,
}

impl Autopilot for Recording {
    fn step(&mut self, t: f64, r: &Readings) -> Commands {
        let c = self.autopilot.step(t, r);
        let m: &HeadingTelemetry = self.autopilot.telemetry();
        self.log.push(HeadingTick { t, e: m.e, e_dot: m.e_dot, s: m.s, gamma: m.gamma, tail: m.tail, saturated: m.saturated });
        c
    }
    fn reset(&mut self) {
        self.autopilot.reset();
        self.log.clear();
    }
}

/// The steady glide of `model` at (m0, r_p1) with the tail straight, as the 9-vector
/// x_e = (φ, θ, ψ, v1, v2, v3, ω1, ω2, ω3) of (7.25) with ψ = `reference`.
pub fn glide_equilibrium(model: &Model, m0: f64, r_p1: f64, reference: f64) -> Result<(Glide, [f64; 9]), EquilibriumError> {
    let g = glide::solve(model, Controls::new(m0, r_p1, 0.0), None, &NewtonOptions::default())?;
    let (sa, ca) = g.alpha.sin_cos();
    let x_e = [0.0, g.theta, reference, g.speed * ca, 0.0, g.speed * sa, 0.0, 0.0, 0.0];
    Ok((g, x_e))
}

/// Run one heading experiment on `vehicle`.
pub fn run(vehicle: &Vehicle, req: &HeadingRequest) -> Result<HeadingOutcome, HeadingRunError> {
    let bad = |field, value, allowed| Err(HeadingRunError::InvalidRequest { field, value, allowed });
    if let Some(lag) = req.servo_lag {
        if !(0.0..=10.0).contains(&lag) {
            return bad("servo_lag", lag, "from 0 to 10 s");
        }
    }
    if !(req.duration > 0.0 && req.duration <= 1e6) {
        return bad("duration", req.duration, "more than 0 and at most 1e6 s");
    }
    let plant = plant(vehicle, req.servo_lag, &req.current, req.disturbance);
    let schedule = ControlSchedule::constant(Controls::new(req.m0, req.r_p1, 0.0));
    let cfg = LoopConfig { duration: req.duration, period: req.period, record_ticks: false, ..Default::default() };
    fly(&plant, &req.initial, &schedule, req.settings, &req.sensors, req.seed, &cfg, &req.regime)
}

/// The plant of a closed-loop run: `vehicle` (its tail servo's lag replaced by `servo_lag` if
/// given) in `current`, with `disturbance`.
pub fn plant(vehicle: &Vehicle, servo_lag: Option<f64>, current: &Current, disturbance: Disturbance) -> Simulator {
    let mut vehicle = vehicle.clone();
    if let Some(lag) = servo_lag {
        vehicle.actuators.tail.time_constant = lag;
    }
    Simulator::new(&vehicle).in_current(current.clone()).with_disturbance(disturbance)
}

/// Fly the heading autopilot with `settings` on `plant` from `initial`: m0 and r_p1 follow
/// `schedule` (its tail is ignored: the autopilot moves the tail), the instruments are
/// `sensors` with noise seed `seed`, the loop runs with `cfg` (one sample per tick unless
/// `cfg.sample_interval` says otherwise). The regime is judged over `regime`'s window (a run
/// shorter than it is an error, [`RegimeError::RunShorterThanWindow`]). The equilibrium x_e is the steady glide at the schedule's m0 and
/// r_p1 at t = 0.
#[allow(clippy::too_many_arguments)]
pub fn fly(
    plant: &Simulator,
    initial: &InitialState,
    schedule: &ControlSchedule,
    settings: HeadingSettings,
    sensors: &SensorSuite,
    seed: u64,
    cfg: &LoopConfig,
    regime: &RegimeSettings,
) -> Result<HeadingOutcome, HeadingRunError> {
    let tail = &plant.actuators[2];
    if !(settings.tail_limit <= tail.max.min(-tail.min) * (1.0 + 1e-12)) {
        return Err(HeadingRunError::InvalidRequest { field: "tail_limit", value: settings.tail_limit, allowed: "at most the vehicle's tail range (its actuators.tail min and max)" });
    }
    let (m0, r_p1) = (schedule.m0.at(0.0), schedule.r_p1.at(0.0));
    let (equilibrium, x_e) = glide_equilibrium(&plant.model, m0, r_p1, settings.reference)?;
    let state_e = crate::dynamics::state_from_euler([0.0; 3], 0.0, equilibrium.theta, settings.reference, [x_e[3], x_e[4], x_e[5]], [0.0; 3]);
    let relative_degree = yaw_relative_degree(&plant.model, &state_e, &Controls::new(m0, r_p1, 0.0));
    let mut settings = settings;
    if let GainLaw::FullState { equilibrium } = &mut settings.gain {
        if equilibrium.iter().all(|v| *v == 0.0) {
            *equilibrium = x_e;
        }
    }
    let mut autopilot = Recording { autopilot: HeadingAutopilot::new(settings)?, log: Vec::new() };
    let mut instruments = SensorBank::new(sensors, seed)?;
    let run = closed_loop::run(plant, initial, schedule, &mut autopilot, &mut instruments, cfg)?;
    let trajectory = run.trajectory;
    let yaw_error = unwrapped_error(&trajectory, settings.reference);
    let t: Vec<f64> = trajectory.samples.iter().map(|s| s.t).collect();
    let tail: Vec<f64> = trajectory.samples.iter().map(|s| s.commanded.tail).collect();
    let regime = classify(&t, &yaw_error, &tail, settings.tail_limit, regime)?;
    Ok(HeadingOutcome { trajectory, ticks: autopilot.log, yaw_error, regime, equilibrium, relative_degree })
}

/// The yaw error ψ − r of the true state at each sample, unwrapped (continuous through ±180°).
pub fn unwrapped_error(trajectory: &Trajectory, reference: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(trajectory.samples.len());
    let mut last: Option<f64> = None;
    for s in &trajectory.samples {
        let psi = derived(&s.state).psi;
        let e = match last {
            None => wrap_angle(psi - reference),
            Some(prev) => prev + wrap_angle(psi - reference - prev),
        };
        out.push(e);
        last = Some(e);
    }
    out
}
