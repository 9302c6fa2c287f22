//! The mission frame (glidefish::mission::geodesy, the local tangent plane by map_3d) against an
//! independent geodesic: Karney's algorithm (geographiclib-rs). Coordinates from the repo's copy of
//! Tables 9.1–9.2 and of the §9.2 fixes (crates/glidefish/data/).

use geographiclib_rs::{Geodesic, InverseGeodesic};
use glidefish::mission::geodesy::{from_degrees, to_degrees, LocalFrame};
use glidefish::mission::spec::Point;

/// (site, spot) → (lat, lon) degrees, from a CSV with `#` comment lines and a header.
fn spots(path: &str, key_cols: [usize; 2], lat_col: usize) -> Vec<(String, String, f64, f64)> {
    let text = std::fs::read_to_string(format!("{}/data/{path}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .skip(1)
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (c[key_cols[0]].to_string(), c[key_cols[1]].to_string(), c[lat_col].parse().unwrap(), c[lat_col + 1].parse().unwrap())
        })
        .collect()
}

fn karney(a: (f64, f64), b: (f64, f64)) -> f64 {
    let s: f64 = Geodesic::wgs84().inverse(a.0, a.1, b.0, b.1);
    s
}

#[test]
fn kalamazoo_spots_agree_with_karney_to_a_tenth_of_a_percent() {
    let all = spots("dissertation/table_9_field_samples.csv", [0, 1], 2);
    let k: Vec<_> = all.iter().filter(|s| s.0 == "kalamazoo").collect();
    assert_eq!(k.len(), 3);
    let mut worst = 0.0f64;
    // the frame about each spot in turn (the example mission's origin is A)
    for o in &k {
        let frame = LocalFrame::new(from_degrees(o.2, o.3));
        for i in 0..3 {
            for j in i + 1..3 {
                let (a, b) = (k[i], k[j]);
                let plane = frame.plane_distance(from_degrees(a.2, a.3), from_degrees(b.2, b.3));
                let geo = karney((a.2, a.3), (b.2, b.3));
                let rel = (plane - geo) / geo;
                println!("origin {}: {}-{}: tangent plane {plane:.3} m, Karney {geo:.3} m, difference {:.4} m ({:.2e})", o.1, a.1, b.1, plane - geo, rel);
                assert!(rel.abs() < 1e-3, "{}-{}: {rel}", a.1, b.1);
                worst = worst.max(rel.abs());
            }
        }
    }
    // measured: the plane's distances are short of the geodesic by at most 1.3e-6 (docs/mission-file.md)
    println!("worst relative difference {worst:.2e}");
    assert!(worst < 2e-6, "worst relative difference {worst:e}");
}

#[test]
fn wintergreen_spots_agree_with_karney_to_a_millimetre() {
    let all = spots("dissertation/table_9_field_samples.csv", [0, 1], 2);
    let w: Vec<_> = all.iter().filter(|s| s.0 == "wintergreen").collect();
    assert_eq!(w.len(), 6);
    let frame = LocalFrame::new(from_degrees(w[0].2, w[0].3));
    for i in 0..w.len() {
        for j in i + 1..w.len() {
            let plane = frame.plane_distance(from_degrees(w[i].2, w[i].3), from_degrees(w[j].2, w[j].3));
            let geo = karney((w[i].2, w[i].3), (w[j].2, w[j].3));
            assert!((plane - geo).abs() < 1e-3, "{}-{}: {plane} vs {geo}", w[i].1, w[j].1);
        }
    }
}

#[test]
fn the_glide_fixes_are_14_8_m_apart() {
    let fixes = spots("field/wintergreen_fixes.csv", [0, 1], 2);
    let start = fixes.iter().find(|f| f.0 == "glide" && f.1 == "start").unwrap();
    let end = fixes.iter().find(|f| f.0 == "glide" && f.1 == "end").unwrap();
    let geo = karney((start.2, start.3), (end.2, end.3));
    let frame = LocalFrame::new(from_degrees(start.2, start.3));
    let p = frame.to_local(from_degrees(end.2, end.3));
    println!("glide fixes: Karney {geo:.3} m; local north {:.3} m, east {:.3} m (printed: 14 m)", p.north, p.east);
    assert!((geo - 14.8).abs() < 0.05, "{geo}");
    assert!((p.distance(&Point::default()) - geo).abs() < 1e-4);
    // the end is north of the start, a little east
    assert!(p.north > 14.0 && p.east > 0.0 && p.east < 1.0, "{p:?}");
}

#[test]
fn lat_lon_round_trips_through_the_frame_to_1e_9_degrees() {
    let frame = LocalFrame::new(from_degrees(42.258655, -84.99888333));
    let mut worst = 0.0f64;
    for &(lat, lon) in &[(42.258655, -84.99888333), (42.26156167, -84.953565), (42.2616, -84.85534667), (42.3987, -85.38334), (42.15, -85.2), (42.4, -84.7)] {
        let g = from_degrees(lat, lon);
        let back = to_degrees(frame.to_geo(frame.to_local(g)));
        worst = worst.max((back.0 - lat).abs()).max((back.1 - lon).abs());
    }
    println!("worst round-trip error {worst:e} deg");
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn the_frame_is_north_east() {
    // 100 m north and 100 m east of the origin, by Karney's direct problem, land on +north and +east
    use geographiclib_rs::DirectGeodesic;
    let (lat0, lon0) = (42.3987, -85.38334);
    let frame = LocalFrame::new(from_degrees(lat0, lon0));
    let (lat_n, lon_n): (f64, f64) = Geodesic::wgs84().direct(lat0, lon0, 0.0, 100.0);
    let (lat_e, lon_e): (f64, f64) = Geodesic::wgs84().direct(lat0, lon0, 90.0, 100.0);
    let n = frame.to_local(from_degrees(lat_n, lon_n));
    let e = frame.to_local(from_degrees(lat_e, lon_e));
    assert!((n.north - 100.0).abs() < 1e-3 && n.east.abs() < 1e-6, "{n:?}");
    assert!((e.east - 100.0).abs() < 1e-3 && e.north.abs() < 1e-2, "{e:?}");
}
