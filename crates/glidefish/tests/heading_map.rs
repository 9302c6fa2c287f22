//! The regime map of Chapter 7's heading controller (issue 12, item 7): rows independent of
//! the thread count and the block size, a resumed run gives the file of an uninterrupted
//! one, the corners of the map fall in the regimes the lead measured on Grace, and a map that
//! cannot be run is refused before any row.
// cells[row * columns + column] spelled out for the reader, zeros included
#![allow(clippy::erasing_op, clippy::identity_op)]

use glidefish::ensemble::runner::file::{FileOptions, Resume};
use glidefish::ensemble::runner::{MemorySink, NoProgress, Ran, RunnerError, TableRow};
use glidefish::ensemble::SpecError;
use glidefish::heading::map::{self, MapAxis, MapSpecError, RegimeGrid, RegimeMap, RegimeRow, RegimeTag};
use glidefish::heading::run::HeadingRequest;
use glidefish::vehicle::{builtin, Vehicle};

const DEG: f64 = std::f64::consts::PI / 180.0;

fn grace() -> Vehicle {
    builtin::load("grace").unwrap()
}

/// ε ∈ {0.1, 20} rad/s × limit ∈ {15°, 60°} × k1 = 10 × k2 ∈ {1, 1.2}, 60 s runs.
fn corners(v: &Vehicle) -> RegimeMap<'_> {
    RegimeMap { vehicle: v, base: HeadingRequest::section_7_3(), epsilon: vec![0.1, 20.0], tail_limit: vec![15.0 * DEG, 60.0 * DEG], k1: vec![10.0], k2: vec![1.0, 1.2] }
}

fn csv(rows: &[RegimeRow]) -> String {
    let mut s = String::new();
    for r in rows {
        r.write_csv(&mut s);
        s.push('\n');
    }
    s
}

fn rows_with(m: &RegimeMap, threads: usize, block: u64) -> Vec<RegimeRow> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        let mut sink = MemorySink::default();
        map::run(m, &mut sink, &mut NoProgress, block).unwrap();
        sink.rows
    })
}

#[test]
fn rows_are_the_same_bit_for_bit_on_one_or_two_threads_and_any_block() {
    let v = grace();
    let m = corners(&v);
    let one = rows_with(&m, 1, 8);
    let two = rows_with(&m, 2, 3);
    assert_eq!(one.len(), 8);
    assert_eq!(csv(&one), csv(&two));
    assert_eq!(one, two);
    // row i is a pure function of i
    assert_eq!(m.row(5), one[5]);
    assert!(one.iter().enumerate().all(|(i, r)| r.index == i as u64));
}

#[test]
fn the_corners_of_the_map_are_in_the_measured_regimes() {
    let v = grace();
    let m = corners(&v);
    let rows = rows_with(&m, 2, 8);
    for r in &rows {
        eprintln!("{}", csv(std::slice::from_ref(r)).trim_end());
    }
    let at = |eps: f64, lim: f64, k2: f64| *rows.iter().find(|r| r.epsilon_rad_s == eps && (r.tail_limit_deg - lim).abs() < 1e-9 && r.k2 == k2).unwrap();
    // tight limit, wide layer: back within 2° of the reference, to stay, in under 25 s
    let c = at(20.0, 15.0, 1.0);
    assert_eq!(c.regime, RegimeTag::Converged, "{c:?}");
    let ts = c.settling_time_s.unwrap();
    assert!(ts > 5.0 && ts < 25.0, "{c:?}");
    assert!(c.steady_error_deg.unwrap().abs() < 2.0 && c.amplitude_deg.is_none() && c.period_s.is_none(), "{c:?}");
    // wide limit, thin layer: the relay-like limit cycle of about 30° and 3.2 s
    let l = at(0.1, 60.0, 1.0);
    assert_eq!(l.regime, RegimeTag::LimitCycle, "{l:?}");
    let (a, p) = (l.amplitude_deg.unwrap(), l.period_s.unwrap());
    assert!((25.0..35.0).contains(&a) && (3.0..3.5).contains(&p), "{l:?}");
    assert!(l.settling_time_s.is_none() && l.steady_error_deg.is_none(), "{l:?}");
    assert!(l.saturated_share.unwrap() > 0.5, "a thin layer is a relay: {l:?}");
    // every number a row has is finite, and no run peaks below the initial 30°
    for r in &rows {
        let nums = [r.settling_time_s, r.steady_error_deg, r.amplitude_deg, r.period_s, r.saturated_share, r.final_error_deg, r.peak_error_deg];
        assert!(nums.iter().flatten().all(|x| x.is_finite()), "{r:?}");
        assert!(r.peak_error_deg.unwrap().abs() >= 29.9, "{r:?}");
    }
    // the tally and the grid of the figure agree with the rows
    let s = map::summarize(&rows);
    assert_eq!(s.runs, 8);
    assert_eq!(RegimeTag::ALL.iter().map(|t| s.count(*t)).sum::<u64>(), 8);
    let f = s.fastest.unwrap();
    assert!(f.settling_time_s <= ts && f.epsilon_rad_s == 20.0, "{f:?}");
    let mut grid = RegimeGrid::new(&m).unwrap();
    glidefish::ensemble::runner::Sink::write_block(&mut grid, 0, &rows).unwrap();
    let facets = grid.facets(MapAxis::Epsilon, MapAxis::TailLimit, &[]).unwrap();
    assert_eq!(facets.len(), 2); // k1 × k2 = 1 × 2
    // facet (k1 = 10, k2 = 1): x = ε index, y = limit index
    assert_eq!(facets[0].cells[0 * 2 + 1], Some(RegimeTag::Converged)); // ε = 20, 15°
    assert_eq!(facets[0].cells[1 * 2 + 0], Some(RegimeTag::LimitCycle)); // ε = 0.1, 60°
    assert_eq!(grid.facets(MapAxis::Epsilon, MapAxis::TailLimit, &[(MapAxis::K2, 1)]).unwrap().len(), 1);
    assert!(grid.facets(MapAxis::K1, MapAxis::K1, &[]).is_err());
}

fn dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("glidefish-heading-map-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn a_resumed_map_writes_the_file_of_an_uninterrupted_one() {
    let v = grace();
    let mut m = corners(&v);
    m.base.duration = 40.0;
    let fp = m.fingerprint();
    let d = dir("resume");
    let (whole, part) = (d.join("whole.csv"), d.join("part.csv"));
    let opts = FileOptions { block: 3, ..Default::default() };
    let full = map::run_to(&m, &whole, &fp, &mut MemorySink::default(), &mut NoProgress, &opts).unwrap();
    let stop = FileOptions { block: 2, stop_after_rows: Some(3), ..Default::default() };
    assert_eq!(map::run_to(&m, &part, &fp, &mut MemorySink::default(), &mut NoProgress, &stop).unwrap(), Ran::Stopped { rows: 4 });
    assert!(!part.exists());
    // a plain rerun is refused; a different map cannot continue it
    assert!(matches!(map::run_to(&m, &part, &fp, &mut MemorySink::default(), &mut NoProgress, &opts), Err(RunnerError::Interrupted { .. })));
    let mut other = corners(&v);
    other.base.duration = 45.0;
    let resume = FileOptions { block: 2, resume: Resume::Continue, ..Default::default() };
    assert!(matches!(map::run_to(&other, &part, &other.fingerprint(), &mut MemorySink::default(), &mut NoProgress, &resume), Err(RunnerError::DifferentRun { .. })));
    // the resumed run reads the first rows back: its sinks see all eight
    let mut seen = MemorySink::default();
    let resumed = map::run_to(&m, &part, &fp, &mut seen, &mut NoProgress, &resume).unwrap();
    assert_eq!(resumed, full);
    assert_eq!(seen.rows.len(), 8);
    assert_eq!(std::fs::read(&whole).unwrap(), std::fs::read(&part).unwrap());
    let text = std::fs::read_to_string(&whole).unwrap();
    assert!(text.starts_with("index,epsilon_rad_s,tail_limit_deg,k1,k2,regime,settling_time_s,steady_error_deg,amplitude_deg,period_s,saturated_share,final_error_deg,peak_error_deg\n"), "{text}");
    assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_map_that_cannot_run_is_refused_before_any_row() {
    let v = grace();
    let spec = |m: &RegimeMap| match map::run(m, &mut MemorySink::default(), &mut NoProgress, 4) {
        Err(RunnerError::Spec(SpecError::Heading(e))) => e,
        other => panic!("{other:?}"),
    };
    let mut m = corners(&v);
    m.epsilon = vec![1.0, 0.0];
    assert!(matches!(spec(&m), MapSpecError::Setting { axis: MapAxis::Epsilon, value, .. } if value == 0.0));
    let mut m = corners(&v);
    m.k2 = vec![f64::NAN];
    assert!(matches!(spec(&m), MapSpecError::Setting { axis: MapAxis::K2, .. }));
    let mut m = corners(&v);
    m.k1 = vec![-1.0];
    assert!(matches!(spec(&m), MapSpecError::Setting { axis: MapAxis::K1, .. }));
    let mut m = corners(&v);
    m.tail_limit = vec![70.0 * DEG];
    let e = spec(&m);
    assert!(matches!(e, MapSpecError::TailRange { .. }), "{e:?}");
    assert!(e.to_string().contains("tail range of ±1.047"), "{e}");
    let mut m = corners(&v);
    m.tail_limit.clear();
    assert_eq!(spec(&m), MapSpecError::EmptyAxis { axis: MapAxis::TailLimit });
    let mut m = corners(&v);
    m.base.duration = 20.0;
    let e = spec(&m);
    assert!(matches!(e, MapSpecError::Regime(_)), "{e:?}");
    assert!(e.to_string().contains("30 s window"), "{e}");
    let mut m = corners(&v);
    m.base.settings.k0 = 0.0;
    assert!(matches!(spec(&m), MapSpecError::BaseSettings(_)));
    let mut m = corners(&v);
    m.epsilon = vec![1.0; 1001];
    m.k1 = vec![10.0; 1001];
    m.k2 = vec![1.0; 1001];
    m.tail_limit = vec![15.0 * DEG; 1001];
    assert!(matches!(spec(&m), MapSpecError::TooManyPoints { .. }));
    assert!(matches!(RegimeGrid::new(&corners(&v)), Ok(_)));
}
