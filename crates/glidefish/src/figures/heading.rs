//! Figs 7.1–7.7: the sliding-mode heading control of §7.3 on Grace (`heading::run`), from the
//! §7.3 initial state (φ = 0, θ = −30°, ψ = 30°, v1 = 0.27 m/s) with k0 = 10, k3 = 0.01:
//!
//! - Figs 7.1–7.3: yaw, tail angle and sideslip for k1 ∈ {10, 30, 50}, k2 = 1;
//! - Figs 7.4–7.6: the same for k2 ∈ {0.8, 1, 1.2}, k1 = 10 (§7.3 does not print which k1 the
//!   k2 runs use; 10, its first value, is assumed);
//! - Fig. 7.7: the top view (x, y) of those five runs.
//!
//! What §7.3 does not print is set here and stated in every caption: the boundary layer
//! ε = [`EPSILON`] (a wide layer: with the published gains the tail saturates at once, and a
//! thin layer gives a limit cycle instead of the dissertation's return to 0), the tail limit
//! ±[`TAIL_LIMIT_DEG`]°, m0 = 40 g and r_p1 = 5 mm (the experiment's, §7.4), Grace's
//! m_w·r_w3 (the vehicle file's assumed value), 120 s at 10 Hz with ideal instruments (k1 = 30, 50
//! and k2 = 0.8 settle only after 30–52 s). Every
//! run carries its regime report.

use super::{Figure, FigureData, FigureError};
use crate::heading::regime::Regime;
use crate::heading::run::{run, HeadingOutcome, HeadingRequest, HeadingRunError};
use crate::vehicle::builtin;

/// The boundary layer ε of the figures (rad/s).
pub const EPSILON: f64 = 20.0;
/// The tail limit of the figures (deg).
pub const TAIL_LIMIT_DEG: f64 = 15.0;
/// The run length of the figures (s).
pub const DURATION: f64 = 120.0;

/// One run of a heading figure.
#[derive(Debug, Clone)]
pub struct HeadingFigureRun {
    /// "k1 = 10, k2 = 1".
    pub label: String,
    pub k1: f64,
    pub k2: f64,
    pub outcome: HeadingOutcome,
}

/// Which panels a heading figure draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HeadingPanels {
    /// Yaw, tail angle and sideslip against time (Figs 7.1–7.3, 7.4–7.6).
    TimeHistories,
    /// The top view y against x (Fig. 7.7).
    TopView,
}

/// A computed heading figure.
#[derive(Debug, Clone)]
pub struct HeadingFigure {
    /// The figure's title for the plot ("Figs 7.1–7.3: …").
    pub title: String,
    pub panels: HeadingPanels,
    pub runs: Vec<HeadingFigureRun>,
    /// The run length (s).
    pub duration: f64,
}

/// The (k1, k2) pairs of a figure id.
fn gains(id: &str) -> Vec<(f64, f64)> {
    match id {
        "7.1-7.3" => vec![(10.0, 1.0), (30.0, 1.0), (50.0, 1.0)],
        "7.4-7.6" => vec![(10.0, 0.8), (10.0, 1.0), (10.0, 1.2)],
        _ => vec![(10.0, 1.0), (30.0, 1.0), (50.0, 1.0), (10.0, 0.8), (10.0, 1.2)],
    }
}

/// The request of one figure run: §7.3 with k1, k2 and the figures' ε, tail limit, duration.
pub fn request(k1: f64, k2: f64) -> HeadingRequest {
    let mut r = HeadingRequest::section_7_3();
    r.settings.k1 = k1;
    r.settings.k2 = k2;
    r.settings.epsilon = EPSILON;
    r.settings.tail_limit = TAIL_LIMIT_DEG.to_radians();
    r.duration = DURATION;
    r
}

/// A regime report in a sentence, in degrees and seconds.
pub fn regime_text(o: &HeadingOutcome) -> String {
    let r = &o.regime;
    let what = match r.regime {
        Regime::Converged { settling_time, steady_error } => format!("converged: within ±{:.0}° for good from {settling_time:.1} s, steady error {:.2}°", r_band(), steady_error.to_degrees()),
        Regime::SteadyOffset { settling_time, steady_error } => format!("steady offset {:.2}° (settled from {settling_time:.1} s)", steady_error.to_degrees()),
        Regime::LimitCycle { amplitude, period, mean, .. } => format!("limit cycle: amplitude {:.2}°, period {period:.2} s, mean {:.2}°", amplitude.to_degrees(), mean.to_degrees()),
        Regime::Diverged { at, .. } => format!("diverged at {at:.1} s"),
        Regime::NotSettled { error, spread } => format!("not settled: last error {:.2}°, spread {:.2}° over the last 30 s", error.to_degrees(), spread.to_degrees()),
    };
    format!("{what}; tail saturated {:.0} % of the ticks", 100.0 * r.saturated_share)
}

fn r_band() -> f64 {
    crate::heading::regime::RegimeSettings::default().band.to_degrees()
}

impl From<HeadingRunError> for FigureError {
    fn from(e: HeadingRunError) -> Self {
        FigureError::Heading(Box::new(e))
    }
}

/// Figs 7.1–7.3, 7.4–7.6 or 7.7.
pub fn compute(id: &str) -> Result<Figure, FigureError> {
    let vehicle = builtin::load("grace")?;
    let mut runs = Vec::new();
    for (k1, k2) in gains(id) {
        let outcome = run(&vehicle, &request(k1, k2))?;
        runs.push(HeadingFigureRun { label: format!("k1 = {k1}, k2 = {k2}"), k1, k2, outcome });
    }
    let reports: Vec<String> = runs.iter().map(|r| format!("{}: {}", r.label, regime_text(&r.outcome))).collect();
    let (title, panels, what) = match id {
        "7.1-7.3" => ("Figs 7.1–7.3: yaw, tail angle and sideslip for k1 = 10, 30, 50 (k2 = 1)", HeadingPanels::TimeHistories, "Yaw (Fig. 7.1), tail angle (Fig. 7.2) and sideslip β (Fig. 7.3) of Grace under the sliding-mode law (7.26) for k1 = 10, 30, 50 (k0 = 10, k2 = 1, k3 = 0.01)"),
        "7.4-7.6" => ("Figs 7.4–7.6: yaw, tail angle and sideslip for k2 = 0.8, 1, 1.2 (k1 = 10)", HeadingPanels::TimeHistories, "Yaw (Fig. 7.4), tail angle (Fig. 7.5) and sideslip β (Fig. 7.6) of Grace under the sliding-mode law (7.26) for k2 = 0.8, 1, 1.2 (k0 = 10, k1 = 10, k3 = 0.01)"),
        _ => ("Fig. 7.7: top view of the heading runs", HeadingPanels::TopView, "Top view (x, y) of Grace's path under the sliding-mode law (7.26) for the runs of Figs 7.1–7.6 (k0 = 10, k3 = 0.01)"),
    };
    let e = &runs[0].outcome.equilibrium;
    let mw_rw3 = vehicle.mass.mw_rw[2];
    let caption = format!("{what}, from φ = 0, θ = −30°, ψ = 30°, v1 = 0.27 m/s (§7.3); {}.", reports.join("; "));
    let mut notes = vec![
        format!(
            "assumed (not printed in §7.3): boundary layer ε = {EPSILON} rad/s, tail limit ±{TAIL_LIMIT_DEG}°, m0 = 40 g and r_p1 = 5 mm (the experiment's, §7.4; the glide is θ = {:.2}°, V = {:.4} m/s), Grace's m_w·r_w3 = {mw_rw3} kg·m (the vehicle file's assumed value), {DURATION} s at 10 Hz, ideal instruments, servo lag 10 ms",
            e.theta.to_degrees(),
            e.speed
        ),
        "with a thin layer (ε ≈ 1 rad/s, `glidefish heading run`'s default) the same gains give a relay-like yaw limit cycle (≈ 11° at ±15°, period ≈ 3.3 s): `glidefish heading run --epsilon 1/s`".into(),
        "the yaw error takes the printed sign of (7.26); on this model L_g L_f h < 0 (the tail's first yaw response is the other way) and the opposite sign turns away: `glidefish heading run --sign opposite`".into(),
    ];
    if id != "7.1-7.3" {
        notes.push("§7.3 does not print the k1 of the k2 runs (Figs 7.4–7.6): k1 = 10, its first value, is assumed".into());
    }
    Ok(Figure { data: FigureData::Heading(Box::new(HeadingFigure { title: title.into(), panels, runs, duration: DURATION })), caption, notes })
}
