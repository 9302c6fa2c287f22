//! Simulation of the full model: integrator, control schedules, actuators, stop rules.
//!
//! The simulated state is the model's 13 states plus one state per lagged actuator
//! (m0, r_p1, δ — always 16 slots; an ideal actuator's slot is unused and held at its
//! command). Output is sampled on a fixed interval from the integrator's dense output, so
//! the sample grid does not constrain the step size.

pub mod closed_loop;
pub mod current;
pub mod disturbance;
pub mod domain;
pub mod keep;
pub mod motion;
pub mod periodic;
pub mod record;
pub mod scenario;
pub mod schedule;
pub mod sensors;
pub mod summary;

use nalgebra::SVector;

use crate::dynamics::{self, idx, Controls, Model, State};
use crate::frames::{mat_t_vec, mat_vec, quaternion_rate, rotation_from_quaternion};
use crate::vehicle::{Actuator, Vehicle};
use dopri::{Dopri5, DopriError, DopriOptions, DopriStats};
pub use crate::numerics::dopri;
pub use current::{Current, CurrentError, MAX_CURRENT};
pub use disturbance::{Disturbance, DisturbanceError};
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
    /// A current that is not allowed.
    #[error("invalid current: {0}")]
    Current(#[source] CurrentError),
    /// The disturbance's sampler refused a tick.
    #[error("disturbance: {0}")]
    Disturbance(#[source] disturbance::DisturbanceError),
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
pub(crate) fn actuator_rate(a: &Actuator, command: f64, x: f64) -> f64 {
    if a.has_lag() {
        ((command - x) / a.time_constant).clamp(-a.rate_limit, a.rate_limit)
    } else {
        0.0
    }
}

/// A simulator for one vehicle.
///
/// **Current** ([`Current`], issue 12): the ambient current v_c(z, t), inertial frame (m/s).
/// The state's body velocity v is the velocity *relative to the local water*, and
/// ṗ = R v + v_c(z, t) replaces (3.2). A uniform constant current changes nothing else: the
/// flow seen from a frame moving with the water is still water (Galilean invariance), so the
/// hydrodynamic loads, added mass included, depend on the relative motion only. A current
/// that varies in time or with depth adds its acceleration along the path,
/// a_c = ∂v_c/∂t + (∂v_c/∂z)·ż, as an apparent gravity g·Rᵀk → Rᵀ(g k − a_c) in (3.4)–(3.5):
/// the Froude–Krylov force and the added-mass reaction against the body's own inertia
/// (exact for a uniform flow; what is neglected for shear is listed in [`current`]).
/// Speed, α and β of the outputs are relative to the water.
///
/// **Disturbance** ([`Disturbance`]): the open-loop simulator applies the constant yaw moment
/// through [`Simulator::plant_field`]'s moment; the random walk is sampled at the ticks of a
/// sampled loop ([`Disturbance::sampler`]).
#[derive(Debug, Clone)]
pub struct Simulator {
    pub model: Model,
    pub actuators: [Actuator; 3],
    /// Ambient current; [`Current::Still`] for still water.
    pub current: Current,
    /// External moments; none by default.
    pub disturbance: Disturbance,
}

impl Simulator {
    pub fn new(vehicle: &Vehicle) -> Self {
        let a = &vehicle.actuators;
        Simulator { model: Model::new(vehicle), actuators: [a.m0.clone(), a.r_p1.clone(), a.tail.clone()], current: Current::Still, disturbance: Disturbance::default() }
    }

    /// In a uniform constant current `v_c` (inertial frame, m/s; see the type's text). Each
    /// component must be finite with a speed of at most [`MAX_CURRENT`].
    pub fn with_current(self, v_c: [f64; 3]) -> Result<Self, SimError> {
        let c = Current::uniform(v_c).map_err(SimError::Current)?;
        Ok(self.in_current(c))
    }

    /// In any current (validated when it was built: [`Current::uniform`],
    /// [`Current::profile`], [`Current::series`], [`current::Tide::new`]).
    pub fn in_current(mut self, current: Current) -> Self {
        self.current = current;
        self
    }

    /// With external moments (validated by [`Disturbance::new`]); the open-loop
    /// [`Simulator::simulate`] applies the constant yaw moment and refuses a random walk,
    /// which needs the ticks of a sampled loop.
    pub fn with_disturbance(mut self, d: Disturbance) -> Self {
        self.disturbance = d;
        self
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
    /// in closed form over a sample period). The current is evaluated at the body's depth
    /// x[2] and time t.
    #[inline]
    pub fn plant_field(&self, t: f64, x: &[f64; 13], u: Controls, moment: [f64; 3]) -> [f64; 13] {
        let (mut f, v_c) = match self.current.steady_uniform() {
            // still water or a uniform constant current: the still-water field (Galilean invariance)
            Some(v_c) => (self.model.field_generic(x, u), v_c),
            None => self.field_in_varying_current(t, x, u),
        };
        // ṗ = R v + v_c: v is relative to the water
        for i in 0..3 {
            f[idx::POS + i] += v_c[i];
        }
        // J is diagonal: an external moment adds T/J to ω̇ (3.5)
        for i in 0..3 {
            f[idx::RATE + i] += moment[i] / self.model.j[i];
        }
        f
    }

    /// The model's field in a current that varies in time or depth (without the v_c of ṗ,
    /// which is returned beside it): (3.4)–(3.5) with gravity g·Rᵀk replaced by the apparent
    /// gravity Rᵀ(g k − a_c), a_c = ∂v_c/∂t + (∂v_c/∂z)·ż the water's acceleration along the
    /// path (see [`current`]).
    fn field_in_varying_current(&self, t: f64, x: &[f64; 13], u: Controls) -> ([f64; 13], [f64; 3]) {
        let q = [x[3], x[4], x[5], x[6]];
        let v = [x[7], x[8], x[9]];
        let w = [x[10], x[11], x[12]];
        let r = rotation_from_quaternion(q);
        let bdot = mat_vec(&r, v); // (3.2), relative to the water
        let qdot = quaternion_rate(q, w); // (3.3)
        let z = x[idx::POS + 2];
        let v_c = self.current.velocity(t, z);
        let a_c = self.current.rate_along_path(t, z, bdot[2] + v_c[2]);
        // Rᵀ(k − a_c/g): the model takes gravity as g times this body-frame vector
        let g = self.model.g;
        let k_eff = mat_t_vec(&r, [-a_c[0] / g, -a_c[1] / g, 1.0 - a_c[2] / g]);
        let (vdot, wdot) = self.model.accelerations(k_eff, v, w, u);
        let f = [
            bdot[0], bdot[1], bdot[2], qdot[0], qdot[1], qdot[2], qdot[3], vdot[0], vdot[1], vdot[2], wdot[0], wdot[1], wdot[2],
        ];
        (f, v_c)
    }

    /// The simulated vector field (model + actuators).
    fn rhs(&self, sched: &ControlSchedule, t: f64, y: &SimState) -> SimState {
        let cmd = self.commanded(sched, t);
        let u = self.acting(&cmd, y);
        let x: [f64; 13] = std::array::from_fn(|i| y[i]);
        let f = self.plant_field(t, &x, u, self.disturbance.constant_moment());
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
    /// command at t = 0. Every sample is kept: [`Simulator::simulate_streaming`] hands them
    /// to a sink instead, in memory independent of the duration.
    pub fn simulate(&self, init: &InitialState, sched: &ControlSchedule, cfg: &SimConfig) -> Result<Trajectory, SimError> {
        let expected = cfg.duration / cfg.sample_interval;
        let capacity = if expected.is_finite() && expected >= 0.0 { (expected as usize).min(MAX_SAMPLES as usize) + 2 } else { 0 };
        let mut samples = Vec::with_capacity(capacity);
        let mut keep = |smp: &Sample| -> Result<(), std::convert::Infallible> {
            samples.push(*smp);
            Ok(())
        };
        match self.simulate_streaming(init, sched, cfg, &mut keep) {
            Ok(end) => Ok(Trajectory { samples, stop: end.stop, stats: end.stats }),
            Err(StreamError::Sim(e)) => Err(e),
            Err(StreamError::Sink(never)) => match never {},
        }
    }

    /// [`Simulator::simulate_streaming`]'s checks of the settings, before any work.
    fn check_run(&self, init: &InitialState, cfg: &SimConfig) -> Result<(), SimError> {
        if !(cfg.duration > 0.0 && cfg.duration.is_finite()) {
            return Err(SimError::InvalidConfig(format!("duration must be positive and finite (got {} s)", cfg.duration)));
        }
        if !(cfg.sample_interval > 0.0 && cfg.sample_interval.is_finite()) {
            return Err(SimError::InvalidConfig(format!(
                "sample interval must be positive and finite (got {} s)",
                cfg.sample_interval
            )));
        }
        if self.disturbance.random_walk.is_some() {
            return Err(SimError::InvalidConfig(
                "a random-walk disturbance is sampled at the ticks of a sampled loop; the open-loop simulator applies the constant yaw moment only".into(),
            ));
        }
        if !init.to_state().iter().all(|v| v.is_finite()) {
            return Err(SimError::InvalidConfig(format!("initial state is not finite: {:?}", init)));
        }
        let samples_f = (cfg.duration / cfg.sample_interval).floor();
        if !(samples_f <= MAX_SAMPLES as f64) {
            return Err(SimError::InvalidConfig(format!(
                "duration {} s at sample interval {} s gives {samples_f:.0e} samples; at most {MAX_SAMPLES} allowed",
                cfg.duration, cfg.sample_interval
            )));
        }
        Ok(())
    }

    /// [`Simulator::simulate`] with each sample handed to `sink` as soon as it is computed,
    /// in time order, instead of collected: the memory does not grow with the duration. The
    /// sink's error stops the run and comes back as [`StreamError::Sink`].
    pub fn simulate_streaming<E>(&self, init: &InitialState, sched: &ControlSchedule, cfg: &SimConfig, sink: &mut dyn FnMut(&Sample) -> Result<(), E>) -> Result<Streamed, StreamError<E>> {
        self.check_run(init, cfg)?;
        let x0 = init.to_state();
        let cmd0 = self.commanded(sched, 0.0);
        let mut y0 = SimState::zeros();
        y0.fixed_rows_mut::<13>(0).copy_from(&x0);
        for i in 0..3 {
            y0[13 + i] = cmd0[i];
        }
        let f = |t: f64, y: &SimState| self.rhs(sched, t, y);
        let mut s = Dopri5::new(&f, 0.0, y0, cfg.integrator).map_err(|e| StreamError::Sim(e.into()))?;

        // Kinks of the schedule: the integrator stops on them so that no step straddles one.
        // So are the times where a current's ∂v_c/∂t jumps.
        let mut breaks: Vec<f64> = [&sched.m0, &sched.r_p1, &sched.tail]
            .iter()
            .flat_map(|s| s.breakpoints_in(0.0, cfg.duration).collect::<Vec<_>>())
            .chain(self.current.time_knots_in(0.0, cfg.duration))
            .collect();
        breaks.push(cfg.duration);
        breaks.sort_by(|a, b| a.partial_cmp(b).unwrap());
        breaks.dedup();

        let n_samples = (cfg.duration / cfg.sample_interval).floor() as usize;
        let mut samples = Emitter { sink, last_t: None, count: 0 };
        samples.push(self.sample(sched, 0.0, &y0))?;
        let mut next_sample = 1usize;
        let mut stop = StopReason::Duration;
        let z_index = idx::POS + 2;

        'segments: for &t_seg in &breaks {
            while s.t() < t_seg {
                let z_old = s.y()[z_index];
                // the step keeps the quaternion on the unit sphere (the derivative is rescaled exactly)
                s.step_projected(&f, t_seg, &dynamics::project_quaternion).map_err(|e| StreamError::Sim(e.into()))?;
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
                    samples.push(self.sample(sched, ts, &ys))?;
                    next_sample += 1;
                }
                if let Some((te, reason)) = event {
                    let last_t = samples.last_t.unwrap_or(-1.0);
                    if te > last_t + 1e-12 {
                        samples.push(self.sample(sched, te, &s.dense(te)))?;
                    }
                    stop = reason;
                    break 'segments;
                }
            }
        }
        if matches!(stop, StopReason::Duration) {
            let last_t = samples.last_t.unwrap_or(-1.0);
            if cfg.duration > last_t + 1e-9 * cfg.duration {
                samples.push(self.sample(sched, cfg.duration, s.y()))?;
            }
        }
        Ok(Streamed { stop, stats: s.stats, samples: samples.count })
    }
}

/// How a streamed simulation ([`Simulator::simulate_streaming`]) ended; its samples went to
/// the sink.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Streamed {
    pub stop: StopReason,
    pub stats: DopriStats,
    /// Samples handed to the sink.
    pub samples: u64,
}

/// Why a streamed simulation stopped early: the simulation failed, or the sink refused a
/// sample (its own error, e.g. a full disk).
#[derive(Debug)]
pub enum StreamError<E> {
    Sim(SimError),
    Sink(E),
}

impl<E> From<SimError> for StreamError<E> {
    fn from(e: SimError) -> Self {
        StreamError::Sim(e)
    }
}

/// The samples of a streamed run on their way to the sink: the last time and the count.
struct Emitter<'a, E> {
    sink: &'a mut dyn FnMut(&Sample) -> Result<(), E>,
    last_t: Option<f64>,
    count: u64,
}

impl<E> Emitter<'_, E> {
    fn push(&mut self, smp: Sample) -> Result<(), StreamError<E>> {
        (self.sink)(&smp).map_err(StreamError::Sink)?;
        self.last_t = Some(smp.t);
        self.count += 1;
        Ok(())
    }
}

/// Time in the last step at which component `i` of the dense output crosses `level`.
pub(crate) fn locate<const N: usize>(s: &Dopri5<N>, i: usize, level: f64) -> f64 {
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
