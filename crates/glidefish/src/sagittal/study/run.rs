//! Closed-loop runs of the Chapter 6 model (Figs 6.2–6.6, P/PI comparisons): the presets,
//! the controllers built from their specifications, the runs of
//! [`crate::sagittal::simulate`], each run's linear verdicts (continuous and sampled), and
//! the metrics rows `glidefish sagittal run` prints.
//!
//! A front end picks a [`Preset`] (or [`Preset::Custom`] with a list of
//! [`ControllerKind`]s), builds a [`RunRequest`] ([`RunRequest::preset`] gives the
//! dissertation's settings and the preset's defaults), overrides what its user gave, and
//! calls [`run`].

use crate::control::glide::GlideController;
use crate::control::passivity::PassivityController;
use crate::control::pid::{OpenLoop, PiController, PiGains};
use crate::sagittal::closed_loop::{analyse, p_law, passivity_design};
use crate::sagittal::observer::ObserverSettings;
use crate::sagittal::sampled::{self, Fed};
use crate::sagittal::simulate::{simulate, Feedback, Run, RunSettings};
use crate::sagittal::{pi_loop, Equilibrium, SagittalError, SagittalModel, SagittalParams};

/// K_Fδ of the figure presets (kg/m/rad): [`Preset::figure_k_fd`].
pub const FIGURE_K_FD: f64 = 2.95;

/// The preset runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum Preset {
    /// Fig. 6.2: open loop against passivity control (K_C = 2).
    Fig62,
    /// Figs 6.3–6.4: passivity control for several K_C (default 1, 2, 3, 5, 10).
    Fig6364,
    /// Figs 6.5–6.6: passivity control (K_C = 2, full-state feedback) with noisy pitch
    /// (variance 0.1 rad² per sample) and the observer of §6.3 beside it.
    Fig6566,
    /// Open loop, passivity (K_C = 2), P and PI side by side.
    PPi,
    /// The controllers given.
    Custom,
}

impl Preset {
    pub const ALL: [Preset; 5] = [Preset::Fig62, Preset::Fig6364, Preset::Fig6566, Preset::PPi, Preset::Custom];

    /// The preset's name (`fig-6.2`, `fig-6.3-6.4`, `fig-6.5-6.6`, `p-pi`, `custom`).
    pub fn name(self) -> &'static str {
        match self {
            Preset::Fig62 => "fig-6.2",
            Preset::Fig6364 => "fig-6.3-6.4",
            Preset::Fig6566 => "fig-6.5-6.6",
            Preset::PPi => "p-pi",
            Preset::Custom => "custom",
        }
    }

    /// K_Fδ (kg/m/rad) of a preset named after a figure, used when none is given: 2.95, the
    /// misplaced-decimal reading of §6.2.3 under which the figures' claims hold (with the
    /// printed 29.5 the K_C = 2 loop is not locally stable on the full model:
    /// docs/chapter6.md). `None` for `p-pi` and `custom` (the printed value).
    pub fn figure_k_fd(self) -> Option<f64> {
        match self {
            Preset::Fig62 | Preset::Fig6364 | Preset::Fig6566 => Some(FIGURE_K_FD),
            Preset::PPi | Preset::Custom => None,
        }
    }

    /// The passivity gains K_C used when none are given.
    pub fn default_k_c(self) -> &'static [f64] {
        match self {
            Preset::Fig6364 => &[1.0, 2.0, 3.0, 5.0, 10.0],
            _ => &[2.0],
        }
    }

    /// Whether the preset uses K_C at all (a custom list only if it names passivity).
    pub fn uses_k_c(self, custom: &[ControllerKind]) -> bool {
        self != Preset::Custom || custom.contains(&ControllerKind::Passivity)
    }

    /// The runs of the preset: `k_c` (default [`Preset::default_k_c`]) for the passivity
    /// law (Fig 6.2 and p-pi take its first value), `custom` for [`Preset::Custom`] (one
    /// passivity run per K_C).
    pub fn controllers(self, k_c: Option<&[f64]>, custom: &[ControllerKind]) -> Vec<ControllerSpec> {
        let kcs = k_c.filter(|k| !k.is_empty()).unwrap_or(self.default_k_c());
        match self {
            Preset::Fig62 => vec![ControllerSpec::Open, ControllerSpec::Passivity(kcs[0])],
            Preset::Fig6364 | Preset::Fig6566 => kcs.iter().map(|&k| ControllerSpec::Passivity(k)).collect(),
            Preset::PPi => vec![ControllerSpec::Open, ControllerSpec::Passivity(kcs[0]), ControllerSpec::P, ControllerSpec::Pi],
            Preset::Custom => custom
                .iter()
                .flat_map(|kind| match kind {
                    ControllerKind::Open => vec![ControllerSpec::Open],
                    ControllerKind::Passivity => kcs.iter().map(|&k| ControllerSpec::Passivity(k)).collect(),
                    ControllerKind::P => vec![ControllerSpec::P],
                    ControllerKind::Pi => vec![ControllerSpec::Pi],
                })
                .collect(),
        }
    }

    /// Variance of the pitch noise per sample (rad²) when none is given: 0.1 for Figs
    /// 6.5–6.6, else none.
    pub fn noise_variance(self) -> f64 {
        if self == Preset::Fig6566 {
            0.1
        } else {
            0.0
        }
    }

    /// The preset runs the observer (Figs 6.5–6.6).
    pub fn with_observer(self) -> bool {
        self == Preset::Fig6566
    }
}

/// A kind of controller, as a user names it (`open`, `passivity`, `p`, `pi`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum ControllerKind {
    Open,
    Passivity,
    P,
    Pi,
}

impl ControllerKind {
    pub const ALL: [ControllerKind; 4] = [ControllerKind::Open, ControllerKind::Passivity, ControllerKind::P, ControllerKind::Pi];

    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::Open => "open",
            ControllerKind::Passivity => "passivity",
            ControllerKind::P => "p",
            ControllerKind::Pi => "pi",
        }
    }

    /// The kind called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// One controller of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum ControllerSpec {
    /// u_δ = 0.
    Open,
    /// The passivity law (6.30) designed at the open-loop equilibrium with this K_C.
    Passivity(f64),
    /// The P law with the request's K_p and saturation (K_i = 0).
    P,
    /// The PI law with the request's gains.
    Pi,
}

impl ControllerSpec {
    /// The controller, designed at the open-loop equilibrium `eq`.
    pub fn build(self, model: &SagittalModel, eq: &Equilibrium, gains: &PiGains) -> Result<Box<dyn GlideController>, SagittalError> {
        Ok(match self {
            ControllerSpec::Open => Box::new(OpenLoop { u_delta: 0.0 }),
            ControllerSpec::Passivity(k) => Box::new(PassivityController::new(passivity_design(model, eq, k)?)),
            ControllerSpec::P => Box::new(PiController::new(PiGains { k_i: 0.0, ..*gains }, eq.x[1])?),
            ControllerSpec::Pi => Box::new(PiController::new(*gains, eq.x[1])?),
        })
    }

    /// The linear verdicts of this controller's loop: the full closed loop with actuator
    /// (the PI law with its integrator as a state, [`pi_loop`]; with K_i = 0 it is the P
    /// law), continuous with true-state feedback, and sampled at `period` as the run feeds
    /// back ([`sampled`], `fed`).
    pub fn linear(self, model: &SagittalModel, eq: &Equilibrium, gains: &PiGains, period: f64, fed: &Fed) -> Result<LinearVerdict, SagittalError> {
        let law_p = p_law(eq, gains.k_p);
        let (st, sl) = match self {
            ControllerSpec::Open => {
                let law = OpenLoop { u_delta: 0.0 };
                (analyse(model, eq, &law, "").with_actuator, sampled::analyse_memoryless_fed(model, eq, &law, fed, period, "")?)
            }
            ControllerSpec::Passivity(k) => {
                let d = passivity_design(model, eq, k)?;
                (analyse(model, eq, &d, "").with_actuator, sampled::analyse_memoryless_fed(model, eq, &d, fed, period, "")?)
            }
            ControllerSpec::Pi if gains.k_i > 0.0 => (pi_loop::analyse(model, eq, gains.k_p, gains.k_i)?.with_actuator, sampled::analyse_pi_fed(model, eq, gains.k_p, gains.k_i, fed, period)?),
            ControllerSpec::P | ControllerSpec::Pi => (analyse(model, eq, &law_p, "").with_actuator, sampled::analyse_memoryless_fed(model, eq, &law_p, fed, period, "")?),
        };
        Ok(LinearVerdict { stable: st.stable, abscissa: st.spectral_abscissa, sampled_stable: sl.stable, sampled_radius: sl.spectral_radius, sampled_rate: sl.max_rate })
    }
}

/// The linear verdicts of a run's loop: continuous, and sampled at the run's period.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct LinearVerdict {
    /// The continuous full closed loop with actuator is stable.
    pub stable: bool,
    /// Its largest Re λ (1/s).
    pub abscissa: f64,
    /// The loop as sampled and fed back in the run (true state, or the observer's estimate
    /// with observer feedback): ρ < 1.
    pub sampled_stable: bool,
    /// Spectral radius of its one-period map.
    pub sampled_radius: f64,
    /// ln ρ / T (1/s).
    pub sampled_rate: f64,
}

/// What to run.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RunRequest {
    /// The preset (its name goes into the rows).
    pub preset: Preset,
    pub params: SagittalParams,
    pub controllers: Vec<ControllerSpec>,
    /// Gains and saturation of the P and PI laws.
    pub gains: PiGains,
    pub settings: RunSettings,
}

impl RunRequest {
    /// `preset` on `params` with the settings of §6.2.3 ([`RunSettings::dissertation`]),
    /// the preset's K_C, noise and observer, and the default P/PI gains
    /// ([`PiGains::default`]). A custom preset starts with no controllers.
    pub fn preset(preset: Preset, params: SagittalParams) -> Self {
        let mut settings = RunSettings::dissertation();
        settings.noise_std = preset.noise_variance().sqrt();
        if preset.with_observer() {
            settings.observer = Some(ObserverSettings::default());
        }
        RunRequest { preset, params, controllers: preset.controllers(None, &[]), gains: PiGains::default(), settings }
    }

    /// Check the model, the gains and the settings.
    pub fn validate(&self) -> Result<(), SagittalError> {
        self.params.validate()?;
        self.gains.validate()?;
        if self.controllers.is_empty() {
            return Err(SagittalError::InvalidSetting { field: "controllers", value: 0.0, allowed: "name at least one controller" });
        }
        self.settings.validate()
    }
}

/// One controller's run.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ControllerRun {
    pub spec: ControllerSpec,
    pub run: Run,
    pub linear: LinearVerdict,
}

/// The runs of a request.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RunStudy {
    pub preset: Preset,
    pub params: SagittalParams,
    /// The open-loop equilibrium the errors refer to.
    pub equilibrium: Equilibrium,
    pub settings: RunSettings,
    pub gains: PiGains,
    /// What the law is fed in the sampled verdicts.
    pub fed: Fed,
    pub runs: Vec<ControllerRun>,
}

/// Run every controller of the request.
pub fn run(req: &RunRequest) -> Result<RunStudy, SagittalError> {
    req.validate()?;
    let model = SagittalModel::new(req.params)?;
    let eq = model.equilibrium()?;
    let s = &req.settings;
    let fed = match (s.feedback, &s.observer) {
        (Feedback::Observer, Some(o)) => Fed::Observer(*o),
        _ => Fed::TrueState,
    };
    let mut runs = Vec::with_capacity(req.controllers.len());
    for &spec in &req.controllers {
        let mut c = spec.build(&model, &eq, &req.gains)?;
        let linear = spec.linear(&model, &eq, &req.gains, s.sample_period, &fed)?;
        let run = simulate(&model, &eq, c.as_mut(), s).map_err(|e| SagittalError::Run { controller: crate::control::description(c.as_ref()), source: Box::new(e) })?;
        runs.push(ControllerRun { spec, run, linear });
    }
    Ok(RunStudy { preset: req.preset, params: req.params, equilibrium: eq, settings: *s, gains: req.gains, fed, runs })
}

/// The metrics of one run, as `glidefish sagittal run` prints them (degrees where the key
/// says so).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RunRecord {
    pub scenario: &'static str,
    pub controller: String,
    pub k_fd_kg_m_rad: f64,
    /// `None` (null): not settled within the run.
    pub settling_time_s: Option<f64>,
    pub settled: bool,
    pub settle_band_deg: f64,
    pub overshoot_deg: f64,
    pub overshoot_percent: f64,
    pub peak_command_deg: f64,
    pub peak_actuator_deg: f64,
    pub iae_deg_s: f64,
    pub initial_error_deg: f64,
    pub final_error_deg: f64,
    pub linear_stable: bool,
    pub abscissa_1_s: f64,
    pub sampled_stable: bool,
    pub sampled_spectral_radius: f64,
    pub sampled_max_rate_1_s: f64,
    /// "true-state" or "observer".
    pub feedback: &'static str,
    pub sample_period_s: f64,
    pub noise_std_deg: f64,
    pub noise_var_rad2: f64,
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub observer: Option<ObserverRecord>,
}

/// How well the observer tracked (with an observer).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ObserverRecord {
    pub transient_s: f64,
    pub observer_rms_theta_g_deg: f64,
    pub observer_max_theta_g_deg: f64,
    #[cfg_attr(feature = "serde", serde(rename = "observer_rms_V_m_s"))]
    pub observer_rms_v_m_s: f64,
    pub noise_rms_deg: f64,
}

impl ControllerRun {
    /// The metrics row of this run.
    pub fn record(&self, preset: Preset, k_fd: f64) -> RunRecord {
        let (r, lin) = (&self.run, &self.linear);
        let m = &r.metrics;
        let s = &r.settings;
        RunRecord {
            scenario: preset.name(),
            controller: r.controller.clone(),
            k_fd_kg_m_rad: k_fd,
            settling_time_s: m.settling_time,
            settled: m.settling_time.is_some(),
            settle_band_deg: m.band.to_degrees(),
            overshoot_deg: m.overshoot.to_degrees(),
            overshoot_percent: m.overshoot_percent,
            peak_command_deg: m.peak_command.to_degrees(),
            peak_actuator_deg: m.peak_actual.to_degrees(),
            iae_deg_s: m.iae.to_degrees(),
            initial_error_deg: m.initial_error.to_degrees(),
            final_error_deg: m.final_error.to_degrees(),
            linear_stable: lin.stable,
            abscissa_1_s: lin.abscissa,
            sampled_stable: lin.sampled_stable,
            sampled_spectral_radius: lin.sampled_radius,
            sampled_max_rate_1_s: lin.sampled_rate,
            feedback: if s.feedback == Feedback::Observer { "observer" } else { "true-state" },
            sample_period_s: s.sample_period,
            noise_std_deg: s.noise_std.to_degrees(),
            noise_var_rad2: s.noise_std * s.noise_std,
            observer: r.observer_metrics.as_ref().map(|o| ObserverRecord {
                transient_s: o.transient,
                observer_rms_theta_g_deg: o.rms_glide_angle.to_degrees(),
                observer_max_theta_g_deg: o.max_glide_angle.to_degrees(),
                observer_rms_v_m_s: o.rms_speed,
                noise_rms_deg: o.rms_noise.to_degrees(),
            }),
        }
    }
}

impl RunStudy {
    /// The metrics rows, one per run.
    pub fn records(&self) -> Vec<RunRecord> {
        self.runs.iter().map(|r| r.record(self.preset, self.params.k_fd)).collect()
    }
}
