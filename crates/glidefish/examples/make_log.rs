//! Make a synthetic field log of Grace from the simulator (open loop, `sim::Simulator`): 20 s
//! at the surface, a glide yo (down at m0 = 40 g, r_p1 = 5 mm; up at −40 g, −5 mm) to the surface, 30 s at the
//! surface, a spiral (tail 30°) down and up to the surface, 30 s at the surface. The log is
//! sampled at 1 Hz with seeded Gaussian noise (pitch, roll, yaw 0.5°, depth 2 cm, GPS fixes
//! 1.5 m, sensor 5 mV) and written in the format of `examples/logs/synthetic-grace.toml`: GPS
//! fixes only in rows at the surface (depth < 0.2 m), the commanded controls as columns, and a
//! sensor reading of an analytic profile 1 V + 0.5 V·exp(−z/5 m).
//!
//! ```text
//! cargo run --release -p glidefish --example make_log -- examples/logs/synthetic-grace.csv
//! cargo run --release -p glidefish --example make_log -- --scale CD0=1.2 examples/logs/synthetic-grace-drag.csv
//! ```
//!
//! Options: `--seed N` (default 7), `--scale PARAMETER=FACTOR` (a parameter of
//! `glidefish::identify::Parameter`, multiplied in the simulated vehicle: the "true" vehicle
//! differs from the built-in one the log is later compared with).

use std::fmt::Write as _;

use geographiclib_rs::{DirectGeodesic, Geodesic};
use glidefish::dynamics::{Controls, Model};
use glidefish::equilibrium::{glide, NewtonOptions};
use glidefish::identify::Parameter;
use glidefish::sagittal::noise::GaussianNoise;
use glidefish::sim::record::SampleRecord;
use glidefish::sim::schedule::Schedule;
use glidefish::sim::{ControlSchedule, InitialState, SimConfig, Simulator, StopRules};

/// Wintergreen Lake, the spiral spot of §9.2 (the log's local origin).
const ORIGIN: (f64, f64) = (42.398338, -85.384727);
const RATE: f64 = 1.0; // logger rate (Hz)

struct Noise {
    angle: GaussianNoise,
    depth: GaussianNoise,
    gps: GaussianNoise,
    sensor: GaussianNoise,
}

struct Writer {
    text: String,
    t: f64,
    noise: Noise,
}

impl Writer {
    fn row(&mut self, x: f64, y: f64, z: f64, phi: f64, theta: f64, psi: f64, cmd: Controls) {
        let n = &mut self.noise;
        let depth = z + n.depth.sample();
        let (lat, lon) = if z < 0.2 {
            // a fix: the position with GPS noise, north x and east y from the origin
            let (dx, dy) = (x + n.gps.sample(), y + n.gps.sample());
            let azimuth = dy.atan2(dx).to_degrees();
            let (la, lo): (f64, f64) = Geodesic::wgs84().direct(ORIGIN.0, ORIGIN.1, azimuth, dx.hypot(dy));
            (format!("{la:.7}"), format!("{lo:.7}"))
        } else {
            (String::new(), String::new())
        };
        let yaw = (psi.to_degrees() + n.angle.sample()).rem_euclid(360.0);
        let sensor = 1.0 + 0.5 * (-z.max(0.0) / 5.0).exp() + n.sensor.sample();
        writeln!(
            self.text,
            "{:.1},{:.3},{:.2},{:.2},{:.2},{lat},{lon},{:.4},{:.1},{:.2},{:.1}",
            self.t,
            depth,
            theta.to_degrees() + n.angle.sample(),
            phi.to_degrees() + n.angle.sample(),
            yaw,
            sensor,
            cmd.m0 * 1e3,
            cmd.r_p1 * 1e3,
            cmd.tail.to_degrees()
        )
        .unwrap();
    }
}

fn step(t: f64, a: f64, b: f64) -> Schedule {
    Schedule::piecewise_linear(vec![(0.0, a), (t, a), (t + 0.01, b)]).unwrap()
}

fn main() {
    let mut args = std::env::args().skip(1);
    let (mut seed, mut scale, mut out) = (7u64, None::<(String, f64)>, None::<String>);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--seed" => seed = args.next().and_then(|s| s.parse().ok()).expect("--seed N"),
            "--scale" => {
                let s = args.next().expect("--scale NAME=FACTOR");
                let (n, f) = s.split_once('=').expect("--scale NAME=FACTOR");
                scale = Some((n.to_string(), f.parse().expect("a number")));
            }
            _ => out = Some(a),
        }
    }
    let out = out.expect("usage: make_log [--seed N] [--scale PARAMETER=FACTOR] OUT.csv");
    let vehicle = glidefish::vehicle::builtin::load("grace").unwrap();
    let mut sim = Simulator::new(&vehicle);
    let mut truth = Model::new(&vehicle);
    if let Some((name, f)) = &scale {
        let p = Parameter::parse(name, &vehicle).expect("a parameter name");
        let mut zm = None;
        let v = p.get(&truth, None).unwrap();
        p.apply(&mut truth, &mut zm, v * f);
        sim.model = truth.clone();
    }
    let noise = Noise { angle: GaussianNoise::new(seed, 0.5), depth: GaussianNoise::new(seed + 1, 0.02), gps: GaussianNoise::new(seed + 2, 1.5), sensor: GaussianNoise::new(seed + 3, 0.005) };
    let mut w = Writer { text: String::new(), t: 0.0, noise };
    writeln!(w.text, "# Synthetic field log of Grace, made by crates/glidefish/examples/make_log.rs (seed {seed}{}):", scale.as_ref().map(|(n, f)| format!(", {n} x {f} in the simulated vehicle")).unwrap_or_default()).unwrap();
    writeln!(w.text, "# open-loop simulation of the full model at 1 Hz: 20 s at the surface, glide down (m0 40 g, r_p1 5 mm) for 150 s, glide up (-40 g, -5 mm) to the surface,").unwrap();
    writeln!(w.text, "# 30 s at the surface, spiral down (40 g, 5 mm, tail 30 deg) for 200 s, spiral up (-40 g, -5 mm, 30 deg) to the surface, 30 s at the surface.").unwrap();
    writeln!(w.text, "# Noise: attitude 0.5 deg, depth 2 cm, GPS 1.5 m (fixes only at the surface, depth < 0.2 m), sensor 5 mV. Columns mapped by synthetic-grace.toml.").unwrap();
    writeln!(w.text, "t_s,depth_m,pitch_deg,roll_deg,yaw_deg,gps_lat,gps_lon,sensor_V,m0_cmd_g,rp1_cmd_mm,tail_cmd_deg").unwrap();

    let opts = NewtonOptions::default();
    let down = Controls::new(0.040, 0.005, 0.0);
    let g = glide::solve(&truth, down, None, &opts).unwrap();
    let legs = [
        (down, Controls::new(-0.040, -0.005, 0.0), 150.0),
        (Controls::new(0.040, 0.005, 30f64.to_radians()), Controls::new(-0.040, -0.005, 30f64.to_radians()), 200.0),
    ];
    let mut position = [0.0, 0.0, 0.2];
    let mut psi = 0.0;
    // 20 s at the surface before the first leg (the first GPS fixes)
    for k in 0..(20.0 * RATE) as usize {
        w.t = k as f64 / RATE;
        w.row(0.0, 0.0, 0.0, 0.0, 0.0, psi, down);
    }
    w.t += 1.0 / RATE;
    let mut init = InitialState { position, phi: 0.0, theta: g.theta, psi, velocity: [g.speed * g.alpha.cos(), 0.0, g.speed * g.alpha.sin()], rate: [0.0; 3] };
    for (first, second, switch) in legs {
        let sched = ControlSchedule { m0: step(switch, first.m0, second.m0), r_p1: step(switch, first.r_p1, second.r_p1), tail: step(switch, first.tail, second.tail) };
        let cfg = SimConfig { duration: 800.0, sample_interval: 1.0 / RATE, stop: StopRules { depth_limit: None, surfacing: true }, ..SimConfig::default() };
        let run = sim.simulate(&init, &sched, &cfg).expect("simulation");
        let t0 = w.t;
        for s in &run.samples {
            let r = SampleRecord::new(s);
            w.t = t0 + s.t;
            w.row(r.x_m, r.y_m, r.z_m, r.phi_deg.to_radians(), r.theta_deg.to_radians(), r.psi_deg.to_radians(), s.commanded);
        }
        let last = SampleRecord::new(run.samples.last().unwrap());
        position = [last.x_m, last.y_m, 0.2];
        psi = last.psi_deg.to_radians();
        // 30 s at the surface, level, holding the position; the controls as last commanded
        let cmd = run.samples.last().unwrap().commanded;
        let t_surface = w.t;
        for k in 1..=(30.0 * RATE) as usize {
            w.t = t_surface + k as f64 / RATE;
            w.row(last.x_m, last.y_m, 0.0, 0.0, 0.0, psi, cmd);
        }
        w.t += 1.0 / RATE;
        init = InitialState { position, phi: 0.0, theta: g.theta, psi, velocity: [0.2, 0.0, 0.0], rate: [0.0; 3] };
    }
    std::fs::write(&out, &w.text).expect("write the log");
    eprintln!("wrote {out} ({} bytes)", w.text.len());
}
