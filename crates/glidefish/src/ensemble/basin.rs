//! Basins of attraction with convergence time (§5.2.4, Figs 5.2–5.3): from an initial state,
//! does the glider settle into the steady spiral, and how long does it take?
//!
//! Convergence rule: the attitude–velocity state s = (φ, θ, v1, v2, v3, ω1, ω2, ω3) is
//! checked every `check_interval` seconds on the integrator's dense output; it is *in the
//! band* when |φ−φ*|, |θ−θ*| ≤ `angle`, |vᵢ−vᵢ*| ≤ `speed` and |ωᵢ−ωᵢ*| ≤ `rate`. The run has
//! converged once it has stayed in the band for `dwell` seconds; the convergence time is
//! the first check time of that stay. Heading ψ and position are excluded (cyclic). The run
//! stops early on convergence, or at `max_time`.

use nalgebra::SVector;

use crate::dynamics::{self, Controls, Model, State};
use crate::equilibrium::wrap_angle;
use crate::frames;
use crate::sim::dopri::{Dopri5, DopriOptions};

/// The band around the target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    /// Roll and pitch tolerance (rad).
    pub angle: f64,
    /// Body-velocity tolerance per component (m/s).
    pub speed: f64,
    /// Body-rate tolerance per component (rad/s).
    pub rate: f64,
}

impl Default for Band {
    /// 0.5°, 0.005 m/s, 0.01 rad/s.
    fn default() -> Self {
        Band { angle: 0.5f64.to_radians(), speed: 0.005, rate: 0.01 }
    }
}

/// Everything fixed across the points of a basin map.
#[derive(Debug, Clone)]
pub struct BasinSpec<'a> {
    pub model: &'a Model,
    pub controls: Controls,
    /// The steady spiral's (φ, θ, v1, v2, v3, ω1, ω2, ω3).
    pub target: [f64; 8],
    pub band: Band,
    /// Time the state must stay in the band (s).
    pub dwell: f64,
    /// Time limit (s).
    pub max_time: f64,
    /// Interval of the band checks (s); the convergence time's resolution. At most
    /// [`MAX_CHECKS`] checks per trajectory (max_time / check_interval).
    pub check_interval: f64,
    pub integrator: DopriOptions,
}

/// The most band checks of one trajectory (max_time / check_interval).
pub const MAX_CHECKS: f64 = 10_000_000.0;

/// A basin setting outside its bound.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BasinSpecError {
    /// `field` = `value` is outside `allowed`.
    #[error("{field} = {value:e} s: {allowed}")]
    OutOfRange { field: &'static str, value: f64, allowed: String },
}

impl BasinSpec<'_> {
    /// The times inside their bounds: max_time positive and finite, dwell from 0 to
    /// max_time, check_interval positive with at most [`MAX_CHECKS`] checks up to max_time.
    /// [`run`] refuses (as a failed trajectory) a spec that is not.
    pub fn validate(&self) -> Result<(), BasinSpecError> {
        let bad = |field, value, allowed: String| Err(BasinSpecError::OutOfRange { field, value, allowed });
        if !(self.max_time > 0.0 && self.max_time.is_finite()) {
            return bad("max_time", self.max_time, "must be positive and finite".into());
        }
        if !(self.dwell >= 0.0 && self.dwell <= self.max_time) {
            return bad("dwell", self.dwell, format!("must be from 0 to max_time ({} s)", self.max_time));
        }
        if !(self.check_interval > 0.0 && self.max_time / self.check_interval <= MAX_CHECKS) {
            return bad("check_interval", self.check_interval, format!("must be at least max_time / {MAX_CHECKS:.0} = {:e} s (at most {MAX_CHECKS:.0} checks per trajectory)", self.max_time / MAX_CHECKS));
        }
        Ok(())
    }
}

/// How a basin trajectory ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ending {
    Converged,
    TimeLimit,
    /// The integration failed (blow-up or step-size underflow).
    Failed,
}

impl Ending {
    /// A stable numeric code for tabular outputs: 0 converged, 1 time limit, 2 failed.
    pub fn code(self) -> u8 {
        match self {
            Ending::Converged => 0,
            Ending::TimeLimit => 1,
            Ending::Failed => 2,
        }
    }
    pub fn as_str(self) -> &'static str {
        match self {
            Ending::Converged => "converged",
            Ending::TimeLimit => "time_limit",
            Ending::Failed => "integration_failed",
        }
    }
}

/// One point of a basin map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BasinOutcome {
    pub ending: Ending,
    /// Convergence time (s); NaN unless converged (an empty cell in CSV, a null in Parquet).
    pub time: f64,
    /// Time at which the run stopped (s).
    pub final_time: f64,
    /// (φ, θ, v1, v2, v3, ω1, ω2, ω3) when it stopped.
    pub final_state: [f64; 8],
    /// Accepted integrator steps.
    pub steps: u64,
    /// Vector-field evaluations (accepted and rejected steps, and the initial step choice).
    pub evaluations: u64,
}

/// Roll and pitch of a full state, from the third row of its rotation matrix (R³ᵀ = Rᵀk, the
/// same numbers as [`frames::euler_from_rotation`] without forming R or the heading).
fn roll_pitch(x: &State) -> (f64, f64) {
    let k = frames::gravity_direction_body([x[3], x[4], x[5], x[6]]);
    (k[1].atan2(k[2]), -k[0].clamp(-1.0, 1.0).asin())
}

/// The reduced state (φ, θ, v, ω) of a full state.
pub fn reduced(x: &State) -> [f64; 8] {
    let (phi, theta) = roll_pitch(x);
    [phi, theta, x[7], x[8], x[9], x[10], x[11], x[12]]
}

/// Is the full state `x` in the band around `t`? The velocities and rates are tested first,
/// so that the trigonometry of the attitude is paid only near the target.
fn in_band(x: &State, t: &[f64; 8], b: &Band) -> bool {
    if !((0..3).all(|i| (x[7 + i] - t[2 + i]).abs() <= b.speed) && (0..3).all(|i| (x[10 + i] - t[5 + i]).abs() <= b.rate)) {
        return false;
    }
    let (phi, theta) = roll_pitch(x);
    wrap_angle(phi - t[0]).abs() <= b.angle && (theta - t[1]).abs() <= b.angle
}

/// Simulate from the initial attitude (φ, θ, ψ), body velocity and rate.
pub fn run(spec: &BasinSpec, phi: f64, theta: f64, psi: f64, v: [f64; 3], w: [f64; 3]) -> BasinOutcome {
    let x0 = dynamics::state_from_euler([0.0; 3], phi, theta, psi, v, w);
    let u = spec.controls;
    run_with_field(spec, &|_t: f64, y: &SVector<f64, 13>| spec.model.field(y, &u), x0)
}

/// [`run`] from a full initial state `x0`, with the vector field supplied by the caller
/// instead of `spec.model` at `spec.controls` (the rule, the target and the integrator
/// settings still come from `spec`). For instrumented or modified fields, e.g. the
/// benchmark that separates the integrator's cost from the field's.
pub fn run_with_field<F>(spec: &BasinSpec, f: &F, x0: State) -> BasinOutcome
where
    F: Fn(f64, &SVector<f64, 13>) -> SVector<f64, 13>,
{
    let fail = |t: f64, y: &State| BasinOutcome { ending: Ending::Failed, time: f64::NAN, final_time: t, final_state: reduced(y), steps: 0, evaluations: 0 };
    if spec.validate().is_err() {
        return fail(0.0, &x0);
    }
    let mut s = match Dopri5::new(f, 0.0, x0, spec.integrator) {
        Ok(s) => s,
        Err(_) => return fail(0.0, &x0),
    };
    let mut k: u64 = 0; // next check index
    let mut entered: Option<f64> = None;
    loop {
        // checks inside [t_prev, t]
        while (k as f64) * spec.check_interval <= s.t() {
            let tc = k as f64 * spec.check_interval;
            let y = if tc >= s.t() { *s.y() } else { s.dense(tc) };
            if in_band(&y, &spec.target, &spec.band) {
                let t0 = *entered.get_or_insert(tc);
                if tc - t0 >= spec.dwell {
                    return BasinOutcome { ending: Ending::Converged, time: t0, final_time: tc, final_state: reduced(&y), steps: s.stats.accepted, evaluations: s.stats.evaluations };
                }
            } else {
                entered = None;
            }
            if tc >= spec.max_time {
                return BasinOutcome { ending: Ending::TimeLimit, time: f64::NAN, final_time: tc, final_state: reduced(&y), steps: s.stats.accepted, evaluations: s.stats.evaluations };
            }
            k += 1;
        }
        if s.t() >= spec.max_time {
            let r = reduced(s.y());
            return BasinOutcome { ending: Ending::TimeLimit, time: f64::NAN, final_time: s.t(), final_state: r, steps: s.stats.accepted, evaluations: s.stats.evaluations };
        }
        let t_next = spec.max_time.min((k as f64 + 64.0) * spec.check_interval);
        let t_before = s.t();
        if s.step_projected(f, t_next, &dynamics::project_quaternion).is_err() || !(s.t() > t_before) {
            // a failed step, or one that did not advance time
            let y = *s.y();
            let mut o = fail(s.t(), &y);
            o.steps = s.stats.accepted;
            o.evaluations = s.stats.evaluations;
            return o;
        }
    }
}
