//! The gain study of Chapter 6: for each K_Fδ, the passivity law (6.30) at each K_C on the
//! full closed loop beside the 2×2 block tests of §6.2.2, the boundaries in K_C (three
//! criteria) and in K_Fδ, optionally the P and PI laws with their K_p and K_i boundaries,
//! and optionally everything again for the loop as it is sampled at a period
//! ([`crate::sagittal::sampled`]).
//!
//! [`run`] takes a [`StabilityRequest`] (SI values) and returns a [`StabilityStudy`], which
//! holds the analyses themselves; [`StabilityStudy::report`] flattens it into the rows and
//! boundary summaries that `glidefish sagittal stability` prints as CSV and JSON.

use nalgebra::Complex;

use crate::control::pid::PiGains;
use crate::sagittal::closed_loop::{analyse, kc_boundaries, kfd_boundaries, kp_boundaries, p_law, passivity_design, Boundary, ClosedLoopAnalysis, Criterion};
use crate::sagittal::nondim::printed_jacobian_632;
use crate::sagittal::pi_loop::{self, PiLoopAnalysis};
use crate::sagittal::sampled::{self, Fed, SampledLoop};
use crate::sagittal::{Equilibrium, SagittalError, SagittalModel, SagittalParams, Scaling};
use crate::stability::Stability;

/// What to study. Gains are SI: K_Fδ in kg/m/rad, K_C dimensionless, K_p rad/rad, K_i 1/s.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct StabilityRequest {
    /// The models: [`SagittalParams::CHAPTER6`] with each of these K_Fδ (kg/m/rad).
    pub k_fd: Vec<f64>,
    /// Time constant of the control-surface actuator (s; 0: ideal).
    pub actuator_tau: f64,
    /// Passivity gains K_C analysed one by one.
    pub k_c: Vec<f64>,
    /// Range searched for the K_C boundaries.
    pub kc_range: (f64, f64),
    /// Range searched for the K_Fδ boundary at each K_C (kg/m/rad).
    pub kfd_range: (f64, f64),
    /// Also the P law at these K_p (and its K_p boundary over `kp_range`).
    pub k_p: Option<Vec<f64>>,
    /// Also the PI law at these K_i (1/s) for each K_p (default K_p: [`PiGains::default`]).
    pub k_i: Option<Vec<f64>>,
    /// Range searched for the K_i boundaries (1/s).
    pub ki_range: (f64, f64),
    /// Range searched for the K_p boundaries.
    pub kp_range: (f64, f64),
    /// Also the loop sampled at this period (s).
    pub sample_period: Option<f64>,
    /// What the sampled law is fed.
    pub fed: Fed,
    /// Points of each boundary scan before bisection.
    pub scan_points: usize,
}

impl Default for StabilityRequest {
    /// The defaults of `glidefish sagittal stability`: K_Fδ = 29.5 kg/m/rad as printed,
    /// τ = 10 ms, K_C = 1, 2, 3, 5, 10, no P/PI, continuous loop only, 120 scan points.
    fn default() -> Self {
        StabilityRequest {
            k_fd: vec![SagittalParams::CHAPTER6.k_fd],
            actuator_tau: SagittalParams::CHAPTER6.actuator_tau,
            k_c: vec![1.0, 2.0, 3.0, 5.0, 10.0],
            kc_range: (0.01, 1000.0),
            kfd_range: (0.1, 300.0),
            k_p: None,
            k_i: None,
            ki_range: (0.001, 100.0),
            kp_range: (0.01, 100.0),
            sample_period: None,
            fed: Fed::TrueState,
            scan_points: 120,
        }
    }
}

impl StabilityRequest {
    /// The models of the study (validated).
    pub fn params(&self) -> Result<Vec<SagittalParams>, SagittalError> {
        let base = SagittalParams::CHAPTER6.with_actuator_tau(self.actuator_tau);
        base.validate()?;
        self.k_fd.iter().map(|&k| Ok(base.with_k_fd(k))).collect()
    }

    /// Check the gains, ranges and settings.
    pub fn validate(&self) -> Result<(), SagittalError> {
        let bad = |field, value, allowed| Err(SagittalError::InvalidSetting { field, value, allowed });
        if !(2..=100_000).contains(&self.scan_points) {
            return bad("scan_points", self.scan_points as f64, "must be in 2..100000");
        }
        for (field, (lo, hi)) in [("kc_range", self.kc_range), ("kfd_range", self.kfd_range), ("ki_range", self.ki_range), ("kp_range", self.kp_range)] {
            if !(lo > 0.0 && hi > lo && hi.is_finite()) {
                return bad(field, lo, "need 0 < FROM < TO");
            }
        }
        if let Some(&k) = self.k_c.iter().chain(self.k_p.iter().flatten()).find(|k| !(k.is_finite() && **k > 0.0)) {
            return bad("gain", k, "K_C and K_p must be positive and finite");
        }
        if let Some(&k) = self.k_i.iter().flatten().find(|k| !(k.is_finite() && **k > 0.0)) {
            return bad("k_i", k, "must be positive and finite (1/s; K_i = 0 is the P law)");
        }
        match self.sample_period {
            Some(t) if !(t > 0.0 && t.is_finite()) => return bad("sample_period", t, "must be positive and finite (s)"),
            None if self.fed != Fed::TrueState => return bad("feedback", 0.0, "observer feedback is analysed in the sampled loop: give a sample period"),
            _ => {}
        }
        if let Fed::Observer(o) = &self.fed {
            o.validate()?;
        }
        Ok(())
    }
}

/// The whole study: one [`ModelStudy`] per K_Fδ.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct StabilityStudy {
    pub sample_period: Option<f64>,
    pub fed: Fed,
    pub kc_range: (f64, f64),
    pub kfd_range: (f64, f64),
    pub ki_range: (f64, f64),
    pub kp_range: (f64, f64),
    pub models: Vec<ModelStudy>,
}

/// The study of one model (one K_Fδ).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ModelStudy {
    pub params: SagittalParams,
    pub equilibrium: Equilibrium,
    pub scaling: Scaling,
    /// The passivity law at each K_C.
    pub passivity: Vec<PassivityCase>,
    /// Boundaries in K_C for each criterion (full loop with and without actuator, blocks).
    pub kc_boundaries: Vec<(Criterion, Vec<Boundary>)>,
    /// Boundaries in K_C of the sampled loop.
    pub kc_boundaries_sampled: Option<Vec<Boundary>>,
    /// The P law, if asked for.
    pub p_law: Option<PLawStudy>,
    /// The PI law, if asked for: one group per K_p.
    pub pi_law: Option<Vec<PiGroup>>,
}

/// The passivity law (6.30) at one K_C.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PassivityCase {
    pub k_c: f64,
    pub analysis: ClosedLoopAnalysis,
    /// max |J − J₆.₃₂| / max |J|: the Jacobian (6.32) as printed against the AD Jacobian.
    pub printed_632_max_rel_deviation: f64,
    /// Boundaries in K_Fδ at this K_C (kg/m/rad, full loop with actuator).
    pub kfd_boundaries: Vec<Boundary>,
    pub sampled: Option<SampledLoop>,
}

/// Boundaries of the continuous loop (full model with actuator) and of the sampled loop.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct GainBoundaries {
    pub continuous: Vec<Boundary>,
    pub sampled: Option<Vec<Boundary>>,
}

/// The P law u_δ = −K_p(θ_g − θ_ge).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PLawStudy {
    /// Its boundaries in K_p.
    pub kp_boundaries: GainBoundaries,
    pub cases: Vec<PCase>,
}

/// The P law at one K_p.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PCase {
    pub k_p: f64,
    pub analysis: ClosedLoopAnalysis,
    pub sampled: Option<SampledLoop>,
    /// Boundaries in K_i of the PI law at this K_p (1/s).
    pub ki_boundaries: GainBoundaries,
}

/// The PI law at one K_p and several K_i.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PiGroup {
    pub k_p: f64,
    /// Boundaries in K_i at this K_p (1/s).
    pub ki_boundaries: GainBoundaries,
    pub cases: Vec<PiCase>,
}

/// The PI law at one (K_p, K_i), its integrator a state of the loop.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PiCase {
    pub k_i: f64,
    pub analysis: PiLoopAnalysis,
    /// Boundaries in K_p of the PI law at this K_i.
    pub kp_boundaries: GainBoundaries,
    pub sampled: Option<SampledLoop>,
}

/// Run the study.
pub fn run(req: &StabilityRequest) -> Result<StabilityStudy, SagittalError> {
    req.validate()?;
    let models = req.params()?.iter().map(|p| model_study(req, p)).collect::<Result<_, _>>()?;
    Ok(StabilityStudy {
        sample_period: req.sample_period,
        fed: req.fed,
        kc_range: req.kc_range,
        kfd_range: req.kfd_range,
        ki_range: req.ki_range,
        kp_range: req.kp_range,
        models,
    })
}

fn model_study(req: &StabilityRequest, p: &SagittalParams) -> Result<ModelStudy, SagittalError> {
    let (n, period, fed) = (req.scan_points, req.sample_period, &req.fed);
    let ((kc_lo, kc_hi), (kfd_lo, kfd_hi), (ki_lo, ki_hi), (kp_lo, kp_hi)) = (req.kc_range, req.kfd_range, req.ki_range, req.kp_range);
    let m = SagittalModel::new(*p)?;
    let eq = m.equilibrium()?;
    let scaling = Scaling::new(&m, &eq);
    let kc_b = [Criterion::WithActuator, Criterion::WithoutActuator, Criterion::Blocks]
        .into_iter()
        .map(|c| kc_boundaries(p, c, kc_lo, kc_hi, n).map(|b| (c, b)))
        .collect::<Result<_, _>>()?;
    let mut passivity = Vec::with_capacity(req.k_c.len());
    for &k_c in &req.k_c {
        // the model and equilibrium solved above, not again per K_C
        let design = passivity_design(&m, &eq, k_c)?;
        let name = format!("passivity (K_C = {k_c})");
        let an = analyse(&m, &eq, &design, name.clone());
        let pj = printed_jacobian_632(&an.scaling, k_c);
        let dev = (an.nondim_jacobian - pj).abs().max() / an.nondim_jacobian.abs().max();
        let kfd_b = kfd_boundaries(p, k_c, Criterion::WithActuator, kfd_lo, kfd_hi, n)?;
        let sampled = period.map(|t| sampled::analyse_memoryless_fed(&m, &eq, &design, fed, t, name.clone())).transpose()?;
        passivity.push(PassivityCase { k_c, analysis: an, printed_632_max_rel_deviation: dev, kfd_boundaries: kfd_b, sampled });
    }
    let kc_sampled = period.map(|t| sampled::kc_boundaries(p, t, fed, kc_lo, kc_hi, n)).transpose()?;
    // the K_p values whose K_i boundaries are reported (the P rows' and the PI rows'), each
    // searched once: continuous, and sampled when a period is given
    let gain_kps: Vec<f64> = match (&req.k_p, &req.k_i) {
        (Some(kps), _) => kps.clone(),
        (None, Some(_)) => vec![PiGains::default().k_p],
        (None, None) => Vec::new(),
    };
    let ki_bounds = gain_kps
        .iter()
        .map(|&k_p| {
            Ok(GainBoundaries {
                continuous: pi_loop::ki_boundaries(p, k_p, Criterion::WithActuator, ki_lo, ki_hi, n)?,
                sampled: period.map(|t| sampled::pi_ki_boundaries(p, k_p, t, fed, ki_lo, ki_hi, n)).transpose()?,
            })
        })
        .collect::<Result<Vec<_>, SagittalError>>()?;
    let p_law_study = match &req.k_p {
        None => None,
        Some(kps) => {
            let kp_b = GainBoundaries {
                continuous: kp_boundaries(p, Criterion::WithActuator, kp_lo, kp_hi, n)?,
                sampled: period.map(|t| sampled::kp_boundaries(p, t, fed, kp_lo, kp_hi, n)).transpose()?,
            };
            let mut cases = Vec::with_capacity(kps.len());
            for (j, &k_p) in kps.iter().enumerate() {
                let law = p_law(&eq, k_p);
                let an = analyse(&m, &eq, &law, format!("P (K_p = {k_p})"));
                let sampled = period.map(|t| sampled::analyse_memoryless_fed(&m, &eq, &law, fed, t, "")).transpose()?;
                cases.push(PCase { k_p, analysis: an, sampled, ki_boundaries: ki_bounds[j].clone() });
            }
            Some(PLawStudy { kp_boundaries: kp_b, cases })
        }
    };
    let pi_law = match &req.k_i {
        None => None,
        Some(kis) => {
            // the K_p boundaries of the PI law depend on K_i only: once per K_i
            let kp_bounds = kis
                .iter()
                .map(|&k_i| {
                    Ok(GainBoundaries {
                        continuous: pi_loop::kp_boundaries(p, k_i, Criterion::WithActuator, kp_lo, kp_hi, n)?,
                        sampled: period.map(|t| sampled::pi_kp_boundaries(p, k_i, t, fed, kp_lo, kp_hi, n)).transpose()?,
                    })
                })
                .collect::<Result<Vec<_>, SagittalError>>()?;
            let mut groups = Vec::with_capacity(gain_kps.len());
            for (j, &k_p) in gain_kps.iter().enumerate() {
                let mut cases = Vec::with_capacity(kis.len());
                for (i, &k_i) in kis.iter().enumerate() {
                    let analysis = pi_loop::analyse(&m, &eq, k_p, k_i)?;
                    let sampled = period.map(|t| sampled::analyse_pi_fed(&m, &eq, k_p, k_i, fed, t)).transpose()?;
                    cases.push(PiCase { k_i, analysis, kp_boundaries: kp_bounds[i].clone(), sampled });
                }
                groups.push(PiGroup { k_p, ki_boundaries: ki_bounds[j].clone(), cases });
            }
            Some(groups)
        }
    };
    Ok(ModelStudy { params: *p, equilibrium: eq, scaling, passivity, kc_boundaries: kc_b, kc_boundaries_sampled: kc_sampled, p_law: p_law_study, pi_law })
}

// ---------------------------------------------------------------- rows

/// The study as the CLI prints it: `{"rows": [...], "boundaries": [...]}`.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct StabilityReport {
    /// Passivity rows, then P rows, then PI rows, model by model.
    pub rows: Vec<StabilityRow>,
    /// The boundaries of each model.
    pub boundaries: Vec<BoundarySummary>,
}

/// One row of the study: a law at one gain.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(untagged))]
pub enum StabilityRow {
    Passivity(PassivityRow),
    /// A P row (`law` "P", `k_i_1_s` 0) or a PI row (`law` "PI").
    Gain(GainRow),
}

/// A verdict, or why there is none ("singular", "n/a (integrator state)").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(untagged))]
pub enum Verdict {
    Known(bool),
    NotApplicable(&'static str),
}

/// The full closed loop, with the actuator and with an ideal one.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FullLoopFields {
    pub stable_with_actuator: bool,
    pub abscissa_with_actuator_1_s: f64,
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::eigenvalues"))]
    pub eig_with_actuator: Vec<Complex<f64>>,
    pub stable_without_actuator: bool,
    pub abscissa_without_actuator_1_s: f64,
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::eigenvalues"))]
    pub eig_without_actuator: Vec<Complex<f64>>,
}

impl FullLoopFields {
    fn new(with: &Stability, without: &Stability) -> Self {
        FullLoopFields {
            stable_with_actuator: with.stable,
            abscissa_with_actuator_1_s: with.spectral_abscissa,
            eig_with_actuator: with.eigenvalues.clone(),
            stable_without_actuator: without.stable,
            abscissa_without_actuator_1_s: without.spectral_abscissa,
            eig_without_actuator: without.eigenvalues.clone(),
        }
    }
}

/// The 2×2 block tests of §6.2.2 (eigenvalues /T_s in 1/s). With a singular A22 only
/// `fast_block_hurwitz` = "singular" is given; for the PI law (integrator state) every
/// verdict is "n/a (integrator state)" and the eigenvalue lists are empty.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct BlockFields {
    pub fast_block_hurwitz: Verdict,
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none", serialize_with = "crate::sagittal::serial::some_eigenvalues"))]
    pub eig_fast_block: Option<Vec<Complex<f64>>>,
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub slow_block_hurwitz: Option<Verdict>,
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none", serialize_with = "crate::sagittal::serial::some_eigenvalues"))]
    pub eig_slow_block: Option<Vec<Complex<f64>>>,
    pub blocks_hurwitz: Verdict,
    pub block_argument_misleads: Verdict,
}

/// The block verdict of a PI row.
pub const INTEGRATOR_STATE: &str = "n/a (integrator state)";

impl BlockFields {
    fn of(a: &ClosedLoopAnalysis) -> Self {
        let (fast, eig_fast, slow, eig_slow) = match &a.blocks {
            Some(b) => (Verdict::Known(b.fast.stable), Some(b.fast.eigenvalues.clone()), Some(Verdict::Known(b.slow.stable)), Some(b.slow.eigenvalues.clone())),
            None => (Verdict::NotApplicable("singular"), None, None, None),
        };
        BlockFields {
            fast_block_hurwitz: fast,
            eig_fast_block: eig_fast,
            slow_block_hurwitz: slow,
            eig_slow_block: eig_slow,
            blocks_hurwitz: Verdict::Known(a.blocks_hurwitz()),
            block_argument_misleads: Verdict::Known(a.block_argument_misleads()),
        }
    }

    fn integrator_state() -> Self {
        let na = Verdict::NotApplicable(INTEGRATOR_STATE);
        BlockFields {
            fast_block_hurwitz: na,
            eig_fast_block: Some(Vec::new()),
            slow_block_hurwitz: Some(na),
            eig_slow_block: Some(Vec::new()),
            blocks_hurwitz: na,
            block_argument_misleads: na,
        }
    }
}

/// The sampled loop's verdict at the period.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SampledFields {
    pub sample_period_s: f64,
    /// "true state" or "observer estimate".
    pub sampled_feedback: &'static str,
    pub sampled_stable: bool,
    pub sampled_spectral_radius: f64,
    pub sampled_max_rate_1_s: f64,
    /// Eigenvalues z of the one-period map (dimensionless).
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::eigenvalues"))]
    pub eig_sampled: Vec<Complex<f64>>,
    /// ln z / T (1/s).
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::eigenvalues"))]
    pub sampled_rates_1_s: Vec<Complex<f64>>,
}

impl SampledFields {
    fn new(s: &SampledLoop) -> Self {
        SampledFields {
            sample_period_s: s.period,
            sampled_feedback: if s.observer_fed() { "observer estimate" } else { "true state" },
            sampled_stable: s.stable,
            sampled_spectral_radius: s.spectral_radius,
            sampled_max_rate_1_s: s.max_rate,
            eig_sampled: s.eigenvalues.clone(),
            sampled_rates_1_s: s.rates.clone(),
        }
    }
}

/// A passivity row.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PassivityRow {
    pub k_fd_kg_m_rad: f64,
    pub actuator_tau_s: f64,
    /// "passivity".
    pub law: &'static str,
    pub k_c: f64,
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub full_loop: FullLoopFields,
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub blocks: BlockFields,
    pub printed_632_max_rel_deviation: f64,
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::boundaries"))]
    pub kfd_boundaries_kg_m_rad: Vec<Boundary>,
    pub mu: f64,
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub sampled: Option<SampledFields>,
}

/// A P or PI row.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct GainRow {
    pub k_fd_kg_m_rad: f64,
    pub actuator_tau_s: f64,
    /// "P" or "PI".
    pub law: &'static str,
    pub k_p: f64,
    pub k_i_1_s: f64,
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub full_loop: FullLoopFields,
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub blocks: BlockFields,
    /// Boundaries in K_i at this K_p (1/s).
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::boundaries"))]
    pub ki_boundaries_1_s: Vec<Boundary>,
    /// Boundaries in K_p at this K_i (for a P row, the P law's own).
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::boundaries"))]
    pub kp_boundaries: Vec<Boundary>,
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub sampled: Option<SampledGainFields>,
}

/// The sampled loop on a P or PI row, with its boundaries.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SampledGainFields {
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub verdict: SampledFields,
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::boundaries"))]
    pub ki_boundaries_sampled_1_s: Vec<Boundary>,
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::boundaries"))]
    pub kp_boundaries_sampled: Vec<Boundary>,
}

/// The boundaries of one model.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct BoundarySummary {
    pub k_fd_kg_m_rad: f64,
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::boundaries"))]
    pub kc_boundaries_with_actuator: Vec<Boundary>,
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::boundaries"))]
    pub kc_boundaries_without_actuator: Vec<Boundary>,
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::boundaries"))]
    pub kc_boundaries_blocks: Vec<Boundary>,
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub sample_period_s: Option<f64>,
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none", serialize_with = "crate::sagittal::serial::some_boundaries"))]
    pub kc_boundaries_sampled: Option<Vec<Boundary>>,
    /// With the P law and a period.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none", serialize_with = "crate::sagittal::serial::some_boundaries"))]
    pub kp_boundaries_sampled: Option<Vec<Boundary>>,
    /// With the P law.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none", serialize_with = "crate::sagittal::serial::some_boundaries"))]
    pub kp_boundaries_with_actuator: Option<Vec<Boundary>>,
}

impl ModelStudy {
    /// The boundaries under `criterion` in K_C.
    pub fn kc_boundaries_of(&self, criterion: Criterion) -> &[Boundary] {
        self.kc_boundaries.iter().find(|(c, _)| *c == criterion).map_or(&[], |(_, b)| b)
    }

    /// The rows of this model: passivity, then P, then PI.
    pub fn rows(&self) -> Vec<StabilityRow> {
        let p = &self.params;
        let mut rows = Vec::new();
        for c in &self.passivity {
            rows.push(StabilityRow::Passivity(PassivityRow {
                k_fd_kg_m_rad: p.k_fd,
                actuator_tau_s: p.actuator_tau,
                law: "passivity",
                k_c: c.k_c,
                full_loop: FullLoopFields::new(&c.analysis.with_actuator, &c.analysis.without_actuator),
                blocks: BlockFields::of(&c.analysis),
                printed_632_max_rel_deviation: c.printed_632_max_rel_deviation,
                kfd_boundaries_kg_m_rad: c.kfd_boundaries.clone(),
                mu: self.scaling.mu,
                sampled: c.sampled.as_ref().map(SampledFields::new),
            }));
        }
        let gain_row = |law, k_p, k_i, full_loop, blocks, ki: &GainBoundaries, kp: &GainBoundaries, sampled: &Option<SampledLoop>| GainRow {
            k_fd_kg_m_rad: p.k_fd,
            actuator_tau_s: p.actuator_tau,
            law,
            k_p,
            k_i_1_s: k_i,
            full_loop,
            blocks,
            ki_boundaries_1_s: ki.continuous.clone(),
            kp_boundaries: kp.continuous.clone(),
            sampled: match (sampled, &ki.sampled, &kp.sampled) {
                (Some(s), Some(ki_s), Some(kp_s)) => Some(SampledGainFields { verdict: SampledFields::new(s), ki_boundaries_sampled_1_s: ki_s.clone(), kp_boundaries_sampled: kp_s.clone() }),
                _ => None,
            },
        };
        if let Some(pl) = &self.p_law {
            for c in &pl.cases {
                let a = &c.analysis;
                let full = FullLoopFields::new(&a.with_actuator, &a.without_actuator);
                rows.push(StabilityRow::Gain(gain_row("P", c.k_p, 0.0, full, BlockFields::of(a), &c.ki_boundaries, &pl.kp_boundaries, &c.sampled)));
            }
        }
        for g in self.pi_law.iter().flatten() {
            for c in &g.cases {
                let a = &c.analysis;
                let full = FullLoopFields::new(&a.with_actuator, &a.without_actuator);
                rows.push(StabilityRow::Gain(gain_row("PI", g.k_p, c.k_i, full, BlockFields::integrator_state(), &g.ki_boundaries, &c.kp_boundaries, &c.sampled)));
            }
        }
        rows
    }

    /// The boundaries of this model.
    pub fn summary(&self, sample_period: Option<f64>) -> BoundarySummary {
        let sampled = sample_period.and(self.kc_boundaries_sampled.clone());
        BoundarySummary {
            k_fd_kg_m_rad: self.params.k_fd,
            kc_boundaries_with_actuator: self.kc_boundaries_of(Criterion::WithActuator).to_vec(),
            kc_boundaries_without_actuator: self.kc_boundaries_of(Criterion::WithoutActuator).to_vec(),
            kc_boundaries_blocks: self.kc_boundaries_of(Criterion::Blocks).to_vec(),
            sample_period_s: sampled.as_ref().and(sample_period),
            kc_boundaries_sampled: sampled,
            kp_boundaries_sampled: self.p_law.as_ref().and_then(|pl| pl.kp_boundaries.sampled.clone()),
            kp_boundaries_with_actuator: self.p_law.as_ref().map(|pl| pl.kp_boundaries.continuous.clone()),
        }
    }
}

impl StabilityStudy {
    /// Rows and boundary summaries, model by model.
    pub fn report(&self) -> StabilityReport {
        StabilityReport {
            rows: self.models.iter().flat_map(ModelStudy::rows).collect(),
            boundaries: self.models.iter().map(|m| m.summary(self.sample_period)).collect(),
        }
    }
}
