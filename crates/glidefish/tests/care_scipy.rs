//! scipy as an oracle for the Riccati solver: `scipy.linalg.solve_continuous_are` on the same
//! 28 random systems (n = 1…20) the unit tests use (`src/lti/test_systems.rs`), control form
//! without and with a cross term S, and the filter form (6.36) through the transposition
//! (A, C) → (Aᵀ, Cᵀ) that scipy needs.
//!
//! Skips, with the reason printed, when python3, numpy or scipy is missing.
//!
//! What is compared, and why these tolerances. Two solvers with small residuals may differ
//! by as much as the equation's conditioning allows (some of these systems have ‖P‖ ~ 1e11
//! and a closed-loop Lyapunov operator with sep ~ 1e-10), so one fixed number for
//! ‖P_ours − P_scipy‖ would be either loose on the well-conditioned problems or fail on the
//! ill-conditioned ones for scipy's sake. So the script also estimates the forward error of
//! each answer X (scipy's and ours) with scipy's own tools: the Newton correction D(X),
//! (A − BK)ᵀD + D(A − BK) = −Res(X) (solve_continuous_lyapunov), P* ≈ X + D(X) to first
//! order. The test requires, on every system:
//!
//! 1. our relative residual < 1e-10 (the issue's bar; evaluated here, not by the library);
//! 2. ‖P_ours − P_scipy‖_F ≤ 2(‖D(P_ours)‖_F + ‖D(P_scipy)‖_F) + 1e-12‖P_scipy‖_F: the
//!    difference is what the two first-order error estimates allow (triangle inequality;
//!    the factor 2 covers the second-order term and the rounding of the Lyapunov solves, the
//!    1e-12 term the rounding floor where D is itself noise);
//!
//! and 3. on every system on which scipy also meets the issue's bar (its relative residual
//! < 1e-10; at least 20 of the 28 must), plain agreement ‖P_ours − P_scipy‖_F/‖P_scipy‖_F
//! < 1e-8.

use glidefish::lti::{care, care_filter};
use common::{from_rows, rows};
use nalgebra::DMatrix;

mod common;

include!("../src/lti/test_systems.rs");

const SCRIPT: &str = r#"
import json, sys
import numpy as np
import scipy
from scipy.linalg import solve_continuous_are, solve_continuous_lyapunov

def correction(a, b, q, r, s, x):
    """Newton correction D: (A - BK)'D + D(A - BK) = -Res(X), K = R^-1 (B'X + S')."""
    l = x @ b + (0.0 if s is None else s)
    k = np.linalg.solve(r, l.T)
    res = a.T @ x + x @ a - l @ k + q
    d = solve_continuous_lyapunov((a - b @ k).T, -res)
    return (d + d.T) / 2

out = {"scipy": scipy.__version__, "numpy": np.__version__, "P": [], "D_scipy": [], "D_ours": []}
for p in json.load(sys.stdin):
    a, b, q, r = (np.array(p[k], dtype=float) for k in ("a", "b", "q", "r"))
    s = None if p["s"] is None else np.array(p["s"], dtype=float)
    if p["form"] == "filter":
        a, b = a.T, b.T  # AP + PA' - PC'R^-1CP + Q = 0 is the control form of (A', C')
    x = solve_continuous_are(a, b, q, r, s=s)
    out["P"].append(x.tolist())
    out["D_scipy"].append(correction(a, b, q, r, s, x).tolist())
    out["D_ours"].append(correction(a, b, q, r, s, np.array(p["p_ours"], dtype=float)).tolist())
json.dump(out, sys.stdout)
"#;



/// Residual (Frobenius) and the scale of its terms, evaluated directly from the equation.
/// Control form: AᵀP + PA − (PB+S)R⁻¹(BᵀP+Sᵀ) + Q; filter form: AP + PAᵀ − PCᵀR⁻¹CP + Q.
fn residual(pb: &Problem, p: &DMatrix<f64>) -> (DMatrix<f64>, f64) {
    let rinv = pb.r.clone().try_inverse().unwrap();
    let (t1, t2, quad) = match pb.form {
        Form::Control => {
            let mut l = p * &pb.b;
            if let Some(s) = &pb.s {
                l += s;
            }
            (pb.a.transpose() * p, p * &pb.a, &l * &rinv * l.transpose())
        }
        Form::Filter => (&pb.a * p, p * pb.a.transpose(), p * pb.b.transpose() * &rinv * &pb.b * p),
    };
    let res = &t1 + &t2 - &quad + &pb.q;
    let scale = t1.norm() + t2.norm() + quad.norm() + pb.q.norm();
    (res, scale)
}

#[test]
fn care_agrees_with_scipy_solve_continuous_are() {
    if let Some(why) = common::python_unavailable("numpy, scipy.linalg") {
        eprintln!("SKIPPED care_agrees_with_scipy_solve_continuous_are: {why}; install with `pip install numpy scipy`");
        return;
    }
    let problems = care_problems();
    assert!(problems.len() >= 20 && problems.iter().any(|p| p.a.nrows() == 20));
    let ours: Vec<DMatrix<f64>> = problems
        .iter()
        .enumerate()
        .map(|(i, pb)| {
            match pb.form {
                Form::Control => care(&pb.a, &pb.b, &pb.q, &pb.r, pb.s.as_ref()),
                Form::Filter => care_filter(&pb.a, &pb.b, &pb.q, &pb.r),
            }
            .unwrap_or_else(|e| panic!("problem {i} (n = {}): {e}", pb.a.nrows()))
            .p
        })
        .collect();
    let input: Vec<serde_json::Value> = problems
        .iter()
        .zip(&ours)
        .map(|(p, po)| {
            serde_json::json!({
                "form": if p.form == Form::Filter { "filter" } else { "control" },
                "a": rows(&p.a), "b": rows(&p.b), "q": rows(&p.q), "r": rows(&p.r),
                "s": p.s.as_ref().map(rows), "p_ours": rows(po),
            })
        })
        .collect();
    let v = common::python_json(SCRIPT, &serde_json::json!(input), "scipy");
    eprintln!("oracle: scipy {} (numpy {})", v["scipy"].as_str().unwrap(), v["numpy"].as_str().unwrap());
    assert_eq!(v["P"].as_array().unwrap().len(), problems.len());

    let (mut worst_rel, mut worst_rel_both, mut worst_res, mut worst_res_scipy) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let (mut worst_d_ours, mut worst_d_scipy) = (0.0f64, 0.0f64);
    let mut both_accurate = 0;
    for (i, (pb, po)) in problems.iter().zip(&ours).enumerate() {
        let n = pb.a.nrows();
        let ps = from_rows(&v["P"][i], n, n);
        let d_s = from_rows(&v["D_scipy"][i], n, n).norm();
        let d_o = from_rows(&v["D_ours"][i], n, n).norm();
        let kind = match (pb.form, pb.s.is_some()) {
            (Form::Filter, _) => "filter",
            (Form::Control, true) => "control+S",
            (Form::Control, false) => "control",
        };
        let pn = ps.norm();
        let diff = (po - &ps).norm();
        let rel = diff / pn;
        let (res_o, sc_o) = residual(pb, po);
        let (res_s, sc_s) = residual(pb, &ps);
        let (rel_res_o, rel_res_s) = (res_o.norm() / sc_o, res_s.norm() / sc_s);
        eprintln!(
            "#{i:2} n={n:2} {kind:9} ‖P‖ = {pn:.1e}  ‖P−P_scipy‖/‖P‖ = {rel:.2e}  error estimates ‖D‖/‖P‖: ours {:.1e} scipy {:.1e}  rel. residual: ours {rel_res_o:.1e} scipy {rel_res_s:.1e}",
            d_o / pn,
            d_s / pn,
        );
        assert!(rel_res_o < 1e-10, "problem {i} (n = {n}, {kind}): relative residual {rel_res_o:e}");
        assert!(
            diff <= 2.0 * (d_o + d_s) + 1e-12 * pn,
            "problem {i} (n = {n}, {kind}): ‖P − P_scipy‖ = {diff:e} exceeds what the error estimates allow ({d_o:e} + {d_s:e})"
        );
        if rel_res_s < 1e-10 {
            both_accurate += 1;
            assert!(rel < 1e-8, "problem {i} (n = {n}, {kind}): relative difference to scipy {rel:e}");
            worst_rel_both = worst_rel_both.max(rel);
        }
        worst_rel = worst_rel.max(rel);
        worst_res = worst_res.max(rel_res_o);
        worst_res_scipy = worst_res_scipy.max(rel_res_s);
        worst_d_ours = worst_d_ours.max(d_o / pn);
        worst_d_scipy = worst_d_scipy.max(d_s / pn);
    }
    assert!(both_accurate >= 20, "scipy reaches a relative residual < 1e-10 on only {both_accurate} systems");
    eprintln!(
        "over {} systems (n ≤ 20): max relative residual ours {worst_res:.3e}, scipy {worst_res_scipy:.3e}; \
         max ‖P − P_scipy‖_F/‖P_scipy‖_F {worst_rel:.3e} over all, {worst_rel_both:.3e} over the {both_accurate} where scipy's residual is < 1e-10; \
         max forward-error estimate ‖D‖/‖P‖ ours {worst_d_ours:.1e}, scipy {worst_d_scipy:.1e}",
        problems.len()
    );
}
