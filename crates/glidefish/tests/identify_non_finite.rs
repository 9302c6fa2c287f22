//! issue 16: `identify --sigma theta=1e-320deg` reported "converged" with χ² inf and wrote
//! "standard error NaN" into a vehicle file marked identified. A σ whose 1/σ² overflows is
//! refused where it is given (the σ rule, a sigma column, a cell's rounding), and a fit whose
//! residuals, Jacobian or covariance are not finite is an error, never a result.

use glidefish::datafile::DataFile;
use glidefish::dynamics::{Controls, Model};
use glidefish::identify::file::{sigma_rule, DataSpec, ObservationFileError, SIGMA_RANGE};
use glidefish::identify::request::{identify, Request, RequestError};
use glidefish::identify::{fit, FitOptions, IdentifyError, Measurement, MotionKind, Observation, Output, Parameter, Problem};
use glidefish::numerics::levenberg_marquardt::Quantity;

const TABLE_5_2_ROW: &str = "m0_g,r_p1_cm,delta_deg,theta_deg,phi_deg,w3_rad_s,V_m_s,alpha_deg,beta_deg\n25,0.3,45,-44.5,-31.0,0.425,0.264,-0.914,4.10\n";

#[test]
fn a_sigma_whose_inverse_square_overflows_is_refused_at_the_rule() {
    let tiny = 1e-320f64.to_radians();
    let e = sigma_rule("theta", tiny, "1e-320deg").unwrap_err();
    assert!(matches!(e, ObservationFileError::SigmaOutOfRange { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(msg.starts_with("--sigma theta: 1e-320deg is ") && msg.contains("outside the range of a standard deviation, 1e-100 to 1e100 rad"), "{msg}");
    assert!(sigma_rule("V", f64::INFINITY, "inf m/s").is_err());
    // the bounds themselves are allowed
    assert!(sigma_rule("theta", SIGMA_RANGE.0, "1e-100rad").is_ok() && sigma_rule("V", SIGMA_RANGE.1, "1e100m/s").is_ok());
    assert_eq!(sigma_rule("theta", 0.001, "0.001rad").unwrap().1, 0.001);
}

#[test]
fn a_sigma_column_out_of_range_names_the_line_and_column() {
    let v = glidefish::vehicle::builtin::load("miniature-glider").unwrap();
    let text = "m0_g,r_p1_cm,delta_deg,theta_deg,sigma_theta_deg,V_m_s\n25,0.3,45,-44.5,0.05,0.264\n25,0.4,45,-46.8,1e-320,0.267\n";
    let data = DataFile::parse(text, "obs.csv").unwrap();
    let req = Request { vehicle: &v, data: &data, fit: vec![(Parameter::parse("mw_rw3", &v).unwrap(), None)], spec: DataSpec::default(), zcg_mass: None, options: FitOptions::default() };
    let e = identify(&req).unwrap_err();
    assert!(e.is_bad_input(), "{e:?}");
    let msg = e.to_string();
    assert!(msg.starts_with("obs.csv:3: column theta_deg: the standard deviation 1.7") && msg.contains("rad is outside 1e-100 to 1e100 rad"), "{msg}");
    assert!(matches!(e, RequestError::File(ObservationFileError::SigmaCellOutOfRange { .. })), "{e:?}");
}

/// The library below the boundary: a problem built by hand with σ = 1e-320° must not fit.
#[test]
fn non_finite_residuals_are_an_error_not_a_converged_fit() {
    let v = glidefish::vehicle::builtin::load("miniature-glider").unwrap();
    let obs = Observation {
        label: "row 1".into(),
        kind: MotionKind::Spiral,
        controls: Controls::new(0.025, 0.003, 45f64.to_radians()),
        z_cg: None,
        measurements: vec![
            Measurement { output: Output::Theta, value: -44.5f64.to_radians(), sigma: 1e-320f64.to_radians() },
            Measurement { output: Output::Speed, value: 0.264, sigma: 0.0005 },
        ],
    };
    let problem = Problem { model: Model::new(&v), parameters: vec![Parameter::parse("mw_rw3", &v).unwrap()], observations: vec![obs], zcg_mass: None };
    let e = fit(&problem, None, &FitOptions::default()).unwrap_err();
    match &e {
        IdentifyError::NonFinite { what, chi_square, .. } => {
            assert_eq!(*what, Quantity::StartingPoint);
            assert!(chi_square.is_infinite());
        }
        e => panic!("not a non-finite error: {e:?}"),
    }
    assert!(!e.is_bad_input(), "a failed computation (exit 1)");
    assert!(e.to_string().contains("not finite"), "{e}");
}

/// As many residuals as parameters: the scaled standard error does not exist, and the
/// vehicle file's note says so instead of writing NaN.
#[test]
fn no_nan_in_the_vehicle_note_without_degrees_of_freedom() {
    let v = glidefish::vehicle::builtin::load("miniature-glider").unwrap();
    let data = DataFile::parse(TABLE_5_2_ROW, "one.csv").unwrap();
    let spec = DataSpec { outputs: vec!["theta".into()], ..Default::default() };
    let req = Request { vehicle: &v, data: &data, fit: vec![(Parameter::parse("mw_rw3", &v).unwrap(), None)], spec, zcg_mass: None, options: FitOptions::default() };
    let o = identify(&req).unwrap();
    assert_eq!(o.fit.degrees_of_freedom, 0);
    let up = o.vehicle_updates(&v);
    let note = &up.updates[0].note;
    assert!(!note.contains("NaN") && !note.contains("inf"), "{note}");
    assert!(note.contains("standard error undetermined (as many residuals as parameters)"), "{note}");
    assert!(up.updates[0].si_value.is_finite());
}
