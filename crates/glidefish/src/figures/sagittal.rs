//! Figs 6.2–6.6: closed-loop runs of the sagittal model (`sagittal run` presets) with
//! K_Fδ = 2.95 kg/m/rad, the settling times, peak commands and observer errors for the
//! caption.

use super::args::quantity;
use super::{Figure, FigureData, FigureError};
use crate::control::pid::PiGains;
use crate::sagittal::model::SagittalParams;
use crate::sagittal::study::run::{self as study, Preset, RunRequest};
use crate::units::Dimension;

/// K_Fδ of the figures, the misplaced-decimal reading of §6.2.3.
const K_FD: &str = "2.95kg/m/rad";

/// A sagittal figure's preset.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Recipe {
    /// As `sagittal run --scenario` names it.
    pub scenario: &'static str,
    pub preset: Preset,
}

impl Recipe {
    pub fn of(id: &str) -> Self {
        match id {
            "6.2" => Recipe { scenario: "fig-6.2", preset: Preset::Fig62 },
            "6.3-6.4" => Recipe { scenario: "fig-6.3-6.4", preset: Preset::Fig6364 },
            _ => Recipe { scenario: "fig-6.5-6.6", preset: Preset::Fig6566 },
        }
    }

    /// The command line (without `glidefish`) writing `csv` (every sample) and `svg`.
    pub fn argv(&self, csv: &str, svg: &str) -> Vec<String> {
        ["sagittal", "run", "--scenario", self.scenario, "--k-fd", K_FD, "--csv", csv, "--plot", svg, "--format", "csv"].map(String::from).to_vec()
    }

    /// The request of `sagittal run --scenario S --k-fd 2.95kg/m/rad` with the command's
    /// defaults (actuator τ = 10 ms, P/PI gains K_p = 0.5, K_i = 0.1/s, |u_δ| ≤ 45°).
    pub fn request(&self) -> Result<RunRequest, FigureError> {
        let params = SagittalParams::CHAPTER6.with_actuator_tau(quantity("10ms", Dimension::TIME)?).with_k_fd(quantity(K_FD, Dimension::MASS_PER_LENGTH_PER_RAD)?);
        let mut req = RunRequest::preset(self.preset, params);
        req.gains = PiGains { k_p: 0.5, k_i: 0.1, u_max: quantity("45deg", Dimension::ANGLE)? };
        Ok(req)
    }
}

/// Fig. 6.2, Figs 6.3–6.4 or Figs 6.5–6.6.
pub fn compute(id: &str) -> Result<Figure, FigureError> {
    let st = study::run(&Recipe::of(id).request()?)?;
    let metrics = st.records();
    let st_text = |i: usize| match metrics[i].settling_time_s {
        Some(t) if t.is_finite() => format!("{t:.2} s"),
        _ => "does not settle".into(),
    };
    let kfd_note = "K_Fδ = 2.95 kg/m/rad, the misplaced-decimal reading of §6.2.3: with the printed 29.5 the dissertation's K_C = 2 loop is unstable on the full model (docs/chapter6.md; `--k-fd 29.5kg/m/rad` shows it)".to_string();
    let (caption, mut notes) = match id {
        "6.2" => (
            format!(
                "Glide angle and control of the sagittal model from θ_g = −35° (V = 0.2 m/s): the open loop settles to θ_ge within 2 % of the initial error in {}, passivity control (6.30) with K_C = 2 in {} (peak |u_δ| {:.2}°).",
                st_text(0),
                st_text(1),
                metrics[1].peak_command_deg
            ),
            vec![],
        ),
        "6.3-6.4" => {
            let rows: Vec<String> = (0..metrics.len()).map(|i| format!("{}: peak |u_δ| {:.2}°, settles in {}", metrics[i].controller, metrics[i].peak_command_deg, st_text(i))).collect();
            (format!("Control effort u_δ (Fig. 6.3) and glide angle (Fig. 6.4) of passivity control for several K_C: {}.", rows.join("; ")), vec![])
        }
        _ => {
            let rms = metrics[0].observer.as_ref().map_or(f64::NAN, |o| o.observer_rms_theta_g_deg);
            (
                format!(
                    "Measured (noisy) and true pitch (Fig. 6.5) and the observer's glide-angle estimate beside the true one (Fig. 6.6), passivity K_C = 2 on the true state, pitch noise variance 0.1 rad² per sample (σ = {:.1}°): the estimate's RMS error after 10 s is {:.2}°.",
                    metrics[0].noise_std_deg, rms
                ),
                vec!["the dissertation's \"variance R = 0.1\" has no unit; rad² is used here, `--noise-var 0.1deg^2` gives the other reading (docs/chapter6.md)".into()],
            )
        }
    };
    notes.push(kfd_note);
    Ok(Figure { data: FigureData::Sagittal(Box::new(st)), caption, notes })
}
