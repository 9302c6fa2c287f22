//! `glidefish lti …`: the LTI toolkit on JSON files (or stdin), printed as JSON or a table.
//!
//! - `lti care FILE.json` (this file): the continuous algebraic Riccati equation, solved by
//!   `glidefish::lti::care` / `care_filter`;
//! - `lti lyap` ([`lyap`]), `lti hinfnorm` ([`hinfnorm`]), `lti balred` ([`balred`]): the Lyapunov
//!   equation, the H∞/H2 norms and balanced truncation of a system `{"A", "B", "C", "D"}`;
//! - `lti hinfsyn` ([`hinfsyn`]): H∞ output-feedback synthesis of a generalised plant.
//!
//! The helpers here ([`read_input`], [`lti_error`], [`rows`], [`table_matrix`]) are shared by the
//! child modules.

use std::fmt::Write;

use clap::{Args, Subcommand, ValueEnum};
use glidefish::equilibrium::record::Eigenvalue;
use glidefish::lti::problem::{CareMode, CareProblem};
use glidefish::lti::{CareSolution, LtiError};
use nalgebra::DMatrix;

use crate::error::{CliError, CliResult};
use crate::render::json::{self, Layout};
use crate::render::record::error_json;

mod balred;
mod hinfnorm;
mod hinfsyn;
mod lyap;

#[derive(Debug, Subcommand)]
pub enum LtiCmd {
    /// Solve a continuous algebraic Riccati equation given as JSON, for its stabilising solution.
    ///
    /// Control form (default): {"A", "B", "Q", "R"} and optionally "S" (the n×m cross term)
    /// for A'P + PA − (PB+S)R⁻¹(B'P+S') + Q = 0; prints P, K = R⁻¹(B'P+S'), the relative
    /// residual and the eigenvalues of A − BK as {"re", "im"} objects (1/s).
    ///
    /// Filter form ("mode": "filter", eq 6.36): {"A", "C", "Q", "R"} for
    /// AP + PA' − PC'R⁻¹CP + Q = 0; prints P, H = PC'R⁻¹ (eq 6.37), the residual and the
    /// eigenvalues of A − HC.
    ///
    /// Matrices are nested row-major arrays, e.g. "A": [[0, 1], [0, 0]]; a bare number is a
    /// 1×1 matrix. Exit code 1 if there is no stabilising solution (the message says why),
    /// 2 for malformed or mis-sized matrices (the message names the key and the shapes).
    Care(CareArgs),
    /// Solve the Lyapunov equation A'X + XA + Q = 0 given as JSON {"A", "Q"} (Q symmetric).
    ///
    /// The control form, as `glidefish::lti::lyapunov`; for AX + XA' + Q = 0 give A'.
    /// Bartels–Stewart on the real Schur form of A. Prints X and the relative residual
    /// ‖A'X + XA + Q‖_F / (‖A'X‖_F + ‖XA‖_F + ‖Q‖_F). Exit code 1 when the equation is singular
    /// (two eigenvalues of A with λᵢ + λⱼ = 0), 2 for bad input (the message names the key).
    Lyap(LyapArgs),
    /// The H∞ norm (and H2 norm) of a stable system given as JSON {"A", "B", "C", "D"}.
    ///
    /// "D" is optional (zero when absent). Hamiltonian level-set iteration (Boyd–Balakrishnan,
    /// Bruinsma–Steinbuch) to a relative gap of 2e-12 between the bounds; prints the norm, the
    /// peak frequency in rad/s (null when the supremum is approached as ω → ∞), both bounds, the
    /// iterations, the H2 norm (null when D ≠ 0: it is infinite) and the poles. Exit code 1 for
    /// an unstable system (the norm is infinite; the message names the pole), 2 for bad input.
    Hinfnorm(HinfnormArgs),
    /// Balanced truncation of a system given as JSON {"A", "B", "C", "D", "order"}.
    ///
    /// "D" is optional (zero when absent); "order" is the reduced number of states. Square-root
    /// method with Hammarling's Gramian factors; prints the Hankel singular values, the
    /// a-priori bound 2Σ_{i>r}σᵢ on ‖G − G_r‖∞ and the reduced (balanced) A, B, C, D. Unstable
    /// modes are kept whole (the Hankel singular values are then those of the stable part), so
    /// "order" must be at least their number. Exit code 2 for an impossible order or bad input
    /// (the message says which orders are possible), 1 for a pole on the imaginary axis.
    Balred(BalredArgs),
    /// H∞ output-feedback synthesis of a generalised plant given as JSON
    /// {"A", "B", "C", "D", "nmeas", "ncon"}.
    ///
    /// The last "nmeas" outputs are the measurements y, the last "ncon" inputs the controls u
    /// (python-control's convention); "D" is optional. Glover–Doyle two-Riccati formulas for
    /// general D11 and D22, γ-iteration from a computed bracket to --tolerance, the controller
    /// built --backoff above the smallest feasible γ (or at --gamma). Prints γ, the bracket,
    /// every tested γ, the closed-loop norm and poles, the central controller (A, B, C, D)
    /// and X∞, Y∞. Exit code 2 for bad input or a plant that violates an assumption (named:
    /// D12 full column rank, D21 full row rank, stabilisable, detectable, the two jω-axis rank
    /// conditions, with the frequency), 1 when no controller achieves the γ asked for.
    ///
    /// Example: glidefish lti hinfsyn examples/lti/hinfsyn-example.json --format table
    Hinfsyn(HinfsynArgs),
}

/// The arguments of `lti hinfsyn`.
#[derive(Debug, Args)]
pub struct HinfsynArgs {
    /// JSON file with "A", "B", "C", "nmeas", "ncon" and optionally "D", or `-` for standard input.
    pub file: String,
    /// Relative width of the final γ bracket, e.g. 1e-4.
    #[arg(long, default_value_t = 1e-4, allow_hyphen_values = true)]
    pub tolerance: f64,
    /// Build the controller this much (relative) above the smallest feasible γ, e.g. 1e-3; 0 builds
    /// it at that γ (ill-conditioned near the optimum).
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    pub backoff: f64,
    /// Synthesise at this γ instead of iterating, e.g. 15 (exit 1 if it is not achievable).
    #[arg(long, allow_hyphen_values = true)]
    pub gamma: Option<f64>,
    /// Output format.
    #[arg(long, value_enum, default_value = "json")]
    pub format: MatrixFormat,
}

/// The arguments of `lti lyap`.
#[derive(Debug, Args)]
pub struct LyapArgs {
    /// JSON file with "A" and "Q", or `-` for standard input.
    pub file: String,
    /// Output format.
    #[arg(long, value_enum, default_value = "json")]
    pub format: MatrixFormat,
}

/// The arguments of `lti hinfnorm`.
#[derive(Debug, Args)]
pub struct HinfnormArgs {
    /// JSON file with "A", "B", "C" and optionally "D", or `-` for standard input.
    pub file: String,
    /// Output format.
    #[arg(long, value_enum, default_value = "json")]
    pub format: MatrixFormat,
}

/// The arguments of `lti balred`.
#[derive(Debug, Args)]
pub struct BalredArgs {
    /// JSON file with "A", "B", "C", "order" and optionally "D", or `-` for standard input.
    pub file: String,
    /// Output format.
    #[arg(long, value_enum, default_value = "json")]
    pub format: MatrixFormat,
}

/// Output of `lti lyap`, `lti hinfnorm`, `lti balred`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MatrixFormat {
    /// One JSON object, one key per line.
    Json,
    /// Matrices and numbers laid out for people.
    Table,
}

#[derive(Debug, Args)]
pub struct CareArgs {
    /// JSON file with the matrices, or `-` for standard input.
    pub file: String,
    /// Output format.
    #[arg(long, value_enum, default_value = "json")]
    pub format: CareFormat,
}

/// Output of `lti care`: its result is a set of matrices, so there is no CSV form.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CareFormat {
    /// One JSON object: mode, P, K or H, residual, residual_frobenius, eig_closed (1/s, as
    /// {"re", "im"}), sign_iterations (of the matrix sign function) and newton_steps
    /// (Newton–Kleinman refinement steps).
    Json,
    /// Matrices and numbers laid out for people.
    Table,
}

pub fn run(c: LtiCmd) -> CliResult {
    let (json, out) = match c {
        LtiCmd::Care(a) => (a.format == CareFormat::Json, care(&a)),
        LtiCmd::Lyap(a) => (a.format == MatrixFormat::Json, lyap::run(&a)),
        LtiCmd::Hinfnorm(a) => (a.format == MatrixFormat::Json, hinfnorm::run(&a)),
        LtiCmd::Balred(a) => (a.format == MatrixFormat::Json, balred::run(&a)),
        LtiCmd::Hinfsyn(a) => (a.format == MatrixFormat::Json, hinfsyn::run(&a)),
    };
    let out = out.inspect_err(|e| {
        if json {
            let kind = if e.exit_code() == 2 { "bad_input" } else { "solve_failed" };
            let _ = crate::render::output::write_stdout(error_json(kind, &e.to_string()).as_bytes());
        }
    })?;
    crate::render::output::write_stdout(out.as_bytes())
}

/// Eigenvalues for JSON as `{"re", "im"}` objects (1/s), as every JSON output writes them
/// (docs/output-conventions.md).
fn pairs(zs: &[nalgebra::Complex<f64>]) -> Vec<Eigenvalue> {
    Eigenvalue::list(zs)
}

/// Eigenvalues for a table, one a line: `re` or `re ± im i`.
fn table_eigenvalues(out: &mut String, zs: &[nalgebra::Complex<f64>]) {
    let fixed = moderate(zs.iter().flat_map(|z| [&z.re, &z.im]));
    for z in zs {
        if z.im == 0.0 {
            let _ = writeln!(out, "    {}", cell(z.re, fixed));
        } else {
            let sign = if z.im < 0.0 { '-' } else { '+' };
            let _ = writeln!(out, "    {} {sign} {}i", cell(z.re, fixed), cell(z.im.abs(), fixed));
        }
    }
}

fn care(a: &CareArgs) -> CliResult<String> {
    let (source, text) = read_input(&a.file)?;
    let pb = CareProblem::from_json(&text).map_err(|e| CliError::bad(format!("{source}: {e}")))?;
    let sol = pb.solve().map_err(|e| lti_error(&source, e))?;
    Ok(match a.format {
        CareFormat::Json => to_json(&pb, &sol),
        CareFormat::Table => to_table(&pb, &sol),
    })
}

/// The input's name and text: a file, or `-` for standard input; at most
/// [`INPUT_CAP`](glidefish::files::input::INPUT_CAP) bytes (16 MiB) of UTF-8.
fn read_input(file: &str) -> CliResult<(String, String)> {
    use glidefish::files::input::{self, InputError, INPUT_CAP};
    let name = if file == "-" { "standard input" } else { file };
    let bytes = if file == "-" { input::read_capped(std::io::stdin().lock(), name, INPUT_CAP) } else { input::read_file(std::path::Path::new(file)) };
    let text = bytes.and_then(|b| input::text(b, name)).map_err(|e| match e {
        InputError::Io { source, .. } => CliError::bad(format!("{name}: {source}")),
        e => CliError::bad(e.to_string()),
    })?;
    Ok((name.to_string(), text))
}

/// Bad matrices (shape, symmetry, definiteness, non-finite) are the user's input: exit 2.
/// No stabilising solution or a failed iteration: exit 1.
fn lti_error(source: &str, e: LtiError) -> CliError {
    if e.is_input_error() {
        CliError::bad(format!("{source}: {e}"))
    } else {
        CliError::failed(format!("{source}: {e}"))
    }
}

/// Rows of a matrix, for JSON.
fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

/// The JSON of `lti care`: one key per line, in a fixed order; the gain is `K` (control) or
/// `H` (filter); eigenvalues as `{"re", "im"}` objects in 1/s.
#[derive(serde::Serialize)]
#[allow(non_snake_case)]
struct CareJson {
    mode: &'static str,
    P: Vec<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    K: Option<Vec<Vec<f64>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    H: Option<Vec<Vec<f64>>>,
    residual: f64,
    residual_frobenius: f64,
    eig_closed: Vec<Eigenvalue>,
    sign_iterations: usize,
    newton_steps: usize,
}

fn to_json(pb: &CareProblem, sol: &CareSolution) -> String {
    let (mode, k, h) = match pb.mode {
        CareMode::Control => ("control", Some(rows(&sol.gain)), None),
        CareMode::Filter => ("filter", None, Some(rows(&sol.gain))),
    };
    let out = CareJson {
        mode,
        P: rows(&sol.p),
        K: k,
        H: h,
        residual: sol.residual.relative,
        residual_frobenius: sol.residual.frobenius,
        eig_closed: pairs(&sol.eig_closed),
        sign_iterations: sol.sign_iterations,
        newton_steps: sol.newton_steps,
    };
    json::to_string(&out, Layout::Pretty) + "\n"
}

/// A matrix with aligned columns: fixed point when all entries are of moderate size,
/// otherwise scientific notation.
fn moderate<'a>(xs: impl IntoIterator<Item = &'a f64>) -> bool {
    xs.into_iter().all(|x| *x == 0.0 || (x.abs() >= 1e-3 && x.abs() < 1e5))
}

fn cell(x: f64, moderate: bool) -> String {
    if moderate {
        format!("{x:.6}")
    } else {
        format!("{x:.6e}")
    }
}

fn table_matrix(out: &mut String, m: &DMatrix<f64>) {
    let fixed = moderate(m.iter());
    let cells: Vec<String> = m.iter().map(|&x| cell(x, fixed)).collect();
    let w = cells.iter().map(String::len).max().unwrap_or(0);
    for i in 0..m.nrows() {
        out.push_str("   ");
        for j in 0..m.ncols() {
            let _ = write!(out, " {:>w$}", cells[j * m.nrows() + i]);
        }
        out.push('\n');
    }
}

fn to_table(pb: &CareProblem, sol: &CareSolution) -> String {
    let mut s = String::new();
    let n = pb.a.nrows();
    match pb.mode {
        CareMode::Control => {
            let cross = if pb.s.is_some() { " with cross term S" } else { "" };
            let _ = writeln!(s, "control form{cross}: A'P + PA − (PB+S)R⁻¹(B'P+S') + Q = 0   (n = {n}, m = {})", pb.b.ncols());
        }
        CareMode::Filter => {
            let _ = writeln!(s, "filter form (6.36): AP + PA' − PC'R⁻¹CP + Q = 0   (n = {n}, p = {})", pb.b.nrows());
        }
    }
    s.push_str("\nP =\n");
    table_matrix(&mut s, &sol.p);
    match pb.mode {
        CareMode::Control => s.push_str("\nK = R⁻¹(B'P+S') =\n"),
        CareMode::Filter => s.push_str("\nH = PC'R⁻¹ =\n"),
    }
    table_matrix(&mut s, &sol.gain);
    let closed = match pb.mode {
        CareMode::Control => "A − BK",
        CareMode::Filter => "A − HC",
    };
    let _ = writeln!(s, "\neigenvalues of {closed}:");
    table_eigenvalues(&mut s, &sol.eig_closed);
    let _ = writeln!(s, "\nrelative residual    {:.3e}", sol.residual.relative);
    let _ = writeln!(s, "residual ‖·‖_F       {:.3e}", sol.residual.frobenius);
    let _ = writeln!(s, "iterations           {} sign-function, {} Newton–Kleinman", sol.sign_iterations, sol.newton_steps);
    s
}
