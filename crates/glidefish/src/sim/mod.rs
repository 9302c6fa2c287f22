//! Simulation of the full model: integrator, control schedules, actuators, stop rules.
//!
//! The simulated state is the model's 13 states plus one state per lagged actuator
//! (m0, r_p1, δ — always 16 slots; an ideal actuator's slot is unused and held at its
//! command). Output is sampled on a fixed interval from the integrator's dense output, so
//! the sample grid does not constrain the step size.

pub mod motion;
pub mod periodic;
pub mod record;
pub mod scenario;
pub mod schedule;
pub mod sensors;
pub mod summary;

use nalgebra::SVector;

use crate::dynamics::{self, idx, Controls, Model, State};
use crate::vehicle::{Actuator, Vehicle};
use dopri::{Dopri5, DopriError, DopriOptions, DopriStats};
pub use crate::numerics::dopri;
pub use schedule::{Schedule, ScheduleError};

/// Length of the simulated state: 13 model states + 3 actuator states.
pub const NS: usize = 16;
type SimState = SVector<f64, NS>;

/// Commanded controls over time (SI: kg, m, rad).
#[derive(Debug, Clone, PartialEq)]
pub struct ControlSchedule {
    pub m0: Schedule,
    pub r_p1: Schedule,
    pub tail: Schedule,
}

impl ControlSchedule {
    /// Constant controls.
    pub fn constant(u: Controls) -> Self {
        ControlSchedule { m0: Schedule::constant(u.m0), r_p1: Schedule::constant(u.r_p1), tail: Schedule::constant(u.tail) }
    }
    fn at(&self, t: f64) -> [f64; 3] {
        [self.m0.at(t), self.r_p1.at(t), self.tail.at(t)]
    }
}

/// Initial condition in the units people think in (SI, angles in rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialState {
    /// Inertial position (m); z is depth, positive down.
    pub position: [f64; 3],
    /// Roll φ, pitch θ, yaw ψ (rad).
    pub phi: f64,
    pub theta: f64,
    pub psi: f64,
    /// Body velocity (m/s).
    pub velocity: [f64; 3],
    /// Body angular velocity (rad/s).
    pub rate: [f64; 3],
}

impl InitialState {
    /// The dissertation's initial state for spirals (§5.2.1): θ = −10°, φ = −10°,
    /// V = 0.3 m/s along the body axis, ω3 = 0.1 rad/s about the inertial vertical
    /// (ω_b = 0.1·Rᵀk).
    pub fn dissertation_spiral_start() -> Self {
        let d = std::f64::consts::PI / 180.0;
        let (phi, theta) = (-10.0 * d, -10.0 * d);
        InitialState { position: [0.0; 3], phi, theta, psi: 0.0, velocity: [0.3, 0.0, 0.0], rate: rate_about_vertical(phi, theta, 0.1) }
    }

    /// The component of the body rate along the inertial vertical (rad/s): ω_b · Rᵀk.
    pub fn vertical_rate(&self) -> f64 {
        let k = rate_about_vertical(self.phi, self.theta, 1.0);
        self.rate[0] * k[0] + self.rate[1] * k[1] + self.rate[2] * k[2]
    }

    pub fn to_state(&self) -> State {
        dynamics::state_from_euler(self.position, self.phi, self.theta, self.psi, self.velocity, self.rate)
    }
}

/// Body rate ω_b = r·Rᵀk (rad/s) of a rotation at rate `r` about the inertial vertical at
/// attitude (φ, θ); Rᵀk = (−sin θ, sin φ cos θ, cos φ cos θ).
pub fn rate_about_vertical(phi: f64, theta: f64, r: f64) -> [f64; 3] {
    let k = [-theta.sin(), phi.sin() * theta.cos(), phi.cos() * theta.cos()];
    [r * k[0], r * k[1], r * k[2]]
}

/// When to stop besides the duration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StopRules {
    /// Stop when the depth z reaches this value (m, positive down).
    pub depth_limit: Option<f64>,
    /// Stop when the vehicle reaches the surface (z crosses 0 from below the surface).
    pub surfacing: bool,
}

/// The most samples one simulation may record (duration / sample interval).
pub const MAX_SAMPLES: u64 = 10_000_000;

/// Settings of one simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    /// Simulated time span (s).
    pub duration: f64,
    /// Output sample interval (s); duration / sample_interval at most [`MAX_SAMPLES`].
    pub sample_interval: f64,
    /// Integrator tolerances and limits.
    pub integrator: DopriOptions,
    pub stop: StopRules,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig { duration: 120.0, sample_interval: 0.1, integrator: DopriOptions::default(), stop: StopRules::default() }
    }
}

/// One output sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Model state (position, unit quaternion, velocity, rate).
    pub state: State,
    /// Controls acting on the body (after actuator dynamics).
    pub controls: Controls,
    /// Controls commanded by the schedule (clamped to the actuator range).
    pub commanded: Controls,
}

/// Why a simulation ended.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum StopReason {
    Duration,
    DepthLimit { depth: f64 },
    Surfaced,
}

/// A simulated trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    pub samples: Vec<Sample>,
    pub stop: StopReason,
    pub stats: DopriStats,
}

/// Why a simulation failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    #[error("invalid simulation settings: {0}")]
    InvalidConfig(String),
    /// The integrator refused its options (tolerances, step limits).
    #[error("invalid simulation settings: {0}")]
    IntegratorOptions(#[source] DopriError),
    #[error("simulation blew up at t = {t:.6} s: the state became non-finite; last finite state {}", describe(state))]
    NonFinite { t: f64, state: Vec<f64> },
    #[error("simulation stalled at t = {t:.6} s: step size underflow (h = {h:e} s) at rtol {rtol:e}; state {}", describe(state))]
    StepSizeUnderflow { t: f64, h: f64, rtol: f64, state: Vec<f64> },
    #[error("simulation gave up at t = {t:.6} s after {max_steps} steps (raise the step limit or loosen the tolerances); state {}", describe(state))]
    TooManySteps { t: f64, max_steps: u64, state: Vec<f64> },
    /// The step size collapsed (the integrator's window test, [`DopriError::StepSizeCollapse`]).
    #[error("simulation stalled at t = {t:.6} s: the step size collapsed to h = {h:e} s (the last {window} steps advanced time by {advanced:e} s; the {remaining} steps left cannot reach t = {t_end} s); state {}", describe(state))]
    StepSizeCollapse { t: f64, h: f64, window: u64, advanced: f64, remaining: u64, t_end: f64, state: Vec<f64> },
}

fn describe(s: &[f64]) -> String {
    let names = ["x", "y", "z", "q0", "q1", "q2", "q3", "v1", "v2", "v3", "w1", "w2", "w3", "m0", "r_p1", "tail"];
    let parts: Vec<String> = s.iter().zip(names.iter()).map(|(v, n)| format!("{n}={v:.6e}")).collect();
    format!("[{}]", parts.join(", "))
}

impl From<DopriError> for SimError {
    fn from(e: DopriError) -> Self {
        match e {
            DopriError::NonFinite { t, state } => SimError::NonFinite { t, state },
            DopriError::StepSizeUnderflow { t, h, rtol, state, .. } => SimError::StepSizeUnderflow { t, h, rtol, state },
            DopriError::TooManySteps { t, max_steps, state } => SimError::TooManySteps { t, max_steps, state },
            DopriError::StepSizeCollapse { t, h, window, advanced, remaining, t_end, state, .. } => SimError::StepSizeCollapse { t, h, window, advanced, remaining, t_end, state },
            e @ DopriError::InvalidOptions(_) => SimError::IntegratorOptions(e),
        }
    }
}

/// Actuator slot derivative: `ẋ = clamp((u − x)/τ, ±rate)` for a lagged actuator, else 0.
#[inline(always)]
fn actuator_rate(a: &Actuator, command: f64, x: f64) -> f64 {
    if a.has_lag() {
        ((command - x) / a.time_constant).clamp(-a.rate_limit, a.rate_limit)
    } else {
        0.0
    }
}

/// A simulator for one vehicle.
///
/// **Current** (issue 12, first piece): a uniform, constant ambient current v_c (inertial
/// frame, m/s). The state's body velocity v is then the velocity *relative to the water*,
/// and the only change to (3.1)–(3.5) is the position kinematics, ṗ = R v + v_c. This is
/// exact for a uniform constant current: the flow seen from a frame moving with the water is
/// still water (Galilean invariance), so the hydrodynamic loads, added mass included, depend
/// on the relative motion only. Speed, α and β of the outputs are relative to the water.
/// Depth-sheared and time-varying currents (which add Froude–Krylov and shear terms) are not
/// modelled yet.
#[derive(Debug, Clone)]
pub struct Simulator {
    pub model: Model,
    pub actuators: [Actuator; 3],
    /// Uniform constant ambient current, inertial frame (m/s); zero for still water.
    pub current: [f64; 3],
}

/// The largest current speed a simulation accepts (m/s): far beyond any ocean current, so a
/// larger value is a units mistake.
pub const MAX_CURRENT: f64 = 10.0;

impl Simulator {
    pub fn new(vehicle: &Vehicle) -> Self {
        let a = &vehicle.actuators;
        Simulator { model: Model::new(vehicle), actuators: [a.m0.clone(), a.r_p1.clone(), a.tail.clone()], current: [0.0; 3] }
    }

    /// In a uniform constant current `v_c` (inertial frame, m/s; see the type's text). Each
    /// component must be finite with a speed of at most [`MAX_CURRENT`].
    pub fn with_current(mut self, v_c: [f64; 3]) -> Result<Self, SimError> {
        let speed = (v_c[0] * v_c[0] + v_c[1] * v_c[1] + v_c[2] * v_c[2]).sqrt();
        if !(speed <= MAX_CURRENT) {
            return Err(SimError::InvalidConfig(format!("current {v_c:?} m/s: each component finite and a speed of at most {MAX_CURRENT} m/s")));
        }
        self.current = v_c;
        Ok(self)
    }

    /// With the hydrodynamic forces and moments removed (Kirchhoff's equations).
    pub fn without_hydrodynamics(mut self) -> Self {
        self.model = self.model.without_hydrodynamics();
        self
    }

    fn commanded(&self, sched: &ControlSchedule, t: f64) -> [f64; 3] {
        let c = sched.at(t);
        [self.actuators[0].clamp(c[0]), self.actuators[1].clamp(c[1]), self.actuators[2].clamp(c[2])]
    }

    fn acting(&self, cmd: &[f64; 3], y: &SimState) -> Controls {
        let pick = |i: usize| if self.actuators[i].has_lag() { y[13 + i] } else { cmd[i] };
        Controls { m0: pick(0), r_p1: pick(1), tail: pick(2) }
    }

    /// The plant's vector field at time `t` (s): the model's 13 states under the controls
    /// acting on the body `u`, in this simulator's current, with an external moment
    /// `moment` (body frame, N·m; a disturbance) added to (3.5). The actuators are not part
    /// of it (the open-loop simulator integrates them as states, the closed loop holds them
    /// in closed form over a sample period).
    #[inline]
    pub fn plant_field(&self, _t: f64, x: &[f64; 13], u: Controls, moment: [f64; 3]) -> [f64; 13] {
        let mut f = self.model.field_generic(x, u);
        // ṗ = R v + v_c: v is relative to the water
        for i in 0..3 {
            f[idx::POS + i] += self.current[i];
        }
        // J is diagonal: an external moment adds T/J to ω̇ (3.5)
        for i in 0..3 {
            f[idx::RATE + i] += moment[i] / self.model.j[i];
        }
        f
    }

    /// The simulated vector field (model + actuators).
    fn rhs(&self, sched: &ControlSchedule, t: f64, y: &SimState) -> SimState {
        let cmd = self.commanded(sched, t);
        let u = self.acting(&cmd, y);
        let x: [f64; 13] = std::array::from_fn(|i| y[i]);
        let f = self.plant_field(t, &x, u, [0.0; 3]);
        let mut out = SimState::zeros();
        out.fixed_rows_mut::<13>(0).copy_from_slice(&f);
        for i in 0..3 {
            out[13 + i] = actuator_rate(&self.actuators[i], cmd[i], y[13 + i]);
        }
        out
    }

    fn sample(&self, sched: &ControlSchedule, t: f64, y: &SimState) -> Sample {
        let cmd = self.commanded(sched, t);
        let u = self.acting(&cmd, y);
        let mut state = State::from_fn(|i, _| y[i]);
        let n = (state[3].powi(2) + state[4].powi(2) + state[5].powi(2) + state[6].powi(2)).sqrt();
        for i in 3..7 {
            state[i] /= n;
        }
        Sample { t, state, controls: u, commanded: Controls { m0: cmd[0], r_p1: cmd[1], tail: cmd[2] } }
    }

    /// Simulate from `init` under `sched`. Lagged actuators start at their (clamped)
    /// command at t = 0.
    pub fn simulate(&self, init: &InitialState, sched: &ControlSchedule, cfg: &SimConfig) -> Result<Trajectory, SimError> {
        if !(cfg.duration > 0.0 && cfg.duration.is_finite()) {
            return Err(SimError::InvalidConfig(format!("duration must be positive and finite (got {} s)", cfg.duration)));
        }
        if !(cfg.sample_interval > 0.0 && cfg.sample_interval.is_finite()) {
            return Err(SimError::InvalidConfig(format!(
                "sample interval must be positive and finite (got {} s)",
                cfg.sample_interval
            )));
        }
        let x0 = init.to_state();
        if !x0.iter().all(|v| v.is_finite()) {
            return Err(SimError::InvalidConfig(format!("initial state is not finite: {:?}", init)));
        }
        let cmd0 = self.commanded(sched, 0.0);
        let mut y0 = SimState::zeros();
        y0.fixed_rows_mut::<13>(0).copy_from(&x0);
        for i in 0..3 {
            y0[13 + i] = cmd0[i];
        }
        let f = |t: f64, y: &SimState| self.rhs(sched, t, y);
        let mut s = Dopri5::new(&f, 0.0, y0, cfg.integrator)?;

        // Kinks of the schedule: the integrator stops on them so that no step straddles one.
        let mut breaks: Vec<f64> = [&sched.m0, &sched.r_p1, &sched.tail]
            .iter()
            .flat_map(|s| s.breakpoints_in(0.0, cfg.duration).collect::<Vec<_>>())
            .collect();
        breaks.push(cfg.duration);
        breaks.sort_by(|a, b| a.partial_cmp(b).unwrap());
        breaks.dedup();

        let samples_f = (cfg.duration / cfg.sample_interval).floor();
        if !(samples_f <= MAX_SAMPLES as f64) {
            return Err(SimError::InvalidConfig(format!(
                "duration {} s at sample interval {} s gives {samples_f:.0e} samples; at most {MAX_SAMPLES} allowed",
                cfg.duration, cfg.sample_interval
            )));
        }
        let n_samples = samples_f as usize;
        let mut samples = Vec::with_capacity(n_samples + 2);
        samples.push(self.sample(sched, 0.0, &y0));
        let mut next_sample = 1usize;
        let mut stop = StopReason::Duration;
        let z_index = idx::POS + 2;

        'segments: for &t_seg in &breaks {
            while s.t() < t_seg {
                let z_old = s.y()[z_index];
                // the step keeps the quaternion on the unit sphere (the derivative is rescaled exactly)
                s.step_projected(&f, t_seg, &dynamics::project_quaternion)?;
                let z_new = s.y()[z_index];
                // events, located on the dense output by bisection
                let mut event: Option<(f64, StopReason)> = None;
                if let Some(zl) = cfg.stop.depth_limit {
                    if z_old < zl && z_new >= zl {
                        let te = locate(&s, z_index, zl);
                        event = Some((te, StopReason::DepthLimit { depth: zl }));
                    }
                }
                if cfg.stop.surfacing && z_old > 0.0 && z_new <= 0.0 {
                    let te = locate(&s, z_index, 0.0);
                    if event.is_none_or(|(t0, _)| te < t0) {
                        event = Some((te, StopReason::Surfaced));
                    }
                }
                let t_end = event.map_or(s.t(), |(te, _)| te);
                while next_sample <= n_samples {
                    let ts = next_sample as f64 * cfg.sample_interval;
                    if ts > t_end + 1e-12 * t_end.abs().max(1.0) {
                        break;
                    }
                    let ys = if ts >= s.t() { *s.y() } else { s.dense(ts) };
                    samples.push(self.sample(sched, ts, &ys));
                    next_sample += 1;
                }
                if let Some((te, reason)) = event {
                    let last_t = samples.last().map_or(-1.0, |x| x.t);
                    if te > last_t + 1e-12 {
                        samples.push(self.sample(sched, te, &s.dense(te)));
                    }
                    stop = reason;
                    break 'segments;
                }
            }
        }
        if matches!(stop, StopReason::Duration) {
            let last_t = samples.last().map_or(-1.0, |x| x.t);
            if cfg.duration > last_t + 1e-9 * cfg.duration {
                samples.push(self.sample(sched, cfg.duration, s.y()));
            }
        }
        Ok(Trajectory { samples, stop, stats: s.stats })
    }
}

/// Time in the last step at which component `i` of the dense output crosses `level`.
fn locate<const N: usize>(s: &Dopri5<N>, i: usize, level: f64) -> f64 {
    let (mut a, mut b) = (s.t_previous(), s.t());
    let fa = s.dense(a)[i] - level;
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        let fm = s.dense(m)[i] - level;
        if (fm > 0.0) == (fa > 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    b
}
