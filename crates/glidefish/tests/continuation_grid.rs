//! Spiral grids completed by arclength continuation (issue 11, item 5): the sweep of the
//! issue, `--m0 5g..40g:1g --rp1 0.1cm..0.9cm:0.1cm --tail 5deg..60deg:2.5deg`, had 207 points
//! that natural continuation could not solve.

use glidefish::continuation::grid::{spiral_grid, GridOptions};
use glidefish::equilibrium::sweep;
use glidefish::equilibrium::NewtonOptions;
use glidefish::vehicle::builtin;

fn range(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let n = ((hi - lo) / step).round() as usize;
    (0..=n).map(|i| lo + step * i as f64).collect()
}

#[test]
fn the_issue_sweep_has_no_failure_and_finds_the_settled_spirals() {
    let v = builtin::load("miniature-glider").unwrap();
    let d = std::f64::consts::PI / 180.0;
    let (m0, rp1, tail) = (range(0.005, 0.040, 0.001), range(0.001, 0.009, 0.001), range(5.0 * d, 60.0 * d, 2.5 * d));
    let newton = NewtonOptions::default();
    let natural = sweep::spiral_grid(&v, &m0, &rp1, &tail, &newton).unwrap();
    let natural_failures = natural.iter().filter(|p| p.outcome.is_err()).count();
    assert_eq!(natural_failures, 207, "natural continuation alone (the issue's count)");
    let g = spiral_grid(&v, &m0, &rp1, &tail, &GridOptions::default()).unwrap();
    assert_eq!(g.len(), 7452);
    let failures: Vec<_> = g.iter().filter(|p| p.outcome.is_err()).map(|p| p.controls).collect();
    assert!(failures.is_empty(), "{failures:?}");
    // where natural continuation succeeded and only one spiral exists, the grid gives the same one
    for (a, b) in natural.iter().zip(&g) {
        if let (Ok(x), Ok(y), 1) = (&a.outcome, &b.outcome, b.spirals) {
            assert!((x.theta_deg - y.theta_deg).abs() < 1e-9 && (x.phi_deg - y.phi_deg).abs() < 1e-9);
        }
    }
    // the issue's settled simulations (600 s from the dissertation's initial state), printed
    // to 0.01° and 0.0001 m/s: the rounding allows 0.005° and 0.00005 m/s
    for (u, theta, phi, speed) in [((15, 3, 45.0), -61.97, -48.47, 0.2203), ((7, 4, 50.0), -75.45, -44.52, 0.1557), ((27, 2, 52.5), -42.93, -38.51, 0.2701)] {
        let p = g
            .iter()
            .find(|p| (p.controls.m0 - u.0 as f64 * 1e-3).abs() < 1e-12 && (p.controls.r_p1 - u.1 as f64 * 1e-3).abs() < 1e-12 && (p.controls.tail - u.2 * d).abs() < 1e-12)
            .unwrap();
        let r = p.outcome.as_ref().unwrap();
        assert!((r.theta_deg - theta).abs() <= 0.005 && (r.phi_deg - phi).abs() <= 0.005 && (r.speed_m_s - speed).abs() <= 0.00005, "{u:?}: {} {} {}", r.theta_deg, r.phi_deg, r.speed_m_s);
        assert!(r.solve.start.starts_with("arclength continuation"), "{}", r.solve.start);
    }
}

#[test]
fn three_spirals_are_counted_between_the_folds() {
    let v = builtin::load("miniature-glider").unwrap();
    let d = std::f64::consts::PI / 180.0;
    let g = spiral_grid(&v, &[0.015], &[0.003], &[30.0 * d, 39.2 * d, 45.0 * d], &GridOptions::default()).unwrap();
    let counts: Vec<(usize, usize)> = g.iter().map(|p| (p.spirals, p.stable_spirals)).collect();
    assert_eq!(counts, [(1, 1), (3, 2), (1, 1)]);
}
