//! `glidefish lti hinfnorm FILE.json`: the H∞ norm (Hamiltonian level sets) and the H2 norm of a
//! stable system `{"A", "B", "C", "D"}` (D optional), by `glidefish::lti::norms`.

use std::fmt::Write;

use glidefish::lti::norms::{h2_norm, hinf_norm, HinfNorm};
use glidefish::lti::problem::system::{Schema, SYSTEM_FIELDS};
use glidefish::lti::{LtiError, StateSpace};
use nalgebra::Complex;

use super::{lti_error, pairs, read_input, table_eigenvalues, HinfnormArgs, MatrixFormat};
use crate::error::{CliError, CliResult};
use crate::render::json::{self, Layout};

/// The keys of `lti hinfnorm`.
const HINFNORM: Schema = Schema { command: "lti hinfnorm", fields: &SYSTEM_FIELDS };

pub(super) fn run(a: &HinfnormArgs) -> CliResult<String> {
    let (source, text) = read_input(&a.file)?;
    let fields = HINFNORM.read(&text).map_err(|e| CliError::bad(format!("{source}: {e}")))?;
    let sys = fields.state_space().map_err(|e| lti_error(&source, e))?;
    let norm = hinf_norm(&sys).map_err(|e| lti_error(&source, e))?;
    // the system is stable (hinf_norm checked it): the H2 norm is finite exactly when D = 0
    let h2 = match h2_norm(&sys) {
        Ok(v) => Some(v),
        Err(LtiError::H2Infinite { .. }) => None,
        Err(e) => return Err(lti_error(&source, e)),
    };
    let poles = sys.poles().map_err(|e| lti_error(&source, e))?;
    Ok(match a.format {
        MatrixFormat::Json => to_json(&norm, h2, &poles),
        MatrixFormat::Table => to_table(&sys, &norm, h2, &poles),
    })
}

/// The JSON of `lti hinfnorm`, one key per line: the library's [`HinfNorm`] keys, then the H2
/// norm (`null`: infinite, D ≠ 0) and the poles as `{"re", "im"}` objects.
#[derive(serde::Serialize)]
struct HinfJson<'a> {
    #[serde(flatten)]
    norm: &'a HinfNorm,
    h2_norm: Option<f64>,
    poles: Vec<glidefish::equilibrium::record::Eigenvalue>,
}

fn to_json(norm: &HinfNorm, h2: Option<f64>, poles: &[Complex<f64>]) -> String {
    json::to_string(&HinfJson { norm, h2_norm: h2, poles: pairs(poles) }, Layout::Pretty) + "\n"
}

fn to_table(sys: &StateSpace, norm: &HinfNorm, h2: Option<f64>, poles: &[Complex<f64>]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "system: {} states, {} inputs, {} outputs", sys.states(), sys.inputs(), sys.outputs());
    let _ = writeln!(s, "\nH∞ norm              {:.10e}", norm.value);
    match norm.peak_frequency {
        Some(w) => {
            let _ = writeln!(s, "peak frequency       {w:.6e} rad/s");
        }
        None => {
            let _ = writeln!(s, "peak frequency       ω → ∞ (the norm is σ̄(D))");
        }
    }
    let _ = writeln!(s, "bounds               [{:.10e}, {:.10e}]", norm.lower, norm.upper);
    let _ = writeln!(s, "iterations           {}", norm.iterations);
    match h2 {
        Some(v) => {
            let _ = writeln!(s, "H2 norm              {v:.10e}");
        }
        None => {
            let _ = writeln!(s, "H2 norm              infinite (D ≠ 0)");
        }
    }
    s.push_str("\npoles:\n");
    table_eigenvalues(&mut s, poles);
    s
}
