//! The two-parameter picture (issue 11, item 7): the miniature glider's fold and Hopf curves
//! in (m0, δ) at r_p1 = 0.3 cm pass through the folds and the Hopf point of the one-parameter
//! branch at 15 g; on them the steady-state Jacobian is singular and the critical pair is on
//! the imaginary axis (checked with nalgebra's own eigenvalues); the region map counts the
//! coexisting spirals, and its classes change only across the curves.

use glidefish::continuation::two_parameter::{self as tp, Bounds, Codim2Kind, CurveEnd, CurveKind, Plane, RegionClass, RegionRequest, Seed};
use glidefish::continuation::{self, Branch, BranchRequest, ContinuationOptions, Direction, Parameter, SpecialKind};
use glidefish::dynamics::{Controls, Model};
use glidefish::equilibrium::newton::residual_and_jacobian;
use glidefish::equilibrium::spiral::{self, SpiralEquations};
use glidefish::equilibrium::NewtonOptions;
use glidefish::stability;
use glidefish::vehicle::{builtin, Control};
use nalgebra::{Complex, DMatrix};

const D: f64 = std::f64::consts::PI / 180.0;
const RP1: f64 = 0.003;
const PLANE: Plane = Plane { first: Control::M0, second: Control::Tail };

fn model() -> Model {
    Model::new(&builtin::load("miniature-glider").unwrap())
}

fn tail_branch(m: &Model, m0: f64) -> Branch {
    let u = Controls::new(m0, RP1, 5.0 * D);
    continuation::spiral_branch(m, &BranchRequest { controls: u, parameter: Parameter::Control(Control::Tail), range: (5.0 * D, 60.0 * D), direction: Direction::Increasing }, None, &ContinuationOptions::default(), &NewtonOptions::default()).unwrap()
}

fn seeds(b: &Branch, m0: f64, kind: SpecialKind) -> Vec<Seed> {
    let k = if kind == SpecialKind::Fold { CurveKind::Fold } else { CurveKind::Hopf };
    b.special.iter().filter(|q| q.kind == kind).map(|q| Seed { kind: k, first: m0, second: q.parameter, x: q.x.clone().try_into().unwrap() }).collect()
}

fn eigenvalues(a: DMatrix<f64>) -> Vec<Complex<f64>> {
    a.complex_eigenvalues().iter().copied().collect()
}

fn fixed() -> Controls {
    Controls::new(0.015, RP1, 30.0 * D)
}

/// Seeded at the upper fold of the 16 g branch and bounded below by m0 = 15 g, the fold
/// curve runs down to 15 g one way and round the cusp back to 15 g the other: its two ends
/// are the two folds of the 15 g branch.
#[test]
fn the_fold_curve_passes_through_both_folds_at_15g() {
    let m = model();
    let at15 = tail_branch(&m, 0.015);
    let folds15: Vec<f64> = at15.special.iter().filter(|q| q.kind == SpecialKind::Fold).map(|q| q.parameter).collect();
    assert_eq!(folds15.len(), 2);
    let s = &seeds(&tail_branch(&m, 0.016), 0.016, SpecialKind::Fold)[0];
    let bounds = Bounds { first: (0.015, 0.040), second: (5.0 * D, 60.0 * D) };
    let c = tp::fold_curve(&m, &fixed(), PLANE, s, &bounds, &ContinuationOptions::default()).unwrap();
    let (a, b) = (c.points.first().unwrap(), c.points.last().unwrap());
    assert!(matches!(c.start_end, CurveEnd::FirstBound { .. }) && matches!(c.end, CurveEnd::FirstBound { .. }), "{:?} {:?}", c.start_end, c.end);
    assert!((a.first - 0.015).abs() < 1e-12 && (b.first - 0.015).abs() < 1e-12, "{} {}", a.first, b.first);
    let mut ends = [a.second, b.second];
    ends.sort_by(|x, y| y.total_cmp(x));
    for (e, f) in ends.iter().zip(&folds15) {
        assert!((e - f).abs() < 1e-6, "curve end {}° vs fold {}° (difference {:e} rad)", e / D, f / D, e - f);
    }
    assert!((ends[0] / D - 39.3515).abs() < 1e-4 && (ends[1] / D - 39.0792).abs() < 1e-4, "{ends:?}");
    // on the way: exactly one cusp, where the curve turns in m0 (its largest m0)
    let cusps: Vec<_> = c.codim2.iter().filter(|q| q.kind == Codim2Kind::Cusp).collect();
    assert_eq!(cusps.len(), 1, "{:?}", c.codim2);
    let top = c.points.iter().map(|p| p.first).fold(f64::NEG_INFINITY, f64::max);
    assert!(cusps[0].first >= top - 1e-6 && (cusps[0].first - 0.016707).abs() < 1e-5, "cusp at {} g, curve top {} g", cusps[0].first * 1e3, top * 1e3);
}

/// Every point of the fold curve is a steady spiral whose 6×6 steady-state Jacobian is
/// singular (nalgebra's eigenvalues of the Jacobian by the equilibrium solver's own code).
#[test]
fn on_the_fold_curve_the_steady_state_jacobian_is_singular() {
    let m = model();
    let s = &seeds(&tail_branch(&m, 0.010), 0.010, SpecialKind::Fold)[0];
    let bounds = Bounds { first: (0.005, 0.040), second: (5.0 * D, 60.0 * D) };
    let c = tp::fold_curve(&m, &fixed(), PLANE, s, &bounds, &ContinuationOptions::default()).unwrap();
    assert!(c.points.len() > 20);
    for p in c.points.iter().step_by(5) {
        let eqs = SpiralEquations { model: &m, controls: Controls::new(p.first, RP1, p.second) };
        let (f, j) = residual_and_jacobian(&eqs, &p.x);
        assert!(f.iter().all(|v| v.abs() < 1e-10), "residual {f:?}");
        let ev = eigenvalues(DMatrix::from_fn(6, 6, |r, c| j[(r, c)]));
        let small = ev.iter().map(|z| z.norm()).fold(f64::INFINITY, f64::min);
        let large = ev.iter().map(|z| z.norm()).fold(0.0, f64::max);
        assert!(small / large < 1e-8, "m0 {} g, tail {}°: |λ|min/|λ|max = {:e}", p.first * 1e3, p.second / D, small / large);
    }
}

/// Seeded at the Hopf point of the 20 g branch and bounded below by 15 g, the Hopf curve
/// ends at 15 g on the Hopf point of the 15 g branch; on it a complex pair of the 8-state
/// linearisation has zero real part and the curve's ω as its imaginary part.
#[test]
fn the_hopf_curve_passes_through_the_hopf_point_at_15g_and_stays_on_the_axis() {
    let m = model();
    let h15 = tail_branch(&m, 0.015).special.iter().find(|q| q.kind == SpecialKind::Hopf).unwrap().parameter;
    let s = &seeds(&tail_branch(&m, 0.020), 0.020, SpecialKind::Hopf)[0];
    let bounds = Bounds { first: (0.015, 0.040), second: (5.0 * D, 60.0 * D) };
    let c = tp::hopf_curve(&m, &fixed(), PLANE, s, &bounds, &ContinuationOptions::default()).unwrap();
    let ends: Vec<_> = [(&c.start_end, c.points.first().unwrap()), (&c.end, c.points.last().unwrap())].into_iter().filter(|(e, _)| matches!(e, CurveEnd::FirstBound { value } if (*value - 0.015).abs() < 1e-15)).collect();
    assert_eq!(ends.len(), 1, "{:?} {:?}", c.start_end, c.end);
    let e = ends[0].1;
    assert!((e.first - 0.015).abs() < 1e-12);
    assert!((e.second - h15).abs() < 1e-6, "curve end {}° vs Hopf point {}° (difference {:e} rad)", e.second / D, h15 / D, e.second - h15);
    assert!((e.second / D - 50.6035).abs() < 1e-4);
    for p in &c.points {
        let u = Controls::new(p.first, RP1, p.second);
        let eqs = SpiralEquations { model: &m, controls: u };
        assert!(residual_and_jacobian(&eqs, &p.x).0.iter().all(|v| v.abs() < 1e-10));
        let (_, v, w) = spiral::ansatz(&p.x);
        let a = stability::linearise(&m, &[p.x[1], p.x[0], v[0], v[1], v[2], w[0], w[1], w[2]], &u);
        let ev = eigenvalues(DMatrix::from_fn(8, 8, |r, c| a[(r, c)]));
        let omega = p.frequency.unwrap();
        let crit = ev.iter().filter(|z| z.im > 0.0).min_by(|x, y| (x.im - omega).abs().total_cmp(&(y.im - omega).abs())).unwrap();
        assert!(crit.re.abs() < 1e-8 && (crit.im - omega).abs() < 1e-8, "m0 {} g tail {}°: {crit} vs ω {omega}", p.first * 1e3, p.second / D);
    }
}

fn grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64).collect()
}

#[test]
fn the_region_map_counts_three_spirals_two_stable_at_15g_39_2deg() {
    let m = model();
    let req = RegionRequest { fixed: fixed(), plane: PLANE, first: vec![0.014, 0.015, 0.016], second: vec![38.0 * D, 39.2 * D, 40.0 * D] };
    let map = tp::region_map(&m, &req, &ContinuationOptions::default(), &NewtonOptions::default()).unwrap();
    let c = map.cell(1, 1);
    assert_eq!((c.first, c.second), (0.015, 39.2 * D));
    assert_eq!((c.spirals, c.stable, c.class), (3, 2, RegionClass::Coexisting), "{c:?}");
    // below and above the folds: one stable spiral
    assert_eq!((map.cell(1, 0).spirals, map.cell(1, 2).spirals), (1, 1));
    assert_eq!(map.cell(1, 0).class, RegionClass::OneStable);
}

/// On a 24 × 28 grid over the glider's controls the classes change between neighbouring
/// cells only where a fold or Hopf curve crosses between them; with the curves taken away
/// the same check finds the changes (it can fail).
#[test]
fn the_curves_bound_the_regions() {
    let m = model();
    let req = RegionRequest { fixed: fixed(), plane: PLANE, first: grid(0.005, 0.040, 24), second: grid(5.0 * D, 60.0 * D, 28) };
    let mut map = tp::region_map(&m, &req, &ContinuationOptions::default(), &NewtonOptions::default()).unwrap();
    assert!(map.curve_failures.is_empty(), "{:?}", map.curve_failures);
    let kinds: Vec<CurveKind> = map.curves.iter().map(|c| c.kind).collect();
    assert_eq!(kinds, [CurveKind::Fold, CurveKind::Hopf], "{kinds:?}");
    assert!(map.cells.iter().all(|c| c.class != RegionClass::Unknown));
    for class in [RegionClass::OneStable, RegionClass::Coexisting, RegionClass::OnlyUnstable] {
        assert!(map.cells.iter().any(|c| c.class == class), "no {class:?} cell");
    }
    assert_eq!(map.unexplained_changes(), []);
    map.curves.clear();
    assert!(map.unexplained_changes().len() > 10);
}

#[test]
fn bad_requests_name_what_is_wrong() {
    let m = model();
    let req = RegionRequest { fixed: fixed(), plane: Plane { first: Control::Tail, second: Control::Tail }, first: vec![0.1, 0.2], second: vec![0.1, 0.2] };
    let e = tp::region_map(&m, &req, &ContinuationOptions::default(), &NewtonOptions::default()).unwrap_err();
    assert!(e.is_input_error() && e.to_string().contains("different controls"), "{e}");
    let req = RegionRequest { fixed: fixed(), plane: PLANE, first: vec![0.02, 0.01], second: vec![0.1, 0.2] };
    let e = tp::region_map(&m, &req, &ContinuationOptions::default(), &NewtonOptions::default()).unwrap_err();
    assert!(e.is_input_error() && e.to_string().contains("m0 grid"), "{e}");
}

/// At r_p1 = 0.2 cm the steep spirals near m0 = 5.6 g lie on a branch whose fold is above
/// 60°: the branch traced from 5° at that m0 does not reach them. Followed in m0 from the
/// neighbouring column, they start a second branch there, and the map again changes class
/// only across the curves.
#[test]
fn spirals_on_a_branch_that_turns_outside_the_box_are_counted() {
    let m = model();
    let fixed = Controls::new(0.015, 0.002, 30.0 * D);
    let req = RegionRequest { fixed, plane: PLANE, first: grid(0.005, 0.040, 24), second: grid(5.0 * D, 60.0 * D, 28) };
    let map = tp::region_map(&m, &req, &ContinuationOptions::default(), &NewtonOptions::default()).unwrap();
    assert!(map.columns.iter().any(|c| !c.extra.is_empty()));
    assert_eq!(map.unexplained_changes(), []);
    // 5 g at 49.8°: the shallow stable spiral and the steep pair beyond the fold above 60°
    let c = map.cell(0, 22);
    assert!((c.second / D - 49.815).abs() < 1e-3);
    assert!(!map.columns[0].extra.is_empty());
    assert_eq!(c.spirals, 3, "{:?}", (0..28).map(|j| map.cell(0, j).spirals).collect::<Vec<_>>());
}
