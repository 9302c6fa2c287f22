//! Figs 8.10–8.14: curve tracking on Grace (§8.4, `tracking::run`) from the §8.4 initial
//! state, each law on the same reference:
//!
//! - Figs 8.10–8.11: curvature, torsion and speed against the constant reference (8.10) and
//!   the three controls (8.11), for the 2-DOF loop, the feedforward alone and the PI;
//! - Fig. 8.12: the 3-D paths of those runs against the reference helix (placed through the
//!   end of the 2-DOF path: the loop tracks κ, τ, V, not a position);
//! - Figs 8.13–8.14: the same with the reference speed varying as a sinusoid (κ, τ constant).
//!
//! What §8.4 does not print is set here and stated in every caption: the reference helix
//! (κ = 0.95/m, τ = 0.73/m, V = 0.22 m/s: Grace's steady spiral at 30 g, 0.6 cm, 45°), the
//! sinusoid (0.02 m/s, period 60 s), θ(0) = −7.2° (the OCR's "−72°"), the PI's units (SI,
//! added to the feedforward) and the 2-DOF feedback ([`crate::tracking::dc_inverse`], until
//! the H∞ design of §8.3.3 is wired in).

use super::{Figure, FigureData, FigureError};
use crate::tracking::laws::PiGains;
use crate::tracking::reference::Reference;
use crate::tracking::run::{dc_inverse_feedback, run, Law, TrackOutcome, TrackRequest, TrackRunError};
use crate::vehicle::builtin;

/// Which panels a tracking figure draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrackingPanels {
    /// κ, τ, V and the controls against time (Figs 8.10–8.11, 8.13–8.14).
    TimeHistories,
    /// The 3-D paths against the reference helix (Fig. 8.12).
    Path3d,
}

/// A computed tracking figure.
#[derive(Debug, Clone)]
pub struct TrackingFigure {
    pub title: String,
    pub panels: TrackingPanels,
    /// The reference helix placed through the end of the first run's path, at its samples'
    /// times ([`crate::tracking::geometry::helix_through`]); empty for the time histories.
    pub helix: Vec<[f64; 3]>,
    pub reference: Reference,
    /// (label, outcome) per law.
    pub runs: Vec<(String, TrackOutcome)>,
    /// The run length (s).
    pub duration: f64,
}

impl From<TrackRunError> for FigureError {
    fn from(e: TrackRunError) -> Self {
        FigureError::Tracking(Box::new(e))
    }
}

fn conv(x: Option<f64>) -> String {
    x.map_or("— (not by the end)".into(), |v| format!("{v:.1} s"))
}

/// Figs 8.10–8.11 or 8.13–8.14.
pub fn compute(id: &str) -> Result<Figure, FigureError> {
    let vehicle = builtin::load("grace")?;
    let (reference, duration) = match id {
        "8.13-8.14" => (Reference::section_8_4_varying_speed(), 180.0),
        _ => (Reference::section_8_4(), 60.0),
    };
    let laws = vec![
        ("2-DOF (DC-inverse PI feedback)".to_string(), Law::TwoDof(dc_inverse_feedback(&vehicle, &reference)?)),
        ("feedforward".to_string(), Law::Feedforward),
        ("PI (8.50)–(8.52)".to_string(), Law::Pi(PiGains::printed())),
    ];
    let mut runs = Vec::new();
    for (label, law) in laws {
        let mut req = TrackRequest::section_8_4(law);
        req.reference = reference;
        req.duration = duration;
        runs.push((label, run(&vehicle, &req)?));
    }
    let stats: Vec<String> = runs
        .iter()
        .map(|(l, o)| {
            let m = &o.metrics;
            match m.sinusoid {
                Some(x) => format!(
                    "{l}: speed delay {:.1} s, amplitude ratio {:.2}, rms error of κ, τ, V over the last {} s {:.1} %, {:.1} %, {:.1} %",
                    x.delay,
                    x.amplitude_ratio,
                    m.settings.window,
                    100.0 * m.curvature.rms_relative_error,
                    100.0 * m.torsion.rms_relative_error,
                    100.0 * m.speed.rms_relative_error
                ),
                None => format!("{l}: κ, τ, V within 5 % from {}, within 2 % from {}", conv(m.convergence_time[0]), conv(m.convergence_time[1])),
            }
        })
        .collect();
    let (title, what) = match id {
        "8.12" => ("Fig. 8.12: the tracked paths against the reference helix", "The 3-D paths of Grace (depth down) under the three laws against the reference helix κ = 0.95/m, τ = 0.73/m, V = 0.22 m/s, placed through the end of the 2-DOF path"),
        "8.13-8.14" => ("Figs 8.13–8.14: tracking a sinusoidal speed", "Curvature, torsion and speed (Fig. 8.13) and the controls (Fig. 8.14) of Grace tracking V(t) = 0.22 + 0.02·sin(2πt/60 s) m/s at κ = 0.95/m, τ = 0.73/m"),
        _ => ("Figs 8.10–8.11: tracking a steady spiral", "Curvature, torsion and speed (Fig. 8.10) and the controls (Fig. 8.11) of Grace tracking the helix κ = 0.95/m, τ = 0.73/m, V = 0.22 m/s"),
    };
    let caption = format!("{what} from the §8.4 glide; {}.", stats.join("; "));
    let notes = vec![
        "assumed (not printed in §8.4): the reference helix (Grace's steady spiral at m0 = 30 g, r_p1 = 0.6 cm, δ = 45°, rounded), the sinusoid's amplitude and period, θ(0) = −7.2° (the OCR prints −72°; v3/v1 = 0.4 belongs to a glide near −7°), perfect instruments at 10 Hz".into(),
        "the PI gains as printed, in SI, added to the feedforward; its r_p1 ← τ loop (K_P = 0.05 m per 1/m) swings the movable mass between its limits: `glidefish track run --law pi`".into(),
        "the 2-DOF feedback here is (0.5 + 0.2/s)·G0⁻¹ through the spiral's inverse DC gain; the H∞ design of §8.3.3 is `glidefish track design`".into(),
    ];
    let (panels, helix) = if id == "8.12" {
        let o = &runs[0].1;
        let last = o.trajectory.samples.last().expect("a run has samples");
        let times: Vec<f64> = o.trajectory.samples.iter().map(|s| s.t).collect();
        let p_end = [last.state[0], last.state[1], last.state[2]];
        let helix = crate::tracking::geometry::helix_through(&reference.at(last.t), reference.turn, p_end, crate::tracking::geometry::course(&last.state), last.t, &times);
        (TrackingPanels::Path3d, helix)
    } else {
        (TrackingPanels::TimeHistories, Vec::new())
    };
    Ok(Figure { data: FigureData::Tracking(Box::new(TrackingFigure { title: title.into(), panels, helix, reference, runs, duration })), caption, notes })
}
