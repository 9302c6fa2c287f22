//! Figs 4.1–4.2 computed through the library's figure list: the typed data of the scaling
//! study (Table 4.2's points, the computed curve) and the caption's statistics at scale 1.

use glidefish::ensemble::runner::NoProgress;
use glidefish::figures::scaling::ScalingInputs;
use glidefish::figures::{spec, FigureData, Resolution};
use glidefish::study::table_4_2::{self, Law};

#[test]
fn figs_4_1_4_2_come_from_the_table_4_2_study() {
    let s = spec("4.1-4.2").unwrap();
    let fig = s.compute(Resolution::Quick, &mut NoProgress).unwrap();
    let FigureData::Scaling(f) = &fig.data else { panic!("not the scaling figure: {:?}", fig.data) };
    let rows = glidefish::reference::table_4_2().unwrap();
    assert_eq!(f.law, Law::Table42);
    assert_eq!(f.table.len(), rows.len());
    assert_eq!(f.curve.len(), 49);
    let v = glidefish::vehicle::builtin::load("miniature-glider").unwrap();
    let study = table_4_2::compare(&v, &rows, Law::Table42, &Default::default()).unwrap();
    let one = study.rows.iter().find(|r| r.table.scale == 1.0).unwrap();
    let want = format!("at scale 1: cost index {:.3} 1/kg computed by eq (4.14)", one.computed.unwrap().cost_index_per_kg);
    assert!(fig.caption.contains(&want), "{}\nwant {want}", fig.caption);

    // another law through compute_with: the curve changes, the table's points do not
    let g = s.compute_with(Resolution::Quick, &ScalingInputs { rows: &rows, law: Law::Geometric }, &mut NoProgress).unwrap();
    let FigureData::Scaling(gf) = &g.data else { panic!() };
    assert_eq!(gf.table, f.table);
    // m0 ∝ scale³ instead of ∝ scale: the index V_h/(V_v·m0) at scale 8 is 64 times smaller
    let (a, b) = (gf.curve.last().unwrap().cost_index_per_kg, f.curve.last().unwrap().cost_index_per_kg);
    assert!((a * 64.0 / b - 1.0).abs() < 1e-6, "{a} {b}");

    // a scale that is not positive is an error naming the line
    let mut bad = rows.clone();
    bad[2].scale = -1.0;
    let e = s.compute_with(Resolution::Quick, &ScalingInputs { rows: &bad, law: Law::Table42 }, &mut NoProgress).unwrap_err();
    assert_eq!(e.to_string(), format!("line {}: scale must be positive (got -1)", bad[2].line));
}
