use glidefish::dynamics::Model;
use glidefish::equilibrium::{glide, NewtonOptions};
use glidefish::scaling::*;
use glidefish::vehicle::builtin;

#[test]
fn explore() {
    let v = builtin::load("miniature-glider").unwrap().unwrap();
    let opts = NewtonOptions::default();
    for law in [ScalingLaw::table_4_2(), ScalingLaw::geometric()] {
        for s in [0.25, 0.5, 1.0, 2.0, 4.0, 8.0] {
            let r = scaled_glide(&v, &law, &Design::table_4_2(), s, &opts).unwrap();
            let p = r.performance;
            eprintln!("{law:?} s={s}: Vh {:.4} Vv {:.4} idx {:.3} idxP {:.3} GR {:.4} alpha {:.4} theta {:.4}", p.horizontal_speed, p.vertical_speed, p.cost_index, p.cost_index_as_printed, p.glide_ratio, r.glide.alpha.to_degrees(), r.glide.theta.to_degrees());
        }
    }
    // Table 4.1
    for (name, w) in [("miniature-glider", "large"), ("miniature-glider-small-wings", "small")] {
        let v = builtin::load(name).unwrap().unwrap();
        for zcg in [0.001, 0.002] {
            for m0 in [0.01, 0.03, 0.05] {
                for rp in [0.003, 0.005, 0.007] {
                    let mut model = Model::new(&v);
                    model.mw_rw[2] = mw_rw3_from_zcg(zcg, MINIATURE_GLIDER_MASS);
                    let g = glide::solve(&model, m0, rp, &opts).unwrap();
                    eprintln!("{w} zcg {zcg} rp {rp} m0 {m0}: V {:.4} a {:.4} tg {:.4}", g.speed, g.alpha.to_degrees(), g.glide_angle.to_degrees());
                }
            }
        }
    }
}
