//! The sagittal closed loop in time (§6.2.3, §6.3): the plant (6.6)–(6.9) with the
//! first-order actuator, a controller and optionally the observer running at a fixed sample
//! rate on sampled, optionally noisy, pitch measurements; metrics of each run.
//!
//! Timing per sample t_k = k·T (T = `sample_period`):
//!
//! 1. the pitch is measured, θ_m = θ_g + α + v_k with v_k ~ N(0, σ²) (seeded);
//! 2. the observer (if any) takes θ_m and the command applied over [t_{k−1}, t_k] and
//!    returns x̂(t_k);
//! 3. the controller is given (V, θ_g) — true values, or the estimate
//!    ([`Feedback::Observer`]) — and returns u_k, held over [t_k, t_{k+1}];
//! 4. the plant and the actuator lag δ̇ = (u_k − δ)/τ are integrated to t_{k+1} by
//!    Dormand–Prince 5(4) ([`crate::sim::dopri`]), with the sample times as breakpoints.
//!
//! The actuator starts at δ = 0 (the neutral control surface). The integrated absolute
//! error ∫|θ_g − θ_ge| dt is an extra integrator state, so it is as accurate as the
//! trajectory; the other metrics are read at the sample times (settling time interpolated
//! linearly between the two samples around the last exit from the band).

use nalgebra::SVector;

use super::model::{Equilibrium, SagittalModel};
use super::noise::GaussianNoise;
use super::observer::{design, ObserverDesign, ObserverSettings};
use super::SagittalError;
use crate::control::glide::{GlideController, GlideMeasurement};
use crate::control::observer::{ObserverModel, OutputObserver};
use crate::sim::dopri::{Dopri5, DopriOptions};

/// What the controller is fed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum Feedback {
    /// The true (V, θ_g) at the sample time (full-state feedback, as in §6.2.3 and Figs 6.5–6.6).
    TrueState,
    /// The observer's estimate (needs an observer).
    Observer,
}

/// The band a settling time refers to.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum SettleBand {
    /// A fraction of the initial glide-angle error |θ_g(0) − θ_ge| (e.g. 0.02 for 2 %).
    Relative(f64),
    /// An absolute band on |θ_g − θ_ge| (rad).
    Absolute(f64),
}

/// Settings of one closed-loop run.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RunSettings {
    /// Initial (V, θ_g, α, ω2) (m/s, rad, rad, rad/s).
    pub initial: [f64; 4],
    /// Duration (s).
    pub duration: f64,
    /// Sample period of measurement, observer and controller (s).
    pub sample_period: f64,
    /// Standard deviation of the Gaussian noise added to each pitch sample (rad).
    pub noise_std: f64,
    /// Seed of the noise.
    pub seed: u64,
    /// Run the observer of §6.3 with these weights beside the controller.
    pub observer: Option<ObserverSettings>,
    /// The observer's initial estimate; `None`: the open-loop equilibrium.
    pub observer_initial: Option<[f64; 4]>,
    /// What the controller sees.
    pub feedback: Feedback,
    /// Band of the settling time.
    pub settle_band: SettleBand,
    /// Observer errors are summarised over t ≥ `transient` (s).
    pub transient: f64,
    /// Integrator tolerances.
    pub integrator: DopriOptions,
}

impl RunSettings {
    /// The scenario of §6.2.3: from V = 0.2 m/s, θ_g = −35°, α = 1°, ω2 = 0 for 60 s; samples
    /// at 50 Hz (the sample rate of the robot in §6.4.1; the dissertation's Simulink runs do
    /// not state one); no noise, no observer, full-state feedback; settling band 2 % of the
    /// initial glide-angle error; observer errors after 10 s.
    pub fn dissertation() -> Self {
        RunSettings {
            initial: [0.2, (-35f64).to_radians(), 1f64.to_radians(), 0.0],
            duration: 60.0,
            sample_period: 0.02,
            noise_std: 0.0,
            seed: 1,
            observer: None,
            observer_initial: None,
            feedback: Feedback::TrueState,
            settle_band: SettleBand::Relative(0.02),
            transient: 10.0,
            integrator: DopriOptions { rtol: 1e-9, atol: 1e-12, ..Default::default() },
        }
    }

    /// Check ranges.
    pub fn validate(&self) -> Result<(), SagittalError> {
        let bad = |field, value, allowed| Err(SagittalError::InvalidSetting { field, value, allowed });
        if !(self.initial[0] > 0.0 && self.initial[0].is_finite()) {
            return bad("initial V", self.initial[0], "must be positive (m/s)");
        }
        if let Some(&v) = self.initial.iter().find(|v| !v.is_finite()) {
            return bad("initial state", v, "must be finite");
        }
        if !(self.duration > 0.0 && self.duration.is_finite()) {
            return bad("duration", self.duration, "must be positive and finite (s)");
        }
        if !(self.sample_period > 0.0 && self.sample_period <= self.duration) {
            return bad("sample_period", self.sample_period, "must be positive and not longer than the duration (s)");
        }
        if self.duration / self.sample_period > 5.0e6 {
            return bad("sample_period", self.sample_period, "gives more than 5,000,000 samples; use a longer period or a shorter run");
        }
        if !(self.noise_std >= 0.0 && self.noise_std.is_finite()) {
            return bad("noise_std", self.noise_std, "must be finite and ≥ 0 (rad)");
        }
        match self.settle_band {
            SettleBand::Relative(r) if !(r > 0.0 && r.is_finite()) => return bad("settle_band", r, "a relative band must be positive"),
            SettleBand::Absolute(b) if !(b > 0.0 && b.is_finite()) => return bad("settle_band", b, "an absolute band must be positive (rad)"),
            _ => {}
        }
        if !(self.transient >= 0.0 && self.transient.is_finite()) {
            return bad("transient", self.transient, "must be finite and ≥ 0 (s)");
        }
        if self.feedback == Feedback::Observer && self.observer.is_none() {
            return bad("feedback", 0.0, "observer feedback needs an observer (give observer settings)");
        }
        if let Some(o) = &self.observer {
            o.validate()?;
        }
        Ok(())
    }
}

/// One recorded sample (at a sample time).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RunSample {
    /// Time (s).
    pub t: f64,
    /// True (V, θ_g, α, ω2).
    pub x: [f64; 4],
    /// The command u_k computed at this sample (rad).
    pub u_command: f64,
    /// The actuator's output δ (the u_δ acting on the plant) at this time (rad).
    pub u_actual: f64,
    /// The measured pitch θ_m (rad), noise included.
    pub pitch_measured: f64,
    /// The observer's estimate at this time, if an observer runs.
    pub estimate: Option<[f64; 4]>,
}

/// Performance of a run, on the true glide angle.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Metrics {
    /// The settling band on |θ_g − θ_ge| (rad).
    pub band: f64,
    /// Time after which |θ_g − θ_ge| stays within the band (s); `None`: not settled by the end.
    pub settling_time: Option<f64>,
    /// Largest excursion past θ_ge on the side opposite to the initial error (rad, ≥ 0).
    pub overshoot: f64,
    /// The overshoot in % of the initial error |θ_g(0) − θ_ge|.
    pub overshoot_percent: f64,
    /// max |u_k| of the commands (rad).
    pub peak_command: f64,
    /// max |δ| of the actuator output (rad).
    pub peak_actual: f64,
    /// ∫|θ_g − θ_ge| dt over the run (rad·s).
    pub iae: f64,
    /// θ_g(0) − θ_ge (rad).
    pub initial_error: f64,
    /// θ_g(end) − θ_ge (rad).
    pub final_error: f64,
}

/// How well the observer tracked, over t ≥ `transient`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ObserverMetrics {
    /// Start of the window (s).
    pub transient: f64,
    /// RMS of θ̂_g − θ_g (rad).
    pub rms_glide_angle: f64,
    /// max |θ̂_g − θ_g| (rad).
    pub max_glide_angle: f64,
    /// RMS of V̂ − V (m/s).
    pub rms_speed: f64,
    /// RMS of the measurement noise actually drawn, θ_m − θ (rad).
    pub rms_noise: f64,
    /// Number of samples in the window.
    pub samples: usize,
}

/// The result of one run.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Run {
    /// The controller's name.
    pub controller: String,
    pub settings: RunSettings,
    /// The open-loop equilibrium the errors refer to.
    pub equilibrium: Equilibrium,
    pub samples: Vec<RunSample>,
    pub metrics: Metrics,
    pub observer_design: Option<ObserverDesign>,
    pub observer_metrics: Option<ObserverMetrics>,
    /// Integrator steps accepted.
    pub steps: u64,
}

/// Plant with actuator and IAE: y = (V, θ_g, α, ω2, δ, ∫|θ_g − θ_ge|).
fn plant(model: &SagittalModel, tau: f64, u: f64, theta_ge: f64, y: &SVector<f64, 6>) -> SVector<f64, 6> {
    let f = model.field_f64(&[y[0], y[1], y[2], y[3]], y[4]);
    let d = if tau > 0.0 { (u - y[4]) / tau } else { 0.0 };
    SVector::from([f[0], f[1], f[2], f[3], d, (y[1] - theta_ge).abs()])
}

/// Run `controller` on `model` from `settings.initial`; errors refer to the open-loop
/// equilibrium `eq`. The controller is reset first.
pub fn simulate(model: &SagittalModel, eq: &Equilibrium, controller: &mut dyn GlideController, settings: &RunSettings) -> Result<Run, SagittalError> {
    settings.validate()?;
    controller.reset();
    let s = settings;
    let tau = model.p.actuator_tau;
    let theta_ge = eq.x[1];
    let dt = s.sample_period;
    let n = (s.duration / dt).round().max(1.0) as usize;
    let mut noise = GaussianNoise::new(s.seed, s.noise_std);
    let (observer_design, mut observer) = match &s.observer {
        Some(o) => {
            let d = design(model, eq, o)?;
            let obs = d.observer(*model, s.observer_initial.unwrap_or(eq.x), observer_max_step(dt))?;
            (Some(d), Some(obs))
        }
        None => (None, None),
    };
    let x0 = s.initial;
    let y0 = SVector::from([x0[0], x0[1], x0[2], x0[3], 0.0, 0.0]);
    let f0 = |_t: f64, y: &SVector<f64, 6>| plant(model, tau, 0.0, theta_ge, y);
    let mut ig = Dopri5::new(&f0, 0.0, y0, s.integrator)?;
    let mut samples = Vec::with_capacity(n + 1);
    let mut u_prev = 0.0;
    for k in 0..=n {
        let t = k as f64 * dt;
        let y = *ig.y();
        let x = [y[0], y[1], y[2], y[3]];
        let pitch = model.output(&x) + noise.sample();
        let estimate = match observer.as_mut() {
            Some(o) => Some(o.update(t, pitch, u_prev)?),
            None => None,
        };
        let meas = match (s.feedback, estimate) {
            (Feedback::Observer, Some(e)) => GlideMeasurement { speed: e[0], glide_angle: e[1] },
            _ => GlideMeasurement { speed: x[0], glide_angle: x[1] },
        };
        let u = command(controller, &meas, t, tau, &mut ig)?;
        samples.push(RunSample { t, x, u_command: u, u_actual: ig.y()[4], pitch_measured: pitch, estimate });
        if k == n {
            break;
        }
        hold(model, tau, theta_ge, u, t, (k + 1) as f64 * dt, &mut ig)?;
        u_prev = u;
    }
    let iae = ig.y()[5];
    let metrics = metrics(&samples, theta_ge, s.settle_band, iae);
    let observer_metrics = observer.as_ref().map(|_| observer_metrics(&samples, s.transient));
    Ok(Run {
        controller: crate::control::description(controller),
        settings: *s,
        equilibrium: *eq,
        samples,
        metrics,
        observer_design,
        observer_metrics,
        steps: ig.stats.accepted,
    })
}

/// Step 3 of a sample: the controller's command u_k from `meas` at t_k; with an ideal
/// actuator (τ = 0) the surface takes it at once.
fn command(controller: &mut dyn GlideController, meas: &GlideMeasurement, t: f64, tau: f64, ig: &mut Dopri5<6>) -> Result<f64, SagittalError> {
    let u = controller.update(meas, t);
    if !u.is_finite() {
        return Err(SagittalError::InvalidSetting { field: "controller output", value: u, allowed: "must be finite" });
    }
    if tau == 0.0 {
        ig.project(|y, _| y[4] = u);
    }
    Ok(u)
}

/// Step 4 of a sample: plant and actuator integrated from t_k to t_{k+1} with u_k held
/// (zero-order hold).
fn hold(model: &SagittalModel, tau: f64, theta_ge: f64, u: f64, t: f64, t_next: f64, ig: &mut Dopri5<6>) -> Result<(), SagittalError> {
    let f = |_t: f64, y: &SVector<f64, 6>| plant(model, tau, u, theta_ge, y);
    ig.project(|y, dy| *dy = f(t, y));
    while ig.t() < t_next {
        ig.step(&f, t_next)?;
    }
    if !(ig.y()[0] > 1e-6) {
        return Err(SagittalError::Stalled { t: ig.t(), speed: ig.y()[0] });
    }
    Ok(())
}

/// The state of the sampled loop at a sample time t_k, before the sample: the plant x_k
/// (V, θ_g, α, ω2) and the actuator's output δ_k (rad). A controller's own memory (the PI
/// integral) stays in the controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleState {
    pub x: [f64; 4],
    pub delta: f64,
}

/// One sample period of [`simulate`] with true-state feedback and no noise, from `state` at
/// t_k = `t`: the controller (in whatever state it is) is given the true (V, θ_g) at t_k,
/// its command u_k is held while plant and actuator are integrated to t_k + `period` —
/// the same steps 3–4, by the same code, as every sample of [`simulate`]. Returns the
/// state at t_{k+1} and u_k. This is the map `sagittal::sampled` linearises; its tests
/// differentiate this function numerically.
pub fn one_period(
    model: &SagittalModel,
    eq: &Equilibrium,
    controller: &mut dyn GlideController,
    state: &SampleState,
    t: f64,
    period: f64,
    integrator: DopriOptions,
) -> Result<(SampleState, f64), SagittalError> {
    let mut ig = period_start(model, eq, state, t, period, integrator)?;
    let (tau, theta_ge, x) = (model.p.actuator_tau, eq.x[1], state.x);
    let u = command(controller, &GlideMeasurement { speed: x[0], glide_angle: x[1] }, t, tau, &mut ig)?;
    hold(model, tau, theta_ge, u, t, t + period, &mut ig)?;
    let y = ig.y();
    Ok((SampleState { x: [y[0], y[1], y[2], y[3]], delta: y[4] }, u))
}

/// The integrator of plant, actuator and IAE positioned at a sample: state `state` at `t`.
fn period_start(model: &SagittalModel, eq: &Equilibrium, state: &SampleState, t: f64, period: f64, integrator: DopriOptions) -> Result<Dopri5<6>, SagittalError> {
    if !(period > 0.0 && period.is_finite()) {
        return Err(SagittalError::InvalidSetting { field: "sample_period", value: period, allowed: "must be positive and finite (s)" });
    }
    let (tau, theta_ge, x) = (model.p.actuator_tau, eq.x[1], state.x);
    let y0 = SVector::from([x[0], x[1], x[2], x[3], state.delta, 0.0]);
    let f0 = |_t: f64, y: &SVector<f64, 6>| plant(model, tau, 0.0, theta_ge, y);
    Ok(Dopri5::new(&f0, t, y0, integrator)?)
}

/// The largest RK4 sub-step of the observer between samples of period `period` (s): a
/// quarter period, at most 5 ms.
pub fn observer_max_step(period: f64) -> f64 {
    (period / 4.0).min(0.005)
}

/// [`one_period`] with observer feedback, as every sample of [`simulate`] runs it with
/// `Feedback::Observer` and no noise: at t_k = `t` the controller is given the estimate
/// (V̂, θ̂_g) of `estimate`; its command u_k is held while plant and actuator are integrated
/// to t_{k+1}; there the pitch is measured and the observer with gain `gain`, started from
/// `estimate` at t_k, is updated with it and with u_k. Returns the plant state and the
/// estimate at t_{k+1}, and u_k. The map `sagittal::sampled` linearises with `Fed::Observer`; its tests differentiate this function numerically.
#[allow(clippy::too_many_arguments)]
pub fn one_period_observed(
    model: &SagittalModel,
    eq: &Equilibrium,
    controller: &mut dyn GlideController,
    gain: [f64; 4],
    state: &SampleState,
    estimate: [f64; 4],
    t: f64,
    period: f64,
    integrator: DopriOptions,
) -> Result<(SampleState, [f64; 4], f64), SagittalError> {
    let mut ig = period_start(model, eq, state, t, period, integrator)?;
    let (tau, theta_ge, x) = (model.p.actuator_tau, eq.x[1], state.x);
    let mut observer = OutputObserver::new(*model, gain, estimate, observer_max_step(period))?;
    observer.update(t, model.output(&x), 0.0)?; // fixes the time origin only
    let u = command(controller, &GlideMeasurement { speed: estimate[0], glide_angle: estimate[1] }, t, tau, &mut ig)?;
    hold(model, tau, theta_ge, u, t, t + period, &mut ig)?;
    let y = ig.y();
    let x1 = [y[0], y[1], y[2], y[3]];
    let e1 = observer.update(t + period, model.output(&x1), u)?;
    Ok((SampleState { x: x1, delta: y[4] }, e1, u))
}

/// Settling time, overshoot, peak effort and IAE from the samples.
pub fn metrics(samples: &[RunSample], theta_ge: f64, band: SettleBand, iae: f64) -> Metrics {
    let err: Vec<f64> = samples.iter().map(|s| s.x[1] - theta_ge).collect();
    let e0 = err.first().copied().unwrap_or(0.0);
    let band = match band {
        SettleBand::Relative(r) => r * e0.abs(),
        SettleBand::Absolute(b) => b,
    };
    let last_out = err.iter().rposition(|e| e.abs() > band);
    let settling_time = match last_out {
        None => Some(0.0),
        Some(i) if i + 1 == err.len() => None,
        Some(i) => {
            // |e| crosses the band between samples i (outside) and i+1 (inside)
            let (a, b) = (err[i].abs(), err[i + 1].abs());
            let (ta, tb) = (samples[i].t, samples[i + 1].t);
            let w = if a > b { (a - band) / (a - b) } else { 1.0 };
            Some(ta + w.clamp(0.0, 1.0) * (tb - ta))
        }
    };
    let sign = if e0 < 0.0 { -1.0 } else { 1.0 };
    let overshoot = err.iter().map(|e| -sign * e).fold(0.0, f64::max);
    Metrics {
        band,
        settling_time,
        overshoot,
        overshoot_percent: if e0 != 0.0 { 100.0 * overshoot / e0.abs() } else { 0.0 },
        peak_command: samples.iter().map(|s| s.u_command.abs()).fold(0.0, f64::max),
        peak_actual: samples.iter().map(|s| s.u_actual.abs()).fold(0.0, f64::max),
        iae,
        initial_error: e0,
        final_error: err.last().copied().unwrap_or(0.0),
    }
}

fn rms(v: impl Iterator<Item = f64>) -> (f64, usize) {
    let (mut s, mut n) = (0.0, 0usize);
    for x in v {
        s += x * x;
        n += 1;
    }
    (if n > 0 { (s / n as f64).sqrt() } else { f64::NAN }, n)
}

/// Observer errors over t ≥ `transient`.
pub fn observer_metrics(samples: &[RunSample], transient: f64) -> ObserverMetrics {
    let window = || samples.iter().filter(move |s| s.t >= transient && s.estimate.is_some());
    let (rms_glide_angle, n) = rms(window().map(|s| s.estimate.map_or(0.0, |e| e[1]) - s.x[1]));
    let (rms_speed, _) = rms(window().map(|s| s.estimate.map_or(0.0, |e| e[0]) - s.x[0]));
    let (rms_noise, _) = rms(window().map(|s| s.pitch_measured - (s.x[1] + s.x[2])));
    let max_glide_angle = window().map(|s| (s.estimate.map_or(0.0, |e| e[1]) - s.x[1]).abs()).fold(0.0, f64::max);
    ObserverMetrics { transient, rms_glide_angle, max_glide_angle, rms_speed, rms_noise, samples: n }
}
