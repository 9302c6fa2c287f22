//! SLICOT's SB10AD through slycot — the routine python-control's `hinfsyn` calls — as an
//! oracle for `lti::hinfsyn`, on seeded random generalised plants (n = 2…20, D₁₁ ≠ 0,
//! D₂₂ ≠ 0).
//!
//! python-control's `hinfsyn` calls `sb10ad(..., gamma=1e100)` (job 3: bisection, then
//! scanning), which takes seconds to a minute per plant on these plants (the long search
//! range and the scanning phase, not the plant size, is what costs; the speed comparison
//! with python-control as shipped is `bench/hinfsyn_vs_python.py`). Here SB10AD runs its
//! bisection (job 1) from 1000× our γ: a wide upper bound below which it finds its own
//! optimum (the same γ as job 3 from 1e100 to ~1e-9 relative on the plants tried).
//!
//! On every plant both must find a controller, and:
//! 1. γ agrees: |γ_ours − γ_slycot| ≤ 1e-2·γ_slycot (the issue's bar);
//! 2. our closed loop F_l(P, K) is stable and ‖F_l(P, K)‖∞ ≤ γ_ours(1 + 1e-2), the norm
//!    computed by python-control's `norm(·, 'inf')` (SLICOT AB13DD) on our closed loop, so
//!    that the bound does not rest on our own norm code.
//!
//! Skips, with the reason printed, when python3, numpy, control or slycot is missing
//! (`.ci/run` installs `control` and `slycot`).

use glidefish::lti::{hinfsyn, HinfOptions, StateSpace};
use common::rows;

mod common;

const SCRIPT: &str = r#"
import json, sys, time
import numpy as np
import control, slycot

out = {"control": control.__version__, "slycot": slycot.__version__, "gamma": [], "norm_ours": [], "seconds": []}
for p in json.load(sys.stdin):
    P = control.ss(*(np.array(p[k], dtype=float) for k in ("A", "B", "C", "D")))
    t = time.perf_counter()
    n, m, np_ = P.A.shape[0], P.B.shape[1], P.C.shape[0]
    gam = slycot.sb10ad(n, m, np_, p["ncon"], p["nmeas"], 1000.0 * p["gamma_ours"], P.A, P.B, P.C, P.D, job=1)[0]
    out["seconds"].append(time.perf_counter() - t)
    out["gamma"].append(float(gam))
    cl = control.ss(*(np.array(p["cl"][k], dtype=float) for k in ("A", "B", "C", "D")))
    out["norm_ours"].append(float(control.norm(cl, p="inf")))
json.dump(out, sys.stdout)
"#;

#[path = "support/hinf_plants.rs"]
mod hinf_plants;
use hinf_plants::{random_plant, Rng};


fn system(g: &StateSpace) -> serde_json::Value {
    serde_json::json!({"A": rows(g.a()), "B": rows(g.b()), "C": rows(g.c()), "D": rows(g.d())})
}

#[test]
fn hinfsyn_agrees_with_python_control_slycot() {
    if let Some(why) = common::python_unavailable("numpy, control, slycot") {
        eprintln!("SKIPPED hinfsyn_agrees_with_python_control_slycot: {why}; install with `pip install control slycot`");
        return;
    }
    let mut rng = Rng(0x5eed_0f_4a11_b0a7);
    let shapes = [(2, 1, 1, 1, 1), (3, 2, 1, 2, 1), (4, 2, 2, 2, 2), (5, 3, 1, 2, 2), (6, 2, 2, 3, 1), (8, 3, 2, 3, 2), (10, 2, 1, 2, 1), (12, 3, 2, 3, 2), (16, 2, 2, 2, 2), (20, 3, 2, 3, 2)];
    let mut plants = Vec::new();
    for &(n, m1, m2, p1, p2) in shapes.iter().chain(shapes[..2].iter()) {
        plants.push((random_plant(&mut rng, n, m1, m2, p1, p2), p2, m2));
    }
    let ours: Vec<_> = plants
        .iter()
        .enumerate()
        .map(|(i, (p, nmeas, ncon))| {
            hinfsyn(p, *nmeas, *ncon, &HinfOptions::default()).unwrap_or_else(|e| panic!("plant {i} (n = {}): {e}", p.states()))
        })
        .collect();
    let input: Vec<serde_json::Value> = plants
        .iter()
        .zip(&ours)
        .map(|((p, nmeas, ncon), s)| {
            let mut v = system(p);
            v["nmeas"] = serde_json::json!(nmeas);
            v["ncon"] = serde_json::json!(ncon);
            v["cl"] = system(&s.closed_loop);
            v["gamma_ours"] = serde_json::json!(s.gamma.max(1e-6));
            v
        })
        .collect();
    let v = common::python_json(SCRIPT, &serde_json::json!(input), "python-control");
    eprintln!("oracle: python-control {} (slycot {})", v["control"].as_str().unwrap(), v["slycot"].as_str().unwrap());
    let (mut worst_gamma, mut worst_norm) = (0.0f64, 0.0f64);
    for (i, ((p, _, _), s)) in plants.iter().zip(&ours).enumerate() {
        let g_py = v["gamma"][i].as_f64().unwrap();
        let norm = v["norm_ours"][i].as_f64().unwrap();
        let rel = (s.gamma - g_py).abs() / g_py;
        eprintln!(
            "plant {i:2} (n = {:2}): γ ours {:.6e}, slycot {g_py:.6e} (rel {rel:.1e}); ‖T_zw‖∞ ours (AB13DD) {norm:.6e} = γ·{:.6}; {} iterations",
            p.states(),
            s.gamma,
            norm / s.gamma,
            s.iterations
        );
        assert!(rel <= 1e-2, "plant {i}: γ = {} vs slycot's {g_py}", s.gamma);
        assert!(s.closed_loop.is_stable().unwrap(), "plant {i}: closed loop unstable");
        assert!(norm <= s.gamma * (1.0 + 1e-2), "plant {i}: ‖T_zw‖∞ = {norm} above γ(1 + 1e-2), γ = {}", s.gamma);
        worst_gamma = worst_gamma.max(rel);
        worst_norm = worst_norm.max(norm / s.gamma - 1.0);
    }
    eprintln!("worst |γ − γ_slycot|/γ_slycot = {worst_gamma:.2e}; worst ‖T_zw‖∞/γ − 1 = {worst_norm:.2e} over {} plants", plants.len());
}
