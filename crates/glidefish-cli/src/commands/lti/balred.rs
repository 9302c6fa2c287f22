//! `glidefish lti balred FILE.json`: balanced truncation of `{"A", "B", "C", "D", "order"}`
//! (D optional) by `glidefish::lti::balanced_truncation`.

use std::fmt::Write;

use glidefish::lti::problem::system::{Field, Schema, SYSTEM_FIELDS};
use glidefish::lti::{balanced_truncation, BalancedTruncation, StateSpace};

use super::{lti_error, read_input, rows, table_matrix, BalredArgs, MatrixFormat};
use crate::error::{CliError, CliResult};
use crate::render::json::{self, Layout};

/// The keys of `lti balred`.
const BALRED: Schema = Schema {
    command: "lti balred",
    fields: &[SYSTEM_FIELDS[0], SYSTEM_FIELDS[1], SYSTEM_FIELDS[2], SYSTEM_FIELDS[3], Field::integer("order")],
};

pub(super) fn run(a: &BalredArgs) -> CliResult<String> {
    let (source, text) = read_input(&a.file)?;
    let fields = BALRED.read(&text).map_err(|e| CliError::bad(format!("{source}: {e}")))?;
    let sys = fields.state_space().map_err(|e| lti_error(&source, e))?;
    let order = fields.integer("order").expect("\"order\" is a required key");
    let bt = balanced_truncation(&sys, order).map_err(|e| lti_error(&source, e))?;
    Ok(match a.format {
        MatrixFormat::Json => to_json(&sys, &bt),
        MatrixFormat::Table => to_table(&sys, &bt),
    })
}

/// The JSON of `lti balred`, one key per line.
#[derive(serde::Serialize)]
#[allow(non_snake_case)]
struct BalredJson {
    states: usize,
    order: usize,
    unstable_states: usize,
    hankel_singular_values: Vec<f64>,
    error_bound: f64,
    A: Vec<Vec<f64>>,
    B: Vec<Vec<f64>>,
    C: Vec<Vec<f64>>,
    D: Vec<Vec<f64>>,
}

fn to_json(sys: &StateSpace, bt: &BalancedTruncation) -> String {
    let r = &bt.reduced;
    let out = BalredJson {
        states: sys.states(),
        order: r.states(),
        unstable_states: bt.unstable_states,
        hankel_singular_values: bt.hankel_singular_values.clone(),
        error_bound: bt.error_bound,
        A: rows(r.a()),
        B: rows(r.b()),
        C: rows(r.c()),
        D: rows(r.d()),
    };
    json::to_string(&out, Layout::Pretty) + "\n"
}

fn to_table(sys: &StateSpace, bt: &BalancedTruncation) -> String {
    let mut s = String::new();
    let r = &bt.reduced;
    let _ = writeln!(s, "balanced truncation: {} states → {} ({} unstable kept whole)", sys.states(), r.states(), bt.unstable_states);
    let what = if bt.unstable_states > 0 { " of the stable part" } else { "" };
    let _ = writeln!(s, "\nHankel singular values{what}:");
    let kept = r.states() - bt.unstable_states;
    for (i, v) in bt.hankel_singular_values.iter().enumerate() {
        let mark = if i < kept { "kept" } else { "discarded" };
        let _ = writeln!(s, "    σ{:<3} {v:.6e}   {mark}", i + 1);
    }
    let _ = writeln!(s, "\nerror bound ‖G − G_r‖∞ ≤ 2Σ discarded σ = {:.6e}", bt.error_bound);
    for (name, m) in [("A", r.a()), ("B", r.b()), ("C", r.c()), ("D", r.d())] {
        let _ = writeln!(s, "\n{name}_r =");
        if m.is_empty() {
            let _ = writeln!(s, "    (empty, {}×{})", m.nrows(), m.ncols());
        } else {
            table_matrix(&mut s, m);
        }
    }
    s
}
