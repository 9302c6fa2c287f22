//! `glidefish lti lyap FILE.json`: the Lyapunov equation AᵀX + XA + Q = 0 from `{"A", "Q"}`,
//! solved by `glidefish::lti::problem::lyapunov::LyapunovProblem` (Bartels–Stewart).

use std::fmt::Write;

use glidefish::lti::problem::lyapunov::{LyapunovProblem, LyapunovSolution};

use super::{lti_error, read_input, rows, table_matrix, LyapArgs, MatrixFormat};
use crate::error::{CliError, CliResult};
use crate::render::json::{self, Layout};

pub(super) fn run(a: &LyapArgs) -> CliResult<String> {
    let (source, text) = read_input(&a.file)?;
    let pb = LyapunovProblem::from_json(&text).map_err(|e| CliError::bad(format!("{source}: {e}")))?;
    let sol = pb.solve().map_err(|e| lti_error(&source, e))?;
    Ok(match a.format {
        MatrixFormat::Json => to_json(&sol),
        MatrixFormat::Table => to_table(&pb, &sol),
    })
}

/// The JSON of `lti lyap`, one key per line.
#[derive(serde::Serialize)]
#[allow(non_snake_case)]
struct LyapJson {
    equation: &'static str,
    X: Vec<Vec<f64>>,
    residual: f64,
    residual_frobenius: f64,
}

const EQUATION: &str = "A'X + XA + Q = 0";

fn to_json(sol: &LyapunovSolution) -> String {
    let out = LyapJson { equation: EQUATION, X: rows(&sol.x), residual: sol.residual.relative, residual_frobenius: sol.residual.frobenius };
    json::to_string(&out, Layout::Pretty) + "\n"
}

fn to_table(pb: &LyapunovProblem, sol: &LyapunovSolution) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "Lyapunov equation {EQUATION}   (n = {})", pb.a.nrows());
    s.push_str("\nX =\n");
    table_matrix(&mut s, &sol.x);
    let _ = writeln!(s, "\nrelative residual    {:.3e}", sol.residual.relative);
    let _ = writeln!(s, "residual ‖·‖_F       {:.3e}", sol.residual.frobenius);
    s
}
