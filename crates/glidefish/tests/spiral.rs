//! Steady spirals against the dissertation's Table 5.2 and the Fig. 5.1 caption
//! (issue: equilibria and local stability).
//!
//! Tolerances (issue 3): θ and φ within 0.15°, ω3 within 0.002 rad/s, V within 0.002 m/s,
//! α within 0.03°, β within 0.05° — a few times the table's printed rounding (3 significant
//! digits), leaving room for m_w·r_w3 = 0.0060 kg·m being itself a rounded fit. The
//! dissertation-variant V_vertical and R (computed without v2, see PARAMETERS.md) within
//! 0.005 m/s and 0.01 m, except the row (25 g, 0.7 cm, 45°) whose printed V_vertical/R are
//! inconsistent with its own states (a typo in the table).

use glidefish::dynamics::{Controls, Model};
use glidefish::equilibrium::{spiral, NewtonOptions, Start};
use glidefish::vehicle::builtin;

const DEG: f64 = std::f64::consts::PI / 180.0;

fn model() -> Model {
    Model::new(&builtin::load("miniature-glider").unwrap())
}

/// Table 5.2 (built into the library), one vector per row in the file's column order.
fn table() -> Vec<Vec<f64>> {
    glidefish::reference::table_5_2()
        .unwrap()
        .into_iter()
        .map(|r| {
            vec![r.m0_g, r.r_p1_cm, r.delta_deg, r.theta_deg, r.phi_deg, r.w3_rad_s, r.v_m_s, r.alpha_deg, r.beta_deg, r.v_vertical_m_s, r.r_m]
        })
        .collect()
}

fn check_row(m0_g: f64, rp1_cm: f64, delta_deg: f64) {
    let row = table()
        .into_iter()
        .find(|r| r[0] == m0_g && r[1] == rp1_cm && r[2] == delta_deg)
        .expect("row in Table 5.2");
    let m = model();
    let u = Controls::new(m0_g * 1e-3, rp1_cm * 1e-2, delta_deg * DEG);
    let s = spiral::solve(&m, u, None, &NewtonOptions::default()).unwrap_or_else(|e| panic!("row {row:?}: {e}"));
    let got = [s.theta / DEG, s.phi / DEG, s.w3, s.speed, s.alpha / DEG, s.beta / DEG];
    let tol = [0.15, 0.15, 0.002, 0.002, 0.03, 0.05];
    let names = ["theta_deg", "phi_deg", "w3_rad_s", "V_m_s", "alpha_deg", "beta_deg"];
    for i in 0..6 {
        assert!(
            (got[i] - row[3 + i]).abs() <= tol[i],
            "row {row:?} ({}): {} = {} vs table {} (tol {})",
            s.start,
            names[i],
            got[i],
            row[3 + i],
            tol[i]
        );
    }
    let typo = m0_g == 25.0 && rp1_cm == 0.7 && delta_deg == 45.0;
    if !typo {
        assert!((s.vertical_speed_dissertation - row[9]).abs() <= 0.005, "V_vertical {} vs {}", s.vertical_speed_dissertation, row[9]);
        assert!((s.radius_dissertation - row[10]).abs() <= 0.01, "R {} vs {}", s.radius_dissertation, row[10]);
    }
    // residual, diagnostics and stability
    assert!(s.newton.residual_norm <= 1e-11 && s.newton.jacobian_condition.is_finite());
    let st = s.stability(&m).unwrap();
    assert!(st.stable, "row {row:?}: not locally stable: {:?}", st.eigenvalues);
    // the physically correct vertical speed is smaller and the radius larger (PARAMETERS.md)
    assert!(s.vertical_speed < s.vertical_speed_dissertation && s.radius > s.radius_dissertation);
}

macro_rules! rows {
    ($($name:ident: $m0:expr, $rp:expr, $d:expr;)*) => {$(
        #[test]
        fn $name() { check_row($m0, $rp, $d); }
    )*};
}

rows! {
    row_25g_03cm_45deg: 25.0, 0.3, 45.0;
    row_25g_04cm_45deg: 25.0, 0.4, 45.0;
    row_25g_05cm_45deg: 25.0, 0.5, 45.0;
    row_25g_06cm_45deg: 25.0, 0.6, 45.0;
    row_25g_07cm_45deg_states_only: 25.0, 0.7, 45.0;
    row_10g_05cm_45deg: 10.0, 0.5, 45.0;
    row_15g_05cm_45deg: 15.0, 0.5, 45.0;
    row_20g_05cm_45deg: 20.0, 0.5, 45.0;
    row_30g_05cm_45deg: 30.0, 0.5, 45.0;
    row_35g_05cm_45deg: 35.0, 0.5, 45.0;
    row_40g_05cm_45deg: 40.0, 0.5, 45.0;
    row_25g_05cm_30deg: 25.0, 0.5, 30.0;
    row_25g_05cm_35deg: 25.0, 0.5, 35.0;
    row_25g_05cm_40deg: 25.0, 0.5, 40.0;
    row_25g_05cm_50deg: 25.0, 0.5, 50.0;
    row_25g_05cm_55deg: 25.0, 0.5, 55.0;
    row_25g_05cm_60deg: 25.0, 0.5, 60.0;
}

#[test]
fn every_table_row_is_tested() {
    assert_eq!(table().len(), 17, "Table 5.2 has 17 rows; add a test for any new one");
}

/// Fig. 5.1 caption: θ = −42.1281°, φ = −34.2830°, ω3 = 0.4229, V = 0.2809, α = −0.9014°,
/// β = 4.2414° at (30 g, 0.5 cm, 45°); within 0.01° and 0.0005 (the caption's 4 decimals,
/// plus the rounding of m_w·r_w3 = 0.0060 kg·m).
#[test]
fn fig_5_1_caption_equilibrium() {
    let m = model();
    let s = spiral::solve(&m, Controls::new(0.030, 0.005, 45.0 * DEG), None, &NewtonOptions::default()).unwrap();
    assert_eq!(s.start, Start::DefaultGuess);
    let close = |a: f64, b: f64, t: f64| (a - b).abs() <= t;
    assert!(close(s.theta / DEG, -42.1281, 0.01), "theta {}", s.theta / DEG);
    assert!(close(s.phi / DEG, -34.2830, 0.01), "phi {}", s.phi / DEG);
    assert!(close(s.w3, 0.4229, 0.0005), "w3 {}", s.w3);
    assert!(close(s.speed, 0.2809, 0.0005), "V {}", s.speed);
    assert!(close(s.alpha / DEG, -0.9014, 0.01), "alpha {}", s.alpha / DEG);
    assert!(close(s.beta / DEG, 4.2414, 0.01), "beta {}", s.beta / DEG);
}

/// controls → spiral → (κ, τ, V) → controls, within 1e-8 relative, for every row.
#[test]
fn inverse_spiral_round_trip_every_row() {
    let m = model();
    let o = NewtonOptions::default();
    for row in table() {
        let u = Controls::new(row[0] * 1e-3, row[1] * 1e-2, row[2] * DEG);
        let s = spiral::solve(&m, u, None, &o).unwrap();
        let inv = spiral::solve_inverse(&m, s.curvature, s.torsion, s.speed, s.w3.signum(), None, &o)
            .unwrap_or_else(|e| panic!("row {row:?}: {e}"));
        let back = inv.spiral.controls;
        for (a, b, n) in [(back.m0, u.m0, "m0"), (back.r_p1, u.r_p1, "r_p1"), (back.tail, u.tail, "tail")] {
            assert!(((a - b) / b).abs() < 1e-8, "row {row:?}: {n} {a} vs {b}");
        }
        let (x, y) = (inv.spiral.state(), s.state());
        for i in 0..6 {
            assert!((x[i] - y[i]).abs() <= 1e-8 * y[i].abs().max(1e-3), "row {row:?}: state {i}");
        }
    }
}

/// The default trust region falls back to the line search from the same start when the
/// dogleg fails: at (5 g, 0.45 cm, 59.75°) every start fails with the dogleg alone (one of the
/// 410 points of an 89,318-point sweep where only the line search converges), and the default
/// solve converges to a true root.
#[test]
fn the_trust_region_falls_back_to_the_line_search() {
    let m = model();
    let u = Controls::new(0.005, 0.0045, 59.75 * DEG);
    let bare = NewtonOptions { line_search_fallback: false, ..NewtonOptions::default() };
    assert!(spiral::solve(&m, u, None, &bare).is_err());
    let s = spiral::solve(&m, u, None, &NewtonOptions::default()).unwrap();
    assert!(s.newton.fell_back_to_line_search);
    assert!(s.newton.residual_norm <= 1e-11, "{}", s.newton.residual_norm);
}
