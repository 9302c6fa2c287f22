//! An identification request, independent of any front end: a vehicle, an observation file
//! (parsed by [`super::file`]), the parameters to fit with optional starting values, how to
//! read the file (outputs, σ rules, row selection) and the mass M of eq (4.10) for files with
//! a z_cg column. [`identify`] checks the request, builds the [`Problem`] and fits it; the
//! [`Identification`] it returns holds everything a report needs, and the fitted values as
//! updates of the vehicle file ([`Identification::vehicle_updates`]).
//!
//! ```
//! use glidefish::identify::request::{identify, Request};
//! use glidefish::identify::{file::DataSpec, FitOptions, Parameter};
//! let vehicle = glidefish::vehicle::builtin::load("miniature-glider").unwrap();
//! let data = glidefish::reference::TABLE_5_2.data().unwrap();
//! let fit = vec![(Parameter::parse("mw_rw3", &vehicle).unwrap(), None)];
//! let req = Request { vehicle: &vehicle, data: &data, fit, spec: DataSpec::default(), zcg_mass: None, options: FitOptions::default() };
//! let id = identify(&req).unwrap();
//! assert!((id.fit.parameters[0].value - 0.0060).abs() < 5e-5);
//! ```

use super::file::{observations, DataSpec, Dataset, ObservationFileError};
use super::{fit, Fit, FitOptions, IdentifyError, MotionKind, Parameter, Problem, Target};
use crate::datafile::DataFile;
use crate::dynamics::Model;
use crate::units::{format_number, format_si, Dimension};
use crate::vehicle::writer::FieldUpdate;
use crate::vehicle::{Control, OutOfRange, Vehicle};

/// What to fit, to what, and how.
#[derive(Debug, Clone)]
pub struct Request<'a> {
    pub vehicle: &'a Vehicle,
    pub data: &'a DataFile,
    /// The parameters, each with its starting value (SI; `None`: the vehicle's value).
    pub fit: Vec<(Parameter, Option<f64>)>,
    pub spec: DataSpec,
    /// The mass M in m_w·r_w3 = z_cg·M (eq 4.10), needed by files with a z_cg column; the
    /// starting value when `zcg_mass` is fitted.
    pub zcg_mass: Option<f64>,
    pub options: FitOptions,
}

/// A finished fit with everything a report needs.
#[derive(Debug, Clone)]
pub struct Identification {
    /// The observation file's path or name.
    pub origin: String,
    pub vehicle_name: String,
    pub dataset: Dataset,
    pub problem: Problem,
    /// Each parameter's value in the vehicle (for zcg_mass: the given mass).
    pub vehicle_values: Vec<f64>,
    pub fit: Fit,
}

/// Why a request cannot be carried out. Every variant but [`RequestError::Fit`] with a fit
/// failure is a request that cannot be right (see [`RequestError::is_bad_input`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RequestError {
    #[error(transparent)]
    File(#[from] ObservationFileError),
    #[error("give at least one parameter to fit with --fit NAME (allowed: {})", Parameter::names().join(", "))]
    NoParameters,
    /// A row's control outside the vehicle's actuator range (as for steady spirals and glides).
    #[error("{at}: {source}")]
    OutsideActuatorRange {
        at: String,
        #[source]
        source: OutOfRange,
    },
    #[error("{origin}: the rows give z_cg, and m_w·r_w3 = z_cg·M (eq 4.10) needs the mass M: give {} with --zcg-mass (e.g. 4.2kg, the glider's weight in Table 4.3)", if *fitted { "its starting value" } else { "it" })]
    ZcgMassNeeded { origin: String, fitted: bool },
    #[error("--zcg-mass: {origin} has no z_cg column, so the mass is not used")]
    ZcgMassUnused { origin: String },
    #[error("--write-vehicle: the vehicle file {origin} has no field {path} to hold the fitted {parameter}; add it to the file first")]
    NoFieldFor { origin: String, path: String, parameter: String },
    #[error("--write-vehicle: zcg_mass is not a field of a vehicle file (m_w·r_w3 is set row by row from z_cg); nothing to write")]
    NothingToWrite,
    #[error(transparent)]
    Fit(#[from] IdentifyError),
}

impl RequestError {
    /// Whether the request itself is wrong (rather than the fit failing).
    pub fn is_bad_input(&self) -> bool {
        match self {
            RequestError::Fit(e) => e.is_bad_input(),
            _ => true,
        }
    }
}

impl IdentifyError {
    /// Whether the error is a request that cannot be right (an unknown or repeated parameter,
    /// no or invalid observations, too few residuals, a conflict, an insensitive parameter),
    /// rather than a fit that failed.
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            IdentifyError::UnknownParameter { .. }
                | IdentifyError::DuplicateParameter(_)
                | IdentifyError::NoParameters
                | IdentifyError::NoObservations
                | IdentifyError::InvalidObservation { .. }
                | IdentifyError::TooFewResiduals { .. }
                | IdentifyError::Conflict(_)
                | IdentifyError::Insensitive(_)
        )
    }
}

/// Six significant digits, for messages.
/// Read the observations, check the request, build the problem and fit it.
pub fn identify(req: &Request) -> Result<Identification, RequestError> {
    if req.fit.is_empty() {
        return Err(RequestError::NoParameters);
    }
    let dataset = observations(req.data, &req.spec)?;
    // every row's controls inside the vehicle's actuator ranges, as for steady spirals and glides
    for (o, line) in dataset.observations.iter().zip(&dataset.lines) {
        let at = format!("{}:{line}", req.data.origin);
        let in_range = |c: Control, x: f64| req.vehicle.check_control(c, x).map_err(|source| RequestError::OutsideActuatorRange { at: at.clone(), source });
        in_range(Control::M0, o.controls.m0)?;
        in_range(Control::RP1, o.controls.r_p1)?;
        if o.kind == MotionKind::Spiral {
            in_range(Control::Tail, o.controls.tail)?;
        }
    }
    let parameters: Vec<Parameter> = req.fit.iter().map(|(p, _)| p.clone()).collect();
    let fits_zcg_mass = parameters.iter().any(|p| p.target == Target::ZcgMass);
    if dataset.has_zcg && req.zcg_mass.is_none() {
        return Err(RequestError::ZcgMassNeeded { origin: req.data.origin.clone(), fitted: fits_zcg_mass });
    }
    if !dataset.has_zcg && req.zcg_mass.is_some() && !fits_zcg_mass {
        return Err(RequestError::ZcgMassUnused { origin: req.data.origin.clone() });
    }
    let problem = Problem { model: Model::new(req.vehicle), parameters, observations: dataset.observations.clone(), zcg_mass: req.zcg_mass };
    let vehicle_values: Vec<f64> = problem.initial_values();
    let initial: Vec<f64> = req.fit.iter().zip(&vehicle_values).map(|((_, s), v)| s.unwrap_or(*v)).collect();
    let fit = fit(&problem, Some(&initial), &req.options)?;
    Ok(Identification {
        origin: req.data.origin.clone(),
        vehicle_name: req.vehicle.name.clone(),
        dataset,
        problem,
        vehicle_values,
        fit,
    })
}

/// Check, before fitting, that every fitted parameter but zcg_mass has a field of the vehicle
/// file (`origin` names it) to go into, and that there is something to write.
pub fn check_writable(fit: &[(Parameter, Option<f64>)], vehicle: &Vehicle, origin: &str) -> Result<(), RequestError> {
    let mut writable = 0;
    for (p, _) in fit {
        if let Some((path, _)) = p.file_field(1.0, vehicle) {
            if !vehicle.fields.iter().any(|fi| fi.path == path) {
                return Err(RequestError::NoFieldFor { origin: origin.to_string(), path, parameter: p.name.clone() });
            }
            writable += 1;
        }
    }
    if writable == 0 && !fit.is_empty() {
        return Err(RequestError::NothingToWrite);
    }
    Ok(())
}

/// The fitted values as updates of the vehicle file, and the parameters that are not fields
/// of a vehicle file (zcg_mass), by index.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleUpdates {
    pub updates: Vec<FieldUpdate>,
    pub not_fields: Vec<usize>,
}

impl Identification {
    /// The fitted values as vehicle-file updates (provenance "identified"): each value rounded
    /// to two significant digits of its standard error, with a note naming the data, the
    /// outputs, the standard error and the value before.
    pub fn vehicle_updates(&self, vehicle: &Vehicle) -> VehicleUpdates {
        let outputs: Vec<&str> = self.dataset.fitted.iter().map(|(_, c)| c.as_str()).collect();
        let file = self.origin.rsplit(['/', '\\']).next().unwrap_or(&self.origin);
        let mut updates = Vec::new();
        let mut not_fields = Vec::new();
        for (i, (p, fp)) in self.problem.parameters.iter().zip(&self.fit.parameters).enumerate() {
            let Some((path, file_value)) = p.file_field(fp.value, vehicle) else {
                not_fields.push(i);
                continue;
            };
            // the field's value is linear in the parameter: the field of a unit value is the
            // factor that converts the error too (also when the fitted value is 0)
            let factor = p.file_field(1.0, vehicle).map_or(1.0, |(_, f)| f);
            let se = (fp.standard_error * factor).abs();
            let si_value = round_to_error(file_value, se);
            let unit = vehicle.fields.iter().find(|f| f.path == path).map(|f| f.si_unit).unwrap_or("");
            let with_unit = |x: f64| {
                let n = if x.is_finite() && x != 0.0 { format!("{x:.2e}") } else { format_number(x) };
                if unit.is_empty() {
                    n
                } else {
                    format!("{n} {unit}")
                }
            };
            // the scaled standard error needs m > n residuals (s² = χ²/(m − n))
            let se_text = if se.is_finite() { with_unit(se) } else { "undetermined (as many residuals as parameters)".to_string() };
            let note = format!(
                "glidefish identify: fitted to {file} ({} {}s; outputs {}); standard error {}; before: {}",
                self.dataset.observations.len(),
                self.dataset.kind.as_str(),
                outputs.join(" "),
                se_text,
                format_si(self.vehicle_values[i] * factor, dimension_of(unit)),
            );
            updates.push(FieldUpdate { path, si_value, note });
        }
        VehicleUpdates { updates, not_fields }
    }
}

fn dimension_of(si_unit: &str) -> Dimension {
    Dimension::ALL.iter().copied().find(|d| d.si_unit() == si_unit).unwrap_or(Dimension::DIMENSIONLESS)
}

/// Round `value` to two significant digits of its standard error (all digits if the error
/// is not a positive finite number).
pub fn round_to_error(value: f64, se: f64) -> f64 {
    if !(se > 0.0 && se.is_finite()) || value == 0.0 {
        return value;
    }
    let step = 10f64.powi(se.log10().floor() as i32 - 1);
    let r = (value / step).round() * step;
    // drop the binary noise of the multiplication: 10 significant digits at most
    format!("{r:.9e}").parse().unwrap_or(r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::builtin;

    #[test]
    fn rounding_keeps_two_digits_of_the_error() {
        assert_eq!(round_to_error(0.006001204, 1.3e-7), 0.00600120);
        assert_eq!(round_to_error(0.58289123, 0.0042), 0.5829);
        assert_eq!(round_to_error(12.345, f64::NAN), 12.345);
        assert_eq!(round_to_error(-1.23456, 0.05), -1.235);
    }

    #[test]
    fn bad_requests_are_named() {
        let v = builtin::load("miniature-glider").unwrap();
        let t41 = crate::reference::TABLE_4_1.data().unwrap();
        let large = DataSpec { select: vec![("wings".into(), "large".into())], ..Default::default() };
        let cd0 = vec![(Parameter::parse("CD0", &v).unwrap(), None)];
        let req = |fit: Vec<(Parameter, Option<f64>)>, zcg_mass| Request { vehicle: &v, data: &t41, fit, spec: large.clone(), zcg_mass, options: FitOptions::default() };
        assert_eq!(identify(&req(vec![], None)).unwrap_err(), RequestError::NoParameters);
        let e = identify(&req(cd0.clone(), None)).unwrap_err();
        assert!(matches!(e, RequestError::ZcgMassNeeded { fitted: false, .. }), "{e}");
        assert!(e.to_string().contains("give it with --zcg-mass"), "{e}");
        let mut small = v.clone();
        small.actuators.m0.max = 0.005;
        let r = Request { vehicle: &small, ..req(cd0.clone(), Some(4.2)) };
        let e = identify(&r).unwrap_err().to_string();
        assert_eq!(e, "crates/glidefish/data/dissertation/table_4_1_steady_glide.csv:6: m0 = 10g is outside the actuator range of miniature-glider [-30g, 5g] (vehicle file [actuators])".replace("-30g", &format!("{}g", crate::units::round6(v.actuators.m0.min * 1e3))));
        let zm = vec![(Parameter::zcg_mass(), None)];
        assert_eq!(check_writable(&zm, &v, "x.toml").unwrap_err(), RequestError::NothingToWrite);
        assert!(check_writable(&cd0, &v, "x.toml").is_ok());
    }
}
