//! `glidefish lti hinfsyn FILE.json`: H∞ output-feedback synthesis of a generalised plant
//! `{"A", "B", "C", "D", "nmeas", "ncon"}` (D optional) by `glidefish::lti::hinfsyn`.

use std::fmt::Write;

use glidefish::lti::hinfsyn::hinfsyn_at;
use glidefish::lti::problem::system::{Field, Schema, SYSTEM_FIELDS};
use glidefish::lti::{hinfsyn, HinfOptions, HinfSynthesis, StateSpace};

use super::{lti_error, read_input, table_eigenvalues, table_matrix, HinfsynArgs, MatrixFormat};
use crate::error::{CliError, CliResult};
use crate::render::json::{self, Layout};

/// The keys of `lti hinfsyn`.
const HINFSYN: Schema = Schema {
    command: "lti hinfsyn",
    fields: &[SYSTEM_FIELDS[0], SYSTEM_FIELDS[1], SYSTEM_FIELDS[2], SYSTEM_FIELDS[3], Field::integer("nmeas"), Field::integer("ncon")],
};

/// A positive, finite option value, or exit 2 naming the flag.
fn positive(flag: &str, v: f64, allow_zero: bool) -> CliResult<f64> {
    if v.is_finite() && (v > 0.0 || (allow_zero && v == 0.0)) {
        Ok(v)
    } else {
        let what = if allow_zero { "zero or positive" } else { "positive" };
        Err(CliError::bad(format!("{flag} {v}: must be {what} and finite")))
    }
}

pub(super) fn run(a: &HinfsynArgs) -> CliResult<String> {
    let options = HinfOptions {
        tolerance: positive("--tolerance", a.tolerance, false)?,
        backoff: positive("--backoff", a.backoff, true)?,
        ..HinfOptions::default()
    };
    let gamma = a.gamma.map(|g| positive("--gamma", g, false)).transpose()?;
    let (source, text) = read_input(&a.file)?;
    let fields = HINFSYN.read(&text).map_err(|e| CliError::bad(format!("{source}: {e}")))?;
    let plant = fields.state_space().map_err(|e| lti_error(&source, e))?;
    let n_meas = fields.integer("nmeas").expect("\"nmeas\" is a required key");
    let n_con = fields.integer("ncon").expect("\"ncon\" is a required key");
    let syn = match gamma {
        Some(g) => hinfsyn_at(&plant, n_meas, n_con, g, &options),
        None => hinfsyn(&plant, n_meas, n_con, &options),
    }
    .map_err(|e| lti_error(&source, e))?;
    Ok(match a.format {
        MatrixFormat::Json => json::to_string(&syn, Layout::Pretty) + "\n",
        MatrixFormat::Table => to_table(&plant, n_meas, n_con, &syn),
    })
}

fn to_table(plant: &StateSpace, n_meas: usize, n_con: usize, syn: &HinfSynthesis) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "generalised plant: {} states, {} inputs ({} exogenous, {n_con} controls), {} outputs ({} performance, {n_meas} measured)",
        plant.states(),
        plant.inputs(),
        plant.inputs() - n_con,
        plant.outputs(),
        plant.outputs() - n_meas
    );
    let b = &syn.bracket;
    let _ = writeln!(s, "\nγ                    {:.10e}", syn.gamma);
    let _ = writeln!(s, "bracket              [{:.10e}, {:.10e}]  (feedthrough bound {:.6e})", b.lower, b.upper, b.feedthrough_bound);
    let _ = writeln!(s, "γ values tested      {}", syn.iterations);
    match syn.closed_loop_norm {
        Some(v) => {
            let _ = writeln!(s, "‖T_zw‖∞ closed loop  {v:.10e}");
        }
        None => {
            let _ = writeln!(s, "‖T_zw‖∞ closed loop  not computed");
        }
    }
    let _ = writeln!(s, "ρ(X∞Y∞)              {:.6e} (< γ² = {:.6e})", syn.spectral_radius, syn.gamma * syn.gamma);
    let _ = writeln!(s, "\nγ-iteration:");
    for (i, st) in syn.steps.iter().enumerate() {
        let verdict = if st.feasible { "feasible".to_string() } else { format!("infeasible ({})", st.failed_condition.unwrap_or("?")) };
        let _ = writeln!(s, "    {:>3}  γ = {:.10e}  {verdict}", i + 1, st.gamma);
    }
    let k = &syn.controller;
    let _ = writeln!(s, "\ncontroller u = K y: {} states, {} inputs, {} outputs", k.states(), k.inputs(), k.outputs());
    for (name, m) in [("A_K", k.a()), ("B_K", k.b()), ("C_K", k.c()), ("D_K", k.d())] {
        let _ = writeln!(s, "\n{name} =");
        if m.is_empty() {
            let _ = writeln!(s, "    (empty, {}×{})", m.nrows(), m.ncols());
        } else {
            table_matrix(&mut s, m);
        }
    }
    s.push_str("\nclosed-loop poles:\n");
    table_eigenvalues(&mut s, &syn.closed_loop_poles);
    s
}
