//! Property tests (proptest) of the command line (issue 16): the range grammar of the sweep
//! flags (point counts, listed values, bounds) and the exit class of generated bad input —
//! each library error mapped to the CLI's class (2 = bad input, 1 = failed computation, never
//! 101 = panic). The library-level properties of the same parsers are in
//! `crates/glidefish/tests/properties.rs`. Each case runs the binary, so the counts are small.

use std::path::PathBuf;
use std::process::Output;

use glidefish::lti::problem::CareProblem;
use glidefish::units::{parse_quantity, Dimension};
use proptest::prelude::*;

mod common;
use common::bin;

fn dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_properties");
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The m0 column (kg) of `sweep glide --m0 M0 --rp1 0.5cm --format csv`, or the failed run.
fn sweep_m0(m0: &str) -> Result<Vec<f64>, Output> {
    let o = bin().args(["sweep", "glide", "--threads", "1", "--rp1", "0.5cm", "--format", "csv"]).arg(format!("--m0={m0}")).output().unwrap();
    if !o.status.success() {
        return Err(o);
    }
    let text = String::from_utf8(o.stdout).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "m0_kg").unwrap();
    Ok(lines.map(|l| l.split(',').nth(col).unwrap().parse().unwrap()).collect())
}

fn code(o: &Output) -> Option<i32> {
    o.status.code()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// `FROM..TO:COUNT`: COUNT points, the first FROM and the last TO, in between
    /// monotonically.
    #[test]
    fn range_with_count_has_that_many_points(a in 5u32..25, span in 1u32..25, n in 2usize..12, down: bool) {
        let (from, to) = if down { (a + span, a) } else { (a, a + span) };
        let m0 = sweep_m0(&format!("{from}g..{to}g:{n}")).map_err(|o| TestCaseError::fail(String::from_utf8_lossy(&o.stderr).into_owned()))?;
        prop_assert_eq!(m0.len(), n);
        prop_assert!((m0[0] - from as f64 * 1e-3).abs() < 1e-12);
        prop_assert!((m0[n - 1] - to as f64 * 1e-3).abs() < 1e-12);
        for w in m0.windows(2) {
            prop_assert!(if down { w[1] < w[0] } else { w[1] > w[0] }, "{m0:?}");
        }
    }

    /// `FROM..TO:STEP`: ⌊|TO − FROM|/STEP⌋ + 1 points from FROM in steps of STEP, none beyond TO (m0 within the actuator range ±50 g).
    #[test]
    fn range_with_step_stays_within_bounds(a in 5u32..25, span in 1u32..25, step_tenths in 5u32..80) {
        let (from, to, h) = (a as f64, (a + span) as f64, step_tenths as f64 / 10.0);
        let m0 = sweep_m0(&format!("{from}g..{to}g:{h}g")).map_err(|o| TestCaseError::fail(String::from_utf8_lossy(&o.stderr).into_owned()))?;
        let n = ((to - from) / h + 1e-9).floor() as usize + 1;
        prop_assert_eq!(m0.len(), n);
        for (i, x) in m0.iter().enumerate() {
            prop_assert!((x - (from + h * i as f64) * 1e-3).abs() < 1e-12, "point {i}: {x}");
            prop_assert!(*x <= to * 1e-3 + 1e-15);
        }
    }

    /// A comma list: its values, in order.
    #[test]
    fn list_gives_its_values(v in prop::collection::vec(5u32..50, 1..5)) {
        let text = v.iter().map(|x| format!("{x}g")).collect::<Vec<_>>().join(",");
        let m0 = sweep_m0(&text).map_err(|o| TestCaseError::fail(String::from_utf8_lossy(&o.stderr).into_owned()))?;
        prop_assert_eq!(m0.len(), v.len());
        for (x, g) in m0.iter().zip(&v) {
            prop_assert!((x - *g as f64 * 1e-3).abs() < 1e-15);
        }
    }

    /// A quantity the library rejects is exit 2 with the flag named, as a single value and
    /// as either end of a range.
    #[test]
    fn rejected_quantities_are_bad_input(text in "[0-9a-z.^*/()+ -]{1,10}", as_range: bool) {
        prop_assume!(!text.contains("..") && parse_quantity(&text, Dimension::MASS).is_err());
        let arg = if as_range { format!("10g..{text}:3") } else { text.clone() };
        let o = sweep_m0(&arg).expect_err("a rejected quantity ran");
        prop_assert_eq!(code(&o), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
        prop_assert!(String::from_utf8_lossy(&o.stderr).contains("--m0"));
    }
}

/// The exit code `lti care` must give for `text`, from the library: 2 if it does not parse or
/// the solver calls the matrices bad input, 1 if the computation fails, 0 if solved.
fn expected_lti_code(text: &str) -> i32 {
    match CareProblem::from_json(text) {
        Err(_) => 2,
        Ok(p) => match p.solve() {
            Err(e) if e.is_input_error() => 2,
            Err(_) => 1,
            Ok(_) => 0,
        },
    }
}

/// Pieces of `lti care` problems: good, mis-shaped, asymmetric, indefinite, unstabilisable.
const LTI_PIECES: &[&str] = &[
    r#""A": [[0, 1], [0, 0]]"#,
    r#""A": [[1, 0], [0, 2]]"#,
    r#""A": [[1, 2, 3]]"#,
    r#""A": -1"#,
    r#""B": [[0], [1]]"#,
    r#""B": [[1], [0]]"#,
    r#""B": [[1]]"#,
    r#""B": [[0, 0], [0, 0]]"#,
    r#""Q": [[1, 0], [0, 1]]"#,
    r#""Q": [[1, 2], [0, 1]]"#,
    r#""Q": 1"#,
    r#""R": 1"#,
    r#""R": -1"#,
    r#""R": [[1, 0], [0, 1]]"#,
    r#""S": [[0], [0]]"#,
    r#""C": [[1, 0]]"#,
    r#""mode": "filter""#,
    r#""mode": "kalman""#,
    r#""A": [[1e300, 1e300], [1e300, 1e300]]"#,
];

fn lti_text() -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(LTI_PIECES), 0..7).prop_map(|p| {
        // keep the first value of each key, as a JSON object would be written
        let mut seen: Vec<&str> = Vec::new();
        let mut kept = Vec::new();
        for piece in p {
            let key = piece.split(':').next().unwrap();
            if !seen.contains(&key) {
                seen.push(key);
                kept.push(piece);
            }
        }
        format!("{{{}}}", kept.join(", "))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// `lti care` on generated problems exits with the library's class, and with
    /// `--format json` prints the matching error kind.
    #[test]
    fn lti_care_exit_class_is_the_library_class(text in lti_text()) {
        let expected = expected_lti_code(&text);
        let path = dir().join("lti.json");
        std::fs::write(&path, &text).unwrap();
        let o = bin().args(["lti", "care"]).arg(&path).output().unwrap();
        prop_assert_eq!(code(&o), Some(expected), "{}: {}", text, String::from_utf8_lossy(&o.stderr));
        if expected != 0 {
            let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
            let kind = if expected == 2 { "bad_input" } else { "solve_failed" };
            prop_assert_eq!(v["kind"].as_str(), Some(kind), "{}", String::from_utf8_lossy(&o.stdout));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// `vehicle check` on a built-in file with a field's value replaced by generated text:
    /// a file the library rejects is exit 2, never 1 or a panic.
    #[test]
    fn vehicle_check_rejects_what_the_library_rejects(pick in any::<prop::sample::Index>(), value in "[0-9a-z.^*/ e+-]{0,10}") {
        let src = glidefish::vehicle::builtin::source("miniature-glider").unwrap();
        let doc = glidefish::vehicle::file::parse_vehicle_document(src, "m").unwrap();
        let field = pick.get(&doc.vehicle.fields);
        let span = glidefish::vehicle::file::field_value_span(src, &field.path).unwrap();
        let mut text = src.to_string();
        text.replace_range(span, &format!("\"{value}\""));
        let lib = glidefish::vehicle::file::parse_vehicle_document(&text, "v.toml");
        let path = dir().join("vehicle.toml");
        std::fs::write(&path, &text).unwrap();
        let o = bin().args(["vehicle", "check"]).arg(&path).output().unwrap();
        prop_assert_ne!(code(&o), Some(101));
        if lib.is_err() {
            prop_assert_eq!(code(&o), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
        } else {
            prop_assert!(code(&o) == Some(0) || code(&o) == Some(2), "{:?}", code(&o));
        }
    }
}
