//! The continuous-time limit of a closed loop: a memoryless law acting at every instant on
//! the exact state, with the actuators' lags and rate limits as states (as in the open-loop
//! simulator). The sampled loop of [`super::run`] with perfect instruments tends to this as
//! the controller period T → 0, at first order in T (the hold delays the command by T/2 on
//! average); `tests/closed_loop.rs` measures it.

use nalgebra::SVector;

use super::instruments::true_readings;
use super::{Commands, Readings};
use crate::dynamics::{self, Controls, State};
use crate::sim::dopri::Dopri5;
use crate::sim::{actuator_rate, ControlSchedule, InitialState, Sample, SimConfig, SimError, Simulator, StopReason, Trajectory, MAX_SAMPLES};

type Y = SVector<f64, 16>;

/// Integrate ẋ = f(x, a), ȧ = lag(clamp(law(t, readings(x))) − a) from `init` (lagged actuators
/// starting at their clamped open-loop command, as in [`super::run`]) for
/// `cfg.duration`, with outputs every `cfg.sample_interval`. `law` must be a function of its
/// arguments (it is called at every stage of every step, rejected ones included). Stop rules
/// other than the duration are not applied.
pub fn run_continuous(
    plant: &Simulator,
    init: &InitialState,
    schedule: &ControlSchedule,
    law: &dyn Fn(f64, &Readings) -> Commands,
    cfg: &SimConfig,
) -> Result<Trajectory, SimError> {
    if !(cfg.duration > 0.0 && cfg.duration.is_finite() && cfg.sample_interval > 0.0 && cfg.sample_interval.is_finite()) {
        return Err(SimError::InvalidConfig(format!("duration ({} s) and sample interval ({} s) must be positive and finite", cfg.duration, cfg.sample_interval)));
    }
    let n = (cfg.duration / cfg.sample_interval).floor();
    if !(n <= MAX_SAMPLES as f64) {
        return Err(SimError::InvalidConfig(format!("{n:.0e} samples; at most {MAX_SAMPLES} allowed")));
    }
    let acts = &plant.actuators;
    let command = |t: f64, x: &[f64; 13]| -> [f64; 3] {
        let c = law(t, &true_readings(x));
        let s = [schedule.m0.at(t), schedule.r_p1.at(t), schedule.tail.at(t)];
        let w = [c.m0.unwrap_or(s[0]), c.r_p1.unwrap_or(s[1]), c.tail.unwrap_or(s[2])];
        std::array::from_fn(|i| acts[i].clamp(w[i]))
    };
    let acting = |cmd: &[f64; 3], y: &Y| -> Controls {
        let pick = |i: usize| if acts[i].has_lag() { y[13 + i] } else { cmd[i] };
        Controls { m0: pick(0), r_p1: pick(1), tail: pick(2) }
    };
    let f = |t: f64, y: &Y| -> Y {
        let x: [f64; 13] = std::array::from_fn(|i| y[i]);
        let cmd = command(t, &x);
        let fx = plant.plant_field(t, &x, acting(&cmd, y), [0.0; 3]);
        let mut out = Y::zeros();
        out.fixed_rows_mut::<13>(0).copy_from_slice(&fx);
        for i in 0..3 {
            out[13 + i] = actuator_rate(&acts[i], cmd[i], y[13 + i]);
        }
        out
    };
    let sample = |t: f64, y: &Y| -> Sample {
        let x: [f64; 13] = std::array::from_fn(|i| y[i]);
        let cmd = command(t, &x);
        let mut state = State::from_fn(|i, _| y[i]);
        let q = (state[3].powi(2) + state[4].powi(2) + state[5].powi(2) + state[6].powi(2)).sqrt();
        for i in 3..7 {
            state[i] /= q;
        }
        Sample { t, state, controls: acting(&cmd, y), commanded: Controls { m0: cmd[0], r_p1: cmd[1], tail: cmd[2] } }
    };
    let x0: [f64; 13] = init.to_state().into();
    let mut y0 = Y::zeros();
    y0.fixed_rows_mut::<13>(0).copy_from_slice(&x0);
    // lagged actuators start at their clamped open-loop command, as in the sampled loop
    let s0 = [schedule.m0.at(0.0), schedule.r_p1.at(0.0), schedule.tail.at(0.0)];
    for i in 0..3 {
        y0[13 + i] = acts[i].clamp(s0[i]);
    }
    let mut s = Dopri5::new(&f, 0.0, y0, cfg.integrator)?;
    let n = n as u64;
    let mut samples = vec![sample(0.0, &y0)];
    let mut next = 1u64;
    while s.t() < cfg.duration {
        s.step_projected(&f, cfg.duration, &dynamics::project_quaternion)?;
        while next <= n {
            let ts = next as f64 * cfg.sample_interval;
            if ts > s.t() {
                break;
            }
            samples.push(sample(ts, &s.dense(ts)));
            next += 1;
        }
    }
    if samples.last().is_some_and(|p| cfg.duration > p.t + 1e-9 * cfg.duration) {
        samples.push(sample(cfg.duration, s.y()));
    }
    Ok(Trajectory { samples, stop: StopReason::Duration, stats: s.stats })
}
