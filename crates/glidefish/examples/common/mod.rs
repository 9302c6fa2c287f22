//! The basin benchmark shared by `basin_timing` and `integrator_overhead` (and so by
//! `bench/peer_basin.py`): the Fig 5.1 spiral of the miniature glider at (30 g, 0.5 cm, 45°),
//! the default band, a 5 s dwell, checks every 0.1 s, rtol 1e-6 and atol 1e-9, and starts
//! drawn uniformly (seeded, as `glidefish basin --random N --seed S`) in the (φ, θ, v1) box of
//! Fig 5.2, the other components at the target.

use glidefish::dynamics::{Controls, Model};
use glidefish::ensemble::basin::{Band, BasinSpec};
use glidefish::ensemble::Sampling;
use glidefish::equilibrium::newton::NewtonOptions;
use glidefish::equilibrium::spiral;
use glidefish::sim::dopri::DopriOptions;
use glidefish::vehicle::builtin;

pub struct BasinBench {
    pub model: Model,
    pub controls: Controls,
    /// The steady spiral's (φ, θ, v1, v2, v3, ω1, ω2, ω3).
    pub target: [f64; 8],
}

impl BasinBench {
    pub fn new() -> Self {
        let v = builtin::load("miniature-glider").unwrap();
        let model = Model::new(&v);
        let controls = Controls::new(0.030, 0.005, 45f64.to_radians());
        let sp = spiral::solve(&model, controls, None, &NewtonOptions::default()).expect("the Fig 5.1 spiral");
        BasinBench { target: sp.reduced_state(), model, controls }
    }

    pub fn spec(&self, max_time: f64) -> BasinSpec<'_> {
        BasinSpec {
            model: &self.model,
            controls: self.controls,
            target: self.target,
            band: Band::default(),
            dwell: 5.0,
            max_time,
            check_interval: 0.1,
            integrator: DopriOptions { rtol: 1e-6, atol: 1e-9, ..Default::default() },
        }
    }

    /// The n seeded starts (φ, θ, ψ, v1, v2, v3, ω1, ω2, ω3), SI.
    pub fn starts(&self, n: u64, seed: u64) -> Vec<[f64; 9]> {
        let deg = std::f64::consts::PI / 180.0;
        let box_ = Sampling::Random {
            names: vec!["phi".into(), "theta".into(), "v1".into()],
            lo: vec![-80.0 * deg, -80.0 * deg, 0.05],
            hi: vec![80.0 * deg, 80.0 * deg, 0.5],
            n,
            seed,
        };
        let t = self.target;
        (0..n)
            .map(|i| {
                let p = box_.point(i);
                [p[0], p[1], 0.0, p[2], t[3], t[4], t[5], t[6], t[7]]
            })
            .collect()
    }
}
