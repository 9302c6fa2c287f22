//! Classify the long-time motion at given controls: `motion_scan VEHICLE M0_G RP1_CM TAIL_DEG [DURATION_S]`,
//! or a scan over a grid with `motion_scan VEHICLE scan`; prints class and the time `settle` took.
use glidefish::dynamics::Controls;
use glidefish::sim::motion::{settle, ClassifyOptions, MotionClass};
use glidefish::sim::Simulator;
use std::time::Instant;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    // VEHICLE[:FIELDxFACTOR,...] scales hydrodynamic coefficients (kq1, kq2, kq3, mr, my, s)
    let mut parts = a[1].splitn(2, ':');
    let mut v = glidefish::vehicle::builtin::load(parts.next().unwrap()).expect("vehicle");
    if let Some(mods) = parts.next() {
        for m in mods.split(',') {
            let (k, f) = m.split_once('x').expect("FIELDxFACTOR");
            let f: f64 = f.parse().unwrap();
            let h = &mut v.hydro;
            match k {
                "kq1" => h.k_q[0] *= f,
                "kq2" => h.k_q[1] *= f,
                "kq3" => h.k_q[2] *= f,
                "mr" => h.k_mr_beta *= f,
                "my" => h.k_my_beta *= f,
                "s" => h.k_s_beta *= f,
                _ => panic!("unknown field {k}"),
            }
        }
    }
    let sim = Simulator::new(&v);
    let o = ClassifyOptions::default();
    let one = |m0: f64, rp: f64, tail: f64, dur: f64| {
        let t = Instant::now();
        let c = settle(&sim, Controls::new(m0 * 1e-3, rp * 1e-2, tail.to_radians()), None, dur, &o);
        (c, t.elapsed().as_secs_f64())
    };
    if a[2] == "scan" {
        let m0s: Vec<f64> = a.get(4).map_or((1..=8).map(|i| i as f64 * 5.0).collect(), |s| s.split(',').map(|x| x.parse().unwrap()).collect());
        let rps: Vec<f64> = a.get(5).map_or(vec![0.1, 0.2, 0.3, 0.5, 0.7], |s| s.split(',').map(|x| x.parse().unwrap()).collect());
        let tails: Vec<f64> = a.get(6).map_or((0..=12).map(|i| i as f64 * 5.0).collect(), |s| s.split(',').map(|x| x.parse().unwrap()).collect());
        for &m0 in &m0s {
            for &rp in &rps {
                for &tail in &tails {
                    let (c, dt) = one(m0, rp, tail, a.get(3).map_or(600.0, |s| s.parse().unwrap()));
                    let name = match &c { Ok(c) => c.name().to_string(), Err(e) => format!("error {e}") };
                    println!("{m0} {rp} {tail} {name} {dt:.3}");
                }
            }
        }
        return;
    }
    let p: Vec<f64> = a[2..].iter().map(|s| s.parse().unwrap()).collect();
    let (c, dt) = one(p[0], p[1], p[2], *p.get(3).unwrap_or(&600.0));
    match c {
        Ok(MotionClass::Periodic(p)) => println!("{:?}", p),
        other => println!("{other:?}"),
    }
    println!("settle took {dt:.4} s");
}
