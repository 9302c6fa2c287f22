//! What the glider does in the long run: the motion class of a trajectory simulated at
//! constant controls (steady spiral or glide, limit cycle, tumbling, or not settled).
//!
//! The classification reads the trajectory through the reduced states
//! `s = (φ, θ, v1, v2, v3, ω1, ω2, ω3)` of
//! [`attitude_velocity_field`](crate::stability::attitude_velocity_field): position and heading
//! are cyclic, so a steady spiral is an equilibrium of `s` and a limit cycle a periodic orbit
//! of `s`. The attitude is also followed continuously (an unwrapped roll and an extended
//! pitch, see [`Track`]) to count roll-overs and pitch-overs.
//!
//! The tests, in order (docs/motion-classes.md has the full description):
//!
//! 1. **Steady.** Over the final window (the last [`ClassifyOptions::window_fraction`] of
//!    the run) the spread (max − min) of φ and θ is below `angle_tolerance`, of v1, v2, v3
//!    below `velocity_tolerance`, of ω1, ω2, ω3 below `rate_tolerance`, and the max-norm of
//!    the reduced field at the last sample below `field_tolerance`. A steady motion with
//!    |φ| below `glide_roll_tolerance` and |ω3| (the rate about the vertical) below
//!    `glide_rate_tolerance` is a straight glide ([`MotionClass::SteadyGlide`]), else a
//!    spiral ([`MotionClass::SteadySpiral`]).
//! 2. **Tumbling in the cycle window.** The roll passes ±180° (the unwrapped roll crosses an
//!    odd multiple of π) or the pitch passes ±90° within the cycle window (the last
//!    [`ClassifyOptions::cycle_fraction`] of the run).
//! 3. **Periodic.** In the cycle window, the Poincaré section "the more oscillating of φ and θ
//!    crosses its window mean upward" is met at least `min_cycles + 1` times, and over all
//!    the complete cycles of the window the periods agree within `period_tolerance`
//!    (relative) and the amplitudes (half peak-to-peak per cycle) of φ, θ and V within
//!    `amplitude_tolerance` (relative). The section variable's amplitude must be at least its
//!    steady tolerance; another variable oscillating by less than its steady tolerance is
//!    exempt. Comparing the whole window tells a limit cycle from a slowly decaying (or
//!    growing) oscillation about a spiral near a Hopf point. A periodic orbit is then sought by
//!    shooting ([`super::periodic::shoot`]) from the state at the last crossing.
//! 4. **Tumbling.** A roll-over or pitch-over anywhere in the run.
//! 5. **Not settled.** None of the above: the class says what was still changing.
//!
//! Deterministic; no printing, no clock.

use super::periodic::{self, PeriodicOrbit, ShootingError, ShootingOptions};
use super::{InitialState, SimConfig, SimError, Simulator, Trajectory};
use crate::dynamics::{derived, Controls, Model};
use crate::stability::attitude_velocity_field;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Settings of [`classify`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ClassifyOptions {
    /// Final window of the steady test, as a fraction of the run, in (0, 1]. Default 0.2.
    pub window_fraction: f64,
    /// Steady: largest spread of φ and θ over the final window (rad). Default 1e-4 (0.0057°).
    pub angle_tolerance: f64,
    /// Steady: largest spread of v1, v2, v3 (m/s). Default 1e-5.
    pub velocity_tolerance: f64,
    /// Steady: largest spread of ω1, ω2, ω3 (rad/s). Default 1e-4.
    pub rate_tolerance: f64,
    /// Steady: largest max-norm of the reduced field at the last sample (rad/s, m/s², rad/s²). Default 1e-5.
    pub field_tolerance: f64,
    /// A steady motion with |φ| below this (rad) ... Default 1e-3.
    pub glide_roll_tolerance: f64,
    /// ... and |ω3| (rate about the vertical) below this (rad/s) is a straight glide. Default 1e-4.
    pub glide_rate_tolerance: f64,
    /// Window of the periodic and tumbling tests, as a fraction of the run, in (0, 1]. Default 0.5.
    pub cycle_fraction: f64,
    /// Periodic: the fewest complete cycles in the cycle window (2 to 1000), all of which must agree. Default 4.
    pub min_cycles: usize,
    /// Periodic: largest (max − min)/mean of those periods. Default 1e-3.
    pub period_tolerance: f64,
    /// Periodic: largest (max − min)/mean of the amplitudes of φ, θ and V over those cycles. Default 1e-2.
    pub amplitude_tolerance: f64,
    /// Shooting of the periodic orbit.
    pub shooting: ShootingOptions,
}

impl Default for ClassifyOptions {
    fn default() -> Self {
        ClassifyOptions {
            window_fraction: 0.2,
            angle_tolerance: 1e-4,
            velocity_tolerance: 1e-5,
            rate_tolerance: 1e-4,
            field_tolerance: 1e-5,
            glide_roll_tolerance: 1e-3,
            glide_rate_tolerance: 1e-4,
            cycle_fraction: 0.5,
            min_cycles: 4,
            period_tolerance: 1e-3,
            amplitude_tolerance: 1e-2,
            shooting: ShootingOptions::default(),
        }
    }
}

impl ClassifyOptions {
    /// Check the settings: a typed error naming the field, its value and what is allowed.
    pub fn validate(&self) -> Result<(), MotionError> {
        let bad = |name: &'static str, value: f64, allowed: &'static str| Err(MotionError::InvalidOption { name, value, allowed });
        for (name, v) in [("window_fraction", self.window_fraction), ("cycle_fraction", self.cycle_fraction)] {
            if !(v > 0.0 && v <= 1.0) {
                return bad(name, v, "a fraction in (0, 1]");
            }
        }
        for (name, v) in [
            ("angle_tolerance", self.angle_tolerance),
            ("velocity_tolerance", self.velocity_tolerance),
            ("rate_tolerance", self.rate_tolerance),
            ("field_tolerance", self.field_tolerance),
            ("glide_roll_tolerance", self.glide_roll_tolerance),
            ("glide_rate_tolerance", self.glide_rate_tolerance),
            ("period_tolerance", self.period_tolerance),
            ("amplitude_tolerance", self.amplitude_tolerance),
        ] {
            if !(v > 0.0 && v < 1.0) {
                return bad(name, v, "a number in (0, 1)");
            }
        }
        if !(2..=1000).contains(&self.min_cycles) {
            return bad("min_cycles", self.min_cycles as f64, "an integer from 2 to 1000");
        }
        self.shooting.validate().map_err(MotionError::Shooting)
    }
}

/// Spread (max − min) of the reduced states over a window.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Spread {
    /// Of φ and θ, the larger (rad).
    #[cfg_attr(feature = "serde", serde(rename = "angle_deg", serialize_with = "crate::units::serial::deg"))]
    pub angle: f64,
    /// Of v1, v2, v3, the largest (m/s).
    #[cfg_attr(feature = "serde", serde(rename = "velocity_m_s"))]
    pub velocity: f64,
    /// Of ω1, ω2, ω3, the largest (rad/s).
    #[cfg_attr(feature = "serde", serde(rename = "rate_rad_s"))]
    pub rate: f64,
}

/// A steady motion: the reduced states settled.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Steady {
    /// Pitch θ, roll φ (rad) at the last sample.
    #[cfg_attr(feature = "serde", serde(rename = "theta_deg", serialize_with = "crate::units::serial::deg"))]
    pub theta: f64,
    #[cfg_attr(feature = "serde", serde(rename = "phi_deg", serialize_with = "crate::units::serial::deg"))]
    pub phi: f64,
    /// Speed (m/s).
    #[cfg_attr(feature = "serde", serde(rename = "V_m_s"))]
    pub speed: f64,
    /// Rate about the inertial vertical, ω·Rᵀk (rad/s), as `w3` of a spiral.
    #[cfg_attr(feature = "serde", serde(rename = "w3_rad_s"))]
    pub w3: f64,
    /// The reduced state at the last sample (φ, θ rad; v m/s; ω rad/s): a start for Newton.
    pub state: [f64; 8],
    /// From this time on (s) every reduced state stays within its steady tolerance of its
    /// final value.
    #[cfg_attr(feature = "serde", serde(rename = "settled_at_s"))]
    pub settled_at: f64,
    /// Spread over the final window.
    pub spread: Spread,
    /// Max-norm of the reduced field at the last sample.
    pub field_norm: f64,
}

/// Mean or amplitude of (φ, θ, V).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Triple {
    #[cfg_attr(feature = "serde", serde(rename = "phi_deg", serialize_with = "crate::units::serial::deg"))]
    pub phi: f64,
    #[cfg_attr(feature = "serde", serde(rename = "theta_deg", serialize_with = "crate::units::serial::deg"))]
    pub theta: f64,
    #[cfg_attr(feature = "serde", serde(rename = "V_m_s"))]
    pub speed: f64,
}

/// A limit cycle.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Periodic {
    /// Mean period of the complete cycles in the cycle window (s).
    #[cfg_attr(feature = "serde", serde(rename = "period_s"))]
    pub period: f64,
    /// Half peak-to-peak of φ, θ (rad) and V (m/s), averaged over those cycles.
    pub amplitude: Triple,
    /// Mean values over those cycles.
    pub mean: Triple,
    /// Cycles (section crossings − 1) seen in the cycle window.
    pub cycles: usize,
    /// (max − min)/mean of the compared periods.
    pub period_spread: f64,
    /// Which variable defines the section: "phi" or "theta".
    pub section: &'static str,
    /// The periodic orbit by shooting from the last crossing, if the shooting converged.
    pub orbit: Option<PeriodicOrbit>,
    /// Why the shooting failed (`orbit` is `None`).
    #[cfg_attr(feature = "serde", serde(serialize_with = "serial::error_message"))]
    pub shooting_failure: Option<ShootingError>,
}

/// Rolling over (roll past ±180°) or pitching over (pitch past ±90°).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Tumbling {
    /// Time of the first roll-over or pitch-over (s).
    #[cfg_attr(feature = "serde", serde(rename = "first_roll_over_s"))]
    pub first_roll_over: f64,
    /// Roll-overs over the whole run: crossings of the unwrapped roll through odd multiples of π.
    pub roll_overs: usize,
    /// Pitch-overs over the whole run: crossings of the extended pitch through π/2 + kπ.
    pub pitch_overs: usize,
    /// Roll-overs and pitch-overs within the cycle window.
    pub overs_in_window: usize,
    /// Mean speed from the first roll-over or pitch-over to the end of the run (m/s).
    #[cfg_attr(feature = "serde", serde(rename = "mean_speed_m_s"))]
    pub mean_speed: f64,
}

/// One quantity that was still changing when the run ended. Serialized with its unit, the
/// angle in degrees: `{"quantity": "angle", "unit": "deg", "value": …, "tolerance": …}`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Change {
    /// "angle" (rad), "velocity" (m/s), "rate" (rad/s), "field" (max-norm of the reduced
    /// field) or "growth" (1/s: the largest real part of the linearisation at the last sample
    /// of a run that rests near an unstable steady motion; tolerance 0).
    pub quantity: &'static str,
    /// Its spread over the final window (the field: its norm at the last sample).
    pub value: f64,
    pub tolerance: f64,
}

impl Change {
    /// The unit it is shown in and the factor from the SI value held: angles in degrees
    /// (docs/output-conventions.md), the field norm without a unit.
    pub fn unit(&self) -> (&'static str, f64) {
        match self.quantity {
            "angle" => ("deg", 1f64.to_degrees()),
            "velocity" => ("m/s", 1.0),
            "rate" => ("rad/s", 1.0),
            "growth" => ("1/s", 1.0),
            _ => ("", 1.0),
        }
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for Change {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let (unit, k) = self.unit();
        let mut m = s.serialize_map(Some(4))?;
        m.serialize_entry("quantity", self.quantity)?;
        m.serialize_entry("unit", unit)?;
        m.serialize_entry("value", &(self.value * k))?;
        m.serialize_entry("tolerance", &(self.tolerance * k))?;
        m.end()
    }
}

/// No steady state, cycle or tumbling within the run.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct NotSettled {
    /// The quantities above their steady tolerances.
    pub changing: Vec<Change>,
    /// Poincaré-section crossings in the cycle window.
    pub crossings: usize,
    /// (max − min)/mean of the last periods compared, if there were enough crossings.
    pub period_spread: Option<f64>,
    /// Largest (max − min)/mean of the compared amplitudes of φ, θ and V, if there were enough crossings.
    pub amplitude_spread: Option<f64>,
}

/// The long-time motion of a trajectory at constant controls.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(tag = "class", rename_all = "snake_case"))]
pub enum MotionClass {
    /// Steady spiral: the reduced states settled with a non-zero roll or turn rate.
    SteadySpiral(Steady),
    /// Steady straight glide: settled with φ ≈ 0 and ω3 ≈ 0.
    SteadyGlide(Steady),
    /// A limit cycle in roll, pitch and speed (boxed: it carries the orbit's monodromy).
    Periodic(Box<Periodic>),
    /// Roll past ±180° or pitch past ±90°.
    Tumbling(Tumbling),
    /// None of the above within the run.
    NotSettled(NotSettled),
}

impl MotionClass {
    /// Short name: "steady spiral", "steady glide", "periodic", "tumbling", "not settled".
    pub fn name(&self) -> &'static str {
        match self {
            MotionClass::SteadySpiral(_) => "steady spiral",
            MotionClass::SteadyGlide(_) => "steady glide",
            MotionClass::Periodic(_) => "periodic",
            MotionClass::Tumbling(_) => "tumbling",
            MotionClass::NotSettled(_) => "not settled",
        }
    }
}

/// Why a trajectory could not be classified.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MotionError {
    #[error("invalid classification option {name} = {value}: must be {allowed}")]
    InvalidOption { name: &'static str, value: f64, allowed: &'static str },
    #[error("invalid shooting options: {0}")]
    Shooting(#[source] ShootingError),
    #[error("the trajectory is too short to classify: {samples} samples over {duration} s (at least {needed} samples in the final window needed)")]
    TooShort { samples: usize, duration: f64, needed: usize },
    #[error("the controls change at t = {t} s ({control}): the motion is classified at constant controls only")]
    ControlsChange { t: f64, control: &'static str },
    #[error("the trajectory has a non-finite state at t = {t} s")]
    NonFinite { t: f64 },
    #[error("simulation failed: {0}")]
    Simulation(#[source] SimError),
}

/// The fewest samples the final window must hold.
pub const MIN_WINDOW_SAMPLES: usize = 10;

/// The trajectory as reduced states and a continuous attitude.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Times (s).
    pub t: Vec<f64>,
    /// Reduced states (φ, θ in the Euler convention of eq 3.1, θ ∈ [−π/2, π/2]).
    pub s: Vec<[f64; 8]>,
    /// Roll followed continuously (rad): no jumps of 2π, and across a pitch-over the other
    /// Euler branch (φ + π, π − θ, ψ + π) of the same attitude.
    pub roll: Vec<f64>,
    /// Pitch followed continuously on that branch (rad): beyond ±π/2 after a pitch-over.
    pub pitch: Vec<f64>,
    /// Speed (m/s).
    pub speed: Vec<f64>,
}

/// Nearest value `x + k·2π` to `target`.
fn nearest_turn(x: f64, target: f64) -> f64 {
    x + TAU * ((target - x) / TAU).round()
}

impl Track {
    /// The reduced states and continuous attitude of a trajectory.
    pub fn of(traj: &Trajectory) -> Result<Track, MotionError> {
        let n = traj.samples.len();
        let mut tr = Track { t: Vec::with_capacity(n), s: Vec::with_capacity(n), roll: Vec::with_capacity(n), pitch: Vec::with_capacity(n), speed: Vec::with_capacity(n) };
        for (i, smp) in traj.samples.iter().enumerate() {
            if !smp.state.iter().all(|x| x.is_finite()) {
                return Err(MotionError::NonFinite { t: smp.t });
            }
            let d = derived(&smp.state);
            let x = &smp.state;
            let s = [d.phi, d.theta, x[7], x[8], x[9], x[10], x[11], x[12]];
            let (roll, pitch) = if i == 0 {
                (d.phi, d.theta)
            } else {
                let (r0, p0) = (tr.roll[i - 1], tr.pitch[i - 1]);
                let a = (nearest_turn(d.phi, r0), nearest_turn(d.theta, p0));
                let b = (nearest_turn(d.phi + PI, r0), nearest_turn(PI - d.theta, p0));
                let dist = |c: (f64, f64)| (c.0 - r0).powi(2) + (c.1 - p0).powi(2);
                if dist(b) < dist(a) {
                    b
                } else {
                    a
                }
            };
            tr.t.push(smp.t);
            tr.s.push(s);
            tr.roll.push(roll);
            tr.pitch.push(pitch);
            tr.speed.push(d.speed);
        }
        Ok(tr)
    }

    /// Index of the first sample at or after time `t0`.
    fn index_from(&self, t0: f64) -> usize {
        self.t.partition_point(|&t| t < t0)
    }
}

/// Crossings of `x` through the levels `offset + k·step` between samples `from..`: their
/// count and the interpolated time of the first.
fn level_crossings(t: &[f64], x: &[f64], offset: f64, step: f64, from: usize) -> (usize, Option<f64>) {
    let mut count = 0usize;
    let mut first = None;
    let cell = |v: f64| ((v - offset) / step).floor();
    for i in from.max(1)..x.len() {
        let (c0, c1) = (cell(x[i - 1]), cell(x[i]));
        if c0 != c1 {
            count += (c1 - c0).abs() as usize;
            if first.is_none() {
                let level = offset + step * c0.max(c1);
                let f = ((level - x[i - 1]) / (x[i] - x[i - 1])).clamp(0.0, 1.0);
                first = Some(t[i - 1] + f * (t[i] - t[i - 1]));
            }
        }
    }
    (count, first)
}

fn spread(v: impl Iterator<Item = f64>) -> f64 {
    let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x), hi.max(x)));
    hi - lo
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// Rate about the inertial vertical, ω·Rᵀk, Rᵀk = (−sin θ, sin φ cos θ, cos φ cos θ) (eq 5.1).
fn vertical_rate(s: &[f64; 8]) -> f64 {
    let (sf, cf) = s[0].sin_cos();
    let (st, ct) = s[1].sin_cos();
    -st * s[5] + sf * ct * s[6] + cf * ct * s[7]
}

/// Result of the section analysis in the cycle window.
struct Cycles {
    crossings: Vec<(f64, usize)>,
    section: &'static str,
    /// Over the last `min_cycles` cycles, when there are enough.
    compared: Option<Compared>,
}

struct Compared {
    period: f64,
    period_spread: f64,
    amplitude: Triple,
    mean: Triple,
    /// Largest relative spread of the amplitudes; and whether all pass with the floors.
    amplitude_spread: f64,
    amplitudes_agree: bool,
}

fn cycles(tr: &Track, from: usize, o: &ClassifyOptions) -> Cycles {
    let n = tr.t.len();
    let phi_spread = spread(tr.roll[from..].iter().copied());
    let theta_spread = spread(tr.pitch[from..].iter().copied());
    let (section, x): (&'static str, &[f64]) = if phi_spread >= theta_spread { ("phi", &tr.roll) } else { ("theta", &tr.pitch) };
    let mean = x[from..].iter().sum::<f64>() / (n - from) as f64;
    // upward crossings of the mean, interpolated; the index is the sample just after
    let mut crossings = Vec::new();
    for i in (from + 1)..n {
        if x[i - 1] < mean && x[i] >= mean {
            let f = (mean - x[i - 1]) / (x[i] - x[i - 1]);
            crossings.push((tr.t[i - 1] + f * (tr.t[i] - tr.t[i - 1]), i));
        }
    }
    let k = o.min_cycles;
    let compared = (crossings.len() > k).then(|| {
        // every complete cycle of the window: a slowly decaying (or growing) oscillation
        // shows as a drift of its amplitude across the window
        let last = &crossings[..];
        let k = last.len() - 1;
        let periods: Vec<f64> = last.windows(2).map(|w| w[1].0 - w[0].0).collect();
        let pm = periods.iter().sum::<f64>() / k as f64;
        let period_spread = spread(periods.iter().copied()) / pm;
        // per-cycle amplitude (half peak-to-peak) and mean of φ, θ, V
        let per_cycle: Vec<([f64; 3], [f64; 3])> = last
            .windows(2)
            .map(|w| {
                let (a, b) = (w[0].1, w[1].1);
                let vars: [&[f64]; 3] = [&tr.roll[a..b], &tr.pitch[a..b], &tr.speed[a..b]];
                let amp = vars.map(|v| 0.5 * spread(v.iter().copied()));
                let mean = vars.map(|v| v.iter().sum::<f64>() / v.len().max(1) as f64);
                (amp, mean)
            })
            .collect();
        let floors = [o.angle_tolerance, o.angle_tolerance, o.velocity_tolerance];
        let mut amplitude = [0.0; 3];
        let mut mean_v = [0.0; 3];
        let mut amplitude_spread = 0.0f64;
        let mut agree = true;
        for j in 0..3 {
            let a: Vec<f64> = per_cycle.iter().map(|c| c.0[j]).collect();
            amplitude[j] = a.iter().sum::<f64>() / k as f64;
            mean_v[j] = per_cycle.iter().map(|c| c.1[j]).sum::<f64>() / k as f64;
            let sp = spread(a.iter().copied());
            if amplitude[j] > 0.0 {
                amplitude_spread = amplitude_spread.max(sp / amplitude[j]);
            }
            // the section variable must oscillate by more than its steady tolerance; another
            // variable oscillating by less needs no agreement
            let is_section = j < 2 && (j == 0) == (section == "phi");
            let within = sp <= o.amplitude_tolerance * amplitude[j];
            agree &= if is_section { amplitude[j] >= floors[j] && within } else { amplitude[j] < floors[j] || within };
        }
        let t = |v: [f64; 3]| Triple { phi: v[0], theta: v[1], speed: v[2] };
        Compared { period: pm, period_spread, amplitude: t(amplitude), mean: t(mean_v), amplitude_spread, amplitudes_agree: agree }
    });
    Cycles { crossings, section, compared }
}

/// Classify the long-time motion of `traj`, simulated with `model` at constant controls.
///
/// The controls are read from the trajectory's samples (the controls acting on the body);
/// they must be the same at every sample of the cycle window, else
/// [`MotionError::ControlsChange`].
pub fn classify(model: &Model, traj: &Trajectory, opts: &ClassifyOptions) -> Result<MotionClass, MotionError> {
    opts.validate()?;
    let tr = Track::of(traj)?;
    let n = tr.t.len();
    let (t0, t_end) = match (tr.t.first(), tr.t.last()) {
        (Some(&a), Some(&b)) => (a, b),
        _ => return Err(MotionError::TooShort { samples: 0, duration: 0.0, needed: MIN_WINDOW_SAMPLES }),
    };
    let span = t_end - t0;
    let w_from = tr.index_from(t_end - opts.window_fraction * span);
    let c_from = tr.index_from(t_end - opts.cycle_fraction * span).min(w_from);
    if n - w_from < MIN_WINDOW_SAMPLES || n - c_from < MIN_WINDOW_SAMPLES {
        return Err(MotionError::TooShort { samples: n, duration: span, needed: MIN_WINDOW_SAMPLES });
    }
    // constant controls over the analysed part
    let u = traj.samples[n - 1].controls;
    for smp in &traj.samples[c_from..] {
        let c = smp.controls;
        for (name, a, b) in [("m0", c.m0, u.m0), ("r_p1", c.r_p1, u.r_p1), ("tail", c.tail, u.tail)] {
            if (a - b).abs() > 1e-12 * b.abs().max(1e-3) {
                return Err(MotionError::ControlsChange { t: smp.t, control: name });
            }
        }
    }
    let u = Controls::new(u.m0, u.r_p1, u.tail);

    // 1. steady
    let win = &tr.s[w_from..];
    let sp = |idx: &[usize]| idx.iter().map(|&j| spread(win.iter().map(|s| s[j]))).fold(0.0f64, f64::max);
    let spread_now = Spread { angle: sp(&[0, 1]), velocity: sp(&[2, 3, 4]), rate: sp(&[5, 6, 7]) };
    let last = tr.s[n - 1];
    let field_norm = max_abs(&attitude_velocity_field(model, &last, u));
    // a run that rests near a linearly unstable steady motion (a weakly unstable focus past a
    // Hopf point) has not settled: it will leave it. The largest real part of the reduced
    // field's linearisation at the last sample, when the run looks steady.
    let quiet = spread_now.angle < opts.angle_tolerance && spread_now.velocity < opts.velocity_tolerance && spread_now.rate < opts.rate_tolerance && field_norm < opts.field_tolerance;
    let growth = if quiet { crate::stability::assess(&crate::stability::linearise(model, &last, &u)).map(|st| st.spectral_abscissa).unwrap_or(f64::NAN) } else { f64::NEG_INFINITY };
    let checks = [
        ("angle", spread_now.angle, opts.angle_tolerance),
        ("velocity", spread_now.velocity, opts.velocity_tolerance),
        ("rate", spread_now.rate, opts.rate_tolerance),
        ("field", field_norm, opts.field_tolerance),
        ("growth", growth, 0.0),
    ];
    if checks.iter().all(|&(_, v, tol)| v < tol) {
        // last sample at which some state is outside its tolerance of the final value
        let tol = [opts.angle_tolerance, opts.angle_tolerance, opts.velocity_tolerance, opts.velocity_tolerance, opts.velocity_tolerance, opts.rate_tolerance, opts.rate_tolerance, opts.rate_tolerance];
        let outside = (0..n).rev().find(|&i| (0..8).any(|j| (tr.s[i][j] - last[j]).abs() > tol[j]));
        let settled_at = outside.map_or(t0, |i| tr.t[(i + 1).min(n - 1)]);
        let w3 = vertical_rate(&last);
        let steady = Steady { theta: last[1], phi: last[0], speed: tr.speed[n - 1], w3, state: last, settled_at, spread: spread_now, field_norm };
        let glide = last[0].abs() < opts.glide_roll_tolerance && w3.abs() < opts.glide_rate_tolerance;
        return Ok(if glide { MotionClass::SteadyGlide(steady) } else { MotionClass::SteadySpiral(steady) });
    }

    // roll-overs (odd multiples of π) and pitch-overs (π/2 + kπ), in the run and the window
    let (rolls, first_roll) = level_crossings(&tr.t, &tr.roll, PI, TAU, 1);
    let (pitches, first_pitch) = level_crossings(&tr.t, &tr.pitch, FRAC_PI_2, PI, 1);
    let (rolls_w, _) = level_crossings(&tr.t, &tr.roll, PI, TAU, c_from + 1);
    let (pitches_w, _) = level_crossings(&tr.t, &tr.pitch, FRAC_PI_2, PI, c_from + 1);
    let tumbling = || {
        let first = match (first_roll, first_pitch) {
            (Some(a), Some(b)) => a.min(b),
            (Some(a), None) | (None, Some(a)) => a,
            (None, None) => t_end,
        };
        let from = tr.index_from(first).min(n - 1);
        let mean_speed = tr.speed[from..].iter().sum::<f64>() / (n - from) as f64;
        MotionClass::Tumbling(Tumbling { first_roll_over: first, roll_overs: rolls, pitch_overs: pitches, overs_in_window: rolls_w + pitches_w, mean_speed })
    };
    // 2. tumbling within the cycle window
    if rolls_w + pitches_w > 0 {
        return Ok(tumbling());
    }
    // 3. periodic
    let cy = cycles(&tr, c_from, opts);
    if let Some(c) = &cy.compared {
        if c.period_spread <= opts.period_tolerance && c.amplitudes_agree {
            let &(_, i) = cy.crossings.last().expect("more than min_cycles crossings");
            let (orbit, shooting_failure) = match periodic::shoot(model, &u, &tr.s[i], c.period, &opts.shooting) {
                Ok(o) => (Some(o), None),
                Err(e) => (None, Some(e)),
            };
            return Ok(MotionClass::Periodic(Box::new(Periodic {
                period: c.period,
                amplitude: c.amplitude,
                mean: c.mean,
                cycles: cy.crossings.len() - 1,
                period_spread: c.period_spread,
                section: cy.section,
                orbit,
                shooting_failure,
            })));
        }
    }
    // 4. tumbling earlier in the run
    if rolls + pitches > 0 {
        return Ok(tumbling());
    }
    // 5. not settled
    Ok(MotionClass::NotSettled(NotSettled {
        changing: checks.iter().filter(|&&(_, v, tol)| !(v < tol)).map(|&(q, value, tolerance)| Change { quantity: q, value, tolerance }).collect(),
        crossings: cy.crossings.len(),
        period_spread: cy.compared.as_ref().map(|c| c.period_spread),
        amplitude_spread: cy.compared.as_ref().map(|c| c.amplitude_spread),
    }))
}

/// Simulate at constant `controls` for `duration` seconds from `initial` (default
/// [`InitialState::dissertation_spiral_start`]) with the default simulation settings
/// (0.1 s samples, rtol 1e-8), and classify the motion.
pub fn settle(sim: &Simulator, controls: Controls, initial: Option<&InitialState>, duration: f64, opts: &ClassifyOptions) -> Result<MotionClass, MotionError> {
    opts.validate()?;
    let init = initial.copied().unwrap_or_else(InitialState::dissertation_spiral_start);
    let cfg = SimConfig { duration, ..SimConfig::default() };
    let traj = sim.simulate(&init, &super::ControlSchedule::constant(controls), &cfg).map_err(MotionError::Simulation)?;
    classify(&sim.model, &traj, opts)
}

/// The long-time motion of a run as a summary reports it: classified only when the
/// commanded controls are constant over the run.
#[derive(Debug, Clone, PartialEq)]
pub enum LongTimeMotion {
    Classified(MotionClass),
    /// The schedule changes a control during the run: not classified.
    ControlsChange,
    /// Constant controls, but the trajectory could not be classified (too short, …).
    Failed(MotionError),
}

/// The motion class of `traj`, simulated under `schedule`, when every control of the
/// schedule is constant (one value at all its points); see [`classify`].
pub fn long_time_motion(model: &Model, traj: &Trajectory, schedule: &super::ControlSchedule, opts: &ClassifyOptions) -> LongTimeMotion {
    let constant = |s: &super::Schedule| s.knots().windows(2).all(|w| w[0].1 == w[1].1);
    if !(constant(&schedule.m0) && constant(&schedule.r_p1) && constant(&schedule.tail)) {
        return LongTimeMotion::ControlsChange;
    }
    match classify(model, traj, opts) {
        Ok(c) => LongTimeMotion::Classified(c),
        Err(e) => LongTimeMotion::Failed(e),
    }
}

/// `{"class": …}` of the motion class; otherwise `{"class": "not_classified", "reason": …}`.
#[cfg(feature = "serde")]
impl serde::Serialize for LongTimeMotion {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(serde::Serialize)]
        struct Not<'a> {
            class: &'static str,
            reason: &'a str,
        }
        match self {
            LongTimeMotion::Classified(c) => c.serialize(s),
            LongTimeMotion::ControlsChange => Not { class: "not_classified", reason: "controls change" }.serialize(s),
            LongTimeMotion::Failed(e) => Not { class: "not_classified", reason: &e.to_string() }.serialize(s),
        }
    }
}

#[cfg(feature = "serde")]
mod serial {
    use serde::Serializer;

    pub fn error_message<S: Serializer, E: std::fmt::Display>(e: &Option<E>, s: S) -> Result<S::Ok, S::Error> {
        match e {
            Some(e) => s.serialize_str(&e.to_string()),
            None => s.serialize_none(),
        }
    }
}
