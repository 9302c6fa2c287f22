//! The H∞ feedback of the 2-DOF tracking controller (§8.3.3) and its reduction (§8.4).
//!
//! The generalised plant (8.45)–(8.48) of [`super::weights`] goes to the H∞ synthesis
//! ([`crate::lti::hinfsyn`], Glover–Doyle with γ-iteration; the measurements are its last p
//! outputs η = r − y, the controls its last 3 inputs u), min ‖T_zw‖∞ (8.49). The full
//! controller has the order of the generalised plant: 8 plant states + one per error
//! channel = 11 for (φ, θ, v1), as §8.4 says. Its Hankel singular values and balanced
//! truncation ([`crate::lti::balred`]) give the reduced controller (7th order by default,
//! as §8.4; an unstable part of the controller is kept whole, so the reduced order can be
//! larger than asked). Both are reported with ‖T_zw‖∞ of their loop and the poles and
//! sensitivity of the loop with the linear plant ([`super::analysis`]).
//!
//! The controller is δu = K(s) e with e = r − y in the plant's outputs and δu in the order
//! (r_p1, m0, δ), SI.

use nalgebra::DMatrix;

use super::analysis::{loop_report, LoopReport};
use super::controller::TrackingController;
use super::plant::SpiralPlant;
use super::weights::{generalised_plant, LowPassChoice, WeightError, WeightKind, Weights};
use crate::lti::balred::balanced_truncation;
use crate::lti::hinfsyn::{hinfsyn, HinfOptions, HinfSynthesis};
use crate::lti::interconnect::lft;
use crate::lti::norms::hinf_norm;
use crate::lti::{LtiError, StateSpace};

/// The reduced order of §8.4.
pub const DEFAULT_ORDER: usize = 7;

/// Options of [`design`].
#[derive(Debug, Clone)]
pub struct DesignOptions {
    /// The order of the reduced controller; `None`: [`DEFAULT_ORDER`].
    pub order: Option<usize>,
    /// The synthesis options (γ tolerance, …). By default the synthesis does not compute the
    /// closed-loop norm itself: [`design`] computes ‖T_zw‖∞ of both loops (full and reduced)
    /// the same way, by `lti::lft` and `lti::hinf_norm`.
    pub hinf: HinfOptions,
}

impl Default for DesignOptions {
    fn default() -> Self {
        // the synthesis's own defaults (γ tolerance 1e-4, the controller built 1e-3 above the
        // smallest feasible γ, docs/lti.md), without its closed-loop norm
        DesignOptions { order: None, hinf: HinfOptions { closed_loop_norm: false, ..HinfOptions::default() } }
    }
}

/// Why a design failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DesignError {
    #[error("the weights: {0}")]
    Weights(#[from] WeightError),
    #[error("H∞ synthesis on the generalised plant ({states} states): {source}")]
    Synthesis { states: usize, source: LtiError },
    #[error("order {order}: allowed 0 to {full} (the full controller's order)")]
    Order { order: usize, full: usize },
    #[error("balanced truncation of the {full}th-order controller to order {order}: {source}")]
    Reduction { order: usize, full: usize, source: LtiError },
    #[error("the loop with the {which} controller: {source}")]
    Loop { which: &'static str, source: LtiError },
}

impl DesignError {
    /// Whether the error is the user's input (an order out of range, also below the number
    /// of unstable controller modes; weights that do not fit the outputs): exit 2. A failed
    /// synthesis (an assumption violated by the generalised plant, no γ found) or a failed
    /// loop computation is a failed computation: exit 1.
    pub fn is_input_error(&self) -> bool {
        match self {
            DesignError::Order { .. } => true,
            DesignError::Reduction { source, .. } => source.is_input_error(),
            DesignError::Weights(WeightError::Lti(e)) => e.is_input_error(),
            DesignError::Weights(WeightError::NoBandwidth) => false,
            DesignError::Weights(_) => true,
            _ => false,
        }
    }
}

/// One controller of the design and its loops.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignedController {
    pub controller: StateSpace,
    /// ‖T_zw‖∞ of the weighted loop (lower LFT of the generalised plant with it); `None`
    /// when that loop is unstable (the norm is infinite) or the norm could not be computed,
    /// and then [`DesignedController::closed_loop_norm_note`] says which.
    pub closed_loop_norm: Option<f64>,
    pub closed_loop_norm_note: Option<String>,
    /// The loop with the linear plant.
    pub report: LoopReport,
}

/// A whole design.
#[derive(Debug, Clone)]
pub struct TrackingDesign {
    pub plant: SpiralPlant,
    pub weights: Weights,
    pub generalised: StateSpace,
    /// σ̄(D_w D_r): the high-frequency gain of the tracking-error channel, the same with
    /// every proper controller for a strictly proper plant, so a lower bound of γ.
    pub feedthrough_bound: f64,
    pub synthesis: HinfSynthesis,
    pub hankel_singular_values: Vec<f64>,
    /// The a-priori bound 2 Σ_{i>r} σ_i of ‖K − K_r‖∞.
    pub error_bound: f64,
    pub full: DesignedController,
    pub reduced: DesignedController,
}

/// ‖T_zw‖∞ of the weighted loop, or why there is none: the loop is unstable, or the
/// eigenvalue or norm computation failed on it (the LtiError's text). The loop with the plant
/// ([`loop_report`]) is reported either way.
fn closed_loop_norm(generalised: &StateSpace, k: &StateSpace, p: usize) -> Result<f64, String> {
    let cl = lft(generalised, k, p, 3).map_err(|e| e.to_string())?;
    match cl.is_stable() {
        Ok(true) => hinf_norm(&cl).map(|n| n.value).map_err(|e| format!("the H∞ norm of the weighted loop could not be computed: {e}")),
        Ok(false) => Err("the weighted loop is unstable".into()),
        Err(e) => Err(format!("the poles of the weighted loop could not be computed: {e}")),
    }
}

/// Design the H∞ tracking feedback for `plant` with `weights`, and reduce it.
pub fn design(plant: SpiralPlant, weights: Weights, opts: &DesignOptions) -> Result<TrackingDesign, DesignError> {
    let generalised = generalised_plant(&plant.system, &weights)?;
    let p = plant.outputs.len();
    let full_order = generalised.states();
    let order = opts.order.unwrap_or(DEFAULT_ORDER);
    if order > full_order {
        return Err(DesignError::Order { order, full: full_order });
    }
    let dr = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&weights.reference_scale));
    let feedthrough_bound = (weights.error.d() * dr).singular_values().max();
    let synthesis = hinfsyn(&generalised, p, 3, &opts.hinf).map_err(|source| DesignError::Synthesis { states: full_order, source })?;
    let k = synthesis.controller.clone();
    let bt = balanced_truncation(&k, order).map_err(|source| DesignError::Reduction { order, full: k.states(), source })?;
    let loop_of = |which: &'static str, k: &StateSpace| -> Result<DesignedController, DesignError> {
        let err = |source| DesignError::Loop { which, source };
        let norm = closed_loop_norm(&generalised, k, p);
        Ok(DesignedController {
            controller: k.clone(),
            closed_loop_norm: norm.as_ref().ok().copied(),
            closed_loop_norm_note: norm.err(),
            report: loop_report(&plant.system, k).map_err(err)?,
        })
    };
    let full = loop_of("full", &k)?;
    let reduced = loop_of("reduced", &bt.reduced)?;
    Ok(TrackingDesign {
        feedthrough_bound,
        hankel_singular_values: bt.hankel_singular_values.clone(),
        error_bound: bt.error_bound,
        full,
        reduced,
        synthesis,
        generalised,
        plant,
        weights,
    })
}

impl TrackingDesign {
    /// The reduced (or the full) controller with its operating point, for the tracking run.
    pub fn tracking_controller(&self, vehicle: &str, reduced: bool) -> TrackingController {
        TrackingController {
            controller: if reduced { self.reduced.controller.clone() } else { self.full.controller.clone() },
            outputs: self.plant.outputs.clone(),
            nominal_inputs: self.plant.nominal_inputs,
            nominal_outputs: self.plant.nominal_outputs.clone(),
            vehicle: vehicle.to_string(),
            weights: self.weights.kind,
            gamma: self.synthesis.gamma,
        }
    }

    /// The serialisable summary.
    pub fn report(&self, vehicle: &str) -> DesignReport {
        let s = &self.plant.spiral;
        let rows = |m: &DMatrix<f64>| m.row_iter().map(|r| r.iter().copied().collect()).collect();
        let mats = |k: &StateSpace| ControllerMatrices { order: k.states(), A: rows(k.a()), B: rows(k.b()), C: rows(k.c()), D: rows(k.d()) };
        DesignReport {
            vehicle: vehicle.to_string(),
            m0_kg: s.controls.m0,
            r_p1_m: s.controls.r_p1,
            tail: s.controls.tail,
            curvature_per_m: s.curvature,
            torsion_per_m: s.torsion,
            speed_m_s: s.speed,
            outputs: self.plant.outputs.iter().map(|o| o.name().to_string()).collect(),
            output_units: self.plant.outputs.iter().map(|o| o.unit().to_string()).collect(),
            nominal_outputs: self.plant.nominal_outputs.clone(),
            plant_poles: self.plant.system.poles().map(|p| p.iter().map(|z| [z.re, z.im]).collect()).unwrap_or_default(),
            weights: self.weights.kind,
            low_pass: self.weights.low_pass.clone(),
            generalised_states: self.generalised.states(),
            gamma: self.synthesis.gamma,
            gamma_bracket: [self.synthesis.bracket.lower, self.synthesis.bracket.upper],
            gamma_iterations: self.synthesis.iterations,
            feedthrough_bound: self.feedthrough_bound,
            full_order: self.full.controller.states(),
            full_closed_loop_norm: self.full.closed_loop_norm,
            full_closed_loop_norm_note: self.full.closed_loop_norm_note.clone(),
            hankel_singular_values: self.hankel_singular_values.clone(),
            reduced_order: self.reduced.controller.states(),
            error_bound: self.error_bound,
            reduced_closed_loop_norm: self.reduced.closed_loop_norm,
            reduced_closed_loop_norm_note: self.reduced.closed_loop_norm_note.clone(),
            full_loop: self.full.report.clone(),
            reduced_loop: self.reduced.report.clone(),
            full_controller: mats(&self.full.controller),
            reduced_controller: mats(&self.reduced.controller),
        }
    }
}

/// A controller's matrices, row-major.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[allow(non_snake_case)]
pub struct ControllerMatrices {
    pub order: usize,
    pub A: Vec<Vec<f64>>,
    pub B: Vec<Vec<f64>>,
    pub C: Vec<Vec<f64>>,
    pub D: Vec<Vec<f64>>,
}

/// What `glidefish track design` prints: keys with their units (SI, angles in degrees; the
/// plant's and controller's signals, `nominal_outputs` and the matrices, are SI like the
/// controller file, their units in `output_units` and `INPUT_UNITS`).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DesignReport {
    pub vehicle: String,
    pub m0_kg: f64,
    pub r_p1_m: f64,
    /// The operating spiral's tail angle (rad; written in degrees, `tail_deg`).
    #[cfg_attr(feature = "serde", serde(rename = "tail_deg", serialize_with = "crate::units::serial::deg"))]
    pub tail: f64,
    pub curvature_per_m: f64,
    pub torsion_per_m: f64,
    pub speed_m_s: f64,
    pub outputs: Vec<String>,
    /// The SI unit of each output (rad, m/s, rad/s), as the controller's error channels.
    pub output_units: Vec<String>,
    /// The outputs at the operating point, SI (in `output_units`).
    pub nominal_outputs: Vec<f64>,
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::equilibrium::record::pairs_as_objects"))]
    pub plant_poles: Vec<[f64; 2]>,
    pub weights: WeightKind,
    pub low_pass: Option<LowPassChoice>,
    pub generalised_states: usize,
    pub gamma: f64,
    pub gamma_bracket: [f64; 2],
    pub gamma_iterations: usize,
    pub feedthrough_bound: f64,
    pub full_order: usize,
    pub full_closed_loop_norm: Option<f64>,
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub full_closed_loop_norm_note: Option<String>,
    pub hankel_singular_values: Vec<f64>,
    pub reduced_order: usize,
    pub error_bound: f64,
    pub reduced_closed_loop_norm: Option<f64>,
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub reduced_closed_loop_norm_note: Option<String>,
    pub full_loop: LoopReport,
    pub reduced_loop: LoopReport,
    pub full_controller: ControllerMatrices,
    pub reduced_controller: ControllerMatrices,
}
