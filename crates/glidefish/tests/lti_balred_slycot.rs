//! slycot as an oracle for balanced truncation: the Hankel singular values of
//! `glidefish::lti::balanced_truncation` against SLICOT's `AB09AD` (stable systems) and
//! `AB09MD` (unstable ones: the stable part's values, unstable modes kept), and the reduced
//! models against `control.balred(sys, r)` (python-control, which calls those routines), on
//! seeded random systems, n = 2…20, some with unstable modes.
//!
//! Skips, with the reason printed, when python3, numpy, `control` or `slycot` is missing
//! (`pip install control slycot`).
//!
//! What is compared, and why these tolerances:
//!
//! 1. Hankel singular values, relative 1e-8, every one of them (down to σ_min/σ₁ ~ 1e-11 on
//!    these systems): both sides compute Cholesky factors of the Gramians directly (Hammarling)
//!    and the SVD of their product, so the small values keep their digits (a factor of a
//!    computed Gramian would keep only √ε of them).
//! 2. Reduced models (unique up to a state transformation, so compared by frequency response
//!    at 7 frequencies): ‖G_r(jω) − G_r^slycot(jω)‖_F ≤ 1e-8·(‖G_r^slycot(jω)‖_F + σ₁)
//!    when σ_r is well separated from σ_{r+1} (ratio > 1.01; otherwise the truncation is
//!    ill-determined and only the a-priori bound is checked for both).
//! 3. Both reduced models meet the bound: max over the frequencies of σ̄(G − G_r) ≤ 2Σ_{i>r}σᵢ.

use glidefish::lti::{balanced_truncation, norms::max_singular_value, parallel, StateSpace};
use common::{from_rows, rows};
use nalgebra::DMatrix;

mod common;

include!("../src/lti/test_systems.rs");

const SCRIPT: &str = r#"
import json, sys
import numpy as np
import control, slycot
from slycot import ab09ad, ab09md

out = {"control": control.__version__, "slycot": slycot.__version__, "hsv": [], "reduced": []}
for s in json.load(sys.stdin):
    a, b, c, d = (np.array(s[k], dtype=float) for k in ("a", "b", "c", "d"))
    n, m, p, r = a.shape[0], b.shape[1], c.shape[0], s["order"]
    if np.any(np.linalg.eigvals(a).real >= 0.0):
        nr, ar, br, cr, ns, hsv = ab09md('C', 'B', 'N', n, m, p, a.copy(), b.copy(), c.copy(), alpha=0.0, nr=r, tol=0.0)
        hsv = hsv[:ns]
    else:
        nr, ar, br, cr, hsv = ab09ad('C', 'B', 'N', n, m, p, a.copy(), b.copy(), c.copy(), nr=r, tol=0.0)
    g = control.ss(a, b, c, d)
    gr = control.balred(g, r, method='truncate')
    out["hsv"].append([float(x) for x in hsv])
    out["reduced"].append({"a": np.atleast_2d(gr.A).tolist(), "b": np.atleast_2d(gr.B).tolist(),
                           "c": np.atleast_2d(gr.C).tolist(), "d": np.atleast_2d(gr.D).tolist()})
json.dump(out, sys.stdout)
"#;



/// The test systems: (system, order). Seed 20261218; every third has 1–2 unstable modes.
fn systems() -> Vec<(StateSpace, usize)> {
    let mut rng = Rng::new(20261218);
    let mut out = Vec::new();
    for (i, &(n, p, m)) in [(2, 1, 1), (3, 1, 2), (4, 2, 1), (5, 2, 2), (6, 1, 1), (7, 3, 2), (8, 2, 2), (9, 2, 3), (10, 1, 2), (12, 3, 3), (14, 2, 2), (16, 3, 2), (18, 2, 2), (20, 3, 3)]
        .iter()
        .enumerate()
    {
        let nu = if i % 3 == 2 { 1 + i % 2 } else { 0 };
        let ns = n - nu;
        let mut a = DMatrix::zeros(n, n);
        a.view_mut((0, 0), (ns, ns)).copy_from(&rng.stable_matrix(ns));
        if nu > 0 {
            a.view_mut((ns, ns), (nu, nu)).copy_from(&(-rng.stable_matrix(nu)));
        }
        let t = rng.matrix(n, n) + DMatrix::identity(n, n) * 3.0;
        let a = &t * a * t.clone().try_inverse().unwrap();
        let sys = StateSpace::new(a, rng.matrix(n, m), rng.matrix(p, n), rng.matrix(p, m) * 0.3).unwrap();
        out.push((sys, nu + ns.div_ceil(2)));
    }
    out
}

const OMEGAS: [f64; 7] = [0.0, 0.05, 0.3, 1.0, 2.5, 8.0, 40.0];

#[test]
fn balanced_truncation_agrees_with_slycot() {
    if let Some(why) = common::python_unavailable("numpy, control, slycot") {
        eprintln!("SKIPPED balanced_truncation_agrees_with_slycot: {why}; install with `pip install control slycot`");
        return;
    }
    let cases = systems();
    let input: Vec<serde_json::Value> = cases
        .iter()
        .map(|(g, r)| serde_json::json!({"a": rows(g.a()), "b": rows(g.b()), "c": rows(g.c()), "d": rows(g.d()), "order": r}))
        .collect();
    let v = common::python_json(SCRIPT, &serde_json::json!(input), "slycot");
    eprintln!("oracle: python-control {} with slycot {}", v["control"].as_str().unwrap(), v["slycot"].as_str().unwrap());

    let (mut worst_hsv, mut worst_tf) = (0.0f64, 0.0f64);
    let mut compared_tf = 0;
    for (i, (g, r)) in cases.iter().enumerate() {
        let n = g.states();
        let bt = balanced_truncation(g, *r).unwrap_or_else(|e| panic!("system {i} (n = {n}): {e}"));
        let theirs: Vec<f64> = v["hsv"][i].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        let ours = &bt.hankel_singular_values;
        assert_eq!(ours.len(), theirs.len(), "system {i}: number of Hankel singular values (stable part)");
        let s1 = theirs[0];
        let mut case_worst = 0.0f64;
        for (k, (a, b)) in ours.iter().zip(&theirs).enumerate() {
            let rel = (a - b).abs() / b;
            assert!(rel <= 1e-8, "system {i} (n = {n}): σ_{} = {a:e} vs slycot {b:e} (relative {rel:e})", k + 1);
            case_worst = case_worst.max(rel);
        }
        worst_hsv = worst_hsv.max(case_worst);
        // the reduced models
        let red = &v["reduced"][i];
        let nr = red["a"].as_array().unwrap().len();
        let (p, m) = (g.outputs(), g.inputs());
        let gr_s = StateSpace::new(from_rows(&red["a"], nr, nr), from_rows(&red["b"], nr, m), from_rows(&red["c"], p, nr), from_rows(&red["d"], p, m)).unwrap();
        assert_eq!(nr, *r, "system {i}: slycot's reduced order");
        let ns_r = r - bt.unstable_states; // position of σ_r in the stable part's list
        let separated = ns_r == 0 || ns_r >= ours.len() || ours[ns_r - 1] > 1.01 * ours[ns_r];
        let neg = |s: &StateSpace| StateSpace::new(s.a().clone(), s.b().clone(), -s.c(), -s.d()).unwrap();
        let mut case_tf = 0.0f64;
        for &w in &OMEGAS {
            let (fo, fs) = (bt.reduced.frequency_response(w), gr_s.frequency_response(w));
            let diff = (&fo - &fs).norm() / (fs.norm() + s1);
            if separated {
                assert!(diff <= 1e-8, "system {i} (n = {n}, r = {r}) at ω = {w}: reduced models differ by {diff:e}");
                case_tf = case_tf.max(diff);
            }
            for (who, gr) in [("ours", &bt.reduced), ("slycot", &gr_s)] {
                let e = max_singular_value(&parallel(g, &neg(gr)).unwrap(), w);
                assert!(e <= bt.error_bound * (1.0 + 1e-8), "system {i}: {who} σ̄(G − G_r) = {e:e} at ω = {w} > bound {:e}", bt.error_bound);
            }
        }
        if separated {
            compared_tf += 1;
        }
        worst_tf = worst_tf.max(case_tf);
        eprintln!(
            "#{i:2} n = {n:2} ({} unstable) r = {r:2}: σ₁ = {s1:.3e}, σ_min = {:.1e}, max relative HSV difference {case_worst:.1e}, reduced models {case_tf:.1e}{}",
            bt.unstable_states,
            theirs.last().unwrap(),
            if separated { "" } else { " (σ_r ≈ σ_r+1: not compared)" }
        );
    }
    eprintln!(
        "over {} systems: worst relative HSV difference {worst_hsv:.2e}; reduced models compared on {compared_tf}, worst {worst_tf:.2e}",
        cases.len()
    );
}
