//! A designed tracking controller and its file: what `glidefish track design --out FILE.json`
//! writes and the tracking run loads.
//!
//! The controller K(s) is continuous-time, δu = K(s) e with the error e = r − y of the
//! tracked outputs (in the order of `inputs`, SI: rad, m/s, rad/s) and δu the deviation of
//! the controls from the operating point in the order (r_p1, m0, δ), SI (m, kg, rad).
//!
//! The file is one JSON object:
//!
//! ```text
//! {
//!   "format": "glidefish-tracking-controller",
//!   "version": 1,
//!   "vehicle": "grace",
//!   "weights": "printed",
//!   "gamma": 0.1,
//!   "order": 7,
//!   "inputs": ["phi", "theta", "v1"],          error channels e = r − y
//!   "outputs": ["r_p1", "m0", "tail"],         always these, SI
//!   "nominal_inputs": [0.006, 0.03, 0.785],    the operating point's (r_p1, m0, δ)
//!   "nominal_outputs": [-0.198, -0.667, 0.22], y at the operating point
//!   "A": [[…]], "B": [[…]], "C": [[…]], "D": [[…]]
//! }
//! ```
//!
//! A controller without states has `"A": []`, `"B": []` and C with empty rows.

use nalgebra::DMatrix;

use super::plant::{Output, INPUT_NAMES};
use super::weights::WeightKind;
use crate::lti::{LtiError, StateSpace};

/// The `"format"` value of a controller file.
pub const FORMAT: &str = "glidefish-tracking-controller";
/// The `"version"` this build reads and writes.
pub const VERSION: u32 = 1;

/// A controller ready for the tracking loop.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackingController {
    /// K(s): inputs e (one per tracked output), outputs δu = (δr_p1, δm0, δδ).
    pub controller: StateSpace,
    /// The tracked outputs, in the order of K's inputs.
    pub outputs: Vec<Output>,
    /// The operating point's controls (r_p1 m, m0 kg, δ rad).
    pub nominal_inputs: [f64; 3],
    /// The tracked outputs at the operating point (SI).
    pub nominal_outputs: Vec<f64>,
    /// The vehicle it was designed for.
    pub vehicle: String,
    /// The weights of the design.
    pub weights: WeightKind,
    /// The γ of the synthesis.
    pub gamma: f64,
}

/// The controller file as serde sees it.
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct ControllerFile {
    pub format: String,
    pub version: u32,
    pub vehicle: String,
    pub weights: String,
    pub gamma: f64,
    pub order: usize,
    pub inputs: Vec<String>,
    pub outputs: Vec<String>,
    pub nominal_inputs: [f64; 3],
    pub nominal_outputs: Vec<f64>,
    pub A: Vec<Vec<f64>>,
    pub B: Vec<Vec<f64>>,
    pub C: Vec<Vec<f64>>,
    pub D: Vec<Vec<f64>>,
}

/// Why a controller file could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ControllerFileError {
    /// Not JSON of the expected shape (a missing or unknown key, a wrong type): serde_json's
    /// message, which names the key, and its position.
    #[error("line {line}, column {column}: {message}")]
    Json { line: usize, column: usize, message: String },
    #[error("\"{field}\" = {value}: {allowed}")]
    Field { field: &'static str, value: String, allowed: String },
    #[error("\"{field}\" row {row} has {got} entries but row 1 has {want}")]
    NotRectangular { field: &'static str, row: usize, got: usize, want: usize },
    #[error("the matrices: {0}")]
    Lti(#[from] LtiError),
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

fn matrix(field: &'static str, r: &[Vec<f64>], nrows: usize, ncols: usize) -> Result<DMatrix<f64>, ControllerFileError> {
    for (i, row) in r.iter().enumerate() {
        if row.len() != r[0].len() {
            return Err(ControllerFileError::NotRectangular { field, row: i + 1, got: row.len(), want: r[0].len() });
        }
    }
    if r.len() != nrows || r.first().map_or(0, Vec::len) != ncols && nrows > 0 {
        let (got_r, got_c) = (r.len(), r.first().map_or(0, Vec::len));
        return Err(ControllerFileError::Field {
            field,
            value: format!("{got_r}×{got_c}"),
            allowed: format!("must be {nrows}×{ncols} (from the sizes of \"A\" and \"D\")"),
        });
    }
    Ok(DMatrix::from_fn(nrows, ncols, |i, j| r[i][j]))
}

impl TrackingController {
    /// The file form.
    pub fn to_file(&self) -> ControllerFile {
        let k = &self.controller;
        ControllerFile {
            format: FORMAT.to_string(),
            version: VERSION,
            vehicle: self.vehicle.clone(),
            weights: match self.weights {
                WeightKind::Printed => "printed",
                WeightKind::LowPass => "low-pass",
            }
            .to_string(),
            gamma: self.gamma,
            order: k.states(),
            inputs: self.outputs.iter().map(|o| o.name().to_string()).collect(),
            outputs: INPUT_NAMES.iter().map(|s| s.to_string()).collect(),
            nominal_inputs: self.nominal_inputs,
            nominal_outputs: self.nominal_outputs.clone(),
            A: rows(k.a()),
            B: rows(k.b()),
            C: rows(k.c()),
            D: rows(k.d()),
        }
    }

    /// Read a controller file (the text of it). Every error names the key.
    pub fn from_json(text: &str) -> Result<TrackingController, ControllerFileError> {
        let f: ControllerFile = serde_json::from_str(text)
            .map_err(|e| ControllerFileError::Json { line: e.line(), column: e.column(), message: e.to_string().split(" at line ").next().unwrap_or("").to_string() })?;
        TrackingController::from_file(f)
    }

    /// Check a parsed controller file and build the controller.
    pub fn from_file(f: ControllerFile) -> Result<TrackingController, ControllerFileError> {
        let field = |field: &'static str, value: String, allowed: String| Err(ControllerFileError::Field { field, value, allowed });
        if f.format != FORMAT {
            return field("format", format!("\"{}\"", f.format), format!("must be \"{FORMAT}\""));
        }
        if f.version != VERSION {
            return field("version", f.version.to_string(), format!("this build reads version {VERSION}"));
        }
        let weights = match f.weights.as_str() {
            "printed" => WeightKind::Printed,
            "low-pass" => WeightKind::LowPass,
            w => return field("weights", format!("\"{w}\""), "allowed: \"printed\", \"low-pass\"".into()),
        };
        if f.outputs != INPUT_NAMES {
            return field("outputs", format!("{:?}", f.outputs), format!("must be {INPUT_NAMES:?} (the controls, in this order)"));
        }
        let mut outputs = Vec::new();
        for name in &f.inputs {
            let o = Output::parse(name).map_err(|e| ControllerFileError::Field { field: "inputs", value: format!("\"{name}\""), allowed: e.to_string() })?;
            if outputs.contains(&o) {
                return field("inputs", format!("\"{name}\""), "is listed twice".into());
            }
            outputs.push(o);
        }
        if outputs.is_empty() {
            return field("inputs", "[]".into(), "at least one tracked output".into());
        }
        let p = outputs.len();
        if f.nominal_outputs.len() != p {
            return field("nominal_outputs", format!("{} values", f.nominal_outputs.len()), format!("one per input ({p})"));
        }
        if !(f.gamma.is_finite() && f.gamma > 0.0) {
            return field("gamma", f.gamma.to_string(), "positive".into());
        }
        let n = f.A.len();
        if f.order != n {
            return field("order", f.order.to_string(), format!("must equal the size of \"A\" ({n})"));
        }
        let a = matrix("A", &f.A, n, n)?;
        let b = matrix("B", &f.B, n, p)?;
        let c = matrix("C", &f.C, 3, n)?;
        let d = matrix("D", &f.D, 3, p)?;
        let controller = StateSpace::new(a, b, c, d)?;
        Ok(TrackingController {
            controller,
            outputs,
            nominal_inputs: f.nominal_inputs,
            nominal_outputs: f.nominal_outputs,
            vehicle: f.vehicle,
            weights,
            gamma: f.gamma,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tracking::plant::DEFAULT_OUTPUTS;
    use nalgebra::dmatrix;

    fn example() -> TrackingController {
        let k = StateSpace::new(
            dmatrix![-1.0, 0.5; 0.0, -2.0],
            dmatrix![1.0, 0.0, 0.2; 0.0, 1.0, 0.0],
            dmatrix![0.1, 0.0; 0.0, 0.3; 1.0, -1.0],
            dmatrix![0.0, 0.0, 0.01; 0.0, 0.0, 0.0; 0.5, 0.0, 0.0],
        )
        .unwrap();
        TrackingController {
            controller: k,
            outputs: DEFAULT_OUTPUTS.to_vec(),
            nominal_inputs: [0.006, 0.03, 0.785],
            nominal_outputs: vec![-0.2, -0.67, 0.22],
            vehicle: "grace".into(),
            weights: WeightKind::LowPass,
            gamma: 0.8,
        }
    }

    #[cfg(feature = "serde")]
    #[test]
    fn a_controller_survives_its_file() {
        let c = example();
        let text = serde_json::to_string(&c.to_file()).unwrap();
        assert_eq!(TrackingController::from_json(&text).unwrap(), c);
        // no states
        let mut g = example();
        g.controller = StateSpace::gain(DMatrix::from_element(3, 3, 0.5)).unwrap();
        let text = serde_json::to_string(&g.to_file()).unwrap();
        assert_eq!(TrackingController::from_json(&text).unwrap(), g);
    }

    #[test]
    fn bad_files_name_the_key() {
        let mut f = example().to_file();
        f.inputs[1] = "gamma".into();
        let e = TrackingController::from_file(f).unwrap_err();
        assert!(e.to_string().starts_with("\"inputs\" = \"gamma\": unknown output \"gamma\""), "{e}");
        let mut f = example().to_file();
        f.B[1].pop();
        assert_eq!(TrackingController::from_file(f).unwrap_err().to_string(), "\"B\" row 2 has 2 entries but row 1 has 3");
        let mut f = example().to_file();
        f.C.pop();
        assert_eq!(TrackingController::from_file(f).unwrap_err().to_string(), "\"C\" = 2×2: must be 3×2 (from the sizes of \"A\" and \"D\")");
        let e = TrackingController::from_json(r#"{"format": "glidefish-tracking-controller"}"#).unwrap_err();
        assert!(matches!(&e, ControllerFileError::Json { message, .. } if message.contains("missing field `version`")), "{e}");
        let mut f = example().to_file();
        f.A[0][0] = f64::NAN;
        assert!(matches!(TrackingController::from_file(f), Err(ControllerFileError::Lti(LtiError::NonFinite { name: "A", .. }))));
    }
}
