//! Issue 16, vehicle files: values that used to be accepted and then made later computations
//! hang, crawl or print inf are rejected when the file is read, at the line of the field,
//! with the value and what is allowed. Each case is one line of a complete vehicle file
//! (`BASE`, the miniature glider with plain values) replaced by another.
//!
//! Uses only `parse_vehicle` and the error's `line()`, `path()` and message, so that the same
//! file runs against the code before the change (where every case below was accepted).

use glidefish::vehicle::parse_vehicle;

/// A complete, valid vehicle file (the built-in miniature glider, values without provenance).
const BASE: &str = r#"[vehicle]
name = "hardening-base"
description = "the miniature glider of Table 5.1, plain values"

[environment]
g = "9.8 m/s^2"
rho = "1000 kg/m^3"

[mass]
m1 = "3.88 kg"
m2 = "9.9 kg"
m3 = "5.32 kg"
movable = "0.8 kg"
rp2 = "0 m"
rp3 = "0 m"
mw_rw1 = "0 kg*m"
mw_rw2 = "0 kg*m"
mw_rw3 = "0.006 kg*m"
J1 = "0.8 kg*m^2"
J2 = "0.05 kg*m^2"
J3 = "0.08 kg*m^2"

[hydrodynamics]
form = "dimensionless"
S = "0.012 m^2"
CD0 = 0.45275
CD_alpha = "17.5948 rad^-2"
CD_delta = "0 rad^-2"
CS_beta = "-2 rad^-1"
CS_delta = "1.5 rad^-1"
CL0 = 0.074606
CL_alpha = "19.5777 rad^-1"
CM0 = "0.0075719 m"
CMP_alpha = "0.5665 m/rad"
CMR_beta = "-0.3 m/rad"
CMY_beta = "5 m/rad"
CMY_delta = "-0.2 m/rad"
Kq1 = "-0.1 m*s/rad"
Kq2 = "-0.5 m*s/rad"
Kq3 = "-0.1 m*s/rad"

[actuators.m0]
min = "-50 g"
max = "50 g"
rate_limit = "2 g/s"
time_constant = "0.5 s"

[actuators.rp1]
min = "-1.5 cm"
max = "1.5 cm"
rate_limit = "1.5 cm/s"
time_constant = "0.2 s"

[actuators.tail]
min = "-60 deg"
max = "60 deg"
"#;

/// The dimensional form of the same hydrodynamics (K = ½ρS·C, ½·1000·0.012 = 6 kg/m).
const DIMENSIONAL_HYDRO: &str = r#"[hydrodynamics]
form = "dimensional"
KD0 = "2.7165 kg/m"
KD_alpha = "105.5688 kg/m/rad^2"
KD_delta = "0 kg/m/rad^2"
KS_beta = "-12 kg/m/rad"
KS_delta = "9 kg/m/rad"
KL0 = "0.447636 kg/m"
KL_alpha = "117.4662 kg/m/rad"
KM0 = "0.0454314 kg"
KMP_alpha = "3.399 kg/rad"
KMR_beta = "-1.8 kg/rad"
KMY_beta = "30 kg/rad"
KMY_delta = "-1.2 kg/rad"
Kq1 = "-0.6 kg*s/rad"
Kq2 = "-3 kg*s/rad"
Kq3 = "-0.6 kg*s/rad"
"#;

fn dimensional_base() -> String {
    let start = BASE.find("[hydrodynamics]").unwrap();
    let end = BASE.find("[actuators.m0]").unwrap();
    format!("{}{DIMENSIONAL_HYDRO}\n{}", &BASE[..start], &BASE[end..])
}

/// `base` with the line `old` (which must occur exactly once as a whole line) replaced.
fn edit(base: &str, old: &str, new: &str) -> (String, usize) {
    let lines: Vec<&str> = base.lines().collect();
    let at: Vec<usize> = (0..lines.len()).filter(|&i| lines[i] == old).collect();
    assert_eq!(at.len(), 1, "{old:?} must be one line of the base file");
    let mut out: Vec<&str> = lines.clone();
    out[at[0]] = new;
    (out.join("\n") + "\n", at[0] + 1)
}

struct Case {
    name: &'static str,
    /// The line replaced, and its replacement.
    old: &'static str,
    new: &'static str,
    /// The field the message names (and whose line it gives: the replaced line unless
    /// `line_of` names another line of the file).
    path: &'static str,
    line_of: Option<&'static str>,
    /// Further text the message must contain (the value, what is allowed).
    contains: &'static [&'static str],
    dimensional: bool,
    /// Further lines replaced.
    also: &'static [(&'static str, &'static str)],
}

const fn case(name: &'static str, old: &'static str, new: &'static str, path: &'static str, contains: &'static [&'static str]) -> Case {
    Case { name, old, new, path, line_of: None, contains, dimensional: false, also: &[] }
}

fn cases() -> Vec<Case> {
    vec![
        // stability::assess hung in complex_eigenvalues for this file (issue 16, class 1)
        case("subnormal yaw inertia", r#"J3 = "0.08 kg*m^2""#, r#"J3 = "1e-320 kg*m^2""#, "mass.J3", &["\"1e-320 kg*m^2\"", "subnormal", "[1e-9, 1e6 kg*m^2]"]),
        case("largest f64 as a mass", r#"m2 = "9.9 kg""#, r#"m2 = "1.7976931348623157e308 kg""#, "mass.m2", &["\"1.7976931348623157e308 kg\"", "[0.0001, 100000 kg]"]),
        // newton::condition_number hung on the singular-Jacobian path for this file
        case("drag of 1e308", "CD0 = 0.45275", "CD0 = 1e308", "hydrodynamics.CD0", &["\"1e308\"", "[0, 1000]", "drag is never negative"]),
        // a 5 s simulation crawled for 20–30 s before giving up after 10^7 steps
        case("negative drag", "CD0 = 0.45275", "CD0 = -0.45", "hydrodynamics.CD0", &["\"-0.45\"", "[0, 1000]", "never negative"]),
        case("negative drag growth", r#"CD_alpha = "17.5948 rad^-2""#, r#"CD_alpha = "-17.6 rad^-2""#, "hydrodynamics.CD_alpha", &["\"-17.6 rad^-2\"", "[0, 1000 1/rad^2]"]),
        // `vehicle show` printed K = inf (½ρS·C overflows)
        case("area overflowing K", r#"S = "0.012 m^2""#, r#"S = "1e300 m^2""#, "hydrodynamics.S", &["\"1e300 m^2\"", "[1e-6, 100 m^2]"]),
        case("moment coefficient overflowing K", r#"CMY_beta = "5 m/rad""#, r#"CMY_beta = "1e308 m/rad""#, "hydrodynamics.CMY_beta", &["\"1e308 m/rad\"", "[-1000, 1000 m/rad]"]),
        case("positive damping beyond bound", r#"Kq2 = "-0.5 m*s/rad""#, r#"Kq2 = "5e3 m*s/rad""#, "hydrodynamics.Kq2", &["\"5e3 m*s/rad\"", "[-1000, 1000 m*s/rad]"]),
        case("gravity near zero", r#"g = "9.8 m/s^2""#, r#"g = "1e-30 m/s^2""#, "environment.g", &["\"1e-30 m/s^2\"", "[0.01, 100 m/s^2]"]),
        case("density beyond any liquid", r#"rho = "1000 kg/m^3""#, r#"rho = "1e30 kg/m^3""#, "environment.rho", &["\"1e30 kg/m^3\"", "[100, 20000 kg/m^3]"]),
        case("stationary mass moment overflowing", r#"mw_rw3 = "0.006 kg*m""#, r#"mw_rw3 = "1e300 kg*m""#, "mass.mw_rw3", &["\"1e300 kg*m\"", "[-100000, 100000 kg*m]"]),
        case("movable mass far off", r#"rp3 = "0 m""#, r#"rp3 = "1e6 m""#, "mass.rp3", &["\"1e6 m\"", "[-100, 100 m]"]),
        Case {
            also: &[(r#"movable = "0.8 kg""#, r#"movable = "0.000001 kg""#), (r#"m2 = "9.9 kg""#, r#"m2 = "99999 kg""#)],
            ..case(
                "ill-conditioned translational mass matrix",
                r#"m1 = "3.88 kg""#,
                r#"m1 = "0.0001 kg""#,
                "mass.m1",
                &["\"0.0001 kg\"", "M = diag(m1+m̄, m2+m̄, m3+m̄)", "condition number", "at most 1e6"],
            )
        },
        case("ill-conditioned inertia", r#"J1 = "0.8 kg*m^2""#, r#"J1 = "1e5 kg*m^2""#, "mass.J2", &["\"0.05 kg*m^2\"", "J = diag(J1, J2, J3)", "condition number 2e6"]),
        case("tail range beyond a turn", r#"max = "60 deg""#, r#"max = "720 deg""#, "actuators.tail.max", &["\"720 deg\"", "±180°"]),
        case("excess mass range of 1e6 kg", r#"max = "50 g""#, r#"max = "1e9 g""#, "actuators.m0.max", &["\"1e9 g\"", "[-10000, 10000 kg]"]),
        case("stiff actuator lag", r#"time_constant = "0.5 s""#, r#"time_constant = "1e-9 s""#, "actuators.m0.time_constant", &["\"1e-9 s\"", "stiff", "0 (an ideal actuator) or 0.0001 s"]),
        Case { dimensional: true, ..case("negative dimensional drag", r#"KD0 = "2.7165 kg/m""#, r#"KD0 = "-2.7 kg/m""#, "hydrodynamics.KD0", &["\"-2.7 kg/m\"", "[0, 1e9 kg/m]"]) },
        Case { dimensional: true, ..case("dimensional lift of 1e300", r#"KL_alpha = "117.4662 kg/m/rad""#, r#"KL_alpha = "1e300 kg/m/rad""#, "hydrodynamics.KL_alpha", &["\"1e300 kg/m/rad\"", "[-1e9, 1e9 kg/m/rad]"]) },
    ]
}

#[test]
fn the_bases_are_valid() {
    parse_vehicle(BASE, "base.toml").unwrap();
    parse_vehicle(&dimensional_base(), "base-dimensional.toml").unwrap();
}

#[test]
fn implausible_values_are_rejected_at_their_line() {
    let mut failures = Vec::new();
    for c in cases() {
        let base = if c.dimensional { dimensional_base() } else { BASE.to_string() };
        let (mut text, replaced) = edit(&base, c.old, c.new);
        for (old, new) in c.also {
            text = edit(&text, old, new).0;
        }
        let line = match c.line_of {
            Some(l) => text.lines().position(|x| x == l).unwrap() + 1,
            None if c.path == "mass.J2" => text.lines().position(|x| x.starts_with("J2 =")).unwrap() + 1,
            None => replaced,
        };
        let origin = format!("{}.toml", c.name.replace(' ', "-"));
        match parse_vehicle(&text, &origin) {
            Ok(_) => failures.push(format!("{}: accepted", c.name)),
            Err(e) => {
                let msg = e.to_string();
                let mut bad = Vec::new();
                if e.line() != Some(line) {
                    bad.push(format!("line {:?}, expected {line}", e.line()));
                }
                if e.path() != Some(c.path) {
                    bad.push(format!("field {:?}, expected {}", e.path(), c.path));
                }
                if !msg.starts_with(&format!("{origin}:{line}: {}", c.path)) {
                    bad.push("message does not start with file:line: field".into());
                }
                for part in c.contains {
                    if !msg.contains(part) {
                        bad.push(format!("no {part:?}"));
                    }
                }
                if !bad.is_empty() {
                    failures.push(format!("{}: {} in: {msg}", c.name, bad.join("; ")));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{} of {} cases:\n{}", failures.len(), cases().len(), failures.join("\n"));
}

/// The bounds are wide: a glider ten times larger, in sea water, with a slow pump, loads.
#[test]
fn a_large_sea_glider_loads() {
    let mut text = BASE.to_string();
    for (old, new) in [
        (r#"rho = "1000 kg/m^3""#, r#"rho = "1025 kg/m^3""#),
        (r#"m1 = "3.88 kg""#, r#"m1 = "388 kg""#),
        (r#"m2 = "9.9 kg""#, r#"m2 = "990 kg""#),
        (r#"m3 = "5.32 kg""#, r#"m3 = "532 kg""#),
        (r#"J1 = "0.8 kg*m^2""#, r#"J1 = "800 kg*m^2""#),
        (r#"S = "0.012 m^2""#, r#"S = "1.2 m^2""#),
        (r#"time_constant = "0.5 s""#, r#"time_constant = "20 s""#),
    ] {
        text = edit(&text, old, new).0;
    }
    parse_vehicle(&text, "sea.toml").unwrap();
}
