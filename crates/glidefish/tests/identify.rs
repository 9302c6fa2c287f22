//! Identification (`glidefish::identify`): synthetic recovery, Table 5.2, the implicit
//! Jacobian against re-solved finite differences, errors, and the vehicle-file writer.

use glidefish::dynamics::{Controls, Model};
use glidefish::equilibrium::{spiral, NewtonOptions};
use glidefish::identify::{
    fit, printed_rounding, FitOptions, IdentifyError, Measurement,
    MotionKind, Observation, Output, Parameter, Problem,
};
use glidefish::vehicle::writer::{update_vehicle_source, FieldUpdate};
use glidefish::vehicle::{builtin, parse_vehicle, Provenance, Vehicle};

const DEG: f64 = std::f64::consts::PI / 180.0;

fn vehicle() -> Vehicle {
    builtin::load("miniature-glider").unwrap()
}

/// Table 5.2 as observations of θ, φ, ω3, V, α, β (not V_vertical, R: the dissertation
/// computed those without v2), σ = half the last printed digit of each cell.
fn table_5_2() -> Vec<Observation> {
    let text = glidefish::reference::TABLE_5_2.text;
    let outputs = [(Output::Theta, DEG), (Output::Phi, DEG), (Output::W3, 1.0), (Output::Speed, 1.0), (Output::Alpha, DEG), (Output::Beta, DEG)];
    let mut obs = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.starts_with('#') || line.starts_with("m0_g") || line.trim().is_empty() {
            continue;
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let num = |k: usize| cells[k].parse::<f64>().unwrap();
        let measurements = outputs
            .iter()
            .enumerate()
            .map(|(j, (o, unit))| Measurement { output: *o, value: num(3 + j) * unit, sigma: printed_rounding(cells[3 + j]).unwrap() * unit })
            .collect();
        obs.push(Observation {
            label: format!("table_5_2_steady_spiral.csv:{}", i + 1),
            kind: MotionKind::Spiral,
            controls: Controls::new(num(0) * 1e-3, num(1) * 1e-2, num(2) * DEG),
            z_cg: None,
            measurements,
        });
    }
    assert_eq!(obs.len(), 17);
    obs
}

#[test]
fn printed_rounding_reads_the_decimals() {
    assert_eq!(printed_rounding("-44.5"), Some(0.05));
    assert!((printed_rounding("0.0698").unwrap() - 5e-5).abs() < 1e-18);
    assert_eq!(printed_rounding("25"), Some(0.5));
    assert!((printed_rounding("10.0").unwrap() - 0.05).abs() < 1e-15);
    assert!((printed_rounding("1.5e-3").unwrap() - 5e-5).abs() < 1e-18);
    assert_eq!(printed_rounding("abc"), None);
    assert_eq!(printed_rounding(""), None);
}

/// (a) Spirals solved with m_w·r_w3 = 0.0063 kg·m, used as observations; the fit starts from
/// 0.0050 and recovers 0.0063 to 1e-6 relative.
#[test]
fn synthetic_spirals_recover_mw_rw3() {
    let v = vehicle();
    let mut truth = Model::new(&v);
    truth.mw_rw[2] = 0.0063;
    let opts = NewtonOptions::default();
    let mut observations = Vec::new();
    for (i, (m0, rp1, tail)) in [(25.0, 0.3, 45.0), (25.0, 0.5, 30.0), (15.0, 0.5, 45.0), (35.0, 0.5, 45.0), (25.0, 0.5, 60.0), (25.0, 0.7, 45.0)]
        .iter()
        .enumerate()
    {
        let u = Controls::new(m0 * 1e-3, rp1 * 1e-2, tail * DEG);
        let s = spiral::solve(&truth, u, None, &opts).unwrap();
        let y = [(Output::Theta, s.theta, 0.05 * DEG), (Output::Phi, s.phi, 0.05 * DEG), (Output::W3, s.w3, 5e-4), (Output::Speed, s.speed, 5e-4), (Output::Alpha, s.alpha, 5e-3 * DEG), (Output::Beta, s.beta, 5e-3 * DEG)];
        observations.push(Observation {
            label: format!("synthetic row {}", i + 1),
            kind: MotionKind::Spiral,
            controls: u,
            z_cg: None,
            measurements: y.iter().map(|(o, val, sig)| Measurement { output: *o, value: *val, sigma: *sig }).collect(),
        });
    }
    let mut start = Model::new(&v);
    start.mw_rw[2] = 0.0050;
    let problem = Problem { model: start, parameters: vec![Parameter::parse("mass.mw_rw3", &v).unwrap()], observations, zcg_mass: None };
    let f = fit(&problem, None, &FitOptions::default()).unwrap();
    let p = &f.parameters[0];
    assert_eq!(p.initial, 0.0050);
    assert!(((p.value - 0.0063) / 0.0063).abs() < 1e-6, "fitted {} ({})", p.value, f.convergence);
    assert!(f.chi_square < 1e-8, "chi-square {}", f.chi_square);
    assert_eq!(f.degrees_of_freedom, 35);
    assert!(f.iterations <= 20, "{} iterations", f.iterations);
    assert!((f.model.mw_rw[2] - p.value).abs() < 1e-15);
}

/// Two parameters at once, from synthetic data: mw_rw3 and the dimensionless C_D0 (converted
/// with ½ρS of the vehicle) are both recovered.
#[test]
fn synthetic_spirals_recover_two_parameters() {
    let v = vehicle();
    let mut truth = Model::new(&v);
    truth.mw_rw[2] = 0.0058;
    // ½ρS with Table 5.1's water density and wing area: the scale between C_D0 and K_D0
    let half_rho_s = 0.5 * 1000.0 * 0.012;
    truth.hydro.k_d0 = half_rho_s * 0.50;
    let opts = NewtonOptions::default();
    let mut observations = Vec::new();
    for (i, (m0, rp1, tail)) in [(25.0, 0.3, 45.0), (25.0, 0.5, 30.0), (15.0, 0.5, 45.0), (40.0, 0.5, 45.0), (25.0, 0.5, 60.0)].iter().enumerate() {
        let u = Controls::new(m0 * 1e-3, rp1 * 1e-2, tail * DEG);
        let s = spiral::solve(&truth, u, None, &opts).unwrap();
        observations.push(Observation {
            label: format!("row {}", i + 1),
            kind: MotionKind::Spiral,
            controls: u,
            z_cg: None,
            measurements: vec![
                Measurement { output: Output::Theta, value: s.theta, sigma: 1e-3 },
                Measurement { output: Output::Speed, value: s.speed, sigma: 1e-3 },
                Measurement { output: Output::W3, value: s.w3, sigma: 1e-3 },
            ],
        });
    }
    let params = vec![Parameter::parse("mw_rw3", &v).unwrap(), Parameter::parse("CD0", &v).unwrap()];
    assert!((params[1].scale - half_rho_s).abs() < 1e-12);
    let problem = Problem { model: Model::new(&v), parameters: params, observations, zcg_mass: None };
    let f = fit(&problem, None, &FitOptions::default()).unwrap();
    assert!((f.parameters[0].value - 0.0058).abs() < 1e-6 * 0.0058, "{:?}", f.parameters);
    assert!((f.parameters[1].value - 0.50).abs() < 1e-6, "{:?}", f.parameters);
    // the start is the vehicle file's printed §3.2.2 value, read back in the dimensionless form
    assert!((f.parameters[1].initial - 0.45275).abs() < 1e-12);
    assert_eq!(f.parameters[1].unit, "");
    assert!((f.correlation[0][1] - f.correlation[1][0]).abs() < 1e-12 && f.correlation[0][0] == 1.0);
}

/// (b) Table 5.2, m_w·r_w3 alone, from the built-in glider (0.0060 kg·m), σ = half the last
/// printed digit. Measured: m_w·r_w3 = 0.0060012 kg·m, standard error 1.3e-7 kg·m scaled by
/// s² (1.5e-7 unscaled); χ² = 71.1 over 101 degrees of freedom (s² = 0.70), 3 steps (6 from
/// 0.0050). The fit is 9 standard errors from 0.0060: the standard error only counts the
/// table's rounding, not that of the other Table 5.1 parameters, so we assert what the
/// built-in value's own printing justifies — |fit − 0.0060| < 5e-5, half a unit of its last
/// digit — plus a standard error far below that and a reduced chi-square of order one
/// (rounding alone would give about 1/3, see `printed_rounding`).
#[test]
fn table_5_2_gives_mw_rw3_near_0_0060() {
    let v = vehicle();
    let problem = Problem { model: Model::new(&v), parameters: vec![Parameter::parse("mw_rw3", &v).unwrap()], observations: table_5_2(), zcg_mass: None };
    let f = fit(&problem, None, &FitOptions::default()).unwrap();
    let p = &f.parameters[0];
    eprintln!(
        "Table 5.2: mw_rw3 = {:.7} ± {:.7} kg·m (unscaled ± {:.7}), chi2 = {:.3}, dof = {}, s2 = {:.3}, {} steps, {}",
        p.value, p.standard_error, p.standard_error_unscaled, f.chi_square, f.degrees_of_freedom, f.reduced_chi_square, f.iterations, f.convergence
    );
    assert!((p.value - 0.0060).abs() < 5e-5, "{}", p.value);
    assert!(p.standard_error > 0.0 && p.standard_error < 1e-6, "{}", p.standard_error);
    assert!(f.reduced_chi_square > 0.2 && f.reduced_chi_square < 2.0, "{}", f.reduced_chi_square);
    assert_eq!(f.degrees_of_freedom, 17 * 6 - 1);
    assert_eq!(f.residuals.len(), 102);
    // the row (25 g, 0.7 cm, 45°) is a typo only in V_vertical/R, which are not fitted: no
    // residual of the fitted states is extreme
    let worst = f.residuals.iter().map(|r| r.normalised.abs()).fold(0.0, f64::max);
    assert!(worst < 10.0, "worst residual {worst} σ");
}

/// The implicit-function Jacobian equals central differences of re-solved equilibria
/// (relative step 1e-5 in each parameter) to 1e-5 relative.
#[test]
fn implicit_jacobian_matches_resolved_differences() {
    let v = vehicle();
    let mut observations = table_5_2();
    observations.truncate(4);
    // add the radius and vertical speed outputs so that the output map's AD is checked too
    for o in &mut observations {
        o.measurements.push(Measurement { output: Output::VerticalSpeed, value: 0.18, sigma: 1e-3 });
        o.measurements.push(Measurement { output: Output::RadiusDissertation, value: 0.4, sigma: 1e-3 });
    }
    let params = vec![Parameter::parse("mw_rw3", &v).unwrap(), Parameter::parse("KD0", &v).unwrap(), Parameter::parse("CMY_beta", &v).unwrap(), Parameter::parse("g", &v).unwrap()];
    let problem = Problem { model: Model::new(&v), parameters: params, observations, zcg_mass: None };
    let opts = FitOptions::default();
    let p = problem.initial_values();
    let e = problem.evaluate(&p, None, &opts).unwrap();
    for j in 0..p.len() {
        let h = 1e-5 * p[j].abs();
        let mut pp = p.clone();
        pp[j] += h;
        let up = problem.evaluate(&pp, Some(&e.states), &opts).unwrap();
        pp[j] = p[j] - h;
        let dn = problem.evaluate(&pp, Some(&e.states), &opts).unwrap();
        for r in 0..e.predictions.len() {
            let fd = (up.predictions[r] - dn.predictions[r]) / (2.0 * h);
            let ad = e.jacobian[(r, j)];
            assert!((fd - ad).abs() <= 1e-5 * ad.abs().max(1e-3 * e.jacobian.column(j).amax()), "param {j} row {r}: implicit {ad} vs re-solved {fd}");
        }
    }
}

#[test]
fn a_row_that_cannot_be_solved_is_named() {
    let v = vehicle();
    let mut observations = table_5_2();
    observations.truncate(3);
    observations[1].controls.m0 = 0.0; // neutral buoyancy: no spiral
    let problem = Problem { model: Model::new(&v), parameters: vec![Parameter::parse("mw_rw3", &v).unwrap()], observations, zcg_mass: None };
    let e = fit(&problem, None, &FitOptions::default()).unwrap_err();
    assert!(matches!(e, IdentifyError::RowFailed { .. }), "{e}");
    let msg = e.to_string();
    assert!(msg.starts_with("table_5_2_steady_spiral.csv:8:"), "{msg}");
    assert!(msg.contains("mw_rw3 = 0.006 kg*m"), "{msg}");
}

#[test]
fn bad_problems_are_errors() {
    let v = vehicle();
    let obs = table_5_2();
    let p = |n: &str| Parameter::parse(n, &v).unwrap();
    let problem = |params: Vec<Parameter>| Problem { model: Model::new(&v), parameters: params, observations: obs.clone(), zcg_mass: None };
    let e = Parameter::parse("KD9", &v).unwrap_err();
    assert!(e.to_string().contains("allowed: m1,"), "{e}");
    assert!(Parameter::parse("rho", &v).unwrap_err().to_string().contains("K = ½ρS·C"));
    assert!(matches!(fit(&problem(vec![]), None, &FitOptions::default()), Err(IdentifyError::NoParameters)));
    assert!(matches!(fit(&problem(vec![p("KD0"), p("CD0")]), None, &FitOptions::default()), Err(IdentifyError::DuplicateParameter(_))));
    assert!(matches!(fit(&problem(vec![p("zcg_mass")]), None, &FitOptions::default()), Err(IdentifyError::Conflict(_))));
    // a glide output on a spiral row
    let mut bad = problem(vec![p("mw_rw3")]);
    bad.observations[0].measurements.push(Measurement { output: Output::GlideAngle, value: 0.1, sigma: 0.01 });
    let e = fit(&bad, None, &FitOptions::default()).unwrap_err();
    assert!(e.to_string().contains("no output theta_g"), "{e}");
    // tail drag does not enter a glide: insensitive
    let glide = Problem {
        model: Model::new(&v),
        parameters: vec![p("KD_delta")],
        observations: vec![Observation {
            label: "g1".into(),
            kind: MotionKind::Glide,
            controls: Controls::new(0.03, 0.005, 0.0),
            z_cg: None,
            measurements: vec![Measurement { output: Output::Speed, value: 0.2, sigma: 1e-3 }],
        }],
        zcg_mass: None,
    };
    let e = fit(&glide, None, &FitOptions::default()).unwrap_err();
    assert!(matches!(e, IdentifyError::Insensitive(ref n) if n == "KD_delta"), "{e}");
}

/// Glide rows with z_cg: m_w·r_w3 = z_cg·M per row, M fitted as `zcg_mass` (synthetic).
#[test]
fn synthetic_glides_recover_zcg_mass_and_kd0() {
    use glidefish::equilibrium::glide;
    let v = vehicle();
    let mass = 4.2;
    let kd0 = 3.5;
    let opts = NewtonOptions::default();
    let mut observations = Vec::new();
    for (i, (z, rp1, m0)) in [(0.1, 0.3, 10.0), (0.1, 0.5, 30.0), (0.1, 0.7, 50.0), (0.2, 0.3, 10.0), (0.2, 0.7, 10.0)].iter().enumerate() {
        let mut m = Model::new(&v);
        m.hydro.k_d0 = kd0;
        m.mw_rw[2] = z * 1e-2 * mass;
        let g = glide::solve(&m, Controls::new(m0 * 1e-3, rp1 * 1e-2, 0.0), None, &opts).unwrap();
        observations.push(Observation {
            label: format!("glide {}", i + 1),
            kind: MotionKind::Glide,
            controls: Controls::new(m0 * 1e-3, rp1 * 1e-2, 0.0),
            z_cg: Some(z * 1e-2),
            measurements: vec![
                Measurement { output: Output::Speed, value: g.speed, sigma: 5e-5 },
                Measurement { output: Output::Alpha, value: g.alpha, sigma: 5e-5 * DEG },
                Measurement { output: Output::GlideAngle, value: g.glide_angle, sigma: 5e-5 * DEG },
            ],
        });
    }
    let problem = Problem {
        model: Model::new(&v),
        parameters: vec![Parameter::parse("zcg_mass", &v).unwrap(), Parameter::parse("KD0", &v).unwrap()],
        observations,
        zcg_mass: Some(3.0),
    };
    let f = fit(&problem, None, &FitOptions::default()).unwrap();
    assert!((f.parameters[0].value - mass).abs() < 1e-6 * mass, "{:?}", f.parameters);
    assert!((f.parameters[1].value - kd0).abs() < 1e-6 * kd0, "{:?}", f.parameters);
    assert_eq!(f.zcg_mass, Some(f.parameters[0].value));
    // mw_rw3 cannot be fitted when the rows set it
    let mut bad = problem.clone();
    bad.parameters[0] = Parameter::parse("mw_rw3", &v).unwrap();
    assert!(matches!(fit(&bad, None, &FitOptions::default()), Err(IdentifyError::Conflict(_))));
}

/// (c) The writer: fitted fields become identified inline tables, everything else is kept
/// byte for byte, and the result parses to the new values.
#[test]
fn writer_round_trip() {
    let src = builtin::source("miniature-glider").unwrap();
    let ups = [
        FieldUpdate { path: "mass.mw_rw3".into(), si_value: 0.006032, note: "fit of Table 5.2 (glidefish identify)".into() },
        FieldUpdate { path: "hydrodynamics.CD0".into(), si_value: 0.5834, note: "Table 4.1 \"large\" rows".into() },
        FieldUpdate { path: "environment.g".into(), si_value: 9.81, note: "a\\b".into() },
        FieldUpdate { path: "actuators.tail.max".into(), si_value: 50.0 * DEG, note: "".into() },
    ];
    let out = update_vehicle_source(src, "builtin:miniature-glider", &ups).unwrap();
    let v = parse_vehicle(&out, "updated").unwrap();
    let old = parse_vehicle(src, "old").unwrap();
    assert_eq!(v.mass.mw_rw[2], 0.006032);
    assert!((v.hydro.k_d0 - 0.5 * 1000.0 * 0.012 * 0.5834).abs() < 1e-12);
    assert_eq!(v.environment.g, 9.81);
    assert!((v.actuators.tail.max - 50.0 * DEG).abs() < 1e-12);
    for f in &v.fields {
        let o = old.fields.iter().find(|o| o.path == f.path).unwrap();
        if ups.iter().any(|u| u.path == f.path) {
            assert_eq!(f.provenance, Provenance::Identified, "{}", f.path);
        } else {
            assert_eq!(f, o, "untouched field {} changed", f.path);
        }
    }
    // units as in the file; note escaped
    assert!(out.contains(r#"mw_rw3  = { value = "0.006032 kg*m", provenance = "identified", note = "fit of Table 5.2 (glidefish identify)" }"#), "{out}");
    assert!(out.contains(r#"CD0       = { value = "0.5834", provenance = "identified", note = "Table 4.1 \"large\" rows" }"#), "{out}");
    assert!(out.contains(r#"max = { value = "50 deg", provenance = "identified", note = "" }"#), "{out}");
    assert!(v.fields.iter().any(|f| f.path == "environment.g" && f.note == "a\\b"));
    // comments and every other line unchanged
    let changed: Vec<(&str, &str)> = src.lines().zip(out.lines()).filter(|(a, b)| a != b).collect();
    assert_eq!(src.lines().count(), out.lines().count());
    assert_eq!(changed.len(), 4, "{changed:#?}");
    assert!(out.starts_with("# Miniature underwater glider prototype"));
    // a unit other than SI is kept: g*cm
    let src2 = src.replace(r#"value = "0.0060 kg*m""#, r#"value = "600 g*cm""#);
    let out2 = update_vehicle_source(&src2, "x", &[FieldUpdate { path: "mass.mw_rw3".into(), si_value: 0.0063, note: "n".into() }]).unwrap();
    assert!(out2.contains(r#"value = "630 g*cm""#), "{out2}");
    // a plain TOML number (dimensionless) and a plain string value are replaced too
    let src3 = src.replace(r#"CL0       = { value = "0.074606", provenance = "cfd-unrounded", note = "§3.2.2 (Table 5.1 prints 0.075)" }"#, "CL0 = 0.074606 # plain")
        .replace(r#"rho = { value = "1000 kg/m^3", provenance = "assumed", note = "fresh water (indoor tank)" }"#, r#"rho = "1 g/cm^3""#);
    let out3 = update_vehicle_source(&src3, "x", &[
        FieldUpdate { path: "hydrodynamics.CL0".into(), si_value: 0.08, note: "n".into() },
        FieldUpdate { path: "environment.rho".into(), si_value: 1025.0, note: "sea".into() },
    ]).unwrap();
    assert!(out3.contains(r#"CL0 = { value = "0.08", provenance = "identified", note = "n" } # plain"#), "{out3}");
    assert!(out3.contains(r#"rho = { value = "1.025 g/cm^3", provenance = "identified", note = "sea" }"#), "{out3}");
    assert!((parse_vehicle(&out3, "x").unwrap().environment.rho - 1025.0).abs() < 1e-9);
    // an unknown field is an error
    let e = update_vehicle_source(src, "x", &[FieldUpdate { path: "mass.J4".into(), si_value: 1.0, note: String::new() }]).unwrap_err();
    assert!(e.to_string().contains("mass.J4"), "{e}");
}

/// A fit written back with Parameter::file_field lands in the file's own form: a fitted KD0
/// (dimensional) becomes CD0 = KD0/(½ρS) in the dimensionless built-in file.
#[test]
fn file_field_converts_to_the_file_form() {
    let v = vehicle();
    let kd0 = Parameter::parse("KD0", &v).unwrap();
    let (path, value) = kd0.file_field(3.5, &v).unwrap();
    assert_eq!(path, "hydrodynamics.CD0");
    assert!((value - 3.5 / 6.0).abs() < 1e-12);
    let cd0 = Parameter::parse("CD0", &v).unwrap();
    assert_eq!(cd0.file_field(0.5, &v).unwrap(), ("hydrodynamics.CD0".to_string(), 0.5));
    let kq = Parameter::parse("Kq2", &v).unwrap();
    let (path, value) = kq.file_field(-3.0, &v).unwrap();
    assert_eq!(path, "hydrodynamics.Kq2");
    assert!((value + 0.5).abs() < 1e-12);
    assert_eq!(Parameter::parse("environment.g", &v).unwrap().file_field(9.81, &v).unwrap().0, "environment.g");
    assert!(Parameter::zcg_mass().file_field(4.2, &v).is_none());
}
