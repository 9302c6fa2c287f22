//! `glidefish track design`: the H∞ tracking feedback at an operating spiral (library
//! `glidefish::tracking::{plant, weights, design}`), printed as JSON or a table, the
//! controller written to `--out FILE.json` for `track run`.

use std::fmt::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use glidefish::dynamics::{Controls, Model};
use glidefish::equilibrium::spiral;
use glidefish::tracking::design::{design, DesignError, DesignOptions, DesignReport};
use glidefish::tracking::plant::{spiral_plant, Coordinates, Output, PlantError, DEFAULT_OUTPUTS, INPUT_NAMES, INPUT_UNITS};
use glidefish::tracking::weights::{self, LowPassOptions, WeightError};
use glidefish::units::Dimension;

use crate::commands::args::{positive_number, quantity};
use crate::commands::spiral::Turn;
use crate::commands::steady::{check_range, map_err, report_json_error};
use crate::commands::vehicle::resolve;
use crate::error::{CliError, CliResult};
use crate::render::json::{self, Layout};

/// The operating spiral (default: m0 = 30 g, r_p1 = 0.6 cm, δ = 45°, as Fig. 8.1), the
/// weights and the reduced order.
#[derive(Debug, Args)]
pub struct DesignArgs {
    /// Built-in vehicle name or vehicle file.
    #[arg(long, default_value = "grace")]
    pub vehicle: String,
    /// Operating spiral by its controls: excess mass [default: 30g with the other two defaults].
    #[arg(long, allow_hyphen_values = true)]
    pub m0: Option<String>,
    /// Movable-mass position [default: 0.6cm].
    #[arg(long, allow_hyphen_values = true)]
    pub rp1: Option<String>,
    /// Tail angle [default: 45deg].
    #[arg(long, allow_hyphen_values = true)]
    pub tail: Option<String>,
    /// Operating spiral by its helix (inverse map, eq 8.37): curvature, e.g. 0.95/m.
    #[arg(long, allow_hyphen_values = true)]
    pub curvature: Option<String>,
    /// Torsion, e.g. 0.73/m.
    #[arg(long, allow_hyphen_values = true)]
    pub torsion: Option<String>,
    /// Speed, e.g. 0.224m/s.
    #[arg(long, allow_hyphen_values = true)]
    pub speed: Option<String>,
    /// Turning direction of the helix (the sign of the yaw rate).
    #[arg(long, value_enum, default_value = "positive")]
    pub turn: Turn,
    /// The weights: the dissertation's (§8.4; γ is then the feedthrough bound 0.1 whatever
    /// the plant) or the conventional low-pass error weight (docs/tracking.md).
    #[arg(long, value_enum, default_value = "printed")]
    pub weights: WeightChoice,
    /// Low-pass weights: the wanted sensitivity bandwidth ω_b, e.g. 0.4rad/s [default: 4 × the
    /// slowest plant pole].
    #[arg(long, allow_hyphen_values = true)]
    pub bandwidth: Option<String>,
    /// Low-pass weights: the sensitivity peak bound M (> 1).
    #[arg(long, default_value = "2")]
    pub peak: String,
    /// Order of the reduced controller (balanced truncation), 0 to the full order.
    #[arg(long, default_value_t = 7)]
    pub order: usize,
    /// The tracked outputs, comma-separated, from: phi, theta, v1, v2, v3, w1, w2, w3, V, alpha, beta.
    #[arg(long, default_value = "phi,theta,v1")]
    pub outputs: String,
    /// Write the reduced controller with its operating point to this JSON file (for `track run`).
    #[arg(long, value_parser = crate::render::paths::file_arg)]
    pub out: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value = "json")]
    pub format: DesignFormat,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum WeightChoice {
    /// A_w = diag(−500, −100, −200), B_w = 9·I, C_w = −I, D_w = 0.1·I, W_u = diag(0.2, 0.05, 0.2).
    Printed,
    /// W_e = (s/M + ω_b)/(s + ω_b·A) per channel on normalised errors, W_u = 1/actuator half range.
    LowPass,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DesignFormat {
    /// One JSON object, one key per line.
    Json,
    /// For people.
    Table,
}

pub fn run(a: DesignArgs) -> CliResult {
    let out = compute(&a).map_err(|e| if a.format == DesignFormat::Json { report_json_error(crate::render::record::Format::Json, e) } else { e })?;
    crate::render::output::write_stdout(out.as_bytes())
}

fn parse_outputs(text: &str) -> CliResult<Vec<Output>> {
    text.split(',').filter(|s| !s.trim().is_empty()).map(|s| Output::parse(s).map_err(|e| CliError::bad(format!("--outputs: {e}")))).collect()
}

fn design_error(e: DesignError) -> CliError {
    if e.is_input_error() {
        CliError::bad(e.to_string())
    } else {
        CliError::failed(e.to_string())
    }
}

fn compute(a: &DesignArgs) -> CliResult<String> {
    let vehicle = resolve(&a.vehicle)?;
    let model = Model::new(&vehicle);
    let outputs = parse_outputs(&a.outputs)?;
    if let Some(out) = &a.out {
        if out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() != Some("json") && !crate::render::output::is_stream(out) {
            return Err(CliError::bad(format!("--out {}: the controller file is JSON (.json)", out.display())));
        }
    }
    let peak = positive_number("--peak", &a.peak)?;
    let bandwidth = a.bandwidth.as_deref().map(|b| quantity("--bandwidth", b, Dimension::ANGULAR_RATE)).transpose()?;
    if a.weights == WeightChoice::Printed && (bandwidth.is_some() || a.peak != "2") {
        return Err(CliError::bad("--bandwidth and --peak shape the low-pass weights: give them with --weights low-pass"));
    }
    let opts = glidefish::equilibrium::NewtonOptions::default();
    let helix = a.curvature.is_some() || a.torsion.is_some() || a.speed.is_some();
    let controls = a.m0.is_some() || a.rp1.is_some() || a.tail.is_some();
    let s = if helix {
        if controls {
            return Err(CliError::bad("give the operating spiral either by its controls (--m0, --rp1, --tail) or by its helix (--curvature, --torsion, --speed), not both"));
        }
        let need = |o: &Option<String>, f: &str| o.clone().ok_or_else(|| CliError::bad(format!("{f} is required with the helix")));
        let k = quantity("--curvature", &need(&a.curvature, "--curvature")?, Dimension::PER_LENGTH)?;
        let t = quantity("--torsion", &need(&a.torsion, "--torsion")?, Dimension::PER_LENGTH)?;
        let v = quantity("--speed", &need(&a.speed, "--speed")?, Dimension::SPEED)?;
        let turn = if a.turn == Turn::Negative { -1.0 } else { 1.0 };
        let inv = spiral::solve_inverse(&model, k, t, v, turn, None, &opts).map_err(map_err)?;
        let u = inv.spiral.controls;
        for (name, value) in [("m0", u.m0), ("r_p1", u.r_p1), ("tail", u.tail)] {
            check_range(&vehicle, name, value).map_err(|e| CliError::failed(format!("the helix needs {e}")))?;
        }
        inv.spiral
    } else {
        let m0 = quantity("--m0", a.m0.as_deref().unwrap_or("30g"), Dimension::MASS)?;
        let rp1 = quantity("--rp1", a.rp1.as_deref().unwrap_or("0.6cm"), Dimension::LENGTH)?;
        let tail = quantity("--tail", a.tail.as_deref().unwrap_or("45deg"), Dimension::ANGLE)?;
        check_range(&vehicle, "m0", m0)?;
        check_range(&vehicle, "r_p1", rp1)?;
        check_range(&vehicle, "tail", tail)?;
        spiral::solve(&model, Controls::new(m0, rp1, tail), None, &opts).map_err(map_err)?
    };
    let plant = spiral_plant(&model, &s, &outputs, Coordinates::BodyVelocity).map_err(|e| match e {
        PlantError::Lti(_) => CliError::failed(e.to_string()),
        e => CliError::bad(format!("--outputs: {e}")),
    })?;
    let w = match a.weights {
        WeightChoice::Printed => weights::printed(),
        WeightChoice::LowPass => weights::low_pass(&plant, &vehicle.actuators, &LowPassOptions { peak, bandwidth, ..LowPassOptions::default() }).map_err(|e| match e {
            WeightError::InvalidOption { .. } | WeightError::EmptyActuatorRange { .. } => CliError::bad(e.to_string()),
            e => CliError::failed(e.to_string()),
        })?,
    };
    if a.weights == WeightChoice::Printed && outputs != DEFAULT_OUTPUTS {
        return Err(CliError::bad(format!("--outputs {}: the printed weights are for the outputs phi,theta,v1 (give --weights low-pass for others)", a.outputs)));
    }
    let d = design(plant, w, &DesignOptions { order: Some(a.order), ..DesignOptions::default() }).map_err(|e| match e {
        DesignError::Order { .. } => CliError::bad(format!("--order {}: {e}", a.order)),
        e => design_error(e),
    })?;
    if let Some(out) = &a.out {
        let file = d.tracking_controller(&vehicle.name, true).to_file();
        crate::render::write_atomic(out, (json::to_string(&file, Layout::Pretty) + "\n").as_bytes())?;
    }
    let r = d.report(&vehicle.name);
    Ok(match a.format {
        DesignFormat::Json => json::to_string(&r, Layout::Pretty) + "\n",
        DesignFormat::Table => table(&r),
    })
}

fn matrix(s: &mut String, name: &str, m: &[Vec<f64>]) {
    let _ = writeln!(s, "{name} =");
    if m.is_empty() || m[0].is_empty() {
        let _ = writeln!(s, "  (empty)");
    }
    for row in m.iter().filter(|r| !r.is_empty()) {
        let _ = writeln!(s, "  {}", row.iter().map(|x| format!("{x:>13.5e}")).collect::<Vec<_>>().join(" "));
    }
}

fn norm(x: Option<f64>, note: &Option<String>) -> String {
    match (x, note) {
        (Some(v), _) => format!("{v:.6}"),
        (None, Some(n)) => format!("none ({n})"),
        (None, None) => "none".to_string(),
    }
}

fn table(r: &DesignReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "operating spiral of {}: m0 = {:.4} g, r_p1 = {:.4} cm, tail = {:.4} deg; κ = {:.5} 1/m, τ = {:.5} 1/m, V = {:.5} m/s",
        r.vehicle,
        r.m0_kg * 1e3,
        r.r_p1_m * 1e2,
        r.tail.to_degrees(),
        r.curvature_per_m,
        r.torsion_per_m,
        r.speed_m_s
    );
    let _ = writeln!(
        s,
        "plant: 8 states, inputs ({}) in ({}), outputs ({}); poles: {}",
        INPUT_NAMES.join(", "),
        INPUT_UNITS.join(", "),
        r.outputs.join(", "),
        r.plant_poles.iter().map(|z| format!("{:.4}{:+.4}j", z[0], z[1])).collect::<Vec<_>>().join(", ")
    );
    match &r.low_pass {
        None => {
            let _ = writeln!(s, "weights: printed (§8.4): W_e = 0.1 − 9/(s + a), a = 500, 100, 200; W_u = diag(0.2, 0.05, 0.2)");
        }
        Some(lp) => {
            let _ = writeln!(
                s,
                "weights: low-pass W_e = (s/M + ω_b)/(s + ω_b·A)/range: M = {}, A = {}, ω_b = {:.5} rad/s, ranges ({}); W_u = 1/half range ({})",
                lp.peak,
                lp.dc,
                lp.bandwidth,
                lp.output_ranges.iter().map(|x| format!("{x:.5}")).collect::<Vec<_>>().join(", "),
                lp.actuator_half_ranges.iter().map(|x| format!("{x:.5}")).collect::<Vec<_>>().join(", ")
            );
        }
    }
    let _ = writeln!(s, "generalised plant: {} states", r.generalised_states);
    let _ = writeln!(
        s,
        "γ = {:.6} (bracket [{:.6}, {:.6}], {} iterations); feedthrough bound σ̄(D_w D_r) = {:.6}",
        r.gamma, r.gamma_bracket[0], r.gamma_bracket[1], r.gamma_iterations, r.feedthrough_bound
    );
    let _ = writeln!(s, "Hankel singular values of the full controller: {}", r.hankel_singular_values.iter().map(|x| format!("{x:.4e}")).collect::<Vec<_>>().join(", "));
    let _ = writeln!(s, "balanced truncation to order {}: error bound 2Σσ_i = {:.4e}", r.reduced_order, r.error_bound);
    for (name, l, n, note) in [("full", &r.full_loop, r.full_closed_loop_norm, &r.full_closed_loop_norm_note), ("reduced", &r.reduced_loop, r.reduced_closed_loop_norm, &r.reduced_closed_loop_norm_note)] {
        let _ = writeln!(
            s,
            "{name} controller (order {}): ‖T_zw‖∞ = {}; loop with the plant {}; σ̄(S(0)) = {:.4e}, peak σ̄(S) = {:.4} at {:.4} rad/s, sensitivity bandwidth {}",
            l.order,
            norm(n, note),
            if l.stable { "stable" } else { "UNSTABLE" },
            l.dc_sensitivity,
            l.sensitivity_peak,
            l.sensitivity_peak_frequency,
            l.sensitivity_bandwidth.map_or("none (σ̄(S) ≥ 1/√2 at 1e-4 rad/s)".to_string(), |w| format!("{w:.5} rad/s"))
        );
    }
    for (name, k) in [("full", &r.full_controller), ("reduced", &r.reduced_controller)] {
        let _ = writeln!(s, "\n{name} controller (order {}) δu = K(s) e (e = r − y; δu = (δr_p1 m, δm0 kg, δtail rad)):", k.order);
        matrix(&mut s, "A", &k.A);
        matrix(&mut s, "B", &k.B);
        matrix(&mut s, "C", &k.C);
        matrix(&mut s, "D", &k.D);
    }
    s
}
