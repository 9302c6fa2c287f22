//! Issue 15: a streamed simulation is the collected one sample for sample and stops on its
//! sink's error; the runner's progress moves point by point; the inverse spiral's reach.

use std::sync::atomic::{AtomicU64, Ordering};

use glidefish::ensemble::runner::{self, MemorySink, Progress};
use glidefish::equilibrium::reach::{reach, Stop};
use glidefish::equilibrium::NewtonOptions;
use glidefish::sim::{ControlSchedule, InitialState, Sample, SimConfig, Simulator, StreamError};
use glidefish::{dynamics::Controls, vehicle::builtin};

#[test]
fn streaming_gives_the_samples_of_simulate_and_stops_on_the_sink_error() {
    let v = builtin::load("miniature-glider").unwrap();
    let sim = Simulator::new(&v);
    let sched = ControlSchedule::constant(Controls::new(0.03, 0.005, 45f64.to_radians()));
    let cfg = SimConfig { duration: 50.0, ..SimConfig::default() };
    let init = InitialState::dissertation_spiral_start();
    let whole = sim.simulate(&init, &sched, &cfg).unwrap();
    let mut got: Vec<Sample> = Vec::new();
    let end = sim
        .simulate_streaming(&init, &sched, &cfg, &mut |s: &Sample| {
            got.push(*s);
            Ok::<(), ()>(())
        })
        .unwrap();
    // the same computation: bit-identical samples
    assert_eq!(got, whole.samples);
    assert_eq!(end.samples as usize, whole.samples.len());
    assert_eq!((end.stop, end.stats), (whole.stop, whole.stats));
    let mut n = 0;
    let e = sim.simulate_streaming(&init, &sched, &cfg, &mut |_s: &Sample| {
        n += 1;
        if n == 10 { Err("disk full") } else { Ok(()) }
    });
    assert!(matches!(e, Err(StreamError::Sink("disk full"))));
    assert_eq!(n, 10, "no sample after the sink's error");
}

/// Counts the block updates; the per-point ticks go to `tick`.
struct Ticks {
    blocks: u64,
    tick: Box<dyn Fn(u64) + Sync + Send>,
}

impl Progress for Ticks {
    fn started(&mut self, _total: u64) {}
    fn advanced(&mut self, _done: u64) {
        self.blocks += 1;
    }
    fn finished(&mut self) {}
    fn per_point(&self) -> Option<&(dyn Fn(u64) + Sync)> {
        Some(&*self.tick)
    }
}

#[test]
fn progress_moves_as_points_finish_not_once_per_block() {
    static POINTS: AtomicU64 = AtomicU64::new(0);
    static HIGHEST: AtomicU64 = AtomicU64::new(0);
    let mut p = Ticks {
        blocks: 0,
        tick: Box::new(|done| {
            POINTS.fetch_add(1, Ordering::Relaxed);
            HIGHEST.fetch_max(done, Ordering::Relaxed);
        }),
    };
    let mut sink = MemorySink::default();
    // one block of 500 points: before, progress came once, at its end
    runner::run(500, 2048, |i| i * 2, &mut sink, &mut p).unwrap();
    assert_eq!(p.blocks, 1);
    assert_eq!(POINTS.load(Ordering::Relaxed), 500);
    assert_eq!(HIGHEST.load(Ordering::Relaxed), 500);
}

/// The request κ = 20/m at 0.264 m/s is out of reach; the answer names the binding
/// limit and a reachable helix, and that helix solves within the actuator ranges.
#[test]
fn the_reach_of_the_inverse_spiral_names_its_limit() {
    let v = builtin::load("miniature-glider").unwrap();
    let opts = NewtonOptions::default();
    let r = reach(&v, 20.0, 1.07, 0.264, 1.0, &opts).unwrap();
    assert_eq!(r.to_speed.stop, Stop::Reached, "{r}");
    let ray = r.towards_request.as_ref().unwrap();
    assert!(ray.stop != Stop::Reached && ray.reached < 1.0, "{r}");
    // the furthest helix is flown at the requested speed, within the actuator ranges
    assert!((ray.spiral.speed - 0.264).abs() < 1e-9, "{}", ray.spiral.speed);
    assert!(v.check_controls(&ray.spiral.controls).is_ok());
    let (lo, hi) = r.curvature.as_ref().unwrap();
    assert!(lo.last.curvature < hi.last.curvature && hi.last.curvature < 20.0, "{r}");
}

/// Defect 7 for sweeps: a sweep reports each stage with its size and every finished item
/// (not once per chain), and the results do not depend on being watched.
#[test]
fn sweeps_report_each_stage_item_by_item() {
    use glidefish::continuation::grid::{spiral_grid, spiral_grid_with, GridOptions};
    use glidefish::equilibrium::sweep::{glide_grid, glide_grid_with, Stage, SweepProgress};
    use std::sync::Mutex;

    #[derive(Default)]
    struct Log {
        stages: Mutex<Vec<(Stage, u64)>>,
        ticks: Mutex<Vec<u64>>,
    }
    impl SweepProgress for Log {
        fn stage(&self, stage: Stage, total: u64) {
            self.stages.lock().unwrap().push((stage, total));
        }
        fn done(&self, done: u64) {
            self.ticks.lock().unwrap().push(done);
        }
    }
    let v = builtin::load("grace").unwrap();
    let m0: Vec<f64> = (0..3).map(|i| 0.02 + 0.005 * i as f64).collect();
    let rp1 = [0.004, 0.005];
    let tail: Vec<f64> = (0..5).map(|i| (20.0 + 10.0 * i as f64).to_radians()).collect();
    let opts = GridOptions::default();
    let log = Log::default();
    let watched = spiral_grid_with(&v, &m0, &rp1, &tail, &opts, &log).unwrap();
    assert_eq!(watched, spiral_grid(&v, &m0, &rp1, &tail, &opts).unwrap());
    let stages = log.stages.lock().unwrap().clone();
    let (points, lines) = ((m0.len() * rp1.len() * tail.len()) as u64, (m0.len() * rp1.len()) as u64);
    assert_eq!(stages[..2], [(Stage::Continuation, points), (Stage::Branches, lines)]);
    assert!(stages[2..].iter().enumerate().all(|(k, (s, n))| *s == Stage::Simulation { round: k + 1 } && *n >= 1), "{stages:?}");
    // every item ticks once: the points, the lines, and each round's simulations
    let mut ticks = log.ticks.lock().unwrap().clone();
    let items: u64 = stages.iter().map(|s| s.1).sum();
    assert_eq!(ticks.len() as u64, items);
    ticks.sort_unstable();
    assert!(ticks.contains(&points), "the continuation stage counts to its total");

    let log = Log::default();
    let g = glide_grid_with(&v, &[0.02, 0.03], &[0.003, 0.005, 0.007], &NewtonOptions::default(), &log).unwrap();
    assert_eq!(g, glide_grid(&v, &[0.02, 0.03], &[0.003, 0.005, 0.007], &NewtonOptions::default()).unwrap());
    assert_eq!(*log.stages.lock().unwrap(), [(Stage::Continuation, 6)]);
    let mut t = log.ticks.lock().unwrap().clone();
    t.sort_unstable();
    assert_eq!(t, [1, 2, 3, 4, 5, 6]);
}
