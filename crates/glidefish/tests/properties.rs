//! Property tests (proptest, stable Rust) of the parsers the fuzz targets in `fuzz/` cover
//! (issue 16, "Fuzzing in the repository"): the units quantity parser, vehicle files (and the
//! vehicle writer's round trip), scenario files, `lti care` JSON problems and their error
//! classes, and observation CSV files. Every parser must return a value or an error for any
//! text — a panic fails the property. Case counts are chosen so that the file runs in a few
//! seconds in release; the fuzz targets run the same entry points for millions of inputs
//! (`docs/fuzzing.md`).

use glidefish::datafile::DataFile;
use glidefish::identify::file::{observations, DataSpec};
use glidefish::identify::Output;
use glidefish::lti::problem::{CareMode, CareProblem, ProblemError};
use glidefish::units::{format_si, parse_quantity, Dimension};
use glidefish::vehicle::builtin;
use glidefish::vehicle::file::parse_vehicle_document;
use glidefish::vehicle::writer::{update_vehicle_source, FieldUpdate};
use proptest::prelude::*;

// ---------------------------------------------------------------------------------------------
// Text generators

/// Any dimension of the model.
fn dimension() -> impl Strategy<Value = Dimension> {
    (0..Dimension::ALL.len()).prop_map(|i| Dimension::ALL[i])
}

/// Tokens of the quantity grammar, so that generated texts reach past "not a number".
const UNIT_TOKENS: &[&str] = &[
    "0", "1", "30", "-2.5", "1e308", "1e-320", "4.9e-324", ".5", "5.", "e", "E-", "+", "-", "−", " ", "kg", "g", "mg", "m",
    "cm", "mm", "s", "ms", "min", "rad", "deg", "°", "N", "/", "*", "·", "^", "^2", "^-1", "²", "³", "⁻¹", "(", ")", "1/",
    "inf", "nan", "_", "1",
];

/// A text made of quantity-grammar tokens.
fn quantity_text() -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(UNIT_TOKENS), 0..8).prop_map(|t| t.concat())
}

/// One edit of a text: at a fraction of its length, delete some characters, insert a token,
/// or duplicate a slice.
#[derive(Debug, Clone)]
enum Edit {
    Delete(f64, usize),
    Insert(f64, &'static str),
    Duplicate(f64, usize),
}

/// Tokens inserted into TOML, JSON and CSV texts.
const TEXT_TOKENS: &[&str] = &[
    "\"", "'", "=", "[", "]", "[[", "]]", "{", "}", ",", "\n", "#", " ", ".", "-", "0", "1e308", "1e-320", "-1",
    "\"0s\"", "\"-1s\"", "\"1e308 kg\"", "\"1e-320 kg*m^2\"", "\"nan\"", "nan", "inf", "true", "null", "value", "mass",
    "[mass]", "[hydrodynamics]", "[actuators]", "[controls]", "[initial]", "[stop]", "[integrator]", "m1 = ", "J3 = ",
    "duration = ", "rtol = 1e-300", "\u{feff}", "é", "\r\n", "\t",
];

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (0.0..1.0f64, 1..40usize).prop_map(|(at, n)| Edit::Delete(at, n)),
        (0.0..1.0f64, prop::sample::select(TEXT_TOKENS)).prop_map(|(at, t)| Edit::Insert(at, t)),
        (0.0..1.0f64, 1..60usize).prop_map(|(at, n)| Edit::Duplicate(at, n)),
    ]
}

/// `text` with the edits applied (on characters, so the result is valid UTF-8).
fn mutate(text: &str, edits: &[Edit]) -> String {
    let mut c: Vec<char> = text.chars().collect();
    for e in edits {
        let at = |f: f64, len: usize| ((f * len as f64) as usize).min(len);
        match *e {
            Edit::Delete(f, n) => {
                let i = at(f, c.len());
                let j = (i + n).min(c.len());
                c.drain(i..j);
            }
            Edit::Insert(f, t) => {
                let i = at(f, c.len());
                c.splice(i..i, t.chars());
            }
            Edit::Duplicate(f, n) => {
                let i = at(f, c.len());
                let j = (i + n).min(c.len());
                let piece: Vec<char> = c[i..j].to_vec();
                c.splice(i..i, piece);
            }
        }
    }
    c.into_iter().collect()
}

// ---------------------------------------------------------------------------------------------
// Units

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Any text, any dimension: a finite value or an error.
    #[test]
    fn quantity_parser_never_panics(text in "\\PC{0,24}", dim in dimension()) {
        if let Ok(v) = parse_quantity(&text, dim) {
            prop_assert!(v.is_finite(), "{text:?} read as {v}");
        }
    }

    /// Texts from the grammar's tokens (numbers, units, operators, exponents).
    #[test]
    fn quantity_parser_on_grammar_tokens(text in quantity_text(), dim in dimension()) {
        if let Ok(v) = parse_quantity(&text, dim) {
            prop_assert!(v.is_finite(), "{text:?} read as {v}");
            // what reads must read again as written by format_si
            prop_assert!(parse_quantity(&format_si(v, dim), dim).is_ok());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// `format_si` writes 6 significant digits, so `parse_quantity(format_si(v))` is within
    /// half a unit of the 6th digit: relative 5e-6, plus half the subnormal spacing (2.5e-324)
    /// for subnormal values, whose relative precision is coarser.
    #[test]
    fn format_si_round_trip_within_six_digits(mant in -1.0e6..1.0e6f64, exp in -315i32..302, dim in dimension()) {
        let v = mant * 10f64.powi(exp);
        prop_assume!(v.is_finite());
        let written = format_si(v, dim);
        let back = parse_quantity(&written, dim).unwrap_or_else(|e| panic!("{v} → {written:?}: {e}"));
        prop_assert!((back - v).abs() <= 5e-6 * v.abs() + 2.5e-324, "{v} → {written:?} → {back}");
    }

    /// A value that has at most 6 significant digits round-trips to within 1 ulp
    /// (|back − v| ≤ ε·|v|).
    #[test]
    fn format_si_round_trip_of_six_digit_values(m in 1u32..1_000_000, neg: bool, exp in -200i32..200, dim in dimension()) {
        let v: f64 = format!("{}{m}e{exp}", if neg { "-" } else { "" }).parse().unwrap();
        let written = format_si(v, dim);
        let back = parse_quantity(&written, dim).unwrap_or_else(|e| panic!("{v} → {written:?}: {e}"));
        prop_assert!((back - v).abs() <= f64::EPSILON * v.abs(), "{v} → {written:?} → {back}");
    }
}

// ---------------------------------------------------------------------------------------------
// Vehicle files

fn builtin_source() -> impl Strategy<Value = (&'static str, &'static str)> {
    prop::sample::select(builtin::names()).prop_map(|n| (n, builtin::source(n).unwrap()))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn vehicle_parser_never_panics_on_arbitrary_text(text in "\\PC{0,200}") {
        let _ = parse_vehicle_document(&text, "arbitrary.toml");
    }

    /// A built-in vehicle file with up to 6 edits (deleted, inserted, duplicated pieces):
    /// a vehicle or an error naming where, never a panic.
    #[test]
    fn vehicle_parser_never_panics_on_mutated_files((name, src) in builtin_source(), edits in prop::collection::vec(edit(), 1..6)) {
        let text = mutate(src, &edits);
        match parse_vehicle_document(&text, name) {
            Ok(doc) => prop_assert!(doc.vehicle.mass_matrix_diag().iter().all(|x| x.is_finite())),
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(msg.contains(name), "{msg}");
                if let Some(line) = e.line() {
                    prop_assert!(line >= 1 && line <= text.lines().count() + 1, "line {line} of {}: {msg}", text.lines().count());
                }
            }
        }
    }

    /// `vehicle::writer::update_vehicle_source` with a field scaled by 0.9–1.1: the new file
    /// reads back with that field at the new value (to the 10 digits written) and every other
    /// field bit for bit as before.
    #[test]
    fn vehicle_writer_round_trip((name, src) in builtin_source(), pick in any::<prop::sample::Index>(), scale in 0.9..1.1f64) {
        let before = parse_vehicle_document(src, name).unwrap();
        let field = pick.get(&before.vehicle.fields).clone();
        let new = field.si_value * scale;
        let up = FieldUpdate { path: field.path.clone(), si_value: new, note: "property test".into() };
        let text = update_vehicle_source(src, name, &[up]).unwrap_or_else(|e| panic!("{}: {e}", field.path));
        let after = parse_vehicle_document(&text, name).unwrap();
        prop_assert_eq!(after.vehicle.fields.len(), before.vehicle.fields.len());
        for (a, b) in after.vehicle.fields.iter().zip(&before.vehicle.fields) {
            prop_assert_eq!(&a.path, &b.path);
            if a.path == field.path {
                prop_assert!((a.si_value - new).abs() <= 1e-9 * new.abs(), "{}: {} read back as {}", a.path, new, a.si_value);
            } else {
                prop_assert_eq!(a.si_value.to_bits(), b.si_value.to_bits(), "{} changed", a.path);
            }
        }
        prop_assert_eq!(&after.reference, &before.reference);
    }
}

// ---------------------------------------------------------------------------------------------
// Scenario files

/// The example scenario of the repository.
const SCENARIO: &str = include_str!("../../../examples/scenarios/rp1-step.toml");

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn scenario_parser_never_panics_on_arbitrary_text(text in "\\PC{0,200}") {
        let _ = glidefish::sim::scenario::parse(&text);
    }

    /// The example scenario with up to 6 edits: a scenario or an error whose line (if any) is
    /// a line of the text.
    #[test]
    fn scenario_parser_never_panics_on_mutated_files(edits in prop::collection::vec(edit(), 1..6)) {
        let text = mutate(SCENARIO, &edits);
        if let Err(e) = glidefish::sim::scenario::parse(&text) {
            let _ = e.to_string();
            if let Some(line) = e.line() {
                prop_assert!(line >= 1 && line <= text.lines().count() + 1, "line {line}: {e}");
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// `lti care` JSON

/// A JSON matrix: rows × cols entries of moderate size, as text.
fn json_matrix(rows: usize, cols: usize, entries: &[f64]) -> String {
    let r: Vec<String> =
        (0..rows).map(|i| format!("[{}]", (0..cols).map(|j| format!("{:?}", entries[(i * cols + j) % entries.len()])).collect::<Vec<_>>().join(", "))).collect();
    format!("[{}]", r.join(", "))
}

/// A well-posed control-form problem of order n with m inputs: Q = MMᵀ (symmetric, positive
/// semidefinite, entered symmetric), R diagonal positive.
fn well_posed(n: usize, m: usize, a: &[f64], b: &[f64], mq: &[f64], r: &[f64]) -> String {
    let q: Vec<f64> = (0..n * n)
        .map(|k| {
            let (i, j) = (k / n, k % n);
            (0..n).map(|l| mq[(i * n + l) % mq.len()] * mq[(j * n + l) % mq.len()]).sum()
        })
        .collect();
    let rd: Vec<f64> = (0..m * m).map(|k| if k / m == k % m { r[(k / m) % r.len()] } else { 0.0 }).collect();
    format!(r#"{{"A": {}, "B": {}, "Q": {}, "R": {}}}"#, json_matrix(n, n, a), json_matrix(n, m, b), json_matrix(n, n, &q), json_matrix(m, m, &rd))
}

fn entries() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-10.0..10.0f64, 1..17)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    /// Any text: a problem or a `ProblemError`.
    #[test]
    fn lti_json_never_panics_on_arbitrary_text(text in "\\PC{0,120}") {
        let _ = CareProblem::from_json(&text);
    }

    /// The example problem with up to 6 edits: a problem or an error; an error about a key
    /// names it in its message.
    #[test]
    fn lti_json_never_panics_on_mutated_problems(edits in prop::collection::vec(edit(), 1..6)) {
        let text = mutate(include_str!("../../../examples/lti/care-example.json"), &edits);
        if let Err(e) = CareProblem::from_json(&text) {
            if let Some(key) = e.key() {
                prop_assert!(e.to_string().contains(&format!("\"{key}\"")), "{e}");
            }
        }
    }

    /// Matrices of any shape (0–4 rows and columns, rectangular) parse with that shape;
    /// a row cut short is a `NotRectangular` error naming the key and the row.
    #[test]
    fn lti_json_matrices_keep_their_shape(rows in 1usize..5, cols in 1usize..5, e in entries(), cut in any::<prop::sample::Index>()) {
        let a = json_matrix(rows, cols, &e);
        let p = CareProblem::from_json(&format!(r#"{{"A": {a}, "B": 1, "Q": 1, "R": 1}}"#)).unwrap();
        prop_assert_eq!(p.a.shape(), (rows, cols));
        prop_assert_eq!(p.a[(rows - 1, cols - 1)], e[((rows - 1) * cols + cols - 1) % e.len()]);
        if rows > 1 {
            // drop the last entry of one row after the first
            let row = 1 + cut.index(rows - 1);
            let mut m: Vec<Vec<f64>> = (0..rows).map(|i| (0..cols).map(|j| e[(i * cols + j) % e.len()]).collect()).collect();
            m[row].pop();
            let text = format!(r#"{{"mode": "control", "A": {}, "B": 1, "Q": 1, "R": 1}}"#, serde_json::to_string(&m).unwrap());
            let err = CareProblem::from_json(&text).unwrap_err();
            let is_rect_error = matches!(err, ProblemError::NotRectangular { key: "A", row: r, .. } if r == row + 1);
            prop_assert!(is_rect_error, "{err:?}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(150))]

    /// Error classes, as the CLI maps them (exit 2 for input, 1 for a failed computation):
    /// a well-posed problem (consistent shapes, Q = MMᵀ, R > 0) is solved or fails as a
    /// computation (no stabilising solution: e.g. an unstabilisable mode), never as bad input;
    /// a solution is finite with a small residual.
    #[test]
    fn lti_well_posed_problems_fail_only_as_computations(n in 1usize..5, m in 1usize..3, a in entries(), b in entries(), mq in entries(), r in prop::collection::vec(0.1..10.0f64, 1..3)) {
        let p = CareProblem::from_json(&well_posed(n, m, &a, &b, &mq, &r)).unwrap();
        prop_assert_eq!(p.mode, CareMode::Control);
        match p.solve() {
            Ok(sol) => {
                prop_assert!(sol.p.iter().chain(sol.gain.iter()).all(|x| x.is_finite()));
                prop_assert!(sol.residual.relative < 1e-6, "residual {:e}", sol.residual.relative);
            }
            Err(e) => prop_assert!(!e.is_input_error(), "input error for a well-posed problem: {e}"),
        }
    }

    /// A mis-shaped problem (B with one row too many or too few, or R not square) is an input
    /// error.
    #[test]
    fn lti_mis_shaped_problems_are_input_errors(n in 1usize..5, m in 1usize..3, a in entries(), b in entries(), which in 0..3u8) {
        let (b_rows, r_shape) = match which {
            0 => (n + 1, (m, m)),
            1 => (n.saturating_sub(1).max(1) + if n == 1 { 1 } else { 0 }, (m, m)),
            _ => (n, (m, m + 1)),
        };
        prop_assume!(b_rows != n || r_shape.0 != r_shape.1);
        let q: Vec<f64> = (0..n * n).map(|k| if k / n == k % n { 1.0 } else { 0.0 }).collect();
        let text = format!(r#"{{"A": {}, "B": {}, "Q": {}, "R": {}}}"#,
            json_matrix(n, n, &a), json_matrix(b_rows, m, &b), json_matrix(n, n, &q), json_matrix(r_shape.0, r_shape.1, &[1.0]));
        let e = CareProblem::from_json(&text).unwrap().solve().unwrap_err();
        prop_assert!(e.is_input_error(), "{e}");
    }
}

// ---------------------------------------------------------------------------------------------
// Observation CSV

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn observation_csv_never_panics_on_arbitrary_text(text in "\\PC{0,200}") {
        if let Ok(csv) = DataFile::parse(&text, "arbitrary.csv") {
            let _ = observations(&csv, &DataSpec::default());
        }
    }

    /// Table 5.2 with up to 6 edits.
    #[test]
    fn observation_csv_never_panics_on_mutated_files(edits in prop::collection::vec(edit(), 1..6)) {
        let text = mutate(glidefish::reference::TABLE_5_2.text, &edits);
        if let Ok(csv) = DataFile::parse(&text, "mutated.csv") {
            let _ = observations(&csv, &DataSpec::default());
        }
    }

    /// A spiral table written with shortest round-trip numbers reads back as written (in SI:
    /// g → kg, cm → m, deg → rad, by multiplication with the unit factor), row for row.
    #[test]
    fn observation_csv_reads_what_was_written(rows in prop::collection::vec((1.0..60.0f64, -2.0..2.0f64, -60.0..60.0f64, -80.0..80.0f64, 0.01..1.0f64), 1..8)) {
        let mut text = String::from("m0_g,r_p1_cm,delta_deg,theta_deg,V_m_s\n");
        for (m0, rp1, d, th, v) in &rows {
            text.push_str(&format!("{m0},{rp1},{d},{th},{v}\n"));
        }
        let csv = DataFile::parse(&text, "written.csv").unwrap();
        let ds = observations(&csv, &DataSpec::default()).unwrap();
        prop_assert_eq!(ds.observations.len(), rows.len());
        let deg = parse_quantity("1deg", Dimension::ANGLE).unwrap();
        for (o, (m0, rp1, d, th, v)) in ds.observations.iter().zip(&rows) {
            prop_assert!((o.controls.m0 - m0 * 1e-3).abs() <= 1e-15 * m0);
            prop_assert!((o.controls.r_p1 - rp1 * 1e-2).abs() <= 1e-15 * rp1.abs());
            prop_assert!((o.controls.tail - d * deg).abs() <= 1e-15 * d.abs());
            let theta = o.measurements.iter().find(|x| x.output == Output::Theta).unwrap();
            prop_assert!((theta.value - th * deg).abs() <= 1e-15 * th.abs());
            let speed = o.measurements.iter().find(|x| x.output == Output::Speed).unwrap();
            prop_assert!((speed.value - v).abs() <= 1e-15 * v);
        }
    }
}
