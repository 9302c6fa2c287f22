//! Vehicle files: malformed files give messages naming the origin, line, field, value and what
//! is allowed; the dimensional and dimensionless forms agree.

use glidefish::vehicle::file::{parse_vehicle_document, HydroForm};
use glidefish::vehicle::{builtin, parse_vehicle, Provenance, VehicleError};

fn base() -> &'static str {
    builtin::source("miniature-glider").expect("built-in miniature-glider")
}

/// `text` with `old` (which must occur exactly once) replaced by `new`.
fn edit(text: &str, old: &str, new: &str) -> String {
    assert_eq!(
        text.matches(old).count(),
        1,
        "fixture text {old:?} must occur once"
    );
    text.replacen(old, new, 1)
}

/// 1-based line of the first occurrence of `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle:?} not in text"));
    text[..at].matches('\n').count() + 1
}

const M1: &str = r#"m1      = { value = "3.88 kg", provenance = "printed", note = "Table 5.1" }"#;
const M3: &str = r#"m3      = { value = "5.32 kg", provenance = "printed", note = "Table 5.1" }"#;

struct Case {
    name: &'static str,
    source: String,
    /// The field path the message must name (None: not about one field).
    path: Option<&'static str>,
    /// The line the message must give (None: no line, e.g. an empty file).
    line: Option<usize>,
    /// Further text the message must contain.
    contains: &'static [&'static str],
}

fn case(
    name: &'static str,
    source: String,
    path: Option<&'static str>,
    line_needle: Option<&str>,
    contains: &'static [&'static str],
) -> Case {
    let line = line_needle.map(|n| line_of(&source, n));
    Case {
        name,
        source,
        path,
        line,
        contains,
    }
}

fn cases() -> Vec<Case> {
    let b = base();
    let without_mass = {
        let start = b.find("[mass]").unwrap();
        let end = b.find("[hydrodynamics]").unwrap();
        format!("{}{}", &b[..start], &b[end..])
    };
    vec![
        case(
            "negative mass",
            edit(b, r#""3.88 kg""#, r#""-3.88 kg""#),
            Some("mass.m1"),
            Some("-3.88 kg"),
            &["\"-3.88 kg\"", "greater than 0"],
        ),
        case(
            "NaN",
            edit(b, r#""9.9 kg""#, r#""NaN kg""#),
            Some("mass.m2"),
            Some("NaN kg"),
            &["not a finite number"],
        ),
        case(
            "unknown field",
            edit(b, "J3      =", "J4 = \"1 kg*m^2\"\nJ3      ="),
            Some("mass.J4"),
            Some("J4 ="),
            &["unknown field", "m1, m2, m3, movable"],
        ),
        case(
            "unknown field with a near miss",
            edit(b, "CD0       =", "cd0 = 0.45\nCD0       ="),
            Some("hydrodynamics.cd0"),
            Some("cd0 ="),
            &["did you mean `CD0`?"],
        ),
        case(
            "unknown table",
            format!("{b}\n[wings]\nspan = \"0.3 m\"\n"),
            Some("wings"),
            Some("[wings]"),
            &["unknown table", "[vehicle], [environment], [mass]"],
        ),
        case(
            "missing field",
            edit(b, &format!("{M3}\n"), ""),
            Some("mass.m3"),
            Some("[mass]"),
            &["missing field", "m3 = \"1 kg\""],
        ),
        case(
            "missing table",
            without_mass,
            Some("mass"),
            None,
            &["missing table", "[mass]"],
        ),
        case(
            "wrong unit",
            edit(b, r#""3.88 kg""#, r#""3.88 cm""#),
            Some("mass.m1"),
            Some("3.88 cm"),
            &["\"cm\" is a length unit", "kg, g, mg"],
        ),
        case(
            "text where a number belongs",
            edit(b, r#""0.05 kg*m^2""#, r#""heavy""#),
            Some("mass.J2"),
            Some("\"heavy\""),
            &["\"heavy\" is not a number"],
        ),
        case(
            "min greater than max",
            edit(
                b,
                r#"max           = { value = "1.5 cm""#,
                r#"max           = { value = "-2 cm""#,
            ),
            Some("actuators.rp1"),
            Some("min           = { value = \"-1.5 cm\""),
            &["min = \"-1.5 cm\" is greater than max = \"-2 cm\""],
        ),
        case(
            "empty file",
            String::new(),
            None,
            None,
            &["empty", "[vehicle]"],
        ),
        case(
            "only comments",
            "# a vehicle\n\n".into(),
            None,
            None,
            &["empty"],
        ),
        case(
            "bare number in an inline table",
            edit(b, r#"value = "3.88 kg""#, "value = 3.88"),
            Some("mass.m1.value"),
            Some("value = 3.88"),
            &["has no unit", "kg, g, mg", "\"3.88 kg\""],
        ),
        case(
            "bare number",
            edit(b, M1, "m1 = 3.88"),
            Some("mass.m1"),
            Some("m1 = 3.88"),
            &["has no unit", "m1 = \"3.88 kg\""],
        ),
        case(
            "bare number in a string",
            edit(b, M1, "m1 = \"3.88\""),
            Some("mass.m1"),
            Some("m1 = \"3.88\""),
            &["\"3.88\" has no unit", "kg, g, mg"],
        ),
        case(
            "unknown provenance",
            edit(
                b,
                M1,
                r#"m1 = { value = "3.88 kg", provenance = "guessed" }"#,
            ),
            Some("mass.m1.provenance"),
            Some("guessed"),
            &["\"guessed\"", "printed, cfd-unrounded, identified, assumed"],
        ),
        case(
            "field of the other hydrodynamic form",
            edit(b, "CD0       =", "KD0 = \"2.7165 kg/m\"\nCD0       ="),
            Some("hydrodynamics.KD0"),
            Some("KD0 ="),
            &["dimensional form", "form = \"dimensionless\""],
        ),
        case(
            "rate limit on an ideal actuator",
            edit(
                b,
                r#"max = { value = "60 deg""#,
                "rate_limit = \"100 deg/s\"\nmax = { value = \"60 deg\"",
            ),
            Some("actuators.tail.rate_limit"),
            Some("rate_limit = \"100 deg/s\""),
            &["ideal", "cannot be rate-limited", "time_constant"],
        ),
        case(
            "rate limit with a zero time constant",
            edit(
                b,
                r#"time_constant = { value = "0.2 s""#,
                r#"time_constant = { value = "0 s""#,
            ),
            Some("actuators.rp1.rate_limit"),
            Some("rate_limit    = { value = \"1.5 cm/s\""),
            &["ideal", "cannot be rate-limited"],
        ),
        case(
            "TOML syntax error",
            edit(b, "[mass]", "[mass"),
            None,
            Some("[mass"),
            &["TOML syntax error"],
        ),
        case(
            "duplicate key",
            edit(b, "m2      =", "m1 = \"1 kg\"\nm2      ="),
            None,
            Some("m1 = \"1 kg\""),
            &["TOML syntax error", "duplicate"],
        ),
        case(
            "g not positive",
            edit(b, r#""9.8 m/s^2""#, r#""0 m/s^2""#),
            Some("environment.g"),
            Some("0 m/s^2"),
            &["greater than 0"],
        ),
        case(
            "rho not positive",
            edit(b, r#""1000 kg/m^3""#, r#""-1000 kg/m^3""#),
            Some("environment.rho"),
            Some("-1000 kg/m^3"),
            &["greater than 0"],
        ),
        case(
            "S not positive",
            edit(b, r#""0.012 m^2""#, r#""0 m^2""#),
            Some("hydrodynamics.S"),
            Some("\"0 m^2\""),
            &["greater than 0"],
        ),
        case(
            "inertia not positive",
            edit(b, r#""0.8 kg*m^2""#, r#""-0.8 kg*m^2""#),
            Some("mass.J1"),
            Some("-0.8 kg*m^2"),
            &["greater than 0"],
        ),
        case(
            "movable mass not positive",
            edit(b, r#""0.8 kg""#, r#""0 kg""#),
            Some("mass.movable"),
            Some("\"0 kg\""),
            &["greater than 0"],
        ),
        case(
            "negative time constant",
            edit(b, r#""0.5 s""#, r#""-0.5 s""#),
            Some("actuators.m0.time_constant"),
            Some("-0.5 s"),
            &["0 or greater"],
        ),
        case(
            "rate limit not positive",
            edit(b, r#""2 g/s""#, r#""0 g/s""#),
            Some("actuators.m0.rate_limit"),
            Some("0 g/s"),
            &["greater than 0"],
        ),
        case(
            "missing hydrodynamic form",
            edit(b, "form      = \"dimensionless\"\n", ""),
            Some("hydrodynamics.form"),
            Some("[hydrodynamics]"),
            &["\"dimensionless\"", "\"dimensional\""],
        ),
        case(
            "unknown hydrodynamic form",
            edit(b, "form      = \"dimensionless\"", "form = \"empirical\""),
            Some("hydrodynamics.form"),
            Some("empirical"),
            &["\"dimensionless\" or \"dimensional\""],
        ),
        case(
            "infinite coefficient",
            edit(b, r#"value = "0.45275""#, "value = inf"),
            Some("hydrodynamics.CD0.value"),
            Some("value = inf"),
            &["not a finite number"],
        ),
        case(
            "boolean where a quantity belongs",
            edit(b, M1, "m1 = true"),
            Some("mass.m1"),
            Some("m1 = true"),
            &["found a boolean", "\"3.88 kg\""],
        ),
        case(
            "unknown key in a value table",
            edit(b, M1, r#"m1 = { value = "3.88 kg", source = "Table 5.1" }"#),
            Some("mass.m1.source"),
            Some("source ="),
            &["value, provenance, note"],
        ),
        case(
            "millisecond instead of metre-second",
            edit(b, r#""-0.5 m*s/rad""#, r#""-0.5 ms/rad""#),
            Some("hydrodynamics.Kq2"),
            Some("-0.5 ms/rad"),
            &["millisecond", "m*s/rad"],
        ),
        case(
            "misspelt actuator table",
            edit(b, "[actuators.tail]", "[actuators.tails]"),
            Some("actuators.tails"),
            Some("[actuators.tails]"),
            &["[actuators.tail]", "did you mean `tail`?"],
        ),
        case(
            "field outside its table",
            format!("m1 = \"3.88 kg\"\n{b}"),
            Some("m1"),
            Some("m1 = \"3.88 kg\"\n"),
            &["belongs in [mass]"],
        ),
        case(
            "missing vehicle name",
            edit(b, "name = \"miniature-glider\"\n", ""),
            Some("vehicle.name"),
            Some("[vehicle]"),
            &["missing field"],
        ),
    ]
}

fn check_case(c: &Case) -> VehicleError {
    let err = match parse_vehicle(&c.source, "bad.toml") {
        Ok(_) => panic!("{}: parsed, but must fail", c.name),
        Err(e) => e,
    };
    let msg = err.to_string();
    assert!(
        msg.starts_with("bad.toml"),
        "{}: message must start with the origin: {msg}",
        c.name
    );
    if let Some(path) = c.path {
        assert!(
            msg.contains(path),
            "{}: message must name `{path}`: {msg}",
            c.name
        );
        assert_eq!(err.path(), Some(path), "{}: {msg}", c.name);
    }
    match c.line {
        Some(line) => {
            assert!(
                msg.starts_with(&format!("bad.toml:{line}:")),
                "{}: message must give line {line}: {msg}",
                c.name
            );
            assert_eq!(err.line(), Some(line), "{}", c.name);
        }
        None => assert_eq!(err.line(), None, "{}: {msg}", c.name),
    }
    for s in c.contains {
        assert!(
            msg.contains(s),
            "{}: message must contain {s:?}: {msg}",
            c.name
        );
    }
    err
}

#[test]
fn malformed_files_name_field_and_line() {
    let cases = cases();
    assert!(cases.len() >= 12);
    for c in &cases {
        check_case(c);
    }
}

#[test]
fn error_variants_match_the_problem() {
    let cases = cases();
    let by_name = |n: &str| check_case(cases.iter().find(|c| c.name == n).unwrap());
    assert!(matches!(
        by_name("TOML syntax error"),
        VehicleError::Syntax { .. }
    ));
    assert!(matches!(by_name("empty file"), VehicleError::Empty { .. }));
    assert!(matches!(
        by_name("unknown field"),
        VehicleError::UnknownField { .. }
    ));
    assert!(matches!(
        by_name("missing field"),
        VehicleError::MissingField { .. }
    ));
    assert!(matches!(by_name("wrong unit"), VehicleError::Unit { .. }));
    assert!(matches!(
        by_name("bare number"),
        VehicleError::BareNumber { .. }
    ));
    assert!(matches!(
        by_name("negative mass"),
        VehicleError::OutOfRange { .. }
    ));
    assert!(matches!(
        by_name("unknown provenance"),
        VehicleError::UnknownProvenance { .. }
    ));
    assert!(matches!(
        by_name("field of the other hydrodynamic form"),
        VehicleError::OtherForm { .. }
    ));
    assert!(matches!(
        by_name("min greater than max"),
        VehicleError::Inconsistent { .. }
    ));
}

/// The miniature glider in the dimensional form, K = ½ρS·C worked out by hand
/// (½·1000·0.012 = 6 kg/m), a few values in non-SI units.
fn dimensional_miniature() -> String {
    let b = base();
    let start = b.find("[hydrodynamics]").unwrap();
    let end = b.find("[actuators.m0]").unwrap();
    let hydro = r#"[hydrodynamics]
form      = "dimensional"
KD0       = { value = "2716.5 g/m", provenance = "cfd-unrounded", note = "6 kg/m × 0.45275" }
KD_alpha  = "105.5688 kg/m/rad^2"
KD_delta  = "0 kg/(m*rad^2)"
KS_beta   = "-12 kg/m/rad"
KS_delta  = "9 kg·m⁻¹·rad⁻¹"
KL0       = "0.447636 kg/m"
KL_alpha  = "117.4662 kg/m/rad"
KM0       = "0.0454314 kg"
KMP_alpha = "3.399 kg/rad"
KMR_beta  = "-1.8 kg/rad"
KMY_beta  = "30 kg/rad"
KMY_delta = "-1.2 kg/rad"
Kq1       = "-0.6 kg*s/rad"
Kq2       = "-3 kg*s/rad"
Kq3       = "-600 g*s/rad"

"#;
    format!("{}{}{}", &b[..start], hydro, &b[end..])
}

#[test]
fn dimensional_form_matches_dimensionless_builtin() {
    let builtin = builtin::load("miniature-glider").unwrap();
    let doc = parse_vehicle_document(&dimensional_miniature(), "dimensional.toml").unwrap();
    assert_eq!(doc.hydro_form, HydroForm::Dimensional);
    let (a, b) = (&doc.vehicle.hydro, &builtin.hydro);
    let pairs = [
        ("K_D0", a.k_d0, b.k_d0),
        ("K_Dα", a.k_d_alpha, b.k_d_alpha),
        ("K_Dδ", a.k_d_delta, b.k_d_delta),
        ("K_Sβ", a.k_s_beta, b.k_s_beta),
        ("K_Sδ", a.k_s_delta, b.k_s_delta),
        ("K_L0", a.k_l0, b.k_l0),
        ("K_Lα", a.k_l_alpha, b.k_l_alpha),
        ("K_MRβ", a.k_mr_beta, b.k_mr_beta),
        ("K_M0", a.k_m0, b.k_m0),
        ("K_MPα", a.k_mp_alpha, b.k_mp_alpha),
        ("K_MYβ", a.k_my_beta, b.k_my_beta),
        ("K_MYδ", a.k_my_delta, b.k_my_delta),
        ("K_q1", a.k_q[0], b.k_q[0]),
        ("K_q2", a.k_q[1], b.k_q[1]),
        ("K_q3", a.k_q[2], b.k_q[2]),
    ];
    for (name, x, y) in pairs {
        assert!(
            (x - y).abs() <= 1e-12,
            "{name}: dimensional {x} vs dimensionless {y}"
        );
    }
    // Everything else is the same vehicle.
    assert_eq!(doc.vehicle.mass, builtin.mass);
    assert_eq!(doc.vehicle.actuators, builtin.actuators);
    // A dimensionless field in a dimensional file is refused, naming the form.
    let with_s = edit(
        &dimensional_miniature(),
        "KD0       =",
        "S = \"0.012 m^2\"\nKD0       =",
    );
    let msg = parse_vehicle(&with_s, "d.toml").unwrap_err().to_string();
    assert!(
        msg.contains("hydrodynamics.S") && msg.contains("dimensionless form"),
        "{msg}"
    );
    // Units of the other form are refused too: Kq in m*s/rad is a dimensionless-form unit.
    let wrong = edit(
        &dimensional_miniature(),
        r#""-0.6 kg*s/rad""#,
        r#""-0.1 m*s/rad""#,
    );
    let msg = parse_vehicle(&wrong, "d.toml").unwrap_err().to_string();
    assert!(
        msg.contains("hydrodynamics.Kq1") && msg.contains("kg*s/rad"),
        "{msg}"
    );
}

#[test]
fn plain_strings_have_unspecified_provenance() {
    let src = edit(base(), M1, "m1 = \"3880 g\"");
    let v = parse_vehicle(&src, "x.toml").unwrap();
    let m1 = v.fields.iter().find(|f| f.path == "mass.m1").unwrap();
    assert_eq!(m1.provenance, Provenance::Unspecified);
    assert_eq!(m1.written, "3880 g");
    assert!((m1.si_value - 3.88).abs() < 1e-15);
    assert_eq!(v.mass.m[0], m1.si_value);
}

#[test]
fn dimensionless_numbers_may_be_plain_toml_numbers() {
    let src = edit(
        base(),
        r#"CD0       = { value = "0.45275", provenance = "cfd-unrounded", note = "§3.2.2 (Table 5.1 prints 0.45)" }"#,
        "CD0 = 0.45275",
    );
    let v = parse_vehicle(&src, "x.toml").unwrap();
    let cd0 = v
        .fields
        .iter()
        .find(|f| f.path == "hydrodynamics.CD0")
        .unwrap();
    assert_eq!(cd0.written, "0.45275");
    assert!((v.hydro.k_d0 - 2.7165).abs() < 1e-12);
}

#[test]
fn every_builtin_lists_every_parameter_once_in_file_order() {
    for name in builtin::names() {
        let src = builtin::source(name).unwrap();
        let v = builtin::load(name).unwrap();
        let mut last = 0;
        for f in &v.fields {
            // File order: each field's key appears after the previous one.
            let section = f.path.rsplit_once('.').unwrap().0;
            let header = src.find(&format!("[{section}]")).unwrap_or(0);
            let at = header + src[header..].find(&format!("\n{} ", f.symbol)).unwrap();
            assert!(at > last, "{name}: {} out of order", f.path);
            last = at;
        }
        let mut paths: Vec<&str> = v.fields.iter().map(|f| f.path.as_str()).collect();
        paths.sort();
        paths.dedup();
        assert_eq!(paths.len(), v.fields.len(), "{name}: duplicate paths");
    }
}
