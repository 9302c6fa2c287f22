//! Coverage planning (§10.2): a boustrophedon of stations in a polygon, sampled by spirals
//! or by yos, chosen by energy per sample. (The timing of the 200 m × 100 m case is the
//! criterion bench benches/mission_plan.rs: tests never time.)

use glidefish::mission::plan::coverage::{self, CoverageError, CoverageRequest, Method};
use glidefish::mission::plan::PlanOptions;
use glidefish::mission::spec::{Limits, Mission, Motion, Point, SensorSpec};
use glidefish::sim::current::Current;
use glidefish::vehicle::builtin;

fn base() -> Mission {
    Mission {
        name: "coverage".into(),
        vehicle: "grace".into(),
        origin: None,
        start: Point::new(0.0, 0.0),
        stations: vec![],
        current: Current::Still,
        limits: Limits { battery_energy: 200.0 * 3600.0, max_depth: 10.0, max_time: 48.0 * 3600.0 },
        sensor: SensorSpec { rate: 1.0, depth_bin: 0.5 },
        area: None,
        resolution: None,
        area_water_depth: None,
        legs: vec![],
    }
}

fn rectangle(north: f64, east: f64) -> Vec<Point> {
    vec![Point::new(0.0, 0.0), Point::new(0.0, east), Point::new(north, east), Point::new(north, 0.0)]
}

#[test]
fn a_200_by_100_m_rectangle_at_20_m_and_half_a_metre() {
    let v = builtin::load("grace").unwrap();
    let req = CoverageRequest { polygon: rectangle(100.0, 200.0), horizontal: 20.0, vertical: 0.5, water_depth: 6.0 };
    let c = coverage::plan_coverage(&base(), &v, &req, &PlanOptions::default()).unwrap();
    // 10 stations along each 200 m row, 5 rows 20 m apart
    assert_eq!(c.stations.len(), 50);
    assert_eq!(c.rows.len(), 5);
    assert!(c.rows.iter().all(|r| r.len() == 10));
    for p in &c.stations {
        assert!(coverage::contains(&req.polygon, p), "{p:?}");
    }
    // boustrophedon: rows run east–west (the long side), alternate direction, 20 m apart
    for (k, row) in c.rows.iter().enumerate() {
        let dir = (c.stations[row[1]].east - c.stations[row[0]].east).signum();
        assert_eq!(dir, if k % 2 == 0 { 1.0 } else { -1.0 }, "row {k}");
        for w in row.windows(2) {
            let (a, b) = (c.stations[w[0]], c.stations[w[1]]);
            assert!((a.north - b.north).abs() < 1e-12 && ((b.east - a.east) * dir - 20.0).abs() < 1e-9);
        }
        // the next row starts above this row's end
        if let Some(next) = c.rows.get(k + 1) {
            let (end, start) = (c.stations[*row.last().unwrap()], c.stations[next[0]]);
            assert!((start.east - end.east).abs() < 1e-9 && (start.north - end.north - 20.0).abs() < 1e-9);
        }
    }
    for p in [&c.spiral, &c.yo] {
        let e = p.report.plan.energy;
        assert!(e.pump > 0.0 && e.movable_mass > 0.0 && e.hotel > 0.0 && e.propulsion > 0.0, "{e:?}");
        assert!(p.samples > 0 && p.records > 0);
        assert!((p.energy_per_sample - e.total() / p.samples as f64).abs() < 1e-9 * p.energy_per_sample);
        // every leg's energy adds up to the total
        let sum: f64 = p.report.legs.iter().map(|l| l.energy.total()).sum();
        assert!((sum - e.total()).abs() < 1e-9 * e.total());
        // nothing below the water depth less the clearance
        assert!(p.report.deepest <= 6.0 - 0.5 + 1e-9, "{}", p.report.deepest);
        assert!(p.report.fits(), "{:?}", p.report.violations);
        println!(
            "{:?}: {} samples, {} records, {:.0} J ({:.2} Wh), {:.1} J/sample, {:.0} s, inflection at {:.2} m, controls {:?}, path {:?}",
            p.method, p.samples, p.records, e.total(), e.total() / 3600.0, p.energy_per_sample, p.report.plan.duration, p.depth, p.controls, p.glide_path
        );
    }
    // the spiral plan samples every station's column down and up
    let spirals = c.spiral.report.plan.segments.iter().filter(|s| matches!(s.motion, Motion::Spiral { .. })).count();
    assert_eq!(spirals, 100);
    let best = c.spiral.energy_per_sample.min(c.yo.energy_per_sample);
    assert_eq!(c.chosen_plan().energy_per_sample, best);
    assert_eq!(c.chosen, if c.yo.energy_per_sample < c.spiral.energy_per_sample { Method::Yo } else { Method::Spiral });
}

#[test]
fn an_l_shaped_polygon_keeps_only_inside_stations() {
    let v = builtin::load("grace").unwrap();
    let l = vec![Point::new(0.0, 0.0), Point::new(0.0, 60.0), Point::new(20.0, 60.0), Point::new(20.0, 20.0), Point::new(60.0, 20.0), Point::new(60.0, 0.0)];
    let (stations, rows) = coverage::boustrophedon(&l, 10.0);
    assert!(stations.iter().all(|p| coverage::contains(&l, p)));
    // bounding box 60 × 60 at 10 m: 36 cells, of which the L holds 2·6 + 4·2 = 20
    assert_eq!(stations.len(), 20);
    assert_eq!(rows.iter().map(|r| r.len()).sum::<usize>(), 20);
    let req = CoverageRequest { polygon: l, horizontal: 10.0, vertical: 0.5, water_depth: 4.0 };
    assert!(coverage::plan_coverage(&base(), &v, &req, &PlanOptions::default()).is_ok());
}

#[test]
fn bad_polygons_and_resolutions_are_refused() {
    let v = builtin::load("grace").unwrap();
    let bow_tie = vec![Point::new(0.0, 0.0), Point::new(10.0, 10.0), Point::new(10.0, 0.0), Point::new(0.0, 10.0)];
    let cases = [
        (bow_tie, 5.0, 0.5, 6.0, "area: edges 1 and 3 cross"),
        (rectangle(10.0, 10.0)[..2].to_vec(), 5.0, 0.5, 6.0, "area: the polygon has 2 vertices"),
        (rectangle(100.0, 200.0), 0.0, 0.5, 6.0, "resolution.horizontal = 0 m"),
        (rectangle(100.0, 200.0), 20.0, -1.0, 6.0, "resolution.vertical = -1 m"),
        (rectangle(100.0, 200.0), 20.0, 0.5, 0.7, "water depth 0.7 m less the clearance"),
        (vec![Point::new(0.0, 0.0), Point::new(0.0, 10.0), Point::new(0.0, 20.0)], 5.0, 0.5, 6.0, "area: the polygon encloses no area"),
        (rectangle(1e5, 1e5), 1.0, 0.5, 6.0, "a 1 m grid over the polygon's 100000 m × 100000 m bounding box has more than 100000 cells"),
    ];
    for (polygon, h, z, w, want) in cases {
        let req = CoverageRequest { polygon, horizontal: h, vertical: z, water_depth: w };
        let e = coverage::plan_coverage(&base(), &v, &req, &PlanOptions::default()).unwrap_err();
        assert!(e.to_string().starts_with(want), "{e}");
        assert!(!matches!(e, CoverageError::Plan { .. }));
    }
}
