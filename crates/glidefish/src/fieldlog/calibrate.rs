//! Calibration from a field log: each steady segment becomes an [`Observation`] of
//! [`crate::identify`] and named vehicle parameters are fitted to them with
//! [`identify::fit`] (Levenberg–Marquardt on the steady-motion equations).
//!
//! A glide segment observes pitch θ and the depth rate −V sin θ_g
//! ([`Output::VerticalSpeed`]); a spiral segment θ, roll φ, the yaw rate ω3 and the depth
//! rate k·v. Each σ is the standard error of the segment's mean (std/√n; see
//! [`super::segments`]), no smaller than [`SIGMA_FLOOR_ANGLE`] or [`SIGMA_FLOOR_RATE`], so a
//! quantised log does not give a σ of 0.

use super::compare::describe_controls;
use super::segments::Segment;
use super::FieldLogError;
use crate::dynamics::{Controls, Model};
use crate::identify::request::round_to_error;
use crate::identify::{self, Fit, FitOptions, Measurement, MotionKind, Observation, Output, Parameter, Problem};
use crate::units::format_si;
use crate::vehicle::writer::FieldUpdate;
use crate::vehicle::{Control, Vehicle};

/// Smallest σ of an angle (0.01°, rad).
pub const SIGMA_FLOOR_ANGLE: f64 = 0.01 * std::f64::consts::PI / 180.0;
/// Smallest σ of a rate (SI: m/s or rad/s).
pub const SIGMA_FLOOR_RATE: f64 = 1e-5;

/// The segments as observations (labels `LOG:LINE-LINE (segment N, KIND)`).
pub fn observations(segments: &[Segment], origin: &str) -> Vec<Observation> {
    let file = origin.rsplit(['/', '\\']).next().unwrap_or(origin);
    segments
        .iter()
        .map(|s| {
            let m = |output, stat: super::segments::Stat, floor: f64| Measurement { output, value: stat.mean, sigma: stat.sem.max(floor) };
            let kind = s.kind.motion();
            let mut measurements = vec![m(Output::Theta, s.pitch, SIGMA_FLOOR_ANGLE)];
            if kind == MotionKind::Spiral {
                measurements.push(m(Output::Phi, s.roll, SIGMA_FLOOR_ANGLE));
                measurements.push(m(Output::W3, s.yaw_rate, SIGMA_FLOOR_RATE));
            }
            measurements.push(m(Output::VerticalSpeed, s.depth_rate, SIGMA_FLOOR_RATE));
            let controls = if kind == MotionKind::Glide { Controls { tail: 0.0, ..s.controls } } else { s.controls };
            Observation {
                label: format!("{file}:{}-{} (segment {}, {})", s.line_start, s.line_end, s.index, s.kind.as_str()),
                kind,
                controls,
                z_cg: None,
                measurements,
            }
        })
        .collect()
}

/// A finished calibration.
#[derive(Debug, Clone)]
pub struct Calibration {
    /// The log's path or name.
    pub origin: String,
    pub problem: Problem,
    /// Each parameter's value in the vehicle.
    pub vehicle_values: Vec<f64>,
    pub fit: Fit,
}

/// Fit `parameters` (each with an optional starting value, SI) of `vehicle` to the segments.
/// Every segment's controls must be inside the vehicle's actuator ranges.
pub fn calibrate(vehicle: &Vehicle, segments: &[Segment], origin: &str, parameters: &[(Parameter, Option<f64>)], opts: &FitOptions) -> Result<Calibration, FieldLogError> {
    if segments.is_empty() {
        return Err(FieldLogError::NoSegments { origin: origin.into() });
    }
    for s in segments {
        let check = |c: Control, x: f64| {
            vehicle.check_control(c, x).map_err(|source| FieldLogError::OutsideActuatorRange { segment: s.index, controls: describe_controls(&s.controls), source })
        };
        check(Control::M0, s.controls.m0)?;
        check(Control::RP1, s.controls.r_p1)?;
        if s.kind.motion() == MotionKind::Spiral {
            check(Control::Tail, s.controls.tail)?;
        }
    }
    let problem = Problem { model: Model::new(vehicle), parameters: parameters.iter().map(|(p, _)| p.clone()).collect(), observations: observations(segments, origin), zcg_mass: None };
    let vehicle_values = problem.initial_values();
    let start: Vec<f64> = parameters.iter().zip(&vehicle_values).map(|((_, s), v)| s.unwrap_or(*v)).collect();
    let fit = identify::fit(&problem, Some(&start), opts)?;
    Ok(Calibration { origin: origin.into(), problem, vehicle_values, fit })
}

impl Calibration {
    /// The fitted values as vehicle-file updates (provenance "identified"), each rounded to two
    /// significant digits of its standard error, with a note naming the log, the segments and
    /// the value before (as `glidefish identify` writes them). Parameters that are not fields
    /// of a vehicle file are left out.
    pub fn vehicle_updates(&self, vehicle: &Vehicle) -> Vec<FieldUpdate> {
        let file = self.origin.rsplit(['/', '\\']).next().unwrap_or(&self.origin);
        let mut updates = Vec::new();
        for (i, (p, fp)) in self.problem.parameters.iter().zip(&self.fit.parameters).enumerate() {
            let Some((path, file_value)) = p.file_field(fp.value, vehicle) else { continue };
            let factor = p.file_field(1.0, vehicle).map_or(1.0, |(_, f)| f);
            let se = (fp.standard_error * factor).abs();
            let dim = crate::units::Dimension::ALL.iter().copied().find(|d| vehicle.fields.iter().any(|f| f.path == path && f.si_unit == d.si_unit())).unwrap_or(crate::units::Dimension::DIMENSIONLESS);
            let note = format!(
                "glidefish log compare --identify: fitted to the {} steady segments of {file}; standard error {}; before: {}",
                self.problem.observations.len(),
                if se.is_finite() { format_si(se, dim) } else { "undetermined".into() },
                format_si(self.vehicle_values[i] * factor, dim),
            );
            updates.push(FieldUpdate { path, si_value: round_to_error(file_value, se), note });
        }
        updates
    }
}

/// One fitted parameter of a calibration, for reports (SI units of the parameter).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ParameterReport {
    pub name: String,
    pub unit: &'static str,
    /// The vehicle's value.
    pub vehicle: f64,
    pub initial: f64,
    pub value: f64,
    /// Scaled by the reduced chi-square.
    pub standard_error: f64,
    /// The σ of the segments taken as the true standard deviations.
    pub standard_error_unscaled: f64,
}

/// One residual of a calibration, for reports (SI, angles in rad).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ResidualReport {
    pub segment: String,
    pub output: &'static str,
    pub observed: f64,
    pub predicted: f64,
    pub sigma: f64,
    /// (predicted − observed)/σ.
    pub normalised: f64,
}

/// A calibration's result as a report.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct CalibrationReport {
    pub log: String,
    pub segments: usize,
    pub parameters: Vec<ParameterReport>,
    pub chi_square: f64,
    pub initial_chi_square: f64,
    pub degrees_of_freedom: usize,
    pub reduced_chi_square: f64,
    pub iterations: usize,
    pub convergence: String,
    pub residuals: Vec<ResidualReport>,
}

impl Calibration {
    /// The result as a report.
    pub fn report(&self) -> CalibrationReport {
        let f = &self.fit;
        CalibrationReport {
            log: self.origin.clone(),
            segments: self.problem.observations.len(),
            parameters: f
                .parameters
                .iter()
                .zip(&self.vehicle_values)
                .map(|(p, v)| ParameterReport {
                    name: p.name.clone(),
                    unit: p.unit,
                    vehicle: *v,
                    initial: p.initial,
                    value: p.value,
                    standard_error: p.standard_error,
                    standard_error_unscaled: p.standard_error_unscaled,
                })
                .collect(),
            chi_square: f.chi_square,
            initial_chi_square: f.initial_chi_square,
            degrees_of_freedom: f.degrees_of_freedom,
            reduced_chi_square: f.reduced_chi_square,
            iterations: f.iterations,
            convergence: f.convergence.to_string(),
            residuals: f
                .residuals
                .iter()
                .map(|r| ResidualReport { segment: r.label.clone(), output: r.output.name(), observed: r.observed, predicted: r.predicted, sigma: r.sigma, normalised: r.normalised })
                .collect(),
        }
    }
}
