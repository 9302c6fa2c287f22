//! The closed loop on the full model: the plant (the 6-DOF model of Chapter 3 with its
//! actuators, in the simulator's current, with disturbances) under a flight computer that
//! sees only sampled instrument readings (issue 12).
//!
//! ```text
//!         ┌──────────── plant: ẋ = f(x, a(t)) + current + disturbance ───────────┐
//!         │   integrated from sample instant to sample instant (restarting)      │
//!         ▼                                                                      │
//!   instruments (own rates, noise, bias, quantisation; held between samples)     │
//!         ▼  Readings, at the controller's ticks k·T                             │
//!   Autopilot::step (filters, estimator, law — glidefish-control, no_std)        │
//!         ▼  Commands, held over [k·T, (k+1)·T) (zero-order hold)                │
//!   actuators: range clamp, first-order lag τ, rate limit, in closed form ───────┘
//! ```
//!
//! **Time.** The controller ticks at t_k = k·T (computed from k, never accumulated); each
//! instrument with its own rate samples at j/f. The integrator (Dormand–Prince 5(4), the
//! open-loop simulator's) runs from one of these instants to the next and restarts there, so
//! no step straddles a change of command or reading; it also stops where an actuator's slew
//! at its rate limit ends (a kink of the actuator's path, [`actuator::Hold::kink`]). The
//! first tick is at t = 0: the instruments are sampled and the autopilot commands before the
//! plant moves. An actuator starts at its clamped open-loop command at t = 0, like the
//! open-loop simulator's.
//!
//! **Commands.** A command the autopilot leaves `None` follows the run's open-loop schedule,
//! sampled at the tick and held: every command reaches the actuators through the same hold.
//!
//! **Disturbance.** The plant's [`Simulator::disturbance`] (a constant yaw moment and a
//! random walk) is sampled at each tick and held over the period.
//!
//! **Reproducibility.** Nothing here is random; the instruments and the random walk carry
//! their own seeded streams, consumed in time order, so a run is a function of its inputs
//! and seeds.

pub mod actuator;
pub mod continuous;
pub mod instruments;
pub mod spec;

pub use glidefish_control::{Autopilot, Commands, Readings};
pub use instruments::{true_readings, Instruments, Perfect};
pub use spec::{ControllerLaw, ControllerSpec};

use nalgebra::SVector;

use super::dopri::{Dopri5, DopriOptions, DopriStats};
use super::{locate, ControlSchedule, InitialState, Sample, SimError, Simulator, StopReason, StopRules, Trajectory, MAX_SAMPLES};
use crate::dynamics::{self, idx, Controls, State};
use actuator::Hold;

type X = SVector<f64, 13>;

/// Settings of one closed-loop run.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopConfig {
    /// Simulated time span (s).
    pub duration: f64,
    /// The controller's sample period T (s): Grace's is 0.1 s (§7.4).
    pub period: f64,
    /// Output sample interval (s); `None` records at every controller tick.
    pub sample_interval: Option<f64>,
    /// Integrator tolerances and limits (per sample period: `max_steps` bounds the steps of
    /// each period).
    pub integrator: DopriOptions,
    pub stop: StopRules,
    /// Keep every tick's readings and commands ([`LoopRun::ticks`]).
    pub record_ticks: bool,
}

impl Default for LoopConfig {
    fn default() -> Self {
        LoopConfig {
            duration: 60.0,
            period: 0.1,
            sample_interval: None,
            // 1e-6 relative: far below what the instruments resolve (a compass reads to
            // ~0.1°); tighter costs time in every sample period, where the servo's 10 ms lag
            // makes the first steps short
            integrator: DopriOptions { rtol: 1e-6, atol: 1e-9, ..Default::default() },
            stop: StopRules::default(),
            record_ticks: true,
        }
    }
}

/// One controller tick: what the flight computer read and what reached the actuators'
/// inputs (its commands, or the schedule's for those it left `None`, clamped to range).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tick {
    /// Time (s).
    pub t: f64,
    pub readings: Readings,
    /// What the autopilot returned.
    pub commands: Commands,
    /// The commands held over the period (SI), after the schedule and the range clamp.
    pub held: Controls,
}

/// A closed-loop run: the trajectory (the open-loop simulator's samples, with the acting and
/// the held commands), the ticks, and the work done.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopRun {
    pub trajectory: Trajectory,
    /// Every tick, if [`LoopConfig::record_ticks`].
    pub ticks: Vec<Tick>,
    /// Controller ticks executed.
    pub tick_count: u64,
    /// Integration segments (the integrator's restarts).
    pub segments: u64,
}

impl LoopConfig {
    fn validate(&self) -> Result<(), SimError> {
        let bad = |m: String| Err(SimError::InvalidConfig(m));
        if !(self.duration > 0.0 && self.duration.is_finite()) {
            return bad(format!("duration must be positive and finite (got {} s)", self.duration));
        }
        if !(self.period > 0.0 && self.period.is_finite()) {
            return bad(format!("controller period must be positive and finite (got {} s)", self.period));
        }
        let ticks = (self.duration / self.period).floor();
        if !(ticks <= MAX_SAMPLES as f64) {
            return bad(format!("duration {} s at controller period {} s gives {ticks:.0e} ticks; at most {MAX_SAMPLES} allowed", self.duration, self.period));
        }
        if let Some(dt) = self.sample_interval {
            if !(dt > 0.0 && dt.is_finite()) {
                return bad(format!("sample interval must be positive and finite (got {dt} s)"));
            }
            let n = (self.duration / dt).floor();
            if !(n <= MAX_SAMPLES as f64) {
                return bad(format!("duration {} s at sample interval {dt} s gives {n:.0e} samples; at most {MAX_SAMPLES} allowed", self.duration));
            }
        }
        Ok(())
    }
}

/// Two instants closer than this (relative, at least 1e-9 s) are the same instant: a sensor
/// at 10 Hz and a controller at T = 0.1 s meet at 3/10 and 3·0.1, one ulp apart.
fn same_instant(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(1.0)
}

struct Segment {
    holds: [Hold; 3],
    /// When the holds started (the last tick).
    t_hold: f64,
    moment: [f64; 3],
}

impl Segment {
    #[inline]
    fn acting(&self, t: f64) -> Controls {
        let dt = (t - self.t_hold).max(0.0);
        Controls { m0: self.holds[0].at(dt), r_p1: self.holds[1].at(dt), tail: self.holds[2].at(dt) }
    }
    /// Whether the actuators start this hold where they were (`a`), bit for bit: then the
    /// acting controls, and the field, do not jump at its start.
    fn continuous_with(&self, a: &[f64; 3]) -> bool {
        (0..3).all(|i| self.holds[i].at(0.0) == a[i])
    }
    fn held(&self) -> Controls {
        Controls { m0: self.holds[0].command, r_p1: self.holds[1].command, tail: self.holds[2].command }
    }
}

fn sample_of(t: f64, y: &X, seg: &Segment) -> Sample {
    let mut state = State::from_fn(|i, _| y[i]);
    let n = (state[3].powi(2) + state[4].powi(2) + state[5].powi(2) + state[6].powi(2)).sqrt();
    for i in 3..7 {
        state[i] /= n;
    }
    Sample { t, state, controls: seg.acting(t), commanded: seg.held() }
}

fn add_stats(total: &mut DopriStats, s: &DopriStats) {
    total.accepted += s.accepted;
    total.rejected += s.rejected;
    total.evaluations += s.evaluations;
}

/// Run the closed loop from `init` for `cfg.duration`: `autopilot` commands at every tick
/// from what `instruments` read; commands it leaves `None` follow `schedule`. The plant's
/// disturbance ([`Simulator::disturbance`]: a constant yaw moment and a seeded random walk)
/// is sampled at each tick and held until the next.
pub fn run(
    plant: &Simulator,
    init: &InitialState,
    schedule: &ControlSchedule,
    autopilot: &mut dyn Autopilot,
    instruments: &mut dyn Instruments,
    cfg: &LoopConfig,
) -> Result<LoopRun, SimError> {
    cfg.validate()?;
    let x0 = init.to_state();
    if !x0.iter().all(|v| v.is_finite()) {
        return Err(SimError::InvalidConfig(format!("initial state is not finite: {init:?}")));
    }
    let acts = &plant.actuators;
    let sched_at = |t: f64| [schedule.m0.at(t), schedule.r_p1.at(t), schedule.tail.at(t)];
    // actuators start at their clamped open-loop command
    let s0 = sched_at(0.0);
    let mut a: [f64; 3] = std::array::from_fn(|i| acts[i].clamp(s0[i]));
    let mut y: X = x0;
    let mut stats = DopriStats::default();
    let mut ticks = Vec::new();
    let mut samples = Vec::new();
    let n_ticks = (cfg.duration / cfg.period).floor() as u64;
    let mut k: u64 = 0; // ticks done
    let mut segments: u64 = 0;
    let mut h_next: Option<f64> = None;
    // the field's value at the current (t, y), when still valid for the next segment
    let mut dy: Option<X> = None;
    let z = idx::POS + 2;
    let mut disturbance = plant.disturbance.sampler();

    // the tick at t: sample, command, hold
    let mut tick = |t: f64, y: &X, a: &[f64; 3], instruments: &mut dyn Instruments, autopilot: &mut dyn Autopilot, ticks: &mut Vec<Tick>| -> Result<Segment, SimError> {
        let x: [f64; 13] = (*y).into();
        instruments.sample_tick(t, &x);
        let readings = instruments.readings();
        let commands = autopilot.step(t, &readings);
        let s = sched_at(t);
        let want = [commands.m0.unwrap_or(s[0]), commands.r_p1.unwrap_or(s[1]), commands.tail.unwrap_or(s[2])];
        let holds: [Hold; 3] = std::array::from_fn(|i| Hold::new(&acts[i], a[i], want[i]));
        let moment = disturbance.at_tick(t).map_err(SimError::Disturbance)?;
        let seg = Segment { holds, t_hold: t, moment };
        if cfg.record_ticks {
            ticks.push(Tick { t, readings, commands, held: seg.held() });
        }
        Ok(seg)
    };

    let mut seg = tick(0.0, &y, &a, instruments, autopilot, &mut ticks)?;
    k += 1;
    samples.push(sample_of(0.0, &y, &seg));
    let mut next_out = 1u64;
    let mut t = 0.0;
    let mut stop = StopReason::Duration;

    'run: loop {
        let t_tick = if k <= n_ticks { k as f64 * cfg.period } else { f64::INFINITY };
        let t_sensor = instruments.next_time();
        let mut t_next = t_tick.min(cfg.duration);
        let mut is_tick = t_tick <= cfg.duration || same_instant(t_tick, cfg.duration);
        if t_sensor < t_next && !same_instant(t_sensor, t_next) {
            t_next = t_sensor;
            is_tick = false;
        }
        if same_instant(t_next, t_tick) {
            t_next = t_tick;
        }
        // integrate [t, t_next], stopping at the actuators' kinks
        // and where a current's time series has a row (its ∂v_c/∂t jumps)
        let kinks = seg.holds.iter().filter_map(|h| h.kink(t_next - seg.t_hold)).map(|dt| seg.t_hold + dt).filter(|&s| s > t && s < t_next);
        let knots = plant.current.time_knots_in(t, t_next);
        let mut stops: Vec<f64> = Vec::new();
        let stops: &[f64] = if knots.is_empty() && kinks.clone().next().is_none() {
            // the usual period: no allocation on this path
            std::slice::from_ref(&t_next)
        } else {
            stops.extend(kinks);
            stops.extend(knots);
            stops.sort_by(|p, q| p.total_cmp(q));
            stops.push(t_next);
            &stops
        };
        for &t_stop in stops {
            let f = |tt: f64, yy: &X| -> X {
                let xa: [f64; 13] = (*yy).into();
                X::from(plant.plant_field(tt, &xa, seg.acting(tt), seg.moment))
            };
            let opts = DopriOptions { h_init: h_next.or(cfg.integrator.h_init), ..cfg.integrator };
            // the field is continuous across this instant when nothing that enters it jumped
            // (lagged actuators move continuously; an ideal one may jump, and so may the
            // disturbance): the last step's end derivative is then the new start's
            let mut s = match dy.take() {
                Some(d) if opts.h_init.is_some() => Dopri5::new_with_derivative(&f, t, y, d, opts)?,
                _ => Dopri5::new(&f, t, y, opts)?,
            };
            segments += 1;
            while s.t() < t_stop {
                let z_old = s.y()[z];
                s.step_projected(&f, t_stop, &dynamics::project_quaternion)?;
                let z_new = s.y()[z];
                let mut event: Option<(f64, StopReason)> = None;
                if let Some(zl) = cfg.stop.depth_limit {
                    if z_old < zl && z_new >= zl {
                        event = Some((locate(&s, z, zl), StopReason::DepthLimit { depth: zl }));
                    }
                }
                if cfg.stop.surfacing && z_old > 0.0 && z_new <= 0.0 {
                    let te = locate(&s, z, 0.0);
                    if event.is_none_or(|(t0, _)| te < t0) {
                        event = Some((te, StopReason::Surfaced));
                    }
                }
                let t_end = event.map_or(s.t(), |(te, _)| te);
                if let Some(dt) = cfg.sample_interval {
                    loop {
                        let ts = next_out as f64 * dt;
                        if ts > cfg.duration || ts > t_end + 1e-12 * t_end.abs().max(1.0) {
                            break;
                        }
                        let ys = if ts >= s.t() { *s.y() } else { s.dense(ts) };
                        samples.push(sample_of(ts, &ys, &seg));
                        next_out += 1;
                    }
                }
                if let Some((te, reason)) = event {
                    let ye = s.dense(te);
                    if samples.last().is_none_or(|p| te > p.t + 1e-12) {
                        samples.push(sample_of(te, &ye, &seg));
                    }
                    add_stats(&mut stats, &s.stats);
                    stop = reason;
                    break 'run;
                }
            }
            h_next = Some(s.next_step_size());
            add_stats(&mut stats, &s.stats);
            y = *s.y();
            dy = Some(*s.dy());
            t = t_stop;
        }
        if is_tick {
            let dt = t - seg.t_hold;
            a = std::array::from_fn(|i| seg.holds[i].at(dt));
            if same_instant(t, cfg.duration) || k > n_ticks {
                if cfg.sample_interval.is_none() {
                    samples.push(sample_of(t, &y, &seg));
                }
                break;
            }
            let before = seg.moment;
            seg = tick(t, &y, &a, instruments, autopilot, &mut ticks)?;
            k += 1;
            if seg.moment != before || !seg.continuous_with(&a) {
                dy = None;
            }
            if cfg.sample_interval.is_none() {
                samples.push(sample_of(t, &y, &seg));
            }
        } else {
            let x: [f64; 13] = y.into();
            instruments.sample_due(t, &x);
            if same_instant(t, cfg.duration) {
                if cfg.sample_interval.is_none() {
                    samples.push(sample_of(t, &y, &seg));
                }
                break;
            }
        }
    }
    if matches!(stop, StopReason::Duration) && samples.last().is_some_and(|p| cfg.duration > p.t + 1e-9 * cfg.duration) {
        samples.push(sample_of(t, &y, &seg));
    }
    Ok(LoopRun { trajectory: Trajectory { samples, stop, stats }, ticks, tick_count: k, segments })
}
