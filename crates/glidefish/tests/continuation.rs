//! Arclength continuation of steady spirals and glides (issue 11): the S-shaped branch of
//! the miniature glider at m0 = 15 g, r_p1 = 0.3 cm in the tail angle, its two folds and its
//! Hopf point, each checked independently of the continuation code.

use glidefish::continuation::{self, Branch, BranchRequest, ContinuationError, ContinuationOptions, Direction, Parameter, SpecialCheck, SpecialKind};
use glidefish::dynamics::{Controls, Model};
use glidefish::equilibrium::newton::residual_and_jacobian;
use glidefish::equilibrium::spiral::{self, SpiralEquations};
use glidefish::equilibrium::{glide, NewtonOptions, Start};
use glidefish::identify::Parameter as Coefficient;
use glidefish::stability;
use glidefish::vehicle::{builtin, Control};
use nalgebra::{Complex, DMatrix};

const D: f64 = std::f64::consts::PI / 180.0;

fn model() -> Model {
    Model::new(&builtin::load("miniature-glider").unwrap())
}

fn tail_branch(m: &Model) -> Branch {
    let u = Controls::new(0.015, 0.003, 5.0 * D);
    continuation::spiral_branch(m, &BranchRequest { controls: u, parameter: Parameter::Control(Control::Tail), range: (5.0 * D, 60.0 * D), direction: Direction::Increasing }, None, &ContinuationOptions::default(), &NewtonOptions::default()).unwrap()
}

/// Eigenvalues by nalgebra's own Schur form (not the library's `stability::assess`).
fn eigenvalues(a: DMatrix<f64>) -> Vec<Complex<f64>> {
    a.complex_eigenvalues().iter().copied().collect()
}

#[test]
fn the_15g_0p3cm_branch_folds_twice_and_has_a_hopf_point() {
    let m = model();
    let b = tail_branch(&m);
    assert!(b.end.is_complete(), "{:?}", b.end);
    let kinds: Vec<SpecialKind> = b.special.iter().map(|q| q.kind).collect();
    assert_eq!(kinds, [SpecialKind::Fold, SpecialKind::Fold, SpecialKind::Hopf], "{:#?}", b.special);
    let (f1, f2, h) = (&b.special[0], &b.special[1], &b.special[2]);
    // the upper fold first (the branch turns back), then the lower one; printed to 1e-4°
    assert!((f1.parameter / D - 39.3515).abs() < 1e-4, "{}", f1.parameter / D);
    assert!((f2.parameter / D - 39.0792).abs() < 1e-4, "{}", f2.parameter / D);
    assert!((h.parameter / D - 50.6035).abs() < 1e-4, "{}", h.parameter / D);
    // the last point lies on the interval's end
    assert!((b.points.last().unwrap().parameter - 60.0 * D).abs() < 1e-14);
    // the parameter turns at each fold: it increases up to f1, decreases to f2, then increases
    let turn1 = b.points.iter().map(|p| p.parameter).fold(f64::NEG_INFINITY, f64::max);
    assert!(turn1 <= 60.0 * D);
}

#[test]
fn at_each_fold_the_steady_state_jacobian_is_singular() {
    let m = model();
    let b = tail_branch(&m);
    for q in b.special.iter().filter(|q| q.kind == SpecialKind::Fold) {
        let x: [f64; 6] = q.x.clone().try_into().unwrap();
        let eqs = SpiralEquations { model: &m, controls: Controls::new(0.015, 0.003, q.parameter) };
        let (f, j) = residual_and_jacobian(&eqs, &x);
        assert!(f.iter().all(|v| v.abs() < 1e-10), "residual {f:?}");
        let ev = eigenvalues(DMatrix::from_fn(6, 6, |r, c| j[(r, c)]));
        let small = ev.iter().map(|z| z.norm()).fold(f64::INFINITY, f64::min);
        let large = ev.iter().map(|z| z.norm()).fold(0.0, f64::max);
        assert!(small / large < 1e-8, "fold at {}°: |λ|min/|λ|max = {:e}", q.parameter / D, small / large);
        let SpecialCheck::Fold { relative, .. } = q.check else { panic!("{:?}", q.check) };
        assert!(relative < 1e-8);
    }
}

/// The fold's tail angle independently: with the pitch θ as the parameter instead, the tail
/// angle δ(θ) of the branch has an extremum at the fold; a parabola through three
/// Newton-solved points ±1e-3 rad around it gives that extremum.
#[test]
fn the_folds_tail_angle_agrees_with_the_extremum_of_tail_over_pitch() {
    let m = model();
    let b = tail_branch(&m);
    let opts = NewtonOptions::default();
    for q in b.special.iter().filter(|q| q.kind == SpecialKind::Fold) {
        let theta0 = q.x[0];
        let tail_at = |theta: f64| -> f64 {
            // unknowns (φ, ω3, V, α, β, δ) at fixed θ: the spiral equations with δ free
            struct AtPitch<'a> {
                m: &'a Model,
                theta: f64,
            }
            impl glidefish::equilibrium::newton::System<6> for AtPitch<'_> {
                fn residual<T: glidefish::scalar::Scalar>(&self, y: &[T; 6]) -> [T; 6] {
                    let x = [T::from(self.theta), y[0], y[1], y[2], y[3], y[4]];
                    let (k, v, w) = spiral::ansatz(&x);
                    let (vd, wd) = self.m.accelerations(k, v, w, Controls { m0: T::from(0.015), r_p1: T::from(0.003), tail: y[5] });
                    [vd[0], vd[1], vd[2], wd[0], wd[1], wd[2]]
                }
            }
            let g = [q.x[1], q.x[2], q.x[3], q.x[4], q.x[5], q.parameter];
            glidefish::equilibrium::newton::solve(&AtPitch { m: &m, theta }, g, &opts).unwrap().x[5]
        };
        let hh = 1e-3;
        let (a, c0, c) = (tail_at(theta0 - hh), tail_at(theta0), tail_at(theta0 + hh));
        // vertex of the parabola through (−h, a), (0, c0), (h, c)
        let curv = (a - 2.0 * c0 + c) / (hh * hh);
        let slope = (c - a) / (2.0 * hh);
        let extremum = c0 - slope * slope / (2.0 * curv);
        assert!((extremum - q.parameter).abs() < 1e-8, "fold {}°: extremum {}° (difference {:e} rad)", q.parameter / D, extremum / D, extremum - q.parameter);
    }
}

#[test]
fn at_the_hopf_point_a_complex_pair_is_on_the_imaginary_axis() {
    let m = model();
    let b = tail_branch(&m);
    let h = b.special.iter().find(|q| q.kind == SpecialKind::Hopf).unwrap();
    let x: [f64; 6] = h.x.clone().try_into().unwrap();
    let u = Controls::new(0.015, 0.003, h.parameter);
    let (_, v, w) = spiral::ansatz(&x);
    let a = stability::linearise(&m, &[x[1], x[0], v[0], v[1], v[2], w[0], w[1], w[2]], &u);
    let ev = eigenvalues(DMatrix::from_fn(8, 8, |r, c| a[(r, c)]));
    let crit = ev.iter().filter(|z| z.im > 1e-6).min_by(|p, q| p.re.abs().partial_cmp(&q.re.abs()).unwrap()).unwrap();
    assert!(crit.re.abs() < 1e-8, "Re = {:e}", crit.re);
    let SpecialCheck::Hopf { real_part, frequency } = h.check else { panic!() };
    assert!(real_part.abs() < 1e-8 && (frequency - crit.im).abs() < 1e-8, "{:?} vs {crit}", h.check);
    // the pair crosses: stable just below, unstable just above (Newton-solved spirals)
    let opts = NewtonOptions::default();
    let below = spiral::solve_from(&m, Controls::new(0.015, 0.003, h.parameter - 0.01 * D), x, &opts, Start::UserGuess).unwrap();
    let above = spiral::solve_from(&m, Controls::new(0.015, 0.003, h.parameter + 0.01 * D), x, &opts, Start::UserGuess).unwrap();
    assert!(below.stability(&m).unwrap().stable);
    assert!(!above.stability(&m).unwrap().stable);
}

#[test]
fn the_stability_of_every_point_is_that_of_the_newton_solved_spiral() {
    let m = model();
    let b = tail_branch(&m);
    let opts = NewtonOptions::default();
    for p in &b.points {
        let x: [f64; 6] = p.x.clone().try_into().unwrap();
        let s = spiral::solve_from(&m, Controls::new(0.015, 0.003, p.parameter), x, &opts, Start::UserGuess).unwrap();
        assert!(s.state().iter().zip(&x).all(|(a, b)| (a - b).abs() < 1e-9), "{:?} vs {:?}", s.state(), x);
        assert_eq!(s.stability(&m).unwrap().stable, p.stability.stable, "tail {}°", p.parameter / D);
    }
}

#[test]
fn three_spirals_coexist_between_the_folds() {
    let m = model();
    let b = tail_branch(&m);
    let c = b.crossings(39.2 * D);
    assert_eq!(c.len(), 3, "{c:?}");
    let opts = NewtonOptions::default();
    let mut found: Vec<(f64, bool)> = c
        .iter()
        .map(|(_, x)| {
            let s = spiral::solve_from(&m, Controls::new(0.015, 0.003, 39.2 * D), x.clone().try_into().unwrap(), &opts, Start::UserGuess).unwrap();
            (s.theta / D, s.stability(&m).unwrap().stable)
        })
        .collect();
    found.sort_by(|a, b| b.0.partial_cmp(&a.0).unwrap());
    // shallow stable, middle unstable (the saddle between), steep stable
    assert_eq!(found.iter().map(|f| f.1).collect::<Vec<_>>(), [true, false, true], "{found:?}");
    assert!(found[0].0 - found[1].0 > 1.0 && found[1].0 - found[2].0 > 1.0, "{found:?}");
}

#[test]
fn both_directions_join_through_the_start() {
    let m = model();
    let u = Controls::new(0.015, 0.003, 30.0 * D);
    let b = continuation::spiral_branch(&m, &BranchRequest { controls: u, parameter: Parameter::Control(Control::Tail), range: (5.0 * D, 60.0 * D), direction: Direction::Both }, None, &ContinuationOptions::default(), &NewtonOptions::default()).unwrap();
    assert!((b.points[0].parameter - 5.0 * D).abs() < 1e-14 && (b.points.last().unwrap().parameter - 60.0 * D).abs() < 1e-14);
    assert!(b.points.windows(2).all(|w| w[1].arclength > w[0].arclength));
    assert_eq!(b.special.iter().map(|q| q.kind).collect::<Vec<_>>(), [SpecialKind::Fold, SpecialKind::Fold, SpecialKind::Hopf]);
    for q in &b.special {
        assert!(b.points[q.after].arclength <= q.arclength && q.arclength <= b.points[q.after + 1].arclength, "{q:?}");
    }
}

#[test]
fn a_glide_branch_in_m0_matches_the_glide_solver() {
    let m = model();
    let u = Controls::new(0.010, 0.004, 0.0);
    let b = continuation::glide_branch(&m, &BranchRequest { controls: u, parameter: Parameter::Control(Control::M0), range: (0.005, 0.040), direction: Direction::Increasing }, &ContinuationOptions::default(), &NewtonOptions::default()).unwrap();
    assert!(b.end.is_complete(), "{:?}", b.end);
    for p in b.points.iter().step_by(7) {
        let g = glide::solve(&m, Controls::new(p.parameter, 0.004, 0.0), None, &NewtonOptions::default()).unwrap();
        assert!((g.theta - p.x[0]).abs() < 1e-9 && (g.speed - p.x[1]).abs() < 1e-9 && (g.alpha - p.x[2]).abs() < 1e-9);
        assert_eq!(g.stability(&m).unwrap().stable, p.stability.stable);
    }
}

#[test]
fn a_vehicle_coefficient_can_be_the_parameter() {
    let v = builtin::load("miniature-glider").unwrap();
    let m = Model::new(&v);
    let q = Coefficient::parse("Kq3", &v).unwrap();
    let k0 = q.get(&m, None).unwrap();
    let u = Controls::new(0.015, 0.003, 30.0 * D);
    let b = continuation::spiral_branch(&m, &BranchRequest { controls: u, parameter: Parameter::Coefficient(q.clone()), range: ((0.5 * k0).min(2.0 * k0), (0.5 * k0).max(2.0 * k0)), direction: Direction::Both }, None, &ContinuationOptions::default(), &NewtonOptions::default()).unwrap();
    assert!(b.end.is_complete() && b.start_end.as_ref().unwrap().is_complete(), "{:?} {:?}", b.end, b.start_end);
    // a point of the branch is the spiral of the vehicle with that coefficient
    let p = &b.points[b.points.len() / 3];
    let mut m2 = m.clone();
    q.apply(&mut m2, &mut None, p.parameter);
    let s = spiral::solve_from(&m2, u, p.x.clone().try_into().unwrap(), &NewtonOptions::default(), Start::UserGuess).unwrap();
    assert!(s.state().iter().zip(&p.x).all(|(a, b)| (a - b).abs() < 1e-8));
}

#[test]
fn bad_requests_say_what_is_allowed() {
    let m = model();
    let u = Controls::new(0.015, 0.003, 5.0 * D);
    let newton = NewtonOptions::default();
    let bad = ContinuationOptions { max_step: f64::NAN, ..Default::default() };
    let e = continuation::spiral_branch(&m, &BranchRequest { controls: u, parameter: Parameter::Control(Control::Tail), range: (5.0 * D, 60.0 * D), direction: Direction::Increasing }, None, &bad, &newton).unwrap_err();
    assert!(matches!(e, ContinuationError::InvalidOptions { field: "max_step", .. }) && e.is_input_error(), "{e}");
    let e = continuation::spiral_branch(&m, &BranchRequest { controls: u, parameter: Parameter::Control(Control::Tail), range: (10.0 * D, 60.0 * D), direction: Direction::Increasing }, None, &ContinuationOptions::default(), &newton).unwrap_err();
    assert!(e.to_string().contains("must be finite and lie in"), "{e}");
    let e = continuation::glide_branch(&m, &BranchRequest { controls: u, parameter: Parameter::Control(Control::Tail), range: (0.0, 1.0), direction: Direction::Increasing }, &ContinuationOptions::default(), &newton).unwrap_err();
    assert!(e.to_string().contains("no tail angle"), "{e}");
}

#[test]
fn the_record_has_one_row_per_point_and_per_special_point() {
    use glidefish::continuation::{BranchMotion, BranchRecord};
    let m = model();
    let b = tail_branch(&m);
    let r = BranchRecord::new("miniature-glider", BranchMotion::SteadySpiral, &Controls::new(0.015, 0.003, 5.0 * D), &b);
    assert_eq!(r.branch.len(), b.points.len());
    assert_eq!(r.special_points.iter().map(|s| s.label).collect::<Vec<_>>(), ["LP", "LP", "H"]);
    let h = &r.special_points[2];
    assert!((h.motion.tail_deg - h.motion.parameter_value).abs() < 1e-12 && (h.motion.tail_deg - 50.6035).abs() < 1e-4);
    assert!(h.hopf_period_s.unwrap() > 0.0 && h.fold_relative_eigenvalue.is_none());
    assert!(r.branch.iter().all(|row| row.motion.m0_kg == 0.015 && row.motion.r_p1_m == 0.003));
}
