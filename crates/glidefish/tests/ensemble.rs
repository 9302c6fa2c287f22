//! Ensembles: Newton convergence maps and basins of attraction (issue: ensembles at scale).

use glidefish::dynamics::{Controls, Model};
use glidefish::ensemble::basin::{self, Band, BasinSpec, Ending};
use glidefish::ensemble::newton_region::{classify, Outcome};
use glidefish::ensemble::{map_range, Axis, Sampling};
use glidefish::equilibrium::{spiral, Damping, NewtonOptions};
use glidefish::sim::dopri::DopriOptions;
use glidefish::vehicle::builtin;

const DEG: f64 = std::f64::consts::PI / 180.0;

fn setup() -> (Model, Controls, spiral::Spiral) {
    let m = Model::new(&builtin::load("miniature-glider").unwrap());
    let u = Controls::new(0.030, 0.005, 45.0 * DEG);
    let s = spiral::solve(&m, u, None, &NewtonOptions::default()).unwrap();
    (m, u, s)
}

fn spec<'a>(m: &'a Model, u: Controls, s: &spiral::Spiral) -> BasinSpec<'a> {
    BasinSpec {
        model: m,
        controls: u,
        target: s.reduced_state(),
        band: Band::default(),
        dwell: 5.0,
        max_time: 200.0,
        check_interval: 0.1,
        integrator: DopriOptions { rtol: 1e-6, atol: 1e-9, ..Default::default() },
    }
}

#[test]
fn basin_target_is_the_newton_solution_and_starting_there_converges_at_time_zero() {
    let (m, u, s) = setup();
    let sp = spec(&m, u, &s);
    // the basin's reduction of a full state (quaternion → φ, θ) gives back the Newton
    // solution's attitude–velocity state, so the target and the trajectories are comparable
    let t = s.reduced_state();
    let x = glidefish::dynamics::state_from_euler([0.0; 3], t[0], t[1], 0.7, [t[2], t[3], t[4]], [t[5], t[6], t[7]]);
    let r = basin::reduced(&x);
    for i in 0..8 {
        assert!((r[i] - t[i]).abs() < 1e-14, "component {i}: {} vs {}", r[i], t[i]);
    }
    let o = basin::run(&sp, t[0], t[1], 0.7, [t[2], t[3], t[4]], [t[5], t[6], t[7]]);
    assert_eq!(o.ending, Ending::Converged);
    assert_eq!(o.time, 0.0);
}

#[test]
fn the_dissertation_start_converges_in_a_finite_time() {
    let (m, u, s) = setup();
    let sp = spec(&m, u, &s);
    let phi: f64 = -10.0 * DEG;
    let theta: f64 = -10.0 * DEG;
    let kb = [-theta.sin(), phi.sin() * theta.cos(), phi.cos() * theta.cos()];
    let o = basin::run(&sp, phi, theta, 0.0, [0.3, 0.0, 0.0], [0.1 * kb[0], 0.1 * kb[1], 0.1 * kb[2]]);
    assert_eq!(o.ending, Ending::Converged);
    // the start (θ = φ = −10°) is 30° and more from the spiral: it cannot be in the band at once
    assert!(o.time > 0.0, "convergence time {}", o.time);
    // the final state is in the band
    let (f, t, b) = (o.final_state, sp.target, sp.band);
    assert!(glidefish::equilibrium::wrap_angle(f[0] - t[0]).abs() <= b.angle && (f[1] - t[1]).abs() <= b.angle);
    assert!((2..5).all(|i| (f[i] - t[i]).abs() <= b.speed) && (5..8).all(|i| (f[i] - t[i]).abs() <= b.rate), "{f:?} vs {t:?}");
}

#[test]
fn newton_region_classifies_target_elsewhere_and_failures() {
    let (m, u, s) = setup();
    let target = s.state();
    let plain = NewtonOptions { damping: Damping::None, max_iterations: 50, ..Default::default() };
    let p = classify(&m, u, &target, spiral::DISSERTATION_GUESS, &plain, 1e-6);
    assert_eq!(p.outcome, Outcome::Target, "{p:?}");
    let p = classify(&m, u, &target, target, &plain, 1e-6);
    assert_eq!(p.outcome, Outcome::Target);
    assert_eq!(p.iterations, 0);
    // a far guess either fails or lands elsewhere, never silently "target"
    let far = [80.0 * DEG, 170.0 * DEG, -2.0, 0.01, 80.0 * DEG, -80.0 * DEG];
    let p = classify(&m, u, &target, far, &plain, 1e-6);
    assert!(!matches!(p.outcome, Outcome::Target), "{p:?}");
}

#[test]
fn ensemble_results_do_not_depend_on_threads_or_chunking() {
    let (m, u, s) = setup();
    let sp = spec(&m, u, &s);
    let grid = Sampling::Grid(vec![
        Axis { name: "phi".into(), values: vec![-40.0 * DEG, 0.0, 40.0 * DEG] },
        Axis { name: "theta".into(), values: vec![-40.0 * DEG, 20.0 * DEG] },
    ]);
    let eval = |i: u64| {
        let p = grid.point(i);
        let o = basin::run(&sp, p[0], p[1], 0.0, [0.25, 0.0, 0.0], [0.0; 3]);
        (o.ending, o.time.to_bits(), o.final_state.map(f64::to_bits))
    };
    let serial: Vec<_> = (0..grid.len()).map(eval).collect();
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| map_range(0..grid.len(), eval));
    let two = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap().install(|| map_range(0..grid.len(), eval));
    let mut chunked = map_range(0..2, eval);
    chunked.extend(map_range(2..grid.len(), eval));
    assert_eq!(serial, one);
    assert_eq!(serial, two);
    assert_eq!(serial, chunked);
}

/// Mean convergence time (s) of the converged starts, and how many did not converge.
fn mean_time(sp: &BasinSpec, starts: &[[f64; 9]]) -> (f64, usize) {
    let o: Vec<_> = map_range(0..starts.len() as u64, |i| {
        let s = starts[i as usize];
        basin::run(sp, s[0], s[1], s[2], [s[3], s[4], s[5]], [s[6], s[7], s[8]])
    });
    let conv: Vec<f64> = o.iter().filter(|o| o.ending == Ending::Converged).map(|o| o.time).collect();
    (conv.iter().sum::<f64>() / conv.len() as f64, o.len() - conv.len())
}

/// Fig 5.2 and its text: "when the pitch angle and roll angle are negative, and the speed is
/// neither too high nor too low, the convergence time is relatively short". A coarse version
/// of the (φ, θ, v1) map: the quadrant φ, θ < 0 converges faster on average than φ, θ > 0,
/// and a moderate initial speed (0.3 m/s) faster than a low (0.1) or high (0.5) one.
/// (On the 100³ map the quadrant means are 32 s and 48 s; see the issue note.)
#[test]
fn negative_pitch_and_roll_and_moderate_speed_converge_fastest() {
    let (m, u, s) = setup();
    let sp = spec(&m, u, &s);
    let t = sp.target;
    let start = |phi: f64, theta: f64, v1: f64| [phi * DEG, theta * DEG, 0.0, v1, t[3], t[4], t[5], t[6], t[7]];
    let quadrant = |sign: f64| -> Vec<[f64; 9]> {
        let mut v = Vec::new();
        for a in [20.0, 40.0, 60.0] {
            for b in [20.0, 40.0, 60.0] {
                v.push(start(sign * a, sign * b, 0.3));
            }
        }
        v
    };
    let (neg, _) = mean_time(&sp, &quadrant(-1.0));
    let (pos, _) = mean_time(&sp, &quadrant(1.0));
    eprintln!("mean convergence time: φ, θ < 0 {neg:.1} s, φ, θ > 0 {pos:.1} s");
    assert!(neg + 5.0 < pos, "mean convergence time: φ, θ < 0 {neg:.1} s, φ, θ > 0 {pos:.1} s");
    let speeds = |v1: f64| -> Vec<[f64; 9]> {
        let mut v = Vec::new();
        for a in [-60.0, -30.0, 0.0, 30.0, 60.0] {
            for b in [-60.0, -30.0, 0.0, 30.0, 60.0] {
                v.push(start(a, b, v1));
            }
        }
        v
    };
    // a start that has not converged by the time limit counts as the time limit
    let charged = |v1: f64| {
        let starts = speeds(v1);
        let (mean, failed) = mean_time(&sp, &starts);
        let n = starts.len() as f64;
        (mean * (n - failed as f64) + sp.max_time * failed as f64) / n
    };
    let (slow, mid, fast) = (charged(0.1), charged(0.3), charged(0.5));
    eprintln!("mean convergence time (time limit if not converged) at v1 = 0.1, 0.3, 0.5 m/s: {slow:.1}, {mid:.1}, {fast:.1} s");
    assert!(mid + 5.0 < slow && mid + 5.0 < fast, "at v1 = 0.1, 0.3, 0.5 m/s: {slow:.1}, {mid:.1}, {fast:.1} s");
}

/// Fig 5.3 and its text: "among all three angular velocity states, only the initial condition
/// of ω1 takes a noticeable influence on the convergence time". Over initial body rates
/// ω_i up to 0.8 rad/s (attitude and velocity those of the spiral), the spread of the mean convergence time across the ω1
/// values is more than three times that across ω2 or ω3 (ω1 over {−0.8, −0.4, 0, 0.4, 0.8},
/// the other two over {−0.8, 0, 0.8}).
#[test]
fn only_the_initial_roll_rate_changes_convergence_time_noticeably() {
    let (m, u, s) = setup();
    let sp = spec(&m, u, &s);
    let t = sp.target;
    let values = [-0.8, 0.0, 0.8];
    let spread = |axis: usize| -> f64 {
        let means: Vec<f64> = [-0.8, -0.4, 0.0, 0.4, 0.8]
            .iter()
            .map(|&w| {
                let mut starts = Vec::new();
                for a in values {
                    for b in values {
                        let dw = [a, b];
                        let mut x = [t[0], t[1], 0.0, t[2], t[3], t[4], t[5], t[6], t[7]];
                        let others: Vec<usize> = (0..3).filter(|&k| k != axis).collect();
                        x[6 + axis] = w;
                        x[6 + others[0]] = dw[0];
                        x[6 + others[1]] = dw[1];
                        starts.push(x);
                    }
                }
                let (mean, failed) = mean_time(&sp, &starts);
                assert_eq!(failed, 0, "every start with |ω| ≤ 0.8 rad/s converges");
                mean
            })
            .collect();
        means.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - means.iter().cloned().fold(f64::INFINITY, f64::min)
    };
    let (s1, s2, s3) = (spread(0), spread(1), spread(2));
    eprintln!("spread of the mean convergence time over ω1, ω2, ω3: {s1:.1}, {s2:.1}, {s3:.1} s");
    assert!(s1 > 3.0 * s2 && s1 > 3.0 * s3, "spread of the mean convergence time over ω1, ω2, ω3: {s1:.1}, {s2:.1}, {s3:.1} s");
}

// ───────────────────────── the typed runner: sinks, files, resume ─────────────────────────

use glidefish::ensemble::basin_map::{self, BasinMap, BasinRow};
use glidefish::ensemble::component::StartComponent;
use glidefish::ensemble::runner::file::{run_to_file, FileJob, FileOptions, Resume};
use glidefish::ensemble::runner::{self, CsvSink, Finished, MemorySink, NoProgress, Progress, TableRow};

/// A 3 × 2 × 2 basin map with a short time limit (some starts converge, some do not).
fn small_map<'a>(m: &'a Model, u: Controls, s: &spiral::Spiral) -> BasinMap<'a> {
    let mut sp = spec(m, u, s);
    sp.max_time = 60.0;
    BasinMap {
        spec: sp,
        components: vec![StartComponent::Phi, StartComponent::Theta, StartComponent::V1],
        sampling: Sampling::Grid(vec![
            Axis { name: "phi".into(), values: vec![-40.0 * DEG, 0.0, 40.0 * DEG] },
            Axis { name: "theta".into(), values: vec![-40.0 * DEG, 20.0 * DEG] },
            Axis { name: "v1".into(), values: vec![0.1, 0.3] },
        ]),
    }
}

fn tmpdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("glidefish-ensemble-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn csv_of(rows: &[BasinRow], layout: &Vec<StartComponent>) -> String {
    let mut s = BasinRow::columns(layout).join(",") + "\n";
    for r in rows {
        r.write_csv(&mut s);
        s.push('\n');
    }
    s
}

#[derive(Default)]
struct Recorder(Vec<String>);

impl Progress for Recorder {
    fn started(&mut self, total: u64) {
        self.0.push(format!("started {total}"));
    }
    fn advanced(&mut self, done: u64) {
        self.0.push(format!("advanced {done}"));
    }
    fn finished(&mut self) {
        self.0.push("finished".into());
    }
}

#[test]
fn memory_sink_csv_sink_and_csv_file_hold_the_same_rows_for_any_threads_and_blocks() {
    let (m, u, s) = setup();
    let map = small_map(&m, u, &s);
    let mut memory = MemorySink::default();
    let mut progress = Recorder::default();
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let summary = one.install(|| basin_map::run(&map, &mut memory, &mut progress, 5)).unwrap();
    assert_eq!(progress.0, ["started 12", "advanced 5", "advanced 10", "advanced 12", "finished"]);
    assert_eq!(memory.rows.len(), 12);
    assert!(memory.rows.iter().enumerate().all(|(i, r)| r.index == i as u64));
    assert_eq!(summary, basin_map::summarize(&memory.rows));
    assert!(summary.converged > 0 && summary.time_limit > 0, "{summary:?}");

    // the CSV sink writes the rows' lines; the typed reader reads them back bit for bit
    let mut csv = CsvSink::new::<BasinRow>(Vec::new(), &map.components).unwrap();
    let two = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    two.install(|| runner::run(map.sampling.len(), 7, |i| map.row(i), &mut csv, &mut NoProgress)).unwrap();
    let text = String::from_utf8(csv.into_inner()).unwrap();
    assert_eq!(text, csv_of(&memory.rows, &map.components));
    for (line, row) in text.lines().skip(1).zip(&memory.rows) {
        let back = BasinRow::parse_csv(&map.components, line).unwrap();
        let (mut a, mut b) = (Vec::new(), Vec::new());
        back.write_values(&mut a);
        row.write_values(&mut b);
        assert_eq!(a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(), b.iter().map(|x| x.to_bits()).collect::<Vec<_>>());
    }
    let head = text.lines().next().unwrap();
    assert_eq!(head, "index,phi0_deg,theta0_deg,v10_m_s,converged,ending,time_s,final_phi_deg,final_theta_deg,final_v1_m_s,final_v2_m_s,final_v3_m_s,final_w1_rad_s,final_w2_rad_s,final_w3_rad_s,steps");

    // the file run: the same bytes, nothing left beside it
    let d = tmpdir("sinks");
    let out = d.join("b.csv");
    let mut again = MemorySink::default();
    let job = FileJob { out: &out, fingerprint: "test", rows: map.sampling.len(), layout: &map.components };
    let f = run_to_file(&job, |i| map.row(i), &mut again, &mut NoProgress, &FileOptions { block: 4, ..Default::default() }).unwrap();
    assert_eq!(f, Finished::Complete);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), text);
    assert_eq!(csv_of(&again.rows, &map.components), text);
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
}

/// The summary as the command line computed it before the typed rows: from the CSV text,
/// by splitting lines on commas.
fn summary_from_csv(csv: &str) -> (usize, usize, usize, usize, f64, f64) {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (ie, it) = (col("ending"), col("time_s"));
    let (mut times, mut limit, mut failed) = (Vec::new(), 0usize, 0usize);
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        match cells.get(ie).copied() {
            Some("0") => times.push(cells.get(it).and_then(|c| c.parse::<f64>().ok()).unwrap_or(f64::NAN)),
            Some("1") => limit += 1,
            _ => failed += 1,
        }
    }
    let n = times.len() + limit + failed;
    times.sort_by(f64::total_cmp);
    let q = |p: f64| times.get(((times.len() as f64 - 1.0) * p).round() as usize).copied().unwrap_or(f64::NAN);
    (n, times.len(), limit, failed, q(0.5), q(0.9))
}

#[test]
fn the_summary_from_typed_rows_equals_the_one_read_from_the_csv() {
    let (m, u, s) = setup();
    let map = small_map(&m, u, &s);
    let mut memory = MemorySink::default();
    let summary = basin_map::run(&map, &mut memory, &mut NoProgress, 2048).unwrap();
    let (n, c, l, f, med, p90) = summary_from_csv(&csv_of(&memory.rows, &map.components));
    assert_eq!((summary.starts, summary.converged, summary.time_limit, summary.failed), (n, c, l, f));
    assert_eq!((summary.median_time_s.map(f64::to_bits), summary.p90_time_s.map(f64::to_bits)), (Some(med.to_bits()), Some(p90.to_bits())));
    // no converged start: no times (not NaN)
    let none = basin_map::summarize(&memory.rows.iter().filter(|r| r.ending != 0).cloned().collect::<Vec<_>>());
    assert!(none.median_time_s.is_none() && none.p90_time_s.is_none() && none.converged == 0);
}

#[test]
fn a_resumed_file_run_has_the_bytes_and_hands_every_row_to_the_sinks() {
    let (m, u, s) = setup();
    let map = small_map(&m, u, &s);
    let d = tmpdir("resume");
    let (full, part) = (d.join("full.csv"), d.join("part.csv"));
    let run = |out: &std::path::Path, sink: &mut MemorySink<BasinRow>, progress: &mut Recorder, block: u64, resume: Resume, stop: Option<u64>| {
        let fp = map.fingerprint(&"miniature-glider");
        basin_map::run_to(&map, out, &fp, sink, progress, &FileOptions { block, resume, stop_after_rows: stop, ..Default::default() })
    };
    let mut all = MemorySink::default();
    run(&full, &mut all, &mut Recorder::default(), 5, Resume::New, None).unwrap();
    let mut first = MemorySink::default();
    let stopped = run(&part, &mut first, &mut Recorder::default(), 5, Resume::New, Some(3)).unwrap();
    assert_eq!(stopped, runner::Ran::Stopped { rows: 5 });
    assert!(!part.exists());
    // starting anew over an interrupted run, or resuming a run of other inputs, is refused
    assert!(matches!(run(&part, &mut MemorySink::default(), &mut Recorder::default(), 5, Resume::New, None), Err(runner::RunnerError::Interrupted { .. })));
    let job = FileJob { out: &part, fingerprint: "other", rows: 12, layout: &map.components };
    let other = run_to_file(&job, |i| map.row(i), &mut MemorySink::default(), &mut NoProgress, &FileOptions { resume: Resume::Continue, ..Default::default() });
    assert!(matches!(other, Err(runner::RunnerError::DifferentRun { .. })));
    // a torn block after the checkpoint (a kill while writing) is cut off
    let partial = d.join(".part.csv.partial");
    let mut torn = std::fs::read(&partial).unwrap();
    torn.extend_from_slice(b"5,0.1,0.2");
    std::fs::write(&partial, torn).unwrap();
    let mut rest = MemorySink::default();
    let mut progress = Recorder::default();
    let done = run(&part, &mut rest, &mut progress, 3, Resume::Continue, None).unwrap();
    assert!(matches!(done, runner::Ran::Complete(_)));
    assert_eq!(progress.0, ["started 12", "advanced 5", "advanced 8", "advanced 11", "advanced 12", "finished"]);
    assert_eq!(std::fs::read(&full).unwrap(), std::fs::read(&part).unwrap());
    // the rows of the first process were read back: the sink has all of them
    assert_eq!(csv_of(&rest.rows, &map.components), csv_of(&all.rows, &map.components));
    assert_eq!(basin_map::summarize(&rest.rows), basin_map::summarize(&all.rows));
    let mut left: Vec<_> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    left.sort();
    assert_eq!(left, ["full.csv", "part.csv"]);
}

#[cfg(feature = "serde")]
#[test]
fn rows_serialize_under_their_csv_column_names() {
    use glidefish::ensemble::component::GuessComponent;
    use glidefish::ensemble::region_map::{Method, RegionMap, RegionRow};
    let (m, u, s) = setup();
    let map = small_map(&m, u, &s);
    let row = map.row(3);
    let json = serde_json::to_string(&row).unwrap();
    let keys: Vec<String> = serde_json::from_str::<serde_json::Value>(&json).unwrap().as_object().unwrap().keys().cloned().collect();
    let mut cols = BasinRow::columns(&map.components);
    // in the CSV's order
    let pos: Vec<usize> = cols.iter().map(|c| json.find(&format!("\"{c}\":")).unwrap_or_else(|| panic!("{c} not in {json}"))).collect();
    assert!(pos.windows(2).all(|w| w[0] < w[1]), "{json}");
    cols.sort();
    assert_eq!(keys.len(), cols.len());

    let region = RegionMap {
        model: &m,
        controls: u,
        target: s.state(),
        components: vec![GuessComponent::Phi, GuessComponent::V],
        sampling: Sampling::Grid(vec![Axis { name: "phi".into(), values: vec![-10.0 * DEG] }, Axis { name: "V".into(), values: vec![0.3] }]),
        methods: vec![Method::Plain, Method::Damped],
        max_iterations: 50,
    };
    let row = region.row(0);
    assert_eq!(row.results[0].1.outcome, 0, "the dissertation's guess reaches the target");
    let json = serde_json::to_string(&row).unwrap();
    let cols = RegionRow::columns(&region.layout());
    let pos: Vec<usize> = cols.iter().map(|c| json.find(&format!("\"{c}\":")).unwrap_or_else(|| panic!("{c} not in {json}"))).collect();
    assert!(pos.windows(2).all(|w| w[0] < w[1]), "{json}");
    assert_eq!(cols.len(), 1 + 2 + 2 * 10);
    let mut line = String::new();
    row.write_csv(&mut line);
    let back = RegionRow::parse_csv(&region.layout(), &line).unwrap();
    let mut again = String::new();
    back.write_csv(&mut again);
    assert_eq!(line, again);
}

#[cfg(feature = "parquet")]
#[test]
fn parquet_output_has_the_columns_and_values_of_the_csv() {
    use glidefish::ensemble::runner::parquet::read_table;
    let (m, u, s) = setup();
    let map = small_map(&m, u, &s);
    let d = tmpdir("parquet");
    let fp = map.fingerprint(&"x");
    let (csv, pq) = (d.join("b.csv"), d.join("b.parquet"));
    basin_map::run_to(&map, &csv, &fp, &mut runner::NoSink, &mut NoProgress, &FileOptions::default()).unwrap();
    // interrupted and resumed: the Parquet file gets the rows of both processes
    let stop = FileOptions { block: 5, stop_after_rows: Some(1), ..Default::default() };
    basin_map::run_to(&map, &pq, &fp, &mut runner::NoSink, &mut NoProgress, &stop).unwrap();
    assert!(!pq.exists());
    let resume = FileOptions { block: 5, resume: Resume::Continue, ..Default::default() };
    basin_map::run_to(&map, &pq, &fp, &mut runner::NoSink, &mut NoProgress, &resume).unwrap();
    let t = read_table(&pq).unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(t.names, lines.next().unwrap().split(',').collect::<Vec<_>>());
    assert_eq!(t.row_groups, [12]);
    // each value as the CSV → Parquet conversion read it: the CSV cell parsed as f64
    for (i, line) in lines.enumerate() {
        for (j, cell) in line.split(',').enumerate() {
            // an empty cell (an absent quantity) is a null in Parquet, read as NaN
            let v: f64 = if cell.is_empty() { f64::NAN } else { cell.parse().unwrap() };
            assert!(v.to_bits() == t.columns[j][i].to_bits() || (v.is_nan() && t.columns[j][i].is_nan()), "row {i} column {}", t.names[j]);
        }
    }
    let mut left: Vec<_> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    left.sort();
    assert_eq!(left, ["b.csv", "b.parquet"]);
}

/// A map whose own settings are out of bounds is refused once, before any row, with the
/// field named: not 12 rows each "failed" for a reason that is not theirs.
#[test]
fn maps_with_settings_out_of_bounds_are_refused_before_any_row() {
    use glidefish::ensemble::region_map::{self, Method, RegionMap};
    use glidefish::ensemble::component::GuessComponent;
    use glidefish::ensemble::SpecError;
    let (m, u, s) = setup();
    let mut map = small_map(&m, u, &s);
    map.spec.max_time = -1.0;
    let mut rows = MemorySink::<BasinRow>::default();
    let e = basin_map::run(&map, &mut rows, &mut NoProgress, 4).unwrap_err();
    assert!(matches!(e, runner::RunnerError::Spec(SpecError::Basin(_))), "{e}");
    assert!(e.to_string().contains("max_time"), "{e}");
    assert!(rows.rows.is_empty());

    let region = RegionMap {
        model: &m,
        controls: u,
        target: s.state(),
        components: vec![GuessComponent::Phi],
        sampling: Sampling::Grid(vec![Axis { name: "phi".into(), values: vec![-10.0 * DEG, 10.0 * DEG] }]),
        methods: vec![Method::Plain, Method::Damped],
        max_iterations: 0,
    };
    let mut rows = MemorySink::<region_map::RegionRow>::default();
    let e = region_map::run(&region, &mut rows, &mut NoProgress, 4).unwrap_err();
    assert!(matches!(e, runner::RunnerError::Spec(SpecError::Newton(_))), "{e}");
    assert!(e.to_string().contains("max_iterations"), "{e}");
    assert!(rows.rows.is_empty());
}

/// A map split into index ranges (the tasks of a distributed run) gives the whole map's rows
/// in order, and its parts' summaries add up to the whole's counts.
#[test]
fn index_ranges_of_a_map_are_the_rows_of_the_whole_map() {
    use glidefish::ensemble::component::GuessComponent;
    use glidefish::ensemble::region_map::{self, Method, RegionMap, RegionRow};
    let (m, u, s) = setup();
    let map = small_map(&m, u, &s);
    let mut whole = MemorySink::default();
    let all = basin_map::run(&map, &mut whole, &mut NoProgress, 4).unwrap();
    let mut parts: Vec<BasinRow> = Vec::new();
    let mut converged = 0;
    for (a, b) in [(0, 5), (5, 6), (6, 12), (12, 40)] {
        let mut sink = MemorySink::default();
        let sum = basin_map::run_range(&map, a, b, &mut sink, &mut NoProgress, 3).unwrap();
        converged += sum.converged;
        parts.extend(sink.rows);
    }
    // compared as CSV text: a start that did not converge has time_s = NaN, and NaN != NaN
    assert_eq!(parts.len(), whole.rows.len());
    assert_eq!(csv_of(&parts, &map.components), csv_of(&whole.rows, &map.components));
    assert_eq!(converged, all.converged);

    let region = RegionMap {
        model: &m,
        controls: u,
        target: s.state(),
        components: vec![GuessComponent::Phi],
        sampling: Sampling::Grid(vec![Axis { name: "phi".into(), values: vec![-60.0 * DEG, -10.0 * DEG, 30.0 * DEG] }]),
        methods: vec![Method::Damped],
        max_iterations: 50,
    };
    let mut whole: MemorySink<RegionRow> = MemorySink::default();
    region_map::run(&region, &mut whole, &mut NoProgress, 2).unwrap();
    let mut parts = MemorySink::default();
    region_map::run_range(&region, 0, 1, &mut parts, &mut NoProgress, 2).unwrap();
    region_map::run_range(&region, 1, 3, &mut parts, &mut NoProgress, 2).unwrap();
    let text = |rows: &[RegionRow]| rows.iter().map(|r| { let mut l = String::new(); r.write_csv(&mut l); l }).collect::<Vec<_>>();
    assert_eq!(text(&parts.rows), text(&whole.rows));
}
